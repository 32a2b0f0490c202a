"""Bounded work (issue 9 §2): every size a certificate states is validated before the work that grows with it, and
files are read safely. The tests are timing-free: each asserts the rejection and its reason, with the expensive step
replaced by a tripwire that fails the test if it is reached."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from rigsub.check import check_certificate, numbers
from rigsub.check.files import Unreadable, read_bounded
from rigsub.check.neighbourhood import Neighbourhood
from rigsub.kernel.encoding import read_rational
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.limits import MAX_FILE_BYTES, MAX_ITEMS, MAX_PROOF_STEPS, max_order
from tests.forging import Data, accepted, genuine, rehash, rejected


@pytest.fixture(scope="module")
def loop5() -> Data:
    return genuine("loop", 5)


@pytest.fixture(scope="module")
def cc5() -> Data:
    return genuine("catmull-clark", 5, "all")


def copy_of(data: Data) -> Data:
    return json.loads(json.dumps(data))  # type: ignore[no-any-return]


class Tripwire(Exception):
    """Raised by a step that the limit under test must keep from running."""


def trip(*_: Any, **__: Any) -> Any:
    raise Tripwire("an expensive step ran before the limit was validated")


@pytest.fixture
def no_checking(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any work past reading the certificate trips (the limit must be a schema limit)."""
    monkeypatch.setattr("rigsub.check.verify._Checker.__init__", trip)


@pytest.fixture
def no_neighbourhood(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(Neighbourhood, "_labels", trip)


def bounded_fields(monkeypatch: pytest.MonkeyPatch, bound: int) -> None:
    """The checker's fields Q(zeta_N) trip for N > bound (before the N-th cyclotomic polynomial is built)."""
    original = numbers._modulus

    def modulus(order: int) -> Any:
        if order > bound:
            raise Tripwire(f"Q(zeta_{order}) was built")
        return original(order)

    monkeypatch.setattr(numbers, "_modulus", modulus)


# -- sizes validated by the schema, before any work -----------------------------------------------------------------


@pytest.mark.usefixtures("no_checking")
@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (lambda d: d.update(depth=2**40), "depth must be an integer in 0..16, got 1099511627776"),
        (lambda d: d.update(depth=4 * 10**9), "depth must be an integer in 0..16"),
        (lambda d: d.update(valence=10**7), "valence must be an integer in 3..100000, got 10000000"),
        (lambda d: d["scheme"]["definition"].update(valence=10**7), "scheme.definition.valence must be an integer"),
        (lambda d: d.update(precision=10**6), "precision must be an integer in 32..2048"),
        (
            lambda d: d["scheme"]["definition"]["extraordinary"][0]["row"][0].update(
                weight={"order": 1000000, "coeffs": ["1"]}
            ),
            "scheme.definition.extraordinary[0].row[0].weight.order must be an integer in 1..400000",
        ),
        (
            lambda d: d["scheme"]["definition"]["extraordinary"][0]["row"][0].update(
                weight={"order": 7, "coeffs": ["0"] * 8}
            ),
            "coeffs must be a list of at most 7 rationals",
        ),
        (lambda d: d["scheme"]["definition"].update(radius="1" + "0" * 20001), "scheme.definition.radius"),
        (lambda d: d["spectrum"].update(mu={"mid": "1*2^-1000001", "rad": "0*2^0"}), "dyadic exponent"),
        (lambda d: d["spectrum"].update(mu={"mid": "9" * 20002 + "*2^0", "rad": "0*2^0"}), "more than 20000 digits"),
        (lambda d: d["claim"].update(reason="x" * 10001), "claim.reason is longer than 10000 characters"),
        (lambda d: d["eigenvector"].update(labels=[0] * (MAX_ITEMS + 1)), "eigenvector.labels holds more than"),
        (lambda d: d["cones"].update(nets=[{}] * 5), "cones.nets holds 5 entries, at most 4"),
        (
            lambda d: d["characteristic_map"]["regularity"].update(trees=["+"] * (MAX_PROOF_STEPS + 1)),
            f"hold more than {MAX_PROOF_STEPS} proof steps",
        ),
        (lambda d: d["characteristic_map"]["regularity"].update(trees=[deep(17)]), "a tree deeper than 16 levels"),
        (lambda d: d["characteristic_map"]["regularity"].update(trees=[deep(3000)]), "regularity.trees[0]"),
        (lambda d: d["characteristic_map"]["regularity"]["trees"].__setitem__(0, ["+"] * 5), "1 to 4 subtrees"),
    ],
)
def test_sizes_are_validated_before_any_work(cc5: Data, edit: Any, reason: str) -> None:
    data = copy_of(cc5)
    edit(data)
    rejected(data, reason)


def deep(levels: int) -> Any:
    tree: Any = "+"
    for _ in range(levels):
        tree = [tree, "+", "+", "+"]
    return tree


@pytest.mark.usefixtures("no_checking")
def test_deeply_nested_json_is_refused(loop5: Data) -> None:
    text = json.dumps(loop5)
    nested = text.replace('"reason":', '"reason":' + "[" * 100000 + "]" * 100000 + ',"x":', 1)
    rejected(nested, "malformed certificate")


@pytest.mark.usefixtures("no_neighbourhood")
@pytest.mark.parametrize("radius", ["50", "9", "0", "-1", "1/7"])
def test_the_radius_is_validated_before_the_neighbourhood_is_built(loop5: Data, radius: str) -> None:
    data = copy_of(loop5)
    data["scheme"]["definition"]["radius"] = radius
    rejected(rehash(data), "scheme.definition.radius must be a multiple of 1/6 in (0, 8]")


def test_a_field_beyond_the_valence_bound_is_refused_before_it_is_built(
    loop5: Data, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A weight in Q(zeta_400000) is within the schema, but not for valence 5 (bound max(16 n, 4096))."""
    bounded_fields(monkeypatch, max_order(5))
    data = copy_of(loop5)
    data["scheme"]["definition"]["extraordinary"][0]["row"][0]["weight"] = {"order": 400000, "coeffs": ["0", "1"]}
    rejected(rehash(data), "beyond the bound 4096 for valence 5")


@pytest.mark.parametrize(("p", "q"), [(4093, 4091), (4093, 5), (7, 4091)])
def test_weights_whose_fields_combine_beyond_the_bound_are_refused(
    loop5: Data, monkeypatch: pytest.MonkeyPatch, p: int, q: int
) -> None:
    """Two weights each within the bound for valence 5, whose sum lies in Q(zeta_lcm) far beyond it (4093 * 4091 is
    16.7 million: building that field took minutes, three such primes exhaust memory). All the exact numbers of a
    certificate lie in one field Q(zeta_N), N the lcm of the valence and of every order recorded, within the bound."""
    bounded_fields(monkeypatch, max_order(5))
    data = copy_of(loop5)
    row = data["scheme"]["definition"]["extraordinary"][0]["row"]
    row.append({"at": [6, 6], "sector": 0, "weight": {"order": p, "coeffs": ["0", "1/1000"]}})
    row.append({"at": [6, 6], "sector": 1, "weight": {"order": q, "coeffs": ["0", "-1/1000"]}})
    rejected(rehash(data), "scheme.definition.extraordinary[0].row[", "beyond the bound 4096 for valence 5")


def test_an_exact_value_outside_the_certificates_field_is_refused(loop5: Data, monkeypatch: pytest.MonkeyPatch) -> None:
    bounded_fields(monkeypatch, max_order(5))
    data = copy_of(loop5)
    entry = data["spectrum"]["blocks"][1]["eigenvalues"][0]
    entry["exact"] = {"order": 4093, "coeffs": ["0"]}
    rejected(data, "spectrum.blocks[1].eigenvalues[0].exact", "beyond the bound 4096 for valence 5")


def test_a_stated_row_lists_each_point_once(loop5: Data) -> None:
    """Padding a row with repeated (here zero) entries made the work grow with the file, not with the row (each entry
    costs n labels: 10^4 entries at n = 1000 took 74 s)."""
    for duplicate in (
        {"at": [6, 0], "sector": None, "weight": "0"},
        {"at": [6, 0], "sector": 2, "weight": "0"},
        {"at": "centre", "sector": None, "weight": "0"},
    ):
        data = copy_of(loop5)
        data["scheme"]["definition"]["extraordinary"][0]["row"].append(duplicate)
        rejected(rehash(data), "scheme.definition.extraordinary[0].row[2]", "listed twice")


def test_recorded_masks_list_nonzero_weights_only(cc5: Data) -> None:
    """A zero weight does not change a mask, but each one multiplies the work of the impulse norm by the mask size
    at every step: a mask is its nonzero entries."""
    data = copy_of(cc5)
    mask = data["cones"]["difference_schemes"][0]["contractions"][0]["mask"]
    mask.extend({"index": [100 + k, 0], "weight": "0"} for k in range(3))
    rejected(data, "cones.difference_schemes[0].contractions[0].mask", "zero weight")
    data = copy_of(cc5)
    data["cones"]["difference_schemes"][1]["mask"].append({"index": [50, 50], "weight": "0"})
    rejected(data, "cones.difference_schemes[1].mask", "zero weight")


# -- files --------------------------------------------------------------------------------------------------------


def run_checker(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "rigsub.check", *args], capture_output=True, text=True, timeout=120, check=False
    )


@pytest.mark.skipif(not hasattr(os, "mkfifo") or not os.path.exists("/dev/zero"), reason="needs POSIX FIFOs")
def test_a_directory_with_a_device_link_and_a_fifo_is_checked_without_blocking(loop5: Data, tmp_path: Path) -> None:
    (tmp_path / "genuine.json").write_text(json.dumps(loop5))
    (tmp_path / "zero.json").symlink_to("/dev/zero")
    os.mkfifo(tmp_path / "pipe.json")
    done = run_checker(str(tmp_path))
    assert done.returncode == 1, done.stdout + done.stderr
    assert "Traceback" not in done.stderr, done.stderr
    lines = {line.split()[1].rstrip(":"): line for line in done.stdout.splitlines()}
    assert lines[str(tmp_path / "genuine.json")].startswith("ok")
    for name in ("zero.json", "pipe.json"):
        line = lines[str(tmp_path / name)]
        assert line.startswith("FAILED") and "not a regular file" in line, line
    # named directly, not through a directory
    done = run_checker(str(tmp_path / "zero.json"), str(tmp_path / "pipe.json"))
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stdout.count("not a regular file") == 2, done.stdout


def test_a_file_over_the_size_cap_is_refused_unread(tmp_path: Path) -> None:
    big = tmp_path / "big.json"
    with big.open("wb") as f:
        f.truncate(MAX_FILE_BYTES + 1)  # sparse: nothing is written
    with pytest.raises(Unreadable, match=f"larger than {MAX_FILE_BYTES} bytes"):
        read_bounded(big)
    done = run_checker(str(big))
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert f"larger than {MAX_FILE_BYTES} bytes" in done.stdout
    small = tmp_path / "small.json"
    small.write_text("{}" * 100)
    with pytest.raises(Unreadable, match="larger than 100 bytes"):
        read_bounded(small, limit=100)
    assert read_bounded(small, limit=200) == b"{}" * 100


def test_genuine_files_check_from_the_command_line(loop5: Data, tmp_path: Path) -> None:
    path = tmp_path / "loop-5.json"
    path.write_text(json.dumps(loop5))
    done = run_checker("--json", str(path))
    assert done.returncode == 0, done.stdout + done.stderr
    report = json.loads(done.stdout)
    assert report["ok"] and report["verdict"] == "certified"
    accepted(path.read_bytes(), "certified")
    assert not check_certificate(path.read_bytes()[:-1]).ok


@pytest.mark.parametrize(
    ("text", "ok"),
    [("9" * 20000, True), ("-" + "9" * 20000, True), ("9" * 20001, False), ("1/" + "9" * 20001, False)],
)
def test_integers_are_bounded_in_digits(text: str, ok: bool) -> None:
    if ok:
        assert read_rational(text, "x") != 0
    else:
        with pytest.raises(SchemaError, match="more than 20000 digits"):
            read_rational(text, "x")


def test_output_degrades_to_escapes_on_a_non_utf8_terminal(cc5: Data, tmp_path: Path) -> None:
    data = copy_of(cc5)
    data["cones"]["difference_schemes"][0]["mask"][0]["weight"] = "1/17"  # the reason names a ∇-difference mask
    path = tmp_path / "forged-é.json"
    path.write_text(json.dumps(data))
    env = {**os.environ, "PYTHONIOENCODING": "ascii"}
    done = subprocess.run(
        [sys.executable, "-m", "rigsub.check", str(path)], capture_output=True, timeout=120, env=env, check=False
    )
    assert done.returncode == 1 and b"Traceback" not in done.stderr, done.stderr
    assert b"FAILED" in done.stdout and b"\\u2207" in done.stdout and b"does not factor" in done.stdout


def test_a_closed_pipe_ends_the_checker_quietly(loop5: Data, tmp_path: Path) -> None:
    for i in range(10):
        (tmp_path / f"loop-{i}.json").write_text(json.dumps(loop5))
    process = subprocess.Popen(
        [sys.executable, "-m", "rigsub.check", str(tmp_path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    assert process.stdout is not None and process.stderr is not None
    first = process.stdout.readline()
    process.stdout.close()  # the reader goes away (as `| head -1` does)
    _, errors = process.communicate(timeout=120)
    assert first.startswith(b"ok")
    assert b"Traceback" not in errors and b"BrokenPipe" not in errors, errors
    assert process.returncode == 1  # not every certificate was checked


def test_winding_pieces_share_their_edge_curve(loop5: Data, monkeypatch: pytest.MonkeyPatch) -> None:
    """Many dyadic winding pieces (a genuine subdivision of both boundary edges): each edge's curve is restricted
    once, not once per piece (the per-piece work was a bivariate evaluation in Python fractions: 3 ms a piece)."""
    from rigsub.check import pieces, winding

    calls: list[int] = []
    original = pieces.along_segment

    def counted(*args: Any) -> Any:
        calls.append(1)
        return original(*args)

    monkeypatch.setattr(winding, "along_segment", counted)
    data = copy_of(loop5)
    data["depth"] = 10
    k = 64
    data["characteristic_map"]["winding"]["pieces"] = [
        {"edge": e, "start": f"{i}/{k}", "end": f"{i + 1}/{k}"} for e in (0, 1) for i in range(k)
    ]
    accepted(data, "certified")
    assert 0 < len(calls) <= 2 * 4  # two edges, at most one restriction each per precision tried


@pytest.mark.usefixtures("no_checking")
def test_a_json_integer_beyond_pythons_digit_limit_is_malformed_input(loop5: Data) -> None:
    """Python refuses to convert integers of more than 4300 digits; that is bad input, not a defect of the checker."""
    text = json.dumps(loop5).replace('"depth": 6', '"depth": ' + "9" * 5000, 1)
    assert "9" * 5000 in text
    rejected(text, "malformed certificate", "digits")


@pytest.mark.usefixtures("no_checking")
@pytest.mark.parametrize(
    ("field", "value", "shown"),
    [
        ("depth", 10**5000, "got <an integer of about 5001 digits>"),
        ("valence", [0] * 10**6, "valence must be an integer, got [0, 0, 0, 0, ...]"),
        ("precision", {"a": {"b": {"c": {"d": 1}}}}, "precision must be an integer, got {'a': {'b': {'c': {...}}}}"),
    ],
    ids=["huge-integer", "long-list", "deep-object"],
)
def test_rejections_show_any_python_value_briefly(loop5: Data, field: str, value: Any, shown: str) -> None:
    """A parsed certificate (the library's dict input) may hold what JSON text cannot: an integer beyond Python's
    4300-digit str() limit made the error message itself fail (reported as a checker defect)."""
    data = copy_of(loop5)
    data[field] = value
    rejected(data, shown)
