"""The study's dialogue code, stepped one tutor turn at a time: the thin adapter through
which the app drives the learner.

The study's dialogue loop (:func:`tutoring.dialogue.tutoring_dialogue`) runs the learner
against the simulated tutor to the end. Here the tutor's turns come from a person, so the
loop is taken one step at a time, always through the study's own parts:

- a tutor turn is parsed in the shared :class:`ds_grammar.DialogueContext`; the move it
  makes (:class:`~tutoring.moves.Tell`, :class:`~tutoring.moves.Correct`, ...) is
  read off the speech acts the grammar's rules inferred (:func:`tutor_move`), relative to
  the learner's last move, as the simulated tutor's move would be;
- the learner's next move is the condition's policy, stepped as the study steps it
  (:func:`tutoring.dialogue.learner_turn`: :meth:`Learner.initiate` under learner
  initiative about every category the agent knows, :meth:`Learner.respond` when asked,
  a polar question "is this red ?" included); what the tutor's move settles is the
  study's :func:`tutoring.dialogue.settle`;
- its words are the study's: :meth:`Language.say` over the dialogue's history of moves
  (memoised by exchange, as in the study), parsed into the shared context, else
  :meth:`Language.in_context` in the shared context itself;
- what the learner learns at the end is the lessons of the clauses the shared context
  established (:func:`tutoring.realiser.books`, :func:`tutoring.grounded.lesson`),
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
>>> tutor_move(acts("info(material=wooden)"), Ask(("material",)), categories=("color", "shape", "material"))
Tell(values=(('material', 'wooden'),))
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from typing import Any

from ds_grammar.dialogue.speech_acts import SpeechAct
from tutoring.costs import DEFAULT_COSTS, CostTable, turn_cost
from tutoring.dialogue import Steps, learner_turn, next_best, settle
from tutoring.goals import established
from tutoring.grounded import Lesson, lesson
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
    read_act,
    values_of,
)
from tutoring.realiser import Language, books, default_language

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
    "Steps",
    "default_language",
    "learner_turn",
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
def _read(acts: Sequence[SpeechAct], categories: Sequence[str]
          ) -> tuple[set[str], dict[str, str], list[str], dict[str, str]]:
    names: set[str] = set()
    info: dict[str, str] = {}
    asked: list[str] = []
    polar: dict[str, str] = {}
    for act in acts:
        name, slots = read_act(act)
        names.add(name)
        if name == "info":
            info.update({k: v for k, v in slots.items() if v is not None and k in categories})
        elif name == "ask":
            asked += [k for k in slots if k in categories]
        elif name == "polar":
            polar.update({k: v for k, v in slots.items() if v is not None and k in categories})
    return names, info, asked, polar


def tutor_move(acts: Sequence[SpeechAct], last: Move | None,
               about: Collection[str] | None = None,
               categories: Sequence[str] = ATTRIBUTES) -> Move | None:
    """The move a tutor turn with ``acts`` makes after the learner's move ``last``
    (``None``: a turn that is no move of the study, such as "good job" with nothing to
    confirm). A tutor's polar question ("is this red ?") is a :class:`Check`. ``about``:
    the concepts the turn predicates of the object in focus; a value the acts name but the
    turn does not say of the object ("red is a colour") is no information about it.
    ``categories``: the attribute categories the agent knows (slots of others are
    ignored)."""
    names, info, asked, polar = _read(acts, categories)
    if about is not None:
        info = {a: v for a, v in info.items() if v in about}
    proposed = dict(last.values) if isinstance(last, (Check, Tell)) else {}
    if "next" in names:
        return Next()
    if "ask" in names:
        return Ask(tuple(asked) if asked else tuple(categories))
    if polar and not info:
        return Check(values_of(polar, categories))
    if info:
        wrong = any(a in info and info[a] != v for a, v in proposed.items())
        if proposed and ("reject" in names or wrong):
            return Correct(values_of(info, categories))
        if proposed and set(info) == set(proposed):
            return Accept()
        return Tell(values_of(info, categories))
    if proposed and "reject" in names:
        return Reject()
    if proposed and names & {"accept", "ack"}:
        return Accept()
    return None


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
            fits: Any, ctx: Any = None, previous: Move | None = None) -> Realisation:
    """The learner's words for ``move`` after the moves ``history``, as the study
    realises them; ``fits(words) -> bool`` says whether words parse as intended in the
    shared context. Tried in order: the study's realisation after ``history``, the next-best
    move's (:func:`tutoring.dialogue.next_best`), the move's realisation in its own
    exchange, its full-sentence (-CD) realisation, and (given the shared context ``ctx``
    and the tutor's last move ``previous``) the move realised in that context itself
    (:meth:`Language.in_context`)."""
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
    if ctx is not None:
        try:
            made = language.in_context(ctx, "L", move, previous)
        except LanguageError as exc:
            problems.append(str(exc)[:200])
        else:
            if fits(made.words):
                return Realisation(made.words, move, history + (("L", move),),
                                   "realised in the dialogue's own context")
    raise LanguageError(f"the learner cannot say {move!r} here: " + " | ".join(problems))


# ------------------------------------------------------------------ learning
def lessons_of(contexts: Sequence[Any], cd: bool) -> tuple[Lesson, ...]:
    """The lessons of what the dialogue established. ``contexts``: the shared context
    after every accepted turn (+CD: the last holds the whole dialogue; -CD: each holds
    its own turn, a rejection withdrawing the turn before, as the study keeps the books)."""
    if not contexts:
        return ()
    if cd:
        parts = established(contexts[-1])
    else:
        turn: tuple[Any, ...] = ()
        parts = ()
        for ctx in contexts:
            turn, parts = books(False, ctx.turns[-1].acts if ctx.turns else (), ctx, turn, parts)
    return tuple(dict.fromkeys(lesson(rt) for rt in parts))
