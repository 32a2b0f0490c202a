"""The refinement operators the checker knows, one module each, registered by the certificate's ``operator`` name.

An operator gives, for every new point of the refined net, its row (the old points and weights of its stencil)
under the scheme's regular rules, read from the lattice around the point; and it names the new points whose
rule involves the extraordinary element (they must be stated by the definition at any valence but the regular
one). Adding an operator is adding a module here that defines ``OPERATOR``.
"""

from __future__ import annotations

from typing import Protocol

from rigsub.check.lattice import Grid, Label
from rigsub.check.numbers import Num
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.structure import registered

Row = dict[Label, Num]
Stencils = dict[str, dict[str, Num]]


class Operator(Protocol):
    """One subdivision step of a scheme's regular rules on the sector charts of ``grid``."""

    name: str
    lattice: str
    centre: str
    regular_valence: int
    split: int

    def row(self, label: Label) -> Row:
        """The row of the new point ``label`` (canonical) by the regular rules."""
        ...

    def extraordinary(self) -> list[Label]:
        """The sector-0 representatives of the new points whose rule involves the extraordinary element."""
        ...


class OperatorType(Protocol):
    """What an operator module's ``OPERATOR`` is: a class that, given the regular stencils and the grid of one valence,
    makes the Operator (its name, lattice, centre and regular valence as class attributes)."""

    name: str
    lattice: str
    centre: str
    regular_valence: int

    def __call__(self, regular: Stencils, grid: Grid) -> Operator: ...


def add(row: Row, label: Label, weight: Num) -> None:
    """row[label] += weight, dropping exact zeros."""
    if weight.is_zero():
        return
    total = row[label] + weight if label in row else weight
    if total.is_zero():
        row.pop(label, None)
    else:
        row[label] = total


def stencils(regular: Stencils, layout: dict[str, tuple[str, ...]], operator: str) -> dict[str, dict[str, Num]]:
    """The regular stencils, checked to hold exactly the keys the operator reads."""
    if set(regular) != set(layout):
        raise SchemaError(
            f"scheme.definition.regular of operator '{operator}' must name the stencils {sorted(layout)}, "
            f"got {sorted(regular)}"
        )
    for name, keys in layout.items():
        if set(regular[name]) != set(keys):
            raise SchemaError(
                f"scheme.definition.regular.{name} of operator '{operator}' must give the weights {list(keys)}, "
                f"got {sorted(regular[name])}"
            )
    return regular


OPERATORS: dict[str, OperatorType] = registered(__name__, __path__, "OPERATOR")


def operator_for(name: str) -> OperatorType:
    """The operator registered under ``name`` (a SchemaError listing the known ones otherwise)."""
    found = OPERATORS.get(name)
    if found is None:
        known = ", ".join(sorted(OPERATORS))
        raise SchemaError(f"scheme.definition.operator {name[:40]!r} is not an operator this checker knows ({known})")
    return found
