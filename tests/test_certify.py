"""C1 certificates: Loop, Warren and Catmull–Clark for n = 3..40, and negative controls that must not certify."""

from __future__ import annotations

import json

import mpmath
import pytest
from flint import acb_mat, fmpq

from rigsub import certify
from rigsub.analysis.blocks import block_spectra
from rigsub.api import check
from rigsub.cli import main
from rigsub.exact.cyclotomic import Cyclo
from rigsub.exact.eigen import eigenvector_enclosure
from rigsub.kernel.balls import precision
from rigsub.schemes import get_scheme
from rigsub.schemes.tuned import ReplaceEigenvalue, SwapRoots, Tuned
from rigsub.subdivision.lattice import UNIT
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.symmetry.rotation import RotationSymmetry

VALENCES = range(3, 41)


@pytest.mark.parametrize("name", ["loop", "loop-warren", "catmull-clark"])
def test_box_spline_schemes_are_certified_for_n_3_to_40(name: str) -> None:
    for n in VALENCES:
        r = certify(name, n)
        assert r.verdict == "certified", (n, r.reason)
        assert r.checks["regularity"].verdict == "certified"
        methods = {k: v.verdict for k, v in r.injectivity_methods.items()}
        # the two injectivity methods never contradict each other; Zorin's index certifies every valence
        assert methods["winding"] == "certified"
        assert "refuted" not in methods.values()
        if name.startswith("loop") and n == 3:
            # at n = 3, Y_v vanishes identically on the edge v = 0 of the normalised segment (zero to 1e-300),
            # so the strict positivity of umlauf2000 Cor. 4.3 cannot hold there
            assert methods["cor-4.3"] == "inconclusive"
        else:
            assert methods["cor-4.3"] == "certified", (n, r.injectivity_methods["cor-4.3"].reason)
        report = check(r.certificate)
        assert report.ok, (n, report.reasons)


def test_ball_blocks_from_the_symbol_hold_the_exact_blocks() -> None:
    """The map stage's ball block (the sector symbol evaluated at zeta_n^j, O(1) per entry) encloses the exact
    block: every entry's ball holds the exact entry, an element of Q(zeta_n) evaluated independently with mpmath at
    50 digits (sum of p_k zeta_n^k over its polynomial's coefficients), for Loop, Catmull-Clark and Doo-Sabin (whose
    symbol is corrected at the n-gon rule's frequencies)."""
    mpmath.mp.dps = 50
    for name in ("loop", "catmull-clark", "doo-sabin"):
        for n in (3, 5, 8, 13, 40):
            symmetry = RotationSymmetry(build_subdivision_matrix(get_scheme(name).rules(n)))
            zeta = mpmath.exp(2j * mpmath.pi / n)
            for j in (0, 1, 2):
                exact = symmetry.exact_block(j)
                with precision(128):
                    balls = symmetry.ball_block(j)
                assert balls.nrows() == exact.size
                for a in range(exact.size):
                    for b in range(exact.size):
                        entry = exact.entry(a, b)
                        if isinstance(entry, Cyclo):
                            coeffs = entry.poly.coeffs()
                            value = sum(mpmath.mpf(int(c.p)) / int(c.q) * zeta**k for k, c in enumerate(coeffs))
                        else:
                            value = mpmath.mpf(int(entry.p)) / int(entry.q)
                        ball = balls[a, b]
                        for part, target in ((ball.real, mpmath.re(value)), (ball.imag, mpmath.im(value))):
                            mid, rad = mpmath.mpf(part.mid().str(40, radius=False)), mpmath.mpf(float(part.rad()))
                            assert abs(mid - target) <= rad + mpmath.mpf(10) ** -35, (name, n, j, a, b)
                            assert rad < 1e-30


def test_eigenvector_enclosure_is_an_eigenvector_and_tight() -> None:
    for name, n in (("loop", 7), ("catmull-clark", 9)):
        matrix = build_subdivision_matrix(get_scheme(name).rules(n))
        with precision(128):
            spectra = block_spectra(RotationSymmetry(matrix))
            block = spectra.exact_block(1)
            lam = max(spectra.spectra[1], key=lambda e: abs(e.ball).mid())
            vector = eigenvector_enclosure(block.ball_matrix(), lam.ball, 0)
            assert vector is not None
            column = acb_mat([[v] for v in vector])
            residual = block.ball_matrix() * column - lam.ball * column
            for i in range(block.size):
                assert residual[i, 0].contains(0)
                assert max(vector[i].real.rad(), vector[i].imag.rad()) < 1e-25


def test_normalised_segment_is_symmetric_about_the_first_axis() -> None:
    for name, n in (("loop", 5), ("catmull-clark", 7), ("loop", 11)):
        cmap = certify(name, n).proofs.cmap  # type: ignore[union-attr]
        for (x, y), value in cmap.control.items():
            mirror = cmap.control.get((y, x))
            if mirror is not None:
                assert (value - mirror.conjugate()).contains(0), (x, y)
        bisector = cmap.control[(UNIT, UNIT)]
        assert bisector.imag.contains(0) and bisector.real > 0


def test_regular_valence_gives_an_affine_characteristic_map() -> None:
    # at the regular valence the characteristic map is linear, so its Jacobian is one constant
    for name, n in (("loop", 6), ("catmull-clark", 4)):
        proofs = certify(name, n).proofs
        assert proofs is not None and proofs.cmap is not None
        from rigsub.analysis.regularity import jacobian

        values = []
        for patch in proofs.cmap.patches:
            j = jacobian(patch)
            values.extend(j.coeffs if hasattr(j, "coeffs") and not hasattr(j, "flat") else j.flat())
        reference = values[0]
        assert all((v - reference).contains(0) for v in values)


def test_spectral_failures_are_refuted_by_certify() -> None:
    assert certify("midpoint", 3).verdict == "refuted"
    r = certify("loop", 6, alpha="1")
    assert r.verdict == "refuted" and r.checks["spectrum"].verdict == "refuted"
    assert check(r.certificate).ok


@pytest.mark.parametrize(("lam", "n"), [("9/10", 3), ("19/20", 3), ("19/20", 4), ("19/20", 5)])
def test_doo_sabin_with_a_large_subdominant_eigenvalue_is_not_regular(lam: str, n: int) -> None:
    # Doo-Sabin's n-gon rule with eigenvalue lambda in blocks 1, n-1 (all other rules regular): for lambda close
    # to 1 the ring is pulled so far outwards that the first segment folds over: its Jacobian changes sign between
    # the corner (1, 0) and the bisector point (1, 1). A rigorous witness: two points of opposite proved sign.
    r = certify("doo-sabin", n, method="all", **{"lambda": lam})
    assert r.verdict == "refuted"
    assert r.checks["spectrum"].verdict == "certified"
    assert r.checks["regularity"].verdict == "refuted"
    assert "changes sign" in r.reason
    witnesses = r.proofs.regularity.witnesses  # type: ignore[union-attr]
    signs = {int(w.value > 0) - int(w.value < 0) for _, w in witnesses}
    assert signs == {1, -1}
    assert r.injectivity_methods["cones"].verdict == "inconclusive"
    report = check(r.certificate)
    assert report.ok and report.verdict == "refuted", report.reasons


@pytest.mark.parametrize("n", [6, 7, 9])
def test_doo_sabin_family_recovers_for_larger_valences(n: int) -> None:
    assert certify("doo-sabin", n, **{"lambda": "9/10"}).verdict == "certified"


@pytest.mark.parametrize(
    ("base", "change", "n"),
    [
        ("catmull-clark", SwapRoots(1, (1, 0)), 5),
        ("loop", ReplaceEigenvalue(1, fmpq(1, 16), fmpq(7, 10)), 5),
        ("loop", ReplaceEigenvalue(1, fmpq(1, 8), fmpq(7, 10)), 6),
    ],
)
def test_tuning_that_makes_another_eigenvector_subdominant_is_not_analysed(base: str, change: object, n: int) -> None:
    # Procedure 6.4 keeps eigenvectors but changes the rows of ring-2 and ring-3 points. When the new subdominant
    # eigenvalue is one the tuning introduced, the untuned (regular) rows around the ring do not refine its
    # eigenvector, so the regular-part map of that eigenvector is not the scheme's characteristic map: no method
    # may certify or refute through it.
    tuned = Tuned(get_scheme(base), [change])  # type: ignore[list-item]
    r = certify(tuned, n)
    assert r.verdict == "inconclusive"
    assert "put into block 1 by tuning" in r.reason
    assert r.proofs.cmap is None and r.proofs.cones is None  # type: ignore[union-attr]
    report = check(r.certificate)
    assert report.ok and report.verdict == "inconclusive"


def test_tuning_that_keeps_lambda_keeps_the_certificate() -> None:
    # replacing a smaller eigenvalue of block 1 keeps lambda and its eigenvector: the map is Loop's
    tuned = Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), fmpq(1, 10))])
    r = certify(tuned, 6)
    assert r.verdict == "certified"
    assert abs(r.spectrum.lambda_ball - 0.5) < 1e-30
    assert check(r.certificate).ok


def test_certify_and_check_commands(tmp_path, capsys) -> None:
    out = tmp_path / "certs"
    argv = ["certify", "catmull-clark", "-n", "3..5", "--method", "all", "--out", str(out), "--json"]
    code = main([*argv, "--progress", "never"])
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert code == 0 and [d["valence"] for d in lines] == [3, 4, 5]
    for d in lines:
        assert set(d["checks"]) == {"spectrum", "regularity", "injectivity"}
        assert d["checks"]["regularity"]["method"].split(" + ")[0] == "bezier-jacobian"
        assert {"cor-4.3", "winding", "cones"} <= set(d["checks"]["injectivity"]["methods"])
        assert (out / d["certificate"].split("/")[-1]).exists()
    assert main(["check", str(out), "--progress", "never"]) == 0
    assert "re-derived" in capsys.readouterr().out
    assert main(["certify", "midpoint", "-n", "3", "--out", str(out)]) == 1
    assert main(["certify", "midpoint", "-n", "5", "--no-certificates"]) == 0
    assert main(["certify", "midpoint", "-n", "5", "--method", "bezier", "--no-certificates"]) == 3
    assert main(["check", str(tmp_path / "missing")]) == 2
