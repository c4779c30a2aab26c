"""One tutoring dialogue about one object between the learner and the simulated tutor,
through DS-TTR, and what the learner learns from it.

Every turn is a move (:mod:`tutoring.moves`) realised by the grammar's generator from
its goal record type in the one shared dialogue context (-CD: full sentences, the context's
``cd=False``). Under **learner initiative** the learner asks, checks or states
(:meth:`Learner.initiate`) and the tutor answers; the dialogue ends when colour and shape
are both agreed or when the learner asks for the next object ("next", which the tutor
parses). Under **tutor initiative** the tutor asks about each attribute not agreed yet and
responds to the learner's answer. Under -CD the tutor's correction is said in full
sentences, the rejection and then the true value ("this is not red" "this is blue", one
turn): a -CD learner cannot resolve a bare "no" against what it said, so the sentence
states what is rejected, as a +CD "no" does in context.

At the end the learner trains on what the dialogue established
(:func:`dialogue_evidence`: :func:`grounding.learning.evidence` over the established
clauses, so a correction "no , a blue square" of "this is a red square" leaves ``red`` a
negative), and the tutor's cost is summed turn by turn from the acts
(:func:`tutoring.costs.turn_cost`).

Deterministic: the only variation is the tutor's question order under an explicit ``rng``.

>>> import numpy as np
>>> from tutoring.conditions import Condition
>>> learner = Learner(Condition.parse("T+UC+CD"))
>>> r = tutoring_dialogue(learner, Tutor(), np.array([1.0, 0, 1, 0]), {"color": "red", "shape": "square"})
>>> [(t.speaker, [a.name for a in t.acts]) for t in r.turns][:3]
[('T', ['ask']), ('L', ['dontknow']), ('T', ['info'])]
>>> r.updates
2
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any

import attrs
import numpy as np

from ds_grammar.dialogue.speech_acts import SpeechAct
from grounding.learning import Evidence, evidence
from tutoring.costs import DEFAULT_COSTS, CostTable, turn_cost
from tutoring.grounded import FOCUS
from tutoring.learner import Learner
from tutoring.moves import (
    ATTRIBUTES,
    Accept,
    Ask,
    Check,
    Correct,
    DontKnow,
    History,
    LanguageError,
    Move,
    Next,
    Reject,
    Tell,
)
from tutoring.realiser import Language, Node, default_language
from tutoring.tutor import Tutor

__all__ = ["DialogueRecord", "Steps", "TurnRecord", "dialogue_evidence", "learner_turn",
           "next_best", "settle", "tutoring_dialogue"]

MAX_MOVES = 24
"""A bound on the moves of one dialogue (never reached by the policies here)."""


@attrs.frozen
class TurnRecord:
    speaker: str
    """``"T"`` or ``"L"``."""
    text: str
    acts: tuple[SpeechAct, ...]
    """As the dialogue context infers them."""
    cost: float
    """The tutor cost this turn incurred."""


@attrs.frozen
class DialogueRecord:
    turns: tuple[TurnRecord, ...]
    cost: float
    """Total tutor cost of the dialogue."""
    agreed: str
    """The jointly established record type (DyLan notation)."""
    updates: int
    """Classifier updates made from it."""
    fallbacks: tuple[str, ...] = ()
    """Turns the grammar could not realise from the preferred goal (the next-best goal
    the grammar could realise was used; see :attr:`tutoring.realiser.Node.fallback`)."""

    @property
    def text(self) -> str:
        return "\n".join(f"{t.speaker}: {t.text}" for t in self.turns)


_ALIASES = {"colour": "color"}


def _truth(truth: Mapping[str, str]) -> dict[str, str]:
    out = {_ALIASES.get(k, k): v for k, v in truth.items()}
    missing = [a for a in ATTRIBUTES if a not in out]
    if missing:
        raise LanguageError(f"the truth lacks {missing}: {dict(truth)}")
    return out


class _Dialogue:
    def __init__(self, language: Language, cd: bool, costs: CostTable) -> None:
        self.language = language
        self.cd = cd
        self.costs = costs
        self.history: History = ()
        self.node: Node | None = None
        self.turns: list[TurnRecord] = []
        self.learner_acts: tuple[SpeechAct, ...] = ()
        self.fallbacks: list[str] = []

    def say(self, speaker: str, move: Move) -> Move:
        """Realise ``move`` as one turn (or, for a learner move the grammar cannot
        realise, the next-best one, :func:`next_best`); returns the move made."""
        parts: list[Move] = [move]
        if speaker == "T" and isinstance(move, Correct) and not self.cd:
            parts = [Reject(), Tell(move.values)]
        nodes: list[Node] = []
        history = self.history
        try:
            for part in parts:
                nodes.append(self.language.say(history, speaker, part, cd=self.cd))
                history = nodes[-1].history
        except LanguageError as exc:
            alternative = next_best(move) if speaker == "L" else None
            if alternative is None:
                raise
            self.fallbacks.append(f"{speaker}: {move!r} not realised, {alternative!r} instead: "
                                  f"{str(exc)[:300]}")
            return self.say(speaker, alternative)
        acts = tuple(a for n in nodes for a in n.acts)
        words = tuple(w for n in nodes for w in n.words)
        cost = turn_cost(speaker, acts, words,
                         answering=self.learner_acts if speaker == "T" else (), costs=self.costs)
        if speaker == "L":
            self.learner_acts = acts
        self.turns.append(TurnRecord(speaker, " ".join(n.text for n in nodes), acts, cost))
        for n in nodes:
            if n.fallback:
                self.fallbacks.append(f"{speaker}: {n.text} [{type(move).__name__}]: {n.fallback}")
        self.history = history
        self.node = nodes[-1]
        return move


_EVIDENCE: dict[tuple[str, bool, History], Evidence] = {}
_EVIDENCE_MAX = 200_000


def dialogue_evidence(language: Language, node: Node) -> Evidence:
    """What the dialogue that led to ``node`` established about the object in focus
    (:func:`grounding.learning.evidence` over :attr:`Node.established`, ``this`` bound to
    :data:`tutoring.grounded.FOCUS`), memoised in this process by grammar and history."""
    key = (str(language.grammar), node.cd, node.history)
    got = _EVIDENCE.get(key)
    if got is None:
        if len(_EVIDENCE) >= _EVIDENCE_MAX:
            _EVIDENCE.clear()
        got = _EVIDENCE[key] = evidence(node.established, focus=FOCUS)
    return got


def next_best(move: Move) -> Move | None:
    """The learner's next-best move when the grammar cannot realise ``move``: a question
    instead of a check or a statement ("what colour is this ?" for "is this red ?")."""
    match move:
        case Check(values=values) | Tell(values=values):
            return Ask(tuple(a for a, _ in values))
        case _:
            return None


def settle(agreed: dict[str, str], excluded: dict[str, set[str]], asked: Move | None,
           reply: Move | None) -> None:
    """What a learner move ``asked`` (``None``: none yet) and the tutor's ``reply``
    establish about the object, kept in ``agreed`` (attribute -> value) and ``excluded``
    (attribute -> values rejected): a value told is agreed (answering or unasked), a
    proposal accepted is agreed, a proposal rejected or corrected is excluded and the
    correction agreed.

    >>> agreed, excluded = {}, {}
    >>> settle(agreed, excluded, Check((("color", "red"),)), Correct((("color", "blue"),)))
    >>> agreed, excluded
    ({'color': 'blue'}, {'color': {'red'}})
    """
    match asked, reply:
        case (_, Tell(values=values)):
            agreed.update(values)
        case (Check(values=values) | Tell(values=values), Accept()):
            agreed.update(values)
        case (Check(values=values) | Tell(values=values), Reject()):
            for a, v in values:
                excluded.setdefault(a, set()).add(v)
        case (Check(values=values) | Tell(values=values), Correct(values=true)):
            for a, v in values:
                excluded.setdefault(a, set()).add(v)
            agreed.update(true)
        case (_, Correct(values=true)):
            agreed.update(true)
        case _:
            pass


def learner_turn(learner: Learner, x: np.ndarray, asked: Move | None, agreed: Mapping[str, str],
                 excluded: Mapping[str, Collection[str]], talked: bool,
                 attributes: Sequence[str] = ATTRIBUTES) -> Move | None:
    """The learner's next move about the object ``x``, by its condition's policy: asked a
    question (``asked`` an :class:`Ask`, or a polar question as a :class:`Check`), its
    answer about each attribute asked (:meth:`Learner.respond`; about several, the answers
    joined: the known values stated, or hedged as a whole when it is unsure of any); else, under learner initiative, :meth:`Learner.initiate` about
    the ``attributes`` not agreed yet; ``None`` when it has nothing to say (tutor
    initiative unasked, the next object asked for, or everything agreed)."""
    if isinstance(asked, (Ask, Check)):
        named = asked.attributes if isinstance(asked, Ask) else tuple(a for a, _ in asked.values)
        if len(named) == 1:
            return learner.respond(x, named, excluded)
        open_ = [a for a in named if a in attributes] or list(attributes)
        return _joined([learner.respond(x, (a,), excluded) for a in open_])
    if learner.condition.initiative != "learner" or isinstance(asked, Next):
        return None
    if all(a in agreed for a in attributes):
        return None
    if tuple(attributes) == ATTRIBUTES:  # the study's protocol (tutoring.components)
        return learner.initiate(x, agreed, excluded, talked=talked)
    return learner.initiate(x, agreed, excluded, talked=talked, attributes=attributes)


def _joined(answers: Sequence[Move]) -> Move:
    """One answer about several attributes from the answers about each: what it knows
    stated ("a red square"), hedged as a whole when unsure of any part ("a red square ?"),
    what it does not know left out; "i don't know" when it knows none."""
    known = [m for m in answers if isinstance(m, (Tell, Check))]
    if len(answers) == 1 or not known:
        return answers[0] if len(answers) == 1 else DontKnow(
            tuple(a for m in answers if isinstance(m, DontKnow) for a in m.attributes))
    values = tuple(p for m in known for p in m.values)
    return Tell(values) if all(isinstance(m, Tell) for m in known) else Check(values)


class Steps:
    """One dialogue about one object taken a step at a time (mutable), as the study's
    loop and the tutoring app both take it: :meth:`learner_turn` (the learner's next
    move), :meth:`learner_said` (the move its words made), :meth:`tutor_said` (the
    tutor's move, settled against the learner's last), :meth:`finish` (learning).

    >>> from tutoring.conditions import Condition
    >>> steps = Steps(Learner(Condition.parse("L+UC+CD")), np.ones(3))
    >>> steps.learner_turn(talked=False)
    Ask(attributes=('color', 'shape'))
    >>> steps.learner_said(Ask(("color", "shape")))
    >>> steps.tutor_said(Tell((("color", "red"), ("shape", "square"))))
    >>> steps.agreed, steps.settled
    ({'color': 'red', 'shape': 'square'}, True)
    """

    def __init__(self, learner: Learner, x: np.ndarray, attributes: Sequence[str] = ATTRIBUTES,
                 agreed: Mapping[str, str] | None = None,
                 excluded: Mapping[str, Collection[str]] | None = None,
                 last: Move | None = None) -> None:
        self.learner = learner
        self.x = x
        self.attributes = tuple(attributes)
        self.agreed: dict[str, str] = dict(agreed or {})
        self.excluded: dict[str, set[str]] = {a: set() for a in self.attributes}
        for a, vs in (excluded or {}).items():
            self.excluded.setdefault(a, set()).update(vs)
        self.last = last
        """The learner's last move."""

    @property
    def settled(self) -> bool:
        """Every attribute agreed."""
        return all(a in self.agreed for a in self.attributes)

    def learner_turn(self, asked: Move | None = None, talked: bool = True) -> Move | None:
        """The learner's next move (:func:`learner_turn`), after the tutor's ``asked``."""
        return learner_turn(self.learner, self.x, asked, self.agreed, self.excluded, talked,
                            self.attributes)

    def learner_said(self, move: Move) -> None:
        self.last = move

    def tutor_said(self, move: Move | None) -> None:
        """The tutor's move after the learner's last (:func:`settle`)."""
        settle(self.agreed, self.excluded, self.last, move)

    def finish(self, lessons: Sequence[Any]) -> int:
        """The learner learns ``lessons`` (what the dialogue established); the number of
        classifier updates."""
        return self.learner.learn(self.x, lessons)


def tutoring_dialogue(learner: Learner, tutor: Tutor, x: np.ndarray, truth: Mapping[str, str],
                      *, costs: CostTable = DEFAULT_COSTS, rng: np.random.Generator | None = None,
                      language: Language | None = None) -> DialogueRecord:
    """One dialogue about the object with features ``x`` and labels ``truth``
    (``{"color": "red", "shape": "square"}``; ``"colour"`` is accepted too); the learner
    learns from it. ``rng``: the tutor's question order under tutor initiative;
    ``language``: the realiser and its caches (default: the process's shared one)."""
    labels = _truth(truth)
    d = _Dialogue(language or default_language(), learner.condition.context_dependent, costs)
    steps = Steps(learner, x)
    if learner.condition.initiative == "learner":
        while len(d.turns) < MAX_MOVES:
            move = steps.learner_turn(talked=bool(d.turns))
            if move is None:
                break
            steps.learner_said(d.say("L", move))
            reply = tutor.respond(labels, steps.last, initiative="learner")
            if reply is None:
                break
            d.say("T", reply)
            steps.tutor_said(reply)
            if steps.settled:
                break
    else:
        order = tutor.order(rng)
        while len(d.turns) < MAX_MOVES:
            question = tutor.initiate(steps.agreed, order)
            if question is None:
                break
            assert isinstance(question, Ask)
            d.say("T", question)
            answer = steps.learner_turn(question)
            assert answer is not None
            steps.learner_said(d.say("L", answer))
            reply = tutor.respond(labels, steps.last, initiative="tutor")
            if reply is None:
                break
            d.say("T", reply)
            steps.tutor_said(reply)
    node = d.node
    updates = steps.finish((dialogue_evidence(d.language, node),)) if node is not None else 0
    agreed_rt = node.agreed if node is not None else "[]"
    return DialogueRecord(tuple(d.turns), sum(t.cost for t in d.turns), agreed_rt, updates,
                          tuple(d.fallbacks))
