"""Binding: whether a certificate's exact rules are rigsub's own for the shipped scheme and parameters it names.

The checker proves statements about the rules a certificate records; binding (producer-side) ties those rules to
a name. A scheme rigsub does not ship is reported as user-defined: the rules proved are those recorded.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from rigsub.certificate.definition import compact_form, scheme_definition
from rigsub.certificate.rule_difference import boundary_difference, difference
from rigsub.kernel.boundary_model import BoundaryCertificate
from rigsub.kernel.errors import RigsubError
from rigsub.kernel.model import Certificate, Definition

if TYPE_CHECKING:
    from rigsub.schemes.file import FileScheme
    from rigsub.subdivision.patches import PatchLayout
    from rigsub.subdivision.rules import Rules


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
        definition = _definition_as_recorded(chosen.rules(n), chosen.patch_layout, scheme.sha256)
    except (RigsubError, ValueError) as err:
        return Binding(False, f"the certificate names '{name}' with parameters rigsub does not accept: {err}")
    if definition.sha256() != scheme.sha256:
        what = difference(scheme.definition, definition, "rigsub's rules")
        return Binding(False, f"the recorded rules are not rigsub's '{chosen.label()}' at valence {n}: {what}")
    return Binding(True, f"the rules are rigsub's '{chosen.label()}' at valence {n}")


def _definition_as_recorded(rules: Rules, layout: PatchLayout | None, sha256: str) -> Definition:
    """rigsub's definition of ``rules``, in the form whose SHA-256 is the recorded one when either form matches: n-gon
    rules in frequency form, or densely (both state the same rules; certificates written before the frequency form
    record them densely)."""
    definition = scheme_definition(rules, layout)
    if definition.sha256() != sha256 and compact_form(rules):
        dense = scheme_definition(rules, layout, compact=False)
        if dense.sha256() == sha256:
            return dense
    return definition


def bind_boundary(certificate: BoundaryCertificate) -> Binding:
    """Compare a boundary certificate's definition with the one rigsub builds for the boundary scheme and parameters
    it names at its k (rigsub.certificate.boundary.boundary_definition)."""
    from rigsub.certificate.boundary import boundary_definition
    from rigsub.schemes import BOUNDARY, get_scheme
    from rigsub.schemes.boundary import BoundaryScheme

    scheme = certificate.scheme
    name, params, k = scheme.name, dict(scheme.params), certificate.faces
    if name not in BOUNDARY:
        return Binding(False, f"'{name}' is not one of rigsub's boundary schemes ({', '.join(sorted(BOUNDARY))})")
    try:
        chosen = get_scheme(name, params)
        assert isinstance(chosen, BoundaryScheme)
        chosen.check_valence(k)
        definition = boundary_definition(chosen.boundary_rules(k), chosen.corner_angle())
    except (RigsubError, ValueError) as err:
        return Binding(False, f"the certificate names '{name}' with parameters rigsub does not accept: {err}")
    if definition.sha256() != scheme.sha256:
        what = boundary_difference(scheme.definition, definition, "rigsub's rules")
        return Binding(False, f"the recorded rules are not rigsub's '{chosen.label()}' at k = {k}: {what}")
    return Binding(True, f"the rules are rigsub's '{chosen.label()}' at k = {k}")


def bind_to_file(certificate: Certificate, scheme: FileScheme) -> Binding:
    """Compare the certificate's definition with the one the scheme file builds, with the certificate's parameters
    as overrides, at its valence: bound (True) when they are the same exact rules, else False with what differs."""
    name, params, n = certificate.scheme.name, dict(certificate.scheme.params), certificate.valence
    origin = scheme.spec.origin
    if name != scheme.name:
        return Binding(False, f"the certificate is for the scheme '{name}', the file {origin} defines '{scheme.name}'")
    try:
        chosen = scheme.with_params(params)
        chosen.check_valence(n)
        definition = _definition_as_recorded(chosen.rules(n), chosen.patch_layout, certificate.scheme.sha256)
    except (RigsubError, ValueError) as err:
        return Binding(False, f"the scheme file {origin} does not take the certificate's parameters: {err}")
    if definition.sha256() != certificate.scheme.sha256:
        what = difference(certificate.scheme.definition, definition, "the file")
        label = chosen.label()
        return Binding(False, f"the recorded rules are not those of {origin} ('{label}') at valence {n}: {what}")
    return Binding(True, f"the rules are those of the scheme file {origin} ('{chosen.label()}') at valence {n}")


__all__ = ["Binding", "bind_boundary", "bind_to_file", "bind_to_scheme"]
