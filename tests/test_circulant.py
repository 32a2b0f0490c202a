"""n-gon rules in frequency form (Doo–Sabin): the Fourier blocks from the compact form against the dense DFT and
against the closed-form eigenvalues 1, lambda, mu (mpmath); certificates unchanged in meaning; the checker's own
derivation, its bounds and its rejection of tampered fields; a negative control."""

from __future__ import annotations

import contextlib
import dataclasses
import json

import mpmath
import pytest
from flint import fmpq
from forging import accepted, definition_of, genuine, rehash, rejected

import rigsub
from rigsub import certify
from rigsub.certificate.binding import bind_to_scheme
from rigsub.certificate.definition import scheme_definition
from rigsub.check.circulant import NgonRule
from rigsub.exact.cyclotomic import Cyclo
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import RigsubError, SchemaError, SchemeError
from rigsub.kernel.model import Circulant as RecordedCirculant
from rigsub.kernel.model import read_certificate
from rigsub.schemes import get_scheme
from rigsub.schemes.doo_sabin import doo_sabin_rule
from rigsub.schemes.file import FileScheme, read_spec
from rigsub.subdivision.circulant import CirculantRule
from rigsub.subdivision.fourier import fourier_block, sector_family
from rigsub.subdivision.matrix import build_subdivision_matrix

DENSE_DOO_SABIN = """
name = "dense-doo-sabin"
lattice = "quad"
refinement = "dual"

[parameters]
lambda = "1/2"
mu = "1/4"

[regular]
face = { corner = "9/16", adjacent = "3/16", opposite = "1/16" }

[extraordinary.ngon]
corner = { default = "(1 - mu + 2*(lambda - mu)*cos(2*pi*j/n))/n", "j=0" = "(1 - mu + 2*(lambda - mu))/n + mu" }
"""
"""Doo–Sabin as its scheme file stated it before the frequency form: the n weights as expressions (the dense path:
no circulant part, every block an n-term sum in Q(zeta_n))."""


def _dense_scheme(**params: str) -> FileScheme:
    return FileScheme(read_spec(DENSE_DOO_SABIN), params or None)


def _closed_form_transform(n: int, j: int, lam: mpmath.mpf, mu: mpmath.mpf) -> mpmath.mpc:
    """sum_m alpha_m exp(2 pi i j m / n) of alpha_m = (1 - mu + 2 (lam - mu) cos(2 pi m/n))/n + mu [m = 0]."""
    total = mpmath.mpc(0)
    for m in range(n):
        alpha = (1 - mu + 2 * (lam - mu) * mpmath.cos(2 * mpmath.pi * m / n)) / n + (mu if m == 0 else 0)
        total += alpha * mpmath.expj(2 * mpmath.pi * j * m / n)
    return total


@pytest.mark.parametrize(("lam", "mu"), [(fmpq(1, 2), fmpq(1, 4)), (fmpq(1, 3), fmpq(1, 9))])
def test_the_transform_is_the_closed_form_eigenvalues(lam: fmpq, mu: fmpq) -> None:
    rule = doo_sabin_rule(lam, mu)
    with mpmath.workdps(50):
        lam_mp, mu_mp = mpmath.mpf(int(lam.p)) / int(lam.q), mpmath.mpf(int(mu.p)) / int(mu.q)
        for n in [*range(3, 13), 50, 97]:
            for j in range(n):
                expected = fmpq(1) if j == 0 else lam if j in (1, n - 1) else mu
                assert rule.transform(n, j) == expected, (n, j)
                reference = _closed_form_transform(n, j, lam_mp, mu_mp)
                assert abs(reference - mpmath.mpf(int(expected.p)) / int(expected.q)) < mpmath.mpf(10) ** -40


def test_weights_are_the_closed_form_weights() -> None:
    """Doo and Sabin's alpha_0 = 1/4 + 5/(4n), alpha_m = (3 + 2 cos(2 pi m/n))/(4n), exactly and in mpmath."""
    with mpmath.workdps(40), precision(200):
        for n in (3, 4, 5, 8, 13):
            for m, w in enumerate(doo_sabin_rule().weights(n)):
                reference = (3 + 2 * mpmath.cos(2 * mpmath.pi * m / n)) / (4 * n) + (mpmath.mpf(1) / 4 if m == 0 else 0)
                if isinstance(w, Cyclo):
                    value = mpmath.mpf(w.ball().real.mid().str(35, radius=False))
                    assert w.ball().imag.contains(0) and w.is_real()
                else:
                    value = mpmath.mpf(int(w.p)) / int(w.q)
                assert abs(value - reference) < mpmath.mpf(10) ** -30, (n, m)
    assert doo_sabin_rule().weights(4) == (fmpq(9, 16), fmpq(3, 16), fmpq(1, 16), fmpq(3, 16))  # the regular rule


@pytest.mark.parametrize("n", [*range(3, 13), 50, 97, 200])
def test_blocks_from_the_frequency_form_are_the_dense_dft(n: int) -> None:
    matrix = build_subdivision_matrix(get_scheme("doo-sabin").rules(n))
    dense = dataclasses.replace(matrix, circulant=())  # every block entry the n-term sum of the dense weights
    family = sector_family(matrix)
    assert family is not None and family.circulant
    blocks = range(n) if n <= 12 else sorted({0, 1, 2, 3, n // 2, n - 2, n - 1})
    for j in blocks:
        fast, reference = fourier_block(matrix, j, family), fourier_block(dense, j)
        assert fast.rows == reference.rows, (n, j)
        assert fourier_block(matrix, j).rows == reference.rows  # the dense-row path with the rule's transform


def test_only_the_rules_frequencies_depart_from_the_symbol() -> None:
    n = 7
    family = sector_family(build_subdivision_matrix(get_scheme("doo-sabin").rules(n)))
    assert family is not None
    departing = {j for j in range(n) if family.symbol_at(n, j) is not family.symbol}
    assert departing == {0, 1, 6}
    assert family.symbol_at(n, 1) == family.symbol_at(n, 6) == family.symbol_at(9, 8)  # lambda: every valence
    wide = CirculantRule(fmpq(1, 5), (fmpq(1, 5), fmpq(0), fmpq(1, 10)))
    assert [j for j in range(9) if wide.transform(9, j) != wide.fixed] == [0, 2, 7]
    assert wide.transform(4, 2) == fmpq(1, 5) + 2 * fmpq(1, 10)  # +-2 coincide modulo 4: both terms count


@pytest.mark.parametrize("n", [*range(3, 13), 64])
def test_the_checkers_own_derivation_agrees(n: int) -> None:
    """The checker's folded exponents against the producer's transform; its dense weights against the producer's
    (the same canonical polynomials in zeta_n) and, summed as a DFT in its own numbers, against its entries."""
    rule = doo_sabin_rule(fmpq(1, 3), fmpq(1, 9))
    mine = NgonRule(RecordedCirculant((3, 3), rule.fixed, rule.cosines), n, (0, 3, 3), "here")
    producer = rule.weights(n)
    for m in range(n):
        w = mine.weight(m)
        expected = producer[m]
        coefficients = expected.poly.coeffs() if isinstance(expected, Cyclo) else [expected]
        assert list(w.poly.coeffs()) == [fmpq(c) for c in coefficients], (n, m)
    for j in range(n) if n <= 12 else (0, 1, 2, n // 2):
        assert mine.entry(j) == rule.transform(n, j)
        assert mine.departs(j) == (j % n in {0, 1, n - 1})
        from rigsub.check.numbers import Num

        dft = Num.monomial_sum([(mine.weight(m), j * m) for m in range(n)], n)
        assert dft == Num.rational(mine.entry(j)), (n, j)


def _summary(data: dict) -> dict:
    spectrum = data["spectrum"]
    keep = ("verdict", "lambda_blocks", "mu_blocks", "curvature", "p_star", "subdominance", "mu_defective")
    blocks = [[(e["exact"], e["multiplicity"]) for e in b["eigenvalues"]] for b in spectrum["blocks"]]
    claim = data["claim"]
    return {
        **{k: spectrum[k] for k in keep},
        "blocks": blocks,
        "claim": (claim["verdict"], {k: v["verdict"] for k, v in claim["checks"].items()}, claim["routes"]),
    }


def _inside(inner: dict, outer: dict) -> bool:
    from rigsub.kernel.encoding import read_real_ball

    return bool(read_real_ball(outer, "outer").contains(read_real_ball(inner, "inner")))


def _compare_with_dense(n: int) -> None:
    new = rigsub.certify("doo-sabin", n)
    old = rigsub.certify(_dense_scheme(), n)
    assert new.verdict == old.verdict == "certified", n
    a, b = new.certificate, old.certificate
    assert _summary(a) == _summary(b), n
    for key in ("lambda", "mu"):
        assert _inside(a["spectrum"][key], b["spectrum"][key]), (n, key)
    assert "circulant" in json.dumps(a["scheme"]["definition"]) and "circulant" not in json.dumps(b["scheme"])
    accepted(a, "certified")


@pytest.mark.parametrize("n", [3, 4, 5, 6, 9])
def test_certificates_mean_what_the_dense_rules_gave(n: int) -> None:
    _compare_with_dense(n)


@pytest.mark.slow
def test_certificates_mean_what_the_dense_rules_gave_up_to_60() -> None:
    for n in range(3, 61):
        _compare_with_dense(n)


def test_the_definition_records_the_rule_compactly_and_binds_in_either_form() -> None:
    data = genuine("doo-sabin", 40)
    rows = data["scheme"]["definition"]["extraordinary"]
    assert rows == [
        {"point": [3, 3], "row": [], "circulant": [{"at": [3, 3], "fixed": "1/4", "cosines": ["3/4", "1/4"]}]}
    ]
    assert bind_to_scheme(read_certificate(data)).bound is True
    scheme = get_scheme("doo-sabin")
    dense = scheme_definition(scheme.rules(40), scheme.patch_layout, compact=False)
    from rigsub.kernel.codec import write

    data["scheme"]["definition"] = write(dense)  # as certificates written before the frequency form record it
    rehash(data)
    assert len(data["scheme"]["definition"]["extraordinary"][0]["row"]) == 40
    accepted(data, "certified")
    assert bind_to_scheme(read_certificate(data)).bound is True


def test_definitions_without_circulant_parts_keep_their_json() -> None:
    data = genuine("loop", 5)
    assert "circulant" not in json.dumps(data["scheme"]["definition"])
    assert definition_of(data).sha256() == data["scheme"]["sha256"]
    assert all(row.circulant == () for row in definition_of(data).extraordinary)


def _circulant(data: dict) -> dict:
    return data["scheme"]["definition"]["extraordinary"][0]["circulant"][0]


@pytest.mark.parametrize(
    ("edit", "fragments"),
    [
        (lambda c: c.update(fixed="1/5"), ("does not sum to 1",)),  # 1/5 + 3/4 != 1
        (lambda c: c.update(cosines=["3/4", "1/5"]), ()),  # lambda 1/5: a different spectrum than recorded
        (lambda c: c.update(cosines=["2/3", "1/4"], fixed="1/3"), ()),  # sums to 1, mu 1/3: other eigenvalues
        (lambda c: c.update(cosines=[]), ("circulant[0].cosines",)),
        (lambda c: c.update(cosines=["0"] * 65), ("circulant[0].cosines", "at most 64")),
        (lambda c: c.update(at=[9, 9]), ()),  # a valid definition, other rules: the recorded spectrum fails
        (lambda c: c.update(at=[9, 3]), ("circulant[0].at", "bisector")),
        (lambda c: c.update(at=[99, 99]), ("circulant[0].at",)),
        (lambda c: c.update(fixed=1), ("circulant[0].fixed",)),
        (lambda c: c.update(extra="1"), ("circulant[0].extra",)),
    ],
)
def test_tampered_frequency_form_is_rejected_naming_the_field(edit: object, fragments: tuple[str, ...]) -> None:
    data = genuine("doo-sabin", 7)
    edit(_circulant(data))  # type: ignore[operator]
    with contextlib.suppress(SchemaError):  # a field the codec refuses (no hash to recompute): the checker too
        rehash(data)
    rejected(data, *fragments)


def test_a_circulant_beside_listed_weights_at_its_points_is_rejected() -> None:
    data = genuine("doo-sabin", 7)
    row = data["scheme"]["definition"]["extraordinary"][0]
    row["row"] = [{"at": [3, 3], "sector": 0, "weight": "1/8"}]
    row["circulant"][0]["fixed"] = "1/4"
    rehash(data)
    rejected(data, "circulant[0].at", "lists a weight")


def test_too_many_circulant_parts_are_refused_before_any_work() -> None:
    data = genuine("doo-sabin", 7)
    row = data["scheme"]["definition"]["extraordinary"][0]
    row["circulant"] = [dict(row["circulant"][0]) for _ in range(5)]
    rejected(data, "extraordinary[0].circulant", "at most 4")


def test_the_sha256_binds_the_frequency_form() -> None:
    data = genuine("doo-sabin", 7)
    _circulant(data)["cosines"] = ["3/4", "1/8"]  # other weights under the recorded hash
    rejected(data, "SHA-256")
    data = genuine("doo-sabin", 7)
    _circulant(data)["cosines"] = ["3/4", "1/4", "0"]  # the same weights, another text: refused as non-canonical
    rejected(rehash(data), "cosines ends in a zero coefficient")


@pytest.mark.parametrize(("lam", "mu"), [("1/4", "1/2"), ("1/2", "1/2"), ("1/3", "3/8")])
def test_mu_at_least_lambda_is_never_certified(lam: str, mu: str) -> None:
    """Negative control: with mu >= lambda the subdominant eigenvalue is not lambda alone (umlauf2000 Lemma 3.2)."""
    for n in (4, 5, 8, 50):  # at n = 3 the n-gon has no frequency but 0 and +-1: mu is not an eigenvalue there
        result = rigsub.certify("doo-sabin", n, **{"lambda": lam, "mu": mu})
        assert result.verdict == "refuted", (lam, mu, n, result.verdict)
        if n <= 8:  # at n = 50 a tie of mu with lambda is recorded with 25 witnesses, beyond the schema's 4
            accepted(result.certificate, "refuted")
        forged = json.loads(json.dumps(result.certificate))
        forged["claim"]["verdict"] = "certified"
        rejected(forged)


def test_scheme_files_state_the_ngon_rule_by_its_eigenvalues() -> None:
    exported = FileScheme(read_spec(rigsub.schemes.export.export_scheme("doo-sabin")))
    for n in (3, 7, 40):
        a, b = exported.rules(n), get_scheme("doo-sabin").rules(n)
        assert a.circulant == b.circulant and a.stated == b.stated
        assert a.stated_rows() == _dense_scheme().rules(n).stated_rows()  # the same weights as the dense file


@pytest.mark.parametrize(
    ("ngon", "fragment"),
    [
        ('eigenvalues = { default = "cos(2*pi/n)", "j=0" = "1", "j=1" = "1/2" }', "not rational"),
        ('eigenvalues = { default = "1/4", "j=0" = "1", "j=1" = "j/2" }', "not an expression in j"),
        ('eigenvalues = { default = "1/4", "j=0" = "9/10", "j=1" = "1/2" }', "sum to 9/10"),
        ('eigenvalues = "1/4"\ncorner = "1/4"', "not both"),
    ],
)
def test_bad_eigenvalue_forms_are_refused_naming_the_key(ngon: str, fragment: str) -> None:
    text = DENSE_DOO_SABIN.replace(DENSE_DOO_SABIN.split("[extraordinary.ngon]\n")[1], ngon + "\n")
    with pytest.raises(SchemeError, match=r"extraordinary\.ngon") as err:
        FileScheme(read_spec(text))
    assert fragment in str(err.value)


def test_a_rule_naming_frequency_k_holds_from_valence_2k_plus_1() -> None:
    """'j=2' names the frequencies +-2, distinct from 0 and +-1 only for n > 4: the file loads (its load-time checks
    run at n = 5..10), certifies there, and refuses n = 3, 4 with the valences it accepts."""
    text = DENSE_DOO_SABIN.replace(
        DENSE_DOO_SABIN.split("[extraordinary.ngon]\n")[1],
        'eigenvalues = { default = "1/4", "j=0" = "1", "j=1" = "1/2", "j=2" = "1/8" }\n',
    )
    scheme = FileScheme(read_spec(text))
    assert scheme.minimum_valence == 5 and list(scheme.checked_valences()) == list(range(5, 11))
    for n in (3, 4):
        with pytest.raises(RigsubError, match=f"valence {n} is not allowed .* >= 5"):
            scheme.rules(n)
    rules = scheme.rules(6)
    (part,) = rules.circulant
    assert [part.rule.transform(6, j) for j in range(6)] == [
        1,
        fmpq(1, 2),
        fmpq(1, 8),
        fmpq(1, 4),
        fmpq(1, 8),
        fmpq(1, 2),
    ]
    result = certify(scheme, 6)
    assert result.verdict == "certified" and result.certificate is not None
    accepted(result.certificate, "certified")


def test_a_tuned_definition_with_a_circulant_part_is_refused() -> None:
    data = genuine("doo-sabin", 7)
    data["scheme"]["definition"]["tuning"] = [{"block": 2, "target": ["1"], "image": ["1"]}]
    rehash(data)
    rejected(data, "extraordinary[0].circulant[0]", "tuned definition")


def test_the_checkers_whole_rows_expand_the_rule() -> None:
    """Where the checker needs a whole row (the map stage's regularity tests), it is the rule's n weights."""
    from rigsub.check.neighbourhood import Neighbourhood

    for n in (4, 7):
        space = Neighbourhood(definition_of(genuine("doo-sabin", n)))
        row = space.row((0, 3, 3))
        weights = doo_sabin_rule().weights(n)
        assert sorted(row) == [(m, 3, 3) for m in range(n)]
        for m in range(n):
            expected = weights[m]
            coefficients = expected.poly.coeffs() if isinstance(expected, Cyclo) else [expected]
            assert list(row[(m, 3, 3)].poly.coeffs()) == [fmpq(c) for c in coefficients], (n, m)
        assert space.listed_rows()[(0, 3, 3)] == {}


def test_expanding_a_huge_circulant_row_is_not_decided(monkeypatch: pytest.MonkeyPatch) -> None:
    """A stage that needs the whole row (not its blocks) gets 'not decided' beyond the expansion bound, not a hang."""
    from rigsub.check import neighbourhood
    from rigsub.kernel.errors import Undecided

    space = neighbourhood.Neighbourhood(definition_of(genuine("doo-sabin", 7)))
    monkeypatch.setattr(neighbourhood, "MAX_EXPANDED_WEIGHTS", 7 * 6 - 1)  # n phi(n) = 42 rationals at n = 7
    with pytest.raises(Undecided, match="beyond 41 rationals"):
        space.row((0, 3, 3))
    monkeypatch.setattr(neighbourhood, "MAX_EXPANDED_WEIGHTS", 42)
    assert len(space.row((0, 3, 3))) == 7


@pytest.mark.parametrize("n", [3, 5, 8, 50])
def test_float_hint_blocks_read_the_rule(n: int) -> None:
    """The float blocks that propose eigenvector indices: the rule's transform, as the dense weights' float sum."""
    import numpy as np

    from rigsub.approx.float_blocks import float_block

    matrix = build_subdivision_matrix(get_scheme("doo-sabin").rules(n))
    dense = dataclasses.replace(matrix, circulant=())
    for j in range(n):
        assert np.abs(float_block(matrix, j) - float_block(dense, j)).max() < 1e-14


def test_the_dense_weights_are_bounded_before_they_are_built() -> None:
    """The producer builds an n-gon rule's n weights in Q(zeta_n) for the exact checks of S: n phi(n) rationals,
    refused beyond MAX_EXPANDED_WEIGHTS (the checker's bound) before any is built, naming the valences within it
    (a new user's n = 100000 took 15 GB and did not finish)."""
    from rigsub.kernel.limits import MAX_EXPANDED_WEIGHTS

    with pytest.raises(SchemeError, match=r"valence 20000: .*\(1\.6e\+08 rationals\), more than 1e\+07 .* up to 3162"):
        get_scheme("doo-sabin").rules(20000).stated_rows()
    assert 3162**2 <= MAX_EXPANDED_WEIGHTS < 3163**2
    assert len(get_scheme("doo-sabin").rules(3162).stated_rows()) == 1
