r"""Example utterances: the data a grammar folder gives the generator for its wording.

A grammar folder may hold :data:`CORPUS_FILE` (``example-utterances.txt``): sentences a
speaker of the grammar would say, one a line, from which the generator estimates which of
the word sequences that reach a goal sounds most natural
(:mod:`ds_grammar.generation.wording`). Any file of the same format can stand in for it
(``dsttr generate --corpus FILE``), for instance a dialogue corpus.

The format, line by line:

- an empty line, or one whose first non-blank characters are ``#`` or ``//``, is skipped;
- ``%name: value, value, ...`` declares the values of the slot ``%name``;
- anything else is an utterance: a first token ending in ``:`` is the speaker's label and
  is dropped (``T: what is this?``, ``usr:  it is red.``); so is everything from a token
  beginning with ``--`` on (an annotation: ``-- Info(color=red)``, ``--> 0:[...]``) and
  every token in angle brackets (mark-up: ``<rt>``, ``<none>``); what is left is
  tokenised as DyLan does (:func:`~ds_grammar.engine.tokenize.tokenize`). A token
  ``%name`` in an utterance is a slot: it stands for each of the slot's declared values.
  An utterance with no token left is skipped.

Slots may be declared in another file of the same corpus (:func:`read_corpus` takes
several), as a templated corpus keeps its values apart.

>>> c = corpus_of_text('''# tutoring
... T: what colour is this ?
... L:  it is %colour. <rt> -- Info(color=%colour)
... %colour: red, blue
... ''')
>>> c.utterances
(('what', 'color', 'is', 'this', '?'), ('it', 'is', '%colour', '.'))
>>> c.values("%colour")
('red', 'blue')
>>> corpus_of_text("%colour:\n", "tiny.txt")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ds_grammar.errors.GrammarSyntaxError: tiny.txt:1:9: a slot declaration without values
...
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from pathlib import Path

import attrs

from ds_grammar.engine.tokenize import tokenize
from ds_grammar.errors import GrammarError, GrammarSyntaxError
from ds_grammar.grammar.files import text_lines
from ttr.memo import Memo

__all__ = ["CORPUS_FILE", "Corpus", "corpus_of_text", "folder_corpus", "read_corpus"]

CORPUS_FILE = "example-utterances.txt"
"""The name of a grammar folder's example utterances."""

_SLOT_DECLARATION = re.compile(r"(%[A-Za-z0-9_]+)\s*:(.*)")
_MARKUP = re.compile(r"<[^<>\s]+>")


@attrs.frozen(cache_hash=True)
class Corpus:
    """Tokenised example utterances and the values of their slots (a value: equal when
    the utterances and slots are, whatever the files they were read from)."""

    utterances: tuple[tuple[str, ...], ...] = ()
    slots: tuple[tuple[str, tuple[str, ...]], ...] = ()

    def values(self, slot: str) -> tuple[str, ...]:
        """The declared values of ``slot`` (``%name``), in order; empty if undeclared."""
        for name, values in self.slots:
            if name == slot:
                return values
        return ()

    def __add__(self, other: Corpus) -> Corpus:
        """Both corpora's utterances; a slot declared in both has the values of both."""
        slots: dict[str, tuple[str, ...]] = dict(self.slots)
        for name, values in other.slots:
            slots[name] = tuple(dict.fromkeys(slots.get(name, ()) + values))
        return Corpus(self.utterances + other.utterances, tuple(sorted(slots.items())))

    def __bool__(self) -> bool:
        return bool(self.utterances)


def _utterance(text: str) -> tuple[str, ...]:
    tokens = text.split()
    if tokens and tokens[0].endswith(":") and len(tokens[0]) > 1:
        tokens = tokens[1:]  # the speaker's label
    kept: list[str] = []
    for t in tokens:
        if t.startswith("--"):
            break  # an annotation to the end of the line
        kept.append(_MARKUP.sub(" ", t))
    return tuple(tokenize(" ".join(kept)))


def _declaration(match: re.Match[str], line: str, file: str, number: int
                 ) -> tuple[str, tuple[str, ...]]:
    values = tuple(v.strip().lower() for v in match.group(2).split(",") if v.strip())
    if not values:
        raise GrammarSyntaxError("a slot declaration without values", file=file, line=number,
                                 column=match.end(1) + 2 + len(line) - len(line.lstrip()),
                                 text=line, hint="write it as '%name: value, value, ...'")
    return match.group(1).lower(), values


def corpus_of_text(text: str, file: str = "<string>") -> Corpus:
    """The corpus in ``text`` (the format of the module docstring); ``file`` names it in
    errors (:class:`~ds_grammar.errors.GrammarSyntaxError` with file:line:col)."""
    utterances: list[tuple[str, ...]] = []
    slots: dict[str, tuple[str, ...]] = {}
    for number, line in enumerate(text_lines(text), 1):
        body = line.strip()
        if not body or body.startswith(("#", "//")):
            continue
        m = _SLOT_DECLARATION.fullmatch(body)
        if m is not None:
            name, values = _declaration(m, line, file, number)
            slots[name] = tuple(dict.fromkeys(slots.get(name, ()) + values))
            continue
        tokens = _utterance(body)
        if tokens:
            utterances.append(tokens)
    return Corpus(tuple(utterances), tuple(sorted(slots.items())))


_FILES: Memo[tuple[str, int, int], Corpus] = Memo(64)


def _read_file(path: str | os.PathLike[str]) -> Corpus:
    name = os.path.abspath(os.fspath(path))
    try:
        st = os.stat(name)
        key = (name, st.st_size, st.st_mtime_ns)
        hit = _FILES.get(key)
        if hit is not None:
            return hit
        text = Path(name).read_text(encoding="utf-8")
    except OSError as e:
        raise GrammarError(f"cannot read the example utterances: {e.strerror or e}",
                           file=os.fspath(path)) from None
    except UnicodeDecodeError as e:
        raise GrammarError(f"the example utterances are not UTF-8 text: {e.reason}",
                           file=os.fspath(path)) from None
    return _FILES.put(key, corpus_of_text(text, os.fspath(path)))


def read_corpus(paths: str | os.PathLike[str] | Iterable[str | os.PathLike[str]]) -> Corpus:
    """The example utterances of one file or of several together (read once while a
    file's size and modification time stay the same); a file that cannot be read is a
    :class:`~ds_grammar.errors.GrammarError`."""
    if isinstance(paths, (str, os.PathLike)):
        return _read_file(paths)
    out = Corpus()
    for p in paths:
        out = out + _read_file(p)
    return out


def folder_corpus(folder: str | os.PathLike[str]) -> Corpus:
    """The example utterances of a grammar folder (:data:`CORPUS_FILE`); an empty corpus
    when it has none."""
    path = os.path.join(os.fspath(folder), CORPUS_FILE)
    return read_corpus(path) if os.path.isfile(path) else Corpus()
