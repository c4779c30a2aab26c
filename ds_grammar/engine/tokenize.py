"""Tokenisation as Java DyLan does it (Stanford PTB tokenizer, as the golden files record).

Lower case; ``. ? ! , ; :`` split off; clitics ``'s 'm 're 've 'll 'd`` and ``n't`` split
(``don't`` -> ``do n't``); British spellings americanised (``colour`` -> ``color``).

>>> tokenize("This is a red square.")
['this', 'is', 'a', 'red', 'square', '.']
>>> tokenize("What colour's that? I don't know")
['what', 'color', "'s", 'that', '?', 'i', 'do', "n't", 'know']
>>> tokenize("no.")
['no', '.']
"""

from __future__ import annotations

import re

__all__ = ["AMERICAN", "tokenize"]

AMERICAN = {
    "colour": "color",
    "colours": "colors",
    "coloured": "colored",
    "grey": "gray",
    "favourite": "favorite",
    "centre": "center",
}

_PUNCT = re.compile(r"([.?!,;:])")
_CLITIC = re.compile(r"^(.+?)('s|'m|'re|'ve|'ll|'d)$")
_NT = re.compile(r"^(.+?)(n't)$")


def tokenize(text: str) -> list[str]:
    """Split an utterance into the tokens DyLan would be fed."""
    out: list[str] = []
    for chunk in _PUNCT.sub(r" \1 ", text.lower().replace("’", "'")).split():
        m = _NT.match(chunk)
        if m:
            out.extend([AMERICAN.get(m.group(1), m.group(1)), m.group(2)])
            continue
        m = _CLITIC.match(chunk)
        if m:
            out.extend([AMERICAN.get(m.group(1), m.group(1)), m.group(2)])
            continue
        out.append(AMERICAN.get(chunk, chunk))
    return out
