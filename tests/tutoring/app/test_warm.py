"""The start-up warm-up: the in-process part, and the background tutoring that fills the
realiser's memo."""

from __future__ import annotations

import pytest

from tests.tutoring.app.conftest import truthful
from tutoring.app.warm import start_warming, truthful_reply, warm


@pytest.mark.parametrize("acts", [["ask(colour)"], ["ask(shape)"], ["ask"], ["polar(colour=red)"],
                                  ["polar(colour=blue)"], ["info(colour=red, shape=circle)"], []])
def test_the_warm_up_answers_as_the_tests_truthful_person(acts: list[str]) -> None:
    truth = {"color": "red", "shape": "square"}
    assert truthful_reply(acts, truth) == truthful(acts, truth)


def test_no_warm_up_without_a_memo_on_disk(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setenv("DSTTR_LANGUAGE_DISK", "0")
    assert start_warming("L+UC+CD") is None


def test_warming_tutors_and_leaves_realisations_in_the_memo() -> None:
    from tutoring.realiser import default_language

    assert warm("L+UC+CD", dialogues=2) == default_language().stored() > 0


def test_an_app_warmed_up_answers_as_before(make_app, source) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    app.warm_up()
    agent = app.create_agent()
    d = app.new_dialogue(agent)
    truth = source.train[0][1]
    r = app.turn(d["dialogue"], f"this is a {truth['color']} {truth['shape']}")
    assert r["turns"][0]["ok"] and r["turns"][0]["acts"][0].startswith("info(")
