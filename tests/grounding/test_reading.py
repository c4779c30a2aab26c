"""The predicative reading of a DS parse: the copula's sides identified, deixis bound."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from grounding.reading import Reading, predicative
from tests.grounding.conftest import EN, dylan_what, en, manifest, ptype, rt


def test_copula_identifies_subject_and_object() -> None:
    r = predicative(en("this is a red square ."), focus="o1")
    assert r == Reading(rt(("pred1", ptype("square", "x1")), ("p6", ptype("shape", "pred1")),
                           ("p4", ptype("red", "x1")), ("p5", ptype("color", "p4")),
                           ("x1", manifest("o1"))), (), False, False)
    # a named value becomes the subject's property, in the adjective's form
    assert predicative(en("this is red ."), focus="o1").record_type == rt(
        ("x2", ptype("red", "x1")), ("p4", ptype("color", "x2")), ("x1", manifest("o1")))
    assert predicative(en("this is not red ."), focus="o1").negated
    # without a focus 'this' stays as it is; a wh-question's value keeps its clause
    assert predicative(en("this is red .")).record_type.get("x1") == manifest("this")
    wh = predicative(en("what color is this ?"), focus="o1")
    assert wh.asked == ("x1",) and not wh.polar and "e1" not in wh.record_type
    assert wh.record_type.get("p3") == ptype("eq", "x2", "x1")


def test_dylan_questions_read_as_before() -> None:
    q = dylan_what("color")
    r = predicative(q, focus="o1")
    assert r.asked == ("pred1",) and not r.polar and not r.negated
    assert [f.label for f in r.record_type.fields] == ["x5", "pred1", "head", "p6", "p15", "p9"]


@given(st.sampled_from(sorted(EN)), st.sampled_from([None, "o1"]))
def test_predicative_form_is_idempotent(utterance: str, focus: str | None) -> None:
    once = predicative(en(utterance), focus=focus)
    twice = predicative(once.record_type, focus=focus)
    assert twice.record_type == once.record_type


