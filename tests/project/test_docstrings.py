"""Every docstring example of every module runs (numpydoc Examples sections)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import mumodel.numeric
import mumodel.symbolic


def _modules() -> list[str]:
    names = []
    for pkg in (mumodel.symbolic, mumodel.numeric):
        names.append(pkg.__name__)
        for info in pkgutil.walk_packages(pkg.__path__, prefix=pkg.__name__ + "."):
            if info.name.endswith("__main__"):
                continue
            names.append(info.name)
    return sorted(names)


MODULES = _modules()


def test_modules_found() -> None:
    assert "mumodel.numeric.solvers.closed" in MODULES
    assert "mumodel.symbolic.derivation" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} docstring example(s) failed in {name}"
