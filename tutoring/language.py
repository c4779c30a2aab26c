r"""The language side of a tutoring dialogue: moves, their goal record types, and their
realisation by the grammar in one shared dialogue context, memoised by dialogue history.

A *move* (:class:`Ask`, :class:`Check`, :class:`Tell`, :class:`DontKnow`, :class:`Accept`,
:class:`Reject`, :class:`Correct`, :class:`Next`) is what an agent means to do; its *goal*
is a record type built by TTR operations from the dialogue context and the values the agent
means (:func:`goal_parts`); :func:`ds_grammar.generator.generate` finds the words that
realise the goal *in context*, and the words are parsed into the one shared
:class:`ds_grammar.context.DialogueContext` (``cd=False`` is the -CD condition). No string
is picked: "red", "a square", "yes" (+CD) and "this is red" (-CD) are what the generator
finds for the same goal in different contexts.

Goals come in two modes. An *informative* goal ("agreed") is the record type the dialogue
should have established after the move (:meth:`DialogueContext.agreed`): an answer is the
open question's record type with its wh-variable merged with the value (made manifest, or
restricted by the shape noun) and its question field removed (QA by unification); a
confirmation of a polar question is the question without its ``question(e)`` field; a
rejection adds ``neg(e)``; a correction withdraws the rejected statement. A *turn* goal
is the content of the clauses the turn itself adds (questions, which establish nothing,
and dialogue particles).

Every realisation is checked by parsing it: its acts must be the ones the move intends and
an informative goal must be equivalent to what the context then agrees; when the grammar
cannot realise the preferred goal the next-best one is tried (recorded in
:attr:`Node.fallback`), else :class:`LanguageError`.

:class:`Language` memoises ``(cd, history of (speaker, move)) -> Node`` (the words, acts,
new context and the clauses established), bounded in memory and optionally on disk under
:func:`grounding.dataset.default_cache_dir`, keyed by a hash of the grammar folder and of
the modules that decide the words.

>>> lang = Language()
>>> n = lang.say((), "L", Ask(("color",)), cd=True)
>>> n.acts
('ask(colour)',)
>>> a = lang.say(n.history, "T", Tell((("color", "red"),)), cd=True)
>>> a.acts, a.lessons[0].positives
(('info(colour=red)',), ('red',))
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import os
import pickle
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path as FsPath
from typing import Any, Literal

import attrs

from ds_grammar.context import DialogueContext, _complete, combine
from ds_grammar.errors import GrammarError
from ds_grammar.generator import context_judge, equivalent, generate
from ds_grammar.speech_acts import DEFAULT_GRAMMAR
from grounding.learning import atomic_judgements, categories
from grounding.scene import predicative
from ttr.merge import merge
from ttr.relabel import alpha_equivalent
from ttr.restrict import remove
from ttr.types import (
    CN,
    Apply,
    BasicType,
    Const,
    E,
    Field,
    Path,
    PType,
    RecordType,
    Singleton,
    Type,
)
from tutoring.errors import TutoringError

__all__ = [
    "ATTRIBUTES",
    "Accept",
    "Ask",
    "Check",
    "Correct",
    "DontKnow",
    "Language",
    "LanguageError",
    "Lesson",
    "Move",
    "Next",
    "Node",
    "Reject",
    "Tell",
    "answer",
    "content_words",
    "default_language",
    "established",
    "exchange",
    "goal_parts",
    "key_sources",
    "lesson",
    "negated",
    "not_knowing",
    "parse_act",
    "particle",
    "polar",
    "statement",
    "value_type",
    "values_of",
    "wh_question",
]

ATTRIBUTES: tuple[str, ...] = ("color", "shape")
"""The attributes discussed, in the grammar's class names (the acts say ``colour``)."""
SLOT = {"color": "colour", "shape": "shape"}
ATTRIBUTE_OF_SLOT = {v: k for k, v in SLOT.items()}
FOCUS = "obj"
"""The name ``this`` is bound to when the agreed record type is decomposed."""
ES = BasicType("es")
PUNCTUATION = frozenset({".", "?", ",", "!"})
IN_CONTEXT_STATES = 3000
"""Parser steps the generator may spend on a goal in context (the realisations it finds
take at most ~2,500; a failing search is what costs)."""
FALLBACK_STATES = 2000
"""... when the goal has a next-best realisation to fall back on ("this is a circle" after
"i don't know" takes ~1,700)."""
SAVE_EVERY = 100
"""New realisations after which the disk cache is written (also at exit): worker
processes of a parallel study may never run their exit handlers."""
VERSION = 4
"""Bump when what a move means (its goals) changes: part of the disk cache's key."""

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
    """``{"color": "red", ...}`` restricted to ``attributes``, in :data:`ATTRIBUTES` order."""
    return tuple((a, mapping[a]) for a in ATTRIBUTES if a in attributes and a in mapping)


# ------------------------------------------------------------------ acts


def parse_act(act: str) -> tuple[str, dict[str, str | None]]:
    name, slots = _parse_act(act)
    return name, dict(slots)


@functools.lru_cache(maxsize=4096)
def _parse_act(act: str) -> tuple[str, tuple[tuple[str, str | None], ...]]:
    """An act as the context infers it, read into its name and slots (attribute names as
    :data:`ATTRIBUTES`).

    >>> parse_act("info(colour=red, shape=square)")
    ('info', {'color': 'red', 'shape': 'square'})
    >>> parse_act("ask(colour)"), parse_act("accept")
    (('ask', {'color': None}), ('accept', {}))
    """
    name, _, rest = act.partition("(")
    slots: dict[str, str | None] = {}
    for part in rest.rstrip(")").split(","):
        part = part.strip()
        if not part:
            continue
        k, eq, v = part.partition("=")
        slots[ATTRIBUTE_OF_SLOT.get(k.strip(), k.strip())] = v.strip() if eq else None
    return name.strip(), tuple(slots.items())


def content_words(words: Sequence[str]) -> int:
    """The words of a turn, punctuation not counted."""
    return sum(1 for w in words if w not in PUNCTUATION)


# ------------------------------------------------------------------ record types


def _f(label: str, t: Type) -> Field:
    return Field(label, t)


def _p(pred: str, *args: str) -> PType:
    return PType(pred, tuple(Path.of(a) for a in args))


def _copula(obj: str, fields: Sequence[Field]) -> RecordType:
    """"this is O": the object's fields, then ``this`` and the equality event."""
    return RecordType(tuple(fields) + (
        _f("xs", Singleton(E, Const("this"))),
        _f("e", Singleton(ES, Const("eq"))),
        _f("head", Singleton(ES, Path.of("e"))),
        _f("pt", _p("pres", "e")),
        _f("ps", _p("subj", "e", "xs")),
        _f("po", _p("obj", "e", obj)),
    ))


def value_type(values: Values, obj: str = "o") -> RecordType:
    """What the values say of the individual ``obj``: a colour alone is the manifest
    value of its class (``o==red : e|color(o)``, "red"), a shape the noun's predication
    (``square(o) : cn|shape(pred)``, "a square"), both "a red square".

    >>> print(value_type((("color", "red"),)))
    [o==red : e|pc==color(o) : t]
    """
    v = dict(values)
    if set(v) == {"color"}:
        return RecordType((_f(obj, Singleton(E, Const(v["color"]))), _f("pc", _p("color", obj))))
    fields: list[Field] = [_f(obj, E)]
    if "shape" in v:
        fields += [_f("pn", Singleton(CN, Apply(v["shape"], (Path.of(obj),)))),
                   _f("psh", _p("shape", "pn"))]
    if "color" in v:
        fields += [_f("pr", _p(v["color"], obj)), _f("pc", _p("color", "pr"))]
    return RecordType(tuple(fields))


def statement(values: Values) -> RecordType:
    """"this is a red square" / "this is red"."""
    return _copula("o", value_type(values).fields)


def polar(values: Values) -> RecordType:
    """"is this red ?": the statement with ``question(e)``."""
    return RecordType(statement(values).fields + (_f("pq", _p("question", "e")),))


def negated(rt: RecordType) -> RecordType:
    """``rt`` without its polar ``question(e)`` field, with ``neg(e)``: "no"."""
    return RecordType(_without_question(rt).fields + (_f("pneg", _p("neg", _event(rt))),))


def wh_question(attributes: Sequence[str]) -> RecordType:
    """"what colour is this ?" (one attribute) or "what is this ?" (both)."""
    fields = [_f("pq", _p("question", "o")), _f("o", E)]
    if len(attributes) == 1:
        fields += [_f("pa", Singleton(CN, Apply(attributes[0], (Path.of("o"),)))),
                   _f("pat", _p("attr", "pa"))]
    return _copula("o", fields)


def dont_know(speaker: str) -> RecordType:
    """"i don't know" said by ``speaker``."""
    return RecordType((
        _f("xi", Singleton(E, Const(speaker))), _f("e", Singleton(ES, Const("know"))),
        _f("head", Singleton(ES, Path.of("e"))), _f("pt", _p("pres", "e")),
        _f("ps", _p("subj", "e", "xi")), _f("pneg", _p("neg", "e"))))


def not_knowing(speaker: str, question: RecordType) -> RecordType:
    """"i don't know" answering ``question``: the speaker does not know its content (the
    question with its question field and head removed, the object of ``know``)."""
    q = _question_field(question)
    asked = _event(question)
    content = remove(question, {q.label, "head"} if q is not None else {"head"})
    know = _apart(dont_know(speaker), content, keep="")
    e = _event(know)
    obj = Field(_fresh_label("po", set(content.labels) | set(know.labels)), _p("obj", e, asked))
    return RecordType(content.fields + know.fields + (obj,))


def _fresh_label(prefix: str, taken: set[str]) -> str:
    i = 1
    while f"{prefix}{i}" in taken:
        i += 1
    return f"{prefix}{i}"


def particle(name: str) -> RecordType:
    """A dialogue particle's clause: ``[e==yes : es|head==e : es]``."""
    return RecordType((_f("e", Singleton(ES, Const(name))), _f("head", Singleton(ES, Path.of("e")))))


def _question_field(rt: RecordType) -> Field | None:
    for f in rt.fields:
        if isinstance(f.type, PType) and f.type.pred == "question":
            return f
    return None


def _event(rt: RecordType) -> str:
    h = rt.get("head") if "head" in rt else None
    if isinstance(h, Singleton) and isinstance(h.value, Path):
        return h.value.labels[0]
    raise LanguageError(f"no event head in {rt}")


def _without_question(rt: RecordType) -> RecordType:
    q = _question_field(rt)
    return rt if q is None else remove(rt, {q.label})


def answer(question: RecordType, values: Values) -> RecordType:
    """QA by unification: the open ``question`` with its wh-variable merged with the
    value's record type (made manifest to a colour, restricted by a shape's noun) and its
    question field removed.

    Law (``test_answer_resolves_the_question``): the answer is a subtype of the question
    without its question field and of the value's record type about the wh-variable
    (:func:`value_type`), up to relabelling.

    >>> print(answer(wh_question(("color",)), (("color", "red"),)))  # doctest: +ELLIPSIS
    [pa==color(o) : cn|pat==attr(pa) : t|xs==this : e|...|o==red : e|pc==color(o) : t]
    """
    q = _question_field(question)
    if q is None or not isinstance(q.type, PType):
        raise LanguageError(f"no wh-question to answer: {question}")
    (var,) = q.type.args
    assert isinstance(var, Path)
    wh = var.labels[0]
    value = value_type(values, obj=wh)
    value = _apart(value, question, keep=wh)
    out = merge(remove(question, {q.label}), value)
    assert isinstance(out, RecordType)
    return out


def _apart(rt: RecordType, other: RecordType, keep: str) -> RecordType:
    """``rt`` with its labels other than ``keep`` renamed away from ``other``'s."""
    from ttr.relabel import relabel

    taken = set(other.labels) | set(rt.labels)
    mapping: dict[str, str] = {}
    for lab in rt.labels:
        if lab == keep or lab not in other.labels:
            continue
        i = 1
        while f"{lab}{i}" in taken:
            i += 1
        mapping[lab] = f"{lab}{i}"
        taken.add(mapping[lab])
    out = relabel(rt, mapping) if mapping else rt
    assert isinstance(out, RecordType)
    return out


# ------------------------------------------------------------------ the context's books


def established(ctx: DialogueContext) -> tuple[RecordType, ...]:
    """The clauses :meth:`DialogueContext.agreed` combines, one record type each."""
    out: list[Any] = []
    for c in ctx.clauses():
        if c.question:
            continue
        if not c.closed and not _complete(c.tree):
            continue
        if c.particle_only:
            if "reject" in c.acts and out:
                out.pop()
            continue
        out.append(c.semantics)
    return tuple(x for x in out if isinstance(x, RecordType))


def _last_question(ctx: DialogueContext) -> RecordType | None:
    """The last clause of the context if it is a question."""
    cs = ctx.clauses()
    if cs and cs[-1].question and isinstance(cs[-1].semantics, RecordType):
        return cs[-1].semantics
    return None


def _open_wh(ctx: DialogueContext) -> RecordType | None:
    """The last question clause of the context, if a wh-question not answered since (only
    particles after it). An "i don't know" after it takes the question as its object
    (:func:`not_knowing`): the grammar then reads a fragment ("red") as a clause of its
    own, not as the question's answer, so the question is no longer open to a short
    answer (the value is stated: "this is red")."""
    for c in reversed(ctx.clauses()):
        if c.question:
            if isinstance(c.semantics, RecordType):
                q = _question_field(c.semantics)
                if q is not None and isinstance(q.type, PType) and q.type.args and \
                        q.type.args[0] != Path.of(_event(c.semantics)):
                    return c.semantics
            return None
        if not c.particle_only:
            return None
    return None


@attrs.frozen
class Goal:
    """One part of a move's realisation: a record type and how it is judged
    (``"agreed"``: what the context establishes after the words; ``"turn"``: the content
    of the clauses the words add), the act names the parse must infer and the attributes
    their slots must name. ``fresh``: realise this clause as a full sentence out of
    context instead (the next-best move when the generator cannot reach the goal in
    context), the goal still checked in context."""

    type: RecordType
    mode: Literal["agreed", "turn"]
    acts: tuple[str, ...]
    question: bool = False
    attributes: frozenset[str] | None = None
    fresh: RecordType | None = None


def goal_parts(move: Move, ctx: DialogueContext, speaker: str,
               previous: Move | None) -> list[list[Goal]]:
    """The realisations of ``move`` in ``ctx``, best first; each a list of goals said in
    one turn one after the other. ``previous``: the other speaker's last move (what an
    :class:`Accept`, :class:`Reject` or :class:`Correct` responds to)."""
    base = ctx if ctx.cd else attrs.evolve(ctx, state=ctx.parser.start())
    parts = list(established(base))

    def agreed(new: Sequence[RecordType], drop_last: bool = False) -> RecordType:
        kept = parts[:-1] if drop_last and parts else parts
        return combine([*kept, *new])

    match move:
        case Ask(attributes=attributes):
            return [[Goal(wh_question(attributes), "turn", ("ask",), question=True,
                          attributes=frozenset(attributes) if len(attributes) == 1 else None)]]
        case Check(values=values):
            check = Goal(polar(values), "turn", ("polar",), question=True,
                         attributes=_attrs(values), fresh=polar(values))
            wh = _open_wh(base) if ctx.cd else None
            if wh is None:
                return [[check]]
            # a hedged answer ("a square ?"): the answer, asked
            hedge = answer(wh, values)
            hedge = RecordType(hedge.fields + (_f(_fresh_label("pq", set(hedge.labels)),
                                                  _p("question", _event(hedge))),))
            return [[Goal(hedge, "turn", ("polar",), question=True, attributes=_attrs(values))],
                    [check]]
        case Tell(values=values):
            said = agreed([statement(values)])
            stated = Goal(said, "agreed", ("info",), attributes=_attrs(values),
                          fresh=statement(values))
            wh = _open_wh(base) if ctx.cd else None
            if wh is None:
                return [[stated]]
            return [[Goal(agreed([answer(wh, values)]), "agreed", ("info",),
                          attributes=_attrs(values))], [stated]]
        case DontKnow():
            plain = Goal(agreed([dont_know(speaker)]), "agreed", ("dontknow",),
                         fresh=dont_know(speaker))
            wh = _open_wh(base) if ctx.cd else None
            if wh is None:
                return [[plain]]
            return [[Goal(agreed([not_knowing(speaker, wh)]), "agreed", ("dontknow",))], [plain]]
        case Next():
            return [[Goal(particle("next"), "turn", ("next",), fresh=particle("next"))]]
        case Accept():
            proposed = _proposed(previous)
            if ctx.cd and isinstance(previous, Check):
                q = _last_question(base) or polar(proposed)
                done = agreed([_without_question(q)])
                return [[Goal(done, "agreed", ("accept",))],
                        [Goal(done, "agreed", ("info",), attributes=_attrs(proposed),
                              fresh=statement(proposed))]]
            if ctx.cd:
                return [[Goal(particle("yes"), "turn", ("accept",), fresh=particle("yes"))]]
            said = agreed([statement(proposed)])
            return [[Goal(said, "agreed", ("info",), attributes=_attrs(proposed),
                          fresh=statement(proposed))]]
        case Reject():
            proposed = _proposed(previous)
            q = (_last_question(base) if ctx.cd else None) or polar(proposed)
            refused = agreed([negated(q)])
            return [[Goal(refused, "agreed", ("reject",), fresh=negated(polar(proposed)))]]
        case Correct(values=values):
            true = statement(values)
            a = _attrs(values)
            no = Goal(particle("no"), "turn", ("reject",), fresh=particle("no"))
            if not ctx.cd:  # a fresh clause per turn; the particle marks the rejection
                return [[no, Goal(true, "agreed", ("info",), attributes=a, fresh=true)]]
            if isinstance(previous, Tell) and parts:
                # the grammar reads "no" after a statement as its negation
                dones = [agreed([negated(parts[-1]), true], drop_last=True),
                         agreed([true], drop_last=True)]
            else:
                q = _last_question(base) or polar(_proposed(previous))
                dones = [agreed([negated(q), true])]
            return [[Goal(d, "agreed", ("reject", "info"), attributes=a)] for d in dones] + \
                [[no, Goal(d, "agreed", ("info",), attributes=a, fresh=true)] for d in dones]
        case _:
            raise LanguageError(f"not a move: {move!r}")


def _attrs(values: Values) -> frozenset[str]:
    return frozenset(a for a, _ in values)


def _proposed(previous: Move | None) -> Values:
    match previous:
        case Check(values=v) | Tell(values=v):
            return v
        case _:
            raise LanguageError(f"nothing proposed to respond to (previous move {previous!r})")


# ------------------------------------------------------------------ learning


@attrs.frozen
class Lesson:
    """What one established clause teaches about the object in focus: the concepts it
    judges positively or (rejected, a single one) negatively, and the category facts it
    states (``red`` is a ``color``), as :func:`grounding.learning.learn` reads it."""

    positives: tuple[str, ...]
    negatives: tuple[str, ...]
    categories: tuple[tuple[str, str], ...]


def lesson(rt: RecordType, focus: str = FOCUS) -> Lesson:
    """The decomposition :func:`grounding.learning.learn` does, without updating."""
    reading = predicative(rt, focus=focus)
    nrt = reading.record_type
    cats = tuple(categories(nrt).items())
    nouns = _attribute_nouns(rt)
    concepts = tuple(j.concept for j in atomic_judgements(nrt)
                     if j.obj == focus and j.concept not in nouns)
    if not reading.negated:
        return Lesson(concepts, (), cats)
    return Lesson((), concepts if len(concepts) == 1 else (), cats)


def _attribute_nouns(rt: RecordType) -> frozenset[str]:
    """The attribute nouns of ``rt`` ("what shape is this?": ``pred==shape(x) : cn`` with
    ``attr(pred)``): they name the attribute asked about, not a property of the object."""
    marked = {f.type.args[0].labels[0] for f in rt.fields
              if isinstance(f.type, PType) and f.type.pred == "attr" and f.type.args
              and isinstance(f.type.args[0], Path)}
    out = set()
    for f in rt.fields:
        if f.label in marked and isinstance(f.type, Singleton) and isinstance(f.type.value, Apply):
            out.add(f.type.value.functor)
    return frozenset(out)


# ------------------------------------------------------------------ realisation, memoised


@attrs.frozen(eq=False)
class Node:
    """A point of a dialogue: the history that led here and the last turn."""

    history: History
    cd: bool
    speaker: str
    words: tuple[str, ...]
    acts: tuple[str, ...]
    segments: tuple[tuple[str, ...], ...]  # the words of each part of the turn
    fallback: str = ""  # "" when the preferred goal was realised, else what was used
    plan: tuple[int, tuple[str, ...]] = (0, ())  # the option used, and how each part was made
    # lazily known: a node loaded from the disk cache has its lessons and agreed text but
    # parses its turn (to get its context and clauses) only when a longer dialogue needs it
    _ctx: list[DialogueContext | None] = attrs.field(factory=lambda: [None], repr=False)
    _books: list[tuple[tuple[RecordType, ...], tuple[RecordType, ...]] | None] = attrs.field(
        factory=lambda: [None], repr=False)
    _lessons: list[tuple[Lesson, ...] | None] = attrs.field(factory=lambda: [None], repr=False)
    _agreed: list[str | None] = attrs.field(factory=lambda: [None], repr=False)
    _owner: list[Language | None] = attrs.field(factory=lambda: [None], repr=False)

    def _the_books(self) -> tuple[tuple[RecordType, ...], tuple[RecordType, ...]]:
        books = self._books[0]
        if books is None:
            owner = self._owner[0]
            assert owner is not None, "a node without its context knows its books"
            owner.context(self, self.cd)
            books = self._books[0]
            assert books is not None
        return books

    @property
    def turn_established(self) -> tuple[RecordType, ...]:
        """-CD: the clauses this turn established (its own fresh clauses)."""
        return self._the_books()[0]

    @property
    def established(self) -> tuple[RecordType, ...]:
        """Every clause established so far, in order."""
        return self._the_books()[1]

    @property
    def agreed(self) -> str:
        """Every clause established so far as one record type, in DyLan notation
        (memoised)."""
        text = self._agreed[0]
        if text is None:
            text = self._agreed[0] = str(combine(self.established))
        return text

    @property
    def text(self) -> str:
        return " ".join(self.words)

    @property
    def lessons(self) -> tuple[Lesson, ...]:
        """The lessons of every clause established so far (memoised)."""
        got = self._lessons[0]
        if got is None:
            got = self._lessons[0] = tuple(dict.fromkeys(lesson(rt) for rt in self.established))
        return got


def key_sources() -> tuple[FsPath, ...]:
    """The source files whose code decides a realisation, part of the disk cache's key:
    ``ds_grammar/*.py``, ``ttr/*.py`` and this module."""
    import ds_grammar
    import ttr

    out: list[FsPath] = []
    for pkg in (ds_grammar, ttr):
        assert pkg.__file__ is not None
        out += sorted(FsPath(pkg.__file__).parent.glob("*.py"))
    out.append(FsPath(__file__))
    return tuple(out)


@functools.lru_cache(maxsize=8)
def _sources_digest(paths: tuple[FsPath, ...]) -> str:
    h = hashlib.sha256()
    for p in paths:
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()


class Language:
    """Realises moves in context for both conditions of context-dependency, memoised by
    dialogue history (``(cd, ((speaker, move), ...))``)."""

    def __init__(self, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR, *,
                 max_nodes: int = 200_000, cache_dir: str | os.PathLike[str] | None = None,
                 disk: bool = False) -> None:
        self.grammar = os.fspath(grammar)
        self.max_nodes = max_nodes
        self._nodes: dict[tuple[bool, History], Node] = {}
        self._roots: dict[bool, DialogueContext] = {}
        self.misses = 0
        self.hits = 0
        self.disk = disk
        self._disk_path: FsPath | None = None
        self._stored: dict[tuple[bool, History], tuple[Any, ...]] = {}
        self._dirty = False
        self._unsaved = 0
        if disk:
            from grounding.dataset import default_cache_dir

            d = FsPath(cache_dir) if cache_dir is not None else default_cache_dir()
            self._disk_path = d / f"tutoring-language-{self.fingerprint()}.pkl"
            self._stored = self._load()
            atexit.register(self.save)

    # ------------------------------------------------------------ cache keys
    def fingerprint(self) -> str:
        """A hash of the grammar folder's files, of the source files that decide a
        realisation (:func:`key_sources`: the generator, parser and context, TTR, this
        module) and of :data:`VERSION` (a stored realisation is also parsed again when
        loaded, and dropped if its acts differ)."""
        h = hashlib.sha256(f"tutoring.language {VERSION}".encode())
        folder = FsPath(self.grammar)
        for p in sorted(folder.rglob("*")):
            if p.is_file():
                h.update(p.relative_to(folder).as_posix().encode())
                h.update(p.read_bytes())
        h.update(_sources_digest(key_sources()).encode())
        return h.hexdigest()[:16]

    def _load(self) -> dict[tuple[bool, History], tuple[Any, ...]]:
        p = self._disk_path
        if p is None or not p.exists():
            return {}
        try:
            with p.open("rb") as fh:
                data = pickle.load(fh)
            return data if isinstance(data, dict) else {}
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError,
                TypeError, ValueError):  # a damaged or stale cache is rebuilt, never trusted
            return {}

    def save(self) -> None:
        """Write the realisations to the disk cache (merged with what is there)."""
        p = self._disk_path
        if p is None or not self._dirty:
            return
        p.parent.mkdir(parents=True, exist_ok=True)
        data = self._load()
        for k, v in self._stored.items():  # the first realisation stored stays
            data.setdefault(k, v)
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=p.name, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            pickle.dump(data, fh, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, p)
        self._dirty = False
        self._unsaved = 0

    # ------------------------------------------------------------ contexts
    def root(self, cd: bool) -> DialogueContext:
        r = self._roots.get(cd)
        if r is None:
            r = self._roots[cd] = DialogueContext.new(self.grammar, participants=("T", "L"), cd=cd)
        return r

    def context(self, node: Node | None, cd: bool) -> DialogueContext:
        """The dialogue context after ``node`` (rebuilt by parsing when it came from disk)."""
        if node is None:
            return self.root(cd)
        ctx = node._ctx[0]
        if ctx is None:
            parent = self._parent(node.history, cd)
            ctx = self.context(parent, cd)
            parsed: list[str] = []
            for seg in node.segments:
                ctx = ctx.turn(node.speaker, seg)
                parsed.extend(ctx.turns[-1].acts)
            if tuple(parsed) != node.acts:
                raise LanguageError(
                    f"stale language cache: {node.text!r} now has the acts {tuple(parsed)}, "
                    f"stored {node.acts} (delete {self._disk_path})")
            node._ctx[0] = ctx
            node._books[0] = self._bookkeeping(cd, node.acts, ctx, parent)
        return ctx

    def _parent(self, history: History, cd: bool) -> Node | None:
        if len(history) <= 1:
            return None
        parent = self._nodes.get((cd, history[:-1]))
        if parent is None:  # evicted: rebuild the path
            parent = self.say(history[:-2], history[-2][0], history[-2][1], cd=cd)
        return parent

    def _bookkeeping(self, cd: bool, acts: tuple[str, ...], ctx: DialogueContext,
                     parent: Node | None) -> tuple[tuple[RecordType, ...], tuple[RecordType, ...]]:
        """(the clauses this turn established, every clause established so far)."""
        if cd:
            est = established(ctx)
            if not alpha_equivalent(combine(est), ctx.agreed()):
                raise LanguageError("the clauses established do not make up what the context "
                                    f"agrees: {combine(est)} vs {ctx.agreed()}")
            return (), est
        turn_est = established(ctx)
        before = parent.established if parent is not None else ()
        if "reject" in acts and parent is not None and parent.turn_established:
            before = before[:len(before) - len(parent.turn_established)]
        return turn_est, before + turn_est

    def node(self, history: History, cd: bool) -> Node | None:
        return self._nodes.get((cd, history)) if history else None

    # ------------------------------------------------------------ saying
    def say(self, history: History, speaker: str, move: Move, *, cd: bool) -> Node:
        """The node after ``speaker`` makes ``move`` following ``history``."""
        new = history + ((speaker, move),)
        key = (cd, new)
        hit = self._nodes.get(key)
        if hit is not None:
            self.hits += 1
            return hit
        parent = self._parent(new, cd)
        stored = self._stored.get(key)
        node = self._from_stored(new, cd, speaker, stored, parent) if stored is not None else None
        if node is None:
            self.misses += 1
            node = self._realise(new, cd, speaker, move, parent)
            self._stored[key] = (node.words, node.acts, node.segments, node.fallback, node.plan,
                                 node.lessons, node.agreed)
            self._dirty = True
            self._unsaved += 1
            if self._disk_path is not None and self._unsaved >= SAVE_EVERY:
                self.save()
        if len(self._nodes) >= self.max_nodes:
            self._nodes.clear()
        self._nodes[key] = node
        return node

    def _from_stored(self, history: History, cd: bool, speaker: str, stored: tuple[Any, ...],
                     parent: Node | None) -> Node | None:
        if len(stored) != 7:
            return None
        words, acts, segments, fallback, plan, lessons, agreed = stored
        node = Node(history, cd, speaker, words, acts, segments, fallback, plan)
        node._lessons[0] = lessons
        node._agreed[0] = agreed
        node._owner[0] = self
        return node

    def _make(self, history: History, cd: bool, speaker: str, words: tuple[str, ...],
              acts: tuple[str, ...], segments: tuple[tuple[str, ...], ...], fallback: str,
              ctx: DialogueContext, parent: Node | None,
              plan: tuple[int, tuple[str, ...]] = (0, ())) -> Node:
        node = Node(history, cd, speaker, words, acts, segments, fallback, plan)
        node._books[0] = self._bookkeeping(cd, acts, ctx, parent)
        node._ctx[0] = ctx
        node._owner[0] = self
        return node

    def _realise(self, history: History, cd: bool, speaker: str, move: Move,
                 parent: Node | None) -> Node:
        ctx0 = self.context(parent, cd)
        previous = next((m for s, m in reversed(history[:-1]) if s != speaker), None)
        options = goal_parts(move, ctx0, speaker, previous)
        reduced = exchange(history)
        start: int = 0
        hows: tuple[str, ...] = ()
        if reduced != history:
            # the words the move got in its own exchange, if they still do in this context
            small = self.say(reduced[:-1], speaker, move, cd=cd)
            for rank, option in enumerate(options):
                if len(option) != len(small.segments):
                    continue
                done = self._replay(option, small.segments, ctx0, speaker)
                if done is not None:
                    acts, ctx = done
                    fallback = small.fallback if rank == 0 else (
                        f"preferred goal not realised; used option {rank + 1}")
                    return self._make(history, cd, speaker, small.words, acts, small.segments,
                                      fallback, ctx, parent, (rank, small.plan[1]))
            # what the grammar could not realise in the exchange alone is not tried again
            start, hows = small.plan
        failures: list[str] = []
        for rank, option in enumerate(options):
            if rank < start:
                continue
            try:
                segments, acts, ctx, notes, made = self._realise_option(
                    option, ctx0, speaker, hows if rank == start else (),
                    last=rank == len(options) - 1)
            except LanguageError as exc:
                failures.append(str(exc))
                continue
            words = tuple(w for seg in segments for w in seg)
            fallback = "; ".join(
                ([f"option {rank + 1} ({failures[0][:300]})"] if rank else []) + notes)
            return self._make(history, cd, speaker, words, acts, segments, fallback, ctx, parent,
                              (rank, made))
        raise LanguageError(
            f"{speaker} cannot realise {move!r} ({'+' if cd else '-'}CD) after "
            f"{[(s, m) for s, m in history[:-1]]}: " + " | ".join(failures))

    def _replay(self, option: Sequence[Goal], segments: Sequence[tuple[str, ...]],
                ctx: DialogueContext, speaker: str
                ) -> tuple[tuple[str, ...], DialogueContext] | None:
        acts: list[str] = []
        for goal, words in zip(option, segments, strict=True):
            after = ctx.turn(speaker, words)
            if _check(goal, words, after) is not None:
                return None
            acts.extend(after.turns[-1].acts)
            ctx = after
        return tuple(acts), ctx

    def _realise_option(self, option: Sequence[Goal], ctx: DialogueContext, speaker: str,
                        hows: Sequence[str] = (), last: bool = True
                        ) -> tuple[tuple[tuple[str, ...], ...], tuple[str, ...], DialogueContext,
                                   list[str], tuple[str, ...]]:
        """Realise each goal of ``option`` in turn; a goal with ``fresh`` falls back to
        that clause generated out of context (then checked in context); ``hows``: go
        straight out of context for the parts made so in the move's own exchange. Returns
        the segments, acts, context after, the fallbacks taken and how each part was
        made."""
        segments: list[tuple[str, ...]] = []
        acts: list[str] = []
        notes: list[str] = []
        made: list[str] = []
        for i, goal in enumerate(option):
            attempts: list[tuple[str, Callable[[], Any]]] = []
            skip = i < len(hows) and hows[i] == "out of context" and goal.fresh is not None
            budget = FALLBACK_STATES if goal.fresh is not None or not last else IN_CONTEXT_STATES
            if not skip:
                attempts.append(("in context", functools.partial(
                    generate, goal.type, ctx, speaker=speaker, judge=_judge(ctx, goal, speaker),
                    max_states=budget)))
            if goal.fresh is not None:
                attempts.append(("out of context", functools.partial(
                    generate, goal.fresh, None, speaker=speaker,
                    full_sentences=goal.mode == "agreed")))
            problems: list[str] = []
            for how, attempt in attempts:
                try:
                    gen = attempt()
                except GrammarError as exc:
                    problems.append(f"no words {how} for {goal.mode} goal {goal.type}: {exc}")
                    continue
                words = tuple(w for w in gen.words if w != "<rt>")
                after = ctx.turn(speaker, words)
                problem = _check(goal, words, after)
                if problem is not None:
                    problems.append(problem)
                    continue
                if problems:
                    notes.append(f"{' '.join(words)!r} generated {how}: " + problems[0][:300])
                segments.append(words)
                acts.extend(after.turns[-1].acts)
                made.append(how)
                ctx = after
                break
            else:
                raise LanguageError(" / ".join(problems))
        return tuple(segments), tuple(acts), ctx, notes, tuple(made)


def _check(goal: Goal, words: Sequence[str], after: DialogueContext) -> str | None:
    """Why ``words`` (just parsed into ``after``) do not realise ``goal``, or None."""
    turn = after.turns[-1]
    text = " ".join(words)
    if not turn.ok:
        return f"{text!r} does not parse as a turn in context"
    read = [parse_act(a) for a in turn.acts]
    names = [n for n, _ in read]
    if not all(_has_act(names, a) for a in goal.acts):
        return f"{text!r} has the acts {turn.acts}, not {goal.acts}"
    if goal.attributes is not None:
        named = {k for n, slots in read if n in ("info", "polar", "ask") for k in slots}
        if named != goal.attributes:
            return (f"{text!r} has the acts {turn.acts}, which name {sorted(named)}, "
                    f"not {sorted(goal.attributes)}")
    if goal.mode == "agreed" and not equivalent(_agreed(after), goal.type):
        return f"{text!r} does not establish {goal.type}"
    return None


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


def _has_act(names: Sequence[str], wanted: str) -> bool:
    if wanted == "accept":
        return "accept" in names or "ack" in names
    return wanted in names


def _agreed(ctx: DialogueContext) -> RecordType:
    return ctx.agreed()


_NEVER = RecordType((Field("never", Singleton(E, Const("never"))),))


def _judge(ctx: DialogueContext, goal: Goal, speaker: str) -> Callable[[Any], Type | None]:
    """What the generator compares with the goal after some words from ``ctx``: what the
    context then agrees, or the content of the clauses the words add (a question's must
    be a closed question)."""
    base = ctx if ctx.cd else attrs.evolve(ctx, state=ctx.parser.start())
    if goal.mode == "agreed":
        # as ``ctx.turn(speaker, words)`` takes the words: the turn released, -CD full
        # sentences only (a clause left unreleased is not yet agreed)
        return context_judge(ctx, speaker)
    before = set(base._trees(base.state))

    def turn(st: Any) -> Type:
        c2 = attrs.evolve(base, state=st)
        new = [c for c in c2.clauses() if c.tree not in before]
        if not new or new[-1].question != goal.question or (goal.question and not new[-1].closed):
            return _NEVER
        sem = [c.semantics for c in new if isinstance(c.semantics, RecordType)]
        return combine(sem) if sem else _NEVER

    return turn


_DEFAULT: dict[str, Language] = {}


def default_language(disk: bool | None = None) -> Language:
    """The shared :class:`Language` of this process (disk cache on unless
    ``$DSTTR_LANGUAGE_DISK`` is ``0``)."""
    lang = _DEFAULT.get("lang")
    if lang is None:
        use_disk = disk if disk is not None else os.environ.get("DSTTR_LANGUAGE_DISK", "1") != "0"
        lang = _DEFAULT["lang"] = Language(disk=use_disk)
    return lang
