"""Binding: whether a certificate's exact rules are rigsub's own for the shipped scheme and parameters it names.

The checker proves statements about the rules a certificate records; binding (producer-side) ties those rules to
a name. A scheme rigsub does not ship is reported as user-defined: the rules proved are those recorded.
"""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.certificate.definition import scheme_definition
from rigsub.kernel.errors import RigsubError
from rigsub.kernel.model import Certificate


@dataclass(frozen=True)
class Binding:
    """bound: True (rigsub's own rules), False (the rules differ, or the name and parameters are not accepted),
    None (not a shipped scheme: user-defined); note: what to tell the user."""

    bound: bool | None
    note: str


def bind_to_scheme(certificate: Certificate) -> Binding:
    """Compare the certificate's definition with the one rigsub builds for the scheme and parameters it names."""
    from rigsub.schemes import SCHEMES, get_scheme

    scheme = certificate.scheme
    name, params, n = scheme.name, dict(scheme.params), certificate.valence
    if name not in SCHEMES:
        return Binding(None, f"user-defined scheme {name!r}: the rules proved are those recorded in the certificate")
    try:
        chosen = get_scheme(name, params)
        chosen.check_valence(n)
        definition = scheme_definition(chosen.rules(n), chosen.patch_layout)
    except (RigsubError, ValueError) as err:
        return Binding(False, f"the certificate names '{name}' with parameters rigsub does not accept: {err}")
    if definition.sha256() != scheme.sha256:
        return Binding(False, f"the recorded rules are not rigsub's '{chosen.label()}' at valence {n}")
    return Binding(True, f"the rules are rigsub's '{chosen.label()}' at valence {n}")


__all__ = ["Binding", "bind_to_scheme"]
