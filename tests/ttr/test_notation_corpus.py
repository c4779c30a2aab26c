"""The notation on DyLan's own output and grammar files (read from ../shared, never copied).

- every semantics string in the golden files (``words[].semantics``, ``turns[].semantics``,
  ``final_semantics``, ``last_semantics``) parses and prints back character for character;
- every ``Fo(...)`` formula in the golden ``final_tree`` print-outs (lambda abstracts,
  merges) does too;
- every ``ttrput(...)`` formula in the shared DyLan grammar files parses (metavariables,
  epsilon terms) and round-trips, except the one with a genuine duplicate label.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from ttr.errors import TTRSyntaxError
from ttr.parse import parse
from ttr.printing import to_dylan


def _balanced(text: str, start: int) -> str | None:
    depth, i = 1, start
    while i < len(text):
        depth += {"(": 1, ")": -1}.get(text[i], 0)
        if depth == 0:
            return text[start:i]
        i += 1
    return None


def _records(shared: Path) -> Iterator[dict[str, object]]:
    files = sorted((shared / "golden").glob("*.jsonl"))
    if not files:
        pytest.skip("no golden files in the shared folder")
    for f in files:
        with f.open(encoding="utf-8") as fh:
            for line in fh:
                yield json.loads(line)


@pytest.fixture(scope="module")
def golden(shared_dir: Path) -> tuple[list[str], list[str]]:
    semantics: set[str] = set()
    formulae: set[str] = set()
    for rec in _records(shared_dir):
        for item in [rec, *rec.get("words", []), *(rec.get("turns") or [])]:  # type: ignore[misc]
            for key in ("semantics", "final_semantics", "last_semantics"):
                value = item.get(key)
                if isinstance(value, str):
                    semantics.add(value)
        tree = rec.get("final_tree") or ""
        assert isinstance(tree, str)
        for m in re.finditer(r"Fo\(", tree):
            inner = _balanced(tree, m.end())
            if inner is not None:
                formulae.add(inner)
    return sorted(semantics), sorted(formulae)


def test_golden_semantics_print_back_identically(golden: tuple[list[str], list[str]]) -> None:
    semantics, _ = golden
    assert len(semantics) > 1000
    differ = [s for s in semantics if to_dylan(parse(s)) != s]
    assert differ == [], f"{len(differ)}/{len(semantics)} print differently, e.g. {differ[:3]}"


def test_golden_tree_formulae_print_back_identically(
    golden: tuple[list[str], list[str]],
) -> None:
    _, formulae = golden
    assert any("^" in f for f in formulae)  # lambda abstracts are among them
    differ = [f for f in formulae if to_dylan(parse(f)) != f]
    assert differ == [], f"{len(differ)}/{len(formulae)} print differently, e.g. {differ[:3]}"


# DyLan grammar file lines whose formula is genuinely ill-formed (reported, not read).
KNOWN_BAD = {("2015-english-ttr-robot/lexical-macros.txt", 80): "duplicate label 'p3'"}


def test_grammar_file_formulae(shared_dir: Path) -> None:
    found, failures = 0, {}
    for f in sorted((shared_dir / "dylan-grammars").glob("*/*.txt")):
        where = f"{f.parent.name}/{f.name}"
        text = f.read_text(encoding="utf-8", errors="replace")
        for n, line in enumerate(text.splitlines(), 1):
            for m in re.finditer(r"ttrput\(", line):
                formula = _balanced(line, m.end())
                if formula is None:
                    continue
                found += 1
                try:
                    t = parse(formula, source=where)
                except TTRSyntaxError as err:
                    failures[(where, n)] = err.message
                    continue
                assert parse(to_dylan(t)) == t, (where, n, formula)
    if not found:
        pytest.skip("no DyLan grammar files in the shared folder")
    assert found > 300
    assert set(failures) == set(KNOWN_BAD)
    for key, message in KNOWN_BAD.items():
        assert message in failures[key]
