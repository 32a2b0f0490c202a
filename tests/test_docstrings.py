"""Every public module, class, function and method of rigsub has a docstring (``python tests/test_docstrings.py``
prints the count and the undocumented names).

Public: every module of the package, and in it every class and function defined there whose name does not start
with an underscore, and every method, property, class method or static method such a class defines under a name
without a leading underscore. Exempt: dunder and private names, and a method that overrides one of a base class
with a docstring (``inspect.getdoc`` inherits it, and the documentation shows the inherited text).
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import sys
from collections.abc import Iterator
from types import ModuleType

import rigsub


def _modules() -> Iterator[ModuleType]:
    yield rigsub
    for info in pkgutil.walk_packages(rigsub.__path__, "rigsub."):
        if not any(part.startswith("_") and part != "__main__" for part in info.name.split(".")):
            if info.name.endswith("__main__"):
                continue
            yield importlib.import_module(info.name)


def _members(cls: type) -> Iterator[tuple[str, object]]:
    for name, raw in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(raw, staticmethod | classmethod):
            yield name, raw.__func__
        elif inspect.isfunction(raw) or isinstance(raw, property):
            yield name, raw


def _overrides(cls: type, name: str) -> bool:
    """Does a base class (not object) define ``name`` with a docstring?"""
    for base in cls.__mro__[1:]:
        if base is object:
            continue
        if name in vars(base):
            raw = vars(base)[name]
            if isinstance(raw, staticmethod | classmethod):
                raw = raw.__func__
            if getattr(raw, "__doc__", None):
                return True
    return False


def public_definitions() -> list[tuple[str, bool]]:
    """Every public definition of rigsub as (qualified name, has a docstring)."""
    found: list[tuple[str, bool]] = []
    for module in _modules():
        found.append((module.__name__, bool(module.__doc__ and module.__doc__.strip())))
        for name, value in sorted(vars(module).items()):
            if name.startswith("_") or getattr(value, "__module__", None) != module.__name__:
                continue
            if not (inspect.isclass(value) or inspect.isfunction(value)) or value.__name__ != name:
                continue  # not a class or function, or an alias of one (counted under its own name)
            found.append((f"{module.__name__}.{name}", bool(value.__doc__ and value.__doc__.strip())))
            if inspect.isclass(value):
                for member, raw in _members(value):
                    documented = bool(raw.__doc__ and raw.__doc__.strip()) or _overrides(value, member)
                    found.append((f"{module.__name__}.{name}.{member}", documented))
    return found


def test_every_public_definition_has_a_docstring() -> None:
    missing = [name for name, documented in public_definitions() if not documented]
    assert not missing, f"{len(missing)} public definitions without a docstring:\n" + "\n".join(missing)


def test_the_audit_sees_methods_and_exempts_overrides() -> None:
    """Negative control: the audit finds an undocumented method and does not count a documented override."""

    class Base:
        def run(self) -> None:
            """Documented once."""

    class Child(Base):
        def run(self) -> None:
            pass

        def extra(self) -> None:
            pass

    members = dict(_members(Child))
    assert set(members) == {"run", "extra"}
    assert _overrides(Child, "run") and not _overrides(Child, "extra")
    names = {name for name, _ in public_definitions()}
    assert "rigsub.api.spectrum" in names and "rigsub.kernel.truth.Truth" in names


if __name__ == "__main__":
    definitions = public_definitions()
    missing = [name for name, documented in definitions if not documented]
    print("\n".join(missing))
    print(f"{len(missing)} of {len(definitions)} public definitions have no docstring", file=sys.stderr)
