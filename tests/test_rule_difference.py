"""A binding failure names the rule that differs as a scheme file names it ([extraordinary.vertex], [regular.edge],
[extraordinary.ngon], a boundary family's weight) and both exact values, not a chart point."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from flint import fmpq

import rigsub
from rigsub.certificate import scheme_definition
from rigsub.certificate.binding import bind_boundary, bind_to_scheme
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.certificate.rule_difference import boundary_difference, difference
from rigsub.cli import main
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.model import Definition
from rigsub.schemes import get_scheme, load_scheme, shipped_file
from rigsub.schemes.boundary import BoundaryScheme


def _definition(text: str, n: int, **params: str) -> Definition:
    scheme = load_scheme(text, params)
    return scheme_definition(scheme.rules(n), scheme.patch_layout)


LOOP = shipped_file("loop")


def test_the_extraordinary_vertex_rule_is_named_with_both_weights() -> None:
    """Loop's centre weight is alpha (umlauf2000 Fig. 5.1): 1/2 recorded, 5/8 in the file."""
    what = difference(_definition(LOOP, 5, alpha="1/2"), _definition(LOOP, 5, alpha="5/8"), "the file")
    assert what == (
        "[extraordinary.vertex] (the extraordinary vertex rule) differs: its weight at the centre is 1/2 in the "
        "certificate, 5/8 in the file"
    )


def test_an_irrational_weight_is_shown_by_its_digits() -> None:
    """Loop's own alpha at n = 5: 3/8 + (3/8 + cos(2 pi/5)/4)^2 = 0.57953390537...; the edge weight (1 - alpha)/5."""
    what = difference(_definition(LOOP, 5), _definition(LOOP, 5, alpha="5/8"), "the file")
    assert "its weight at the centre is 0.5795339054... (in Q(ζ_5)) in the certificate, 5/8 in the file" in what


def test_a_regular_stencil_is_named_by_its_table_and_key() -> None:
    """Loop's regular edge stencil (3/8, 3/8, 1/8, 1/8) recorded, another endpoint weight built."""
    recorded = _definition(LOOP, 5, alpha="1/2")
    edge = {**recorded.regular["edge"], "endpoint": ExactValue.of_rational(fmpq(5, 16))}
    built = replace(recorded, regular={**recorded.regular, "edge": edge})
    assert difference(recorded, built, "the file") == (
        "the regular stencil [regular.edge] differs: its weight 'endpoint' is 3/8 in the certificate, 5/16 in the file"
    )


def test_catmull_clark_names_the_neighbour_a_weight_multiplies() -> None:
    """Catmull-Clark's [extraordinary.vertex] edge weight beta = 3/(2 n^2) = 3/50 at n = 5 (umlauf2000 Fig. 5.2)."""
    text = shipped_file("catmull-clark")
    what = difference(_definition(text, 5), _definition(text, 5, beta="1/10", gamma="1/100"), "the file")
    assert what.startswith("[extraordinary.vertex] (the extraordinary vertex rule) differs: its weight at ")
    centre = 1 - 5 * (3 / 50) - 5 * (1 / 100)
    assert "the centre is 13/20" in what and abs(centre - 13 / 20) < 1e-15


def test_the_n_gon_rule_in_frequency_form_is_named() -> None:
    text = shipped_file("doo-sabin")
    what = difference(_definition(text, 5), _definition(text, 5, mu="1/8"), "the file")
    assert what.startswith("[extraordinary.ngon] (the n-gon rule) differs")


def test_equal_rules_have_no_difference_to_name() -> None:
    """The negative control: the same definition differs nowhere (the canonical-form fallback says so)."""
    same = _definition(LOOP, 5, alpha="1/2")
    assert difference(same, same, "the file") == "their canonical forms differ"


def test_check_against_another_scheme_file_names_the_rule(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """End to end: a certificate of alpha = 1/2 checked against a file with alpha = 5/8 fails, naming the rule."""
    mine = tmp_path / "mine.toml"
    mine.write_text(LOOP.replace('name = "loop"', 'name = "my-loop"'), encoding="utf-8")
    certificate = rigsub.certify(load_scheme(mine, {"alpha": "1/2"}), 5).certificate
    path = tmp_path / "c.json"
    path.write_text(json.dumps(certificate), encoding="utf-8")
    other = tmp_path / "other.toml"
    text = mine.read_text(encoding="utf-8")  # the certificate's alpha = 1/2 applies to both: centre 1/2 vs 3/8
    text = text.replace('center = "alpha"', 'center = "alpha/2 + 1/8"').replace(
        '"(1 - alpha)/n"', '"(7/8 - alpha/2)/n"'
    )
    other.write_text(text, encoding="utf-8")
    code = main(["check", "--scheme-file", str(other), str(path), "--json", "--progress", "never"])
    report = json.loads(capsys.readouterr().out)
    assert code == 1 and not report["ok"]
    reason = report["reasons"][0]
    assert "[extraordinary.vertex] (the extraordinary vertex rule) differs" in reason
    assert "its weight at the centre is 1/2 in the certificate, 3/8 in the file" in reason


def test_a_shipped_scheme_binding_names_the_rule() -> None:
    """A loop certificate relabelled with Warren's alpha = 3/8 + ... is not rigsub's loop with that alpha."""
    certificate = rigsub.certify("loop", 5, alpha="1/2").certificate
    from rigsub.kernel.model import read_certificate

    parsed = read_certificate(json.dumps(certificate))
    relabelled = replace(parsed, scheme=replace(parsed.scheme, params={"alpha": "5/8"}))
    binding = bind_to_scheme(relabelled)
    assert binding.bound is False
    assert binding.note.endswith("its weight at the centre is 1/2 in the certificate, 5/8 in rigsub's rules")


def test_a_boundary_binding_names_the_weight() -> None:
    """loop-boundary at k = 2 with beta 5/8 (Hoppe's) against rigsub's default: the weight 'beta' is named."""
    scheme = get_scheme("loop-boundary", {})
    assert isinstance(scheme, BoundaryScheme)
    from rigsub.analysis.boundary.certify import analyse_rules

    result = analyse_rules(scheme.boundary_rules(2))
    certificate = build_boundary_certificate(result, scheme)
    assert bind_boundary(certificate).bound is True
    other = replace(certificate, scheme=replace(certificate.scheme, params={"beta": "5/8"}))
    binding = bind_boundary(other)
    assert binding.bound is False and "the weight 'beta' differs: " in binding.note
    assert binding.note.endswith(", 5/8 in rigsub's rules")
    assert boundary_difference(certificate.scheme.definition, certificate.scheme.definition, "x") == (
        "their canonical forms differ"
    )
