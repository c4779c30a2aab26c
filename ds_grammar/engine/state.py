"""A parse state, the immutable value the parser (:mod:`ds_grammar.engine.parser`) steps
from word to word, and the results of a parse.

A :class:`ParseState` holds the live hypotheses after the words so far, lazily (a
:class:`~ds_grammar.engine.lazy.Lazy` level); ``state.advance(word)`` asks its parser for
the next state and leaves this one usable. ``state.semantics()`` is the first hypothesis's
maximal semantics (:mod:`ds_grammar.engine.semantics`), or :class:`LoneDaughter` when the
entry that made its tree left a fixed daughter without its sister.

>>> WordResult("john", True, None, False).to_json()
{'word': 'john', 'ok': True, 'semantics': None, 'complete': False}
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.chain import Chain
from ds_grammar.engine.compiled import LexAction
from ds_grammar.engine.display.jupyter import state_html
from ds_grammar.engine.display.svg import tree_svg
from ds_grammar.engine.dylan_search import EdgeIds
from ds_grammar.engine.hypothesis import Hypothesis
from ds_grammar.engine.lazy import Lazy
from ds_grammar.engine.semantics import lone_daughter, maximal_semantics
from ds_grammar.engine.tree import Tree
from ds_grammar.errors import GrammarError
from ttr.types import Type

if TYPE_CHECKING:  # the parser makes the states (and imports this module)
    from ds_grammar.engine.parser import Parser

__all__ = ["LoneDaughter", "ParseResult", "ParseState", "WordResult", "as_words"]


def as_words(words: Iterable[str]) -> Chain[str]:
    return words if isinstance(words, Chain) else Chain(words)


class LoneDaughter(GrammarError):
    """The tree a lexical action left has a fixed daughter without its sister (a grammar
    fault ``dsttr lint`` reports), so it has no semantics: raised when its semantics is
    asked for. DyLan's parser stops with an exception there (its ``getMaximalSemantics``
    finds "only one fixed daughter"); this names the entry (its lexicon line and template)."""

    def __init__(self, la: LexAction | None, address: str) -> None:
        sister = address[:-1] + ("1" if address[-1] == "0" else "0")
        by = "the axiom" if la is None else f"the lexical action {la.name!r} of {la.word!r}"
        super().__init__(
            f"after {by}, node {address} has no sister {sister}, so the tree has no semantics",
            file=(la.where or f"lexical action {la.name!r}") if la is not None else "<tree>",
            hint="make the sister too, or test that it exists first (<\\/1>Ex.x)")
        self.word = None if la is None else la.word
        self.template = None if la is None else la.name
        self.address = address


@attrs.frozen
class WordResult:
    word: str
    ok: bool
    semantics: Type | None
    complete: bool

    def to_json(self) -> dict[str, Any]:
        return {"word": self.word, "ok": self.ok,
                "semantics": None if self.semantics is None else str(self.semantics),
                "complete": self.complete}


@attrs.frozen(eq=False)
class ParseState:
    """An immutable parse state: the live hypotheses after the words so far (lazily)."""

    parser: Parser
    level: Lazy
    words: Chain[str] = attrs.field(default=Chain(), converter=as_words)
    prev_speaker: str | None = None
    last_ok: bool = True
    edge_ids: EdgeIds = attrs.field(factory=EdgeIds, repr=False)
    edges_made: int = 0
    """DyLan's edge count when this state was made (where a new pool starts from it)."""
    repairing: bool = False
    """DyLan's order: repair processing is on (:mod:`~ds_grammar.engine.repair`)."""
    pending: Literal["repair", "restart"] | None = None
    """DyLan's order: the next word is parsed only as a repair or a restart."""
    exhausted: bool = False
    """DyLan's order: a forced repair failed, so the next word's plain parse fails."""

    @property
    def first(self) -> Hypothesis:
        h = self.level.get(0)
        assert h is not None
        return h

    @property
    def tree(self) -> Tree:
        """The first (DyLan's reported) hypothesis's tree."""
        return self.first.tree

    @property
    def hypotheses(self) -> tuple[Hypothesis, ...]:
        """Every live hypothesis (forces the whole search: use for inspection only)."""
        return tuple(self.level)

    @property
    def complete(self) -> bool:
        return self.tree.is_complete(lambda x: isinstance(x, L.Req))

    def check_has_semantics(self) -> None:
        """Raise :class:`LoneDaughter` when the first hypothesis's tree has no maximal
        semantics (a fixed daughter without its sister), naming the entry that made it."""
        lone = lone_daughter(self.tree)
        if lone is not None:
            raise LoneDaughter(self.first.made_by, lone)

    @cached_property
    def _semantics(self) -> Type:
        self.check_has_semantics()
        return maximal_semantics(self.tree)

    def semantics(self) -> Type:
        """The maximal semantics of the first hypothesis (beta-reduced, heads resolved)."""
        return self._semantics

    def advance(self, word: str, speaker: str = "usr", unknown: Literal["error", "fail"] = "error") -> ParseState:
        """The state after ``word``; when the word cannot be parsed, the same hypotheses
        with ``last_ok`` False (DyLan skips a failed word)."""
        return self.parser.step(self, word, speaker, unknown)

    def can_advance(self, word: str, speaker: str = "usr") -> bool:
        return self.advance(word, speaker, unknown="fail").last_ok

    def _repr_svg_(self) -> str:
        """Jupyter: the tree of the first hypothesis (:mod:`ds_grammar.engine.display`)."""
        return tree_svg(self.tree)

    def _repr_html_(self) -> str:
        """Jupyter: the words, the semantics and the tree (:func:`~ds_grammar.engine.display.jupyter.state_html`)."""
        return state_html(self)


@attrs.frozen
class ParseResult:
    tokens: tuple[str, ...]
    words: tuple[WordResult, ...]
    state: ParseState

    @property
    def ok(self) -> bool:
        return all(w.ok for w in self.words)

    @property
    def final(self) -> Type | None:
        return self.state.semantics() if self.ok else None

    @property
    def complete(self) -> bool:
        return self.state.complete

    def to_json(self, text: str | None = None) -> dict[str, Any]:
        fin = self.final
        return {
            "text": " ".join(self.tokens) if text is None else text,
            "tokens": list(self.tokens),
            "words": [w.to_json() for w in self.words],
            "ok": self.ok,
            "final": None if fin is None else str(fin),
            "complete": self.complete,
        }
