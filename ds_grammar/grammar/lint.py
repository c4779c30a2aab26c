"""Checking a DyLan grammar folder: every problem at once, not just the first.

:func:`lint` reads the folder with :func:`ds_grammar.grammar.loader.read_grammar` (syntax
errors, unknown labels, actions and macros with the closest known name, a missing macro
file, argument-count mismatches, structure errors, bad TTR formulas) and adds what the
loader lets pass because DyLan does, or does not need to know:

- the checks of :mod:`ds_grammar.grammar.lint_checks`: a lexicon line whose missing
  arguments would leave a placeholder in its action, a lexicon line naming no template
  (with "did you mean"), an empty lexicon or set of computational actions, a line of only
  whitespace that cuts an entry in two, a macro named like an action or hiding another's
  calls, a macro nothing calls (warning), ``make`` along anything but one downward step,
  a placeholder with spaces (warning);
- :func:`ds_grammar.grammar.tree_check.check_trees`: how the actions build trees (a node
  with two types, a functor that does not fit, a node made without a type, a node left
  with one fixed daughter, a ``go`` that cannot succeed, a function formula on a node of
  basic type).

A folder lint passes with no error loads, and the parser runs it on any input without
failing inside the engine (tests/ds_grammar/grammar/test_fuzz.py checks both on mutated
grammars). Problems are :class:`~ds_grammar.errors.GrammarError` values with ``severity``
``"error"`` or ``"warning"``, one per place and message: problems of a whole file first,
then by file and line.

>>> import os
>>> [p.message for p in lint(os.devnull)]
['not a grammar folder: /dev/null']
"""

from __future__ import annotations

from pathlib import Path

from ds_grammar.errors import GrammarError
from ds_grammar.grammar import lint_checks as checks
from ds_grammar.grammar.declarations import UnknownTemplate
from ds_grammar.grammar.loader import read_grammar
from ds_grammar.grammar.syntax import Grammar
from ds_grammar.grammar.tree_check import check_trees

__all__ = ["has_errors", "lint", "lint_grammar"]


def lint(folder: str | Path) -> list[GrammarError]:
    """Every problem in the grammar folder (errors and warnings), in file/line order."""
    return lint_grammar(folder)[1]


def lint_grammar(folder: str | Path) -> tuple[Grammar, list[GrammarError]]:
    """The grammar as read (entries with problems left out) and every problem in the
    folder, as :func:`lint` lists them: the grammar of a folder with no error is what
    :func:`~ds_grammar.grammar.loader.load_grammar` returns."""
    root = Path(folder)
    grammar, errors = read_grammar(root)
    problems = list(errors)
    problems += [w for w in grammar.warnings if not isinstance(w, UnknownTemplate)]
    if root.is_dir():
        problems += checks.unknown_templates(grammar.warnings)
        problems += checks.missing_arguments(grammar)
        problems += checks.empty_files(root, grammar)
        problems += checks.whitespace_lines(root)
        problems += checks.macro_heads(grammar)
        problems += checks.make_steps(grammar)
        for template in grammar.templates:
            problems += checks.spaced_placeholders(template)
        problems += check_trees(grammar)
    return grammar, _in_order(problems)


def _in_order(problems: list[GrammarError]) -> list[GrammarError]:
    seen: set[tuple[str, int, int, str]] = set()
    out = []
    for p in problems:
        key = (p.file, p.line, p.column, p.message)
        if key not in seen:
            seen.add(key)
            out.append(p)
    out.sort(key=lambda p: (p.line > 0, p.file, p.line, p.column, p.message))
    return out


def has_errors(problems: list[GrammarError]) -> bool:
    """True when some problem is an error (not only warnings)."""
    return any(p.severity == "error" for p in problems)
