"""The k-regular complex with boundary R_k (biermann-grundel-zorin2015 §3.1): labels, charts, faces, reflection.

R_k is k sectors of the regular triangular (Loop) or square (Catmull–Clark)
lattice glued around the boundary vertex 0: sector s (0 <= s < k) is the cone
spanned by the edge directions E_s and E_(s+1); the spokes 0 and k are the
two boundary rays. A point is labelled (s, x, y) for x E_s + y E_(s+1) with
x >= 1, y >= 0 (integers at the current level), s = 0..k-1, or (k, x, 0) on
spoke k; the boundary vertex is ``CENTER``. Subdivision doubles coordinates:
R_k is self-similar (BGZ §3.1), so the labels of level j+1 are the same kind
of labels. Adjacent charts are related by the integer maps of the regular
lattice (determinant 1); outside sectors 0..k-1 there is nothing.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from rigsub.subdivision.lattice import LatticeKind

Label = tuple[int, int, int]
CENTER: Label = (-1, 0, 0)
Point = tuple[int, int]


class BoundaryComplex:
    """Chart arithmetic of R_k for one lattice kind and k >= 1 faces at the centre."""

    __slots__ = ("k", "lattice")

    def __init__(self, lattice: LatticeKind, k: int) -> None:
        if k < 1:
            raise ValueError("k must be at least 1")
        self.lattice = lattice
        self.k = k

    @property
    def triangular(self) -> bool:
        """Loop's triangular lattice (else Catmull–Clark's square lattice)."""
        return self.lattice is LatticeKind.TRIANGLE

    def down(self, x: int, y: int) -> Point:
        """Chart s coordinates -> chart s-1 coordinates of the same lattice point."""
        return (-y, x + y) if self.triangular else (-y, x)

    def up(self, x: int, y: int) -> Point:
        """Chart s coordinates -> chart s+1 coordinates of the same lattice point."""
        return (x + y, -x) if self.triangular else (y, -x)

    def canonical(self, sector: int, x: int, y: int) -> Label | None:
        """The label of the chart-``sector`` point (x, y), or None when it lies outside R_k (beyond a boundary spoke).

        Valid for points within the two sectors next to ``sector`` (the
        regular lattice maps between adjacent charts).
        """
        s = sector
        for _ in range(2 * self.k + 6):
            if x == 0 and y == 0:
                return CENTER
            if y < 0:
                if s == 0:
                    return None
                x, y = self.down(x, y)
                s -= 1
            elif x <= 0:
                if s >= self.k - 1:
                    if s == self.k - 1 and x == 0:
                        return (self.k, y, 0)
                    return None
                x, y = self.up(x, y)
                s += 1
            elif s == self.k:
                return (s, x, y) if y == 0 else None
            else:
                return (s, x, y)
        raise ValueError(f"point ({x}, {y}) is not near sector {sector}")

    def in_chart(self, label: Label, sector: int) -> Point:
        """Coordinates of a label in the chart of ``sector`` (labels of that sector or of its neighbours)."""
        if label == CENTER:
            return 0, 0
        s, x, y = label
        if abs(s - sector) > 2:
            raise ValueError(f"label {label} is not near sector {sector}")
        while s < sector:
            x, y = self.up(x, y)
            s += 1
        while s > sector:
            x, y = self.down(x, y)
            s -= 1
        return x, y

    def norm(self, label: Label) -> int:
        """Ring distance from the centre: x + y on triangles, max(x, y) on squares."""
        if label == CENTER:
            return 0
        _, x, y = label
        return x + y if self.triangular else max(x, y)

    def chart_norm(self, x: int, y: int) -> int:
        """The norm of a point of the closed sector (x, y >= 0) in its own chart."""
        return x + y if self.triangular else max(x, y)

    def labels_within(self, radius: int) -> list[Label]:
        """Every vertex of norm <= radius: the centre, then ring by ring, each ring from spoke 0 to spoke k."""
        out: list[Label] = [CENTER]
        for r in range(1, radius + 1):
            ring: list[Label] = []
            for s in range(self.k):
                for x, y in self._ring_points(r):
                    ring.append((s, x, y))
            ring.append((self.k, r, 0))
            out.extend(ring)
        return out

    def _ring_points(self, r: int) -> list[Point]:
        """Points of norm r in one sector chart with x >= 1, y >= 0, from the E_s side to the E_(s+1) side."""
        if self.triangular:
            return [(r - y, y) for y in range(r)]
        return [(r, y) for y in range(r + 1)] + [(x, r) for x in range(r - 1, 0, -1)]

    def faces_within(self, radius: int, sectors: Iterable[int] | None = None) -> list[tuple[Label, ...]]:
        """The faces (counter-clockwise label tuples) whose corners all have norm <= radius (of some sectors)."""
        faces: list[tuple[Label, ...]] = []
        for s in range(self.k) if sectors is None else sectors:
            for a in range(radius):
                for b in range(radius):
                    cells: list[tuple[Point, ...]]
                    if self.triangular:
                        cells = [((a, b), (a + 1, b), (a, b + 1)), ((a + 1, b), (a + 1, b + 1), (a, b + 1))]
                    else:
                        cells = [((a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1))]
                    for cell in cells:
                        if all(self.chart_norm(x, y) <= radius for x, y in cell):
                            labels = [self.canonical(s, x, y) for x, y in cell]
                            assert all(lab is not None for lab in labels)
                            faces.append(tuple(labels))  # type: ignore[arg-type]
        return faces

    def reflect(self, label: Label) -> Label:
        """The reflection rho of R_k across the bisector of its boundary sector: spoke i <-> spoke k - i,
        sector s <-> sector k-1-s with (x, y) -> (y, x)."""
        if label == CENTER:
            return label
        s, x, y = label
        if s == self.k:
            return (0, x, 0)
        image = self.canonical(self.k - 1 - s, y, x)
        assert image is not None
        return image

    def spokes(self, label: Label) -> tuple[int, ...]:
        """The spokes (0..k) a label lies on; the centre lies on all of them."""
        if label == CENTER:
            return tuple(range(self.k + 1))
        s, _, y = label
        return (s,) if y == 0 else ()

    def on_boundary(self, label: Label) -> bool:
        """The centre and the points of spokes 0 and k."""
        return label == CENTER or (label[2] == 0 and label[0] in (0, self.k))

    def combination(self, labels: Sequence[Label], numerators: Sequence[int], denominator: int) -> Label:
        """The label of sum(numerators_i * p_i) / denominator, computed in the chart of one non-central label."""
        anchor = next((lab[0] for lab in labels if lab != CENTER), 0)
        if anchor == self.k:
            anchor = self.k - 1
        sx = sy = 0
        for lab, w in zip(labels, numerators, strict=True):
            x, y = self.in_chart(lab, anchor)
            sx += w * x
            sy += w * y
        if sx % denominator or sy % denominator:
            raise ValueError("not a lattice point")
        label = self.canonical(anchor, sx // denominator, sy // denominator)
        if label is None:
            raise ValueError("combination outside the complex")
        return label
