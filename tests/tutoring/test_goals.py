from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tutoring.categories import DEFAULT_GRAMMAR
from tutoring.goals import copula, polar, statement, value_type
from tutoring.moves import Ask, Check, LanguageError, Tell
from tutoring.realiser import Language

WORDS = st.from_regex(r"[a-z]{3,8}", fullmatch=True).filter(lambda w: "color" not in w)


@given(WORDS, WORDS, WORDS)
def test_a_category_is_worded_by_its_kind_not_its_name(category: str, value: str, noun: str) -> None:
    kinds = {"color": "adjective", "shape": "noun", category: "adjective"}
    named = value_type(((category, value),), wording={category: "adjective"})
    assert str(named) == str(value_type((("color", value),))).replace("color(", f"{category}(")
    both = value_type((("shape", noun), (category, value)), wording=kinds)
    assert str(both) == str(value_type((("shape", noun), ("color", value)))).replace(
        "color(", f"{category}(")


def test_the_study_goals_are_unchanged() -> None:
    assert str(statement((("color", "red"), ("shape", "square")))) == (
        "[o : e|pn==square(o) : cn|psh==shape(pn) : t|pr==red(o) : t|pc==color(pr) : t|"
        "xs==this : e|e==eq : es|head==e : es|pt==pres(e) : t|ps==subj(e, xs) : t|"
        "po==obj(e, o) : t]")
    assert str(polar((("shape", "square"),))).endswith("pq==question(e) : t]")
    assert copula(statement((("color", "red"),)).fields[:2] + statement(
        (("color", "red"),)).fields[2:3], "xs", "o") == statement((("color", "red"),))


def test_a_category_without_wording_or_two_nouns_is_refused() -> None:
    with pytest.raises(LanguageError):
        value_type((("material", "wooden"),), wording={"color": "adjective"})
    with pytest.raises(LanguageError):
        value_type((("shape", "ball"), ("kind", "toy")), wording={"shape": "noun", "kind": "noun"})


@pytest.fixture(scope="module")
def materials(tmp_path_factory: pytest.TempPathFactory) -> Language:
    folder = tmp_path_factory.mktemp("grammar") / "english"
    shutil.copytree(DEFAULT_GRAMMAR, folder)
    with (Path(folder) / "lexicon.txt").open("a") as f:
        f.write("\nmaterial noun material attr\nmaterial noun_bare material attr\n"
                "wooden concept wooden material\nwooden attr_adj wooden material\n")
    return Language(folder)


def test_the_moves_about_a_new_category_are_realised_and_read(materials: Language) -> None:
    wooden = (("material", "wooden"),)
    ask = materials.say((), "L", Ask(("material",)), cd=True)
    assert [str(a) for a in ask.acts] == ["ask(material)"] and "material" in ask.words
    told = materials.say(ask.history, "T", Tell(wooden), cd=True)
    assert [str(a) for a in told.acts] == ["info(material=wooden)"]
    assert told.lessons[-1].positives == ("wooden",)
    check = materials.say((), "L", Check(wooden), cd=False)
    assert [str(a) for a in check.acts] == ["polar(material=wooden)"]
    stated = materials.say((), "L", Tell((("shape", "square"), *wooden)), cd=False)
    assert {str(a) for a in stated.acts} == {"info(shape=square)", "info(material=wooden)"}


def test_a_move_is_realised_in_any_context(materials: Language) -> None:
    ctx = materials.root(True).turn("T", "what material is this ?")
    made = materials.in_context(ctx, "L", Check((("material", "wooden"),)), Ask(("material",)))
    assert [str(a) for a in made.acts] == ["polar(material=wooden)"]
    assert made.context.turns[-1].tokens == made.words
