"""Where the engine's actions come from in a grammar folder's files.

The compiled lexicon keeps each word's entries in the order of the loaded grammar's
lexical actions (:func:`~ds_grammar.grammar.compile.compile_grammar`), so the ``i``-th
entry of a word is the ``i``-th :class:`~ds_grammar.grammar.syntax.LexicalAction` of that
word: :class:`Sources` gives its lexicon line (``lexicon.txt:12``) and its template
(``lexical-actions.txt:230``), and the definition of each computational action.

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> g = load_grammar_texts({"lexicon.txt": "john proper john\\nmary proper mary",
...     "lexical-actions.txt": "proper(NAME)\\nIF ?ty(e)\\nTHEN put(ty(e))\\nELSE abort",
...     "computational-actions.txt": ""})
>>> s = Sources.of(g)
>>> s.entry("mary", 0)
'lexicon.txt:2 (mary proper mary), lexical-actions.txt:1 proper(NAME)'
>>> s.entry("mary", 1) is None
True
"""

from __future__ import annotations

import os
from collections.abc import Mapping

import attrs

from ds_grammar.grammar.syntax import Grammar, LexicalAction, Location

__all__ = ["Sources"]


def _at(loc: Location | None) -> str | None:
    if loc is None:
        return None
    file = loc.file
    if os.path.isabs(file):
        rel = os.path.relpath(file)
        file = rel if not rel.startswith("..") else file
    return f"{file}:{loc.line}"


@attrs.frozen
class Sources:
    """The loaded grammar's lexical actions by word (in the compiled order) and its
    computational actions by name."""

    by_word: Mapping[str, tuple[LexicalAction, ...]]
    computational: Mapping[str, Location | None]
    parameters: Mapping[str, tuple[str, ...]]

    @classmethod
    def of(cls, grammar: Grammar) -> Sources:
        by_word: dict[str, list[LexicalAction]] = {}
        for la in grammar.lexical_actions:
            by_word.setdefault(la.word, []).append(la)
        return cls({w: tuple(v) for w, v in by_word.items()},
                   {ca.name: ca.location for ca in grammar.computational_actions},
                   {t.name: t.parameters for t in grammar.templates})

    def entry(self, word: str, index: int) -> str | None:
        """Where the ``index``-th entry of ``word`` is written: its lexicon line and its
        template (``file:line``, paths relative to the working directory when inside it)."""
        entries = self.by_word.get(word, ())
        if not 0 <= index < len(entries):
            return None
        la = entries[index]
        line = " ".join((la.word, la.name, *la.arguments))
        parts = []
        lexicon = _at(la.entry_location)
        if lexicon is not None:
            parts.append(f"{lexicon} ({line})")
        template = _at(la.location)
        if template is not None:
            parts.append(f"{template} {la.name}({', '.join(self.parameters.get(la.name, ()))})")
        return ", ".join(parts) if parts else None

    def action(self, name: str) -> str | None:
        """Where the computational action ``name`` is defined (``file:line``)."""
        return _at(self.computational.get(name))
