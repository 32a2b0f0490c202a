"""The checker runs with nothing of rigsub but the kernel and itself: both packages copied alone into a fresh
directory check genuine certificates and reject a forged one, and load no other rigsub module."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import flint
import pytest

import rigsub
from rigsub import certify

PROBE = """
import json, sys
from rigsub.check.__main__ import main
code = main(sys.argv[1:])
loaded = sorted(m for m in sys.modules if m == "rigsub" or m.startswith("rigsub."))
print(json.dumps({"code": code, "loaded": loaded}))
"""


@pytest.fixture(scope="module")
def alone(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A directory holding rigsub/kernel and rigsub/check only (and an empty rigsub/__init__.py)."""
    root = tmp_path_factory.mktemp("standalone")
    source = Path(rigsub.__file__).parent
    (root / "rigsub").mkdir()
    (root / "rigsub" / "__init__.py").write_text('"""The checker alone."""\n')
    for package in ("kernel", "check"):
        shutil.copytree(source / package, root / "rigsub" / package, ignore=shutil.ignore_patterns("__pycache__"))
    return root


def run_alone(root: Path, *args: str) -> tuple[subprocess.CompletedProcess[str], dict[str, object]]:
    """python -S (no site: no editable install of the full package) with only the copy and python-flint on the path."""
    flint_home = str(Path(flint.__file__).resolve().parent.parent)
    env = {"PYTHONPATH": f"{root}:{flint_home}", "PATH": "/usr/bin:/bin"}
    done = subprocess.run(
        [sys.executable, "-S", "-c", PROBE, *args], capture_output=True, text=True, env=env, cwd=root, timeout=300
    )
    lines = done.stdout.strip().splitlines()
    return done, json.loads(lines[-1]) if lines else {}


def test_the_copied_checker_checks_certificates_alone(alone: Path, tmp_path: Path) -> None:
    for name, n in (("loop", 5), ("catmull-clark", 4), ("midpoint", 3), ("doo-sabin", 5)):
        data = certify(name, n).certificate
        (tmp_path / f"{name}-{n}.json").write_text(json.dumps(data))
    done, probe = run_alone(alone, str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert probe["code"] == 0, done.stdout
    assert done.stdout.count("ok ") == 4
    loaded = probe["loaded"]
    assert isinstance(loaded, list) and loaded
    assert all(m == "rigsub" or m.startswith(("rigsub.kernel", "rigsub.check")) for m in loaded), loaded
    assert Path(rigsub.__file__).parent not in [Path(p) for p in sys.path[:1]]


def test_the_copied_checker_rejects_a_forgery_alone(alone: Path, tmp_path: Path) -> None:
    data = certify("loop", 5).certificate
    assert data is not None
    data["claim"]["verdict"] = "refuted"
    (tmp_path / "forged.json").write_text(json.dumps(data))
    done, probe = run_alone(alone, str(tmp_path / "forged.json"))
    assert probe["code"] == 1, done.stdout + done.stderr
    assert "FAILED" in done.stdout and "claim.verdict" in done.stdout
