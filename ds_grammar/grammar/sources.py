"""Where the engine's actions come from in a grammar folder's files.

The compiled lexicon keeps each word's entries in the order of the loaded grammar's
lexical actions (:func:`~ds_grammar.grammar.compile.compile_grammar`), so the ``i``-th
entry of a word is the ``i``-th :class:`~ds_grammar.grammar.syntax.LexicalAction` of that
word: :class:`Sources` gives its lexicon line (``lexicon.txt:12``) and its template
(``lexical-actions.txt:230``), the definition of each computational action, and the
lexicon lines of a word that loading left out, with the reason (a word whose every line
was left out is "not in the lexicon" to the parser).

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> g = load_grammar_texts({"lexicon.txt": "john proper john\\nmary proper mary",
...     "lexical-actions.txt": "proper(NAME)\\nIF ?ty(e)\\nTHEN put(ty(e))\\nELSE abort",
...     "computational-actions.txt": ""})
>>> s = Sources.of(g)
>>> s.entry("mary", 0)
'lexicon.txt:2 (mary proper mary), lexical-actions.txt:1 proper(NAME)'
>>> s.entry("mary", 1) is None
True
>>> g = load_grammar_texts({"lexicon.txt": "john propre john",
...     "lexical-actions.txt": "proper(NAME)\\nIF ?ty(e)\\nTHEN put(ty(e))\\nELSE abort",
...     "computational-actions.txt": ""})
>>> print(Sources.of(g).left_out("john")[0])
lexicon.txt:1 (john propre john) was left out: no lexical action 'propre' in lexical-actions.txt (did you mean 'proper'?)
"""

from __future__ import annotations

import os
from collections.abc import Mapping

import attrs

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.files import LEXICON_FILE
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
    dropped: Mapping[str, tuple[str, ...]] = attrs.field(factory=dict)

    @classmethod
    def of(cls, grammar: Grammar) -> Sources:
        by_word: dict[str, list[LexicalAction]] = {}
        for la in grammar.lexical_actions:
            by_word.setdefault(la.word, []).append(la)
        dropped: dict[str, list[str]] = {}
        for w in grammar.warnings:
            if isinstance(w, GrammarError) and _left_out(w):
                dropped.setdefault(w.text.split()[0], []).append(_why_left_out(w))
        return cls({w: tuple(v) for w, v in by_word.items()},
                   {ca.name: ca.location for ca in grammar.computational_actions},
                   {t.name: t.parameters for t in grammar.templates},
                   {w: tuple(v) for w, v in dropped.items()})

    def left_out(self, word: str) -> tuple[str, ...]:
        """The lexicon lines of ``word`` that loading left out, each as ``file:line (the
        line) was left out: why``."""
        return self.dropped.get(word, ())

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


def _left_out(w: GrammarError) -> bool:
    """A warning about a lexicon line of a word that loading left out."""
    return (os.path.basename(w.file) == LEXICON_FILE and w.line > 0 and bool(w.text.split())
            and w.message.startswith(f"'{w.text.split()[0]}' left out: "))


def _why_left_out(w: GrammarError) -> str:
    reason = w.message.split(" left out: ", 1)[1].removesuffix(" (DyLan skips such lines)")
    hint = f" ({w.hint.removeprefix('hint: ')})" if w.hint else ""
    where = _at(Location(w.file, w.line, w.column))
    return f"{where} ({' '.join(w.text.split())}) was left out: {reason}{hint}"
