"""The dialogue context (ds_grammar/context.py) with our English grammar: every phenomenon
of issue 4 is checked on the record type the context establishes, not just "it parsed"."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ds_grammar.context import DialogueContext, combine
from ttr.parse import parse as rt
from ttr.relabel import alpha_equivalent
from ttr.subtype import is_subtype

COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")


def _run(*turns: tuple[str, str], cd: bool = True) -> DialogueContext:
    return DialogueContext.new(cd=cd).turns_from(list(turns))


def _has(t, pattern: str) -> bool:
    return is_subtype(t, rt(pattern), relabel=True)


COLOUR = "[x==%s : e|p==color(x) : t]"
COLOUR_ADJ = "[x : e|p==%s(x) : t|p1==color(p) : t]"
SHAPE = "[x : e|pred==%s(x) : cn|p==shape(pred) : t]"
THIS_IS = "[x==this : e|e==eq : es|p==subj(e, x) : t]"
NEG = "[e : es|p==neg(e) : t]"


def test_wh_question_and_short_answer() -> None:
    c = _run(("T", "what is this?"), ("L", "a square."))
    got = c.agreed()
    assert alpha_equivalent(got, rt(
        "[x3 : e|pred1==square(x3) : cn|p4==shape(pred1) : t|x2==this : e|e1==eq : es|"
        "head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x2) : t|p3==obj(e1, x3) : t]")), str(got)
    assert [t.acts for t in c.turns] == [("ask",), ("info(shape=square)",)]


def test_attribute_question_and_short_answer() -> None:
    c = _run(("T", "what colour is this?"), ("L", "red"))
    assert _has(c.agreed(), COLOUR % "red") and _has(c.agreed(), THIS_IS)
    assert c.turns[0].acts == ("ask(colour)",)
    assert c.turns[1].acts == ("info(colour=red)",)


def test_open_question_is_not_established() -> None:
    c = _run(("T", "what colour is this?"))
    assert c.agreed() == rt("[]")


@pytest.mark.parametrize("answer", ["yes", "yes.", "yep", "yeah"])
def test_polar_question_accepted(answer: str) -> None:
    c = _run(("T", "is this red?"), ("L", answer))
    got = c.agreed()
    assert _has(got, COLOUR % "red") and _has(got, THIS_IS)
    assert not _has(got, NEG)
    assert c.turns[0].acts == ("polar(colour=red)",)
    assert c.turns[1].acts == ("accept",)


def test_polar_question_rejected() -> None:
    c = _run(("T", "is this red?"), ("L", "no"))
    got = c.agreed()
    assert _has(got, COLOUR % "red") and _has(got, NEG), str(got)
    assert c.turns[1].acts == ("reject",)


@pytest.mark.parametrize("correction, value, pattern", [
    ("no, it is a circle", "circle", SHAPE),
    ("no, a circle", "circle", SHAPE),
    ("no. blue.", "blue", COLOUR),
])
def test_corrections_withdraw_and_replace(correction: str, value: str, pattern: str) -> None:
    c = _run(("L", "this is red."), ("T", correction))
    got = c.agreed()
    assert _has(got, pattern % value), str(got)
    assert not _has(got, COLOUR % "red"), str(got)
    assert c.turns[1].acts[0] == "reject"


def test_correction_of_a_polar_question_keeps_the_negation() -> None:
    c = _run(("T", "is this red?"), ("L", "no, it is blue."))
    got = c.agreed()
    assert _has(got, COLOUR % "blue") and _has(got, NEG)
    assert c.turns[1].acts == ("reject", "info(colour=blue)")


def test_split_utterance_completed_by_the_other_speaker() -> None:
    c = _run(("T", "so this one is"), ("L", "red"))
    assert c.turns[0].acts == ()  # nothing finished yet
    assert _has(c.agreed(), COLOUR % "red")
    assert _has(c.agreed(), "[x : e|p==here(x) : t|e==eq : es|p1==subj(e, x) : t]")
    assert c.turns[1].acts == ("info(colour=red)",)


def test_split_utterance_completion_of_a_noun_phrase() -> None:
    c = _run(("L", "this is a red"), ("T", "square."))
    got = c.agreed()
    assert _has(got, COLOUR_ADJ % "red") and _has(got, SHAPE % "square") and _has(got, THIS_IS)
    assert c.turns[1].acts == ("info(colour=red, shape=square)",)


def test_unfinished_turn_is_not_established() -> None:
    assert _run(("T", "so this one is")).agreed() == rt("[]")


@pytest.mark.parametrize("follow_up, act", [("and the shape?", "ask(shape)"),
                                            ("what about this colour?", "ask(colour)")])
def test_continuations_ask_without_changing_what_is_agreed(follow_up: str, act: str) -> None:
    c = _run(("L", "this is red."), ("T", follow_up))
    assert c.turns[1].acts == (act,)
    assert alpha_equivalent(c.agreed(), _run(("L", "this is red.")).agreed())


def test_accept_and_continue_in_one_turn() -> None:
    c = _run(("T", "is this red?"), ("L", "yes. and the shape is square"))
    got = c.agreed()
    assert _has(got, COLOUR % "red") and _has(got, "[x==square : e|p==shape(x) : t]"), str(got)
    assert c.turns[1].acts == ("accept", "info(shape=square)")


def test_hedged_answer_is_a_question_not_an_assertion() -> None:
    c = _run(("T", "what is this?"), ("L", "errm, maybe a square?"))
    assert c.turns[1].acts == ("polar(shape=square)",)
    assert c.agreed() == rt("[]")


@pytest.mark.parametrize("text, act", [("I don't know", "dontknow"),
                                       ("I don't know the colour", "dontknow(colour)")])
def test_not_knowing(text: str, act: str) -> None:
    c = _run(("T", "what colour is this?"), ("L", text))
    assert c.turns[1].acts == (act,)
    got = c.agreed()
    assert _has(got, "[x==L : e|e==know : es|p==subj(e, x) : t|p1==neg(e) : t]"), str(got)


@pytest.mark.parametrize("ack", ["ok", "okay", "good job", "correct", "right", "great", "yep",
                                 "yeah"])
def test_acknowledgements_keep_the_assertion(ack: str) -> None:
    c = _run(("L", "this is a red square."), ("T", ack))
    assert c.turns[1].acts in (("ack",), ("accept",)), c.turns[1].acts
    assert alpha_equivalent(c.agreed(), _run(("L", "this is a red square.")).agreed())


@pytest.mark.parametrize("text, keep, drop", [
    ("this is a red uh blue square", COLOUR_ADJ % "blue", COLOUR_ADJ % "red"),
    ("a square sorry circle", SHAPE % "circle", SHAPE % "square"),
])
def test_self_repair_in_one_turn(text: str, keep: str, drop: str) -> None:
    c = _run(("L", text))
    assert _has(c.agreed(), keep) and not _has(c.agreed(), drop), str(c.agreed())


def test_speaker_and_addressee_labels() -> None:
    c = _run(("T", "show me another one"), ("L", "i don't know."))
    assert _has(c.turns[0].semantics, "[x==L : e|y==T : e|e==show : es|p==subj(e, x) : t|"
                                      "p1==ind_obj(e, y) : t]")
    assert _has(c.turns[1].semantics, "[x==L : e|e==know : es|p==subj(e, x) : t]")
    assert c.turns[0].addressee == "L" and c.turns[1].addressee == "T"


def test_context_is_immutable() -> None:
    a = _run(("T", "what colour is this?"))
    b = a.turn("L", "red.")
    c = a.turn("L", "blue.")
    assert len(a.turns) == 1 and a.agreed() == rt("[]")
    assert _has(b.agreed(), COLOUR % "red") and _has(c.agreed(), COLOUR % "blue")


def test_minus_cd_accepts_full_sentences_only() -> None:
    c = _run(("T", "what shape is this?"), ("L", "a square."), cd=False)
    assert not c.turns[1].ok and not c.turns[1].accepted
    assert c.agreed() == rt("[]")
    c = _run(("T", "what shape is this?"), ("L", "this is a square."), cd=False)
    assert c.turns[1].ok
    assert _has(c.agreed(), SHAPE % "square") and _has(c.agreed(), THIS_IS)


def test_minus_cd_rejects_split_utterances() -> None:
    c = _run(("L", "this is a red"), ("T", "square."), cd=False)
    assert not c.turns[0].ok and not c.turns[1].ok


@settings(max_examples=12)
@given(st.sampled_from(COLOURS), st.sampled_from(SHAPES))
def test_answer_establishes_the_value(colour: str, shape: str) -> None:
    """Law ``answer_establishes_the_value``: after "what is this?" / "a C S." the agreed
    record type is a subtype of "this is C" and "this is a S", and of nothing else's value."""
    c = _run(("T", "what is this?"), ("L", f"a {colour} {shape}."))
    got = c.agreed()
    assert _has(got, COLOUR_ADJ % colour) and _has(got, SHAPE % shape) and _has(got, THIS_IS)
    other = next(x for x in COLOURS if x != colour)
    assert not _has(got, COLOUR_ADJ % other)


def test_combine_keeps_labels_apart() -> None:
    a, b = rt("[x1==this : e|e1==eq : es|head==e1 : es]"), rt("[x1==red : e|head==x1 : e]")
    got = combine([a, b])
    assert _has(got, "[x==this : e|y==red : e]")
    assert combine([]) == rt("[]")
