"""The refinement operators of the producer, one module each, registered by the certificate's operator name.

An operator refines a combinatorial mesh by the scheme's regular rules and returns the stencil of every new point
it can complete from a whole local configuration (a star, an edge with both faces, a whole face). A new point whose
rule involves the extraordinary element is left out unless the regular rule there is defined at every valence;
such points are the ones a scheme states rows for. Adding an operator is adding a module here that defines
``OPERATOR``; the checker has its own module of the same name (rigsub.check.operators).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import ClassVar, Protocol

from flint import fmpq

from rigsub.exact.cyclotomic import Exact, exact_is_zero, simplify
from rigsub.kernel.errors import SchemeError
from rigsub.kernel.structure import registered
from rigsub.subdivision.lattice import CenterKind, Label, LatticeKind
from rigsub.subdivision.mesh import Mesh

Stencil = dict[Label, Exact]
"""New point = sum of weight * old point, keyed by old labels."""

Table = Mapping[str, Mapping[str, fmpq]]


class Operator(Protocol):
    """One step of a scheme's regular rules on meshes."""

    name: ClassVar[str]
    lattice: ClassVar[LatticeKind]
    center: ClassVar[CenterKind]
    regular_valence: ClassVar[int]
    layout: ClassVar[dict[str, tuple[str, ...]]]
    """The regular stencils it reads: {stencil name: (weight names)}."""
    refinement: ClassVar[str]
    """The kind of refinement (primal, dual, midpoint): with the lattice it names the operator in scheme files."""
    multiplicity: ClassVar[dict[str, dict[str, int]]]
    """How many old points each regular weight multiplies: a stencil's weights times these sum to 1."""
    default_radius: ClassVar[Fraction]
    """The radius (lattice units) of the neighbourhood S acts on when the scheme states no wider rows."""

    def refine(
        self, table: Table, mesh: Mesh, limit: int, with_faces: bool
    ) -> tuple[Mesh | None, dict[Label, Stencil]]:
        """The new points of norm <= ``limit`` (units of 1/UNIT) with complete stencils, and (with ``with_faces``) the
        refined mesh restricted to them."""
        ...

    def extraordinary(self) -> list[Label]:
        """The sector-0 representatives (or the centre) of the new points a scheme must state at valences other than
        the regular one."""
        ...


def add(stencil: Stencil, label: Label, weight: Exact) -> None:
    """stencil[label] += weight, exactly, dropping zeros."""
    old = stencil.get(label)
    total = weight if old is None else old + weight
    if type(total) is not fmpq:
        total = simplify(total)
    if exact_is_zero(total):
        stencil.pop(label, None)
    else:
        stencil[label] = total


def checked_table(table: Table, layout: dict[str, tuple[str, ...]], operator: str) -> Table:
    """The regular stencils, checked to hold exactly the weights the operator reads (SchemeError naming them)."""
    if set(table) != set(layout):
        raise SchemeError(f"operator '{operator}' reads the regular stencils {sorted(layout)}, got {sorted(table)}")
    for name, keys in layout.items():
        if set(table[name]) != set(keys):
            raise SchemeError(
                f"the regular stencil '{name}' of operator '{operator}' has the weights {list(keys)}, "
                f"got {sorted(table[name])}"
            )
    return table


OPERATORS: dict[str, Operator] = registered(__name__, __path__, "OPERATOR")


def operator_for(name: str) -> Operator:
    """The operator registered under ``name`` (SchemeError listing the known ones otherwise)."""
    found = OPERATORS.get(name)
    if found is None:
        raise SchemeError(f"unknown refinement operator '{name}' (known: {', '.join(sorted(OPERATORS))})")
    return found


__all__ = ["OPERATORS", "Operator", "Stencil", "Table", "add", "checked_table", "operator_for"]
