"""Red team, round 6: hostile scheme files, sweep stores, number spellings and boundary parameters.

Four classes of defect, each closed by one rule (the fourth is described where its tests start):

- **Numbers are ASCII.** ``str.isdigit`` accepts superscripts ('²') that ``int`` refuses, and ``\\d`` and ``int``
  accept every Unicode decimal digit ('٣' is 3): ``--valence ²`` and a file named ``1²1.json`` in a checked directory
  were tracebacks, ``--valence ٥`` or an expression ``٣/8`` were silently read as 5 and 3/8 (a second spelling of one
  number). The rule: every number rigsub reads from text is ASCII digits only (regexes spell ``[0-9]``, digit tests
  ask ``isascii()`` too).
- **An expression's values are bounded, not only its text and its powers.** Each expression was bounded in length,
  depth and power size, but parameters compose: ``p0 = p1*p1, p1 = p2*p2, ..., p60 = 1/2`` is (1/2)^(2^60), and
  reading it never ended; a power of a dense element of a large cyclotomic field (``cos(2*pi/99989)**3000``) took
  50 s and 590 MB, an inverse in Q(zeta_4001) seconds (quadratic in phi(N)). The rule
  (schemes/expressions.py): before every product, power, inverse and change of field the size of the result (its
  coefficients times their bits) or the inverse's work is estimated and refused over its bound, naming the key.
- **A store row is typed before it is used.** SQLite stores any type in any column: a row whose params were not a
  JSON object, whose seconds were text or whose certificate was an integer made ``check --store`` and ``report``
  tracebacks, and a 1.5 MB row whose certificate inflated to 1.5 GB took 4.6 GB of memory. The rule
  (sweep/store.py): every row read is checked column by column (a one-line error naming row and column: the store
  is damaged), and a certificate is inflated to at most MAX_FILE_BYTES, the bound of a certificate file.
"""

from __future__ import annotations

import json
import shutil
import sqlite3
import time
import zlib
from functools import cache
from pathlib import Path

import pytest
from flint import fmpq

import rigsub.sweep.store as store_module
from rigsub.cli import main
from rigsub.exact.cyclotomic import CyclotomicField
from rigsub.kernel.errors import RigsubError
from rigsub.schemes.expressions import parse_expression
from rigsub.schemes.file import load_scheme
from rigsub.sweep.store import Store

LOOP_FILE = """name = "v"
lattice = "triangle"
refinement = "primal"
{extra}
[parameters]
{parameters}
[regular]
vertex = {{ center = "5/8", edge = "1/16" }}
edge = {{ endpoint = "3/8", wing = "1/8" }}
[extraordinary.vertex]
center = "{center}"
edge = "(1 - ({center}))/n"
"""

DOO_SABIN_FILE = """name = "ds"
lattice = "quad"
refinement = "dual"
[regular]
face = {{ corner = "9/16", adjacent = "3/16", opposite = "1/16" }}
[extraordinary.ngon]
eigenvalues = {{ default = "1/4", "j=0" = "1", "j=1" = "1/2", {case} = "1/8" }}
"""


def loop_file(center: str = "a", parameters: str = 'a = "1/2"', extra: str = "") -> str:
    return LOOP_FILE.format(center=center, parameters=parameters, extra=extra)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out + err


# -- numbers are ASCII ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("valence", ["²", "٥", "5..٧", "３"])
def test_a_valence_in_other_digits_is_a_usage_error(capsys: pytest.CaptureFixture[str], valence: str) -> None:
    code, text = run(capsys, "spectrum", "loop", "--valence", valence)
    assert code == 2 and "malformed valence range" in text and "Traceback" not in text


def test_a_grid_count_in_other_digits_is_a_usage_error(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, text = run(capsys, "sweep", "loop", "-n", "5", "--param", "alpha=0..1:³", "--store", str(tmp_path / "s.db"))
    assert code == 2 and "has no count K" in text


@pytest.mark.parametrize("value", ["٣/8", "0.٣75"])
def test_a_parameter_in_other_digits_is_refused(capsys: pytest.CaptureFixture[str], value: str) -> None:
    code, text = run(capsys, "spectrum", "loop", "-n", "5", "--param", f"alpha={value}")
    assert code == 2 and "not an exact rational" in text
    code, _ = run(capsys, "spectrum", "loop", "-n", "5", "--param", "alpha=3/8")
    assert code == 0  # negative control: the ASCII spelling is read


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (loop_file(extra='valence = "²"'), "valence: '²' is not a valence"),
        (loop_file(extra='valence = "٥"'), "valence: '٥' is not a valence"),
        (loop_file(center="٣/8", parameters=""), "unexpected character '٣'"),
        (DOO_SABIN_FILE.format(case='"j=٣"'), "unknown case 'j=٣'"),
        (DOO_SABIN_FILE.format(case='"j=１"'), "unknown case 'j=１'"),
    ],
)
def test_a_scheme_file_number_in_other_digits_is_refused(text: str, message: str) -> None:
    with pytest.raises(RigsubError, match=message) as caught:
        load_scheme(text)
    assert "Traceback" not in str(caught.value)


@pytest.mark.parametrize("head", ['name = "v"', 'boundary = "loop-boundary"\nname = "b"'])
def test_a_deeply_nested_toml_value_is_a_one_line_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, head: str
) -> None:
    """tomllib recurses per level of nesting: 100000 nested arrays were a RecursionError traceback."""
    path = tmp_path / "deep.toml"
    path.write_text(f"{head}\nx = {'[' * 100_000}{']' * 100_000}\n")
    code, text = run(capsys, "schemes", "show", str(path))
    assert code == 2 and "malformed TOML: arrays or inline tables nested too deeply" in text
    path.write_text(f"{head}\nx = [[[1]]]\n")
    code, text = run(capsys, "schemes", "show", str(path))  # negative control: shallow nesting reaches the key check
    assert code == 2 and "nested too deeply" not in text and "'x'" in text


def test_the_ascii_spellings_of_those_files_load() -> None:
    """Negative control for the test above."""
    assert load_scheme(loop_file(extra='valence = "5"')).valences == (5,)
    assert load_scheme(loop_file(center="3/8", parameters="")) is not None
    assert load_scheme(DOO_SABIN_FILE.format(case='"j=3"')) is not None


def test_a_certificate_named_with_a_superscript_is_checked(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """natural_key sorted 1²1.json by int('²'): a traceback for the whole directory."""
    assert main(["certify", "loop", "-n", "4", "--out", str(tmp_path / "c"), "-q"]) == 0
    shutil.copy(tmp_path / "c" / "loop-n4.json", tmp_path / "c" / "1²1.json")
    capsys.readouterr()
    code, text = run(capsys, "check", str(tmp_path / "c"), "--workers", "1")
    assert code == 0 and "2 ok" in text


# -- expression values are bounded ---------------------------------------------------------------------------------


def _chain(levels: int) -> str:
    return "\n".join(f'p{i} = "p{i + 1}*p{i + 1}"' for i in range(levels)) + f'\np{levels} = "1/3"'


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (loop_file(center="p0", parameters=_chain(60)), r"parameters\.p\d+ \(n = 3\): the product at column \d+ would"),
        (loop_file(center="1/2 + (cos(2*pi/99989)/4)**3000/100"), "the power at column 26 would have about"),
        (loop_file(center="1/2 + cos(2*pi/99989)**2000/100"), "would have about"),
        (loop_file(center="1/2 + 1/(3 + cos(2*pi/4001))/100"), "the division at column 8 inverts an element of"),
    ],
)
def test_growing_values_are_refused_before_they_are_computed(text: str, message: str) -> None:
    start = time.process_time()
    with pytest.raises(RigsubError, match=message):
        load_scheme(text)
    assert time.process_time() - start < 5


def test_affordable_values_are_still_computed_exactly() -> None:
    """Negative controls: Loop's centre weight at the largest valences, an inverse in a field of degree 2002, a chain of
    parameters within the bound, each equal to an independent evaluation."""
    alpha = parse_expression("3/8 + (3/8 + cos(2*pi/n)/4)**2", "k")
    for n in (99991, 65536):
        c = CyclotomicField.of(n).cos2pi(1)
        assert alpha.evaluate(n) == (c / 4 + fmpq(3, 8)) * (c / 4 + fmpq(3, 8)) + fmpq(3, 8)
    inverse = parse_expression("1/(2 + cos(2*pi/n))", "k").evaluate(2003)
    assert inverse * (CyclotomicField.of(2003).cos2pi(1) + 2) == 1
    chained = load_scheme(loop_file(center="1/2 + p0", parameters=_chain(10)))
    assert chained.parameter_values(5)["p0"] == fmpq(1, 3 ** (2**10))


# -- store rows are typed before use -------------------------------------------------------------------------------


@cache
def _swept_store(folder: str) -> Path:
    store = Path(folder) / "s.db"
    assert main(["sweep", "loop", "-n", "3..5", "--store", str(store), "--workers", "1", "--progress", "never"]) == 0
    return store


@pytest.fixture
def store_copy(tmp_path_factory: pytest.TempPathFactory, tmp_path: Path) -> Path:
    source = _swept_store(str(tmp_path_factory.getbasetemp()))
    copy = tmp_path / "t.db"
    shutil.copy(source, copy)
    return copy


def _tamper(path: Path, assignment: str, value: object) -> None:
    db = sqlite3.connect(path)
    db.execute(f"UPDATE results SET {assignment} = ? WHERE valence = 4", (value,))
    db.commit()
    db.close()


@pytest.mark.parametrize(
    ("column", "value", "message"),
    [
        ("params", "{", "params is '{' (accepted: a JSON object of strings)"),
        ("params", "[1, 2]", "params is '[1, 2]'"),
        ("params", '{"a": {"b": 1}}', "params is"),
        ("seconds", "fast", "seconds holds a value of SQLite type TEXT"),
        ("seconds", float("inf"), "seconds is inf"),
        ("certificate", 5, "certificate holds a value of SQLite type INTEGER"),
        ("certificate", 2.5, "certificate holds a value of SQLite type REAL"),
        ("attempts", "x", "attempts holds a value of SQLite type TEXT"),
        ("precision", "x", "precision holds a value of SQLite type TEXT"),
        ("valence", "abc", "valence holds a value of SQLite type TEXT"),
        ("valence", 2**62, "valence is"),
    ],
)
def test_a_damaged_store_row_is_one_line_for_check_and_report(
    capsys: pytest.CaptureFixture[str], store_copy: Path, column: str, value: object, message: str
) -> None:
    _tamper(store_copy, column, value)
    capsys.readouterr()
    for argv in (["check", "--store", str(store_copy), "--workers", "1"], ["report", str(store_copy)]):
        code, text = run(capsys, *argv)
        assert code == 2 and message in text and "the store is damaged" in text, (argv, text)


def test_an_untampered_store_checks_and_reports(capsys: pytest.CaptureFixture[str], store_copy: Path) -> None:
    """Negative control for the test above."""
    capsys.readouterr()
    assert run(capsys, "check", "--store", str(store_copy), "--workers", "1")[0] == 0
    assert run(capsys, "report", str(store_copy), "--out", str(store_copy.parent / "r"))[0] == 0


def test_a_compression_bomb_is_inflated_only_to_the_file_bound(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], store_copy: Path
) -> None:
    monkeypatch.setattr(store_module, "MAX_FILE_BYTES", 1 << 20)
    _tamper(store_copy, "certificate", zlib.compress(b" " * (8 << 20)))
    with Store(store_copy, read_only=True) as store:
        texts = {row.valence: row.certificate for row in store.rows()}
    assert texts[4] == f"<the stored certificate is not readable: it expands beyond {1 << 20} bytes>"
    assert isinstance(texts[5], str) and texts[5].startswith("{")  # an untouched row inflates in full
    capsys.readouterr()
    code, text = run(capsys, "check", "--store", str(store_copy), "--workers", "1")
    assert code == 1 and "2 ok, 1 failed" in text


# -- the producer never certifies what the checker cannot read -------------------------------------------------------
# A corner angle theta with a large denominator puts the default gamma = 1/2 - cos(theta/k)/4 in a large cyclotomic
# field: theta = 999/1000 at k = 3 was certified into a certificate the checker refuses (Q(zeta_6000), beyond its
# bound 4096 at k = 3), theta = 1/1000003 ran for minutes in Q(zeta_6000018). The rule (schemes/boundary.py): the
# weights at k faces must lie in the field the checker accepts there (kernel.limits.max_order), checked before any
# work, the cosine's field bounded before it is built.


@pytest.mark.parametrize("theta", ["999/1000", "1/1000003", "1000001/1000000"])
def test_a_corner_angle_beyond_the_checkers_field_is_refused_at_once(
    capsys: pytest.CaptureFixture[str], theta: str
) -> None:
    start = time.process_time()
    code, text = run(capsys, "certify", "loop-corner", "-n", "3", "-p", f"theta={theta}", "--no-certificates")
    assert code == 2 and "beyond the cyclotomic field the checker accepts at k = 3" in text
    assert time.process_time() - start < 5


def test_a_corner_angle_within_the_field_certifies_and_checks(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """Negative control: theta = 3/4 (gamma = 1/2 - cos(pi/4)/4 at k = 3, in Q(zeta_8)) certifies, and checks."""
    assert main(["certify", "loop-corner", "-n", "3", "-p", "theta=3/4", "--out", str(tmp_path), "-q"]) == 0
    capsys.readouterr()
    code, text = run(capsys, "check", str(tmp_path), "--workers", "1")
    assert code == 0 and "1 ok" in text


# -- a store row of a scheme file is bound to the file its key names ------------------------------------------------
# A file scheme's rows are keyed NAME@DIGEST (the SHA-256 of the file's canonical text), but check --store bound their
# certificates only to "the rules recorded": the certified rows of Loop's file, re-keyed to a file with the same name
# whose centre weight is a = -1 (refuted at every valence), checked "4 ok", and the report listed that file as
# certified. The rule (sweep/store.py, sweep/checking.py): a sweep keeps each file's canonical text in the store
# (table ``schemes``), and check --store binds every row of a file to the text its key names, which must hash to its
# DIGEST; a row whose file text is missing or is another file's fails.

GOOD = loop_file(center="a", parameters='a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"').replace('name = "v"', 'name = "ml"')
BAD = loop_file(center="a", parameters='a = "-1"').replace('name = "v"', 'name = "ml"')


def _file_store(folder: Path, name: str, text: str) -> tuple[Path, str]:
    scheme_path, store = folder / f"{name}.toml", folder / f"{name}.db"
    scheme_path.write_text(text)
    argv = ["sweep", str(scheme_path), "-n", "3..4", "--store", str(store), "--workers", "1", "--progress", "never"]
    main(argv)
    return store, load_scheme(text).store_name


def test_rows_rekeyed_to_another_file_fail_the_store_check(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    good, good_key = _file_store(tmp_path, "good", GOOD)
    bad, bad_key = _file_store(tmp_path, "bad", BAD)
    assert good_key != bad_key and good_key.split("@")[0] == bad_key.split("@")[0] == "ml"
    capsys.readouterr()
    assert run(capsys, "check", "--store", str(good), "--workers", "1")[0] == 0  # negative control: genuine rows
    assert run(capsys, "check", "--store", str(bad), "--workers", "1")[0] == 0  # refuted, genuinely
    db = sqlite3.connect(good)
    db.execute("UPDATE results SET scheme = ?", (bad_key,))
    db.commit()
    code, text = run(capsys, "check", "--store", str(good), "--workers", "1")  # no text of the bad file
    assert code == 1 and f"the store holds no text of the scheme file {bad_key}" in text
    db.execute("UPDATE schemes SET key = ?", (bad_key,))  # the good file's text under the bad key
    db.commit()
    code, text = run(capsys, "check", "--store", str(good), "--workers", "1")
    assert code == 1 and f"the store's text of the scheme file {bad_key} is {good_key}, not that file" in text
    db.execute("UPDATE schemes SET text = ?", (load_scheme(BAD).source,))  # the bad file's own text
    db.commit()
    db.close()
    code, text = run(capsys, "check", "--store", str(good), "--workers", "1", "--json")
    reasons = [" ".join(json.loads(line)["reasons"]) for line in text.splitlines() if line.startswith("{")]
    assert code == 1 and len(reasons) == 2
    assert all("[extraordinary.vertex] (the extraordinary vertex rule) differs" in r for r in reasons)
