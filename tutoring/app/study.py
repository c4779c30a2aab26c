"""The study's dialogue code, stepped one tutor turn at a time: the thin adapter through
which the app drives the learner.

The study's dialogue loop (:func:`tutoring.dialogue.tutoring_dialogue`) runs the learner
against the simulated tutor to the end. Here the tutor's turns come from a person, so the
loop is taken one step at a time, always through the study's own parts:

- a tutor turn is parsed in the shared :class:`ds_grammar.DialogueContext`; the move it
  makes (:class:`~tutoring.moves.Tell`, :class:`~tutoring.moves.Correct`, ...) is
  read off the speech acts the grammar's rules inferred (:func:`tutor_move`), relative to
  the learner's last move, as the simulated tutor's move would be;
- the learner's next move is the condition's policy (:meth:`Learner.initiate` under
  learner initiative, :meth:`Learner.respond` when asked);
- its words are the study's: :meth:`Language.say` over the dialogue's history of moves
  (memoised by exchange, as in the study), parsed into the shared context;
- what the learner learns at the end is the lessons of the clauses the shared context
  established (:func:`tutoring.goals.established`, :func:`tutoring.grounded.lesson`),
  trained by :meth:`Learner.learn`; costs per turn by :func:`tutoring.costs.turn_cost`.

>>> def acts(*texts): return tuple(SpeechAct.from_text(t) for t in texts)
>>> tutor_move(acts("reject", "info(colour=blue)"), Check((("color", "red"),)))
Correct(values=(('color', 'blue'),))
>>> tutor_move(acts("info(colour=red)"), Check((("color", "red"),)))
Accept()
>>> tutor_move(acts("info(colour=red, shape=square)"), Check((("color", "red"),)))
Tell(values=(('color', 'red'), ('shape', 'square')))
>>> tutor_move(acts("ask(shape)"), None)
Ask(attributes=('shape',))
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any

import numpy as np

from ds_grammar.dialogue.speech_acts import SpeechAct
from tutoring.costs import DEFAULT_COSTS, CostTable, turn_cost
from tutoring.dialogue import next_best
from tutoring.goals import established
from tutoring.grounded import Lesson, lesson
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
    act_names,
    read_act,
)
from tutoring.realiser import Language, default_language
from tutoring.learner import Learner

__all__ = [
    "ATTRIBUTES",
    "DEFAULT_COSTS",
    "CostTable",
    "Language",
    "LanguageError",
    "Learner",
    "Lesson",
    "Move",
    "Next",
    "Realisation",
    "learner_move",
    "default_language",
    "lesson",
    "lessons_of",
    "move_from_json",
    "move_json",
    "realise",
    "settle",
    "turn_cost",
    "tutor_move",
]

_MOVES: dict[str, type] = {c.__name__: c for c in
                           (Ask, Check, Tell, DontKnow, Accept, Reject, Correct, Next)}


# ------------------------------------------------------------------ moves as JSON
def move_json(move: Move) -> list[Any]:
    """``[name, payload]``: ``["Check", [["color", "red"]]]``, ``["Ask", ["color"]]``."""
    match move:
        case Ask(attributes=a) | DontKnow(attributes=a):
            return [type(move).__name__, list(a)]
        case Check(values=v) | Tell(values=v) | Correct(values=v):
            return [type(move).__name__, [list(p) for p in v]]
        case Accept() | Reject() | Next():
            return [type(move).__name__, None]
        case _:
            raise LanguageError(f"not a move: {move!r}")


def move_from_json(data: Sequence[Any]) -> Move:
    """The move :func:`move_json` wrote."""
    name, payload = data
    cls = _MOVES.get(name)
    if cls in (Ask, DontKnow):
        return cls(tuple(str(a) for a in payload))  # type: ignore[no-any-return]
    if cls in (Check, Tell, Correct):
        return cls(tuple((str(a), str(v)) for a, v in payload))  # type: ignore[no-any-return]
    if cls is not None:
        return cls()  # type: ignore[no-any-return]
    raise LanguageError(f"not a stored move: {data!r}")


# ------------------------------------------------------------------ the tutor's move
def _read(acts: Sequence[SpeechAct]) -> tuple[set[str], dict[str, str], list[str], dict[str, str]]:
    names: set[str] = set()
    info: dict[str, str] = {}
    asked: list[str] = []
    polar: dict[str, str] = {}
    for act in acts:
        name, slots = read_act(act)
        names.add(name)
        if name == "info":
            info.update({k: v for k, v in slots.items() if v is not None})
        elif name == "ask":
            asked += [k for k in slots if k in ATTRIBUTES]
        elif name == "polar":
            polar.update({k: v for k, v in slots.items() if v is not None})
    return names, info, asked, polar


def _values(d: Mapping[str, str]) -> tuple[tuple[str, str], ...]:
    return tuple((a, d[a]) for a in ATTRIBUTES if a in d)


def tutor_move(acts: Sequence[SpeechAct], last: Move | None,
               about: Collection[str] | None = None) -> Move | None:
    """The move a tutor turn with ``acts`` makes after the learner's move ``last``
    (``None``: a turn that is no move of the study, such as "good job" with nothing to
    confirm). A tutor's polar question ("is this red ?") is a :class:`Check`. ``about``:
    the concepts the turn predicates of the object in focus; a value the acts name but the
    turn does not say of the object ("red is a colour") is no information about it."""
    names, info, asked, polar = _read(acts)
    if about is not None:
        info = {a: v for a, v in info.items() if v in about}
    proposed = dict(last.values) if isinstance(last, (Check, Tell)) else {}
    if "next" in names:
        return Next()
    if "ask" in names:
        return Ask(tuple(asked) if asked else ATTRIBUTES)
    if polar and not info:
        return Check(_values(polar))
    if info:
        wrong = any(a in info and info[a] != v for a, v in proposed.items())
        if proposed and ("reject" in names or wrong):
            return Correct(_values(info))
        if proposed and set(info) == set(proposed):
            return Accept()
        return Tell(_values(info))
    if proposed and "reject" in names:
        return Reject()
    if proposed and names & {"accept", "ack"}:
        return Accept()
    return None


def settle(agreed: dict[str, str], excluded: dict[str, set[str]], asked: Move | None,
           reply: Move | None) -> None:
    """What a learner move and the tutor's reply establish about the object (the study's
    own bookkeeping), plus what a tutor states unasked."""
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


# ------------------------------------------------------------------ the learner's move
def _answer_polar(learner: Learner, x: np.ndarray, values: Sequence[tuple[str, str]],
                  excluded: Mapping[str, Collection[str]]) -> Move:
    """A tutor's polar question answered from the classifiers: "yes" when the learner's
    belief is the value asked about and it is not unsure, "no" when it believes another,
    a hedge or "i don't know" as its policy answers a wh-question otherwise."""
    attributes = [a for a, _ in values]
    beliefs = [learner.belief(x, a, excluded.get(a, ())) for a in attributes]
    if all(b.status == "confident" and b.value == v
           for b, (_, v) in zip(beliefs, values, strict=True)):
        return Accept()
    if any(b.status == "confident" and b.value not in (None, v)
           for b, (_, v) in zip(beliefs, values, strict=True)):
        return Reject()
    return learner.respond(x, attributes[:1], excluded)


def learner_move(learner: Learner, x: np.ndarray, reply: Move | None,
                 agreed: Mapping[str, str], excluded: Mapping[str, Collection[str]],
                 talked: bool) -> Move | None:
    """The learner's next move after the tutor's ``reply`` (``None`` at the start): its
    answer when asked, else under learner initiative its policy's next move; ``None``
    when it has nothing to say."""
    if isinstance(reply, Ask):
        open_ = [a for a in reply.attributes if a in ATTRIBUTES]
        answers = [learner.respond(x, (a,), excluded) for a in open_]
        if len(answers) > 1 and all(isinstance(m, Tell) for m in answers):
            return Tell(tuple(p for m in answers for p in m.values))  # type: ignore[union-attr]
        return answers[0] if answers else DontKnow(ATTRIBUTES)
    if isinstance(reply, Check):
        return _answer_polar(learner, x, reply.values, excluded)
    if learner.condition.initiative != "learner" or isinstance(reply, Next):
        return None
    if all(a in agreed for a in ATTRIBUTES):
        return None
    return learner.initiate(x, agreed, excluded, talked=talked)


# ------------------------------------------------------------------ words
class Realisation:
    """A learner move put into words: the words, the move made (the study's next-best
    move when the grammar cannot realise the first) and how they were found."""

    def __init__(self, words: tuple[str, ...], move: Move, node_history: History,
                 note: str) -> None:
        self.words = words
        self.move = move
        self.history = node_history
        self.note = note


def realise(language: Language, history: History, move: Move, cd: bool,
            fits: Any) -> Realisation:
    """The learner's words for ``move`` after the moves ``history``, as the study
    realises them; ``fits(words) -> bool`` says whether words parse as intended in the
    shared context. Tried in order: the study's realisation after ``history``, the next-best
    move's (:func:`tutoring.dialogue.next_best`), the move's realisation in its own
    exchange, and its full-sentence (-CD) realisation."""
    tries: list[tuple[History, Move, bool, str]] = [(history, move, cd, "")]
    alternative = next_best(move)
    if alternative is not None:
        tries.append((history, alternative, cd, "next-best move"))
    if history:
        tries.append(((), move, cd, "realised out of the dialogue's history"))
    if cd:
        tries.append(((), move, False, "realised as a full sentence"))
    problems: list[str] = []
    for h, m, c, note in tries:
        try:
            node = language.say(h, "L", m, cd=c)
        except LanguageError as exc:
            problems.append(str(exc)[:200])
            continue
        if fits(node.words):
            return Realisation(tuple(node.words), m, node.history if c == cd else h + (("L", m),),
                               note)
        problems.append(f"{node.text!r} does not fit the dialogue here")
    raise LanguageError(f"the learner cannot say {move!r} here: " + " | ".join(problems))


# ------------------------------------------------------------------ learning
def lessons_of(contexts: Sequence[Any], cd: bool) -> tuple[Lesson, ...]:
    """The lessons of what the dialogue established. ``contexts``: the shared context
    after every accepted turn (+CD: the last holds the whole dialogue; -CD: each holds
    its own turn, a rejection withdrawing the turn before, as the study keeps the books)."""
    if not contexts:
        return ()
    if cd:
        parts = list(established(contexts[-1]))
    else:
        parts = []
        previous: tuple[Any, ...] = ()
        for ctx in contexts:
            own = tuple(established(ctx))
            acts = ctx.turns[-1].acts if ctx.turns else ()
            if "reject" in act_names(acts) and previous:
                del parts[len(parts) - len(previous):]
            parts += own
            previous = own
    return tuple(dict.fromkeys(lesson(rt) for rt in parts))
