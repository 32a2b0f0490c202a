"""Sector charts of the regular lattice around one extraordinary vertex or face: labels, transitions, symmetries.

A neighbourhood of valence n is n sectors; sector s is the cone spanned by
the edge directions E_s and E_(s+1) of the regular triangular or square
lattice (umlauf2000 §2, Fig. 2.2). A point of the neighbourhood is labelled
by its sector and its chart coordinates (x, y) = x E_s + y E_(s+1), scaled by
``UNIT`` to integers, with the canonical choice x > 0, y >= 0; the
extraordinary vertex is ``CENTER``. Away from the centre the lattice is
regular, so neighbouring charts are related by fixed integer maps.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from fractions import Fraction

UNIT = 6
"""Chart coordinates are stored in units of 1/UNIT (halves for dual schemes, thirds for triangle centroids)."""

Label = tuple[int, int, int]
"""(sector, x, y) with x, y in units of 1/UNIT; ``CENTER`` is the extraordinary vertex."""

CENTER: Label = (-1, 0, 0)


class LatticeKind(enum.Enum):
    """The lattice of the sector charts: triangles or squares."""

    TRIANGLE = "triangle"
    QUAD = "quad"


class CenterKind(enum.Enum):
    """The extraordinary element: a vertex (primal schemes: Loop, Catmull–Clark, midpoint) or a face (dual schemes:
    Doo–Sabin)."""

    VERTEX = "vertex"
    FACE = "face"


class Charts:
    """Chart arithmetic for one lattice kind and valence."""

    __slots__ = ("kind", "valence")

    def __init__(self, kind: LatticeKind, valence: int) -> None:
        if valence < 3:
            raise ValueError("valence must be at least 3")
        self.kind = kind
        self.valence = valence

    def _down(self, x: int, y: int) -> tuple[int, int]:
        """Chart k coordinates -> chart k-1 coordinates of the same lattice point (regular region)."""
        if self.kind is LatticeKind.TRIANGLE:
            return -y, x + y
        return -y, x

    def _up(self, x: int, y: int) -> tuple[int, int]:
        """Chart k coordinates -> chart k+1 coordinates of the same lattice point (regular region)."""
        if self.kind is LatticeKind.TRIANGLE:
            return x + y, -x
        return y, -x

    def canonical(self, sector: int, x: int, y: int) -> Label:
        """The canonical label of chart-s point (x, y); valid within one sector of the chart's own."""
        if x == 0 and y == 0:
            return CENTER
        for _ in range(4):
            if y < 0:
                x, y = self._down(x, y)
                sector -= 1
            elif x <= 0:
                x, y = self._up(x, y)
                sector += 1
            else:
                return (sector % self.valence, x, y)
        raise ValueError(f"point ({x}, {y}) is not near sector {sector}")

    def in_chart(self, label: Label, sector: int) -> tuple[int, int]:
        """Coordinates of a label in the chart of ``sector`` (adjacent sectors only)."""
        if label == CENTER:
            return 0, 0
        s, x, y = label
        d = (s - sector) % self.valence
        if d == 0:
            return x, y
        if d == 1:
            return self._down(x, y)
        if d == self.valence - 1:
            return self._up(x, y)
        raise ValueError(f"label {label} is not adjacent to sector {sector}")

    def spans_center(self, labels: Sequence[Label]) -> bool:
        """True for an element that surrounds the centre (its labels lie in three or more sectors)."""
        if len(labels) < 3:
            return False
        return len({lab[0] for lab in labels if lab != CENTER}) >= 3

    def combination(self, labels: Sequence[Label], numerators: Sequence[int], denominator: int = 1) -> Label:
        """The canonical label of sum (numerators_i / denominator) p_i, computed in one chart.

        An element around the centre (three or more sectors) maps to the centre.
        """
        if len(labels) == 1:
            return self._scaled(labels[0], numerators[0], denominator)
        if self.spans_center(labels):
            return CENTER
        anchor = next((lab[0] for lab in labels if lab != CENTER), 0)
        sx = sy = 0
        for lab, w in zip(labels, numerators, strict=True):
            x, y = self.in_chart(lab, anchor)
            sx += w * x
            sy += w * y
        if sx % denominator or sy % denominator:
            raise ValueError("position not representable in units of 1/UNIT")
        return self.canonical(anchor, sx // denominator, sy // denominator)

    def _scaled(self, label: Label, numerator: int, denominator: int) -> Label:
        """(numerator / denominator) * label: scaling keeps a canonical label canonical."""
        if label == CENTER:
            return CENTER
        s, x, y = label
        if (numerator * x) % denominator or (numerator * y) % denominator:
            raise ValueError("position not representable in units of 1/UNIT")
        return (s, numerator * x // denominator, numerator * y // denominator)

    def rotate(self, label: Label, steps: int = 1) -> Label:
        """The label rotated by ``steps`` sectors (the shift S of umlauf2000 §3)."""
        if label == CENTER:
            return label
        s, x, y = label
        return ((s + steps) % self.valence, x, y)

    def reflect(self, label: Label) -> Label:
        """The label mirrored in the ray E_0 (the reflection R of umlauf2000 §3): sector s -> -s-1, (x, y) -> (y, x)."""
        if label == CENTER:
            return label
        s, x, y = label
        return self.canonical(-s - 1, y, x)

    def labels_within(self, radius: int, center: CenterKind) -> set[Label]:
        """Every lattice point of norm <= ``radius`` (units): vertices around a vertex, face centres' corners
        (half-integer points) around a face; the centre itself for a vertex."""
        first = UNIT // 2 if center is CenterKind.FACE else 0
        out: set[Label] = {CENTER} if center is CenterKind.VERTEX else set()
        for s in range(self.valence):
            for x in range(first or UNIT, radius + 1, UNIT):
                for y in range(first, radius + 1, UNIT):
                    if self.norm((s, x, y)) <= radius:
                        out.add((s, x, y))
        return out

    def norm(self, label: Label) -> int:
        """The ring norm of a label in units of 1/UNIT: x + y on triangles, max(x, y) on squares."""
        if label == CENTER:
            return 0
        _, x, y = label
        return x + y if self.kind is LatticeKind.TRIANGLE else max(x, y)


def in_units(value: Fraction | int) -> int:
    """A lattice length in units of 1/UNIT (exactly)."""
    scaled = Fraction(value) * UNIT
    if scaled.denominator != 1:
        raise ValueError("length not representable in units of 1/UNIT")
    return int(scaled)


__all__ = ["CENTER", "UNIT", "CenterKind", "Charts", "Label", "LatticeKind", "in_units"]
