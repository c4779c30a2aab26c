"""The attribute categories of a grammar folder's lexicon and how each is worded, read
off the lexicon's lines alone (``word template args...``): no template or class name of
a particular grammar is written here.

- a **value word** of class ``C`` has a line whose arguments are ``(word, ..., C)``
  (``red concept red color``, ``square noun square shape``);
- the **attribute class** is the class whose members are themselves classes of value
  words (``color noun color attr``: ``attr``); its members' templates are the
  **noun templates** (the attribute nouns are nouns: "what colour", "the shape");
- a **category** is a class of value words that is a word of the lexicon, other than the
  attribute class, in the order its first value word appears;
- a category is **noun-like** when its first value word (its exemplar) has a noun
  template ("a square": worded as the shape is, ``pred==square(x) : cn|shape(pred)``),
  else **adjective-like** ("red", "a red square": worded as the colour is).

Law (``test_a_category_is_worded_as_its_template``): a category whose words copy another
category's lines (the way an agent adds a category in dialogue) is worded as that one,
whatever the names.

>>> lines = [("red", "concept", ("red", "color")), ("red", "attr_adj", ("red", "color")),
...          ("square", "noun", ("square", "shape")), ("color", "noun", ("color", "attr")),
...          ("shape", "noun", ("shape", "attr")), ("wooden", "concept", ("wooden", "material")),
...          ("material", "noun", ("material", "attr"))]
>>> wording(lines)
{'color': 'adjective', 'shape': 'noun', 'material': 'adjective'}
>>> folder_wording(DEFAULT_GRAMMAR)
{'color': 'adjective', 'shape': 'noun'}
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Literal

from ds_grammar import DEFAULT_GRAMMAR

__all__ = ["DEFAULT_GRAMMAR", "Entry", "Kind", "folder_wording", "lexicon_entries", "wording"]

Kind = Literal["adjective", "noun"]
Entry = tuple[str, str, tuple[str, ...]]
"""A lexicon line: word, template, arguments."""


def _classes(entries: Iterable[Entry]) -> dict[str, list[str]]:
    """class -> its value words, in lexicon order."""
    out: dict[str, list[str]] = {}
    for word, _, args in entries:
        if len(args) >= 2 and args[0] == word:
            members = out.setdefault(args[-1], [])
            if word not in members:
                members.append(word)
    return out


def wording(entries: Iterable[Entry]) -> dict[str, Kind]:
    """Each category of the lexicon ``entries`` and how its values are worded (see the
    module docstring), in the categories' order."""
    entries = list(entries)
    words = {w for w, _, _ in entries}
    classes = _classes(entries)
    attr = next((c for c, ms in classes.items() if any(m in classes and m in words for m in ms)),
                None)
    nouns = {t for w, t, args in entries
             if attr is not None and w in classes.get(attr, ()) and args and args[-1] == attr}
    out: dict[str, Kind] = {}
    for c, members in classes.items():
        if c not in words or c == attr or not members:
            continue
        exemplar = members[0]
        templates = {t for w, t, args in entries if w == exemplar and args and args[-1] == c}
        out[c] = "noun" if templates & nouns else "adjective"
    return out


def lexicon_entries(text: str) -> tuple[Entry, ...]:
    """The sense lines of a ``lexicon.txt`` text (``//`` comments and blank lines left
    out)."""
    out: list[Entry] = []
    for raw in text.splitlines():
        parts = raw.split("//", 1)[0].split()
        if len(parts) >= 2:
            out.append((parts[0], parts[1], tuple(parts[2:])))
    return tuple(out)


@functools.lru_cache(maxsize=64)
def _folder_wording(folder: str, size: int, mtime: int) -> tuple[tuple[str, Kind], ...]:
    text = (Path(folder) / "lexicon.txt").read_text(encoding="utf-8")
    return tuple(wording(lexicon_entries(text)).items())


def folder_wording(folder: str | os.PathLike[str]) -> Mapping[str, Kind]:
    """:func:`wording` of a grammar folder's ``lexicon.txt`` (read again when it
    changes)."""
    path = Path(folder) / "lexicon.txt"
    st = path.stat()
    return dict(_folder_wording(os.path.abspath(os.fspath(folder)), st.st_size, st.st_mtime_ns))
