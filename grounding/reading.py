"""A DS parse in predicative form: the grammar's copula and deixis rewritten at the TTR level.

**The grammar's copula, read predicatively.** ``lexicon/english`` states "this is a red
square" as an equality event between two individuals, ``x1==this : e|e1==eq : es|
subj(e1, x1)|obj(e1, x2)`` with ``x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|
p4==red(x2) : t|p5==color(p4) : t``. Grounding does not import the grammar; it knows the
shape of its record types (``lexicon/english/README.md``) and :func:`predicative`
rewrites them, at the TTR level, into the form scenes are described in:

1. deixis: ``x==this : e`` / ``x==that : e`` becomes the object in focus, and so does an
   individual ``x : e`` with ``here(x)`` / ``there(x)`` ("this object");
2. a ``cn`` predicate over an individual is read as a ptype: ``pred1==square(x2) : cn``
   becomes the ptype field ``pred1==square(x2) : t`` (being a square is a property of
   ``x2``, as being red is), and ``pred1==color(x1) : cn`` of an attribute noun becomes
   ``pred1==color(x1) : t`` (``x1`` is a colour);
3. an ``eq`` event with ``subj(e, s)`` and ``obj(e, o)`` is the relation
   ``eq(s, o) : t`` (under the ``subj`` field's label); the event's own fields (``e==eq :
   es``, ``head==e``, tense, ``subj``, ``obj``, ``question(e)``, ``neg(e)``) go. The
   event cannot stay: DyLan's ``e==eq : es`` makes every copula event the same value
   ``eq``, so two clauses of a scene would share their roles;
4. ``eq(s, o)`` identifies ``s`` and ``o``: if ``o`` is an individual described by a noun
   phrase (``a red square``) its label is replaced by ``s`` everywhere; if ``o`` is a named
   attribute value ``o==red : e|p==color(o) : t`` ("this is red") the value becomes the
   property of the subject, ``o==red(s) : t|p==color(o) : t``, the adjective's form; a
   questioned ``o`` ("what colour is this?") keeps ``eq(s, o)``, since its value is what is
   asked;
5. ``neg(e)`` on a rewritten event marks the reading negated, ``question(e)`` polar; the
   utterance's bookkeeping (``class``, ``attr``, ``def``, ``here``, ``there``, tense
   ``pres`` / ``past``) is set aside (``question(x)`` of a wh-variable is kept, and set
   aside by :func:`answer`).

So "this is a red square" with ``o1`` in focus reads ``[pred1==square(x1) : t|
p6==shape(pred1) : t|p4==red(x1) : t|p5==color(p4) : t|x1==o1 : e]``, whose atomic types
are ``red(o1)`` and ``square(o1)``; "is this red?" reads ``[x2==red(x1) : t|
p4==color(x2) : t|x1==o1 : e]`` and holds iff the scene has it; "what colour is this?"
reads ``[p5==question(x1) : t|x1 : e|pred1==color(x1) : t|x2==o1 : e|p3==eq(x2, x1) : t]``,
which unifies only with the scene's value clause of a colour of ``o1``, and the answer is
that clause's value.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence

import attrs

from grounding.errors import GroundingError
from ttr.types import CN, ES, Apply, Const, E, Field, Path, PType, RecordType, Singleton, Term, Type

__all__ = [
    "BOOKKEEPING",
    "DEIXIS",
    "EQ",
    "LOCATIVE",
    "QUESTION",
    "Reading",
    "follow_aliases",
    "predicative",
    "rename_paths",
    "substitute_constants",
]

DEIXIS = ("this", "that")
"""Constants that denote the object in focus (bound by :func:`answer`'s ``focus``)."""
QUESTION = "question"
"""DyLan's marker of a wh-question's variable: ``question(pred1)``."""
LOCATIVE = frozenset({"here", "there"})
"""``lexicon/english``'s demonstrative determiners: ``this object`` is ``x : e|def(x)|here(x)``."""
BOOKKEEPING = frozenset({QUESTION, "class", "attr", "def", "pres", "past"}) | LOCATIVE
"""The question's fields that are about the utterance, not the scene: set aside."""
EQ = "eq"
"""``lexicon/english``'s copula event: ``e==eq : es`` with ``subj(e, s)`` and ``obj(e, o)``."""
_SUBJ, _OBJ, _NEG = "subj", "obj", "neg"


@attrs.frozen
class Reading:
    """A record type in predicative form (:func:`predicative`).

    ``record_type``: the rewritten record type, bookkeeping set aside (``question(l)`` on a
    wh-variable kept); ``asked``: those questioned labels (a wh-question's variables);
    ``polar``: a clause was questioned (``question(e)`` on an event); ``negated``: a
    rewritten copula carried ``neg(e)`` ("this is not red").
    """

    record_type: RecordType
    asked: tuple[str, ...]
    polar: bool
    negated: bool


def _arg_label(t: Term) -> str | None:
    return t.labels[0] if isinstance(t, Path) and len(t.labels) == 1 else None


def _unary_over(f: Field, preds: frozenset[str] | None = None) -> str | None:
    """The label a unary ptype field is about (``here(x)`` -> ``x``)."""
    if isinstance(f.type, PType) and len(f.type.args) == 1 and (preds is None or f.type.pred in preds):
        return _arg_label(f.type.args[0])
    return None


def _reads_event(f: Field, event: str) -> bool:
    """``f`` is one of the event's own fields: ``pres(e)``, ``subj(e, x)``, ``head==e``."""
    match f.type:
        case PType(_, args):
            return bool(args) and _arg_label(args[0]) == event
        case Singleton(_, Path(labels)):
            return labels == (event,)
        case _:
            return False


def rename_paths(ty: Type, alias: Mapping[str, str]) -> Type:
    match ty:
        case Singleton(base, value):
            return Singleton(base, _rename_term(value, alias))
        case PType(pred, args):
            return PType(pred, tuple(_rename_term(a, alias) for a in args))
        case _:
            return ty


def predicative(rt: RecordType, *, focus: Hashable | None = None) -> Reading:
    """``rt`` (a DS parse) in predicative form, with ``this`` bound to ``focus``: the
    rewrite of ``lexicon/english``'s copula and deixis described in the module docstring.

    Record types without ``eq`` events or ``cn`` predicates over individuals (DyLan 2016's
    attribute-learning form, ``style="ptype"`` scenes) only lose their bookkeeping.

    Law (``test_predicative_form_is_idempotent``): rewriting the predicative form again
    changes nothing.

    >>> from ttr import parse
    >>> r = predicative(parse("[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==red(x2) : t|"
    ...     "p5==color(p4) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
    ...     "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]"), focus="o1")
    >>> print(r.record_type)
    [pred1==square(x1) : t|p6==shape(pred1) : t|p4==red(x1) : t|p5==color(p4) : t|x1==o1 : e]
    >>> r.polar, r.negated
    (False, False)
    """
    if not isinstance(rt, RecordType):
        raise GroundingError(f"a reading needs a record type, got {type(rt).__name__}")
    q = rt
    if focus is not None:
        q = substitute_constants(q, {d: str(focus) for d in DEIXIS})  # type: ignore[assignment]
        assert isinstance(q, RecordType)
    fields = list(q.fields)
    questioned = _questioned(fields)
    if focus is not None:
        fields = _located_is_focus(fields, focus)
    fields = _nouns_as_properties(fields)
    fields, negated, polar = _copulas_as_relations(fields, questioned)
    fields, alias = _identify_copula_sides(fields, questioned)
    out = RecordType(tuple(
        f for f in fields
        if not (isinstance(f.type, PType) and f.type.pred in BOOKKEEPING - {QUESTION})))
    asked = tuple(dict.fromkeys(alias.get(q_, q_) for q_ in questioned if alias.get(q_, q_) in out))
    polar = polar or any(_is_event(out.get(label)) for label in asked)
    return Reading(out, tuple(a for a in asked if not _is_event(out.get(a))), polar, negated)


def _questioned(fields: Sequence[Field]) -> list[str]:
    """The labels the question fields ask about (``question(x1)``, ``question(e1)``)."""
    return list(dict.fromkeys(
        label for f in fields
        if isinstance(f.type, PType) and f.type.pred == QUESTION
        for label in (_arg_label(a) for a in f.type.args) if label is not None
    ))


def _located_is_focus(fields: Sequence[Field], focus: Hashable) -> list[Field]:
    """Step 1: "this object", an unrestricted individual with ``here(x)`` / ``there(x)``,
    is the object in focus."""
    located = {_unary_over(f, LOCATIVE) for f in fields} - {None}
    return [Field(f.label, Singleton(E, Const(str(focus))))
            if f.label in located and f.type == E else f for f in fields]


def _nouns_as_properties(fields: Sequence[Field]) -> list[Field]:
    """Step 2: a ``cn`` predicate over an individual is a property of it."""
    return [Field(f.label, PType(f.type.value.functor, f.type.value.args))
            if isinstance(f.type, Singleton) and f.type.base == CN
            and isinstance(f.type.value, Apply) else f for f in fields]


def _roles(fields: Sequence[Field], event: str, index: Mapping[str, Type]
           ) -> dict[str, tuple[str, str]]:
    """The event's ``subj`` and ``obj`` fields: role -> (field label, the role's label)."""
    roles: dict[str, tuple[str, str]] = {}
    for f in fields:
        if isinstance(f.type, PType) and f.type.pred in (_SUBJ, _OBJ) and len(f.type.args) == 2:
            a, b = (_arg_label(x) for x in f.type.args)
            if a == event and b is not None and b in index:
                roles.setdefault(f.type.pred, (f.label, b))
    return roles


def _copulas_as_relations(fields: Sequence[Field], questioned: Sequence[str]
                          ) -> tuple[list[Field], bool, bool]:
    """Step 3: a copula event is the relation ``eq(s, o)`` between its subject and its
    object, under the ``subj`` field's label; the event's own fields go. Returns the
    fields and whether a rewritten event was negated and whether one was questioned."""
    index = {f.label: f.type for f in fields}
    drop: set[str] = set()
    replace: dict[str, Type] = {}
    negated = polar = False
    for event in [f.label for f in fields if f.type == Singleton(ES, Const(EQ))]:
        roles = _roles(fields, event, index)
        if _SUBJ not in roles or _OBJ not in roles or roles[_SUBJ][1] == roles[_OBJ][1]:
            continue  # not a copula clause we can read: kept as it is
        (where, s), (_, o) = roles[_SUBJ], roles[_OBJ]
        own = {f.label for f in fields if _reads_event(f, event)} | {event}
        negated = negated or any(
            isinstance(f.type, PType) and f.type.pred == _NEG for f in fields if f.label in own)
        polar = polar or event in questioned
        drop |= own - {where}
        replace[where] = PType(EQ, (Path.of(s), Path.of(o)))
    kept = [Field(f.label, replace.get(f.label, f.type)) for f in fields if f.label not in drop]
    return kept, negated, polar


def _identify_copula_sides(fields: Sequence[Field], questioned: Sequence[str]
                           ) -> tuple[list[Field], dict[str, str]]:
    """Step 4: ``eq(s, o)`` identifies its sides unless ``o`` is what a wh-question asks
    for: an individual ``o`` described by a noun phrase becomes ``s`` everywhere, a named
    value ``o==red : e`` becomes the property ``o==red(s) : t``. Returns the fields and
    the aliases (``o`` -> ``s``, chains followed)."""
    index = {f.label: f.type for f in fields}
    drop: set[str] = set()
    replace: dict[str, Type] = {}
    alias: dict[str, str] = {}
    for f in fields:
        if not (isinstance(f.type, PType) and f.type.pred == EQ and len(f.type.args) == 2):
            continue
        s_, o_ = (_arg_label(x) for x in f.type.args)
        if s_ is None or o_ is None or s_ == o_ or s_ not in index or o_ not in index:
            continue
        o_type = index[o_]
        if o_ in questioned or o_ in alias or o_ in replace:
            continue
        if isinstance(o_type, Singleton) and o_type.base == E and isinstance(o_type.value, Const):
            replace[o_] = PType(o_type.value.name, (Path.of(s_),))  # "this is red"
        elif o_type == E:
            alias[o_] = s_  # "this is a red square"
            drop.add(o_)
        else:
            continue
        drop.add(f.label)
    alias = follow_aliases(alias)
    kept = [Field(f.label, rename_paths(replace.get(f.label, f.type), alias))
            for f in fields if f.label not in drop]
    return kept, alias


def follow_aliases(alias: Mapping[str, str]) -> dict[str, str]:
    """Aliases with chains followed (``x3 -> x2``, ``x2 -> x1``: ``x3 -> x1``)."""
    out = dict(alias)
    for k in list(out):
        seen = {k}
        while out[k] in out and out[out[k]] not in seen:
            seen.add(out[k])
            out[k] = out[out[k]]
    return out


def _is_event(t: Type | None) -> bool:
    return t == ES or (isinstance(t, Singleton) and t.base == ES)


def _subst_term(t: Term, consts: Mapping[str, str]) -> Term:
    match t:
        case Const(name) if name in consts:
            return Const(consts[name])
        case Apply(functor, args):
            return Apply(functor, tuple(_subst_term(a, consts) for a in args))
        case _:
            return t


def substitute_constants(ty: Type, consts: Mapping[str, str]) -> Type:
    match ty:
        case Singleton(base, value):
            return Singleton(substitute_constants(base, consts), _subst_term(value, consts))
        case PType(pred, args):
            return PType(pred, tuple(_subst_term(a, consts) for a in args))
        case RecordType():
            return RecordType(tuple(Field(f.label, substitute_constants(f.type, consts)) for f in ty.fields))
        case _:
            return ty


def _rename_term(t: Term, alias: Mapping[str, str]) -> Term:
    match t:
        case Path(labels) if labels[0] in alias:
            return Path((alias[labels[0]],) + labels[1:])
        case Apply(functor, args):
            return Apply(functor, tuple(_rename_term(a, alias) for a in args))
        case _:
            return t
