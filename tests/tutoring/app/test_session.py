"""The app's session logic without HTTP or a browser: dialogue, learning, new words,
persistence across a restart of the app object."""

from __future__ import annotations

import json

import pytest

from tutoring.app.errors import AppError
from tutoring.app.warm import truthful_reply as truthful


def _teach(app, agent: str, truth: dict[str, str], turns: int = 8,  # type: ignore[no-untyped-def]
           opened: dict | None = None) -> dict:
    """Teach ``truth`` truthfully in a new dialogue (or in ``opened``, one just started)."""
    d = opened if opened is not None else app.new_dialogue(agent)
    last = d["turns"][-1]["acts"] if d["turns"] else []
    r: dict = {}
    for _ in range(turns):
        r = app.turn(d["dialogue"], truthful(last, truth))
        if r["done"]:
            break
        learner = [t for t in r["turns"] if t["speaker"] == "L"]
        last = learner[-1]["acts"] if learner else []
    return {"dialogue": d["dialogue"], **r}


def test_a_dialogue_parses_the_tutor_and_the_learner_learns(make_app, source) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    assert [t["speaker"] for t in d["turns"]] == ["L"] and d["turns"][0]["acts"] == ["ask"]
    truth = source.train[0][1]
    r = app.turn(d["dialogue"], f"this is a {truth['color']} {truth['shape']}")
    tutor = r["turns"][0]
    assert tutor["ok"] and tutor["acts"] == [f"info(colour={truth['color']}, shape={truth['shape']})"]
    assert r["done"] and set(r["confidences"]) == {truth["color"], truth["shape"]}
    info = app.agent_info(agent)
    assert info["objects_seen"] == 1 and info["cost"] == pytest.approx(d["turns"][0]["cost"] + tutor["cost"])
    assert info["concepts"][truth["color"]] == {"category": "color", "examples": 1}
    with pytest.raises(AppError) as exc:
        app.turn(d["dialogue"], "yes")
    assert exc.value.status == 409


def test_confidence_in_a_taught_concept_grows(make_app, source) -> None:  # type: ignore[no-untyped-def]
    """Teaching an object raises the agent's confidence in its shape on that object: the
    degree when the dialogue starts (the concept taught on earlier objects) is below the
    degree once the dialogue has been learned from."""
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    raised: list[tuple[float, float]] = []
    for i in range(6):
        truth = source.train[i][1]
        opened = app.new_dialogue(agent)
        before = opened["confidences"].get(truth["shape"])
        r = _teach(app, agent, truth, opened=opened)
        assert r["done"]
        if before is not None:
            raised.append((before, r["confidences"][truth["shape"]]))
    assert app.agent_info(agent)["objects_seen"] == 6
    assert len(raised) >= 3 and all(after > before for before, after in raised)


def test_a_turn_that_does_not_parse_names_the_word_and_changes_nothing(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    before = app.dialogue_info(d["dialogue"])["agreed"]
    r = app.turn(d["dialogue"], "is is is the")
    assert not r["turns"][0]["ok"] and "'is'" in r["error"] or "does not" in r["error"]
    assert app.dialogue_info(d["dialogue"])["agreed"] == before
    r = app.turn(d["dialogue"], "this is a red square")
    assert r["turns"][0]["ok"] and r["done"]


def test_tutor_initiative_the_agent_answers_from_its_classifiers(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("T+UC+CD")
    d = app.new_dialogue(agent)
    assert d["turns"] == []
    r = app.turn(d["dialogue"], "what colour is this?")
    assert [t["speaker"] for t in r["turns"]] == ["T", "L"]
    assert r["turns"][1]["acts"] == ["dontknow(colour)"]  # nothing learned yet: below base


def test_a_new_colour_word_is_asked_about_added_and_learned(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "this is a pink square")
    assert r["turns"][0]["ok"] is False and "pink" in r["turns"][0]["note"]
    question = r["turns"][-1]
    assert question["speaker"] == "L" and question["acts"] == ["polar(colour=pink)"]
    assert "pink" in question["text"].split() and r["pending_word"] == "pink"
    r = app.turn(d["dialogue"], "yes")
    assert r["done"] and r["turns"][-1]["acts"] == ["info(colour=pink, shape=square)"]
    info = app.agent_info(agent)
    assert info["concepts"]["pink"] == {"category": "color", "examples": 1}
    added = [row["line"].split() for row in info["lexicon"]]
    assert [line[1] for line in added] == ["concept", "attr_adj"]
    assert all(line[0] == "pink" and line[-1] == "color" for line in added)
    # the agent now uses the word itself
    d2 = app.new_dialogue(agent)
    r2 = app.turn(d2["dialogue"], "no, it's pink") if d2["turns"] else None
    assert r2 is None or r2["turns"][0]["ok"]


def test_a_category_statement_teaches_the_word_at_once(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "magenta is a colour")
    assert r["turns"][0]["ok"] and "magenta is a color" in r["turns"][0]["note"]
    assert app.agent_info(agent)["concepts"]["magenta"]["category"] == "color"
    r = app.turn(d["dialogue"], "wooden is a material")
    assert "wooden is a material" in r["turns"][0]["note"]
    lex = [row["line"].split() for row in app.agent_info(agent)["lexicon"]]
    assert ["material", "noun", "material", "attr"] in lex
    assert app.agent_info(agent)["concepts"]["wooden"]["category"] == "material"


def test_nothing_is_lost_when_the_app_restarts(make_app, source) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    _teach(app, agent, source.train[0][1])
    d = app.new_dialogue(agent)
    app.turn(d["dialogue"], "this is a pink square")  # pending question about pink
    app.store.close()
    again = make_app()
    info = again.agent_info(agent)
    assert info["objects_seen"] == 1 and info["dialogue"] == d["dialogue"]
    old = again.dialogue_info(d["dialogue"])
    assert [t["text"] for t in old["turns"]][-1].split()[1] == "pink"
    r = again.turn(d["dialogue"], "yes")
    assert r["done"] and again.agent_info(agent)["concepts"]["pink"]["examples"] == 1
    before = again.agent(agent).learner.classifiers.concepts
    again.store.close()
    third = make_app()
    assert third.agent(agent).learner.classifiers.concepts == before


def test_accuracy_is_measured_after_every_ten_dialogues(make_app, source) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L-UC+CD")
    for i in range(10):
        _teach(app, agent, source.train[i][1])
    info = app.agent_info(agent)
    assert info["objects_seen"] == 10 and info["accuracy_curve"][0][0] == 10
    assert 0.0 < info["accuracy"] <= 1.0


def test_export_and_import_give_the_same_agent(make_app, source) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    _teach(app, agent, source.train[0][1])
    app.turn(app.new_dialogue(agent)["dialogue"], "magenta is a colour")
    text = app.export(agent)
    lines = [json.loads(x) for x in text.splitlines()]
    assert lines[0]["type"] == "agent" and lines[-1]["type"] == "end"
    assert [x["type"] for x in lines[1:-1] if x["type"] == "dialogue"] == ["dialogue", "dialogue"]
    copy = app.import_jsonl(text)
    a, b = app.agent_info(agent), app.agent_info(copy)
    assert a["concepts"] == b["concepts"] and a["lexicon"] == b["lexicon"] and copy != agent
    with pytest.raises(AppError):
        app.import_jsonl(text.replace('attr_adj', 'evil_template'))


def test_a_taught_category_is_asked_about_stated_and_learned(make_app) -> None:  # type: ignore[no-untyped-def]
    from tutoring.conditions import Thresholds

    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    assert d["turns"][0]["acts"] == ["ask"]
    r = app.turn(d["dialogue"], "this is a red square")
    assert r["done"]
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "wooden is a material")
    assert "wooden is a material" in r["turns"][0]["note"]
    # the agent knows colour and shape here, the new category not at all: it asks about it
    asked = r["turns"][-1]
    assert asked["speaker"] == "L" and asked["acts"] == ["ask(material)"]
    assert "material" in asked["text"].split()
    r = app.turn(d["dialogue"], "this is wooden")
    assert r["turns"][0]["acts"] == ["info(material=wooden)"] and r["done"]
    assert app.agent_info(agent)["concepts"]["wooden"] == {"category": "material", "examples": 1}
    # asked, it answers by its thresholds: confident, unsure (a hedge), below base
    run = app.agent(agent)
    for thresholds, act in ((Thresholds(0.0, 0.0), "info(material=wooden)"),
                            (Thresholds(0.0, 1.0), "polar(material=wooden)"),
                            (Thresholds(1.0, 1.0), "dontknow")):
        run.learner.thresholds = thresholds
        d = app.new_dialogue(agent)
        r = app.turn(d["dialogue"], "what material is this?")
        assert r["turns"][0]["acts"] == ["ask(material)"]
        assert r["turns"][-1]["speaker"] == "L" and act in r["turns"][-1]["acts"], r["turns"]


def test_a_polar_question_is_answered_by_the_learners_policy(make_app) -> None:  # type: ignore[no-untyped-def]
    from tutoring.conditions import Thresholds

    app = make_app()
    agent = app.create_agent("T+UC+CD")
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "is this red?")
    assert "dontknow" in r["turns"][-1]["acts"]  # below base, as for "what colour is this?"
    app.turn(d["dialogue"], "it is red")
    app.next_object(d["dialogue"])
    run = app.agent(agent)
    run.learner.thresholds = Thresholds(0.0, 0.0)
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "is this blue?")
    # confident, the policy states its own belief (it knows only red)
    assert r["turns"][-1]["acts"] == ["info(colour=red)"]


def test_a_word_left_unexplained_does_not_trap_the_dialogue(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "blarg frobnicate")
    assert r["pending_word"] == "blarg"
    r = app.turn(d["dialogue"], "this is a blue triangle")
    assert r["pending_word"] is None and "unlearned" in r["turns"][0]["note"]
    assert r["turns"][0]["acts"] == ["info(colour=blue, shape=triangle)"] and r["done"]


def test_a_turn_with_no_move_says_so(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("T+UC+CD")
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "red red is")
    assert r["turns"][0]["ok"] and "no move" in r["turns"][0]["note"]


def test_the_studys_two_sentence_correction_is_read_as_one_turn(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("T-UC-CD")
    d = app.new_dialogue(agent)
    app.turn(d["dialogue"], "what color is this ?")
    app.turn(d["dialogue"], "this is blue")
    app.next_object(d["dialogue"])
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "what color is this ?")
    assert r["turns"][-1]["acts"] == ["info(colour=blue)"]  # -UC: it states its guess
    r = app.turn(d["dialogue"], "this is not blue this is orange")
    assert r["turns"][0]["ok"] and r["turns"][0]["acts"] == ["reject", "info(colour=orange)"]
    assert r["turns"][0]["cost"] > 0
    # rebuilt from the store after a restart, the turn is read the same way
    before = app.dialogue(d["dialogue"])
    after = make_app().dialogue(d["dialogue"])
    assert len(after.contexts) == len(before.contexts)
    assert str(after.agreed_type) == str(before.agreed_type)


def test_minus_cd_a_statement_restated_confirms_it(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L-UC-CD")
    d = app.new_dialogue(agent)
    app.turn(d["dialogue"], "this is a red square")
    d = app.new_dialogue(agent)
    assert d["turns"][0]["text"] == "this is a red square"  # -UC: it states its guess
    r = app.turn(d["dialogue"], "this is a red square")  # the study's -CD confirmation
    assert r["done"] and [t["speaker"] for t in r["turns"]] == ["T"]


def test_a_failure_while_storing_a_turn_leaves_the_dialogue_as_stored(make_app, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    import sqlite3

    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    before = json.loads(json.dumps(app.dialogue_info(d["dialogue"])))

    def fail(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise sqlite3.OperationalError("disk I/O error")

    with monkeypatch.context() as m:
        m.setattr(app.store, "add_turns", fail)
        with pytest.raises(sqlite3.OperationalError):
            app.turn(d["dialogue"], "this is a red square")
    after = app.dialogue_info(d["dialogue"])
    assert after["turns"] == before["turns"] and after["done"] is False
    assert app.agent_info(agent)["objects_seen"] == 0
    assert app.turn(d["dialogue"], "this is a red square")["turns"][0]["ok"]


def test_a_second_new_word_waits_for_the_first(make_app) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    agent = app.create_agent("L+UC+CD")
    d = app.new_dialogue(agent)
    r = app.turn(d["dialogue"], "this is a pink square")
    assert r["pending_word"] == "pink"
    r = app.turn(d["dialogue"], "no, it's magenta")
    assert r["turns"][0]["ok"] is False and "'pink'" in r["turns"][0]["note"]
    assert r["pending_word"] == "pink"
    r = app.turn(d["dialogue"], "yes")
    assert app.agent_info(agent)["concepts"]["pink"]["category"] == "color"
