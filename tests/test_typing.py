"""A user's mypy sees rigsub's real types (py.typed): a script using the public API type-checks under --strict, with
the revealed types of the results, and a deliberate type error is reported.

rigsub is put into the site-packages of a bare virtual environment as an installed package would be (a link to the
package directory, with python-flint beside it), and mypy is run against that interpreter from a directory outside
the repository, so it finds rigsub only as an installed package: without the py.typed marker it would refuse to
analyse it ("missing library stubs or py.typed marker").
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import flint
import pytest

import rigsub

GOOD = """\
import rigsub
from flint import acb, arb

result = rigsub.spectrum("loop", 5)
verdict: rigsub.Verdict = result.verdict
assert verdict == "certified"
lam: arb | None = result.lambda_ball
proof: rigsub.CertifyResult = rigsub.certify("loop", 5, method="bezier")
report: rigsub.CheckReport = rigsub.check(proof.certificate or {})
spectra = rigsub.block_spectra("loop", 5)
first: acb = spectra[1][0].value
multiplicity: int = spectra[1][0].multiplicity
blocks = rigsub.fourier_blocks("loop", 5)
size: int = blocks[1].size
cmap = rigsub.characteristic_map("loop", 5)
pieces: int = len(cmap.patches)
try:
    rigsub.spectrum("loop", 10**6)
except rigsub.RigsubError as err:
    message: str = str(err)
reveal_type(result)
reveal_type(result.verdict)
reveal_type(rigsub.subdivision_matrix("loop", 5))
"""

BAD = """\
import rigsub

wrong: int = rigsub.spectrum("loop", 5)
rigsub.certify("loop", "five")
"""


@pytest.fixture(scope="module")
def user_python(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A bare virtual environment whose site-packages hold rigsub and python-flint as installed packages."""
    root = tmp_path_factory.mktemp("user-env")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(root / "venv")], check=True)
    python = root / "venv" / "bin" / "python"
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    site = Path(purelib)
    (site / "rigsub").symlink_to(Path(rigsub.__file__).parent, target_is_directory=True)
    (site / "flint").symlink_to(Path(flint.__file__).parent, target_is_directory=True)
    return python


def _mypy(python: Path, directory: Path, *files: str) -> subprocess.CompletedProcess[str]:
    env = {key: value for key, value in os.environ.items() if key not in ("MYPYPATH", "PYTHONPATH")}
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--python-executable", str(python), "--no-incremental", *files],
        cwd=directory,
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


def test_a_users_mypy_sees_the_real_types(user_python: Path, tmp_path: Path) -> None:
    (tmp_path / "good.py").write_text(GOOD)
    (tmp_path / "bad.py").write_text(BAD)
    run = _mypy(user_python, tmp_path, "good.py", "bad.py")
    out = run.stdout
    good = [line for line in out.splitlines() if line.startswith("good.py")]
    bad = [line for line in out.splitlines() if line.startswith("bad.py")]
    assert not [line for line in good if ": error:" in line], out
    assert 'Revealed type is "rigsub.analysis.spectrum.SpectrumResult"' in out, out
    assert 'Revealed type is "rigsub.kernel.vocabulary.Verdict"' in out, out
    assert 'Revealed type is "rigsub.subdivision.matrix.SubdivisionMatrix"' in out, out
    # negative control: the deliberate errors are reported, each on its line
    assert any(":3: error: Incompatible types in assignment" in line for line in bad), out
    assert any(':4: error: Argument 2 to "certify" has incompatible type "str"' in line for line in bad), out
    assert run.returncode == 1, out
    assert "py.typed" not in out, out


def test_the_marker_ships_with_the_package() -> None:
    """py.typed is in the package directory and declared as package data (so wheels carry it)."""
    assert (Path(rigsub.__file__).parent / "py.typed").is_file()
    pyproject = Path(rigsub.__file__).parent.parent / "pyproject.toml"
    if pyproject.is_file():
        import tomllib

        data = tomllib.loads(pyproject.read_text(encoding="utf-8"))
        assert "py.typed" in data["tool"]["setuptools"]["package-data"]["rigsub"]
