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
# ({"Parser": "ds_grammar.parser"} resolved with importlib at attribute access).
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
    for package in ("ttr", "ds_grammar", "grounding"):
        assert "tutoring" not in ALLOWED[package]


def test_lexicon_is_data() -> None:
    code = [p for p in (ROOT / "lexicon").rglob("*.py") if p.name != "__init__.py"]
    assert not code, f"lexicon/ must hold grammar data only, found code: {code}"


def test_checker_sees_lazy_and_from_imports(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from ds_grammar.parser import Parser\n    import grounding\n")
    assert {name for name, _ in _imported_packages(source)} == {"ds_grammar", "grounding"}


def test_checker_sees_module_paths_in_lazy_export_tables(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text('"""Mentions ds_grammar.parser in prose."""\n'
                      '_EXPORTS = {"Parser": "ds_grammar.parser", "x": "not a module"}\n')
    assert {name for name, _ in _imported_packages(source)} == {"ds_grammar"}
