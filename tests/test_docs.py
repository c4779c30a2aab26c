"""The documentation site's tutorials are real output: every ``>>>`` example in
docs/tutorials/*.md is run here, one namespace per page, from the project root. The site
itself is built by ``make test`` (``mkdocs build --strict``) after the test suite."""

from __future__ import annotations

import doctest
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TUTORIALS = sorted((ROOT / "docs" / "tutorials").glob("*.md"))
FLAGS = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS
# Pages whose examples run a (tiny) study: tens of seconds.
SLOW = {"study"}


def test_the_four_tutorials_are_there() -> None:
    names = {p.stem for p in TUTORIALS}
    assert {"ttr", "writing-a-grammar", "dialogue", "study"} <= names


@pytest.mark.parametrize(
    "page",
    [pytest.param(p, id=p.stem, marks=[pytest.mark.slow] if p.stem in SLOW else [])
     for p in TUTORIALS],
)
def test_tutorial_examples_run_and_print_what_the_page_shows(
    page: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    result = doctest.testfile(str(page), module_relative=False, optionflags=FLAGS,
                              verbose=False, report=True)
    assert result.failed == 0, f"{page.name}: {result.failed} example(s) print otherwise"
    if page.stem in {"ttr", "writing-a-grammar", "dialogue", "study"}:
        assert result.attempted > 10, f"{page.name} lost its examples"
