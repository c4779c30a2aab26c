"""Laws of :mod:`ds_grammar.dialogue.ledger` and of a long dialogue's bounded context."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.dialogue import context as C
from ds_grammar.dialogue.ledger import SOURCES, Established, Ledger, replay
from ttr.alpha import alpha_equivalent
from ttr.parse import parse

_PARTS = [parse(t) for t in (
    "[x==red : e|p==color(x) : t|head==x : e]",
    "[x==this : e|e==eq : es|head==e : es|p==subj(e, x) : t]",
    "[x : e|pred==square(x) : cn|p==shape(pred) : t|head==x : e]",
)]


@given(st.lists(st.sampled_from(_PARTS), max_size=6))
def test_stepped_ledger_is_combined(parts: list) -> None:
    assert alpha_equivalent(replay(parts).record_type(), C.combine(parts))


@given(st.lists(st.booleans(), max_size=12))
def test_since_reports_the_changes(pushes: list[bool]) -> None:
    ledger = Ledger()
    for push in pushes:
        after = ledger.push(Established(_PARTS[0])) if push else ledger.pop()
        added, gone = after.since(ledger)
        assert len(added) == (1 if push else 0)
        assert len(gone) == (0 if push or not ledger.parts else 1)
        ledger = after


def test_labels_stay_the_same_from_turn_to_turn() -> None:
    one = Ledger().push(Established(_PARTS[0]))
    two = one.push(Established(_PARTS[1]))
    first = one.established()[0].content
    assert two.established()[0].content is first


def test_context_stays_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(C, "CONTEXT_WINDOW", 3)
    ctx = C.DialogueContext.new()
    for n in range(12):
        ctx = ctx.turn("T" if n % 2 == 0 else "L", "this is red ." if n % 2 == 0 else "ok .")
        assert len(ctx.state.first.context) <= 2 * 3
    assert all(not t.states for t in list(ctx.turns)[:-1]) and ctx.turns[-1].states
    assert str(ctx.turns[0].semantics) == str(ctx.turns[0].semantics)
    # what the first turns established is still agreed, though their clauses are gone
    assert len(ctx.established()) >= 6


def test_since_sees_a_part_established_again() -> None:
    """The same clause read again after the same ledger (a memo may or may not give the
    same object) is no change."""
    base = Ledger().push(Established(_PARTS[0]))
    one, two = base.push(Established(_PARTS[1])), base.push(Established(_PARTS[1]))
    assert one.parts.last is not two.parts.last
    assert two.since(one) == ((), ())
    other = base.push(Established(_PARTS[2]))
    added, gone = other.since(one)
    assert len(added) == 1 and len(gone) == 1


def test_only_recent_parts_keep_their_source() -> None:
    ledger = Ledger()
    for n in range(3 * SOURCES):
        ledger = ledger.push(Established(_PARTS[n % 3], source=n))
    parts = ledger.established()
    assert ledger.source(parts[-1]) == 3 * SOURCES - 1
    assert ledger.source(parts[0]) is None
    assert all(p.source is None for p in parts)
    assert sum(ledger.source(p) is not None for p in parts) >= SOURCES
