"""What computed a stored value: the source closure of our modules, and digests of code,
folders and components, so that a cache or journal entry is keyed by everything that
made it.

:func:`source_closure` follows the imports of our own packages (``ttr``, ``ds_grammar``,
``grounding``, ``tutoring``) from the given modules, statically and transitively,
function-local imports included; a name imported from a package that exports it lazily
(``from ds_grammar import Parser``) is resolved to the module that defines it.
:func:`code_digest` hashes those files' syntax trees without docstrings, so an edit to a
comment or a docstring keeps the digest and any other edit changes it (law
``test_code_digest_changes_with_the_code``).

>>> paths = source_closure(["tutoring.costs"])
>>> sorted(p.name for p in paths if p.parent.name == "tutoring")[:3]
['__init__.py', 'costs.py', 'errors.py']
>>> code_digest(["tutoring.costs"]) == code_digest(["tutoring.costs"])
True
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib
import importlib.util
import inspect
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

__all__ = [
    "OUR_PACKAGES",
    "code_digest",
    "files_digest",
    "folder_digest",
    "imports_of_file",
    "module_of",
    "qualified_name",
    "source_closure",
]

OUR_PACKAGES = ("ttr", "ds_grammar", "grounding", "tutoring")
"""The packages whose sources are followed; anything else is a dependency recorded by
version."""


def _ours(name: str) -> bool:
    return name.split(".")[0] in OUR_PACKAGES


def _file_of(module: str) -> Path | None:
    """The source file of ``module`` (a package's ``__init__.py``), None if not ours or
    not a Python source."""
    if not _ours(module):
        return None
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None
    if spec is None or spec.origin is None or not spec.origin.endswith(".py"):
        return None
    return Path(spec.origin)


def _is_package(path: Path) -> bool:
    return path.name == "__init__.py"


def _package_modules(package: str) -> set[str]:
    """Every module of the package ``package`` (of ours), subpackages included."""
    init = _file_of(package)
    if init is None or not _is_package(init):
        return set()
    root = init.parent
    out = set()
    for p in root.rglob("*.py"):
        parts = p.relative_to(root).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out.add(".".join((package, *parts)))
    return out


def _defining_modules(package: str, name: str) -> set[str]:
    """The module of ours that defines ``package.name`` when the package exports it (a
    lazily exported class or function); when that cannot be told (the name does not
    resolve), every module of the package, so that nothing is left out."""
    try:
        obj = getattr(importlib.import_module(package), name)
    except (ImportError, AttributeError):
        return _package_modules(package)
    module = getattr(obj, "__module__", None)
    return {module} if isinstance(module, str) and _ours(module) else set()


def _imports(module: str, path: Path) -> set[str]:
    """The modules of ours that ``module`` (at ``path``) imports anywhere in its code."""
    st = path.stat()
    return set(_imports_of(module, path, st.st_mtime_ns, st.st_size))


@functools.lru_cache(maxsize=4096)
def _imports_of(module: str, path: Path, mtime_ns: int, size: int) -> frozenset[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: set[str] = set()
    package = module if _is_package(path) else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".") if package else []
                parts = parts[: len(parts) - (node.level - 1)]
                base = ".".join(parts + ([base] if base else []))
            found.add(base)
            for a in node.names:
                sub = f"{base}.{a.name}"
                if _file_of(sub) is not None:
                    found.add(sub)
                elif _ours(base):
                    found.update(_defining_modules(base, a.name))
    # a submodule's import runs its packages' __init__ too
    for name in list(found):
        parts = name.split(".")
        found.update(".".join(parts[:i]) for i in range(1, len(parts)))
    return frozenset(m for m in found if _ours(m))


def imports_of_file(path: Path) -> tuple[str, ...]:
    """The modules of ours that the Python file ``path`` (a module outside our packages,
    such as a plugged-in component) imports, sorted."""
    return tuple(sorted(_imports("", Path(path))))


def source_closure(modules: Iterable[str]) -> tuple[Path, ...]:
    """The source files of ``modules`` and of every module of ours they import,
    transitively (sorted, no repeats)."""
    modules = sorted(set(modules))
    todo = list(modules)
    for m in modules:
        parts = m.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)))
    seen: dict[str, Path] = {}
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        path = _file_of(m)
        if path is None:
            continue
        seen[m] = path
        todo.extend(_imports(m, path) - seen.keys())
    return tuple(sorted(set(seen.values())))


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


@functools.lru_cache(maxsize=1024)
def _file_code(path: Path, mtime_ns: int, size: int) -> str:
    """A digest of the code of one file (docstrings and comments left out)."""
    source = path.read_text(encoding="utf-8")
    try:
        tree = ast.parse(source, filename=str(path))
    except SyntaxError:
        return hashlib.sha256(source.encode()).hexdigest()
    return hashlib.sha256(ast.dump(_strip_docstrings(tree)).encode()).hexdigest()


def files_digest(paths: Iterable[Path]) -> str:
    """A digest of the code of the Python files ``paths`` (their names and syntax trees
    without docstrings; the Python version's ``major.minor`` too, as the trees are its)."""
    h = hashlib.sha256(f"python {sys.version_info[0]}.{sys.version_info[1]}".encode())
    for p in sorted(Path(p) for p in paths):
        st = p.stat()
        h.update(f"\0{p.parent.name}/{p.name}\0".encode())
        h.update(_file_code(p, st.st_mtime_ns, st.st_size).encode())
    return h.hexdigest()[:16]


def code_digest(modules: Iterable[str]) -> str:
    """A digest of the code of ``modules`` and everything of ours they import
    (:func:`source_closure`, :func:`files_digest`)."""
    return files_digest(source_closure(modules))


def folder_digest(folder: Path | str) -> str:
    """A digest of every file under ``folder`` (relative names and bytes)."""
    root = Path(folder)
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        if p.is_file():
            h.update(p.relative_to(root).as_posix().encode() + b"\0")
            h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()[:16]


def qualified_name(obj: Any) -> str:
    """``module:QualName`` of a class or function.

    >>> qualified_name(ast.NodeVisitor)
    'ast:NodeVisitor'
    """
    module = getattr(obj, "__module__", None) or "?"
    return f"{module}:{getattr(obj, '__qualname__', type(obj).__qualname__)}"


def module_of(obj: Any) -> tuple[str, Path | None]:
    """The module name of a class or function and its source file (None when it has no
    Python source file)."""
    module = getattr(obj, "__module__", None) or ""
    try:
        src = inspect.getsourcefile(obj)
    except TypeError:
        src = None
    return module, Path(src) if src else None
