"""ttr.capture: which labels would capture a path when record types are combined, and
keeping the captured paths' values."""

from __future__ import annotations

from hypothesis import given

from ttr.capture import capturing_labels, keep_references, shared_records
from ttr.parse import parse
from ttr.strategies import independent_pairs
from ttr.types import RecordType
from ttr.wellformed import free_paths


def _own(pos: tuple[str, ...], head: str, side: object) -> tuple[object, ...]:
    return side.walk(pos, (head,))  # type: ignore[attr-defined, no-any-return]


@given(independent_pairs())
def test_kept_references_capture_nothing(pair: tuple[RecordType, RecordType]) -> None:
    s, t = pair
    kept = keep_references(s, t, _own)
    assert not free_paths(kept)
    for _, a, b in shared_records(kept, t):
        # what still reads an enclosing label reads none that b would capture
        assert not capturing_labels(b, a) or not any(
            (f.label not in b.index) and (capturing_labels(b, RecordType((f,)))) for f in a.fields
        )


def test_capturing_labels() -> None:
    a, b = parse("[z : e|q : e]"), parse("[x==z : e|y==q : e|q : e]")
    assert capturing_labels(a, b) == {"z"}
    assert capturing_labels(b, a) == frozenset()


def test_keep_references_inlines_ground_values_or_drops() -> None:
    s = parse("[z==o1 : e|w : e|p : [x==z : e|v==w : e|u : e]]")
    t = parse("[p : [z : e|w : e]]")
    assert keep_references(s, t, _own) == parse("[z==o1 : e|w : e|p : [x==o1 : e|u : e]]")
    assert keep_references(s, t, _own, drop=False) == parse(
        "[z==o1 : e|w : e|p : [x==o1 : e|v==w : e|u : e]]"
    )
