"""Three-valued truth for predicates on balls (Kleene logic)."""

from __future__ import annotations

import enum


class Truth(enum.Enum):
    """The answer of a predicate evaluated on enclosures.

    ``UNKNOWN`` means the enclosures did not decide; it never turns into
    ``TRUE`` or ``FALSE`` by itself.

    >>> Truth.TRUE & Truth.UNKNOWN
    <Truth.UNKNOWN: 'unknown'>
    >>> Truth.FALSE & Truth.UNKNOWN
    <Truth.FALSE: 'false'>
    >>> ~Truth.UNKNOWN
    <Truth.UNKNOWN: 'unknown'>
    """

    TRUE = "true"
    FALSE = "false"
    UNKNOWN = "unknown"

    @staticmethod
    def of(value: bool) -> Truth:
        """The truth of a decided (exact) boolean."""
        return Truth.TRUE if value else Truth.FALSE

    def __and__(self, other: Truth) -> Truth:
        if self is Truth.FALSE or other is Truth.FALSE:
            return Truth.FALSE
        if self is Truth.TRUE and other is Truth.TRUE:
            return Truth.TRUE
        return Truth.UNKNOWN

    def __or__(self, other: Truth) -> Truth:
        if self is Truth.TRUE or other is Truth.TRUE:
            return Truth.TRUE
        if self is Truth.FALSE and other is Truth.FALSE:
            return Truth.FALSE
        return Truth.UNKNOWN

    def __invert__(self) -> Truth:
        if self is Truth.TRUE:
            return Truth.FALSE
        if self is Truth.FALSE:
            return Truth.TRUE
        return Truth.UNKNOWN

    def __bool__(self) -> bool:
        raise TypeError("a Truth is three-valued; compare with Truth.TRUE explicitly")

    @property
    def is_true(self) -> bool:
        """Whether the predicate is proved."""
        return self is Truth.TRUE

    @property
    def is_false(self) -> bool:
        """Whether the predicate is disproved."""
        return self is Truth.FALSE

    @property
    def decided(self) -> bool:
        """Whether the predicate is proved or disproved (not UNKNOWN)."""
        return self is not Truth.UNKNOWN


def all_of(values: list[Truth]) -> Truth:
    """Kleene conjunction of many truths (``TRUE`` for the empty list)."""
    result = Truth.TRUE
    for value in values:
        result = result & value
        if result is Truth.FALSE:
            return result
    return result


__all__ = ["Truth", "all_of"]
