"""The tutor's cost of a dialogue (paper, Table 1), counted from the acts the dialogue
context infers for each turn and from the turn's words, never from the words' spelling.

- ``C_inf`` (1) per attribute value the tutor provides (an ``info`` act's slot that the
  learner did not propose);
- ``C_ack`` (0.25) per confirmation (``accept``/``ack``, or, under -CD, restating the
  value the learner proposed) or rejection of a polar question (``reject``: "no", "this
  is not red");
- ``C_crt`` (1) per attribute corrected in a learner's *statement* ("this is red" - "no ,
  it is blue"; the "no" is part of the correction, as in the paper's example). A polar
  question ("is this red ?", or the hedge "a square ?") is answered, not corrected: its
  rejection costs ``C_ack`` and a value the tutor adds ``C_inf``, so a confident wrong
  statement costs the tutor more than an unsure question (paper: "we associate a higher
  cost with correction of statements than that of polar questions");
- 0.5 per word of the learner the tutor parses, 1 per word the tutor produces
  (punctuation is no word).

>>> turn_cost("T", ("accept",), ("yes",), answering=("polar(colour=red)",))
1.25
>>> turn_cost("T", ("reject", "info(colour=blue)"), ("no", ",", "it", "is", "blue"),
...           answering=("info(colour=red)",))
5.0
>>> turn_cost("T", ("reject", "info(colour=blue)"), ("no", ",", "it", "is", "blue"),
...           answering=("polar(colour=red)",))
5.25
>>> turn_cost("L", ("ask(colour)",), ("what", "colour", "is", "this", "?"))
2.0
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import attrs

from tutoring.moves import content_words, parse_act

__all__ = ["DEFAULT_COSTS", "CostTable", "proposal", "turn_cost"]


@attrs.frozen
class CostTable:
    """Paper Table 1."""

    inform: float = 1.0
    """C_inf, per attribute value the tutor provides."""
    ack: float = 0.25
    """C_ack, a confirmation or rejection."""
    correct: float = 1.0
    """C_crt, per attribute corrected."""
    parse_word: float = 0.5
    """Per learner word the tutor parses."""
    produce_word: float = 1.0
    """Per word the tutor produces."""


DEFAULT_COSTS = CostTable()


def proposal(acts: Sequence[str]) -> tuple[str, dict[str, str]]:
    """What a learner turn proposes: ``("statement", values)`` for its ``info`` acts,
    ``("polar", values)`` for its ``polar`` acts, ``("", {})`` for anything else."""
    kind, values = "", {}
    for act in acts:
        name, slots = parse_act(act)
        if name in ("info", "polar"):
            kind = "statement" if name == "info" else "polar"
            values.update({k: v for k, v in slots.items() if v is not None})
    return kind, values


def turn_cost(speaker: str, acts: Sequence[str], words: Sequence[str], *,
              answering: Sequence[str] = (), costs: CostTable = DEFAULT_COSTS) -> float:
    """The tutor's cost of one turn: ``speaker`` ``"T"`` (the tutor) or ``"L"``; ``acts``
    as the context inferred them; ``answering``: the acts of the learner turn the tutor
    responds to (its proposal decides confirmation, rejection and correction)."""
    return _turn_cost(speaker, tuple(acts), tuple(words), tuple(answering), costs)


@functools.lru_cache(maxsize=65536)
def _turn_cost(speaker: str, acts: tuple[str, ...], words: tuple[str, ...],
               answering: tuple[str, ...], costs: CostTable) -> float:
    n = content_words(words)
    if speaker != "T":
        return costs.parse_word * n
    kind, proposed = proposal(answering)
    read = [parse_act(a) for a in acts]
    names = {name for name, _ in read}
    given: dict[str, str] = {}
    for name, slots in read:
        if name == "info":
            given.update({k: v for k, v in slots.items() if v is not None})
    corrected = [a for a, v in given.items() if a in proposed and proposed[a] != v]
    restated = [a for a, v in given.items() if a in proposed and proposed[a] == v]
    new = [a for a in given if a not in proposed]
    cost = costs.produce_word * n
    confirms = bool(names & {"accept", "ack"})
    if kind == "statement" and corrected:
        cost += costs.correct * len(corrected)
    else:
        if "reject" in names:
            cost += costs.ack
        cost += costs.inform * len(corrected)
    if confirms or (restated and not corrected and "reject" not in names):
        cost += costs.ack
    cost += costs.inform * len(new)
    return cost
