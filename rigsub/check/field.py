"""The one cyclotomic field of a check: every exact number of a certificate lies in Q(zeta_N), N the least common
multiple of the valence and of every order the certificate records, bounded before any number is built.

Sums and products of numbers of Q(zeta_a) and Q(zeta_b) lie in Q(zeta_lcm(a, b)), whose defining polynomial has
degree phi(lcm(a, b)): two weights each within the bound for the valence (4093 and 4091 at valence 5) combine in a
field of degree 16.7 million. Bounding N, not each order alone, bounds every field the checker builds.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from math import gcd
from typing import Any

from rigsub.kernel.codec import Tree
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.limits import max_order


def exact_values(value: Any, where: str = "") -> Iterator[tuple[str, ExactValue]]:
    """Every exact value held by a model object, with its field path."""
    if isinstance(value, ExactValue):
        yield where, value
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            key = str(f.metadata.get("json", f.name))
            yield from exact_values(getattr(value, f.name), f"{where}.{key}" if where else key)
    elif isinstance(value, tuple) and not isinstance(value, Tree):
        for i, item in enumerate(value):
            yield from exact_values(item, f"{where}[{i}]")
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from exact_values(item, f"{where}.{key}")


def field_order(value: Any, valence: int) -> int:
    """N with every exact value of ``value`` in Q(zeta_N) (together with zeta_valence); a SchemaError naming the
    first value that takes N beyond max_order(valence)."""
    bound = max_order(valence)
    order = valence
    for where, exact in exact_values(value):
        order = order * exact.order // gcd(order, exact.order)
        if order > bound:
            raise SchemaError(
                f"{where}: a number in Q(zeta_{exact.order}); with the valence and the other recorded numbers it "
                f"needs Q(zeta_{order}), beyond the bound {bound} for valence {valence}"
            )
    return order
