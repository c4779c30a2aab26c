"""Laws of ttr.flatten."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from tests.ttr.test_of_type import witnesses_of
from tests.ttr.test_relabel import nested_record_types
from ttr.flatten import flatten, flatten_paths, flatten_record
from ttr.of_type import of_type
from ttr.records import Record
from ttr.strategies import record_types
from ttr.types import Apply, E, Lambda, MeetType, Path, PType, RecordType, Singleton, Var


@given(st.data(), nested_record_types())
def test_flatten_preserves_witnesses(data: st.DataObject, rt: RecordType) -> None:
    r, m = data.draw(witnesses_of(rt))
    assert isinstance(r, Record)
    assert of_type(r, rt, m)
    assert of_type(flatten_record(r, rt), flatten(rt), m)


@given(st.data(), nested_record_types(), nested_record_types())
def test_flatten_preserves_non_witnesses(
    data: st.DataObject, rt: RecordType, other: RecordType
) -> None:
    # a witness of some other type: judged the same before and after flattening
    r, m = data.draw(witnesses_of(other))
    assert isinstance(r, Record)
    assert of_type(r, rt, m) == of_type(flatten_record(r, rt), flatten(rt), m)


def _paths(t: object, out: set[tuple[str, ...]]) -> set[tuple[str, ...]]:
    if isinstance(t, Path):
        out.add(t.labels)
    elif isinstance(t, (PType, Apply)):
        for a in t.args:
            _paths(a, out)
    elif isinstance(t, Singleton):
        _paths(t.base, out)
        _paths(t.value, out)
    elif isinstance(t, RecordType):
        for f in t.fields:
            _paths(f.type, out)
    return out


@given(nested_record_types())
def test_flatten_is_flat(rt: RecordType) -> None:
    flat = flatten(rt)
    read = _paths(flat, set())
    for f in flat.fields:
        if isinstance(f.type, RecordType) and len(f.type) > 0:
            assert (f.label,) in read


@given(nested_record_types())
def test_flatten_is_idempotent(rt: RecordType) -> None:
    flat = flatten(rt)
    assert flatten(flat) == flat


@given(record_types(max_depth=0))
def test_flatten_of_a_flat_type_is_identity(rt: RecordType) -> None:
    assert flatten(rt) == rt


def test_flatten_rewrites_paths_and_avoids_clashes() -> None:
    rt = RecordType.of(
        ("x", E),
        ("r_y", E),
        ("r", RecordType.of(("y", E), ("p", PType("near", (Path.of("x"), Path.of("y")))))),
        ("q", PType("red", (Path.of("r.y"),))),
        (
            "f",
            Lambda(
                "R",
                None,
                MeetType(
                    Var("R"), RecordType.of(("s", PType("red", (Path.of("r.y"), Path.of("R.y")))))
                ),
            ),
        ),
    )
    assert flatten_paths(rt) == {
        ("x",): "x",
        ("r_y",): "r_y",
        ("r", "y"): "r_y1",
        ("r", "p"): "r_p",
        ("q",): "q",
        ("f",): "f",
    }
    assert flatten(rt) == RecordType.of(
        ("x", E),
        ("r_y", E),
        ("r_y1", E),
        ("r_p", PType("near", (Path.of("x"), Path.of("r_y1")))),
        ("q", PType("red", (Path.of("r_y1"),))),
        (
            "f",
            Lambda(
                "R",
                None,
                MeetType(
                    Var("R"), RecordType.of(("s", PType("red", (Path.of("r_y1"), Path.of("R.y")))))
                ),
            ),
        ),
    )
    assert flatten(rt, sep="__").labels[2] == "r__y"


def test_flatten_keeps_empty_nested_records_and_records_read_whole() -> None:
    rt = RecordType.of(("r", RecordType.EMPTY), ("h", Singleton(E, Path.of("r"))))
    assert flatten(rt) == rt
    whole = RecordType.of(
        ("r", RecordType.of(("y", E))),
        ("s", RecordType.of(("z", E))),
        ("h", Singleton(E, Path.of("r"))),
        ("p", PType("near", (Path.of("r.y"), Path.of("s.z")))),
    )
    assert flatten(whole) == RecordType.of(
        ("r", RecordType.of(("y", E))),
        ("s_z", E),
        ("h", Singleton(E, Path.of("r"))),
        ("p", PType("near", (Path.of("r.y"), Path.of("s_z")))),
    )
