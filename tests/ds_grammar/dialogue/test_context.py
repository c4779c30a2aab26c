"""The dialogue context (ds_grammar/dialogue/context.py) with our English grammar: every dialogue
phenomenon (short answers, corrections, split utterances, ellipsis, self-repair) is checked
on the record type the context establishes, not just "it parsed"."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ds_grammar.dialogue.context import DialogueContext, combine, join_trail
from ds_grammar.dialogue.speech_acts import match_pattern
from ds_grammar.engine.state import LoneDaughter
from ds_grammar.errors import GrammarError
from ttr.parse import parse as rt
from ttr.alpha import alpha_equivalent
from ttr.subtype import is_subtype

COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")


def _printed(turn) -> tuple[str, ...]:  # type: ignore[no-untyped-def]
    """A turn's speech acts as printed (the edge form)."""
    return tuple(str(a) for a in turn.acts)


def _run(*turns: tuple[str, str], cd: bool = True) -> DialogueContext:
    return DialogueContext.new(cd=cd).turns_from(list(turns))


def _has(t, pattern: str) -> bool:
    return is_subtype(t, rt(pattern), relabel=True)


COLOUR = "[x==%s : e|p==color(x) : t]"
COLOUR_ADJ = "[x : e|p==%s(x) : t|p1==color(p) : t]"
SHAPE = "[x : e|pred==%s(x) : cn|p==shape(pred) : t]"
THIS_IS = "[x==this : e|e==eq : es|p==subj(e, x) : t]"
NEG = "[e : es|p==neg(e) : t]"
# "this is C" / "this is a S" as one clause: the value is the copula's object
THIS_IS_COLOUR = "[x==this : e|e==eq : es|p==subj(e, x) : t|y==%s : e|p1==color(y) : t|p2==obj(e, y) : t]"
THIS_IS_A = ("[x==this : e|e==eq : es|p==subj(e, x) : t|y : e|pred==%s(y) : cn|p1==shape(pred) : t|"
             "p2==obj(e, y) : t]")


def _negated(pattern: str) -> str:
    return pattern[:-1] + "|pn==neg(e) : t]"


def _holds(t, pattern: str) -> bool:
    """``t`` has fields matching every field of ``pattern`` with one consistent renaming of
    labels (all in one clause: "this is a circle" is not "this is ..." + "... a circle")."""
    return any(True for _ in match_pattern(rt(pattern), t, {}))


def _asserts(t, clause: str) -> bool:
    """The clause is established, and not as a negated one."""
    return _holds(t, clause) and not _holds(t, _negated(clause))


def _denies(t, clause: str) -> bool:
    return _holds(t, _negated(clause))


def _claims_no_value(t) -> bool:
    return not any(_has(t, p % v) for p in (COLOUR, COLOUR_ADJ) for v in COLOURS) and \
        not any(_has(t, p % v) for p in (SHAPE, "[x==%s : e|p==shape(x) : t]") for v in SHAPES)


def test_wh_question_and_short_answer() -> None:
    c = _run(("T", "what is this?"), ("L", "a square."))
    got = c.agreed()
    assert alpha_equivalent(got, rt(
        "[x3 : e|pred1==square(x3) : cn|p4==shape(pred1) : t|x2==this : e|e1==eq : es|"
        "head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x2) : t|p3==obj(e1, x3) : t]")), str(got)
    assert [_printed(t) for t in c.turns] == [("ask",), ("info(shape=square)",)]


def test_attribute_question_and_short_answer() -> None:
    c = _run(("T", "what colour is this?"), ("L", "red"))
    assert _has(c.agreed(), COLOUR % "red") and _has(c.agreed(), THIS_IS)
    assert _printed(c.turns[0]) == ("ask(colour)",)
    assert _printed(c.turns[1]) == ("info(colour=red)",)


def test_open_question_is_not_established() -> None:
    c = _run(("T", "what colour is this?"))
    assert c.agreed() == rt("[]")


@pytest.mark.parametrize("answer", ["yes", "yes.", "yep", "yeah"])
def test_polar_question_accepted(answer: str) -> None:
    c = _run(("T", "is this red?"), ("L", answer))
    got = c.agreed()
    assert _has(got, COLOUR % "red") and _has(got, THIS_IS)
    assert not _has(got, NEG)
    assert _printed(c.turns[0]) == ("polar(colour=red)",)
    assert _printed(c.turns[1]) == ("accept",)


def test_polar_question_rejected() -> None:
    c = _run(("T", "is this red?"), ("L", "no"))
    got = c.agreed()
    assert _has(got, COLOUR % "red") and _has(got, NEG), str(got)
    assert _printed(c.turns[1]) == ("reject",)


@pytest.mark.parametrize("turns, kept, denied, acts", [
    # after the learner's statement: "no" denies it, the fragment is the new value
    ((("L", "this is a square"), ("T", "no , a circle")), THIS_IS_A % "circle",
     THIS_IS_A % "square", ("reject", "info(shape=circle)")),
    ((("L", "this is red."), ("T", "no, it is a circle")), THIS_IS_A % "circle",
     THIS_IS_COLOUR % "red", ("reject", "info(shape=circle)")),
    ((("L", "this is red."), ("T", "no. blue.")), THIS_IS_COLOUR % "blue",
     THIS_IS_COLOUR % "red", ("reject", "info(colour=blue)")),
    # after a polar question
    ((("T", "is this a square ?"), ("L", "no , a circle")), THIS_IS_A % "circle",
     THIS_IS_A % "square", ("reject", "info(shape=circle)")),
    ((("T", "is this red ?"), ("L", "no . blue .")), THIS_IS_COLOUR % "blue",
     THIS_IS_COLOUR % "red", ("reject", "info(colour=blue)")),
    # after a short answer, and after a hedged one
    ((("T", "what is this ?"), ("L", "a square"), ("T", "no , a circle")), THIS_IS_A % "circle",
     THIS_IS_A % "square", ("reject", "info(shape=circle)")),
    ((("T", "what is this ?"), ("L", "errm , maybe a square ?"), ("T", "no , a circle")),
     THIS_IS_A % "circle", THIS_IS_A % "square", ("reject", "info(shape=circle)")),
])
def test_corrections_negate_and_replace(turns, kept: str, denied: str, acts) -> None:
    c = _run(*turns)
    got = c.agreed()
    assert _asserts(got, kept), str(got)
    assert _denies(got, denied) and not _asserts(got, denied), str(got)
    assert _printed(c.turns[-1]) == acts


def test_fragment_correction_is_the_rejected_clause_with_the_new_value() -> None:
    c = _run(("T", "is this a square ?"), ("L", "no , a circle"))
    assert alpha_equivalent(c.agreed(), rt(
        "[x3 : e|pred2==circle(x3) : cn|p6==shape(pred2) : t|x1==this : e|e1==eq : es|"
        "head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x3) : t|x2 : e|"
        "pred1==square(x2) : cn|p4==shape(pred1) : t|x4==this : e|e2==eq : es|p7==pres(e2) : t|"
        "p8==subj(e2, x4) : t|p9==obj(e2, x2) : t|p5==neg(e2) : t]")), str(c.agreed())


def test_a_bare_no_denies_the_statement() -> None:
    c = _run(("L", "this is red."), ("T", "no"))
    assert _denies(c.agreed(), THIS_IS_COLOUR % "red") and _printed(c.turns[1]) == ("reject",)


def test_a_later_fragment_is_no_correction() -> None:
    """Only the rejecting speaker's next clause reuses the rejected one."""
    c = _run(("T", "is this red ?"), ("L", "no"), ("T", "what is this ?"), ("L", "a square ."))
    got = c.agreed()
    assert _asserts(got, THIS_IS_A % "square") and _denies(got, THIS_IS_COLOUR % "red")
    assert _printed(c.turns[-1]) == ("info(shape=square)",)


def test_correction_of_a_polar_question_keeps_the_negation() -> None:
    c = _run(("T", "is this red?"), ("L", "no, it is blue."))
    got = c.agreed()
    assert _has(got, COLOUR % "blue") and _has(got, NEG)
    assert _printed(c.turns[1]) == ("reject", "info(colour=blue)")


@pytest.mark.parametrize("opening, completion, clause", [
    ("so this is ...", "red", THIS_IS_COLOUR % "red"),
    ("so this is", "red", THIS_IS_COLOUR % "red"),
    ("this is ...", "a square", THIS_IS_A % "square"),
    ("so the colour is ...", "red",
     "[x : e|pred==color(x) : cn|e==eq : es|p==subj(e, x) : t|y==red : e|p1==obj(e, y) : t]"),
])
def test_trailing_off_invites_the_completion(opening: str, completion: str, clause: str) -> None:
    c = _run(("T", opening))
    assert _printed(c.turns[0]) == () and c.agreed() == rt("[]")  # unfinished: no act, nothing agreed
    c = c.turn("L", completion)
    assert _asserts(c.agreed(), clause), str(c.agreed())
    assert len(c.clauses()) == 1  # one clause, built by both speakers


def test_three_dots_are_one_trail_word() -> None:
    assert join_trail(["so", "this", "is", ".", ".", "."]) == ("so", "this", "is", "...")
    assert join_trail([".", ".", "ok", "."]) == (".", ".", "ok", ".")
    c = _run(("T", "so this is ..."))
    assert c.turns[0].tokens == ("so", "this", "is", "...") and c.turns[0].ok


def test_so_this_is_dots_then_red() -> None:
    c = _run(("T", "so this is ..."), ("L", "red"))
    assert alpha_equivalent(c.agreed(), rt(
        "[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
        "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")), str(c.agreed())
    assert [_printed(t) for t in c.turns] == [(), ("info(colour=red)",)]


def test_split_utterance_completed_by_the_other_speaker() -> None:
    c = _run(("T", "so this one is"), ("L", "red"))
    assert _printed(c.turns[0]) == ()  # nothing finished yet
    assert _has(c.agreed(), COLOUR % "red")
    assert _has(c.agreed(), "[x : e|p==here(x) : t|e==eq : es|p1==subj(e, x) : t]")
    assert _printed(c.turns[1]) == ("info(colour=red)",)


@pytest.mark.parametrize("opening", ["this is a red", "this is a red ..."])
def test_split_utterance_completion_of_a_noun_phrase(opening: str) -> None:
    c = _run(("L", opening), ("T", "square."))
    assert _printed(c.turns[0]) == ()
    got = c.agreed()
    assert _has(got, COLOUR_ADJ % "red") and _has(got, SHAPE % "square") and _has(got, THIS_IS)
    assert _printed(c.turns[1]) == ("info(colour=red, shape=square)",)


def test_unfinished_turn_is_not_established() -> None:
    assert _run(("T", "so this one is")).agreed() == rt("[]")


@pytest.mark.parametrize("follow_up, act", [("and the shape?", "ask(shape)"),
                                            ("what about this colour?", "ask(colour)")])
def test_continuations_ask_without_changing_what_is_agreed(follow_up: str, act: str) -> None:
    c = _run(("L", "this is red."), ("T", follow_up))
    assert _printed(c.turns[1]) == (act,)
    assert alpha_equivalent(c.agreed(), _run(("L", "this is red.")).agreed())


@pytest.mark.parametrize("follow_up, answer, clause", [
    ("and the shape ?", "square",
     ("[x : e|pred==shape(x) : cn|p==attr(pred) : t|e==eq : es|p1==subj(e, x) : t|y==square : e|"
      "p2==obj(e, y) : t]")),
    ("and shape ?", "a square",
     ("[x : e|pred==shape(x) : cn|e==eq : es|p1==subj(e, x) : t|y : e|pred1==square(y) : cn|"
      "p2==obj(e, y) : t]")),
    ("what about the shape ?", "a square",
     ("[x : e|pred==shape(x) : cn|e==eq : es|p==about(e) : t|p1==subj(e, x) : t|y : e|"
      "pred1==square(y) : cn|p2==obj(e, y) : t]")),
])
def test_continuation_questions_are_answered(follow_up: str, answer: str, clause: str) -> None:
    c = _run(("L", "this is red."), ("T", follow_up), ("L", answer))
    got = c.agreed()
    assert _asserts(got, THIS_IS_COLOUR % "red") and _asserts(got, clause), str(got)
    assert _printed(c.turns[1]) == ("ask(shape)",)


def test_accept_and_continue_in_one_turn() -> None:
    c = _run(("T", "is this red?"), ("L", "yes. and the shape is square"))
    got = c.agreed()
    assert _has(got, COLOUR % "red") and _has(got, "[x==square : e|p==shape(x) : t]"), str(got)
    assert _printed(c.turns[1]) == ("accept", "info(shape=square)")


def test_hedged_answer_is_a_question_not_an_assertion() -> None:
    """The learner offers an answer as a question; the tutor confirms (or corrects, see
    test_corrections_negate_and_replace)."""
    c = _run(("T", "what is this?"), ("L", "errm, maybe a square?"))
    assert _printed(c.turns[1]) == ("polar(shape=square)",)
    assert c.agreed() == rt("[]")
    c = c.turn("T", "yes")
    assert _printed(c.turns[-1]) == ("accept",)
    assert alpha_equivalent(c.agreed(), rt(
        "[x3 : e|pred1==square(x3) : cn|p4==shape(pred1) : t|x2==this : e|e1==eq : es|head==e1 : es|"
        "p1==pres(e1) : t|p2==subj(e1, x2) : t|p3==obj(e1, x3) : t]")), str(c.agreed())


KNOW_NOT = "[x==L : e|e==know : es|p==subj(e, x) : t|p1==neg(e) : t]"


@pytest.mark.parametrize("question, text, act, unknown", [
    # after a wh-question its content is what is not known: obj(e, e1), e1 the question's
    ("what colour is this?", "I don't know", "dontknow(colour)",
     ("[e==know : es|p==obj(e, e1) : t|e1==eq : es|x : e|pred==color(x) : cn|p1==attr(pred) : t|"
      "p2==obj(e1, x) : t]")),
    ("what shape is this?", "i don't know.", "dontknow(shape)",
     "[e==know : es|p==obj(e, e1) : t|e1==eq : es|x : e|pred==shape(x) : cn|p2==obj(e1, x) : t]"),
    ("what is this?", "I don't know", "dontknow",
     "[e==know : es|p==obj(e, e1) : t|e1==eq : es|x==this : e|p1==subj(e1, x) : t]"),
    ("what is the color of this ?", "i don't know", "dontknow(colour)",
     "[e==know : es|p==obj(e, e1) : t|e1==eq : es|x : e|pred==color(x) : cn|p2==subj(e1, x) : t]"),
    # after a polar question: the attribute it asks about
    ("is this red?", "I don't know", "dontknow(colour)",
     "[e==know : es|x : e|pred==color(x) : cn|p==attr(pred) : t|p1==obj(e, x) : t]"),
    ("is this a square ?", "I don't know", "dontknow(shape)",
     "[e==know : es|x : e|pred==shape(x) : cn|p==attr(pred) : t|p1==obj(e, x) : t]"),
    # the attribute named
    ("what colour is this?", "I don't know the colour", "dontknow(colour)",
     "[e==know : es|x : e|pred==color(x) : cn|p==attr(pred) : t|p1==def(x) : t|p2==obj(e, x) : t]"),
])
def test_not_knowing(question: str, text: str, act: str, unknown: str) -> None:
    c = _run(("T", question), ("L", text))
    assert _printed(c.turns[1]) == (act,)
    got = c.agreed()
    assert _has(got, KNOW_NOT) and _has(got, unknown), str(got)
    assert _claims_no_value(got), str(got)


def test_not_knowing_a_colour_exactly() -> None:
    c = _run(("T", "what colour is this ?"), ("L", "I don't know"))
    assert alpha_equivalent(c.agreed(), rt(
        "[x1 : e|pred1==color(x1) : cn|p1==attr(pred1) : t|x2==this : e|e1==eq : es|p2==pres(e1) : t|"
        "p3==subj(e1, x2) : t|p4==obj(e1, x1) : t|x3==L : e|e2==know : es|head==e2 : es|"
        "p6==pres(e2) : t|p7==subj(e2, x3) : t|p8==obj(e2, e1) : t|p5==neg(e2) : t]")), str(c.agreed())


def test_not_knowing_takes_the_latest_open_question() -> None:
    c = _run(("T", "what colour is this ?"), ("L", "red"), ("T", "yes . what shape is this ?"),
             ("L", "I don't know"))
    assert _printed(c.turns[-1]) == ("dontknow(shape)",)
    c = _run(("L", "i don't know"))  # no question: plain "know"
    assert _printed(c.turns[0]) == ("dontknow",)
    assert alpha_equivalent(c.agreed(), rt(
        "[x1==L : e|e1==know : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x1) : t|"
        "p1==neg(e1) : t]")), str(c.agreed())


def test_prepositional_phrase_joins_the_noun_phrase() -> None:
    c = _run(("T", "what is the color of this ?"), ("L", "red"))
    assert alpha_equivalent(c.agreed(), rt(
        "[x4==red : e|p7==color(x4) : t|x2 : e|pred1==color(x2) : cn|p5==attr(pred1) : t|"
        "p4==def(x2) : t|x3==this : e|p6==of(x2, x3) : t|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
        "p2==subj(e1, x2) : t|p3==obj(e1, x4) : t]")), str(c.agreed())
    c = _run(("L", "the shape of this object is square"))
    assert _asserts(c.agreed(), "[x : e|pred==shape(x) : cn|y : e|p==here(y) : t|p1==of(x, y) : t|"
                                "e==eq : es|p2==subj(e, x) : t|z==square : e|p3==obj(e, z) : t]")


@pytest.mark.parametrize("ack", ["ok", "okay", "good job", "correct", "right", "great", "yep",
                                 "yeah"])
def test_acknowledgements_keep_the_assertion(ack: str) -> None:
    c = _run(("L", "this is a red square."), ("T", ack))
    assert _printed(c.turns[1]) in (("ack",), ("accept",)), _printed(c.turns[1])
    assert alpha_equivalent(c.agreed(), _run(("L", "this is a red square.")).agreed())


@pytest.mark.parametrize("text, keep, drop", [
    ("this is a red uh blue square", COLOUR_ADJ % "blue", COLOUR_ADJ % "red"),
    ("a square sorry circle", SHAPE % "circle", SHAPE % "square"),
])
def test_self_repair_in_one_turn(text: str, keep: str, drop: str) -> None:
    c = _run(("L", text))
    assert _has(c.agreed(), keep) and not _has(c.agreed(), drop), str(c.agreed())


def test_self_repair_in_an_answer() -> None:
    c = _run(("T", "what is this ?"), ("L", "a square sorry circle"))
    assert _asserts(c.agreed(), THIS_IS_A % "circle") and not _has(c.agreed(), SHAPE % "square")
    assert _printed(c.turns[1]) == ("info(shape=circle)",)
    c = _run(("L", "this is a red uh blue square"))
    assert _printed(c.turns[0]) == ("info(colour=blue, shape=square)",)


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


@settings(max_examples=12)
@given(st.sampled_from(COLOURS), st.sampled_from(COLOURS), st.sampled_from(["no, %s.", "no. %s."]))
def test_correction_replaces_the_value(asked: str, said: str, form: str) -> None:
    """Law ``correction_replaces_the_value``: after "is this C?" / "no, D." the agreed record
    type says "this is D" and "this is not C"."""
    assume(asked != said)
    c = _run(("T", f"is this {asked}?"), ("L", form % said))
    got = c.agreed()
    assert _asserts(got, THIS_IS_COLOUR % said), str(got)
    assert _denies(got, THIS_IS_COLOUR % asked), str(got)
    assert _printed(c.turns[1]) == ("reject", f"info(colour={said})")


def test_combine_keeps_labels_apart() -> None:
    a, b = rt("[x1==this : e|e1==eq : es|head==e1 : es]"), rt("[x1==red : e|head==x1 : e]")
    got = combine([a, b])
    assert _has(got, "[x==this : e|y==red : e]")
    assert combine([]) == rt("[]")


@given(st.sampled_from(["squre", "blorf", "redd"]), st.sampled_from(COLOURS),
       st.sampled_from(SHAPES))
def test_a_failed_word_does_not_poison_the_next_turn(unknown: str, colour: str, shape: str) -> None:
    start = DialogueContext.new().turn("T", "what is this?")
    failed = start.turn("L", f"this is a {unknown} .")
    assert not failed.turns[-1].ok and failed.turns[-1].dropped
    for ctx in (failed, start):
        ctx = ctx.turn("T", f"is it {colour}?").turn("L", f"yes, it is a {shape}.")
        assert [[str(a) for a in t.acts] for t in ctx.turns[-2:]] == [
            [f"polar(colour={colour})"], ["accept", f"info(shape={shape})"]]
    with_failure = failed.turn("T", f"is it {colour}?").agreed()
    without = start.turn("T", f"is it {colour}?").agreed()
    assert is_subtype(with_failure, without, relabel=True) and is_subtype(without, with_failure, relabel=True)


def test_a_failed_word_keeps_the_clauses_its_turn_finished() -> None:
    ctx = DialogueContext.new().turn("T", "what is this?").turn("L", "this is red . is it squre ?")
    turn = ctx.turns[-1]
    assert turn.dropped and [str(a) for a in turn.acts] == ["info(colour=red)"]
    assert "red" in str(ctx.agreed())
    assert not DialogueContext.new().turn("T", "so this is ...").turns[-1].dropped


def test_a_turn_leaving_a_lone_fixed_daughter_names_the_entry(tmp_path: Path) -> None:
    """A turn whose word's lexical action makes ``\\/0`` and not ``\\/1`` has no semantics:
    the turn raises the parser's LoneDaughter naming the entry's lexicon line and template
    (not a bare "<tree>" error), in both orders; the grammar's other word still makes a turn."""
    (tmp_path / "lexicon.txt").write_text("w done w\nv half v\n", encoding="utf-8")
    (tmp_path / "lexical-actions.txt").write_text(
        "done(PRED)\nIF ?ty(t)\nTHEN put(ty(t))\ndelete(?ty(t))\n"
        "ttrput([e==PRED:es|head==e:es])\nELSE abort\n\n"
        "half(PRED)\nIF ?ty(t)\nTHEN make(\\/0)\ngo(\\/0)\nput(?ty(e))\ngo(/\\0)\n"
        "ELSE abort\n", encoding="utf-8")
    (tmp_path / "computational-actions.txt").write_text(
        "completion\nIF ty(X)\n</\\>Ex.x\nTHEN go(/\\)\nELSE abort\n", encoding="utf-8")
    for order in ("oldest-first", "dylan"):
        ctx = DialogueContext.new(tmp_path, ("usr", "sys"), order=order)  # type: ignore[arg-type]
        assert ctx.turn("usr", "w").turns[-1].ok
        with pytest.raises(LoneDaughter) as e:
            ctx.turn("usr", "v")
        assert isinstance(e.value, GrammarError) and e.value.address == "00"
        assert "lexicon.txt:2 (v half v)" in e.value.file
        assert "lexical-actions.txt:8 half(PRED)" in e.value.file
