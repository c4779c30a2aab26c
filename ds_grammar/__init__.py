"""Dynamic Syntax with TTR: LOFT trees, the action language, grammar folders, the parser,
the dialogue context and generation.

Imports ``ttr`` only. The subpackages, each importing only those before it:

- :mod:`ds_grammar.engine`: DS proper (trees, labels, actions, computational actions,
  formulas, maximal semantics, the incremental parser over a compiled grammar);
- :mod:`ds_grammar.grammar`: grammar folders in DyLan's format (Lark file, syntax tree,
  loader, lint) compiled to engine values;
- :mod:`ds_grammar.dialogue`: speech-act rules and the shared dialogue context;
- :mod:`ds_grammar.generation`: words for a goal record type;
- :mod:`ds_grammar.cli`: the ``dsttr`` sub-commands.

The names below are loaded lazily (importing ``ds_grammar`` loads nothing else):

- ``load_grammar(folder)`` -> :class:`Grammar` (raises :class:`GrammarError` listing every
  problem with file:line:col); ``lint(folder)`` collects them instead;
- ``Parser(folder_or_grammar)``: ``parser.start()`` -> an immutable :class:`ParseState`;
  ``state.advance(word, speaker=...)`` -> a new state; ``state.semantics()``;
  ``parser.parse(text)`` -> :class:`ParseResult`; ``tokenize(text)``: DyLan's tokenisation;
- ``DialogueContext.new(folder)``: ``ctx.turn(speaker, text)`` -> a new context,
  ``ctx.agreed()``; ``acts_of_state(state)`` -> the :class:`SpeechAct` values a grammar's
  rules infer;
- ``generate(goal, context=None)`` -> :class:`Generation` (or :class:`NoSentence`).
- ``tree_text(tree)`` -> an indented text tree; ``tree_svg(tree)`` -> an SVG picture
  (trees and parse states also show themselves in Jupyter).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from typing import Any



def _default_grammar() -> str:
    """``lexicon/english`` of the checkout, else the installed copy (package
    ``dsttr_lexicon``: the folder ``lexicon/`` installed under a name of ours)."""
    checkout = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                            "lexicon", "english")
    if os.path.isdir(checkout):
        return checkout
    spec = importlib.util.find_spec("dsttr_lexicon")
    if spec is not None and spec.submodule_search_locations:
        return os.path.join(list(spec.submodule_search_locations)[0], "english")
    return checkout


DEFAULT_GRAMMAR = _default_grammar()
"""Our English tutoring grammar, ``lexicon/english`` (the default of parse, dialogue and
generate)."""

_EXPORTS = {
    "GrammarError": "ds_grammar.errors",
    "Grammar": "ds_grammar.grammar.syntax",
    "load_grammar": "ds_grammar.grammar.loader",
    "lint": "ds_grammar.grammar.lint",
    "Parser": "ds_grammar.grammar.folder",
    "EngineGrammar": "ds_grammar.engine.compiled",
    "ParseState": "ds_grammar.engine.parser",
    "ParseResult": "ds_grammar.engine.parser",
    "UnknownWord": "ds_grammar.engine.parser",
    "Tree": "ds_grammar.engine.tree",
    "tree_svg": "ds_grammar.engine.display.svg",
    "tree_text": "ds_grammar.engine.display.text",
    "tokenize": "ds_grammar.engine.tokenize",
    "maximal_semantics": "ds_grammar.engine.semantics",
    "SpeechAct": "ds_grammar.dialogue.speech_acts",
    "SpeechActs": "ds_grammar.dialogue.speech_acts",
    "acts_of_state": "ds_grammar.dialogue.speech_acts",
    "DialogueContext": "ds_grammar.dialogue.context",
    "Turn": "ds_grammar.dialogue.context",
    "generate": "ds_grammar.generation.generator",
    "Generation": "ds_grammar.generation.generator",
    "NoSentence": "ds_grammar.generation.generator",
}

__all__ = ["DEFAULT_GRAMMAR", *sorted(_EXPORTS)]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'ds_grammar' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
