"""Checking a DyLan grammar folder: every problem at once, not just the first.

:func:`lint` reads the folder with :func:`ds_grammar.grammar.loader.read_grammar` (syntax errors,
unknown labels and actions, unknown macros, argument-count mismatches, structure errors,
bad TTR formulas) and adds checks the loader does not need:

- ``make(M)`` must be one downward step (``\\/0``, ``\\/1``, ``\\/*``, ``\\/L``, ``\\/U``);
- a placeholder with spaces (``v(TENSE, PERSON)``): DyLan substitutes it with the space,
  so ``PERSON`` alone is never replaced (warning).

Problems are :class:`~ds_grammar.errors.GrammarError` values with ``severity`` ``"error"``
or ``"warning"``, sorted by file and line.

>>> import os
>>> [p.message for p in lint(os.devnull)]
['not a grammar folder: /dev/null']
"""

from __future__ import annotations

from pathlib import Path

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.loader import read_grammar
from ds_grammar.grammar.syntax import Grammar, LexicalTemplate, Location, Make, walk_actions

__all__ = ["has_errors", "lint"]


def lint(folder: str | Path) -> list[GrammarError]:
    """Every problem in the grammar folder (errors and warnings), in file/line order."""
    grammar, errors = read_grammar(folder)
    problems = list(errors) + list(grammar.warnings)
    problems.extend(_make_steps(grammar))
    for template in grammar.templates:
        problems.extend(_placeholders(template))
    problems.sort(key=lambda p: (p.file, p.line, p.column, p.message))
    return problems


def has_errors(problems: list[GrammarError]) -> bool:
    """True when some problem is an error (not only warnings)."""
    return any(p.severity == "error" for p in problems)


def _at(loc: Location | None, message: str, severity: str = "error") -> GrammarError:
    if loc is None:
        return GrammarError(message, severity=severity)
    return GrammarError(
        message, file=loc.file, line=loc.line, column=loc.column, text=loc.text,
        severity=severity,
    )


def _make_steps(grammar: Grammar) -> list[GrammarError]:
    out: list[GrammarError] = []
    seen: set[tuple[str, int]] = set()
    bodies = [(a.location, a.body) for a in grammar.lexical_actions]
    bodies += [(a.location, a.body) for a in grammar.computational_actions]
    for loc, body in bodies:
        for action in walk_actions(body):
            if isinstance(action, Make):
                ops = action.modality.ops
                if len(ops) != 1 or ops[0].up or ops[0].path not in ("0", "1", "*", "L", "U"):
                    key = (loc.file if loc else "", loc.line if loc else 0)
                    if key in seen:
                        continue
                    seen.add(key)
                    out.append(
                        _at(loc, f"make({str(action.modality)[1:-1]}) must be one downward step "
                            "(\\/0, \\/1, \\/*, \\/L or \\/U)")
                    )
    return out


def _placeholders(template: LexicalTemplate) -> list[GrammarError]:
    out: list[GrammarError] = []
    for p in template.parameters:
        if p != p.strip():
            out.append(
                _at(template.location,
                    f"placeholder {p!r} of '{template.name}' has spaces: DyLan substitutes it "
                    f"with them, so {p.strip()!r} alone is never replaced", "warning")
            )
    return out
