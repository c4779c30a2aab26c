from __future__ import annotations

import numpy as np

from ds_grammar.dialogue.speech_acts import SpeechAct
from tutoring.app import study
from tutoring.app.study import learner_move, move_from_json, move_json, settle
from tutoring.conditions import Condition
from tutoring.learner import Learner
from tutoring.moves import Accept, Ask, Check, Correct, DontKnow, Next, Reject, Tell

RED = (("color", "red"),)


def tutor_move(acts: tuple[str, ...], *args: object, **kwargs: object) -> object:
    """:func:`tutoring.app.study.tutor_move` with the acts written as printed."""
    return study.tutor_move(tuple(SpeechAct.from_text(a) for a in acts), *args, **kwargs)


def test_the_tutors_move_is_read_off_the_acts_relative_to_the_learners_move() -> None:
    assert tutor_move(("accept",), Check(RED)) == Accept()
    assert tutor_move(("reject",), Check(RED)) == Reject()
    assert tutor_move(("reject", "info(colour=blue)"), Check(RED)) == Correct((("color", "blue"),))
    assert tutor_move(("info(colour=blue)",), Tell(RED)) == Correct((("color", "blue"),))
    assert tutor_move(("info(colour=red)",), Ask(("color",))) == Tell(RED)
    assert tutor_move(("ask",), None) == Ask(("color", "shape"))
    assert tutor_move(("polar(colour=red)",), None) == Check(RED)
    assert tutor_move(("next",), Check(RED)) == Next()
    assert tutor_move(("ack",), None) is None


def test_a_value_not_said_of_the_object_is_no_information() -> None:
    # "red is a colour": the acts name red, the clause says nothing about the object
    assert tutor_move(("info(colour=red)",), Ask(("color",)), about=set()) is None
    assert tutor_move(("info(colour=red)",), Ask(("color",)), about={"red"}) == Tell(RED)


def test_settle_keeps_the_studys_books() -> None:
    agreed: dict[str, str] = {}
    excluded: dict[str, set[str]] = {}
    settle(agreed, excluded, Check(RED), Reject())
    assert excluded == {"color": {"red"}} and agreed == {}
    settle(agreed, excluded, Check((("color", "blue"),)), Correct((("color", "green"),)))
    assert agreed == {"color": "green"} and excluded["color"] == {"red", "blue"}
    settle(agreed, excluded, Ask(("shape",)), Tell((("shape", "square"),)))
    assert agreed == {"color": "green", "shape": "square"}


def test_moves_survive_json() -> None:
    for m in (Ask(("color",)), Check(RED), Tell(RED), DontKnow(("shape",)), Accept(), Reject(),
              Correct(RED), Next()):
        assert move_from_json(move_json(m)) == m


def test_a_new_learner_asks_and_answers_i_dont_know() -> None:
    learner = Learner(Condition.parse("L+UC+CD"))
    x = np.ones(4)
    assert learner_move(learner, x, None, {}, {}, talked=False) == Ask(("color", "shape"))
    assert learner_move(learner, x, Ask(("color",)), {}, {}, talked=True) == DontKnow(("color",))
    tutor_led = Learner(Condition.parse("T+UC+CD"))
    assert learner_move(tutor_led, x, None, {}, {}, talked=False) is None
