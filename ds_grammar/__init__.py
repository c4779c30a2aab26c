"""Dynamic Syntax with TTR: LOFT trees, the action language, grammar folders, the parser.

Imports ``ttr`` only. A grammar is a folder in DyLan's format, read with a Lark grammar
(:mod:`ds_grammar.loader`); the parser is incremental, word by word, and reports a TTR
record type after every word (:mod:`ds_grammar.parser`). Names are loaded lazily.

- ``load_grammar(folder)`` -> :class:`~ds_grammar.syntax.Grammar` (raises
  :class:`GrammarError` listing every problem with file:line:col); ``lint(folder)``;
- ``Parser(folder_or_grammar)``: ``parser.start()`` -> an immutable ``ParseState``;
  ``state.advance(word, speaker=...)`` -> a new state; ``state.semantics()``;
  ``parser.parse(text)`` -> ``ParseResult``;
- ``tokenize(text)``: DyLan's tokenisation.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "GrammarError": "ds_grammar.errors",
    "Grammar": "ds_grammar.syntax",
    "load_grammar": "ds_grammar.loader",
    "lint": "ds_grammar.lint",
    "Parser": "ds_grammar.parser",
    "ParseState": "ds_grammar.parser",
    "ParseResult": "ds_grammar.parser",
    "UnknownWord": "ds_grammar.parser",
    "Tree": "ds_grammar.tree",
    "tokenize": "ds_grammar.tokenize",
}

__all__ = [
    "Grammar",
    "GrammarError",
    "ParseResult",
    "ParseState",
    "Parser",
    "Tree",
    "UnknownWord",
    "lint",
    "load_grammar",
    "tokenize",
]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'ds_grammar' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
