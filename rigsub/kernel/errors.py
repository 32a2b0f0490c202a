"""Errors: a user's bad input (one line: what is wrong, what is accepted), undecided comparisons, bad certificates."""


class RigsubError(Exception):
    """A problem with the input, stated in one line: what is wrong and what is accepted."""


class SchemeError(RigsubError):
    """A scheme definition that violates an exact structural requirement."""


class PrecisionExhausted(Exception):
    """Enclosures did not decide even at the largest precision allowed."""


class SchemaError(ValueError):
    """A certificate that is not well-formed (missing or unknown field, wrong type or version, size out of range);
    the message names the field's path."""
