"""Red team leftovers: fields of a certificate the checker neither derived nor refused, exact work without a bound,
escalation that multiplied the proof budget, definitions with more than one encoding, and labels the standalone
checker cannot verify."""

from __future__ import annotations

from typing import Any

import pytest

from rigsub.check.ring import ring
from tests.forging import Data, accepted, genuine, rehash, rejected

# -- the recorded ring of a certificate without a map ---------------------------------------------------------------
# scheme.definition.patches.ring_cells was compared only in the map stage, so a refuted or undecided certificate could
# record any ring (a forged field: two certificates of one scheme that differ). The rule: the ring is part of the
# definition and is derived for every certificate (rigsub.check.map_stage.MapStage.check_recorded_ring).


def with_ring(data: Data, cells: Any) -> Data:
    """The certificate with its definition's (and its kept definition's) ring cells replaced, rehashed."""
    definition = data["scheme"]["definition"]
    for target in (definition, definition.get("keeps")):
        if target is not None and target["patches"] is not None:
            target["patches"]["ring_cells"] = cells
    return rehash(data)


def cells_of(lattice: str, scale: int) -> list[list[list[int]]]:
    return [[list(point) for point in cell] for cell in ring(lattice, scale)]


@pytest.mark.parametrize("name", ["loop-1/8-to-3/8", "loop"])
def test_a_ring_the_rules_do_not_give_is_refused_whatever_the_verdict(name: str) -> None:
    data = genuine(name, 4)
    accepted(data, "refuted" if name != "loop" else "certified")  # negative control: the producer's ring
    lattice = data["scheme"]["definition"]["lattice"]
    recorded = data["scheme"]["definition"]["patches"]["ring_cells"]
    assert recorded == cells_of(lattice, 0)
    rejected(with_ring(genuine(name, 4), cells_of(lattice, 1)), "scheme.definition.patches.ring_cells is 2 Omega, but")
    rejected(with_ring(genuine(name, 4), recorded[:-1]), "scheme.definition.patches.ring_cells")
    rejected(with_ring(genuine(name, 4), list(reversed(recorded))), "scheme.definition.patches.ring_cells")


# -- exact work: Euclid and Yun's square-free factoring -------------------------------------------------------------
# A component whose ball characteristic polynomial has a multiple root is split by Yun's algorithm (gcds by Euclid)
# over Q(zeta_N): each monic step inverts a coefficient in Q(zeta_N) (an extended Euclid against Phi_N), so its cost
# grows like phi(N)^3 and the numbers' bits, and nothing bounded it (a cubic over Q(zeta_101) with 4000-bit
# coefficients ran 223 s; the red team's 74 MiB definition 47 s). The rule: Euclid and Yun count their exact work
# (check.algebra.euclid_work) from the degree, the field and the coefficients' bits before any division, and beyond
# MAX_EXACT_WORK the step is 'not decided'. Timing-free: division is a tripwire.


class Tripwire(Exception):
    """Raised by an exact step that the bound must keep from running."""


def _hostile(order: int, bits: int) -> Any:
    from flint import fmpq_poly

    from rigsub.check.numbers import Num

    return Num(order, fmpq_poly([(2**bits - 1) // (k + 3) for k in range(order - 1)]))


def test_yun_beyond_the_exact_work_bound_is_not_decided_before_any_division(monkeypatch: pytest.MonkeyPatch) -> None:
    """[[a + 1, 1], [-1, a - 1]] has the double eigenvalue a (trace 2a, determinant a^2): the balls cannot isolate
    it, so the checker factors its exact characteristic polynomial, which the bound refuses at once."""
    from rigsub.check import algebra, eigen
    from rigsub.check.numbers import ONE, ZERO

    a = _hostile(101, 4000)
    block = [[a + ONE, ONE], [ZERO - ONE, a - ONE]]

    def trip(*_: Any) -> Any:
        raise Tripwire("Euclid ran beyond the bound")

    monkeypatch.setattr(algebra, "divmod_poly", trip)
    with pytest.raises(algebra.Undecided, match=r"square-free factorisation .* bound on exact work"):
        eigen.block_roots(
            [[0, 1]], lambda: eigen.acb_mat([[x.ball() for x in row] for row in block]), lambda _: block, 2
        )
    with pytest.raises(algebra.Undecided, match=r"greatest common divisor .* bound on exact work"):
        algebra.gcd_poly([a * a, ZERO - a - a, ONE], [ZERO - a, ONE])


def test_yun_within_the_bound_factors_exactly() -> None:
    """Negative control: (z - 1/2)^2 (z + 3) and (z - zeta_7)^2 (z - 1) split exactly (hand-derived factors), and
    Catmull-Clark at n = 6, whose checker factors a quadratic by Yun, still checks."""
    from flint import fmpq

    from rigsub.check import algebra
    from rigsub.check.numbers import ONE, ZERO, Num

    half, three = Num.rational(fmpq(1, 2)), Num.rational(3)
    p = algebra.mul(algebra.mul([ZERO - half, ONE], [ZERO - half, ONE]), [three, ONE])
    assert algebra.squarefree_factors(p) == [([three, ONE], 1), ([ZERO - half, ONE], 2)]
    zeta = Num.zeta(7)
    q = algebra.mul(algebra.mul([ZERO - zeta, ONE], [ZERO - zeta, ONE]), [ZERO - ONE, ONE])
    assert algebra.squarefree_factors(q) == [([ZERO - ONE, ONE], 1), ([ZERO - zeta, ONE], 2)]
    accepted(genuine("catmull-clark", 6), "certified")


# -- escalation and the proof budget ---------------------------------------------------------------------------------
# The budget bounded the recorded proof steps at the recorded precision, but the checker re-proves them at every
# precision it escalates to: a recorded ball tighter than the checker's first enclosures forces escalation, and Loop
# n = 5 recorded at 128 bits was then re-proved at 192, 384 and 768 bits (4 times its budget; 6-9 times from other
# precisions). The rule: the steps re-proved over all precisions together stay within MAX_PROOF_STEPS
# (rigsub.check.run.escalating), else the check stops 'not decided' where it is.


def tight_lambda(data: Data, radius_bits: int = 500) -> Data:
    """spectrum.lambda of Loop n = 5 (3/8 + (sqrt 5 - 1)/16) recorded with radius 2^-radius_bits: true, but only an
    enclosure at about 2 * radius_bits bits fits inside it."""
    import mpmath
    from flint import fmpq

    from tests.forging import ball_exact

    with mpmath.workprec(4 * radius_bits):
        lam = mpmath.mpf(3) / 8 + (mpmath.sqrt(5) - 1) / 16
        mid = fmpq(int(mpmath.floor(lam * 2 ** (radius_bits + 60))), 2 ** (radius_bits + 60))
    data["spectrum"]["lambda"] = ball_exact(mid, fmpq(1, 2**radius_bits))
    return data


def limit_steps(monkeypatch: pytest.MonkeyPatch, limit: int) -> None:
    import rigsub.check.run as run
    import rigsub.kernel.codec as codec
    import rigsub.kernel.model as model

    for module in (codec, model, run):
        monkeypatch.setattr(module, "MAX_PROOF_STEPS", limit, raising=False)


def test_forced_escalation_cannot_multiply_the_proof_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    from tests.test_proof_budget import recorded_steps

    data = genuine("loop", 5, "all")
    steps = recorded_steps(data)
    assert data["precision"] == 128 and steps > 0
    forced = tight_lambda(genuine("loop", 5, "all"))
    report = accepted(forced, "certified")  # negative control: with the real budget it is decided at 768 bits
    assert report.precision == 768
    limit_steps(monkeypatch, 3 * steps)  # 192 and 384 bits fit (2 x steps); 768 bits (2 x steps more) does not
    accepted(data, "certified")  # negative control: the genuine certificate needs no escalation
    rejected(forced, "not decided at 384 bits", "over all precisions")


# -- labels the standalone checker cannot verify ----------------------------------------------------------------------
# check_certificate and python -m rigsub.check prove the rules the definition states (scheme.sha256 binds them), but
# cannot know rigsub's scheme library, so scheme.name and scheme.params are labels: a certificate of Loop's rules
# renamed 'catmull-clark' with made-up params checks. The rule: their reports say so (binding, the JSON, the human
# output); rigsub check / rigsub.api.check bind the labels and refuse the renamed one.


def renamed(data: Data) -> Data:
    data["scheme"]["name"] = "catmull-clark"
    data["scheme"]["params"] = {"beta": "1/2"}
    return data


def test_the_standalone_checker_says_the_scheme_labels_are_not_verified(tmp_path: Any, capsys: Any) -> None:
    import json

    from rigsub.api import check
    from rigsub.check.__main__ import main
    from rigsub.check.report import UNBOUND

    data = renamed(genuine("loop", 5))
    report = accepted(data, "certified")
    assert report.bound is None and report.binding == UNBOUND
    assert UNBOUND.startswith("not bound: scheme.name and scheme.params, and at a corner the exact angle")
    assert "are labels this checker does not verify" in UNBOUND
    assert report.to_json()["binding"] == UNBOUND
    bound = check(data)  # the producer's binding refuses the labels
    assert not bound.ok and bound.bound is False
    path = tmp_path / "renamed.json"
    path.write_text(json.dumps(data))
    assert main([str(path)]) == 0
    assert f"note: {UNBOUND}" in capsys.readouterr().out
    assert main(["--json", str(path)]) == 0
    assert json.loads(capsys.readouterr().out)["binding"] == UNBOUND


# -- one definition, one encoding ----------------------------------------------------------------------------------
# The definition's SHA-256 is that of the values read, written again, so any two spellings of one value hash alike;
# but values that differ only in form hashed differently: an appended zero cosine, a zero weight, entries in another
# order, a weight shared by all n sectors written per sector, an exact value with a trailing zero or not reduced
# modulo Phi_N, a rational in the dict form, a tuning block j written as n - j, an empty optional list. Each was
# accepted as a second certificate of the same rules. The rule (rigsub.kernel.model.canonical_definition): the text
# must be what the writer writes for its values, and the values in normal form; else SchemaError naming the canonical
# form. The producer writes only canonical definitions (every shipped scheme round-trips: the completeness tests).


def _loop_centre_row(data: Data) -> list[Data]:
    return data["scheme"]["definition"]["extraordinary"][0]["row"]  # type: ignore[no-any-return]


def _doubled(text: str) -> str:
    p, _, q = text.partition("/")
    return f"{2 * int(p)}/{2 * int(q or 1)}"


def _edit_loop6_fraction(data: Data) -> None:
    _loop_centre_row(data)[0]["weight"] = _doubled(_loop_centre_row(data)[0]["weight"])


def _edit_loop6_zero_weight(data: Data) -> None:
    _loop_centre_row(data).append({"at": [6, 6], "sector": None, "weight": "0"})


def _edit_loop6_order(data: Data) -> None:
    _loop_centre_row(data).reverse()


def _edit_loop6_per_sector(data: Data) -> None:
    row = _loop_centre_row(data)
    shared = row.pop(1)
    row.extend({"at": shared["at"], "sector": k, "weight": shared["weight"]} for k in range(data["valence"]))


def _edit_loop6_rational_as_dict(data: Data) -> None:
    _loop_centre_row(data)[0]["weight"] = {"order": 1, "coeffs": [_loop_centre_row(data)[0]["weight"]]}


def _edit_loop6_empty_circulant(data: Data) -> None:
    data["scheme"]["definition"]["extraordinary"][0]["circulant"] = []


def _edit_loop5_trailing_zero(data: Data) -> None:
    _loop_centre_row(data)[0]["weight"]["coeffs"].append("0")


def _edit_loop5_unreduced(data: Data) -> None:
    """w + (1 + z + z^2 + z^3 + z^4) = w in Q(zeta_5), with five coefficients."""
    from flint import fmpq

    weight = _loop_centre_row(data)[0]["weight"]
    weight["coeffs"] = [str(fmpq(*map(int, (c + "/1").split("/")[:2])) + 1) for c in weight["coeffs"]] + ["1"]


def _edit_doo_sabin_zero_cosine(data: Data) -> None:
    data["scheme"]["definition"]["extraordinary"][0]["circulant"][0]["cosines"].append("0")


def _edit_doo_sabin_zero_part(data: Data) -> None:
    data["scheme"]["definition"]["extraordinary"][0]["circulant"].append({"at": [9, 9], "fixed": "0", "cosines": []})


def _edit_doo_sabin_zero_cosines(data: Data) -> None:
    data["scheme"]["definition"]["extraordinary"][0]["circulant"].append({"at": [9, 9], "fixed": "0", "cosines": ["0"]})


def _edit_tuning_conjugate_block(data: Data) -> None:
    data["scheme"]["definition"]["tuning"][0]["block"] = data["valence"] - 1


NON_CANONICAL = [
    ("loop", 6, _edit_loop6_fraction, "is not canonical: got"),
    ("loop", 6, _edit_loop6_zero_weight, "is zero: the canonical row omits a zero weight"),
    ("loop", 6, _edit_loop6_order, "entries are canonical in order"),
    ("loop", 6, _edit_loop6_per_sector, "same in all 6 sectors"),
    ("loop", 6, _edit_loop6_rational_as_dict, "is not canonical"),
    ("loop", 6, _edit_loop6_empty_circulant, "circulant is not canonical"),
    ("loop", 5, _edit_loop5_trailing_zero, "ends in a zero coefficient"),
    ("loop", 5, _edit_loop5_unreduced, "reduced modulo the cyclotomic polynomial"),
    ("doo-sabin", 5, _edit_doo_sabin_zero_cosine, "cosines ends in a zero coefficient"),
    ("doo-sabin", 5, _edit_doo_sabin_zero_part, "circulant[1] is zero"),
    ("doo-sabin", 5, _edit_doo_sabin_zero_cosines, "circulant[1] is zero"),
    ("loop-1/8-to-1/10", 5, _edit_tuning_conjugate_block, "tuning[0].block is 4"),
]


@pytest.mark.parametrize(("name", "n", "edit", "reason"), NON_CANONICAL, ids=[e[2].__name__ for e in NON_CANONICAL])
def test_a_definition_in_a_non_canonical_form_is_refused(name: str, n: int, edit: Any, reason: str) -> None:
    from rigsub.check import check_certificate

    data = genuine(name, n)
    assert check_certificate(data).ok  # negative control: the producer's canonical definition
    edit(data)
    rejected(rehash(data), "malformed certificate", "scheme.definition", reason)


def test_the_producer_writes_the_canonical_cosines() -> None:
    """Doo-Sabin with lambda = mu: its n-gon eigenvalue at j = +-1 is the generic one, so the rule's cosine series
    from_eigenvalues ends in a zero (3/4, 0); the certificate records the canonical (3/4,) and checks."""
    data = genuine("doo-sabin", 5, **{"lambda": "1/4", "mu": "1/4"})
    assert data["scheme"]["definition"]["extraordinary"][0]["circulant"][0]["cosines"] == ["3/4"]
    accepted(data)


def test_stated_rows_out_of_their_canonical_order_are_refused() -> None:
    """Loop with a stated edge row beside the centre's (two stated rows): the producer writes the centre first and
    the certificate checks; the same rows in the other order are refused."""
    from rigsub import certify
    from tests.test_stated_rows import _EdgeRuleLoop

    result = certify(_EdgeRuleLoop(), 5)
    data = result.certificate
    assert data is not None
    rows = data["scheme"]["definition"]["extraordinary"]
    assert [row["point"] for row in rows] == ["centre", [6, 0]]
    accepted(data)
    rows.reverse()
    rejected(rehash(data), "scheme.definition.extraordinary: stated rows are canonical in order")


@pytest.mark.parametrize(
    ("name", "k", "value"),
    [
        ("loop-boundary", 3, {"order": 1, "coeffs": ["1/8"]}),  # a rational in the dict form
        ("loop-boundary", 3, "2/16"),  # not in lowest terms
        ("loop-boundary", 5, "trailing"),  # an element of Q(zeta_N) with a trailing zero coefficient
    ],
)
def test_a_boundary_definition_in_a_non_canonical_form_is_refused(name: str, k: int, value: Any) -> None:
    import copy
    import json

    from rigsub.check import check_certificate
    from rigsub.kernel.boundary_model import BoundaryDefinition
    from rigsub.kernel.codec import Reader
    from tests.test_redteam_round5 import analyse_rules, boundary_scheme, build_boundary_certificate

    scheme = boundary_scheme(name, {})
    data = json.loads(json.dumps(build_boundary_certificate(analyse_rules(scheme.boundary_rules(k)), scheme).to_json()))
    assert check_certificate(copy.deepcopy(data)).ok  # negative control: the producer's canonical definition
    weights = data["scheme"]["definition"]["weights"]
    if value == "trailing":
        key = next(key for key, w in weights.items() if isinstance(w, dict))
        weights[key]["coeffs"].append("0")
    else:
        assert weights["alpha"] == "1/8"
        weights["alpha"] = value
    definition = Reader().read(BoundaryDefinition, data["scheme"]["definition"], "scheme.definition")
    data["scheme"]["sha256"] = definition.sha256()
    rejected(data, "malformed certificate", "scheme.definition.weights.")
