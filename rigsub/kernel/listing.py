"""Lists written into certificate text, of bounded length: a certificate's free text is at most MAX_TEXT characters
(kernel.limits), and a list of blocks grows with the valence (Doo–Sabin's mu lies in every block)."""

from __future__ import annotations

from collections.abc import Iterable

SHOWN = 8
"""Items a long list shows: its first SHOWN - 1 and its last."""


def listing(items: Iterable[object], empty: str = "") -> str:
    """The items joined by ', '; a list of more than SHOWN items as its first SHOWN - 1, '...', its last and the
    count (e.g. '0, 1, 2, 3, 4, 5, 6, ..., 1500 (1501 in all)'), so that its text is bounded whatever the valence."""
    shown = [str(x) for x in items]
    if not shown:
        return empty
    if len(shown) <= SHOWN:
        return ", ".join(shown)
    return ", ".join([*shown[: SHOWN - 1], "...", shown[-1]]) + f" ({len(shown)} in all)"


__all__ = ["SHOWN", "listing"]
