"""The report of a store: structured JSON with exact decimal balls, changes in ranges by kind, and figures whose
content (markers per verdict, p* = ∞, λ − μ, warm-up tasks, labels) is read back from the SVG."""

from __future__ import annotations

import json
import shutil
import sqlite3
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from decimal import Decimal
from pathlib import Path
from typing import Any

import mpmath
import pytest

from rigsub.cli import main
from rigsub.sweep.engine import sweep
from rigsub.sweep.store import Store
from rigsub.sweep.tasks import Task

SVG = "{http://www.w3.org/2000/svg}"
XLINK = "{http://www.w3.org/1999/xlink}"
mpmath.mp.dps = 60


def loop_lambda(n: int) -> mpmath.mpf:
    """Loop's subdominant eigenvalue 3/8 + cos(2π/n)/4 (loop1987; umlauf2000 Sect. 5)."""
    return mpmath.mpf(3) / 8 + mpmath.cos(2 * mpmath.pi / n) / 4


def loop_block2(n: int) -> mpmath.mpf:
    """The eigenvalue of Loop's Fourier block 2, 3/8 + cos(4π/n)/4: μ for n ≥ 7."""
    return mpmath.mpf(3) / 8 + mpmath.cos(4 * mpmath.pi / n) / 4


def p_star(lam: mpmath.mpf, mu: mpmath.mpf) -> mpmath.mpf:
    """p* = 2 ln λ / (2 ln λ − ln μ) where μ > λ² (DESIGN.md, curvature; karciauskas2004 Sect. 3)."""
    return 2 * mpmath.log(lam) / (2 * mpmath.log(lam) - mpmath.log(mu))


@pytest.fixture(scope="module")
def stores(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """Tonight's store: loop 3..12 (certified; p* = ∞ at 4, 5, 6), loop with alpha = 9/10 at 3..6 (refuted: a
    negative control) and loop alpha = 1/2 at n = 3 by the Bézier method at depth 0 (inconclusive). Last night's:
    loop 3..6 only, the rest alike. Tonight then loses alpha = 9/10 at 5..6 and loop n = 4 is inconclusive."""
    folder = tmp_path_factory.mktemp("report")
    before, now = folder / "before.db", folder / "now.db"
    with Store(before) as store:
        sweep(store, [Task("loop", (), n, 128, None, 6, "auto") for n in range(3, 13)], workers=1)
        sweep(store, [Task("loop", (("alpha", "9/10"),), n, 128, None, 6, "auto") for n in range(3, 7)], workers=1)
        sweep(store, [Task("loop", (("alpha", "1/2"),), 3, 128, None, 0, "bezier")], workers=1)
    shutil.copy(before, now)
    with sqlite3.connect(before) as db:
        db.execute("DELETE FROM results WHERE params = '{}' AND valence > 6")
    with sqlite3.connect(now) as db:
        db.execute("""DELETE FROM results WHERE params = '{"alpha":"9/10"}' AND valence >= 5""")
        db.execute(
            "UPDATE results SET verdict = 'inconclusive', reason = 'undecided' WHERE params = '{}' AND valence = 4"
        )
    return before, now


@pytest.fixture(scope="module")
def figures(stores: tuple[Path, Path], tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Tonight's report with every figure in SVG (read back by the tests)."""
    before, now = stores
    out = tmp_path_factory.mktemp("figures")
    assert main(["report", str(now), "--against", str(before), "--out", str(out), "--format", "svg"]) == 1
    return out


def report_json(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, dict[str, Any]]:
    capsys.readouterr()
    code = main(["report", *argv, "--json"])
    return code, json.loads(capsys.readouterr().out)


def inside(ball: dict[str, str], value: mpmath.mpf) -> bool:
    mid, rad = mpmath.mpf(ball["mid"]), mpmath.mpf(ball["rad"])
    return bool(abs(mid - value) <= rad + mpmath.mpf(10) ** -55)


def test_json_is_the_structured_report_with_exact_decimal_balls(
    stores: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    before, _ = stores
    code, data = report_json(capsys, str(before))
    assert code == 0 and data["changes"] is None and data["worse"] == [] and data["missing"] == []
    summaries = {s["scheme"]: s for s in data["summaries"]}
    assert summaries["loop(alpha=9/10)"]["valences"]["refuted"] == [[3, 6]]
    assert summaries["loop(alpha=9/10)"]["counts"] == {"certified": 0, "refuted": 4, "inconclusive": 0, "error": 0}
    assert summaries["loop(alpha=1/2)"]["valences"]["inconclusive"] == [[3, 3]]
    assert summaries["loop"]["valences"]["certified"] == [[3, 6]]
    rows = {(r["scheme"], r["valence"]): r for r in data["valences"]}
    for n in range(3, 7):
        row = rows[("loop", n)]
        assert inside(row["lambda"], loop_lambda(n)), n
        for name in ("lambda", "mu", "gap"):  # decimals, not fractions; short enough to read
            assert "/" not in row[name]["mid"] and len(row[name]["mid"]) < 60 and Decimal(row[name]["rad"]) < 1e-35
        assert inside(row["gap"], mpmath.mpf(row["lambda"]["mid"]) - mpmath.mpf(row["mu"]["mid"]))
    refuted = rows[("loop(alpha=9/10)", 5)]
    assert refuted["verdict"] == "refuted" and refuted["mu"] is None and refuted["gap"] is None
    # the smallest gap of loop 3..6 is n = 3: λ − μ = 1/4 − 1/8, exact
    assert summaries["loop"]["smallest_gap"] == {"valence": 3, "gap": {"mid": "0.125", "rad": "0"}}


def test_json_values_match_loops_closed_forms_and_p_star_infinity(
    stores: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    _, now = stores
    with sqlite3.connect(now) as db:  # tonight's loop rows 7..12 are new; read the whole of tonight
        assert db.execute("SELECT COUNT(*) FROM results WHERE params = '{}'").fetchone()[0] == 10
    _, data = report_json(capsys, str(now))
    rows = {r["valence"]: r for r in data["valences"] if r["scheme"] == "loop"}
    for n in range(7, 13):
        lam, mu = loop_lambda(n), loop_block2(n)
        assert inside(rows[n]["lambda"], lam) and inside(rows[n]["mu"], mu) and inside(rows[n]["gap"], lam - mu)
        assert inside(rows[n]["p_star"], p_star(lam, mu)), n
    infinite = {n for n, r in rows.items() if r["p_star"] == "inf"}
    bounded = {n for n in range(4, 13) if loop_block2(n) <= loop_lambda(n) ** 2 + mpmath.mpf(10) ** -50}
    assert infinite == bounded == {4, 5, 6}
    assert inside(rows[3]["p_star"], p_star(loop_lambda(3), mpmath.mpf(1) / 8))


def test_report_balls_are_short_and_contain_the_stored_ones(
    stores: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    from fractions import Fraction

    _, now = stores
    _, data = report_json(capsys, str(now))
    shown = {(r["scheme"], r["valence"]): r for r in data["valences"]}
    with Store(now, read_only=True) as store:
        for row in store.rows():
            for name, text in (("lambda", row.lambda_), ("mu", row.mu), ("p_star", row.p_star)):
                kept, ball = None if text is None else json.loads(text), shown[(row.label(), row.valence)][name]
                if not isinstance(kept, dict):
                    assert ball == kept
                    continue
                assert len(Decimal(ball["mid"]).as_tuple().digits) <= 40 and len(ball["rad"]) <= 8
                low, high = Fraction(kept["mid"]) - Fraction(kept["rad"]), Fraction(kept["mid"]) + Fraction(kept["rad"])
                assert Fraction(ball["mid"]) - Fraction(ball["rad"]) <= low and high <= Fraction(
                    ball["mid"]
                ) + Fraction(ball["rad"])


def test_a_long_midpoint_is_rounded_outward() -> None:
    from rigsub.sweep.values import readable

    long = {"mid": "3." + "9" * 93 + "33247784", "rad": "1.82758343e-307"}  # p* = 4, at a high precision
    assert readable(long) == {"mid": "4", "rad": "6.7e-94"}  # 4 − mid = (1 − 0.33247784)·10^-93, rounded up
    assert readable({"mid": "0.125", "rad": "0"}) == {"mid": "0.125", "rad": "0"}  # short enough: as stored
    assert readable("inf") == "inf" and readable(None) is None


def test_changes_come_in_ranges_and_missing_is_counted_apart_from_worse(
    stores: tuple[Path, Path], capsys: pytest.CaptureFixture[str], figures: Path
) -> None:
    before, now = stores
    code, data = report_json(capsys, str(now), "--against", str(before))
    assert code == 1
    assert data["changes"]["counts"] == {"worse": 1, "missing": 2, "better": 0, "enclosure": 0, "new": 6}
    groups = [(g["scheme"], g["valences"], g["before"], g["after"], g["kind"]) for g in data["changes"]["groups"]]
    assert groups == [
        ("loop", [[4, 4]], "certified", "inconclusive", "worse"),
        ("loop", [[7, 12]], "new", "certified", "new"),
        ("loop(alpha=9/10)", [[5, 6]], "refuted", "missing", "missing"),
    ]
    assert data["worse"] == [{"scheme": "loop", "valence": 4}]
    assert data["missing"] == [
        {"scheme": "loop(alpha=9/10)", "valence": 5},
        {"scheme": "loop(alpha=9/10)", "valence": 6},
    ]
    text = (figures / "report.md").read_text(encoding="utf-8")
    assert "9 valences changed: 1 worse, 2 missing, 6 new." in text
    assert "| loop | 7..12 | new | certified | new | not in the previous store |" in text
    assert "| loop(alpha=9/10) | 5..6 | refuted | missing | **missing** |" in text
    assert "| loop | 4 | certified | inconclusive | **worse** | undecided |" in text
    assert json.loads((figures / "report.json").read_text(encoding="utf-8"))["changes"] == data["changes"]
    assert "![p_star](p_star.svg)" in text and "![gap](gap.svg)" in text
    # the same store against itself: nothing changed, exit 0
    code, same = report_json(capsys, str(now), "--against", str(now))
    assert code == 0 and same["changes"] == {"counts": dict.fromkeys(same["changes"]["counts"], 0), "groups": []}


# -- the figures, read back from their SVG -------------------------------------------------------------------------


def svg(path: Path) -> ET.Element:
    return ET.parse(path).getroot()


def markers(root: ET.Element, gid: str) -> list[tuple[float, float]]:
    """The (x, y) of every marker of the group with this id (matplotlib writes one <use> per marker)."""
    groups = [g for g in root.iter(f"{SVG}g") if g.get("id") == gid]
    assert len(groups) == 1, f"no group {gid}"
    return [(float(u.get("x", 0)), float(u.get("y", 0))) for u in groups[0].iter(f"{SVG}use")]


def marker_shape(root: ET.Element, gid: str) -> str:
    """The path of the marker a group uses."""
    (group,) = [g for g in root.iter(f"{SVG}g") if g.get("id") == gid]
    (path,) = list(group.iter(f"{SVG}path"))[:1]
    return path.get("d", "")


def texts(root: ET.Element) -> list[str]:
    return ["".join(t.itertext()) for t in root.iter(f"{SVG}text")]


def gids(root: ET.Element) -> set[str]:
    return {g.get("id", "") for g in root.iter(f"{SVG}g") if ":" in g.get("id", "")}


def test_every_figure_has_labelled_axes(figures: Path) -> None:
    for stem in ("lambda", "mu", "gap", "p_star", "seconds"):
        assert "valence n" in texts(svg(figures / f"{stem}.svg")), stem
    assert "wall-clock time per valence [s]" in texts(svg(figures / "seconds.svg"))
    assert "λ − μ (dimensionless)" in texts(svg(figures / "gap.svg"))
    assert "λ (dimensionless)" in texts(svg(figures / "lambda.svg"))
    assert "p* (dimensionless)" in texts(svg(figures / "p_star.svg"))


def test_figures_are_written_in_every_format_asked(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    import matplotlib.image

    from rigsub.ui.report_plot import QUANTITIES, Curve, Point, plot_curves

    curve = Curve("loop", tuple(Point(n, "certified", float(loop_lambda(n))) for n in range(3, 9)))
    written = plot_curves([curve], QUANTITIES["lambda"], tmp_path / "lambda", ["png", "pdf", "svg"])
    assert [p.name for p in written] == ["lambda.png", "lambda.pdf", "lambda.svg"]
    assert written[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and written[1].read_bytes()[:5] == b"%PDF-"
    height, width, _ = matplotlib.image.imread(written[0]).shape
    assert width > 800 and height > 400
    assert b"subdominant eigenvalue" in written[2].read_bytes()  # SVG text stays text


def test_verdicts_have_their_own_markers_and_legend(figures: Path) -> None:
    root = svg(figures / "lambda.svg")
    assert len(markers(root, "lambda:loop:certified")) == 9  # 3, 5..12 (n = 4 is inconclusive tonight)
    assert len(markers(root, "lambda:loop:inconclusive")) == 1
    assert len(markers(root, "lambda:loop(alpha=9/10):refuted")) == 2  # 3, 4 (5, 6 are missing tonight)
    assert len(markers(root, "lambda:loop(alpha=1/2):inconclusive")) == 1
    shapes = {k: marker_shape(root, f"lambda:loop:{k}") for k in ("certified", "inconclusive")}
    assert shapes["certified"] != shapes["inconclusive"]
    assert marker_shape(root, "lambda:loop(alpha=9/10):refuted") not in shapes.values()
    assert {"certified", "refuted", "inconclusive"} <= set(texts(root))
    assert not any(g.endswith(":error") for g in gids(root))


def test_p_star_infinity_is_drawn_on_the_top_edge_labelled_infinity(figures: Path) -> None:
    root = svg(figures / "p_star.svg")
    infinite = markers(root, "p_star:loop:inf")
    finite = markers(root, "p_star:loop:certified")
    undecided = markers(root, "p_star:loop:inf:inconclusive")
    assert len(infinite) == 2 and len(undecided) == 1 and len(finite) == 7  # ∞ at 5, 6; 4 inconclusive tonight
    assert len({round(y, 3) for _, y in infinite + undecided}) == 1
    assert all(infinite[0][1] < y for _, y in finite)  # SVG y grows downwards: ∞ above every finite p*
    assert {"∞", "p* = ∞ (bounded curvature)", "p* = ∞, inconclusive"} <= set(texts(root))


def test_the_gap_figure_draws_lambda_minus_mu(figures: Path, stores: tuple[Path, Path]) -> None:
    root = svg(figures / "gap.svg")
    points = sorted(markers(root, "gap:loop:certified"))
    valences = [3, *range(5, 13)]
    values = [loop_lambda(3) - mpmath.mpf(1) / 8] + [
        loop_lambda(n) - max(loop_block2(n), loop_lambda(n) ** 2) for n in valences[1:]
    ]
    # x and y are affine images of n and λ − μ: fit on two points, check every other within half a pixel
    (x0, y0), (x1, y1) = points[0], points[-1]
    for (x, y), n, g in zip(points, valences, values, strict=True):
        assert abs(x - (x0 + (x1 - x0) * (n - 3) / (12 - 3))) < 0.5, n
        expected = y0 + (y1 - y0) * float((g - values[0]) / (values[-1] - values[0]))
        assert abs(y - expected) < 0.5, (n, y, expected)


def test_the_first_task_of_each_worker_is_marked_in_the_time_figure(figures: Path) -> None:
    root = svg(figures / "seconds.svg")
    assert len(markers(root, "seconds:loop:warm-up")) == 1  # n = 12, started first by its worker
    assert len(markers(root, "seconds:loop:certified")) == 8
    assert "first task of a worker (start-up included)" in texts(root)
    text = (figures / "report.md").read_text(encoding="utf-8")
    assert "Times leave out the first task of each worker" in text and "loop n = 12" in text


def test_enclosures_wider_than_the_line_get_error_bars() -> None:
    pytest.importorskip("matplotlib")
    from rigsub.ui.report_plot import QUANTITIES, Curve, Point, plot_curves

    def draw(rad: float, folder: Path) -> ET.Element:
        points = tuple(Point(n, "certified", 0.1 * n, rad) for n in range(3, 9))
        (path,) = plot_curves([Curve("s", points)], QUANTITIES["lambda"], folder / f"r{rad}", ["svg"])
        return svg(path)

    folder = Path(pytest.importorskip("tempfile").mkdtemp())
    wide, narrow = draw(0.05, folder), draw(1e-40, folder)
    assert "lambda:s:enclosure" in gids(wide) and "error bars: the enclosures wider than the line" in texts(wide)
    assert "lambda:s:enclosure" not in gids(narrow)
    assert "enclosures: radius ≤ 1.0e-40, narrower than the markers" in texts(narrow)


def test_unknown_formats_are_usage_errors(stores: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    before, _ = stores
    capsys.readouterr()
    assert main(["report", str(before), "--out", str(before.parent / "x"), "--format", "png,gif"]) == 2
    err = capsys.readouterr().err
    assert "--format 'png,gif': unknown image format (accepted: png, svg, pdf" in err and len(err.splitlines()) == 1


def test_the_plot_caption_says_what_is_drawn(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "loop7.svg"
    assert main(["plot", "loop", "--valence", "7", "--out", str(target), "--rings", "3"]) == 0
    words = texts(svg(target))
    (title,) = [w for w in words if w.startswith("characteristic map of loop, n = 7 (certified), λ = ")]
    assert abs(mpmath.mpf(title.rsplit("= ", 1)[1]) - loop_lambda(7)) < 1e-6
    assert "control net of segment 0 (red) and its 6 rotations (grey)" in words
    assert "3 rings of the map, ring m scaled by λᵐ (segment 0 orange)" in words
    assert words.count("x₁ (dimensionless)") == 2


@pytest.fixture
def no_matplotlib(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "matplotlib" else real(name, *a))
    yield


def test_without_matplotlib_the_report_has_no_figures_but_its_files(
    stores: tuple[Path, Path], tmp_path: Path, no_matplotlib: None, capsys: pytest.CaptureFixture[str]
) -> None:
    before, _ = stores
    assert main(["report", str(before), "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.json", "report.md"]
    assert "no figures" in capsys.readouterr().err


def test_the_c1_map_draws_the_verdicts_of_the_parameter_sweep(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("matplotlib")
    from rigsub.sweep.figures import grid
    from rigsub.sweep.report import build_report
    from rigsub.ui.report_plot import plot_c1_map

    store = tmp_path / "grid.db"
    argv = ["sweep", "loop", "-n", "3..4", "--param", "alpha=0..1:5", "--store", str(store), "--workers", "1"]
    assert main([*argv, "--progress", "never"]) == 1  # refuted cells
    code, data = report_json(capsys, str(store))
    (c1,) = data["c1_maps"]
    assert code == 0 and c1["parameter"] == "alpha" and c1["values"] == ["0", "1/4", "1/2", "3/4", "1"]
    with Store(store, read_only=True) as opened:
        (mapped,) = build_report(opened, None).maps
    (path,) = plot_c1_map(grid(mapped), tmp_path / "c1-map-loop", ["svg"])
    root = svg(path)
    assert {"C1 map of loop", "parameter alpha", "valence n", "certified", "refuted"} <= set(texts(root))
    for n in (3, 4):
        refuted = c1["verdicts"][str(n)].count("refuted")
        certified = c1["verdicts"][str(n)].count("certified")
        assert 0 < refuted < 5 and refuted + certified == 5, c1["verdicts"]
        assert len(markers(root, f"λ:n={n}:refuted")) == refuted
        assert len(markers(root, f"λ:n={n}:certified")) == certified


@pytest.mark.parametrize(
    ("column", "value", "fragment"),
    [
        ("lambda", "garbage", "malformed lambda ('garbage'"),
        ("mu", '{"mid": "x"}', "malformed mu"),
        ("lambda", '{"mid": "1", "rad": "-1"}', "malformed lambda"),
        ("verdict", "bogus", "holds verdict 'bogus'"),
        ("valence", "-5", "n=-5"),
    ],
)
def test_a_damaged_store_is_refused_in_one_line_naming_the_row(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], column: str, value: str, fragment: str
) -> None:
    """A row the sweep never writes (edited by hand, or damaged) ends the report with one line naming the row and
    the column, exit 2 (bad input), never a traceback nor exit 1 (which says a verdict got worse)."""
    store = tmp_path / "s.db"
    assert main(["sweep", "loop", "-n", "3..5", "--store", str(store), "--workers", "1", "--progress", "never"]) == 0
    with sqlite3.connect(store) as db:
        db.execute(
            f"update results set {column} = ? where valence = 4", (int(value) if column == "valence" else value,)
        )
    capsys.readouterr()
    assert main(["report", str(store)]) == 2
    err = capsys.readouterr().err
    assert fragment in err and "damaged" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_quiet_report_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--quiet: the report is one line, its valences per verdict (midpoint n = 3 is refuted: umlauf2000 §5)."""
    store = tmp_path / "s.db"
    for name, span in (("loop", "3..6"), ("midpoint", "3..5")):
        main(["sweep", name, "-n", span, "--store", str(store), "--workers", "1", "--progress", "never", "-q"])
    capsys.readouterr()
    assert main(["report", str(store), "-q"]) == 0
    assert capsys.readouterr().out == f"report of {store}: certified 6, refuted 1\n"
