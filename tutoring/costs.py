"""The tutor's cost of a dialogue (paper, Table 1), counted from the acts the dialogue
context infers for each turn and from the turn's words, never from the words' spelling.

- ``C_inf`` (1) per attribute value the tutor provides that the learner did not propose
  rightly (an ``info`` act's slot: a value the learner asked for, or the true value of one
  it proposed wrongly);
- ``C_ack`` (0.25) per confirmation (``accept``/``ack``, or, under -CD, restating the
  value the learner proposed) and per rejection of a polar question or a hedge
  (``reject`` answering "is this red ?" or "red ?");
- ``C_crt`` (1) per attribute corrected in a learner's *statement*: the ``reject`` of
  "this is red" is a correction, not a simple rejection.

So a correction is its "no" plus the true value: "is this red ?" - "no , it is blue" costs
``C_ack + C_inf`` (1.25) and "this is red" - "no , it is blue" ``C_crt + C_inf`` (2), each
plus the words. This is the reading of Table 1 under which the paper's "we associate a
higher cost with correction of statements than that of polar questions" holds with its
values: were a statement's correction ``C_crt`` alone (1) it would cost less than the
polar question's rejection and value (1.25). The difference, ``C_crt - C_ack``, is the
penalty for confidently stating something false.

- 0.5 per word of the learner the tutor parses (``C_parsing``), 1 per word the tutor
  produces (``C_production``); punctuation is no word.

>>> from ds_grammar.dialogue.speech_acts import SpeechAct
>>> def acts(*texts): return tuple(SpeechAct.from_text(t) for t in texts)
>>> turn_cost("T", acts("accept"), ("yes",), answering=acts("polar(colour=red)"))
1.25
>>> turn_cost("T", acts("reject", "info(colour=blue)"), ("no", ",", "it", "is", "blue"),
...           answering=acts("polar(colour=red)"))
5.25
>>> turn_cost("T", acts("reject", "info(colour=blue)"), ("no", ",", "it", "is", "blue"),
...           answering=acts("info(colour=red)"))
6.0
>>> turn_cost("L", acts("ask(colour)"), ("what", "colour", "is", "this", "?"))
2.0
>>> turn_cost("L", acts("next"), ("next",))
0.5
"""

from __future__ import annotations

from collections.abc import Sequence

import attrs

from ds_grammar.dialogue.speech_acts import SpeechAct
from ttr.memo import memoised
from tutoring.moves import content_words, read_act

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


def proposal(acts: Sequence[SpeechAct]) -> tuple[str, dict[str, str]]:
    """What a learner turn proposes: ``("statement", values)`` for its ``info`` acts,
    ``("polar", values)`` for its ``polar`` acts, ``("", {})`` for anything else."""
    kind, values = "", {}
    for act in acts:
        name, slots = read_act(act)
        if name in ("info", "polar"):
            kind = "statement" if name == "info" else "polar"
            values.update({k: v for k, v in slots.items() if v is not None})
    return kind, values


def turn_cost(speaker: str, acts: Sequence[SpeechAct], words: Sequence[str], *,
              answering: Sequence[SpeechAct] = (), costs: CostTable = DEFAULT_COSTS) -> float:
    """The tutor's cost of one turn: ``speaker`` ``"T"`` (the tutor) or ``"L"``; ``acts``
    as the context inferred them; ``answering``: the acts of the learner turn the tutor
    responds to (its proposal decides confirmation, rejection and correction)."""
    return _turn_cost(speaker, tuple(acts), tuple(words), tuple(answering), costs)


@memoised(65536)
def _turn_cost(speaker: str, acts: tuple[SpeechAct, ...], words: tuple[str, ...],
               answering: tuple[SpeechAct, ...], costs: CostTable) -> float:
    n = content_words(words)
    if speaker != "T":
        return costs.parse_word * n
    kind, proposed = proposal(answering)
    read = [read_act(a) for a in acts]
    names = {name for name, _ in read}
    given: dict[str, str] = {}
    for name, slots in read:
        if name == "info":
            given.update({k: v for k, v in slots.items() if v is not None})
    corrected = [a for a, v in given.items() if a in proposed and proposed[a] != v]
    restated = [a for a, v in given.items() if a in proposed and proposed[a] == v]
    new = [a for a in given if a not in proposed]
    cost = costs.produce_word * n
    rejects = "reject" in names
    if rejects and kind == "statement":
        cost += costs.correct * max(1, len(corrected))
    elif rejects:
        cost += costs.ack
    if names & {"accept", "ack"} or (restated and not corrected and not rejects):
        cost += costs.ack
    return cost + costs.inform * (len(corrected) + len(new))
