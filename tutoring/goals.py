"""Goal record types built from moves by TTR operations on the dialogue context: a
statement, a polar or wh-question, "i don't know", a particle, an answer (the open
question merged with the value, its question field removed: QA by unification), and the
goals of one move in a context, best first (:func:`goal_parts`).

Goals come in two modes. An *informative* goal ("agreed") is the record type the dialogue
should have established after the move (:meth:`DialogueContext.agreed`): an answer is the
open question's record type with its wh-variable merged with the value (made manifest, or
restricted by the shape noun) and its question field removed; a confirmation of a polar
question is the question without its ``question(e)`` field; a rejection adds ``neg(e)``;
a correction withdraws the rejected statement. A *turn* goal is the content of the
clauses the turn itself adds (questions, which establish nothing, and dialogue
particles).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import DialogueContext, combine
from ttr.merge import merge
from ttr.relabel import relabel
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
from tutoring.categories import Kind, folder_wording
from tutoring.moves import (
    Accept,
    Ask,
    Check,
    Correct,
    DontKnow,
    LanguageError,
    Move,
    Next,
    Reject,
    Tell,
    Values,
    act_names,
)

__all__ = [
    "Goal",
    "answer",
    "copula",
    "dont_know",
    "established",
    "goal_parts",
    "negated",
    "not_knowing",
    "particle",
    "polar",
    "statement",
    "value_type",
    "wh_question",
]

ES = BasicType("es")
Wording = Mapping[str, Kind]
"""How each category's values are worded (:func:`tutoring.categories.wording`)."""


def _f(label: str, t: Type) -> Field:
    return Field(label, t)


def _p(pred: str, *args: str) -> PType:
    return PType(pred, tuple(Path.of(a) for a in args))


def copula(fields: Sequence[Field], subj: str, obj: str) -> RecordType:
    """A copula clause "S is O" in the grammar's conventions: ``fields`` (the subject's
    and the object's), then the equality event ``e==eq`` with its tense, subject ``subj``
    and object ``obj``.

    >>> print(copula([_f("xs", Singleton(E, Const("this"))), _f("o", E)], "xs", "o"))
    [xs==this : e|o : e|e==eq : es|head==e : es|pt==pres(e) : t|ps==subj(e, xs) : t|po==obj(e, o) : t]
    """
    return RecordType(tuple(fields) + (
        _f("e", Singleton(ES, Const("eq"))),
        _f("head", Singleton(ES, Path.of("e"))),
        _f("pt", _p("pres", "e")),
        _f("ps", _p("subj", "e", subj)),
        _f("po", _p("obj", "e", obj)),
    ))


def _this_is(obj: str, fields: Sequence[Field]) -> RecordType:
    """"this is O": the object's fields, then ``this`` and the equality event."""
    return copula((*fields, _f("xs", Singleton(E, Const("this")))), "xs", obj)


def value_type(values: Values, obj: str = "o", wording: Wording | None = None) -> RecordType:
    """What the values say of the individual ``obj``, each category worded by
    ``wording`` (default: the default grammar folder's,
    :func:`tutoring.categories.folder_wording`): one adjective-like value alone is the
    manifest value of its class (``o==red : e|color(o)``, "red"), a noun-like value the
    noun's predication (``square(o) : cn|shape(pred)``, "a square"), adjective-like
    values with a noun attributive ("a red square"). At most one noun-like value.

    >>> print(value_type((("color", "red"),)))
    [o==red : e|pc==color(o) : t]
    >>> print(value_type((("material", "wooden"), ("shape", "ball")), wording={"material": "adjective", "shape": "noun"}))
    [o : e|pn==ball(o) : cn|psh==shape(pn) : t|pr==wooden(o) : t|pc==material(pr) : t]
    """
    kinds = wording if wording is not None else folder_wording(DEFAULT_GRAMMAR)
    unknown = [a for a, _ in values if a not in kinds]
    if unknown:
        raise LanguageError(f"no wording for the categories {unknown} (not in the lexicon)")
    nouns = [(a, v) for a, v in values if kinds[a] == "noun"]
    adjectives = [(a, v) for a, v in values if kinds[a] == "adjective"]
    if len(nouns) > 1:
        raise LanguageError(f"more than one noun-like value cannot be worded: {nouns}")
    if not nouns and len(adjectives) == 1:
        ((a, v),) = adjectives
        return RecordType((_f(obj, Singleton(E, Const(v))), _f("pc", _p(a, obj))))
    fields: list[Field] = [_f(obj, E)]
    for a, v in nouns:
        fields += [_f("pn", Singleton(CN, Apply(v, (Path.of(obj),)))), _f("psh", _p(a, "pn"))]
    for i, (a, v) in enumerate(adjectives):
        n = str(i) if i else ""
        fields += [_f(f"pr{n}", _p(v, obj)), _f(f"pc{n}", _p(a, f"pr{n}"))]
    return RecordType(tuple(fields))


def statement(values: Values, wording: Wording | None = None) -> RecordType:
    """"this is a red square" / "this is red"."""
    return _this_is("o", value_type(values, wording=wording).fields)


def polar(values: Values, wording: Wording | None = None) -> RecordType:
    """"is this red ?": the statement with ``question(e)``."""
    return RecordType(statement(values, wording).fields + (_f("pq", _p("question", "e")),))


def negated(rt: RecordType) -> RecordType:
    """``rt`` without its polar ``question(e)`` field, with ``neg(e)``: "no"."""
    return RecordType(_without_question(rt).fields + (_f("pneg", _p("neg", _event(rt))),))


def wh_question(attributes: Sequence[str]) -> RecordType:
    """"what colour is this ?" (one attribute) or "what is this ?" (both)."""
    fields = [_f("pq", _p("question", "o")), _f("o", E)]
    if len(attributes) == 1:
        fields += [_f("pa", Singleton(CN, Apply(attributes[0], (Path.of("o"),)))),
                   _f("pat", _p("attr", "pa"))]
    return _this_is("o", fields)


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


def answer(question: RecordType, values: Values, wording: Wording | None = None) -> RecordType:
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
    value = value_type(values, obj=wh, wording=wording)
    value = _apart(value, question, keep=wh)
    out = merge(remove(question, {q.label}), value)
    assert isinstance(out, RecordType)
    return out


def _apart(rt: RecordType, other: RecordType, keep: str) -> RecordType:
    """``rt`` with its labels other than ``keep`` renamed away from ``other``'s."""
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
        if not c.closed and not c.complete:
            continue
        if c.particle_only:
            if "reject" in act_names(c.acts) and out:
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
               previous: Move | None, wording: Wording | None = None) -> list[list[Goal]]:
    """The realisations of ``move`` in ``ctx``, best first; each a list of goals said in
    one turn one after the other. ``previous``: the other speaker's last move (what an
    :class:`Accept`, :class:`Reject` or :class:`Correct` responds to); ``wording``: how
    each category is worded (:func:`value_type`)."""
    stated_as, asked_as, answered_as = _worded(wording)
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
            check = Goal(asked_as(values), "turn", ("polar",), question=True,
                         attributes=_attrs(values), fresh=asked_as(values))
            wh = _open_wh(base) if ctx.cd else None
            if wh is None:
                return [[check]]
            # a hedged answer ("a square ?"): the answer, asked
            hedge = answered_as(wh, values)
            hedge = RecordType(hedge.fields + (_f(_fresh_label("pq", set(hedge.labels)),
                                                  _p("question", _event(hedge))),))
            return [[Goal(hedge, "turn", ("polar",), question=True, attributes=_attrs(values))],
                    [check]]
        case Tell(values=values):
            said = agreed([stated_as(values)])
            stated = Goal(said, "agreed", ("info",), attributes=_attrs(values),
                          fresh=stated_as(values))
            wh = _open_wh(base) if ctx.cd else None
            if wh is None:
                return [[stated]]
            return [[Goal(agreed([answered_as(wh, values)]), "agreed", ("info",),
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
                q = _last_question(base) or asked_as(proposed)
                done = agreed([_without_question(q)])
                return [[Goal(done, "agreed", ("accept",))],
                        [Goal(done, "agreed", ("info",), attributes=_attrs(proposed),
                              fresh=stated_as(proposed))]]
            if ctx.cd:
                return [[Goal(particle("yes"), "turn", ("accept",), fresh=particle("yes"))]]
            said = agreed([stated_as(proposed)])
            return [[Goal(said, "agreed", ("info",), attributes=_attrs(proposed),
                          fresh=stated_as(proposed))]]
        case Reject():
            proposed = _proposed(previous)
            q = (_last_question(base) if ctx.cd else None) or asked_as(proposed)
            refused = agreed([negated(q)])
            return [[Goal(refused, "agreed", ("reject",), fresh=negated(asked_as(proposed)))]]
        case Correct(values=values):
            true = stated_as(values)
            a = _attrs(values)
            no = Goal(particle("no"), "turn", ("reject",), fresh=particle("no"))
            if not ctx.cd:  # a fresh clause per turn; the particle marks the rejection
                return [[no, Goal(true, "agreed", ("info",), attributes=a, fresh=true)]]
            if isinstance(previous, Tell) and parts:
                # the grammar reads "no" after a statement as its negation
                dones = [agreed([negated(parts[-1]), true], drop_last=True),
                         agreed([true], drop_last=True)]
            else:
                q = _last_question(base) or asked_as(_proposed(previous))
                dones = [agreed([negated(q), true])]
            return [[Goal(d, "agreed", ("reject", "info"), attributes=a)] for d in dones] + \
                [[no, Goal(d, "agreed", ("info",), attributes=a, fresh=true)] for d in dones]
        case _:
            raise LanguageError(f"not a move: {move!r}")


def _worded(wording: Wording | None) -> tuple[Any, Any, Any]:
    """:func:`statement`, :func:`polar` and :func:`answer` with ``wording``."""
    return (lambda v: statement(v, wording), lambda v: polar(v, wording),
            lambda q, v: answer(q, v, wording))


def _attrs(values: Values) -> frozenset[str]:
    return frozenset(a for a, _ in values)


def _proposed(previous: Move | None) -> Values:
    match previous:
        case Check(values=v) | Tell(values=v):
            return v
        case _:
            raise LanguageError(f"nothing proposed to respond to (previous move {previous!r})")
