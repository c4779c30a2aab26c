from __future__ import annotations

import shutil
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from tutoring.categories import DEFAULT_GRAMMAR, folder_wording, lexicon_entries, wording

BASE = [("red", "concept", ("red", "color")), ("red", "attr_adj", ("red", "color")),
        ("square", "noun", ("square", "shape")), ("square", "concept", ("square", "shape")),
        ("color", "noun", ("color", "attr")), ("color", "noun_bare", ("color", "attr")),
        ("shape", "noun", ("shape", "attr")), ("good", "adj", ("good",))]
NAMES = st.from_regex(r"[a-z]{3,8}", fullmatch=True).filter(
    lambda w: w not in {"red", "square", "color", "shape", "attr", "good", "concept", "noun"})


def test_the_default_grammar_words_colour_as_an_adjective_and_shape_as_a_noun() -> None:
    assert folder_wording(DEFAULT_GRAMMAR) == {"color": "adjective", "shape": "noun"}
    assert wording(BASE) == {"color": "adjective", "shape": "noun"}


@given(NAMES, NAMES, st.sampled_from(["color", "shape"]))
def test_a_category_is_worded_as_its_template(category: str, value: str, like: str) -> None:
    if category == value:
        return
    exemplar = {"color": "red", "shape": "square"}[like]
    swap = {exemplar: value, like: category}
    copied = [(swap.get(w, w), t, tuple(swap.get(a, a) for a in args))
              for w, t, args in BASE if w in (exemplar, like)]
    got = wording(BASE + copied)
    assert got[category] == got[like]
    assert {k: v for k, v in got.items() if k != category} == wording(BASE)  # others unchanged


def test_lexicon_lines_are_read_without_comments() -> None:
    text = "// colours\nred  concept  red  color // a value\n\ncolor noun color attr\n"
    assert lexicon_entries(text) == (("red", "concept", ("red", "color")),
                                     ("color", "noun", ("color", "attr")))


def test_a_changed_lexicon_is_read_again(tmp_path: Path) -> None:
    folder = tmp_path / "g"
    shutil.copytree(DEFAULT_GRAMMAR, folder)
    assert "material" not in folder_wording(folder)
    with (folder / "lexicon.txt").open("a") as f:
        f.write("\nmaterial noun material attr\nwooden concept wooden material\n")
    assert folder_wording(folder)["material"] == "adjective"
