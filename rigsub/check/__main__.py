"""``python -m rigsub.check FILE_OR_DIR...``: the independent checker on its own (it needs only rigsub.kernel, this
package and python-flint). Exit 0 when every certificate checks, 1 when one fails or cannot be read, 2 on usage."""

from __future__ import annotations

import io
import json
import os
import sys

from rigsub.check.files import Unreadable, certificate_paths, read_bounded
from rigsub.check.report import UNBOUND, CheckReport
from rigsub.check.verify import check_certificate

USAGE = "usage: python -m rigsub.check [--json] FILE_OR_DIR...  (certificates, or directories of *.json)"


def main(argv: list[str] | None = None) -> int:
    """Check the certificates named; output that the terminal cannot encode is escaped, and a reader that goes away
    (a closed pipe) ends the run quietly with exit 1 (not every certificate was checked)."""
    if isinstance(sys.stdout, io.TextIOWrapper):
        sys.stdout.reconfigure(errors="backslashreplace")
    try:
        return _check(list(sys.argv[1:] if argv is None else argv))
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # nothing more reaches the closed pipe, not even at exit
        return 1


def _check(arguments: list[str]) -> int:
    as_json = "--json" in arguments
    paths = [a for a in arguments if a != "--json"]
    if not paths or any(a.startswith("-") for a in paths) or "-h" in arguments or "--help" in arguments:
        print(USAGE, file=sys.stderr if paths or not arguments else sys.stdout)
        return 2 if not ({"-h", "--help"} & set(arguments)) else 0
    failed = checked = 0
    for path, skipped in certificate_paths(paths):
        if skipped is None:
            try:
                report = check_certificate(read_bounded(path))
            except Unreadable as err:
                report = CheckReport(False, None, None, None, (f"unreadable: {err}",))
        else:
            report = CheckReport(False, None, None, None, (f"unreadable: {skipped}",))
        failed += not report.ok
        checked += report.ok
        if as_json:
            print(json.dumps({"file": str(path), **report.to_json()}), flush=True)
        else:
            status = "ok" if report.ok else "FAILED"
            detail = "; ".join(report.reasons) or f"{report.verdict}, {len(report.verified)} claims re-derived"
            print(f"{status:6} {_printable(str(path))}: {_printable(detail)}", flush=True)
    if checked and not as_json:
        print(f"note: {UNBOUND}")
    return 1 if failed else 0


def _printable(text: str) -> str:
    """Text with control and invisible characters escaped (a file or scheme name cannot pose as another)."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


if __name__ == "__main__":
    sys.exit(main())
