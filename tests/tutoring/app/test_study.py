from __future__ import annotations

from ds_grammar.dialogue.speech_acts import SpeechAct
from tutoring.app import study
from tutoring.app.study import move_from_json, move_json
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


def test_moves_survive_json() -> None:
    for m in (Ask(("color",)), Check(RED), Tell(RED), DontKnow(("shape",)), Accept(), Reject(),
              Correct(RED), Next()):
        assert move_from_json(move_json(m)) == m


def test_a_category_the_agent_knows_is_read_like_the_studys() -> None:
    cats = ("color", "shape", "material")
    wooden = (("material", "wooden"),)
    assert tutor_move(("info(material=wooden)",), Ask(("material",)), categories=cats) == Tell(wooden)
    assert tutor_move(("polar(material=wooden)",), None, categories=cats) == Check(wooden)
    assert tutor_move(("ask(material)",), None, categories=cats) == Ask(("material",))
    assert tutor_move(("info(material=metal)",), Check(wooden), categories=cats) == \
        Correct((("material", "metal"),))
    assert tutor_move(("ask",), None, categories=cats) == Ask(cats)
    # a category the agent does not know is no information
    assert tutor_move(("info(material=wooden)",), Ask(("color",))) is None
