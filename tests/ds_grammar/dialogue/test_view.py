"""The agreed record type turn by turn, with stable labels (ds_grammar/dialogue/view.py)."""

from __future__ import annotations

from itertools import pairwise

from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.dialogue.view import AgreedView
from ttr.alpha import alpha_equivalent
from ttr.subtype import is_subtype

COLOURS = ("red", "blue", "green")
SHAPES = ("square", "circle", "triangle")
TURNS = st.lists(st.one_of(
    st.builds(lambda c: ("T", f"is this {c}?"), st.sampled_from(COLOURS)),
    st.builds(lambda s: ("L", f"a {s}."), st.sampled_from(SHAPES)),
    st.builds(lambda c, s: ("L", f"this is a {c} {s}."), st.sampled_from(COLOURS),
              st.sampled_from(SHAPES)),
    st.sampled_from([("T", "what is this?"), ("T", "what colour is this?"), ("L", "yes."),
                     ("L", "no."), ("T", "no, it is a circle."), ("L", "ok."),
                     ("L", "this is a blorf .")]),
), min_size=1, max_size=5)


def _views(turns: list[tuple[str, str]]):  # type: ignore[no-untyped-def]
    ctx, view, out = DialogueContext.new(), AgreedView(), []
    for who, text in turns:
        ctx = ctx.turn(who, text)
        view, diff = view.after(ctx)
        out.append((ctx, diff))
    return out


@given(TURNS)
def test_shown_agreed_is_the_agreed(turns: list[tuple[str, str]]) -> None:
    for ctx, diff in _views(turns):
        shown, agreed = diff.agreed, ctx.agreed()
        assert is_subtype(shown, agreed, relabel=True) and is_subtype(agreed, shown, relabel=True)


@given(TURNS)
def test_shown_labels_are_stable(turns: list[tuple[str, str]]) -> None:
    views = _views(turns)
    for (_, before), (_, after) in pairwise(views):
        kept = set(after.agreed.fields)
        retracted = set(after.retracted_fields)
        for f in before.agreed.fields:
            if f.label != "head" and f not in retracted:
                assert f in kept


def test_a_correction_retracts_and_adds() -> None:
    (_, ask), (_, answer), (_, fix) = _views(
        [("T", "what is this?"), ("L", "a square."), ("T", "no, it is a circle.")])
    assert not ask.changed and answer.added and not answer.retracted
    assert fix.retracted == answer.added and len(fix.added) == 2
    assert any("circle" in str(t) for t in fix.added)
    assert not alpha_equivalent(answer.agreed, fix.agreed)
