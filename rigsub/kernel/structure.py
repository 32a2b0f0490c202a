"""Pure algorithms the producer and the checker share through the trusted kernel: strongly connected components
(block-triangular order), Berkowitz's division-free characteristic polynomial over any commutative ring, and the
registry of the modules of a package (operators)."""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Iterable, Sequence
from typing import Any, Protocol, TypeVar


def strongly_connected_components(pattern: Sequence[Iterable[int]]) -> list[list[int]]:
    """The strongly connected components of the graph i -> j for j in pattern[i] (a matrix's nonzero pattern: row
    i depends on column j), each sorted, in an order in which every edge goes to the same or a later component: the
    matrix is block upper triangular in that order, its eigenvalues those of the diagonal blocks (Tarjan,
    iterative)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in range(len(pattern)):
        if root in index:
            continue
        work = [(root, iter(sorted(pattern[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, successors = work[-1]
            advanced = False
            for succ in successors:
                if succ not in index:
                    index[succ] = low[succ] = counter
                    counter += 1
                    stack.append(succ)
                    on_stack.add(succ)
                    work.append((succ, iter(sorted(pattern[succ]))))
                    advanced = True
                    break
                if succ in on_stack:
                    low[node] = min(low[node], index[succ])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    component.append(w)
                    if w == node:
                        break
                out.append(sorted(component))
    out.reverse()
    return out


class Ring(Protocol):
    """What berkowitz needs of its entries: addition, subtraction and multiplication closed in one commutative ring
    (no division)."""

    def __add__(self: R, other: R, /) -> R: ...
    def __sub__(self: R, other: R, /) -> R: ...
    def __mul__(self: R, other: R, /) -> R: ...


R = TypeVar("R", bound=Ring)


def berkowitz(a: Sequence[Sequence[R]], zero: R, one: R) -> list[R]:
    """The coefficients of det(z I - A), highest degree first ([1, c_1, ..., c_m] for an m x m matrix), over any
    commutative ring: Berkowitz's division-free algorithm (Berkowitz 1984)."""
    size = len(a)
    if size == 0:
        return [one]
    vect = [one, zero - a[0][0]]
    for k in range(1, size):
        row = [a[k][i] for i in range(k)]
        v = [a[i][k] for i in range(k)]
        column = [one, zero - a[k][k]]
        for _ in range(k):
            column.append(zero - _dot(row, v, zero))
            v = [_dot(a[i][:k], v, zero) for i in range(k)]
        new = []
        for i in range(k + 2):
            acc = zero
            for m in range(min(i, k) + 1):
                if i - m < len(column):
                    acc = acc + column[i - m] * vect[m]
            new.append(acc)
        vect = new
    return vect


def _dot(a: Sequence[R], b: Sequence[R], zero: R) -> R:
    total = zero
    for x, y in zip(a, b, strict=True):
        total = total + x * y
    return total


def registered(package: str, path: Iterable[str], attribute: str) -> dict[str, Any]:
    """Every module of a package that defines ``attribute``, by that object's ``name`` (adding an operator is
    adding a module)."""
    found: dict[str, Any] = {}
    for info in pkgutil.iter_modules(path):
        module = importlib.import_module(f"{package}.{info.name}")
        value = getattr(module, attribute, None)
        if value is not None:
            found[value.name] = value
    return found
