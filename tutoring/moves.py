"""Dialogue moves: what a tutoring agent means to do (:class:`Ask`, :class:`Check`,
:class:`Tell`, :class:`DontKnow`, :class:`Accept`, :class:`Reject`, :class:`Correct`,
:class:`Next`), the dialogue history of (speaker, move) pairs, and the exchange a move
belongs to.

>>> h = (("T", Ask(("color",))), ("L", DontKnow(("color",))), ("T", Tell((("color", "red"),))))
>>> len(exchange(h)), len(exchange(h[:2])), len(exchange(h[:1]))
(3, 2, 1)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Literal

import attrs

from ds_grammar.dialogue.speech_acts import SpeechAct
from ds_grammar.errors import GrammarError
from tutoring.errors import TutoringError

__all__ = [
    "ATTRIBUTES",
    "PUNCTUATION",
    "Accept",
    "Ask",
    "Check",
    "Correct",
    "DontKnow",
    "History",
    "LanguageError",
    "Move",
    "Next",
    "Reject",
    "Speaker",
    "Tell",
    "Values",
    "act_names",
    "content_words",
    "exchange",
    "read_act",
    "values_of",
]

ATTRIBUTES: tuple[str, ...] = ("color", "shape")
"""The attributes the study discusses, in the grammar's class names (the acts say
``colour``). Moves, goals and the learner take any category of the lexicon; these are
the defaults."""
SLOT = {"color": "colour", "shape": "shape"}
"""The act slots spelt otherwise than their category (any other slot is its category)."""
ATTRIBUTE_OF_SLOT = {v: k for k, v in SLOT.items()}
PUNCTUATION = frozenset({".", "?", ",", "!"})

Values = tuple[tuple[str, str], ...]


class LanguageError(TutoringError, GrammarError):
    """A move the grammar could not realise in its context (with the goals tried)."""


# ------------------------------------------------------------------ moves


@attrs.frozen
class Ask:
    """A wh-question about ``attributes`` ("what colour is this ?"; both: "what is this ?")."""

    attributes: tuple[str, ...]


@attrs.frozen
class Check:
    """A polar question proposing ``values`` ("is this red ?"; answering a question, the
    hedge "a square ?")."""

    values: Values


@attrs.frozen
class Tell:
    """States ``values`` ("this is a red square"; answering a question, "red")."""

    values: Values


@attrs.frozen
class DontKnow:
    """"I don't know" (answering a question about ``attributes``)."""

    attributes: tuple[str, ...]


@attrs.frozen
class Accept:
    """Confirms the other's last proposal ("yes"; -CD: the proposal restated)."""


@attrs.frozen
class Reject:
    """Rejects the other's last polar question ("no"; -CD: "this is not red")."""


@attrs.frozen
class Correct:
    """Rejects the other's last proposal and states the true ``values`` ("no , it is
    blue")."""

    values: Values


@attrs.frozen
class Next:
    """Asks for the next object ("next")."""


Move = Ask | Check | Tell | DontKnow | Accept | Reject | Correct | Next
Speaker = Literal["T", "L"]
History = tuple[tuple[str, Move], ...]


def values_of(mapping: Mapping[str, str], attributes: Sequence[str] = ATTRIBUTES) -> Values:
    """``{"color": "red", ...}`` restricted to ``attributes`` (any categories), those of
    :data:`ATTRIBUTES` first in its order, then the others in the order of
    ``attributes``.

    >>> values_of({"material": "wooden", "shape": "ball", "color": "red"}, ["material", "shape"])
    (('shape', 'ball'), ('material', 'wooden'))
    """
    order = [*(a for a in ATTRIBUTES if a in attributes),
             *(a for a in attributes if a not in ATTRIBUTES)]
    return tuple((a, mapping[a]) for a in dict.fromkeys(order) if a in mapping)


# ------------------------------------------------------------------ acts


def read_act(act: SpeechAct) -> tuple[str, dict[str, str | None]]:
    """An act as the context infers it: its name and its slots by attribute (names as
    :data:`ATTRIBUTES`; a slot the act names without a value, ``ask(colour)``, is None).

    >>> read_act(SpeechAct("info", (("colour", "red"), ("shape", "square"))))
    ('info', {'color': 'red', 'shape': 'square'})
    >>> read_act(SpeechAct("ask", ((None, "colour"),))), read_act(SpeechAct("accept"))
    (('ask', {'color': None}), ('accept', {}))
    """
    slots: dict[str, str | None] = {}
    for k, v in act.slots:
        if k is None:
            slots[ATTRIBUTE_OF_SLOT.get(v, v)] = None
        else:
            slots[ATTRIBUTE_OF_SLOT.get(k, k)] = v
    return act.name, slots


def act_names(acts: Sequence[SpeechAct]) -> set[str]:
    """The names of ``acts`` (``{"reject", "info"}``)."""
    return {a.name for a in acts}


def content_words(words: Sequence[str]) -> int:
    """The words of a turn, punctuation not counted."""
    return sum(1 for w in words if w not in PUNCTUATION)


_RESPONSES = (Tell, Check, DontKnow, Accept, Reject, Correct)


def exchange(history: History) -> History:
    """The moves of ``history`` the last one belongs to: the question it answers (and the
    "i don't know" in between), or the proposal it responds to, else itself. The words a
    move gets there are tried first in any longer dialogue (and kept when they still
    realise its goals there), so that the generator runs once per exchange, not once per
    dialogue history.

    >>> h = (("T", Ask(("color",))), ("L", DontKnow(("color",))), ("T", Tell((("color", "red"),))))
    >>> len(exchange(h)), len(exchange(h[:2])), len(exchange(h[:1]))
    (3, 2, 1)
    """
    s, m = history[-1]
    if len(history) >= 2:
        s2, m2 = history[-2]
        if s2 != s and isinstance(m, (Tell, Check, DontKnow)) and isinstance(m2, Ask):
            return history[-2:]
        if s2 != s and isinstance(m, (Accept, Reject, Correct)) and isinstance(m2, (Check, Tell)):
            if len(history) >= 3 and history[-3][0] == s and isinstance(history[-3][1], Ask):
                return history[-3:]
            return history[-2:]
        if len(history) >= 3 and s2 != s and isinstance(m, Tell) and isinstance(m2, DontKnow) \
                and history[-3][0] == s and isinstance(history[-3][1], Ask):
            return history[-3:]
    return history[-1:]
