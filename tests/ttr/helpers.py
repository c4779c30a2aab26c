"""Small helpers the TTR tests share (not strategies: those are ``ttr.strategies``)."""

from __future__ import annotations

from collections.abc import Hashable

from hypothesis import assume, settings
from hypothesis import strategies as st

from ttr.judgement import Model
from ttr.of_type import evaluate_term
from ttr.records import MISSING, Proof, Record, Value
from ttr.relabel import names, top_labels
from ttr.strategies import record_types
from ttr.types import (
    BasicType,
    Bottom,
    E,
    Field,
    JoinType,
    ListType,
    MeetType,
    Path,
    PType,
    RecordType,
    Singleton,
    Top,
    Type,
)

CAPPED = settings(max_examples=min(100, settings.default.max_examples))
"""For the costlier laws: the profile's examples, at most 100 (``ci`` asks for 200)."""


def _nested_fields(t: Type) -> list[Field]:
    if not isinstance(t, RecordType):
        return []
    out = list(t.fields)
    for f in t:
        out += _nested_fields(f.type)
    return out


def nested_labels(t: RecordType) -> set[str]:
    """Every label of a record type nested (at any depth) inside ``t``'s fields."""
    return {g.label for f in t for g in _nested_fields(f.type)}


@st.composite
def nested_record_types(draw: st.DrawFn) -> RecordType:
    """Record types whose later fields read into nested ones by long paths (``r.y``)."""
    rt = draw(record_types(max_fields=5, max_depth=2))
    extra: list[Field] = []
    for f in rt.fields:
        if isinstance(f.type, RecordType):
            for g in f.type.fields:
                if draw(st.booleans()):
                    extra.append(Field(f"d{len(extra)}", PType("red", (Path((f.label, g.label)),))))
                if isinstance(g.type, RecordType) and g.type.fields and draw(st.booleans()):
                    h = g.type.fields[0].label
                    extra.append(Field(f"d{len(extra)}", Singleton(E, Path((f.label, g.label, h)))))
    return RecordType(rt.fields + tuple(extra))


@st.composite
def fresh_mappings(draw: st.DrawFn, t: Type, deep: bool = False) -> dict[str, str]:
    """A one-to-one renaming of some of ``t``'s labels onto labels ``t`` never uses."""
    labels = sorted(names(t) if deep else top_labels(t))
    chosen = draw(st.lists(st.sampled_from(labels), unique=True)) if labels else []
    used = names(t)
    targets = [f"n{i}" for i in range(len(chosen) + 3) if f"n{i}" not in used]
    order = draw(st.permutations(targets))
    return dict(zip(chosen, order, strict=False))


def shuffled(draw: st.DrawFn, rt: RecordType) -> RecordType:
    return RecordType(tuple(draw(st.permutations(rt.fields))))


# ------------------------------------------------------------ values and models

OBJECTS = ("o1", "o2", "o3", "john", "mary")


class _Builder:
    """Builds a value of a type, collecting the basic-type members and facts it needs."""

    def __init__(self, draw: st.DrawFn) -> None:
        self.draw = draw
        self.basic: dict[str, set[Hashable]] = {}
        self.facts: set[tuple[str, tuple[Hashable, ...]]] = set()
        self.fresh = 0

    def obj(self) -> str:
        if self.draw(st.booleans()):
            return self.draw(st.sampled_from(OBJECTS))
        self.fresh += 1
        return f"w{self.fresh}"

    def value(
        self, t: Type, frames: tuple[tuple[RecordType, Record], ...], given: Value = MISSING
    ) -> Value:
        """A value of ``t``; with ``given``, make ``given`` one (extending the model) or
        reject the example when it cannot be (a clashing manifest value)."""
        match t:
            case BasicType(name):
                v = self.obj() if given is MISSING else given
                self.basic.setdefault(name, set()).add(v)
                return v
            case Singleton(base, term):
                v = evaluate_term(term, frames)
                assume(v is not MISSING and (given is MISSING or given == v))
                return self.value(base, frames, v)
            case PType(pred, args):
                objs = tuple(evaluate_term(a, frames) for a in args)
                assume(all(o is not MISSING for o in objs))
                self.facts.add((pred, objs))
                if given is not MISSING:
                    return given
                return Proof(pred, objs)
            case RecordType():
                if given is MISSING:
                    return self.record(t, Record.EMPTY, frames)
                assume(isinstance(given, Record))
                assert isinstance(given, Record)
                return self.record(t, given, frames)
            case MeetType(left, right):
                return self.value(right, frames, self.value(left, frames, given))
            case JoinType(left, right):
                return self.value(self.draw(st.sampled_from([left, right])), frames, given)
            case ListType(element):
                if given is MISSING:
                    n = self.draw(st.integers(0, 2))
                    return tuple(self.value(element, frames) for _ in range(n))
                assume(isinstance(given, tuple))
                assert isinstance(given, tuple)
                return tuple(self.value(element, frames, v) for v in given)
            case Top():
                return self.obj() if given is MISSING else given
            case Bottom():
                assume(False)
                raise AssertionError("unreachable")
            case _:
                raise NotImplementedError(f"no witnesses generated for {t}")

    def record(
        self, t: RecordType, start: Record, frames: tuple[tuple[RecordType, Record], ...]
    ) -> Record:
        rec = start
        for f in t.fields:
            inner = frames + ((t, rec),)
            rec = rec.set(f.label, self.value(f.type, inner, rec.get(f.label, MISSING)))
        if start is Record.EMPTY and self.draw(st.integers(0, 3)) == 0:
            label = self.draw(st.sampled_from(["extra", "zz"]))  # records may have more fields
            if label not in rec:
                rec = rec.set(label, self.obj())
        return rec


@st.composite
def witnesses_of(draw: st.DrawFn, t: Type) -> tuple[Value, Model]:
    """A value and a model in which the value is of type ``t``.

    Basic types the witness uses are *closed* in the model (they hold exactly the objects
    drawn, plus distractors); ptypes it needs are facts, plus distractor facts.
    """
    b = _Builder(draw)
    value = b.value(t, ())
    for name in list(b.basic):
        b.basic[name] |= set(draw(st.lists(st.sampled_from(OBJECTS), max_size=2)))
    noise = draw(
        st.lists(
            st.tuples(st.sampled_from(["red", "man", "square"]), st.sampled_from(OBJECTS)),
            max_size=3,
        )
    )
    facts = b.facts | {(p, (o,)) for p, o in noise}
    return value, Model.of(basic=b.basic, facts=facts)
