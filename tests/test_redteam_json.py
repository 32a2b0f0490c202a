"""Red team: a certificate's text must say one thing. JSON objects with a repeated key are read differently by
different readers (Python's keeps the last value, others the first or refuse), so a file holding
``"verdict": "refuted"`` and ``"verdict": "certified"`` in one object states two claims; the checker refuses any
repeated key, at any depth, naming it."""

from __future__ import annotations

import pytest

from rigsub.kernel.model import dumps
from tests.forging import Data, accepted, genuine, rejected


@pytest.fixture(scope="module")
def loop5() -> Data:
    return genuine("loop", 5)


@pytest.mark.parametrize(
    "anchor, repeated",
    [
        ('"claim":{', '"verdict":"refuted",'),  # a second claim.verdict, the other one first
        ('"schema_version":3', ',"schema_version":3'),  # the same value twice, at the top level
        ('"definition":{', '"valence":7,'),  # deep inside the hashed definition
        ('"spectrum":{"blocks"', '"curvature":"divergent",'),
    ],
)
def test_a_repeated_key_is_refused_at_any_depth(loop5: Data, anchor: str, repeated: str) -> None:
    text = dumps(loop5)
    assert anchor in text
    forged = (
        text.replace(anchor, anchor + repeated, 1)
        if repeated.startswith(",")
        else text.replace(anchor, anchor[: anchor.index("{") + 1] + repeated + anchor[anchor.index("{") + 1 :], 1)
    )
    key = repeated.strip(",").split(":")[0].strip('"')
    report = rejected(forged, "malformed certificate", f"the key '{key}' appears twice in one object")
    assert report.reasons[0].count("not JSON that this checker reads") == 1  # said once, not wrapped again
    rejected(forged.encode(), f"the key '{key}' appears twice in one object")


def test_the_genuine_text_still_checks(loop5: Data) -> None:
    accepted(dumps(loop5), "certified")
