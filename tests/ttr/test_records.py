"""ttr.records: immutable records with structural equality."""

from __future__ import annotations

import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ttr.errors import TTRError
from ttr.records import MAX_RECORD_DEPTH, MISSING, Record, parse_record

labels = st.sampled_from(["x", "y", "head", "p", "r"])
leaf = st.sampled_from(["o1", "o2", "john", "e1"])
records = st.recursive(
    st.dictionaries(labels, leaf, max_size=4).map(Record.from_mapping),
    lambda inner: st.dictionaries(
        labels, st.one_of(leaf, inner, st.tuples(leaf, leaf)), max_size=4
    ).map(Record.from_mapping),
    max_leaves=8,
)


@given(records)
def test_parse_record_round_trip(r: Record) -> None:
    assert parse_record(str(r)) == r


@pytest.mark.parametrize("text", ["", "[x=o1", "[x o1]", "[x=o1||y=o2]", "x=o1", "[x=]", "[x=o1]]"])
def test_parse_record_rejects_what_is_not_a_record(text: str) -> None:
    with pytest.raises(TTRError, match="not a record"):
        parse_record(text)


def test_parse_record_depth_is_bounded() -> None:
    deep = "[r=" * (MAX_RECORD_DEPTH + 1) + "o1" + "]" * (MAX_RECORD_DEPTH + 1)
    with pytest.raises(TTRError, match="nested deeper"):
        parse_record(deep)
    assert parse_record('[x="a b"|y=(o1, o2)]') == Record.of(x="a b", y=("o1", "o2"))


@given(records, st.randoms(use_true_random=False))
def test_record_equality_ignores_order(r: Record, rnd: random.Random) -> None:
    pairs = list(r.fields)
    rnd.shuffle(pairs)
    s = Record.from_pairs(pairs)
    assert s == r and hash(s) == hash(r)


@given(records, labels, leaf)
def test_record_set_then_get(r: Record, label: str, value: str) -> None:
    s = r.set(label, value)
    assert s[label] == value
    assert set(s) == set(r) | {label}
    assert s.without(label) == r.without(label)
    assert r == Record.from_pairs(r.fields)  # r itself is unchanged


@given(records)
def test_record_at_follows_nesting(r: Record) -> None:
    for label, value in r.items():
        assert r.at((label,)) == value
        if isinstance(value, Record):
            for inner, v in value.items():
                assert r.at((label, inner)) == v
    assert r.at(("nope",)) is MISSING
    assert r.at(()) == r


def test_record_construction_and_printing() -> None:
    r = Record.from_mapping({"x": "o1", "r": {"y": "o2"}, "l": ["o1", "o2"]})
    assert r == Record.of(x="o1", r=Record.of(y="o2"), l=("o1", "o2"))
    assert str(r) == "[x=o1|r=[y=o2]|l=(o1, o2)]"
    assert len(r) == 3 and "x" in r and "z" not in r
    assert r.labels == ("x", "r", "l")
    assert r.at(("x", "y")) is MISSING
    with pytest.raises(TTRError, match="duplicate"):
        Record((("x", "o1"), ("x", "o2")))
    with pytest.raises(TTRError, match="hashable"):
        Record.from_mapping({"x": {1, 2}})
    assert Record.EMPTY == Record(()) and str(Record.EMPTY) == "[]"
    assert Record.of(x="o1") != Record.of(x="o2")
