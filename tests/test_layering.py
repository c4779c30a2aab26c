"""The dependency direction is law: ttr <- {ds_grammar, grounding} <- tutoring.

Checked statically from every module's imports (including imports inside functions), so a
lazy import cannot sneak a dependency past the test.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
OURS = ("ttr", "ds_grammar", "grounding", "tutoring")
ALLOWED: dict[str, set[str]] = {
    "ttr": {"ttr"},
    "ds_grammar": {"ttr", "ds_grammar"},
    "grounding": {"ttr", "grounding"},
    "tutoring": set(OURS),
}
# A string that is exactly a module path of ours, as lazy-export tables hold them
# ({"Parser": "ds_grammar.engine.parser"} resolved with importlib at attribute access).
MODULE_PATH = re.compile(r"(ttr|ds_grammar|grounding|tutoring)(\.[a-z_][a-z0-9_]*)+")


def _imported_packages(path: Path) -> set[tuple[str, int]]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: set[tuple[str, int]] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.add((alias.name.split(".")[0], node.lineno))
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.add((node.module.split(".")[0], node.lineno))
        elif (
            isinstance(node, ast.Call)
            and getattr(node.func, "attr", None) == "import_module"
            and node.args
            and isinstance(node.args[0], ast.Constant)
        ):
            found.add((str(node.args[0].value).split(".")[0], node.lineno))
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and MODULE_PATH.fullmatch(node.value)
        ):
            found.add((node.value.split(".")[0], node.lineno))
    return found


@pytest.mark.parametrize("package", OURS)
def test_package_imports_only_what_its_layer_allows(package: str) -> None:
    offences = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for name, line in _imported_packages(path):
            if name in OURS and name not in ALLOWED[package]:
                offences.append(f"{path.relative_to(ROOT)}:{line}: imports {name}")
    assert not offences, "layering violated:\n" + "\n".join(offences)


def test_nothing_outside_tutoring_imports_it() -> None:
    offences = [f"{path.relative_to(ROOT)}:{line}"
                for package in ("ttr", "ds_grammar", "grounding")
                for path in sorted((ROOT / package).rglob("*.py"))
                for name, line in _imported_packages(path) if name == "tutoring"]
    assert not offences, "tutoring imported from below: " + ", ".join(offences)


def test_lexicon_is_data() -> None:
    code = [p for p in (ROOT / "lexicon").rglob("*.py") if p.name != "__init__.py"]
    assert not code, f"lexicon/ must hold grammar data only, found code: {code}"


def test_checker_sees_lazy_and_from_imports(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from ds_grammar.engine.parser import Parser\n    import grounding\n")
    assert {name for name, _ in _imported_packages(source)} == {"ds_grammar", "grounding"}


def test_checker_sees_module_paths_in_lazy_export_tables(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text('"""Mentions ds_grammar.engine.parser in prose."""\n'
                      '_EXPORTS = {"Parser": "ds_grammar.engine.parser", "x": "not a module"}\n')
    assert {name for name, _ in _imported_packages(source)} == {"ds_grammar"}


# ------------------------------------------------------------------ inside ds_grammar

# The parts of ds_grammar and the parts each may import (besides itself): engine <- grammar,
# engine <- dialogue <- generation; testing (grammar test files) beside generation; the CLI
# above all. A new part must be placed here.
_BELOW_DIALOGUE = {"errors", "engine", "grammar"}
DS_PARTS: dict[str, set[str]] = {
    "errors": set(),
    "engine": {"errors"},
    "grammar": {"errors", "engine"},
    "dialogue": _BELOW_DIALOGUE,
    "testing": _BELOW_DIALOGUE | {"dialogue"},
    "generation": _BELOW_DIALOGUE | {"dialogue"},
    "cli": {"errors", "engine", "grammar", "dialogue", "testing", "generation"},
}


def _part(module: str) -> str | None:
    """The part of ds_grammar a dotted module name belongs to (None: the package itself)."""
    parts = module.split(".")
    if parts[0] != "ds_grammar" or len(parts) < 2:
        return None
    return parts[1]


def test_every_part_of_ds_grammar_has_its_place() -> None:
    found = {p.name.removesuffix(".py") for p in (ROOT / "ds_grammar").iterdir()
             if (p.is_dir() and (p / "__init__.py").exists()) or p.suffix == ".py"}
    assert found - {"__init__"} <= set(DS_PARTS), found - {"__init__"} - set(DS_PARTS)


def _imported_modules(path: Path, module: str) -> set[tuple[str, int]]:
    """Every module of ours that ``path`` (the module ``module``) imports, with the line:
    top-level and function-local imports, ``from . import x`` resolved; imports under
    ``if TYPE_CHECKING:`` are annotations only and left out."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[tuple[str, int]] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                continue
            if isinstance(child, ast.Import):
                found.update((a.name, child.lineno) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    up = package.split(".")
                    up = up[: len(up) - (child.level - 1)]
                    base = ".".join(up + ([base] if base else []))
                found.add((base, child.lineno))
                found.update((f"{base}.{a.name}", child.lineno) for a in child.names)
            visit(child)

    visit(tree)
    return {(m, line) for m, line in found if m.split(".")[0] in OURS}


def _modules() -> dict[str, Path]:
    out = {}
    for package in OURS:
        for path in sorted((ROOT / package).rglob("*.py")):
            name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            out[name.removesuffix(".__init__")] = path
    return out


def test_ds_grammar_parts_import_only_the_parts_they_may() -> None:
    offences = []
    modules = _modules()
    for module, path in modules.items():
        mine = _part(module)
        if mine is None:
            continue
        for target, line in _imported_modules(path, module):
            while target and target not in modules:  # a name imported from a module
                target = target.rpartition(".")[0]
            theirs = _part(target)
            if theirs is not None and theirs != mine and theirs not in DS_PARTS.get(mine, set()):
                offences.append(f"{path.relative_to(ROOT)}:{line}: {mine} imports {target}")
    assert not offences, "ds_grammar layering violated:\n" + "\n".join(offences)


def _graph() -> dict[str, set[str]]:
    """The import graph of our modules (function-local imports included); an import of a
    package's own ``__init__`` from inside the package is not an edge (re-exports)."""
    modules = _modules()
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for module, path in modules.items():
        for target, _ in _imported_modules(path, module):
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != module and not module.startswith(target + "."):
                graph[module].add(target)
    return graph


def strongly_connected_components(graph: dict[str, set[str]]) -> list[set[str]]:
    """Tarjan's algorithm, iteratively."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[set[str]] = []
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = set()
                while True:
                    m = stack.pop()
                    on_stack.discard(m)
                    component.add(m)
                    if m == node:
                        break
                out.append(component)
    return out


def test_components_are_found() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert sorted(map(sorted, strongly_connected_components(graph))) == [
        ["a", "b", "c"], ["d"], ["e"]]


def test_no_import_cycle_spans_more_than_one_module() -> None:
    cycles = [sorted(c) for c in strongly_connected_components(_graph()) if len(c) > 1]
    assert not cycles, f"import cycles (function-local imports counted): {cycles}"


def test_checker_sees_function_local_and_relative_imports(tmp_path: Path) -> None:
    package = tmp_path / "ds_grammar" / "engine"
    package.mkdir(parents=True)
    source = package / "m.py"
    source.write_text("from . import tree\ndef f():\n    from ds_grammar.grammar import loader\n")
    found = {m for m, _ in _imported_modules(source, "ds_grammar.engine.m")}
    assert {"ds_grammar.engine.tree", "ds_grammar.grammar.loader"} <= found
    assert _part("ds_grammar.grammar.loader") == "grammar" and _part("ds_grammar") is None
    assert "grammar" not in DS_PARTS["engine"] and "engine" in DS_PARTS["grammar"]
