"""Small helpers the TTR tests share (not strategies: those are ``ttr.strategies``)."""

from __future__ import annotations

from ttr.types import Field, RecordType, Type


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
