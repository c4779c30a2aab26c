"""ds_grammar/testing/diff.py: field-level differences up to relabelling, and its laws."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.testing.diff import field_diff
from ttr.parse import parse
from ttr.relabel import names
from ttr.strategies import record_types, relabelled
from ttr.types import Field, PType, RecordType


def lines(expected: str, actual: str) -> list[str]:
    return field_diff(parse(expected), parse(actual)).lines()


def test_equal_types_have_no_difference() -> None:
    assert lines("[x==this : e|p==red(x) : t]", "[x==this : e|p==red(x) : t]") == []


def test_labels_are_lined_up_through_paths() -> None:
    assert lines("[a==this : e|b : e|p==obj(a, b) : t|q==red(b) : t]",
                 "[x2 : e|x1==this : e|p9==red(x2) : t|p3==obj(x1, x2) : t]") == []


def test_missing_extra_and_different_fields() -> None:
    found = lines("[x==this : e|y==red : e|p==color(y) : t|e==eq : es|q==pres(e) : t]",
                  "[x1==this : e|y1==blue : e|p1==color(y1) : t|e1==eq : es|q1==past(e1) : t"
                  "|r1==neg(e1) : t]")
    assert found == ["different  y==red : e  (got y1==blue : e)",
                     "different  q==pres(e) : t  (got q1==past(e1) : t)",
                     "extra      r1==neg(e1) : t"]


def test_a_field_with_no_counterpart_is_missing() -> None:
    assert lines("[x : e|p==red(x) : t|s==square(x) : cn]", "[y : e|q==red(y) : t]") == [
        "missing    s==square(x) : cn"]


def test_manifest_against_plain() -> None:
    assert lines("[x==red : e]", "[x : e]") == ["different  x==red : e  (got x : e)"]


@given(st.data())
def test_diff_of_relabelled_is_empty(data: st.DataObject) -> None:
    a = data.draw(record_types(max_depth=1))
    assert field_diff(a, data.draw(relabelled(a))).empty
    assert field_diff(a, a).empty


@given(st.data())
def test_diff_of_a_widening_lists_the_extra_fields(data: st.DataObject) -> None:
    a = data.draw(record_types(max_depth=1))
    b = data.draw(relabelled(a))
    used = set(names(b)) | set(names(a))
    count = data.draw(st.integers(1, 3))
    new = [Field(f"zz{i}", PType("extra", ())) for i in range(count) if f"zz{i}" not in used]
    widened = RecordType(b.fields + tuple(new))
    d = field_diff(a, widened)
    assert d.missing == () and d.different == ()
    assert set(d.extra) == set(new)
