"""A grammar compiled for the engine: lexical actions by word and computational actions in
the order the parser tries them.

:mod:`ds_grammar.grammar.compile` builds an :class:`EngineGrammar` from a grammar folder;
the parser (:mod:`ds_grammar.engine.parser`) runs it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Literal

import attrs

from ds_grammar.engine.actions import IfThenElse
from ds_grammar.engine.computational import CompAction, dylan_order, first_order

__all__ = ["EngineGrammar", "LexAction", "Order", "in_order"]

Order = Literal["dylan", "oldest-first"]
"""The parser's search orders (see :class:`~ds_grammar.engine.parser.Parser`)."""


@attrs.frozen
class LexAction:
    """One lexical entry of a word: its template's name, its action, and whether the
    computational actions run before it (``left_adjust``; DyLan's ``*`` templates don't)."""

    word: str
    name: str
    action: IfThenElse
    left_adjust: bool = True
    java_hash_of: Callable[[], int] | None = attrs.field(default=None, eq=False, repr=False)
    """Computes Java DyLan's ``hashCode`` of the entry (on demand: only DyLan's order asks)."""
    where: str | None = attrs.field(default=None, eq=False, repr=False)
    """Where the entry is written (its lexicon line and template, ``file:line``), for error
    messages; None when unknown."""

    @property
    def java_hash(self) -> int | None:
        """Java DyLan's ``hashCode`` of the entry, which decides where DyLan tries it among
        the word's entries (:mod:`ds_grammar.engine.java_order`); None when unknown."""
        return None if self.java_hash_of is None else self.java_hash_of()


@attrs.frozen(eq=False)
class EngineGrammar:
    """A grammar compiled for the engine: lexical actions by word, computational actions
    split into optional and non-optional, each in DyLan's order."""

    lexicon: Mapping[str, tuple[LexAction, ...]]
    optional: tuple[CompAction, ...]
    nonoptional: tuple[CompAction, ...]
    name: str = ""
    skipped: tuple[str, ...] = ()
    speech_act_rules: tuple[Any, ...] = ()
    """The folder's speech-act inference rules (grammar-file syntax), run by
    :mod:`ds_grammar.dialogue.speech_acts`; the engine only carries them."""

    @property
    def words(self) -> frozenset[str]:
        return frozenset(self.lexicon)


def in_order(g: EngineGrammar, order: Order = "dylan") -> EngineGrammar:
    """The grammar with its computational actions in the order ``order`` tries them."""
    by_name = {c.name: c for c in g.optional + g.nonoptional}
    names = first_order(list(by_name)) if order == "oldest-first" else dylan_order(list(by_name))
    return attrs.evolve(
        g,
        optional=tuple(by_name[n] for n in names if by_name[n].optional),
        nonoptional=tuple(by_name[n] for n in names if not by_name[n].optional),
    )
