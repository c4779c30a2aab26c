"""Goals built by TTR operations are the record types the reference words establish; the
generator realises them in context; realisations are memoised by dialogue history."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.dialogue.speech_acts import SpeechAct
from ds_grammar.generation.generator import equivalent
from ttr.restrict import remove
from ttr.subtype import is_subtype
from ttr.types import Path, PType
from tutoring.goals import (
    answer,
    established,
    goal_parts,
    polar,
    statement,
    value_type,
    wh_question,
)
from tutoring.grounded import Lesson, lesson
from tutoring.moves import (
    Accept,
    Ask,
    Check,
    Correct,
    DontKnow,
    Next,
    Reject,
    Tell,
    exchange,
    read_act,
)
from tutoring.realiser import Language, default_language

R, S = (("color", "red"),), (("shape", "square"),)
RS = (("color", "red"), ("shape", "square"))


def _printed(node: object) -> tuple[str, ...]:
    """A node's speech acts as printed."""
    return tuple(str(a) for a in node.acts)  # type: ignore[attr-defined]


def root(cd: bool = True) -> DialogueContext:
    return DialogueContext.new(participants=("T", "L"), cd=cd)


def goals(move, ctx, speaker, previous):
    return [o[-1].type for o in goal_parts(move, ctx, speaker, previous)]


@pytest.fixture(scope="module")
def lang() -> Language:
    return default_language()


@pytest.fixture(scope="module")
def fresh() -> Language:
    """No disk cache: what the generator does now, not what it once did."""
    return Language()


# ------------------------------------------------------------------ goals = reference agreed


@pytest.mark.parametrize(("question", "move", "reference"), [
    ("what colour is this ?", Tell(R), "red"),
    ("what shape is this ?", Tell(S), "a square"),
    ("what is this ?", Tell(RS), "a red square"),
])
def test_an_answer_is_the_question_unified_with_the_value(question, move, reference) -> None:
    ctx = root().turn("T", question)
    goal = goals(move, ctx, "L", Ask(("color",)))[0]
    assert equivalent(goal, ctx.turn("L", reference).agreed())


@pytest.mark.parametrize(("proposal", "text", "move", "reference"), [
    (Check(R), "is this red ?", Accept(), "yes"),
    (Check(R), "is this red ?", Reject(), "no"),
    (Check(S), "is this a square ?", Accept(), "yes"),
    (Check(S), "is this a square ?", Reject(), "no"),
])
def test_answers_to_a_polar_question(proposal, text, move, reference) -> None:
    ctx = root().turn("L", text)
    assert equivalent(goals(move, ctx, "T", proposal)[0], ctx.turn("T", reference).agreed())


def test_a_correction_withdraws_the_statement_and_states_the_truth() -> None:
    ctx = root().turn("L", "this is a red circle")
    ref = ctx.turn("T", "no , it is a red square").agreed()
    assert any(equivalent(g, ref) for g in goals(Correct(RS), ctx, "T", Tell(
        (("color", "red"), ("shape", "circle")))))


def test_a_rejected_hedge_with_the_value() -> None:
    ctx = root().turn("T", "what is this ?").turn("L", "errm , maybe a square ?")
    ref = ctx.turn("T", "no , it is a circle").agreed()
    assert any(equivalent(g, ref) for g in goals(Correct((("shape", "circle"),)), ctx, "T",
                                                 Check(S)))


def test_dont_know_and_statements() -> None:
    ctx = root().turn("T", "what colour is this ?")
    assert equivalent(goals(DontKnow(("color",)), ctx, "L", Ask(("color",)))[0],
                      ctx.turn("L", "i don't know").agreed())
    assert equivalent(goals(Tell(RS), root(), "L", None)[0],
                      root().turn("L", "this is a red square").agreed())


def test_minus_cd_goals_are_whole_clauses() -> None:
    ctx = root(False).turn("L", "is this red ?")
    assert equivalent(goals(Accept(), ctx, "T", Check(R))[0],
                      root(False).turn("T", "this is red").agreed())
    assert equivalent(goals(Reject(), ctx, "T", Check(R))[0],
                      root(False).turn("T", "this is not red").agreed())


@pytest.mark.parametrize(("attributes", "text"), [
    (("color",), "what colour is this ?"), (("shape",), "what shape is this ?"),
    (("color", "shape"), "what is this ?")])
def test_questions_are_the_clauses_they_ask(attributes, text) -> None:
    clause = root().turn("L", text).clauses()[-1]
    assert clause.question and equivalent(wh_question(attributes), clause.semantics)


def test_polar_questions_and_statements() -> None:
    assert equivalent(polar(R), root().turn("L", "is this red ?").clauses()[-1].semantics)
    assert equivalent(statement(RS), root().turn("L", "this is a red square").agreed())


# ------------------------------------------------------------------ realisation in context


def test_a_short_answer_in_plus_cd_a_sentence_in_minus_cd(lang) -> None:
    for cd, short in ((True, True), (False, False)):
        q = lang.say((), "L", Ask(("color",)), cd=cd)
        assert _printed(q) == ("ask(colour)",)
        a = lang.say(q.history, "T", Tell(R), cd=cd)
        assert [read_act(x) for x in a.acts] == [("info", {"color": "red"})]
        assert ("is" not in a.words) == short, a.text
        assert a.lessons == (Lesson(("red",), (), (("red", "color"),)),)


def test_every_realisation_establishes_its_goal(lang) -> None:
    h = lang.say((), "L", Check(R), cd=True).history
    n = lang.say(h, "T", Reject(), cd=True)
    assert equivalent(established(lang.context(n, True))[-1],
                      root().turn("L", "is this red ?").turn("T", "no").agreed())
    assert n.lessons == (Lesson((), ("red",), (("red", "color"),)),)


def test_the_attribute_noun_is_not_learned(lang) -> None:
    q = lang.say((), "L", Ask(("shape",)), cd=True)
    a = lang.say(q.history, "T", Tell(S), cd=True)
    assert a.lessons == (Lesson(("square",), (), (("square", "shape"),)),)


def test_next(lang) -> None:
    n = lang.say((), "L", Next(), cd=True)
    assert _printed(n) == ("next",) and n.lessons == ()


def test_yes_after_a_polar_question_is_generated_in_context(fresh) -> None:
    h = fresh.say((), "L", Check(R), cd=True).history
    n = fresh.say(h, "T", Accept(), cd=True)
    assert n.fallback == "" and n.words == ("yes",)


def test_a_correction_is_generated_in_one_go(fresh) -> None:
    h = fresh.say((), "T", Ask(("color",)), cd=True).history
    h = fresh.say(h, "L", Tell((("color", "blue"),)), cd=True).history
    n = fresh.say(h, "T", Correct(R), cd=True)
    assert n.fallback == "", n.fallback


@pytest.mark.parametrize(("attribute", "value", "words"), [
    ("color", "red", 3), ("shape", "square", 4)])
def test_an_answer_after_dont_know_is_generated_in_context(fresh, attribute, value,
                                                           words) -> None:
    """"i don't know" takes the question as its object: the grammar reads a fragment after
    it as a clause of its own, so the value is stated, found in context (no fallback)."""
    h = fresh.say((), "T", Ask((attribute,)), cd=True).history
    h = fresh.say(h, "L", DontKnow((attribute,)), cd=True).history
    n = fresh.say(h, "T", Tell(((attribute, value),)), cd=True)
    assert n.fallback == "", n.fallback
    assert [read_act(a) for a in n.acts] == [("info", {attribute: value})]
    assert len(n.words) <= words
    assert n.lessons[-1] == Lesson((value,), (), ((value, attribute),))


def test_questions_are_worded_conventionally(fresh) -> None:
    assert fresh.say((), "L", Ask(("color", "shape")), cd=True).words[0] == "what"
    assert fresh.say((), "L", Check(R), cd=True).words[-1] == "?"


def test_the_disk_cache_is_keyed_by_the_code(tmp_path, monkeypatch) -> None:
    import tutoring.realiser as L

    before = Language().fingerprint()
    fake = tmp_path / "generator.py"
    fake.write_text("WORDS = 1\n")
    sources = (*L.key_sources(), fake)
    monkeypatch.setattr(L, "key_sources", lambda: sources)
    a = Language.on_disk(cache_dir=tmp_path)
    assert a.fingerprint() != before
    q = a.say((), "L", Ask(("color",)), cd=False)
    a.save()
    assert Language.on_disk(cache_dir=tmp_path).stored()  # same code: reused
    fake.write_text("WORDS = 3  # another version of the code\n")
    b = Language.on_disk(cache_dir=tmp_path)
    assert not b.stored() and b.say((), "L", Ask(("color",)), cd=False).words == q.words
    assert b.misses == 1


# ------------------------------------------------------------------ memo


def test_realisations_are_memoised_and_stored(tmp_path) -> None:
    a = Language.on_disk(cache_dir=tmp_path)
    q = a.say((), "L", Ask(("color",)), cd=False)
    n = a.say(q.history, "T", Tell(R), cd=False)
    assert a.say(q.history, "T", Tell(R), cd=False) is n and a.hits == 1
    a.save()
    b = Language.on_disk(cache_dir=tmp_path)
    m = b.say(b.say((), "L", Ask(("color",)), cd=False).history, "T", Tell(R), cd=False)
    assert (m.words, m.acts, b.misses) == (n.words, n.acts, 0)


def test_exchanges() -> None:
    h = (("T", Ask(("color",))), ("L", Check(R)), ("T", Accept()), ("T", Ask(("shape",))))
    assert exchange(h) == h[-1:]
    assert exchange(h[:3]) == h[:3]
    assert exchange(h[:2]) == h[:2]


def test_read_act() -> None:
    assert read_act(SpeechAct.from_text("polar(shape=square)")) == ("polar", {"shape": "square"})
    assert read_act(SpeechAct.from_text("dontknow(colour)")) == ("dontknow", {"color": None})


def test_lesson_of_a_negated_statement() -> None:
    rt = root().turn("L", "this is not red").agreed()
    assert lesson(rt) == Lesson((), ("red",), (("red", "color"),))


# ------------------------------------------------------------------ laws

COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")


@given(st.sampled_from(COLOURS), st.sampled_from(SHAPES),
       st.sampled_from([("color",), ("shape",), ("color", "shape")]))
def test_answer_resolves_the_question(colour, shape, asked) -> None:
    values = tuple((a, {"color": colour, "shape": shape}[a]) for a in asked)
    q = wh_question(asked)
    a = answer(q, values)
    assert is_subtype(a, remove(q, {"pq"}), relabel=True)
    assert is_subtype(a, value_type(values, obj="o"), relabel=True)
    assert not any(f.type == PType("question", (Path.of("o"),)) for f in a.fields)


def test_a_hedge_is_the_answer_asked(fresh) -> None:
    ctx = root().turn("T", "what shape is this ?")
    g = goals(Check(S), ctx, "L", Ask(("shape",)))[0]
    assert equivalent(g, ctx.turn("L", "errm , maybe a square ?").clauses()[-1].semantics)
    h = fresh.say((), "T", Ask(("shape",)), cd=True).history
    n = fresh.say(h, "L", Check(S), cd=True)
    assert n.fallback == "" and "is" not in n.words and _printed(n) == ("polar(shape=square)",)
    wrong = fresh.say(n.history, "T", Correct((("shape", "circle"),)), cd=True)
    assert wrong.lessons == (Lesson((), ("square",), (("square", "shape"),)),
                             Lesson(("circle",), (), (("circle", "shape"),)))


def test_books_withdraw_a_rejected_turn_under_minus_cd() -> None:
    from tutoring.goals import established
    from tutoring.realiser import Language, books

    lang = Language()
    said = lang.root(False).turn("L", "this is red")
    first = established(said)
    assert len(first) == 1
    turn, so_far = books(False, said.turns[-1].acts, said)
    assert turn == first and so_far == first
    rejected = lang.root(False).turn("T", "this is not red")
    acts = rejected.turns[-1].acts
    assert "reject" in {a.name for a in acts}
    turn2, so_far2 = books(False, acts, rejected, turn, so_far)
    assert so_far2 == turn2  # the rejected statement withdrawn
    kept = lang.root(False).turn("T", "this is a square")
    _, so_far3 = books(False, kept.turns[-1].acts, kept, turn, so_far)
    assert so_far3[: len(first)] == first  # nothing rejected: kept
    plus = lang.root(True).turn("L", "this is red")
    assert books(True, plus.turns[-1].acts, plus) == ((), established(plus))
