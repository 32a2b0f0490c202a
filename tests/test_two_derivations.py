"""The producer and the checker derive the rows of S independently (rigsub/subdivision/operators/ and
rigsub/check/operators/, from the papers): for every shipped scheme and several valences, every row of the centre
and of sector 0 agrees entry by entry, to 200 bits."""

from __future__ import annotations

import pytest
from flint import ctx

from rigsub.certificate.definition import scheme_definition
from rigsub.check.neighbourhood import Neighbourhood
from rigsub.exact.cyclotomic import exact_ball
from rigsub.schemes import get_scheme
from rigsub.subdivision.matrix import build_subdivision_matrix

CASES = [(name, n) for name in ("loop", "loop-warren", "catmull-clark", "doo-sabin", "midpoint") for n in (3, 5, 8)]


@pytest.mark.parametrize(("name", "n"), CASES)
def test_the_checker_rebuilds_the_producers_rows(name: str, n: int) -> None:
    scheme = get_scheme(name)
    rules = scheme.rules(n)
    matrix = build_subdivision_matrix(rules)
    theirs = Neighbourhood(scheme_definition(rules, scheme.patch_layout)).rows()
    assert set(theirs) <= set(matrix.labels)
    assert len(theirs) > 1
    old, ctx.prec = ctx.prec, 200
    try:
        for label, row in theirs.items():
            mine = matrix.row(label)
            assert set(mine) == set(row), (label, set(mine) ^ set(row))
            for col, weight in row.items():
                difference = exact_ball(mine[col]) - weight.ball()
                assert difference.contains(0) and difference.rad() < 2.0**-150, (label, col)
    finally:
        ctx.prec = old
