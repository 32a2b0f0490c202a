"""Certificate text is bounded whatever the valence: block lists are shortened (kernel.listing), and the writer
refuses a text longer than a reader accepts, so the producer never writes a certificate its checker must reject as
malformed. Found by the checker-leftovers round: Doo–Sabin at n = 3000 wrote a 17 026-character reason (mu lies in
every block) and the checker refused its own producer's certificate."""

from __future__ import annotations

import pytest

from rigsub import certify, check
from rigsub.kernel.codec import write
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.limits import MAX_TEXT
from rigsub.kernel.listing import SHOWN, listing
from rigsub.schemes import get_scheme


def test_a_short_list_is_shown_whole() -> None:
    assert listing([1, 2999]) == "1, 2999"
    assert listing(range(SHOWN)) == ", ".join(str(i) for i in range(SHOWN))
    assert listing([], "none") == "none"


def test_a_long_list_shows_its_ends_and_its_count() -> None:
    text = listing(range(1501))
    assert text == "0, 1, 2, 3, 4, 5, 6, ..., 1500 (1501 in all)"
    assert len(listing(range(10**6))) < 60


def test_the_writer_refuses_text_a_reader_would_refuse() -> None:
    assert write("x" * MAX_TEXT) == "x" * MAX_TEXT
    with pytest.raises(SchemaError, match="longer than a certificate holds"):
        write("x" * (MAX_TEXT + 1))


def test_doo_sabin_at_n_3000_writes_a_certificate_its_checker_accepts() -> None:
    result = certify(get_scheme("doo-sabin"), 3000)
    assert result.verdict == "certified"
    reason = result.certificate["claim"]["reason"]
    assert "mu = 0.250000 (blocks 0, 1, 2, 3, 4, 5, 6, ..., 2999 (3000 in all))" in reason
    report = check(result.certificate)
    assert report.ok, report.reasons
