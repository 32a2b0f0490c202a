"""The subdivision matrix builder against hand-derived entries, the regular spline masks and the papers' blocks."""

from __future__ import annotations

import dataclasses
import itertools

import pytest
from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, CyclotomicField, simplify
from rigsub.exact.eigen import certified_spectrum
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import SchemeError
from rigsub.schemes import get_scheme
from rigsub.schemes.loop import loop_alpha
from rigsub.subdivision.fourier import dihedral_real_block, fourier_block, sector_symbol, symbol_spectrum
from rigsub.subdivision.lattice import CENTER, UNIT
from rigsub.subdivision.matrix import build_subdivision_matrix, check_structure
from rigsub.subdivision.rules import stencils

q = fmpq


def lab(s: int, x: int, y: int) -> tuple[int, int, int]:
    return (s, x * UNIT, y * UNIT)


def matrix_of(name: str, n: int, **params: str):
    return build_subdivision_matrix(get_scheme(name, params).rules(n))


def row_of(matrix, label) -> dict:
    return {matrix.labels[j]: w for j, w in matrix.rows[matrix.index[label]].items()}


@pytest.mark.parametrize(
    ("name", "per_sector", "center"), [("loop", 6, 1), ("catmull-clark", 12, 1), ("midpoint", 6, 1)]
)
def test_matrix_sizes(name: str, per_sector: int, center: int) -> None:
    for n in (3, 4, 5, 9):
        assert matrix_of(name, n).size == per_sector * n + center


def test_loop_valence_3_entries_by_hand() -> None:
    # umlauf2000 Fig. 5.1: centre 7/16 + 3 * 3/16 (alpha(3) = 3/8 + (3/8 - 1/8)^2 = 7/16)
    S = matrix_of("loop", 3)
    assert row_of(S, CENTER) == {
        CENTER: q(7, 16),
        lab(0, 1, 0): q(3, 16),
        lab(1, 1, 0): q(3, 16),
        lab(2, 1, 0): q(3, 16),
    }
    # spoke midpoint: 3/8 (centre + endpoint) + 1/8 (two ring-1 neighbours)
    assert row_of(S, lab(0, 1, 0)) == {
        CENTER: q(3, 8),
        lab(0, 1, 0): q(3, 8),
        lab(1, 1, 0): q(1, 8),
        lab(2, 1, 0): q(1, 8),
    }
    # new vertex at (2,0): the regular vertex rule at the old (1,0): 5/8 and 1/16 for each of its six neighbours
    six = [CENTER, lab(0, 2, 0), lab(0, 1, 1), lab(1, 1, 0), lab(2, 1, 1), lab(2, 1, 0)]
    assert row_of(S, lab(0, 2, 0)) == {lab(0, 1, 0): q(5, 8), **{v: q(1, 16) for v in six}}
    # edge (1,0)-(0,1): endpoints 3/8, opposite vertices centre and (1,1)
    assert row_of(S, lab(0, 1, 1)) == {
        lab(0, 1, 0): q(3, 8),
        lab(1, 1, 0): q(3, 8),
        CENTER: q(1, 8),
        lab(0, 1, 1): q(1, 8),
    }


def test_loop_valence_4_centre_is_exact_cyclotomic() -> None:
    S = matrix_of("loop", 4)
    alpha = q(3, 8) + (q(3, 8)) ** 2  # cos(pi/2) = 0
    assert row_of(S, CENTER) == {CENTER: alpha, **{lab(k, 1, 0): (1 - alpha) / 4 for k in range(4)}}
    S7 = matrix_of("loop", 7)
    centre = row_of(S7, CENTER)[CENTER]
    assert isinstance(centre, Cyclo) and centre == loop_alpha(7)


def test_catmull_clark_valence_3_and_4_entries_by_hand() -> None:
    S = matrix_of("catmull-clark", 3)
    beta, gamma = q(3, 18), q(1, 36)
    expected = {CENTER: 1 - 3 * beta - 3 * gamma}
    expected.update({lab(k, 1, 0): beta for k in range(3)})
    expected.update({lab(k, 1, 1): gamma for k in range(3)})
    assert row_of(S, CENTER) == expected
    S = matrix_of("catmull-clark", 4)
    # spoke point: 3/8 centre and endpoint, 1/16 for the far corners of the two adjacent faces
    assert row_of(S, lab(0, 1, 0)) == {
        CENTER: q(3, 8),
        lab(0, 1, 0): q(3, 8),
        lab(0, 1, 1): q(1, 16),
        lab(1, 1, 0): q(1, 16),
        lab(3, 1, 1): q(1, 16),
        lab(3, 1, 0): q(1, 16),
    }
    # face point of a central face: the average of its corners
    assert row_of(S, lab(0, 1, 1)) == {
        CENTER: q(1, 4),
        lab(0, 1, 0): q(1, 4),
        lab(0, 1, 1): q(1, 4),
        lab(1, 1, 0): q(1, 4),
    }
    assert row_of(S, CENTER) == {
        CENTER: q(9, 16),
        **{lab(k, 1, 0): q(3, 32) for k in range(4)},
        **{lab(k, 1, 1): q(1, 64) for k in range(4)},
    }


def _box_spline_mask(directions: list[tuple[int, int]]) -> dict[tuple[int, int], fmpq]:
    """Refinement mask 4 * prod (1 + z^xi)/2 of a bivariate box spline (independent of rigsub)."""
    mask = {(0, 0): q(4)}
    for d in directions:
        new: dict[tuple[int, int], fmpq] = {}
        for (a, b), c in mask.items():
            for shift in ((0, 0), d):
                key = (a + shift[0], b + shift[1])
                new[key] = new.get(key, q(0)) + c / 2
        mask = new
    return mask


def _global(label, rotation) -> tuple[int, int]:
    if label == CENTER:
        return (0, 0)
    s, x, y = label
    v = (x // UNIT, y // UNIT)
    for _ in range(s):
        v = (rotation[0][0] * v[0] + rotation[0][1] * v[1], rotation[1][0] * v[0] + rotation[1][1] * v[1])
    return v


@pytest.mark.parametrize(
    ("name", "n", "directions", "rotation"),
    [
        ("loop", 6, [(1, 0), (1, 0), (0, 1), (0, 1), (-1, 1), (-1, 1)], ((0, -1), (1, 1))),
        ("catmull-clark", 4, [(1, 0)] * 4 + [(0, 1)] * 4, ((0, -1), (1, 0))),
    ],
)
def test_regular_valence_reproduces_the_spline_masks(name, n, directions, rotation) -> None:
    mask = _box_spline_mask(directions)
    xs = [a for a, _ in mask]
    ys = [b for _, b in mask]
    centre = ((min(xs) + max(xs)) // 2, (min(ys) + max(ys)) // 2)
    S = matrix_of(name, n)
    coords = {lab_: _global(lab_, rotation) for lab_ in S.labels}
    for label in S.labels:
        target = coords[label]
        expected = {}
        for old, g in coords.items():
            key = (target[0] - 2 * g[0] + centre[0], target[1] - 2 * g[1] + centre[1])
            if key in mask:
                expected[old] = mask[key]
        assert row_of(S, label) == expected, label


def _paper_loop_block(n: int, j: int, alpha) -> list[list]:
    """umlauf2000 §5: the printed blocks A^_0 and A^_j (their convention is the conjugate of ours)."""
    F = CyclotomicField.of(n)
    w = F.zeta(-j)  # the paper's omega_n^j is our conj(omega^j)
    wb = F.zeta(j)
    c = F.cos2pi(j)
    if j == 0:
        return [
            [alpha, 1 - alpha, 0, 0, 0, 0, 0],
            [q(3, 8), q(5, 8), 0, 0, 0, 0, 0],
            [q(1, 16), q(3, 4), q(1, 16), q(1, 8), 0, 0, 0],
            [q(1, 8), q(3, 4), 0, q(1, 8), 0, 0, 0],
            [0, q(3, 8), q(3, 8), q(1, 4), 0, 0, 0],
            [0, q(1, 2), q(1, 8), q(3, 8), 0, 0, 0],
            [0, q(1, 2), q(1, 8), q(3, 8), 0, 0, 0],
        ]
    return [
        [q(3, 8) + c / 4, 0, 0, 0, 0, 0],
        [q(5, 8) + c / 8, q(1, 16), q(1, 16) + w / 16, 0, 0, 0],
        [q(3, 8) + 3 * wb / 8, 0, q(1, 8), 0, 0, 0],
        [q(3, 8), q(3, 8), q(1, 8) + w / 8, 0, 0, 0],
        [q(3, 8) + wb / 8, q(1, 8), q(3, 8), 0, 0, 0],
        [q(1, 8) + 3 * wb / 8, wb / 8, q(3, 8), 0, 0, 0],
    ]


def _paper_midpoint_block(n: int, i: int) -> list[list]:
    """umlauf2003 §3: the printed Fourier blocks (times 18), in its own convention (equal to ours)."""
    F = CyclotomicField.of(n)
    d = 1 if i == 0 else 0
    w, wm, c = F.zeta(i), F.zeta(-i), F.cos2pi(i)
    rows = [
        [7 * d, 7 + 4 * c, 0, 0, 0, 0, 0],
        [d, 12 + 2 * c, 1, 1 + wm, 0, 0, 0],
        [2 * d, 7 + 7 * w, 0, 2, 0, 0, 0],
        [0, 7, 7, 2 + 2 * wm, 0, 0, 0],
        [0, 7 + 2 * w, 2, 7, 0, 0, 0],
        [0, 2 + 7 * w, 2 * w, 7, 0, 0, 0],
    ]
    rows = [[12, 6, 0, 0, 0, 0, 0], *rows] if i == 0 else [r[1:] for r in rows]
    return [[simplify(fmpq(1, 18) * x) for x in r] for r in rows]


def _assert_same(block, reference) -> None:
    for r, row in enumerate(reference):
        for c_, value in enumerate(row):
            assert simplify(block.entry(r, c_) - value) == 0, (r, c_)


@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 8, 12])
def test_fourier_blocks_match_umlauf2000(n: int) -> None:
    S = matrix_of("loop", n)
    for j in range(n):
        _assert_same(fourier_block(S, j), _paper_loop_block(n, j, loop_alpha(n)))


@pytest.mark.parametrize("n", [3, 4, 5, 7, 10])
def test_fourier_blocks_match_umlauf2003_midpoint(n: int) -> None:
    S = matrix_of("midpoint", n)
    for i in range(n):
        _assert_same(fourier_block(S, i), _paper_midpoint_block(n, i))


def test_conjugate_blocks() -> None:
    S = matrix_of("catmull-clark", 7)
    for j in range(1, 7):
        a, b = fourier_block(S, j), fourier_block(S, 7 - j)
        for r, c_ in itertools.product(range(a.size), repeat=2):
            x, y = a.entry(r, c_), b.entry(r, c_)
            assert simplify((x.conjugate() if isinstance(x, Cyclo) else x) - y) == 0


def _embed(x, big):
    if not isinstance(x, Cyclo):
        return x
    ratio = big.order // x.field.order
    return simplify(big.from_exponents({ratio * e: c for e, c in enumerate(x.poly.coeffs())}))


@pytest.mark.parametrize(("name", "n"), [("loop", 5), ("catmull-clark", 5), ("midpoint", 4), ("loop", 6)])
def test_dihedral_real_blocks_are_real_and_similar(name: str, n: int) -> None:
    S = matrix_of(name, n)
    big = CyclotomicField.of(4 * n)
    for j in range(n):
        real = dihedral_real_block(S, j)
        assert all(not isinstance(v, Cyclo) or v.is_real() for row in real.rows for v in row.values())
        p_real = real.charpoly()
        p_block = fourier_block(S, j).charpoly()
        assert p_real.degree == p_block.degree
        for a, b in zip(p_real.coeffs, p_block.coeffs, strict=True):
            assert simplify(_embed(a, big) - _embed(b, big)) == 0


@pytest.mark.parametrize(("name", "n"), [("loop", 10), ("catmull-clark", 8), ("catmull-clark", 12), ("midpoint", 9)])
def test_symbol_route_agrees_with_exact_route(name: str, n: int) -> None:
    S = matrix_of(name, n)
    family = symbol_spectrum(sector_symbol(S))
    with precision(128):
        for j in range(1, n):
            exact = certified_spectrum(fourier_block(S, j))
            if family.is_exceptional(n, j):
                continue
            fast = family.eigenvalues_at(n, j)
            assert sum(e.multiplicity for e in fast) == sum(e.multiplicity for e in exact)
            for e in fast:
                partners = [x for x in exact if x.ball.overlaps(e.ball)]
                assert len(partners) == 1 and partners[0].multiplicity == e.multiplicity


def test_exceptional_orders_are_the_collisions() -> None:
    assert symbol_spectrum(sector_symbol(matrix_of("loop", 5))).exceptional_orders == {2}
    assert symbol_spectrum(sector_symbol(matrix_of("catmull-clark", 5))).exceptional_orders == {2, 4}


def test_non_affine_rules_are_rejected() -> None:
    rules = get_scheme("loop").rules(5)
    table = rules.regular_table()
    table["edge"] = {"endpoint": q(3, 8), "wing": q(1, 4)}
    broken = dataclasses.replace(rules, regular=stencils(table))
    with pytest.raises(SchemeError, match="sums to"):
        build_subdivision_matrix(broken)


def test_broken_symmetry_is_rejected() -> None:
    S = matrix_of("loop", 5)
    rows = [dict(r) for r in S.sector_rows]
    i = S.sector_labels.index((2 * UNIT, 0))
    rows[i][lab(0, 1, 1)] = rows[i][lab(0, 1, 1)] + q(1, 100)
    rows[i][lab(0, 2, 0)] = rows[i][lab(0, 2, 0)] - q(1, 100)
    with pytest.raises(SchemeError, match="commute with the reflection"):
        check_structure(dataclasses.replace(S, sector_rows=tuple(rows)))
    assert S.centre_row is not None
    centre = dict(S.centre_row)
    centre[lab(0, 1, 0)] = centre[lab(0, 1, 0)] + q(1, 100)
    centre[lab(1, 1, 0)] = centre[lab(1, 1, 0)] - q(1, 100)
    with pytest.raises(SchemeError, match="commute with the rotation"):
        check_structure(dataclasses.replace(S, centre_row=centre))


def test_charpoly_of_block_zero_has_root_one() -> None:
    S = matrix_of("midpoint", 6)
    p = fourier_block(S, 0).charpoly()
    assert p.evaluate(q(1)) == 0


@pytest.mark.parametrize("n", [3, 5, 7, 8])
def test_irrational_sector_weights_blocks_are_the_term_by_term_mode_sums(n: int) -> None:
    """Doo-Sabin's n-gon weights lie in Q(zeta_n): every entry of S^_j equals sum_k S[(0,p),(k,q)] zeta_n^(jk)
    computed product by product (each reduced), whatever order the block's own sum reduces in."""
    S = matrix_of("doo-sabin", n)
    field = CyclotomicField.of(n)
    position = {p: i for i, p in enumerate(S.sector_labels)}
    assert (n != 3) == any(isinstance(w, Cyclo) for row in S.sector_rows for w in row.values())  # cos(2pi/3) = -1/2
    for j in range(n):
        block = fourier_block(S, j)
        offset = 1 if S.has_center and j == 0 else 0
        reference: dict[tuple[int, int], object] = {}
        for p, row in enumerate(S.sector_rows):
            for label, w in row.items():
                if label == CENTER:
                    continue
                key = (p + offset, position[(label[1], label[2])] + offset)
                reference[key] = reference.get(key, fmpq(0)) + w * field.zeta(j * label[0])
        for (r, c_), value in reference.items():
            assert simplify(block.entry(r, c_) - value) == 0, (j, r, c_)
