"""The parser of a grammar folder: read (checked), compiled to engine values, cached.

:func:`engine_grammar` turns what a user has (a folder path, a loaded
:class:`~ds_grammar.grammar.syntax.Grammar`, or an already compiled
:class:`~ds_grammar.engine.compiled.EngineGrammar`) into what the engine runs;
:class:`Parser` is the engine's parser built from any of them (``ds_grammar.Parser``).

>>> import ds_grammar
>>> p = Parser(ds_grammar.DEFAULT_GRAMMAR)
>>> p.parse("this is red").ok
True
>>> engine_grammar(ds_grammar.DEFAULT_GRAMMAR) is engine_grammar(ds_grammar.DEFAULT_GRAMMAR)
True
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from ds_grammar.engine import parser as engine
from ds_grammar.engine.compiled import EngineGrammar, Order
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.files import GRAMMAR_FILES
from ds_grammar.grammar.loader import load_grammar
from ds_grammar.grammar.syntax import Grammar
from ttr.memo import Memo

__all__ = ["GrammarSource", "Parser", "engine_grammar", "folder_stamp"]

GrammarSource = str | os.PathLike[str] | Grammar | EngineGrammar
"""A grammar folder's path, a loaded grammar, or a compiled one."""

_FOLDERS: Memo[tuple[Any, ...], EngineGrammar] = Memo(64)


def folder_stamp(folder: str | os.PathLike[str]) -> tuple[Any, ...]:
    """What a folder's grammar is read from, cheaply: its absolute path and the size and
    modification time of each grammar file (a changed file is read again)."""
    root = os.path.abspath(os.fspath(folder))
    stamp: list[Any] = [root]
    for name in GRAMMAR_FILES:
        try:
            st = os.stat(os.path.join(root, name))
        except OSError:
            stamp.append((name, None))
        else:
            stamp.append((name, st.st_size, st.st_mtime_ns))
    return tuple(stamp)


def engine_grammar(source: GrammarSource) -> EngineGrammar:
    """The engine form of ``source``; a folder is read (:func:`load_grammar`, raising
    :class:`~ds_grammar.errors.GrammarErrors` listing every problem) and compiled once per
    process while its files stay the same (:func:`folder_stamp`)."""
    match source:
        case EngineGrammar():
            return source
        case Grammar():
            return compile_grammar(source)
        case str() | os.PathLike():
            key = folder_stamp(source)
            hit = _FOLDERS.get(key)
            if hit is None:
                hit = _FOLDERS.put(key, compile_grammar(load_grammar(key[0])))
            return hit
        case _:
            raise TypeError(f"not a grammar folder or grammar: {source!r}")


class Parser(engine.Parser):
    """``Parser(grammar, participants=("usr", "sys"), order="oldest-first")``: the engine's
    :class:`~ds_grammar.engine.parser.Parser` for a grammar folder, a loaded grammar or a
    compiled one (see :func:`engine_grammar`)."""

    def __init__(self, grammar: GrammarSource, participants: Sequence[str] = ("usr", "sys"),
                 order: Order = "oldest-first") -> None:
        super().__init__(engine_grammar(grammar), participants, order)
