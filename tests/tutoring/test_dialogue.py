"""One tutoring dialogue in each condition, end to end through the grammar: what is
agreed is learned, the cost is the table's, -CD is full sentences, +UC asks for the next
object when confident, a wrong confident statement is corrected at C_crt + C_inf, and
what is learned does not depend on context-dependency.

The language side is memoised (on disk too: the first run generates, later runs replay)."""

from __future__ import annotations

import numpy as np
import pytest

from ds_grammar.dialogue.context import DialogueContext
from grounding.classifiers import ClassifierSettings
from grounding.learning import update
from tutoring.conditions import CONDITIONS, Condition, Thresholds
from tutoring.costs import DEFAULT_COSTS, CostTable
from tutoring.dialogue import DialogueRecord, tutoring_dialogue
from tutoring.learner import DEFAULT_THRESHOLDS, Learner
from tutoring.moves import PUNCTUATION, read_act
from tutoring.realiser import default_language
from tutoring.tutor import Tutor

RS, BC = np.array([1.0, 0, 1, 0]), np.array([0, 1.0, 0, 1])
RED_SQUARE = {"color": "red", "shape": "square"}
BLUE_CIRCLE = {"color": "blue", "shape": "circle"}
CATEGORY = ClassifierSettings(negatives="category")


def words(text: str) -> int:
    return sum(1 for w in text.split() if w not in PUNCTUATION)


def acts(record: DialogueRecord, speaker: str) -> list[tuple[str, dict[str, str | None]]]:
    return [read_act(a) for t in record.turns if t.speaker == speaker for a in t.acts]


def trained(condition: str, thresholds: Thresholds = DEFAULT_THRESHOLDS, n: int = 40,
            only_red_square: bool = False) -> Learner:
    learner = Learner(Condition.parse(condition), thresholds, CATEGORY)
    cs = learner.classifiers
    known = (("red", "color"), ("square", "shape")) if only_red_square else (
        ("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape"))
    for c, g in known:
        cs.set_category(c, g)
    for _ in range(n):
        update(cs, RS, ["red", "square"])
        if not only_red_square:
            update(cs, BC, ["blue", "circle"])
    return learner


@pytest.fixture(scope="module")
def lang():
    return default_language()


@pytest.mark.parametrize("condition", CONDITIONS, ids=lambda c: c.name)
def test_an_untrained_learner_learns_a_red_square_in_every_condition(condition, lang) -> None:
    learner = Learner(condition)
    r = tutoring_dialogue(learner, Tutor(), RS, RED_SQUARE, language=lang)
    cs = learner.classifiers
    assert cs.counts("red")[0] >= 1 and cs.counts("square")[0] >= 1
    assert (cs.category("red"), cs.category("square")) == ("color", "shape")
    assert "red" in r.agreed and "square" in r.agreed
    assert r.updates >= 2
    # what the tutor gave: both values, once each; the learner only asked or did not know
    given = {k: v for n, s in acts(r, "T") if n == "info" for k, v in s.items()}
    assert given == RED_SQUARE
    # the cost is Table 1's for this exchange: 2 x C_inf, 1 per tutor word, 0.5 per learner word
    tutor_words = sum(words(t.text) for t in r.turns if t.speaker == "T")
    learner_words = sum(words(t.text) for t in r.turns if t.speaker == "L")
    assert r.cost == pytest.approx(2 * 1.0 + tutor_words + 0.5 * learner_words)
    assert r.cost == pytest.approx(sum(t.cost for t in r.turns))
    if condition.initiative == "tutor":
        assert [n for n, _ in acts(r, "L")] == ["dontknow", "dontknow"]
    else:
        assert [n for n, _ in acts(r, "L")] == ["ask"]


@pytest.mark.parametrize("condition", [c for c in CONDITIONS if not c.context_dependent],
                         ids=lambda c: c.name)
def test_minus_cd_turns_are_full_sentences(condition, lang) -> None:
    learner = trained(condition.name, Thresholds(0.5, 1.0))
    for x, truth in ((RS, RED_SQUARE), (BC, BLUE_CIRCLE), (RS, RED_SQUARE)):
        r = tutoring_dialogue(learner, Tutor(), x, truth, language=lang)
        for t in r.turns:
            alone = DialogueContext.new(participants=("T", "L"), cd=False).turn(t.speaker, t.text)
            assert alone.turns[-1].ok, f"{t.text!r} is no full sentence"


def test_plus_cd_answers_are_short(lang) -> None:
    r = tutoring_dialogue(Learner(Condition.parse("L+UC+CD")), Tutor(), RS, RED_SQUARE,
                          language=lang)
    assert [t.speaker for t in r.turns] == ["L", "T"]
    answer = r.turns[1]
    assert "this" not in answer.text.split() and "is" not in answer.text.split()


def test_a_confident_learner_with_initiative_and_uc_skips_the_tutor(lang) -> None:
    learner = trained("L+UC+CD")
    r = tutoring_dialogue(learner, Tutor(), RS, RED_SQUARE, language=lang)
    # confident about everything: it asks for the next object, which the tutor parses
    assert [t.speaker for t in r.turns] == ["L"] and [n for n, _ in acts(r, "L")] == ["next"]
    assert r.cost == pytest.approx(DEFAULT_COSTS.parse_word * words(r.turns[0].text))
    assert r.updates == 0
    # more sure of the colour than of the shape, the positive threshold between the two:
    # the colour is not discussed, the shape is checked, then it asks for the next object
    for _ in range(20):
        update(learner.classifiers, RS, ["red"])
    dc, ds = (learner.belief(RS, a).degree for a in ("color", "shape"))
    assert dc is not None and ds is not None and dc > ds
    learner.thresholds = Thresholds(0.5, (dc + ds) / 2)
    unsure = "shape"
    r = tutoring_dialogue(learner, Tutor(), RS, RED_SQUARE, language=lang)
    mentioned = {k for t in r.turns for a in t.acts for k in read_act(a)[1]}
    assert mentioned == {unsure}
    assert [n for n, _ in acts(r, "L")] == ["polar", "next"]
    assert [n for n, _ in acts(r, "T")] in (["accept"], ["info"])  # -CD-style restating too


@pytest.mark.parametrize("name", ["L-UC+CD", "L-UC-CD", "T-UC+CD", "T-UC-CD"])
def test_a_wrong_confident_statement_is_corrected_at_c_crt_and_c_inf(name, lang) -> None:
    # only red and square known: the learner is sure a blue circle is a red square
    learner = trained(name, n=1, only_red_square=True)
    r = tutoring_dialogue(learner, Tutor(), BC, BLUE_CIRCLE, language=lang)
    corrections = [t for t in r.turns if t.speaker == "T"
                   and any(read_act(a)[0] == "reject" for a in t.acts)
                   and any(read_act(a)[0] == "info" for a in t.acts)]
    assert corrections, r.text
    for t in corrections:
        corrected = sum(len(read_act(a)[1]) for a in t.acts if read_act(a)[0] == "info")
        per = DEFAULT_COSTS.correct + DEFAULT_COSTS.inform
        assert t.cost == pytest.approx(words(t.text) + corrected * per)
    expensive = CostTable(correct=5.0)
    learner2 = trained(name, n=1, only_red_square=True)
    r2 = tutoring_dialogue(learner2, Tutor(), BC, BLUE_CIRCLE, language=lang, costs=expensive)
    assert r2.cost == pytest.approx(r.cost + 4.0 * 2)
    assert learner.classifiers.counts("blue")[0] == 1 and learner.classifiers.counts("circle")[0] == 1


def test_a_rejected_polar_question_is_a_negative_example(lang) -> None:
    learner = trained("L+UC+CD", Thresholds(0.0, 1.0), n=1, only_red_square=True)
    before = learner.classifiers.counts("red")
    r = tutoring_dialogue(learner, Tutor(), BC, BLUE_CIRCLE, language=lang)
    names = [n for n, _ in acts(r, "T")]
    assert "reject" in names
    assert learner.classifiers.counts("red")[1] > before[1]
    assert learner.classifiers.counts("blue")[0] == 1


def test_dialogues_are_deterministic(lang) -> None:
    a = tutoring_dialogue(trained("T+UC+CD", Thresholds(0.5, 1.0)), Tutor(), RS, RED_SQUARE,
                          language=lang, rng=np.random.default_rng(3))
    b = tutoring_dialogue(trained("T+UC+CD", Thresholds(0.5, 1.0)), Tutor(), RS, RED_SQUARE,
                          language=lang, rng=np.random.default_rng(3))
    assert a == b


def test_the_truth_may_say_colour(lang) -> None:
    r = tutoring_dialogue(Learner(Condition.parse("L+UC+CD")), Tutor(), RS,
                          {"colour": "red", "shape": "square"}, language=lang)
    assert "red" in r.agreed


def test_a_learner_move_the_grammar_cannot_realise_is_replaced_by_a_question(lang) -> None:
    from tutoring.moves import Check, LanguageError
    from tutoring.realiser import Language

    class NoChecks(Language):
        def say(self, history, speaker, move, *, cd):
            if isinstance(move, Check):
                raise LanguageError("no checks today")
            return lang.say(history, speaker, move, cd=cd)

    learner = trained("L+UC+CD", Thresholds(0.5, 1.0))
    r = tutoring_dialogue(learner, Tutor(), RS, RED_SQUARE, language=NoChecks())
    assert [n for n, _ in acts(r, "L")] == ["ask", "ask"]
    assert len(r.fallbacks) == 2 and "no checks today" in r.fallbacks[0]
    assert "red" in r.agreed and "square" in r.agreed


def test_minus_cd_corrections_say_what_is_rejected_in_full(lang) -> None:
    learner = trained("L+UC-CD", Thresholds(0.0, 1.0), n=1, only_red_square=True)
    r = tutoring_dialogue(learner, Tutor(), BC, BLUE_CIRCLE, language=lang)
    correction = next(t for t in r.turns if t.speaker == "T")
    assert correction.text.startswith("this is not red") and "blue" in correction.text
    assert [read_act(a)[0] for a in correction.acts] == ["reject", "info"]
    assert correction.cost == pytest.approx(words(correction.text) + DEFAULT_COSTS.ack
                                            + DEFAULT_COSTS.inform)
    assert learner.classifiers.counts("red")[1] == 1  # the negative, as under +CD


def _learner_states() -> list[tuple[str, Thresholds, int, bool]]:
    return [(cond, th, n, only) for cond in ("L+UC", "L-UC", "T+UC", "T-UC")
            for th, n, only in ((Thresholds(0.5, 1.0), 1, True), (Thresholds(0.0, 1.0), 1, True),
                                (DEFAULT_THRESHOLDS, 40, False), (Thresholds(0.5, 1.0), 3, False))]


@pytest.mark.parametrize("state", _learner_states(), ids=str)
def test_what_is_learned_does_not_depend_on_context_dependency(state, lang) -> None:
    """Law: the same learner, the same object, +CD and -CD: the same evidence learned
    (context-dependency changes the words, not what the dialogue establishes)."""
    cond, th, n, only = state
    learned = []
    for cd in ("+CD", "-CD"):
        learner = trained(cond + cd, th, n=n, only_red_square=only)
        before = {c: learner.classifiers.counts(c) for c in ("red", "blue", "square", "circle")}
        r = tutoring_dialogue(learner, Tutor(), BC, BLUE_CIRCLE, language=lang,
                              rng=np.random.default_rng(0))
        after = {c: learner.classifiers.counts(c) for c in ("red", "blue", "square", "circle")}
        learned.append((before, after, r.updates))
    assert learned[0] == learned[1]


# ------------------------------------------------------------------ the step-wise API
def _trained(condition: str, concepts: dict[str, str], x: np.ndarray, n: int) -> Learner:
    learner = Learner(Condition.parse(condition))
    for c, g in concepts.items():
        learner.classifiers.set_category(c, g)
    for _ in range(n):
        update(learner.classifiers, x, list(concepts))
    return learner


def test_settle_keeps_the_studys_books() -> None:
    from tutoring.dialogue import settle
    from tutoring.moves import Ask, Check, Correct, Reject, Tell

    red = (("color", "red"),)
    agreed: dict[str, str] = {}
    excluded: dict[str, set[str]] = {}
    settle(agreed, excluded, Check(red), Reject())
    assert excluded == {"color": {"red"}} and agreed == {}
    settle(agreed, excluded, Check((("color", "blue"),)), Correct((("color", "green"),)))
    assert agreed == {"color": "green"} and excluded["color"] == {"red", "blue"}
    settle(agreed, excluded, Ask(("shape",)), Tell((("shape", "square"),)))
    assert agreed == {"color": "green", "shape": "square"}
    settle(agreed, excluded, None, Tell((("material", "wooden"),)))  # told unasked
    assert agreed["material"] == "wooden"


def test_a_new_learner_asks_and_answers_i_dont_know() -> None:
    from tutoring.dialogue import learner_turn
    from tutoring.moves import Ask, DontKnow

    learner = Learner(Condition.parse("L+UC+CD"))
    x = np.ones(4)
    assert learner_turn(learner, x, None, {}, {}, talked=False) == Ask(("color", "shape"))
    assert learner_turn(learner, x, Ask(("color",)), {}, {}, talked=True) == DontKnow(("color",))
    tutor_led = Learner(Condition.parse("T+UC+CD"))
    assert learner_turn(tutor_led, x, None, {}, {}, talked=False) is None


def test_a_polar_question_is_answered_by_the_learners_policy() -> None:
    from tutoring.dialogue import learner_turn
    from tutoring.moves import Check

    x = np.array([1.0, 0.0, 1.0, 0.0])
    for condition in ("L+UC+CD", "T-UC-CD"):
        for n in (0, 1, 40):
            learner = _trained(condition, {"red": "color", "square": "shape"}, x, n)
            asked = Check((("color", "blue"),))
            assert learner_turn(learner, x, asked, {}, {}, talked=True) == \
                learner.respond(x, ("color",), {})


def test_the_learner_asks_about_every_category_it_is_given() -> None:
    from tutoring.dialogue import Steps
    from tutoring.moves import Ask, Next, Tell

    x = np.array([1.0, 0.0, 1.0, 0.0])
    learner = _trained("L+UC+CD", {"red": "color", "square": "shape"}, x, 40)
    learner.classifiers.set_category("wooden", "material")  # taught, never trained
    study = Steps(learner, x)
    assert study.learner_turn(talked=False) == Next()  # the study's two: nothing to ask
    steps = Steps(learner, x, ("color", "shape", "material"))
    assert steps.learner_turn(talked=False) == Ask(("material",))
    steps.learner_said(Ask(("material",)))
    steps.tutor_said(Tell((("material", "wooden"),)))
    assert steps.agreed == {"material": "wooden"} and not steps.settled
    assert steps.finish([_lesson("wooden")]) == 1
    assert learner.classifiers.degree("wooden", x) is not None


def _lesson(concept: str):  # type: ignore[no-untyped-def]
    from tutoring.grounded import Lesson

    return Lesson((concept,), (), ())


def test_answers_about_several_attributes_are_joined() -> None:
    from tutoring.dialogue import learner_turn
    from tutoring.moves import Ask, Check, DontKnow, Tell

    red, square = (("color", "red"),), (("shape", "square"),)

    class Says:  # a learner whose answers per attribute are given
        condition = Condition.parse("T+UC+CD")

        def __init__(self, **answers: object) -> None:
            self.answers = answers

        def respond(self, x: object, asked: tuple[str, ...], excluded: object) -> object:
            return self.answers[asked[0]]

    def joined(color: object, shape: object) -> object:
        return learner_turn(Says(color=color, shape=shape), np.zeros(2),  # type: ignore[arg-type]
                            Ask(("color", "shape")), {}, {}, talked=True)

    assert joined(Tell(red), Tell(square)) == Tell(red + square)
    assert joined(Check(red), Tell(square)) == Check(red + square)  # unsure of a part
    assert joined(DontKnow(("color",)), Tell(square)) == Tell(square)
    assert joined(DontKnow(("color",)), DontKnow(("shape",))) == DontKnow(("color", "shape"))
