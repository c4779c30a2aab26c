"""What an agent can read off its grammar folder's lexicon: its attribute categories, the
lines an author writes for a word of a category, and the lines it adds for a new word.

The lexicon (``lexicon.txt``) is data: one line per word sense, ``word template args...``
(``//`` comments). Nothing here names a template or a class of our English grammar; all is
derived from the lines themselves:

- a **value word** of class ``C`` has lines whose arguments are ``(word, C)``
  (``red concept red color``, ``circle noun circle shape``);
- a **category** is a class of value words that is itself a word of the lexicon
  (``color``, ``shape``; not ``cn``, whose name is no word);
- the **attribute class** is the class of the category words' own lines
  (``color noun color attr``: ``attr``);
- a category's **template** is the lines of its first value word (its exemplar), the
  word replaced: the line an author would have written for a new word of that category;
- a **new category** takes the lines of the first category's own word (the attribute
  noun, ``color noun color attr``) with its name replaced, and its values the first
  category's template with the class replaced.

>>> v = Vocabulary.from_text(
...     "red\\tconcept\\tred\\tcolor\\nred\\tattr_adj\\tred\\tcolor\\n"
...     "circle\\tnoun\\tcircle\\tshape\\ncolor\\tnoun\\tcolor\\tattr\\n"
...     "shape\\tnoun\\tshape\\tattr\\ncolour\\tnoun\\tcolor\\tattr\\n")
>>> v.categories, v.attribute_class, v.category_of("red")
(('color', 'shape'), 'attr', 'color')
>>> v.value_lines("pink", "color")
('pink\\tconcept\\tpink\\tcolor', 'pink\\tattr_adj\\tpink\\tcolor')
>>> v.category_lines("material")
('material\\tnoun\\tmaterial\\tattr',)
>>> v.extend(v.value_lines("pink", "color")).category_of("pink")
'color'
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path

import attrs

from tutoring.errors import TutoringError

__all__ = ["LexiconLine", "Vocabulary", "VocabularyError", "read_lines"]

_TOKEN = re.compile(r"(\S+)(\s*)")
_WORD = re.compile(r"^[a-z][a-z\-]{0,31}$")


class VocabularyError(TutoringError, ValueError):
    """A lexicon the agent cannot read categories from, or a word it cannot add."""


@attrs.frozen
class LexiconLine:
    """One lexicon line: ``word template args...`` and its text as written."""

    word: str
    template: str
    args: tuple[str, ...]
    text: str

    def substituted(self, mapping: dict[str, str]) -> str:
        """The line's text with the tokens in ``mapping`` replaced, its columns kept
        aligned as written.

        >>> read_lines("red   concept   red   color")[0].substituted({"red": "pink"})
        'pink  concept   pink  color'
        """
        out: list[str] = []
        for token, sep in _TOKEN.findall(self.text):
            new = mapping.get(token, token)
            if new != token and sep and sep[0] == " ":
                spaces = len(sep) - len(sep.lstrip(" "))
                sep = " " * max(1, spaces + len(token) - len(new)) + sep.lstrip(" ")
            out.append(new + sep)
        return "".join(out).rstrip()


def read_lines(text: str) -> tuple[LexiconLine, ...]:
    """The sense lines of a lexicon text (comments and blank lines left out)."""
    out: list[LexiconLine] = []
    for raw in text.splitlines():
        line = raw.split("//", 1)[0].rstrip()
        parts = line.split()
        if len(parts) < 2:
            continue
        out.append(LexiconLine(parts[0], parts[1], tuple(parts[2:]), line))
    return tuple(out)


def check_word(word: str) -> str:
    """``word`` if it can be a lexicon word the agent adds (lower-case letters)."""
    if not _WORD.match(word):
        raise VocabularyError(f"{word!r} cannot be added to the lexicon (lower-case letters only)")
    return word


@attrs.frozen
class Vocabulary:
    """The lexicon's lines (the grammar folder's, then the agent's extension)."""

    lines: tuple[LexiconLine, ...]

    @classmethod
    def from_text(cls, text: str) -> Vocabulary:
        return cls(read_lines(text))

    @classmethod
    def from_folder(cls, folder: str | Path, extension: Sequence[str] = ()) -> Vocabulary:
        """The vocabulary of a grammar folder's ``lexicon.txt`` plus ``extension`` lines."""
        path = Path(folder) / "lexicon.txt"
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise VocabularyError(f"{path}: cannot read the lexicon ({exc})") from None
        return cls(read_lines(text)).extend(extension)

    def extend(self, lines: Iterable[str]) -> Vocabulary:
        return Vocabulary(self.lines + read_lines("\n".join(lines)))

    # ------------------------------------------------------------ reading
    @property
    def words(self) -> frozenset[str]:
        return frozenset(line.word for line in self.lines)

    def _value_classes(self) -> dict[str, list[str]]:
        """class -> its value words, in lexicon order."""
        out: dict[str, list[str]] = {}
        for line in self.lines:
            if len(line.args) >= 2 and line.args[0] == line.word:
                members = out.setdefault(line.args[-1], [])
                if line.word not in members:
                    members.append(line.word)
        return out

    @property
    def categories(self) -> tuple[str, ...]:
        """The attribute categories, in the order their first value word appears."""
        words = self.words
        attr = self.attribute_class
        return tuple(c for c, members in self._value_classes().items()
                     if c in words and c != attr and members)

    @property
    def attribute_class(self) -> str | None:
        """The class of the category words (``attr``): the class whose members are
        themselves classes of value words."""
        classes = self._value_classes()
        for c, members in classes.items():
            if any(m in classes and m in self.words for m in members):
                return c
        return None

    def category_of(self, word: str) -> str | None:
        """The category ``word`` is a value of, if any."""
        for c in self.categories:
            if word in self._value_classes().get(c, ()):
                return c
        return None

    def exemplar(self, category: str) -> str:
        """The first value word of ``category``."""
        members = self._value_classes().get(category)
        if not members:
            raise VocabularyError(f"the lexicon has no word of the category {category!r}")
        return members[0]

    def _lines_of(self, word: str) -> list[LexiconLine]:
        return [line for line in self.lines if line.word == word]

    # ------------------------------------------------------------ writing
    def value_lines(self, word: str, category: str) -> tuple[str, ...]:
        """The lines an author would write for ``word`` as a value of ``category``: the
        category's exemplar's value lines with the exemplar replaced; a new category
        (not in :attr:`categories`) takes the first category's template, its class
        replaced."""
        check_word(word)
        if category in self.categories:
            base, mapping = category, {}
        else:
            if not self.categories:
                raise VocabularyError("the lexicon has no attribute category to follow")
            base, mapping = self.categories[0], {self.categories[0]: check_word(category)}
        ex = self.exemplar(base)
        mapping[ex] = word
        return tuple(line.substituted(mapping) for line in self._lines_of(ex)
                     if len(line.args) >= 2 and line.args[0] == ex and line.args[-1] == base)

    def category_lines(self, category: str) -> tuple[str, ...]:
        """The lines for a new category's own word (the attribute noun): the first
        category word's lines of the attribute class, its name replaced."""
        check_word(category)
        attr = self.attribute_class
        if attr is None or not self.categories:
            raise VocabularyError("the lexicon has no attribute class to add a category to")
        first = self.categories[0]
        return tuple(line.substituted({first: category}) for line in self._lines_of(first)
                     if line.args and line.args[0] == first and line.args[-1] == attr)

    def provisional_lines(self, word: str) -> tuple[str, ...]:
        """Every reading a word the agent has never heard might have: a value of each
        category, or a new category's word."""
        out: list[str] = []
        for c in self.categories:
            out += self.value_lines(word, c)
        return tuple(out) + self.category_lines(word)

    def lines_for(self, word: str, category: str) -> tuple[str, ...]:
        """The extension that makes ``word`` a value of ``category`` (with the category's
        own lines first when it is new)."""
        new = () if category in self.categories or category in self.words else \
            self.category_lines(category)
        return new + self.value_lines(word, category)
