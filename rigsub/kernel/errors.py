"""Errors: a user's bad input (one line: what is wrong, what is accepted), undecided comparisons, bad certificates."""


class RigsubError(Exception):
    """A problem with the input, stated in one line: what is wrong and what is accepted."""


class SchemeError(RigsubError):
    """A scheme definition that violates an exact structural requirement."""


class Undecided(Exception):
    """A decision that the enclosures (or the method) did not make, with the reason. ``escalate`` says whether more
    precision or depth may decide it; the one protocol for "not decided" in producer and checker alike."""

    def __init__(self, reason: str, escalate: bool = True) -> None:
        super().__init__(reason)
        self.reason = reason
        self.escalate = escalate


class SchemaError(ValueError):
    """A certificate that is not well-formed (missing or unknown field, wrong type or version, size out of range);
    the message names the field's path."""


__all__ = ["RigsubError", "SchemaError", "SchemeError", "Undecided"]
