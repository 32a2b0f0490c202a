"""The one cyclotomic field of a check: every exact number of a certificate lies in Q(zeta_N), N the least common
multiple of the valence and of every order the certificate records, bounded before any number is built.

Sums and products of numbers of Q(zeta_a) and Q(zeta_b) lie in Q(zeta_lcm(a, b)), whose defining polynomial has
degree phi(lcm(a, b)): two weights each within the bound for the valence (4093 and 4091 at valence 5) combine in a
field of degree 16.7 million. Bounding N, not each order alone, bounds every field the checker builds.
"""

from __future__ import annotations

from collections.abc import Mapping
from math import gcd

from rigsub.kernel.errors import SchemaError
from rigsub.kernel.limits import max_order


def field_order(orders: Mapping[int, str], valence: int) -> int:
    """N with every exact value in Q(zeta_N) together with zeta_valence, from the orders the reader met (order ->
    path of its first value, rigsub.kernel.codec.Reader.orders); a SchemaError naming the first value that takes N
    beyond max_order(valence)."""
    bound = max_order(valence)
    order = valence
    for value_order, where in orders.items():
        order = order * value_order // gcd(order, value_order)
        if order > bound:
            raise SchemaError(
                f"{where}: a number in Q(zeta_{value_order}); with the valence and the other recorded numbers it "
                f"needs Q(zeta_{order}), beyond the bound {bound} for valence {valence}"
            )
    return order
