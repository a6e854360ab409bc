"""The examples in the docstrings are true: the doctests of every module that has some."""
from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import bridge
import perception
import sim


def _modules_with_examples() -> list[str]:
    """Modules of bridge/ (its subpackages too), perception/ and sim/ whose docstrings hold examples."""
    finder = doctest.DocTestFinder()
    names = []
    for package in (bridge, perception, sim):
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            if info.name.endswith("__main__"):
                continue
            module = importlib.import_module(info.name)
            if any(t.examples for t in finder.find(module)):
                names.append(info.name)
    return sorted(names)


MODULES = _modules_with_examples()


def test_there_are_examples_to_check() -> None:
    assert len(MODULES) >= 5, MODULES


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    result = doctest.testmod(importlib.import_module(name),
                             optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} doctests of {name} failed"
