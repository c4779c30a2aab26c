"""Package-level names stay what they say even after every submodule is loaded.

A lazily exported name equal to a submodule's name would be shadowed by that submodule
once it is imported (Python sets the package attribute), so such names are not exported.
"""

from __future__ import annotations

import importlib
import pkgutil
import types

import pytest


@pytest.mark.parametrize("package", ["ttr", "ds_grammar", "grounding"])
def test_exported_names_are_not_shadowed_by_submodules(package: str) -> None:
    pkg = importlib.import_module(package)
    for info in pkgutil.iter_modules(pkg.__path__):
        importlib.import_module(f"{package}.{info.name}")
    shadowed = [n for n in pkg.__all__ if isinstance(getattr(pkg, n), types.ModuleType)]
    assert shadowed == []
