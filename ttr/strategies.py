"""Hypothesis strategies for record types, and for pairs that stand in a relation.

Install with ``pip install 'dsttr[hypothesis]'``. Random pairs of record types are almost
never subtypes of each other, so a law of the form ``a <= b implies ...`` tested on them
alone passes vacuously; random pairs are still needed, because they are what finds the
shapes nobody thought of (a nested record type whose label captures a path of the other
side, say). So there are both:

- :func:`record_types` - record types with basic, manifest (``x==o1 : e``), dependent
  manifest (``head==x : e``), ptype (``p==red(x) : t``) and nested record-type fields,
  whose dependent fields read labels in scope (of their own or an enclosing record type);
- :func:`subtypes_of` narrows a record type (adds fields, makes fields manifest, narrows
  nested ones), :func:`supertypes_of` widens it (drops fields nothing reads, drops
  manifest values, widens ptype fields to ``t``, widens nested ones), :func:`equivalents_of` rewrites it into an
  equivalent one, :func:`relabelled` renames its top-level labels one-to-one
  (:func:`relabellings` also gives the mapping);
- :func:`independent_pairs` - two record types drawn independently from one label pool
  (so they share labels, nested ones too); :func:`related_pairs` - a record type and a
  subtype, supertype, equivalent or relabelling of it; :func:`pairs` - either.

A user's own law test, say that merging a subtype in changes nothing up to equivalence:

>>> from hypothesis import given, settings
>>> from ttr import is_subtype, merge
>>> from ttr.subtype import is_equivalent
>>> @settings(max_examples=25, database=None)
... @given(st.data())
... def test_merge_with_a_supertype_changes_nothing(data):
...     a = data.draw(record_types(max_depth=2))
...     b = data.draw(supertypes_of(a))
...     assert is_subtype(a, b)              # the antecedent, by construction
...     assert is_equivalent(merge(b, a), a)
>>> test_merge_with_a_supertype_changes_nothing()

and one over independent pairs, which need no antecedent:

>>> from ttr import meet
>>> @settings(max_examples=25, database=None)
... @given(independent_pairs())
... def test_meet_is_below_both(pair):
...     a, b = pair
...     assert is_subtype(meet(a, b), a) and is_subtype(meet(a, b), b)
>>> test_meet_is_below_both()
"""

from __future__ import annotations

from collections.abc import Mapping

try:
    from hypothesis import strategies as st
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        "ttr.strategies needs Hypothesis: pip install 'dsttr[hypothesis]' "
        "(or pip install hypothesis)"
    ) from exc

from ttr.canonical import path_heads
from ttr.relabel import names
from ttr.types import (
    Apply,
    BasicType,
    Const,
    Field,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = [
    "BASIC_TYPES",
    "CONSTS",
    "LABELS",
    "PREDICATES",
    "equivalents_of",
    "independent_pairs",
    "pairs",
    "record_types",
    "relabelled",
    "relabellings",
    "related_pairs",
    "subtypes_of",
    "supertypes_of",
]

LABELS: tuple[str, ...] = ("x", "y", "z", "head", "p", "q", "r", "s")
"""The label pool: small, so that independently drawn record types share labels."""
BASIC_TYPES: tuple[BasicType, ...] = tuple(BasicType(n) for n in ("e", "t", "es", "cn"))
CONSTS: tuple[Const, ...] = tuple(Const(n) for n in ("john", "mary", "o1", "o2"))
PREDICATES: tuple[tuple[str, int], ...] = (("red", 1), ("man", 1), ("square", 1), ("near", 2))

_basic = st.sampled_from(BASIC_TYPES)
_const = st.sampled_from(CONSTS)


@st.composite
def _field_type(draw: st.DrawFn, earlier: tuple[str, ...], depth: int) -> Type:
    """A field type that may depend on the ``earlier`` labels in scope."""
    kinds = ["basic", "manifest"]
    if earlier:
        kinds += ["dependent", "ptype", "ptype"]
    if depth > 0:
        kinds.append("record")
    kind = draw(st.sampled_from(kinds))
    if kind == "basic":
        return draw(_basic)
    if kind == "manifest":
        value: Term = draw(_const)
        if draw(st.integers(0, 5)) == 0:
            value = Apply("shape", (draw(_const),))
        return Singleton(draw(_basic), value)
    if kind == "dependent":
        return Singleton(draw(_basic), Path((draw(st.sampled_from(earlier)),)))
    if kind == "ptype":
        pred, arity = draw(st.sampled_from(PREDICATES))
        args = tuple(Path((draw(st.sampled_from(earlier)),)) for _ in range(arity))
        return PType(pred, args)
    return draw(record_types(max_fields=3, max_depth=depth - 1, outer=earlier))


@st.composite
def record_types(
    draw: st.DrawFn,
    max_fields: int = 6,
    max_depth: int = 1,
    outer: tuple[str, ...] = (),
    min_fields: int = 0,
) -> RecordType:
    """Record types of up to ``max_fields`` fields, nested up to ``max_depth`` deep.

    Dependent fields only read labels in scope: defined earlier in this record type or,
    for nested ones, in an enclosing one (``outer``) that this one does not shadow.
    """
    labels = draw(
        st.lists(st.sampled_from(LABELS), min_size=min_fields, max_size=max_fields, unique=True)
    )
    fields: list[Field] = []
    # an outer label this record type also has is shadowed here (lexical scoping)
    visible = tuple(x for x in outer if x not in labels)
    for label in labels:
        scope = visible + tuple(f.label for f in fields)
        fields.append(Field(label, draw(_field_type(scope, max_depth))))
    return RecordType(tuple(fields))


# ------------------------------------------------------------------------ related types


def _fresh(used: frozenset[str] | set[str], stem: str = "n") -> str:
    i = 0
    while f"{stem}{i}" in used:
        i += 1
    return f"{stem}{i}"


@st.composite
def subtypes_of(draw: st.DrawFn, t: RecordType, steps: int = 3) -> RecordType:
    """A record type below ``t``: fields added, fields made manifest, nested records narrowed."""
    fields = list(t.fields)
    for _ in range(draw(st.integers(0, steps))):
        op = draw(st.sampled_from(["add", "manifest", "nested"]))
        if op == "add":
            label = _fresh(names(RecordType(tuple(fields))))
            scope = tuple(f.label for f in fields)
            fields.append(Field(label, draw(_field_type(scope, 0))))
        elif op == "manifest":
            plain = [i for i, f in enumerate(fields) if isinstance(f.type, BasicType)]
            if plain:
                i = draw(st.sampled_from(plain))
                f = fields[i]
                fields[i] = Field(f.label, Singleton(f.type, draw(_const)))
        else:
            nested = [i for i, f in enumerate(fields) if isinstance(f.type, RecordType)]
            if nested:
                i = draw(st.sampled_from(nested))
                f = fields[i]
                assert isinstance(f.type, RecordType)
                fields[i] = Field(f.label, _nested_safe(draw(subtypes_of(f.type, steps=2)), f.type))
    return RecordType(tuple(fields))


def _nested_safe(narrowed: RecordType, original: RecordType) -> RecordType:
    """Drop added nested fields whose label would capture a path that read outward."""
    reads = path_heads(original)
    keep = [f for f in narrowed.fields if f.label in original or f.label not in reads]
    return RecordType(tuple(keep))


@st.composite
def supertypes_of(draw: st.DrawFn, t: RecordType, steps: int = 3) -> RecordType:
    """A record type above ``t``: fields nothing depends on dropped, manifest values
    dropped, ptype fields widened to ``t`` (DyLan's ``p==man(x) : t <= p : t``), nested
    records widened."""
    fields = list(t.fields)
    for _ in range(draw(st.integers(0, steps))):
        op = draw(st.sampled_from(["drop", "unmanifest", "proposition", "nested"]))
        if op == "proposition":  # DyLan's rule: a ptype field is a field of type t
            ptypes = [i for i, f in enumerate(fields) if isinstance(f.type, PType)]
            if ptypes:
                i = draw(st.sampled_from(ptypes))
                fields[i] = Field(fields[i].label, BasicType("t"))
        elif op == "drop":
            needed: set[str] = set()
            for f in fields:
                needed |= path_heads(f.type)
            droppable = [i for i, f in enumerate(fields) if f.label not in needed]
            if droppable:
                del fields[draw(st.sampled_from(droppable))]
        elif op == "unmanifest":
            manifest = [i for i, f in enumerate(fields) if isinstance(f.type, Singleton)]
            if manifest:
                i = draw(st.sampled_from(manifest))
                f = fields[i]
                assert isinstance(f.type, Singleton)
                fields[i] = Field(f.label, f.type.base)
        else:
            nested = [i for i, f in enumerate(fields) if isinstance(f.type, RecordType)]
            if nested:
                i = draw(st.sampled_from(nested))
                f = fields[i]
                assert isinstance(f.type, RecordType)
                fields[i] = Field(f.label, draw(supertypes_of(f.type, steps=2)))
    return RecordType(tuple(fields))


# ------------------------------------------------------------------------- relabelling


def _rename_term(term: Term, mapping: Mapping[str, str], bound: frozenset[str]) -> Term:
    match term:
        case Path(labels):
            head = labels[0]
            if head in mapping and head not in bound:
                return Path((mapping[head],) + labels[1:])
            return term
        case Apply(functor, args):
            return Apply(functor, tuple(_rename_term(a, mapping, bound) for a in args))
        case _:
            return term


def _rename_type(t: Type, mapping: Mapping[str, str], bound: frozenset[str]) -> Type:
    if isinstance(t, PType):
        return PType(t.pred, tuple(_rename_term(a, mapping, bound) for a in t.args))
    if isinstance(t, Singleton):
        return Singleton(
            _rename_type(t.base, mapping, bound), _rename_term(t.value, mapping, bound)
        )
    if isinstance(t, RecordType):
        inner = bound | frozenset(t.labels)
        return RecordType(tuple(Field(f.label, _rename_type(f.type, mapping, inner)) for f in t))
    return t


def _nested_fields(t: Type) -> list[Field]:
    if not isinstance(t, RecordType):
        return []
    out = list(t.fields)
    for f in t:
        out += _nested_fields(f.type)
    return out


@st.composite
def relabellings(draw: st.DrawFn, t: RecordType) -> tuple[RecordType, dict[str, str]]:
    """``(t relabelled, mapping)``: a one-to-one renaming of ``t``'s top-level labels
    (paths follow it; the new labels avoid every nested label, so nothing is captured)."""
    labels = list(t.labels)
    nested = {g.label for f in t for g in _nested_fields(f.type)}
    pool = [f"l{i}" for i in range(len(labels) + 4)] + [x for x in LABELS if x not in nested]
    targets = draw(st.permutations(pool))[: len(labels)]
    mapping = dict(zip(labels, targets, strict=True))
    renamed = RecordType(
        tuple(
            Field(mapping.get(f.label, f.label), _rename_type(f.type, mapping, frozenset()))
            for f in t
        )
    )
    return renamed, mapping


@st.composite
def relabelled(draw: st.DrawFn, t: RecordType) -> RecordType:
    """``t`` with its top-level labels renamed one-to-one (paths follow the renaming)."""
    return draw(relabellings(t))[0]


# ------------------------------------------------------------------ equivalent variants


def _const_targets(t: RecordType) -> dict[str, Term]:
    """Top-level labels whose manifest chain ends in a constant, with that constant."""
    out: dict[str, Term] = {}
    for _ in range(len(t.fields) + 1):
        for f in t:
            if isinstance(f.type, Singleton) and f.label not in out:
                v = f.type.value
                if isinstance(v, (Const, Apply)) and not path_heads(v):
                    out[f.label] = v
                elif isinstance(v, Path) and len(v.labels) == 1 and v.labels[0] in out:
                    out[f.label] = out[v.labels[0]]
    return out


@st.composite
def equivalents_of(draw: st.DrawFn, t: RecordType) -> RecordType:
    """A record type equivalent to ``t`` (mutual subtypes) but usually not equal: manifest
    paths and ptype arguments that lead to a constant are replaced by the constant; the
    field order is shuffled."""
    consts = _const_targets(t)
    fields = []
    for f in t:
        ty = f.type
        if isinstance(ty, Singleton) and isinstance(ty.value, Path) and f.label in consts:
            if draw(st.booleans()):
                ty = Singleton(ty.base, consts[f.label])
        elif isinstance(ty, PType) and draw(st.booleans()):
            ty = PType(
                ty.pred,
                tuple(
                    consts[a.labels[0]]
                    if isinstance(a, Path) and len(a.labels) == 1 and a.labels[0] in consts
                    else a
                    for a in ty.args
                ),
            )
        fields.append(Field(f.label, ty))
    return RecordType(tuple(draw(st.permutations(fields))))


# ------------------------------------------------------------------------------ pairs


def independent_pairs(
    max_fields: int = 5, max_depth: int = 2
) -> st.SearchStrategy[tuple[RecordType, RecordType]]:
    """Two record types drawn independently (from one small label pool, so they overlap,
    nested record types included)."""
    one = record_types(max_fields=max_fields, max_depth=max_depth)
    return st.tuples(one, one)


@st.composite
def related_pairs(draw: st.DrawFn, max_depth: int = 1) -> tuple[RecordType, RecordType]:
    """``(a, b)`` where ``b`` is, as often as not, a subtype, supertype, equivalent or
    relabelling of ``a`` (else an unrelated record type)."""
    a = draw(record_types(max_depth=max_depth))
    kind = draw(st.sampled_from(["sub", "super", "equiv", "relabel", "random"]))
    if kind == "sub":
        return a, draw(subtypes_of(a))
    if kind == "super":
        return a, draw(supertypes_of(a))
    if kind == "equiv":
        return a, draw(equivalents_of(a))
    if kind == "relabel":
        return a, draw(relabelled(a))
    return a, draw(record_types(max_depth=max_depth))


def pairs() -> st.SearchStrategy[tuple[RecordType, RecordType]]:
    """Independent and related pairs, half and half."""
    return st.one_of(independent_pairs(), related_pairs())
