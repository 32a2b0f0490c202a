"""The library validates its input like the CLI: one exception type (rigsub.RigsubError), one line, before any work."""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import pytest

import rigsub
import rigsub.api
from rigsub.cli import main
from rigsub.kernel.errors import RigsubError

BAD_CALLS: list[tuple[str, dict[str, Any], str]] = [
    ("spectrum", {"n": 10**6}, "valence 1000000 is not allowed for 'loop' (accepted: integers 3..100000)"),
    ("spectrum", {"n": 2}, "valence 2 is not allowed for 'loop' (accepted: integers 3..100000)"),
    ("spectrum", {"n": 5.0}, "valence must be an integer, not float (5.0)"),
    ("spectrum", {"n": "5"}, "valence must be an integer, not str ('5')"),
    ("spectrum", {"n": True}, "valence must be an integer, not a boolean (True)"),
    ("spectrum", {"n": 5, "prec": 0}, "prec 0 is out of range (accepted: 32..2048 bits)"),
    ("spectrum", {"n": 5, "prec": 4096}, "prec 4096 is out of range (accepted: 32..2048 bits)"),
    ("spectrum", {"n": 5, "prec": 128, "max_prec": 64}, "max_prec 64 is out of range (accepted: prec..2048 bits)"),
    ("spectrum", {"n": 5, "prec": 128.0}, "prec must be an integer, not float (128.0)"),
    ("certify", {"n": 5, "depth": -1}, "depth -1 is out of range (accepted: 0..16)"),
    ("certify", {"n": 5, "depth": 17}, "depth 17 is out of range (accepted: 0..16)"),
    ("certify", {"n": 5, "method": "magic"}, "unknown method 'magic' (accepted: auto, all, bezier, winding, cones)"),
    ("certify", {"n": 10**6}, "valence 1000000 is not allowed for 'loop' (accepted: integers 3..100000)"),
    ("certify", {"n": 5, "prec": 0}, "prec 0 is out of range (accepted: 32..2048 bits)"),
    ("certify", {"n": 5, "gamma": "1/2"}, "scheme 'loop' has no parameter 'gamma' (accepted: alpha)"),
]


@pytest.mark.parametrize(("entry", "kwargs", "message"), BAD_CALLS)
def test_bad_input_raises_rigsub_error_before_any_work(
    entry: str, kwargs: dict[str, Any], message: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    def no_work(*args: Any, **kw: Any) -> Any:
        raise AssertionError("the producer ran on input that should have been rejected")

    monkeypatch.setattr(rigsub.api, "analyse_spectrum", no_work)
    monkeypatch.setattr(rigsub.api, "certify_valence", no_work)
    n = kwargs.pop("n")
    with pytest.raises(rigsub.RigsubError) as caught:
        getattr(rigsub, entry)("loop", n, **kwargs)
    assert str(caught.value) == message
    assert "\n" not in str(caught.value)


def test_good_input_still_runs() -> None:
    import numpy

    r = rigsub.certify("loop", numpy.int64(4), prec=64, max_prec=256, depth=0, method="bezier")
    assert r.valence == 4 and r.verdict == "certified"
    assert rigsub.spectrum("midpoint", 4, max_prec=256).verdict == "certified"


def test_rigsub_error_is_exported_lazily() -> None:
    assert rigsub.RigsubError is RigsubError
    assert "RigsubError" in rigsub.__all__
    code = "import sys, rigsub; rigsub.RigsubError; print('rigsub.analysis' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"  # the exception type loads the kernel only


def test_a_scheme_object_with_parameters_is_a_rigsub_error() -> None:
    from rigsub.schemes import get_scheme

    with pytest.raises(RigsubError, match="parameters are part of a Scheme object"):
        rigsub.spectrum(get_scheme("loop"), 5, alpha="1/2")


def test_check_of_a_missing_file_is_a_rigsub_error(tmp_path: Any) -> None:
    with pytest.raises(RigsubError, match="cannot read the certificate"):
        rigsub.api.check(tmp_path / "missing.json")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["certify", "loop", "-n", "5", "--depth", "-1"], "--depth -1 is out of range (accepted: 0..16)"),
        (["certify", "loop", "-n", "5", "--prec", "0"], "--prec 0 is out of range (accepted: 32..2048 bits)"),
        (["spectrum", "loop", "-n", "2..4"], "valence 2 is not allowed for 'loop' (accepted: integers 3..100000)"),
        (["plot", "loop", "-n", "5", "--prec", "0", "--out", "x.png"], "--prec 0 is out of range"),
    ],
)
def test_the_cli_gives_the_same_messages(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: rigsub.certify(None, 5), "not a NoneType"),  # type: ignore[arg-type]
        (lambda: rigsub.spectrum(123, 5), "not a int"),  # type: ignore[arg-type]
        (lambda: rigsub.load_scheme(None), "not a NoneType"),  # type: ignore[arg-type]
        (lambda: rigsub.api.check(None), "not a NoneType"),  # type: ignore[arg-type]
        (lambda: rigsub.api.check(123), "not a int"),  # type: ignore[arg-type]
        (lambda: rigsub.certify("loop", 5, alpha=0.1), "the float 0.1 is not exact"),
        (lambda: rigsub.certify("loop", 5, alpha=[1]), "a list is not a number"),
    ],
)
def test_inputs_of_the_wrong_kind_raise_rigsub_error(call: Any, fragment: str) -> None:
    """Values of the wrong type raise RigsubError naming what is accepted (never AttributeError or TypeError); a
    Python float is refused, not turned into a nearby rational (0.1 is not 1/10)."""
    with pytest.raises(rigsub.RigsubError, match=fragment):
        call()


def test_the_checker_reports_a_value_that_is_no_certificate() -> None:
    """The independent checker never raises: a value that is no certificate is a failed check with the reason."""
    from rigsub.check import check_certificate

    for value in (None, 123, [1], 1.5):
        report = check_certificate(value)  # type: ignore[arg-type]
        assert not report.ok and report.reasons == ("malformed certificate: a certificate is a JSON object",)
