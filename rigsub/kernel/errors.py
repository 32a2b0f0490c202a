"""Errors a user can act on (bad scheme, parameter, range, file), as opposed to bugs."""


class RigsubError(Exception):
    """A problem with the input, stated in one line: what is wrong and what is accepted."""


class SchemeError(RigsubError):
    """A scheme definition that violates an exact structural requirement."""


class PrecisionExhausted(Exception):
    """Enclosures did not decide even at the largest precision allowed."""
