"""ttr.judgement: models from plain data, degree tables, proofs as witnesses of ``t``."""

from __future__ import annotations

import pytest

from ttr.errors import TTRError
from ttr.judgement import DegreeTable, Judge, Model
from ttr.records import Proof


def test_model_from_mapping() -> None:
    m = Model.from_mapping(
        {
            "basic": {"e": ["o1", "o2"]},
            "facts": ["red(o1)", ["near", ["o1", "o2"]], "raining()"],
            "degrees": {"square(o1)": 0.8},
            "threshold": 0.7,
        }
    )
    assert m.witnesses_basic("o1", "e") and not m.witnesses_basic("o3", "e")
    assert m.holds("near", ("o1", "o2")) and m.holds("raining", ())
    assert m.degree("square", ("o1",)) == 0.8 and m.holds("square", ("o1",))
    assert m.objects() == {"o1", "o2"}


@pytest.mark.parametrize(
    "data",
    [
        {"facts": "red(o1)"},
        {"facts": ["red"]},
        {"degrees": {"red(o1)": "high"}},
        {"degrees": {"red(o1)": 1.5}},
        {"basic": ["e"]},
        {"facts": [], "rules": []},
    ],
)
def test_model_from_bad_mappings_is_an_error(data: dict[str, object]) -> None:
    with pytest.raises(TTRError):
        Model.from_mapping(data)


def test_degree_table_is_a_judge() -> None:
    table = DegreeTable.of({("red", ("o1",)): 0.25})
    assert isinstance(table, Judge)
    assert table.degree("red", ("o1",)) == 0.25 and table.degree("red", ("o2",)) is None


def test_a_proof_witnesses_t_whatever_t_lists() -> None:
    m = Model.of(basic={"t": {"p1"}})
    assert m.witnesses_basic(Proof("red", ("o1",)), "t")
    assert m.witnesses_basic("p1", "t") and not m.witnesses_basic("p2", "t")
