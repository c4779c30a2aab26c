"""ttr.pretty: the readable notation (round trip law) and the Unicode box display."""

from __future__ import annotations

from hypothesis import given

from tests.ttr.notation_strategies import types
from ttr.parse import parse
from ttr.pretty import to_pretty, to_readable
from ttr.strategies import record_types
from ttr.types import RecordType, Type


def test_readable_puts_one_field_per_line_with_aligned_labels() -> None:
    t = parse("[x==john : e|head==x : e|p==man(x) : t]")
    assert to_readable(t).splitlines() == [
        "[ x    = john : e",
        "  head = x : e",
        "  p    : man(x) ]",
    ]


def test_readable_short_forms() -> None:
    assert to_readable(RecordType.EMPTY) == "[]"
    assert to_readable(parse("[x : e]")) == "[ x : e ]"
    assert to_readable(parse("([x : e] || Top)")) == "([ x : e ] || Top)"


def test_readable_keeps_singletons_of_t_apart_from_ptypes() -> None:
    t = parse("[p : t_{man(x)}|q==man(x) : t]")
    assert to_readable(t).splitlines() == ["[ p : t_{man(x)}", "  q : man(x) ]"]


def test_pretty_draws_boxes() -> None:
    t = parse("[x==o1 : e|r : [y : e|q==near(x, y) : t]]")
    assert to_pretty(t).splitlines() == [
        "⎡ x = o1 : e             ⎤",
        "⎢ r : ⎡ y : e          ⎤ ⎥",
        "⎣     ⎣ q : near(x, y) ⎦ ⎦",
    ]


def test_pretty_rows_of_one_box_have_equal_width() -> None:
    t = parse("[x==john : e|head==x : e|p==man(x) : t|r : [y : e|q==near(x, y) : t]]")
    lines = to_pretty(t).splitlines()
    assert len({len(line) for line in lines}) == 1
    assert lines[0][0] == "⎡" and lines[-1][0] == "⎣"


def test_pretty_symbols() -> None:
    assert to_pretty(parse("R^(R ++ [x : e])")) == "λR . (R ++ [ x : e ])"
    assert to_pretty(parse("((Top && Bot) || (e -> t))")) == "((⊤ ∧ ⊥) ∨ (e → t))"
    assert to_pretty(RecordType.EMPTY) == "[ ]"


@given(record_types(max_depth=2))
def test_readable_round_trip(t: RecordType) -> None:
    assert parse(to_readable(t)) == t


@given(types())
def test_readable_round_trip_every_type_class(t: Type) -> None:
    assert parse(to_readable(t)) == t


@given(types())
def test_pretty_prints_every_type(t: Type) -> None:
    assert to_pretty(t)


def test_repr_pretty_for_ipython() -> None:
    class Printer:
        def __init__(self) -> None:
            self.out = ""

        def text(self, s: str) -> None:
            self.out += s

    t = parse("[x : e|p==red(x) : t]")
    printer = Printer()
    t._repr_pretty_(printer, False)  # type: ignore[attr-defined]
    assert printer.out == to_pretty(t)
