"""What generation returns: a :class:`Generation` (the words and the semantics they
reach) or :class:`NoSentence`; and :func:`equivalent`, the test a generation must pass."""

from __future__ import annotations

from typing import Any

import attrs

from ds_grammar.engine.parser import ParseState
from ds_grammar.errors import GrammarError
from ttr.alpha import alpha_equivalent
from ttr.subtype import is_subtype
from ttr.types import Type

__all__ = ["Generation", "NoSentence", "equivalent"]


class NoSentence(GrammarError):
    """No word sequence of the grammar reaches the goal within the bounds."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.reason = message

    def __str__(self) -> str:
        return self.reason


@attrs.frozen
class Generation:
    """A generated utterance: its words, and the semantics they reach in context."""

    goal: Type
    words: tuple[str, ...]
    semantics: Type
    state: ParseState = attrs.field(eq=False, repr=False)
    steps: int = 0

    @property
    def text(self) -> str:
        return " ".join(self.words)

    def to_json(self) -> dict[str, Any]:
        return {"goal": str(self.goal), "ok": True, "words": list(self.words),
                "text": self.text, "semantics": str(self.semantics)}


def equivalent(a: Type, b: Type) -> bool:
    """Subtype both ways up to relabelling (alpha-equivalence first: it is cheaper)."""
    if alpha_equivalent(a, b):
        return True
    return is_subtype(a, b, relabel=True) and is_subtype(b, a, relabel=True)
