"""The simulated tutor: truthful, helpful, omniscient, one policy for all conditions."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tutoring.moves import Accept, Ask, Check, Correct, DontKnow, Next, Reject, Tell
from tutoring.tutor import Tutor

TRUTH = {"color": "red", "shape": "square"}
R, B = (("color", "red"),), (("color", "blue"),)


@pytest.mark.parametrize("initiative", ["learner", "tutor"])
def test_it_answers_every_question_truthfully(initiative: str) -> None:
    t = Tutor()
    assert t.respond(TRUTH, Ask(("color",)), initiative=initiative) == Tell(R)
    assert t.respond(TRUTH, Ask(("shape",)), initiative=initiative) == Tell((("shape", "square"),))
    assert t.respond(TRUTH, Ask(("color", "shape")), initiative=initiative) == Tell(
        (("color", "red"), ("shape", "square")))
    assert t.respond(TRUTH, DontKnow(("color",)), initiative=initiative) == Tell(R)


def test_it_confirms_what_is_right() -> None:
    t = Tutor()
    for initiative in ("learner", "tutor"):
        assert t.respond(TRUTH, Check(R), initiative=initiative) == Accept()
        assert t.respond(TRUTH, Tell((("color", "red"), ("shape", "square"))),
                         initiative=initiative) == Accept()


def test_it_corrects_a_wrong_polar_question_and_a_wrong_statement_alike() -> None:
    t = Tutor()
    assert t.respond(TRUTH, Check(B), initiative="learner") == Correct(R)
    assert t.respond(TRUTH, Tell(B), initiative="learner") == Correct(R)
    assert t.respond(TRUTH, Tell((("color", "red"), ("shape", "circle"))),
                     initiative="learner") == Correct((("color", "red"), ("shape", "square")))


_COLOURS = ("red", "blue", "green")
_SHAPES = ("square", "circle")
_moves = st.one_of(
    st.sampled_from([Ask(("color",)), Ask(("shape",)), Ask(("color", "shape")),
                     DontKnow(("color",)), DontKnow(("shape",)), Next(), Accept(), Reject()]),
    st.builds(lambda c: Check((("color", c),)), st.sampled_from(_COLOURS)),
    st.builds(lambda s: Check((("shape", s),)), st.sampled_from(_SHAPES)),
    st.builds(lambda c, s: Tell((("color", c), ("shape", s))), st.sampled_from(_COLOURS),
              st.sampled_from(_SHAPES)),
)


@given(_moves, st.sampled_from(_COLOURS), st.sampled_from(_SHAPES))
def test_the_policy_does_not_depend_on_the_initiative(move: object, colour: str,
                                                      shape: str) -> None:
    truth = {"color": colour, "shape": shape}
    t = Tutor()
    reply = t.respond(truth, move, initiative="learner")  # type: ignore[arg-type]
    assert reply == t.respond(truth, move, initiative="tutor")  # type: ignore[arg-type]
    # truthful: whatever it states is the truth; it never merely rejects
    if isinstance(reply, (Tell, Correct)):
        assert all(truth[a] == v for a, v in reply.values)
    assert not isinstance(reply, Reject)


def test_nothing_to_answer_after_next() -> None:
    assert Tutor().respond(TRUTH, Next(), initiative="learner") is None


def test_it_asks_about_what_is_not_agreed_in_its_order() -> None:
    t = Tutor()
    assert t.initiate({}) == Ask(("color",))
    assert t.initiate({"color": "red"}) == Ask(("shape",))
    assert t.initiate(TRUTH) is None
    assert t.initiate({}, order=("shape", "color")) == Ask(("shape",))


def test_the_order_varies_only_with_an_explicit_seeded_rng() -> None:
    t = Tutor()
    assert t.order() == ("color", "shape")
    orders = [t.order(np.random.default_rng(s)) for s in range(20)]
    assert set(orders) == {("color", "shape"), ("shape", "color")}
    assert orders == [t.order(np.random.default_rng(s)) for s in range(20)]
