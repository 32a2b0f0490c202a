"""Red team leftovers: fields of a certificate the checker neither derived nor refused, exact work without a bound,
escalation that multiplied the proof budget, definitions with more than one encoding, and labels the standalone
checker cannot verify."""

from __future__ import annotations

from typing import Any

import pytest

from rigsub.check.ring import ring
from tests.forging import Data, accepted, genuine, rehash, rejected

# -- the recorded ring of a certificate without a map ---------------------------------------------------------------
# scheme.definition.patches.ring_cells was compared only in the map stage, so a refuted or undecided certificate could
# record any ring (a forged field: two certificates of one scheme that differ). The rule: the ring is part of the
# definition and is derived for every certificate (rigsub.check.map_stage.MapStage.check_recorded_ring).


def with_ring(data: Data, cells: Any) -> Data:
    """The certificate with its definition's (and its kept definition's) ring cells replaced, rehashed."""
    definition = data["scheme"]["definition"]
    for target in (definition, definition.get("keeps")):
        if target is not None and target["patches"] is not None:
            target["patches"]["ring_cells"] = cells
    return rehash(data)


def cells_of(lattice: str, scale: int) -> list[list[list[int]]]:
    return [[list(point) for point in cell] for cell in ring(lattice, scale)]


@pytest.mark.parametrize("name", ["loop-1/8-to-3/8", "loop"])
def test_a_ring_the_rules_do_not_give_is_refused_whatever_the_verdict(name: str) -> None:
    data = genuine(name, 4)
    accepted(data, "refuted" if name != "loop" else "certified")  # negative control: the producer's ring
    lattice = data["scheme"]["definition"]["lattice"]
    recorded = data["scheme"]["definition"]["patches"]["ring_cells"]
    assert recorded == cells_of(lattice, 0)
    rejected(with_ring(genuine(name, 4), cells_of(lattice, 1)), "scheme.definition.patches.ring_cells is 2 Omega")
    rejected(with_ring(genuine(name, 4), recorded[:-1]), "scheme.definition.patches.ring_cells")
    rejected(with_ring(genuine(name, 4), list(reversed(recorded))), "scheme.definition.patches.ring_cells")
