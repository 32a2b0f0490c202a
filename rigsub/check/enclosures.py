"""The rule for recorded enclosures: accepted only when the checker's own enclosure lies inside the recorded one."""

from __future__ import annotations

from flint import acb, arb

from rigsub.check.report import CheckFailure
from rigsub.kernel.errors import Undecided


def inside(recorded: arb | acb, mine: arb | acb, what: str) -> None:
    """Accept the recorded ball ``recorded`` as an enclosure of the value the checker encloses by ``mine``.

    Contained: accepted (the true value lies in ``mine``, hence in ``recorded``). Disjoint: the recorded ball
    provably misses the value (CheckFailure). Overlapping only: not decided at this precision (Undecided; the
    checker's enclosure shrinks as its precision grows, so a true enclosure is eventually accepted).
    """
    if recorded.contains(mine):  # type: ignore[arg-type]
        return
    if not recorded.overlaps(mine):  # type: ignore[arg-type]
        raise CheckFailure(f"{what} does not contain the value (the checker encloses it in {_show(mine)})")
    raise Undecided(f"{what}: the checker's enclosure {_show(mine)} is not yet inside the recorded one")


def _show(x: arb | acb) -> str:
    return str(x.str(8, radius=True)) if isinstance(x, arb) else f"{x.real.str(8)} + {x.imag.str(8)}i"
