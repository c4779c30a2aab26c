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

:func:`extended_grammar` reads a copy of a folder whose lexicon has lines appended (an
agent's own lexicon extension) by reading and compiling only the new lines.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import attrs

from ds_grammar.engine import parser as engine
from ds_grammar.engine.compiled import EngineGrammar, Order
from ds_grammar.errors import GrammarError
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.declarations import read_lexicon
from ds_grammar.grammar.files import GRAMMAR_FILES, LEXICON_FILE, Line, read_lines
from ds_grammar.grammar.loader import load_grammar
from ds_grammar.grammar.reader import Reader
from ds_grammar.grammar.syntax import Grammar
from ttr.memo import Memo

__all__ = ["GrammarSource", "Parser", "engine_grammar", "extended_grammar", "folder_stamp"]

GrammarSource = str | os.PathLike[str] | Grammar | EngineGrammar
"""A grammar folder's path, a loaded grammar, or a compiled one."""

_FOLDERS: Memo[tuple[Any, ...], EngineGrammar] = Memo(64)
_SYNTAX: Memo[tuple[Any, ...], Grammar] = Memo(8)  # the loaded form of recent folders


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
                hit = _FOLDERS.put(key, compile_grammar(_syntax(key)))
            return hit
        case _:
            raise TypeError(f"not a grammar folder or grammar: {source!r}")


def _syntax(key: tuple[Any, ...]) -> Grammar:
    hit = _SYNTAX.get(key)
    return hit if hit is not None else _SYNTAX.put(key, load_grammar(key[0]))


def _lexicon_lines(folder: Path) -> list[Line] | None:
    try:
        text = (folder / LEXICON_FILE).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError):
        return None
    errors: list[GrammarError] = []
    lines = [ln for ln in read_lines(text, str(folder / LEXICON_FILE), errors) if ln is not None]
    return None if errors else lines


def _added_lines(folder: Path, base: Path) -> list[Line] | None:
    """The lexicon lines ``folder`` adds to ``base`` when it is a copy of ``base`` whose
    lexicon has lines appended (every other grammar file the same), else None."""
    for name in GRAMMAR_FILES:
        if name == LEXICON_FILE:
            continue
        a, b = folder / name, base / name
        if a.is_file() != b.is_file() or (a.is_file() and a.read_bytes() != b.read_bytes()):
            return None
    mine, theirs = _lexicon_lines(folder), _lexicon_lines(base)
    if mine is None or theirs is None or mine[:len(theirs)] != theirs:
        return None
    return mine[len(theirs):]


def _read_added(folder: Path, base: Grammar, added: list[Line]) -> Grammar | None:
    """The lexical actions of the ``added`` lines, read as :func:`load_grammar` reads
    them in ``folder`` (its templates and macros ``base``'s); None when reading them finds
    any problem or a line ``base`` has already (a full read reports those)."""
    last = added[-1].number
    at = {ln.number: ln.raw for ln in added}
    text = "\n".join(at.get(i, "") for i in range(1, last + 1))
    reader = Reader(folder, texts={LEXICON_FILE: text})
    if [ln for ln in reader.lines(LEXICON_FILE) if ln is not None] != added:
        return None  # the lines do not read the same on their own (a comment spanning)
    reader.macros = {m.name: m for m in base.macros}
    templates = {t.name: t for t in base.templates}
    entries, actions = read_lexicon(reader, templates)
    known = {(e.word, e.template, e.arguments) for e in base.entries}
    if reader.errors or reader.warnings or any((e.word, e.template, e.arguments) in known
                                               for e in entries):
        return None
    return Grammar(folder.name, actions, ())


def extended_grammar(folder: str | os.PathLike[str], base: str | os.PathLike[str]
                     ) -> EngineGrammar:
    """``engine_grammar(folder)`` for a ``folder`` that is a copy of the grammar folder
    ``base`` with lines appended to its ``lexicon.txt`` (an agent's own lexicon
    extension): only the added lines are read and compiled, onto ``base``'s grammar.
    Whenever that is not the case (another file differs, the base lexicon was changed,
    the base has warnings, an added line has a problem or repeats one) ``folder`` is read
    whole. Memoised as
    :func:`engine_grammar` memoises, so ``engine_grammar(folder)`` then returns this.

    Law (``test_an_extended_grammar_is_the_folder_read_whole``): the result equals the
    folder's grammar read whole (``compile_grammar(load_grammar(folder))``).
    """
    key = folder_stamp(folder)
    hit = _FOLDERS.get(key)
    if hit is not None:
        return hit
    root, base_key = Path(key[0]), folder_stamp(base)
    added = _added_lines(root, Path(base_key[0]))
    if not added:
        return engine_grammar(folder)
    base_syntax = _syntax(base_key)
    if base_syntax.warnings:  # they name the base folder's files, not these
        return engine_grammar(folder)
    new = _read_added(root, base_syntax, added)
    if new is None:
        return engine_grammar(folder)
    try:
        part = compile_grammar(new)
    except GrammarError:
        return engine_grammar(folder)
    old = engine_grammar(base)
    lexicon = {w: list(v) for w, v in old.lexicon.items()}
    for w, las in part.lexicon.items():
        lexicon.setdefault(w, []).extend(las)
    grammar = attrs.evolve(old, lexicon={w: tuple(v) for w, v in lexicon.items()},
                           name=root.name)
    return _FOLDERS.put(key, grammar)


class Parser(engine.Parser):
    """``Parser(grammar, participants=("usr", "sys"), order="oldest-first")``: the engine's
    :class:`~ds_grammar.engine.parser.Parser` for a grammar folder, a loaded grammar or a
    compiled one (see :func:`engine_grammar`)."""

    def __init__(self, grammar: GrammarSource, participants: Sequence[str] = ("usr", "sys"),
                 order: Order = "oldest-first") -> None:
        super().__init__(engine_grammar(grammar), participants, order)
