"""Dynamic Syntax with TTR: LOFT trees, the action language, grammar folders, the parser.

Imports ``ttr`` only. A grammar is a folder in DyLan's format, read with a Lark grammar
(:mod:`ds_grammar.loader`); the parser is incremental, word by word, and reports a TTR
record type after every word (:mod:`ds_grammar.parser`). Names are loaded lazily.

- ``load_grammar(folder)`` -> :class:`~ds_grammar.syntax.Grammar` (raises
  :class:`GrammarError` listing every problem with file:line:col);
  ``ds_grammar.lint.lint(folder)`` collects them instead;
- ``Parser(folder_or_grammar)``: ``parser.start()`` -> an immutable ``ParseState``;
  ``state.advance(word, speaker=...)`` -> a new state; ``state.semantics()``;
  ``parser.parse(text)`` -> ``ParseResult``;
- ``ds_grammar.tokenize.tokenize(text)``: DyLan's tokenisation. (``lint`` and
  ``tokenize`` are not re-exported here: they share their module's name, and a loaded
  submodule would shadow the function.)
"""

from __future__ import annotations

import importlib
import os
from typing import Any

DEFAULT_GRAMMAR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                               "lexicon", "english")
"""Our English tutoring grammar, ``lexicon/english`` (the default of parse, dialogue and
generate)."""

_EXPORTS = {
    "GrammarError": "ds_grammar.errors",
    "Grammar": "ds_grammar.syntax",
    "load_grammar": "ds_grammar.loader",
    "Parser": "ds_grammar.parser",
    "ParseState": "ds_grammar.parser",
    "ParseResult": "ds_grammar.parser",
    "UnknownWord": "ds_grammar.parser",
    "Tree": "ds_grammar.tree",
}

__all__ = [
    "DEFAULT_GRAMMAR",
    "Grammar",
    "GrammarError",
    "ParseResult",
    "ParseState",
    "Parser",
    "Tree",
    "UnknownWord",
    "load_grammar",
]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'ds_grammar' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
