"""Scheme files as a user writes them (issue 11): the README's worked example run from the README's own text, the
shipped schemes as files, load-time errors, parameter grids and the C1 map against umlauf2000 (5.1)."""

from __future__ import annotations

import dataclasses
import json
import re
import sqlite3
from fractions import Fraction
from pathlib import Path
from typing import Any

import mpmath
import pytest
from flint import fmpq

import rigsub
from rigsub.api import check as api_check
from rigsub.certificate import scheme_definition
from rigsub.cli import main
from rigsub.kernel.errors import RigsubError
from rigsub.schemes import export_scheme, get_scheme, load_scheme, scheme_names, shipped_file
from rigsub.schemes.file import read_spec
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.sweep.report import c1_maps, latest
from rigsub.sweep.store import Store
from tests.conftest import in_interval

README = Path(__file__).resolve().parent.parent / "README.md"


def readme_block(marker: str) -> str:
    """The fenced block right after the README's marker comment ``<!-- marker -->``."""
    text = README.read_text(encoding="utf-8")
    match = re.search(rf"<!-- {re.escape(marker)} -->\n```\w*\n(.*?)```", text, re.S)
    assert match is not None, f"README has no block after <!-- {marker} -->"
    return match.group(1)


MY_LOOP = readme_block("scheme-file: my-loop.toml")
COSINE_NGON = readme_block("scheme-file: cosine-ngon.toml")
ISSUE_TEXT = """name = "my-loop"
description = "Loop's scheme with a free centre weight"
lattice = "triangle"        # "triangle" | "quad"
refinement = "primal"       # the operator, as `rigsub schemes --operators` lists them

[parameters]                # defaults; overridden with --param a=...
a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"

[regular]                   # stencils of the regular lattice
vertex = { center = "5/8", edge = "1/16" }
edge = { endpoint = "3/8", wing = "1/8" }

[extraordinary.vertex]      # the extraordinary vertex of valence n; j = 0..n-1 indexes its neighbours
center = "a"
edge = "(1 - a)/n"
"""
"""The file of issue 11, verbatim (the contract outside tools rely on)."""


def commands() -> list[list[str]]:
    lines = [line.split("#")[0].split() for line in readme_block("worked-example").splitlines() if line.strip()]
    assert all(line[:2] == ["$", "rigsub"] for line in lines)
    return [line[2:] for line in lines]


def proofs(certificate: dict[str, Any]) -> dict[str, Any]:
    """A certificate without its scheme record (name, parameters, definition) and creation time: every proof."""
    return {k: v for k, v in certificate.items() if k not in ("scheme", "created")}


def definition_without_name(scheme: rigsub.Scheme, n: int) -> str:
    definition = scheme_definition(scheme.rules(n), scheme.patch_layout)
    return dataclasses.replace(definition, name="-").sha256()


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# -- the issue's file and the shipped schemes ------------------------------------------------------------------


def test_the_readme_shows_the_issue_file_verbatim() -> None:
    assert MY_LOOP == ISSUE_TEXT


def test_the_issue_file_certifies_exactly_like_loop() -> None:
    mine, loop = load_scheme(ISSUE_TEXT), get_scheme("loop")
    for n in range(3, 31):
        a, b = rigsub.certify(mine, n), rigsub.certify(loop, n)
        assert (a.verdict, a.reason) == (b.verdict, b.reason)
        assert a.verdict == "certified"
        assert proofs(a.certificate) == proofs(b.certificate)  # enclosures, eigenvectors, Bézier proofs, trees
        assert definition_without_name(mine, n) == definition_without_name(loop, n)


@pytest.mark.parametrize("name", scheme_names())
def test_every_shipped_scheme_as_a_file_has_its_rules(name: str) -> None:
    exported, shipped = load_scheme(export_scheme(name)), get_scheme(name)
    assert exported.name == name and exported.patch_layout == shipped.patch_layout
    for n in range(3, 13):
        a = scheme_definition(exported.rules(n), exported.patch_layout)
        b = scheme_definition(shipped.rules(n), shipped.patch_layout)
        assert a.sha256() == b.sha256(), n
    for n in (3, 4, 5, 7):
        x, y = rigsub.certify(exported, n), rigsub.certify(shipped, n)
        assert (x.verdict, x.reason) == (y.verdict, y.reason)
        assert x.certificate["scheme"]["sha256"] == y.certificate["scheme"]["sha256"]
        assert proofs(x.certificate) == proofs(y.certificate)
        assert api_check(x.certificate).bound is True  # a file with a shipped name and its rules binds to it


@pytest.mark.parametrize(
    ("name", "params"),
    [
        ("loop", {"alpha": "1/2"}),
        ("loop", {"alpha": "2"}),
        ("catmull-clark", {"beta": "1/20", "gamma": "1/80"}),
        ("doo-sabin", {"lambda": "1/3", "mu": "1/9"}),
    ],
)
def test_parameter_overrides_of_an_exported_file_give_the_shipped_rules(name: str, params: dict[str, str]) -> None:
    exported, shipped = load_scheme(export_scheme(name), params), get_scheme(name, params)
    assert exported.label() == shipped.label()
    for n in (3, 5, 6):
        x, y = rigsub.certify(exported, n), rigsub.certify(shipped, n)
        assert (x.verdict, x.reason) == (y.verdict, y.reason)
        assert x.certificate["scheme"]["sha256"] == y.certificate["scheme"]["sha256"]
        assert proofs(x.certificate) == proofs(y.certificate)


def test_export_with_parameters_renames_and_keeps_the_rules() -> None:
    text = export_scheme("loop", {"alpha": "1/2"})
    exported = load_scheme(text)
    assert exported.name == "my-loop" and exported.canonical_params() == {}
    shipped = get_scheme("loop", {"alpha": "1/2"})
    for n in (4, 7):
        assert definition_without_name(exported, n) == definition_without_name(shipped, n)
        assert rigsub.certify(exported, n).verdict == rigsub.certify(shipped, n).verdict == "certified"


def test_a_shipped_name_with_other_rules_is_refused() -> None:
    text = shipped_file("loop").replace('alpha = "3/8 + (3/8 + cos(2*pi/n)/4)**2"', 'alpha = "1/2"')
    with pytest.raises(RigsubError, match="name: 'loop' is a shipped scheme, and these rules are not its rules"):
        load_scheme(text)


def test_canonical_text_round_trips_and_ignores_comments_and_spacing() -> None:
    spec = read_spec(ISSUE_TEXT)
    assert read_spec(spec.text()).text() == spec.text()
    bare = "\n".join(line.split("#")[0].rstrip() for line in ISSUE_TEXT.splitlines()).replace("(1 - a)/n", "(1-a)/n")
    assert load_scheme(bare).digest == load_scheme(ISSUE_TEXT).digest
    other = ISSUE_TEXT.replace('edge = "(1 - a)/n"', 'edge = "(1 - a)/n + 0*a"')
    assert load_scheme(other).digest != load_scheme(ISSUE_TEXT).digest


# -- the README's worked example, run from its text ---------------------------------------------------------------


def test_the_worked_example_runs_as_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("my-loop.toml").write_text(MY_LOOP, encoding="utf-8")
    for argv in commands():
        if argv[0] == "sweep":  # the README's 918 cells run in the slow test; here a 3 x 5 corner of the grid
            argv = [a.replace("3..20", "3..5").replace(":51", ":5") for a in argv] + ["--workers", "1"]
        code, out, err = run(capsys, *argv, *(["--progress", "never"] if argv[0] in ("certify", "sweep") else []))
        expected = 1 if argv[0] == "sweep" else 0  # the sweep has refuted cells outside (5.1)
        assert code == expected, (argv, out, err)
        if argv[0] == "certify":
            assert out.count("certified") == 28
        if argv[:2] == ["check", "my-loop-certificates/"]:
            assert "user-defined: the rules proved are those recorded" in out
        if argv[:2] == ["check", "--scheme-file"]:
            assert "the scheme file's rules" in out and "28 of 28 certificates check" in out
    maps = list(Path("my-loop-report").glob("c1-map-my-loop_*.png"))
    assert len(maps) == 1 and maps[0].stat().st_size > 10_000
    assert "| 4 | a in [0, 3/4]" not in (Path("my-loop-report") / "report.md").read_text(encoding="utf-8")


def test_check_with_another_scheme_file_fails_with_the_difference(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    certificate = rigsub.certify(load_scheme(MY_LOOP), 5).certificate
    path = tmp_path / "c.json"
    path.write_text(json.dumps(certificate), encoding="utf-8")
    other = tmp_path / "other.toml"
    other.write_text(MY_LOOP.replace('a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"', 'a = "1/2"'), encoding="utf-8")
    code, out, _ = run(capsys, "check", "--scheme-file", str(other), str(path), "--json", "--progress", "never")
    report = json.loads(out)
    assert code == 1 and not report["ok"]
    assert "the recorded rules are not those of" in report["reasons"][0]
    assert (
        "[extraordinary.vertex] (the extraordinary vertex rule) differs: its weight at the centre"
        in report["reasons"][0]
    )
    assert api_check(certificate, scheme=MY_LOOP).bound is True


# -- load-time errors: one line, exit 2 ---------------------------------------------------------------------------

BAD_FILES = {
    "syntax": (ISSUE_TEXT.replace('center = "5/8"', 'center = = "5/8"'), "malformed TOML: .*line 10, column"),
    "unknown key": (ISSUE_TEXT + 'colour = "red"\n', "unknown key 'colour' .*accepted: center, edge"),
    "unknown top-level key": ("version = 2\n" + ISSUE_TEXT, "unknown key 'version' .*accepted: name, description"),
    "unknown name": (
        ISSUE_TEXT.replace('edge = "(1 - a)/n"', 'edge = "(1 - b)/n"'),
        r"extraordinary.vertex.edge: unknown name 'b' at column 6 \(accepted: n, pi, cos, sin and the parameter a\)",
    ),
    "not affine": (
        ISSUE_TEXT.replace('edge = "(1 - a)/n"', 'edge = "(1 - a)/(n + 1)"'),
        "extraordinary.vertex: the weights sum to .* at n = 3, not 1",
    ),
    "regular not affine": (
        ISSUE_TEXT.replace('wing = "1/8"', 'wing = "1/7"'),
        r"regular.edge: 2\*endpoint \+ 2\*wing = 29/28, not 1",
    ),
    "asymmetric": (
        ISSUE_TEXT + '\n[extraordinary.edge]\ncenter = "1 - (n - 1)/(2*n)"\nedge = "j/n**2"\n',
        r"extraordinary.edge.edge: not symmetric under the reflection that fixes its point \(n = 3\): \(1: 1, 0\) has "
        "weight 1/9, its image 2/9",
    ),
    "j in the centre's row": (
        ISSUE_TEXT.replace('edge = "(1 - a)/n"', 'edge = "(1 - a)/n + cos(2*pi*j/n)/8"'),
        "extraordinary.vertex.edge: the neighbour index j at column 22 is not accepted here",
    ),
    "unknown operator": (
        ISSUE_TEXT.replace('refinement = "primal"', 'refinement = "sqrt3"'),
        "refinement: no refinement operator 'sqrt3' on triangle lattices",
    ),
    "dual on triangles": (
        ISSUE_TEXT.replace('refinement = "primal"', 'refinement = "dual"'),
        "no refinement operator 'dual' on triangle lattices .*dual \\(quad: dual-quad\\)",
    ),
    "float": (ISSUE_TEXT.replace('center = "5/8"', "center = 0.625"), "regular.vertex.center: 0.625 is a TOML float"),
    "not convergent": (
        ISSUE_TEXT.replace('center = "5/8", edge = "1/16"', 'center = "1/4", edge = "1/8"'),
        "regular: the regular stencils are not proved convergent",
    ),
    "regular weight depends on n": (
        ISSUE_TEXT.replace('center = "5/8"', 'center = "5/8 + a - a"'),
        r"regular.vertex.center: depends on the valence \(through the parameter 'a'\)",
    ),
    "missing vertex rule": (
        ISSUE_TEXT.split("[extraordinary.vertex]")[0],
        "extraordinary.vertex is missing: primal-triangle has no regular rule for the extraordinary vertex",
    ),
    "weight outside Q(zeta_n)": (
        ISSUE_TEXT.replace('a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"', 'a = "3/8 + cos(pi/n)/8"'),
        r"extraordinary.vertex.center \(n = 4\): the value is not in Q\(zeta_4\)",
    ),
    "cycle": (
        ISSUE_TEXT.replace('a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"', 'a = "b"\nb = "a"'),
        "the parameters depend on each other in a cycle",
    ),
    "point outside the neighbourhood": (
        ISSUE_TEXT + '\n[[extraordinary.rows]]\npoint = "9, 0"\nweights = { center = "1" }\n',
        r"extraordinary.rows\[0\].point: \(9, 0\) is not a point of sector 0",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_a_malformed_file_is_one_line_and_exit_two(
    case: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    text, message = BAD_FILES[case]
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run(capsys, "spectrum", str(path), "--valence", "5")
    assert code == 2, (out, err)
    assert err.count("\n") == 1 and err.startswith(f"rigsub: error: {path}: "), err
    assert re.search(message, err), err
    assert "Traceback" not in err


def test_scheme_arguments_name_exactly_one_scheme(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "my-loop.toml"
    path.write_text(MY_LOOP, encoding="utf-8")
    code, _, err = run(capsys, "spectrum", "loop", "--scheme-file", str(path), "-n", "5")
    assert code == 2 and "one of them" in err
    code, _, err = run(capsys, "spectrum", str(tmp_path / "missing.toml"), "-n", "5")
    assert code == 2 and "no such file" in err
    code, out, _ = run(capsys, "spectrum", "--scheme-file", str(path), "-n", "5", "-p", "a=2")
    assert code == 1 and "13/8" in out  # |a - 3/8| > 1: lambda_0 is not dominant
    code, _, err = run(capsys, "spectrum", str(path), "-n", "5", "-p", "a=0..1:3")
    assert code == 2 and "accepted only by 'rigsub sweep'" in err


# -- where rules may differ, and what certifies ---------------------------------------------------------------------


def test_a_cosine_ngon_rule_certifies_and_checks() -> None:
    scheme = load_scheme(COSINE_NGON)
    for n in range(3, 9):
        result = rigsub.certify(scheme, n)
        assert result.verdict == "certified", (n, result.reason)
        assert api_check(result.certificate).ok
    mu = load_scheme(COSINE_NGON).rules(7).stated_rows()[(0, 3, 3)]
    assert mu[(0, 3, 3)] == fmpq(2, 7)  # (1 + 2 l)/n at j = 0


CC_COSINE_EDGE = readme_block("scheme-file: cc-cosine-edge.toml")


def cosine_edge_lambda(n: int) -> mpmath.mpf:
    """lambda of cc-cosine-edge in closed form. Block 1 maps the first ring (edge points p, face points d) to itself:
    the edge row gives 3/8 at p (the first harmonic 3 cos/(4n), doubled by cos(4 pi j/3) at n = 3: 1/2) and
    (1 + omega^-1)/16 at d; Catmull-Clark's face rule (1 + omega)/4 and 1/4. Its larger eigenvalue is lambda."""
    e = mpmath.mpf(1) / 2 if n == 3 else mpmath.mpf(3) / 8
    c = mpmath.cos(2 * mpmath.pi / n)
    trace, det = e + mpmath.mpf(1) / 4, e / 4 - (2 + 2 * c) / 64
    return (trace + mpmath.sqrt(trace**2 - 4 * det)) / 2


def test_the_readme_cosine_edge_rule_certifies_on_2_omega_and_checks() -> None:
    """issue 11's 'a Catmull-Clark-type file with j-dependent weights certifies': its edge rule next to the
    extraordinary vertex is stated, so the map is proved on 2 Omega (12 cells per segment), and checked."""
    scheme = load_scheme(CC_COSINE_EDGE)
    for n in range(3, 9):
        result = rigsub.certify(scheme, n)
        assert result.verdict == "certified", (n, result.reason)
        certificate = result.certificate
        assert certificate is not None
        assert len(certificate["scheme"]["definition"]["patches"]["ring_cells"]) == 12
        assert in_interval(cosine_edge_lambda(n), certificate["spectrum"]["lambda"]), n
        assert api_check(certificate).ok
    assert cosine_edge_lambda(4) == mpmath.mpf(1) / 2 and abs(cosine_edge_lambda(8) - (3 + mpmath.sqrt(2)) / 8) < 1e-50
    every = rigsub.certify(scheme, 5, method="all")
    assert every.verdict == "certified" and set(every.injectivity_methods) == {"cor-4.3", "winding", "cones"}
    assert all(check.verdict == "certified" for check in every.injectivity_methods.values())
    assert api_check(every.certificate).ok
    # at n = 4 the stated row is Catmull-Clark's own edge rule: S is Catmull-Clark's
    mine, theirs = (
        build_subdivision_matrix(scheme.rules(4)),
        build_subdivision_matrix(get_scheme("catmull-clark").rules(4)),
    )
    assert mine.labels == theirs.labels and all(mine.row(label) == theirs.row(label) for label in mine.labels)


CC_EDGE_RULE = (
    export_scheme("catmull-clark", {}, "cc-edge-rule")
    + '\n[extraordinary.edge]\ncenter = "3/8"\nedge = "1/(2*n) + cos(2*pi*j/n)/4"\ndiagonal = "1/(8*n)"\n'
)


def test_a_j_dependent_edge_rule_whose_lambda_is_n_over_8() -> None:
    """Block 1 maps the first ring to itself by [[n/8, 0], [(1 + omega)/4, 1/4]] (the edge row's first harmonic is
    cos(2 pi j/n)/4, its diagonals are constant): lambda = n/8 exactly, certified on 2 Omega while n/8 < 1 and
    refuted from n = 8 on (a second eigenvalue of modulus 1)."""
    scheme = load_scheme(CC_EDGE_RULE)
    row = scheme.rules(5).stated_rows()[(0, 6, 0)]
    assert row[CENTER] == fmpq(3, 8) and row[(1, 6, 0)] == row[(4, 6, 0)]
    for n in (3, 5, 7):
        result = rigsub.certify(scheme, n)
        assert result.verdict == "certified", (n, result.reason)
        assert result.spectrum.lambda_eigenvalue is not None
        assert result.spectrum.lambda_eigenvalue.exact().exact == fmpq(n, 8)
        assert api_check(result.certificate).ok
    refuted = rigsub.certify(scheme, 8)
    assert refuted.verdict == "refuted" and "lambda_0 = 1 is not dominant" in refuted.reason
    assert api_check(refuted.certificate).ok


CC_FOLDED_FACE = (
    export_scheme("catmull-clark", {}, "cc-folded-face")
    + '\n[extraordinary.edge]\ncenter = "3/8"\nedge = "1/(2*n) + 7*cos(2*pi*j/n)/(5*n) + cos(4*pi*j/n)/(4*n)"\n'
    + 'diagonal = { default = "0", "j=0" = "1/16", "j=-1" = "1/16" }\n'
    + '\n[extraordinary.face]\ncenter = "1/4"\nedge = "1/(2*n) - (cos(2*pi*j/n) + cos(2*pi*(j-1)/n))/(2*n)"\n'
    + 'diagonal = "1/(4*n)"\n'
)
"""Negative control: the face rule's first harmonic is -(1 + omega)/4, Catmull-Clark's negated, and the edge rule's
7/10 makes lambda dominant: the eigenvector puts the face points of the first ring on the far side of the centre,
and the map folds (on every ring, 2 Omega included)."""


@pytest.mark.parametrize("n", range(3, 9))
def test_a_j_dependent_rule_that_folds_the_map_is_refuted_on_2_omega(n: int) -> None:
    result = rigsub.certify(load_scheme(CC_FOLDED_FACE), n)
    assert result.checks["spectrum"].verdict == "certified"
    assert result.verdict == "refuted", result.reason
    assert "the Jacobian changes sign" in result.reason
    assert result.proofs is not None and result.proofs.regularity is not None
    assert len(result.proofs.regularity.witnesses) == 2
    assert len(result.certificate["scheme"]["definition"]["patches"]["ring_cells"]) == 12  # type: ignore[index]
    report = api_check(result.certificate)
    assert report.ok and "refuted: the Jacobian is provably positive and negative at two points" in report.verified


@pytest.mark.slow
def test_the_folding_rule_is_never_certified_by_any_method() -> None:
    """With every method (about a minute: the cone test refines all 12 cells of 2 Omega to depth 6, failing)."""
    result = rigsub.certify(load_scheme(CC_FOLDED_FACE), 5, method="all")
    assert result.verdict == "refuted", result.reason
    assert result.injectivity_methods["cones"].verdict == "inconclusive"
    assert api_check(result.certificate).ok


def test_a_generic_row_states_its_mirror_image() -> None:
    text = (
        ISSUE_TEXT
        + '\n[[extraordinary.rows]]\npoint = "2, 1"\n'
        + 'weights = { "0: 1, 0" = "1/2", "0: 1, 1" = "1/4", "1: 1, 0" = "1/8", "0: 2, 0" = "1/8" }\n'
    )
    scheme = load_scheme(text)
    rows = scheme.rules(5).stated_rows()
    assert rows[(0, 12, 6)] == {
        (0, 6, 0): fmpq(1, 2),
        (0, 6, 6): fmpq(1, 4),
        (1, 6, 0): fmpq(1, 8),
        (0, 12, 0): fmpq(1, 8),
    }
    assert set(rows[(0, 6, 12)]) == {(1, 6, 0), (0, 6, 6), (0, 6, 0), (1, 12, 0)}
    build_subdivision_matrix(scheme.rules(7))  # symmetric, affine, invariant


# -- parameter grids and the C1 map -------------------------------------------------------------------------------


def in_umlauf_interval(a: Fraction, n: int) -> bool:
    """umlauf2000 (5.1): -cos(2 pi/n)/4 < a < (3 + cos(2 pi/n))/4, decided exactly where cos(2 pi/n) is rational
    (n = 3, 4, 6: the ends are grid points) and at 60 digits elsewhere (a rational is never an irrational end)."""
    exact = {3: Fraction(-1, 2), 4: Fraction(0), 6: Fraction(1, 2)}
    if n in exact:
        c = exact[n]
        return -c / 4 < a < (3 + c) / 4
    with mpmath.workdps(60):
        c = mpmath.cos(2 * mpmath.pi / n)
        x = mpmath.mpf(a.numerator) / a.denominator
        assert min(abs(x + c / 4), abs(x - (3 + c) / 4)) > mpmath.mpf(10) ** -40
        return bool(-c / 4 < x < (3 + c) / 4)


def check_map_against_umlauf(store_path: Path, valences: range, count: int) -> None:
    with Store(store_path, read_only=True) as store:
        maps = c1_maps(latest(store))
    assert len(maps) == 1
    c1 = maps[0]
    assert c1.parameter == "a" and c1.valences == tuple(valences) and len(c1.values) == count
    for n in valences:
        for a in c1.values:
            expected = "certified" if in_umlauf_interval(a, n) else "refuted"
            assert c1.verdict(n, a) == expected, (n, a)


def test_the_c1_map_of_loops_centre_weight_is_umlauf_5_1(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "my-loop.toml"
    path.write_text(MY_LOOP, encoding="utf-8")
    store = tmp_path / "s.db"
    argv = ["sweep", str(path), "--valence", "3..6", "--param", "a=-1/4..1:21", "--store", str(store)]
    code, out, _ = run(capsys, *argv, "--workers", "2", "--progress", "never")
    assert code == 1 and "4 valences x 21 parameter points, 84 computed now" in out
    check_map_against_umlauf(store, range(3, 7), 21)  # step 1/16: the ends at n = 3, 4, 6 are on the grid
    code, out, _ = run(capsys, *argv, "--workers", "2", "--progress", "never")
    assert "0 computed now, 84 already stored" in out  # resumable: the key holds the parameters


def test_two_files_with_one_name_have_two_store_keys(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    first, second = tmp_path / "a.toml", tmp_path / "b.toml"
    first.write_text(MY_LOOP, encoding="utf-8")
    second.write_text(MY_LOOP.replace('a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"', 'a = "1/2"'), encoding="utf-8")
    store = tmp_path / "s.db"
    for path in (first, second):
        code, out, _ = run(capsys, "sweep", str(path), "-n", "4..5", "--store", str(store), "--workers", "1")
        assert code == 0 and "2 computed now" in out, out
    keys = sqlite3.connect(store).execute("SELECT DISTINCT scheme FROM results").fetchall()
    assert sorted(k for (k,) in keys) == sorted([load_scheme(first).store_name, load_scheme(second).store_name])
    code, out, _ = run(capsys, "check", "--store", str(store), "--progress", "never")
    assert code == 0 and out.splitlines()[-1] == "checked 4 certificates: 4 ok"


@pytest.mark.slow
def test_the_readme_sweep_as_written_gives_umlauf_5_1(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("my-loop.toml").write_text(MY_LOOP, encoding="utf-8")
    sweep = next(argv for argv in commands() if argv[0] == "sweep")
    code, _, _ = run(capsys, *sweep, "--progress", "never")
    assert code == 1
    check_map_against_umlauf(Path("my-loop.db"), range(3, 21), 51)


def test_schemes_export_show_and_operators(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_file = tmp_path / "cc.toml"
    code, out, _ = run(capsys, "schemes", "export", "catmull-clark", "--out", str(out_file))
    assert code == 0 and out_file.read_text(encoding="utf-8") == shipped_file("catmull-clark")
    code, out, _ = run(capsys, "schemes", "export", "doo-sabin", "-p", "lambda=1/3", "--name", "ds-third")
    assert code == 0 and load_scheme(out).name == "ds-third"
    assert load_scheme(out).rules(5).stated_rows() == get_scheme("doo-sabin", {"lambda": "1/3"}).rules(5).stated_rows()
    code, out, _ = run(capsys, "schemes", "show", str(out_file))
    assert code == 0 and "every load-time check passed" in out and "bicubic" in out
    code, out, _ = run(capsys, "schemes", "--operators")
    assert code == 0
    for text in ("primal-triangle", "primal-quad", "dual-quad", "midpoint-triangle", "corner, adjacent, opposite"):
        assert text in out
