"""A picture of the characteristic map: its control net and a few rings (umlauf2000 Fig. 3.1). Presentation only."""

from __future__ import annotations

import cmath
from pathlib import Path

from rigsub.analysis.boundary.charmap import CharacteristicMap as BoundaryMap
from rigsub.analysis.characteristic import CharacteristicMap
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.subdivision.lattice import UNIT
from rigsub.subdivision.patches import PatchLayout
from rigsub.ui.style import figures, save

SAMPLES = 12


def _to_complex(z: object) -> complex:
    return complex(float(z.real.mid()), float(z.imag.mid()))  # type: ignore[attr-defined]


def _cell_curves(cmap: CharacteristicMap) -> list[list[complex]]:
    """Images of the cell edges and of a few iso-parameter lines of every piece of the segment."""
    curves: list[list[complex]] = []
    ts = [i / SAMPLES for i in range(SAMPLES + 1)]
    for patch in cmap.patches:
        bezier = patch.bezier
        if isinstance(bezier, TriBezier):
            from flint import fmpq

            for a, b in ((0, 1), (1, 2), (2, 0)):
                edge = bezier.edge(a, b)
                curves.append([_to_complex(edge.evaluate(fmpq(round(t * SAMPLES), SAMPLES))) for t in ts])
        else:
            assert isinstance(bezier, TensorBezier)
            from flint import fmpq

            for s in (0, 1, 2, 3, 4):
                fixed = fmpq(s, 4)
                curves.append([_to_complex(bezier.evaluate(fixed, fmpq(round(t * SAMPLES), SAMPLES))) for t in ts])
                curves.append([_to_complex(bezier.evaluate(fmpq(round(t * SAMPLES), SAMPLES), fixed)) for t in ts])
    return curves


def _net_edges(cmap: CharacteristicMap, layout: PatchLayout) -> list[tuple[complex, complex]]:
    points = {p: _to_complex(v) for p, v in cmap.control.items()}
    steps = [(UNIT, 0), (0, UNIT)] + ([(-UNIT, UNIT)] if layout.triangular else [])
    edges = []
    for (x, y), z in points.items():
        for dx, dy in steps:
            other = points.get((x + dx, y + dy))
            if other is not None:
                edges.append((z, other))
    return edges


def plot_characteristic_map(
    cmap: CharacteristicMap, layout: PatchLayout, path: Path, title: str, rings: int = 4
) -> Path:
    """Write an image (format by the suffix of ``path``: .png, .svg or .pdf) of the control net of segment 0 (red)
    with its n − 1 rotations (grey), and ``rings`` rings of the map: ring m is the normalised segment's image scaled
    by λ^m (umlauf2000 Fig. 3.1), segment 0 orange, its rotations blue."""
    n = cmap.valence
    lam = float(cmap.eigenvalue.mid())
    rotations = [cmath.exp(2j * cmath.pi * k / n) for k in range(n)]
    with figures() as plt:
        fig, (left, right) = plt.subplots(1, 2, figsize=(11, 5.6), layout="constrained")
        for a, b in _net_edges(cmap, layout):
            for k, w in enumerate(rotations):
                colour, width, layer = ("tab:red", 0.9, 3) if k == 0 else ("0.6", 0.6, 2)
                left.plot(
                    [(a * w).real, (b * w).real], [(a * w).imag, (b * w).imag], color=colour, lw=width, zorder=layer
                )
        for z in cmap.control.values():
            c = _to_complex(z)
            left.plot([c.real], [c.imag], "o", color="tab:red", ms=2.5, zorder=4)
        left.set_title(f"control net of segment 0 (red) and its {n - 1} rotations (grey)")
        curves = _cell_curves(cmap)
        for m in range(rings):
            scale = lam**m
            for k, w in enumerate(rotations):
                for curve in curves:
                    xs = [(z * w * scale).real for z in curve]
                    ys = [(z * w * scale).imag for z in curve]
                    right.plot(xs, ys, color="tab:blue" if k else "tab:orange", lw=0.5)
        right.set_title(f"{rings} rings of the map, ring m scaled by λᵐ (segment 0 orange)")
        for axis in (left, right):
            axis.set_aspect("equal")
            axis.grid(False)
            axis.axhline(0, color="0.85", lw=0.5)
            axis.axvline(0, color="0.85", lw=0.5)
            axis.set_xlabel("x₁ (dimensionless)")
            axis.set_ylabel("x₂ (dimensionless)")
        fig.suptitle(f"{title}, λ = {lam:.6f}")
        path.parent.mkdir(parents=True, exist_ok=True)
        (written,) = save(fig, path.parent / path.stem, [path.suffix.lower().lstrip(".")])
    return written


def _boundary_curves(cm: BoundaryMap) -> list[list[tuple[float, float]]]:
    """Images (f_a, f_c) of the cell edges of every recorded piece of a boundary vertex's characteristic map."""
    from flint import fmpq

    ts = [fmpq(i, SAMPLES) for i in range(SAMPLES + 1)]
    curves: list[list[tuple[float, float]]] = []
    for patch in cm.patches:
        fa, fc = patch.components
        if isinstance(fa, TriBezier) and isinstance(fc, TriBezier):
            for a, b in ((0, 1), (1, 2), (2, 0)):
                ea, ec = fa.edge(a, b), fc.edge(a, b)
                curves.append([(_real(ea.evaluate(t)), _real(ec.evaluate(t))) for t in ts])
        else:
            assert isinstance(fa, TensorBezier) and isinstance(fc, TensorBezier)
            for s in (0, 1):
                fixed = fmpq(s)
                curves.append([(_real(fa.evaluate(fixed, t)), _real(fc.evaluate(fixed, t))) for t in ts])
                curves.append([(_real(fa.evaluate(t, fixed)), _real(fc.evaluate(t, fixed))) for t in ts])
    return curves


def _real(z: object) -> float:
    real = getattr(z, "real", z)
    return float(real.mid())  # type: ignore[attr-defined]


def plot_boundary_map(cm: BoundaryMap, scaling: tuple[float, float], path: Path, title: str, rings: int = 4) -> Path:
    """Write an image of ``rings`` rings of a boundary vertex's dominant characteristic map Phi = (f_a, f_c)
    (biermann-grundel-zorin2015 Def. 4.1): the recorded pieces (orange), their mirror images D Phi (blue), each ring
    scaled by T = diag(lambda_a, lambda_c) (``scaling``); a half disk for a smooth boundary, a quarter or three
    quarters of a disk at a corner."""
    pa, pc = cm.parities
    curves = _boundary_curves(cm)
    with figures() as plt:
        fig, axis = plt.subplots(figsize=(7, 7), layout="constrained")
        for m in range(rings):
            sa, sc = scaling[0] ** m, scaling[1] ** m
            for mirror, colour in ((False, "tab:orange"), (True, "tab:blue")):
                da, dc = (pa, pc) if mirror else (1, 1)
                for curve in curves:
                    axis.plot([da * sa * x for x, _ in curve], [dc * sc * y for _, y in curve], color=colour, lw=0.5)
        axis.set_title(
            f"{rings} rings of (f_a, f_c), ring m scaled by diag(λ_a, λ_c)ᵐ (recorded pieces orange, "
            "mirror images blue)"
        )
        axis.set_aspect("equal")
        axis.grid(False)
        axis.axhline(0, color="0.85", lw=0.5)
        axis.axvline(0, color="0.85", lw=0.5)
        axis.set_xlabel("f_a (dimensionless)")
        axis.set_ylabel("f_c (dimensionless)")
        fig.suptitle(title)
        path.parent.mkdir(parents=True, exist_ok=True)
        (written,) = save(fig, path.parent / path.stem, [path.suffix.lower().lstrip(".")])
    return written
