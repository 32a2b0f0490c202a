"""The commands by name with their one-line summaries: what ``rigsub --help`` lists without importing any of them."""

from __future__ import annotations

SUMMARIES: dict[str, str] = {
    "spectrum": "certify Reif's spectral conditions, mu and the curvature class for a range of valences",
    "shape": "shape constraints of umlauf2005 §5-6 (6.1, 6.2, C2, Thm 5.6, polar artifacts) for a range of valences",
    "tune": "replace eigenvalues (umlauf2005 Procedure 6.4) for a goal or explicitly; write the tuned scheme file",
    "certify": "prove (or refute) C1 at a range of valences and write certificates",
    "check": "re-verify certificates with the independent checker",
    "sweep": "certify a valence range in parallel into a resumable store",
    "report": "summarise a store, compare it with a previous one, write markdown, JSON and figures",
    "plot": "draw the characteristic map (control net and a few rings) as PNG, SVG or PDF",
    "differences": "the ∇-difference schemes of a scheme's regular stencils (the cone test's condition 1)",
    "schemes": "list the shipped schemes and operators; show a scheme file; export a shipped scheme as a file",
}
"""Every command, in the order ``rigsub --help`` lists them; the command ``NAME`` is the module rigsub.cli.NAME (its
``add_parser`` and ``run``)."""
