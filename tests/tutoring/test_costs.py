"""The tutor's cost of a turn, from its acts and words (paper Table 1)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ds_grammar.dialogue.speech_acts import SpeechAct
from tutoring import costs as C
from tutoring.costs import DEFAULT_COSTS, CostTable


def _acts(texts: tuple[str, ...]) -> tuple[SpeechAct, ...]:
    return tuple(SpeechAct.from_text(t) for t in texts)


def turn_cost(speaker: str, acts: tuple[str, ...], words: tuple[str, ...] | list[str], *,
              answering: tuple[str, ...] = (), costs: CostTable = DEFAULT_COSTS) -> float:
    """:func:`tutoring.costs.turn_cost` with the acts written as printed."""
    return C.turn_cost(speaker, _acts(acts), words, answering=_acts(answering), costs=costs)


def proposal(acts: tuple[str, ...]) -> tuple[str, dict[str, str]]:
    return C.proposal(_acts(acts))


def test_the_default_table_is_the_papers() -> None:
    assert attrs_tuple(DEFAULT_COSTS) == (1.0, 0.25, 1.0, 0.5, 1.0)


def attrs_tuple(t: CostTable) -> tuple[float, ...]:
    return (t.inform, t.ack, t.correct, t.parse_word, t.produce_word)


def test_the_tutor_parses_the_learners_words_at_half_a_word() -> None:
    assert turn_cost("L", ("ask(colour)",), ("what", "color", "is", "this", "?")) == 2.0
    assert turn_cost("L", ("next",), ("next",)) == 0.5


def test_informing_costs_one_per_value_plus_the_words() -> None:
    assert turn_cost("T", ("info(colour=red, shape=square)",), ("red", "square"),
                     answering=("ask",)) == 2 + 2 * 1.0
    assert turn_cost("T", ("info(colour=red)",), ("this", "is", "red", "."),
                     answering=("dontknow",)) == 3 + 1.0


def test_a_confirmation_or_rejection_of_a_polar_question_is_an_ack() -> None:
    polar = ("polar(colour=red)",)
    assert turn_cost("T", ("accept",), ("yes",), answering=polar) == 1 + 0.25
    assert turn_cost("T", ("reject",), ("no",), answering=polar) == 1 + 0.25
    # -CD: confirming by restating the proposed value is still one confirmation
    assert turn_cost("T", ("info(colour=red)",), ("this", "is", "red"), answering=polar) == 3.25
    assert turn_cost("T", ("reject",), ("this", "is", "not", "red"), answering=polar) == 4.25


def test_correcting_a_statement_costs_more_than_correcting_a_polar_question() -> None:
    words = ("no", ",", "it", "is", "blue")
    acts = ("reject", "info(colour=blue)")
    statement = turn_cost("T", acts, words, answering=("info(colour=red)",))
    polar = turn_cost("T", acts, words, answering=("polar(colour=red)",))
    assert statement == 4 + 1.0 + 1.0 and polar == 4 + 0.25 + 1.0 and statement > polar
    # -CD: the rejection and the value said in full sentences, one turn
    full = ("this", "is", "not", "red", ".", "this", "is", "blue")
    assert turn_cost("T", ("reject", "info(colour=blue)"), full,
                     answering=("polar(colour=red)",)) == 7 + 1.25


def test_only_the_attributes_corrected_cost_a_correction() -> None:
    # "this is a red circle" - "no , it is a red square": one attribute corrected
    cost = turn_cost("T", ("reject", "info(colour=red, shape=square)"),
                     ("no", "it", "is", "a", "red", "square"),
                     answering=("info(colour=red, shape=circle)",))
    assert cost == 6 + 2.0
    both = turn_cost("T", ("reject", "info(colour=blue, shape=square)"), ("no", "blue", "square"),
                     answering=("info(colour=red, shape=circle)",))
    assert both == 3 + 2 * 2.0


def test_a_corrected_hedge_is_an_ack_and_an_inform() -> None:
    assert turn_cost("T", ("reject", "info(shape=circle)"), ("no", "a", "circle"),
                     answering=("polar(shape=square)",)) == 3 + 0.25 + 1.0


_VALUES = ("red", "blue", "green")


@given(st.sampled_from(_VALUES), st.sampled_from(_VALUES), st.lists(st.sampled_from(
    ["no", "it", "is", "this", "not", ","]), max_size=6), st.builds(CostTable, inform=st.floats(
    0, 3), ack=st.floats(0, 3), correct=st.floats(0, 3), parse_word=st.floats(0, 1),
    produce_word=st.floats(0, 2)))
def test_a_wrong_statement_costs_more_than_a_wrong_question_by_crt_minus_ack(
        proposed: str, true: str, words: list[str], table: CostTable) -> None:
    acts = ("reject", f"info(colour={true})")
    statement = turn_cost("T", acts, words, answering=(f"info(colour={proposed})",), costs=table)
    polar = turn_cost("T", acts, words, answering=(f"polar(colour={proposed})",), costs=table)
    if proposed != true:
        assert statement - polar == pytest.approx(table.correct - table.ack)
        if abs(table.correct - table.ack) > 1e-9:  # a smaller difference drowns in the sum
            assert (statement > polar) == (table.correct > table.ack)


def test_questions_cost_their_words_only() -> None:
    assert turn_cost("T", ("ask(colour)",), ("what", "color", "is", "this", "?")) == 4.0


def test_the_table_is_a_parameter() -> None:
    t = CostTable(inform=2.0, ack=0.5, correct=3.0, parse_word=0.0, produce_word=0.0)
    assert turn_cost("T", ("reject", "info(colour=blue)"), ("no", "blue"),
                     answering=("info(colour=red)",), costs=t) == 5.0
    assert turn_cost("T", ("reject", "info(colour=blue)"), ("no", "blue"),
                     answering=("polar(colour=red)",), costs=t) == 2.5
    assert turn_cost("L", ("ask",), ("what", "is", "this"), costs=t) == 0.0


def test_proposal_reads_statements_and_polar_questions() -> None:
    assert proposal(("info(colour=red, shape=square)",)) == (
        "statement", {"color": "red", "shape": "square"})
    assert proposal(("polar(shape=circle)",)) == ("polar", {"shape": "circle"})
    assert proposal(("ask(colour)",)) == ("", {})


@given(st.lists(st.sampled_from(["red", "square", "is", "this", ",", ".", "?", "no"]), max_size=8))
def test_cost_grows_with_words(words: list[str]) -> None:
    n = sum(1 for w in words if w not in {",", ".", "?"})
    assert turn_cost("T", ("ask",), words) == pytest.approx(n)
    assert turn_cost("L", ("ask",), words) == pytest.approx(0.5 * n)
