"""Boundary scheme files (rigsub/schemes/boundary_file.py): every BGZ rule family exports as a file, the file loads
back as that family with those weights, and certifying it gives the shipped name's verdicts and certificates; bad
files are one-line errors (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rigsub.cli import main
from rigsub.kernel.errors import RigsubError
from rigsub.schemes import export_scheme, get_scheme, load_scheme_file, scheme_by_name_or_file

CASES = [
    ("loop-boundary", {}, (1, 2)),
    ("loop-boundary", {"gamma": "3/8"}, (5, 6, 7)),  # the production rule: certified, inconclusive, refuted
    ("loop-corner", {"theta": "3/2", "s": "1/2"}, (2,)),
    ("catmull-clark-boundary", {}, (2,)),
    ("catmull-clark-corner", {"theta": "1/2"}, (2,)),
]


@pytest.mark.parametrize(("family", "params", "faces"), CASES)
def test_an_exported_boundary_file_certifies_like_the_shipped_name(
    family: str, params: dict[str, str], faces: tuple[int, ...], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = export_scheme(family, params)
    path = tmp_path / "rules.toml"
    path.write_text(text)
    loaded = load_scheme_file(path)
    shipped = get_scheme(family, params)
    assert type(loaded) is type(shipped) and loaded.canonical_params() == shipped.canonical_params()
    for k in faces:
        assert loaded.boundary_rules(k) == shipped.boundary_rules(k)  # type: ignore[attr-defined]
    valences = f"{faces[0]}..{faces[-1]}"
    flags = [x for key, value in params.items() for x in ("-p", f"{key}={value}")]
    code_file = main(["certify", str(path), "--valence", valences, "--json", "--out", str(tmp_path / "a")])
    from_file = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    code_name = main(["certify", family, *flags, "--valence", valences, "--json", "--out", str(tmp_path / "b")])
    from_name = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert code_file == code_name
    assert [(r["faces"], r["verdict"], r["reason"]) for r in from_file] == [
        (r["faces"], r["verdict"], r["reason"]) for r in from_name
    ]
    for name in sorted(p.name for p in (tmp_path / "a").iterdir()):
        mine, theirs = (json.loads((tmp_path / d / name).read_text()) for d in ("a", "b"))
        assert mine["scheme"] == theirs["scheme"]  # the same exact definition and hash


def test_the_file_parameters_are_overridden_by_param_and_defaults_are_the_papers() -> None:
    text = export_scheme("loop-boundary")
    assert "# gamma = 1/2 - cos(pi/k)/4" in text  # defaults left to the paper are listed, not fixed
    scheme = scheme_by_name_or_file(text, {"gamma": "3/8"})
    assert scheme.canonical_params() == {"gamma": "3/8"}


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ('boundary = "loop-boundry"\n', "did you mean 'loop-boundary'"),
        ('boundary = "loop-boundary"\n[parameters]\ngama = "1/2"\n', "did you mean 'gamma'"),
        ('boundary = "loop-boundary"\nlattice = "quad"\n', "unknown key 'lattice'"),
        ('boundary = "loop-boundary"\n[parameters]\ngamma = 0.375\n', "exact rational"),
        ('boundary = "loop-corner"\n[parameters]\ntheta = "1"\n', "theta"),
        ('boundary = "loop-boundary"\n[parameters]\nalpha = "1/x"\n', "alpha"),
    ],
)
def test_bad_boundary_files_are_one_line_errors(
    text: str, fragment: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(RigsubError, match=r"bad\.toml"):
        load_scheme_file(path)
    assert main(["certify", str(path), "--valence", "3"]) == 2
    err = capsys.readouterr().err
    assert fragment in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_check_says_how_boundary_certificates_bind(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rules = tmp_path / "rules.toml"
    rules.write_text(export_scheme("loop-boundary"))
    out = tmp_path / "certs"
    assert main(["certify", str(rules), "--valence", "2", "--out", str(out), "--quiet"]) == 0
    certificate = str(next(out.iterdir()))
    assert main(["check", certificate, "--quiet"]) == 0  # bound to rigsub's loop-boundary
    capsys.readouterr()
    assert main(["check", "--scheme-file", str(rules), certificate]) == 2
    assert "bound to that family without --scheme-file" in capsys.readouterr().err


def test_a_boundary_certificate_bound_to_an_interior_scheme_file_fails_with_the_reason(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A boundary certificate binds to rigsub's boundary schemes only: checked against an interior scheme file it
    fails and says why, in the table and in --json (the reason was empty)."""
    out = tmp_path / "certs"
    assert main(["certify", "loop-boundary", "--valence", "2", "--out", str(out), "--quiet"]) == 0
    interior = tmp_path / "loop.toml"
    interior.write_text(export_scheme("loop"))
    capsys.readouterr()
    assert main(["check", "--scheme-file", str(interior), str(out), "--json", "--workers", "1"]) == 1
    (line,) = capsys.readouterr().out.splitlines()
    assert json.loads(line)["reasons"] == [
        "binding: a boundary certificate binds to rigsub's boundary schemes, not to a scheme file"
    ]


def test_schemes_show_reads_an_exported_boundary_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`schemes show` takes the boundary files `schemes export` writes (it refused them as unknown keys)."""
    path = tmp_path / "prod.toml"
    path.write_text(export_scheme("loop-boundary", {"gamma": "3/8"}))
    capsys.readouterr()
    assert main(["schemes", "show", str(path)]) == 0
    out = " ".join(capsys.readouterr().out.split())  # the title may wrap
    assert "every load-time check passed" in out and "gamma = 3/8" in out and "k = 1..1000" in out
