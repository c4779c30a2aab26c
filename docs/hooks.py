"""MkDocs hook: the API reference follows each package's ``__all__``.

A reference page holds lines ``[[api PACKAGE]]`` or ``[[api PACKAGE PART]]``. Each becomes
one mkdocstrings entry (``::: module.name``) per name of ``PACKAGE.__all__``, in the
module that defines it; with ``PART``, only the names defined in the module ``PART`` or a
module under it (``PART`` equal to ``PACKAGE``: the package's own module only). A name of
``__all__`` that no page lists fails the build, as does a marker that lists nothing. The
packages are imported to read ``__all__`` (lazy exports included); mkdocstrings then reads
the docstrings from the source.
"""

from __future__ import annotations

import importlib
import inspect
import re
import sys
from typing import Any

from mkdocs.exceptions import PluginError

_MARKER = re.compile(r"^\[\[api (?P<package>[\w.]+)(?: (?P<part>[\w.]+))?\]\]$", re.MULTILINE)
_listed: dict[str, set[str]] = {}


def _home(package: str, name: str) -> tuple[str, str]:
    """The module that defines ``package.name`` and the dotted path of the name there."""
    obj = getattr(importlib.import_module(package), name)
    if inspect.isclass(obj) or inspect.isfunction(obj):
        return obj.__module__, f"{obj.__module__}.{obj.__qualname__}"
    assignment = re.compile(rf"^{re.escape(name)}\s*[:=]", re.MULTILINE)
    for module_name, module in sorted(sys.modules.items()):
        if module is None or not (module_name == package or module_name.startswith(package + ".")):
            continue
        if vars(module).get(name) is not obj:
            continue
        try:
            source = inspect.getsource(module)
        except (OSError, TypeError):
            continue
        if assignment.search(source):
            return module_name, f"{module_name}.{name}"
    raise PluginError(f"{package}.{name}: no module of {package} assigns it")


def _entries(package: str, part: str | None) -> str:
    pkg = importlib.import_module(package)
    homes = [(name, *_home(package, name)) for name in pkg.__all__]
    if part is not None:
        homes = [(n, m, h) for n, m, h in homes
                 if m == part or (part != package and m.startswith(part + "."))]
    if not homes:
        raise PluginError(f"[[api {package} {part or ''}]] lists no name")
    _listed.setdefault(package, set()).update(n for n, _, _ in homes)
    return "\n\n".join(f"::: {h}" for _, _, h in sorted(homes, key=lambda nmh: nmh[2]))


def on_pre_build(config: Any) -> None:
    _listed.clear()


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    return _MARKER.sub(lambda m: _entries(m["package"], m["part"]), markdown)


def on_post_build(config: Any) -> None:
    for package, names in _listed.items():
        missing = sorted(set(importlib.import_module(package).__all__) - names)
        if missing:
            raise PluginError(f"{package}.__all__ names no reference page lists: {missing}")
