"""Mutated DyLan grammar files raise only GrammarError, always with a location.

Law (``test_mutations_raise_only_located_grammar_errors``): deleting or inserting
characters or whole lines anywhere in a real grammar file never makes the loader raise
anything but :class:`GrammarError`, and every problem it reports carries ``file:line:col``,
the offending line and a caret.

The grammar is copied to a temporary folder (never into the project) and mutated there.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ds_grammar.errors import GrammarError
from ds_grammar.grammar.loader import (
    COMPUTATIONAL_ACTIONS_FILE,
    LEXICAL_ACTIONS_FILE,
    LEXICAL_MACROS_FILE,
    LEXICON_FILE,
    load_grammar,
    read_grammar,
)

FILES = [LEXICON_FILE, LEXICAL_ACTIONS_FILE, LEXICAL_MACROS_FILE, COMPUTATIONAL_ACTIONS_FILE]
SOURCE = "2016-english-ttr-attribute-learning"
# characters that matter to the grammar language, plus some that do not
ALPHABET = "()[]<>\\/¬?!+*|&=.,:^ \t\nIFTHENELSxyzXYZ01Let>ab_-'\"#é"


@pytest.fixture(scope="module")
def original(shared_dir: Path) -> dict[str, str]:
    folder = shared_dir / "dylan-grammars" / SOURCE
    return {name: (folder / name).read_text(encoding="utf-8") for name in FILES}


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory, shared_dir: Path) -> Path:
    folder = tmp_path_factory.mktemp("mutated")
    for name in FILES:
        shutil.copy(shared_dir / "dylan-grammars" / SOURCE / name, folder / name)
    return folder


@st.composite
def mutations(draw: st.DrawFn, text: str) -> str:
    """``text`` with a few random character or line deletions/insertions/duplications."""
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["del_chars", "ins_chars", "del_line", "dup_line",
                                     "ins_line"]))
        if kind in ("del_chars", "ins_chars"):
            at = draw(st.integers(0, len(text)))
            if kind == "del_chars":
                n = draw(st.integers(1, 6))
                text = text[:at] + text[at + n :]
            else:
                text = text[:at] + draw(st.text(ALPHABET, min_size=1, max_size=6)) + text[at:]
        else:
            lines = text.split("\n")
            i = draw(st.integers(0, max(len(lines) - 1, 0)))
            if kind == "del_line":
                del lines[i]
            elif kind == "dup_line":
                lines.insert(i, lines[i] if lines else "")
            else:
                lines.insert(i, draw(st.text(ALPHABET, max_size=20)))
            text = "\n".join(lines)
    return text


@st.composite
def mutated_folder(draw: st.DrawFn, original: dict[str, str]) -> tuple[str, str]:
    name = draw(st.sampled_from(FILES))
    return name, draw(mutations(original[name]))


def check_located(err: GrammarError, folder: Path) -> None:
    assert Path(err.file).parent == folder, err.file
    assert err.line >= 1 and err.column >= 1, str(err)
    assert err.text, str(err)
    shown = str(err)
    assert shown.startswith(f"{err.file}:{err.line}:{err.column}: ")
    assert "\n    " in shown and shown.splitlines()[2].strip() == "^"


# each example re-reads a whole grammar folder (~40 ms): at most 80 examples, even under ci
@settings(
    max_examples=min(settings.default.max_examples, 80),
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=st.data())
def test_mutations_raise_only_located_grammar_errors(
    data: st.DataObject, original: dict[str, str], workdir: Path
) -> None:
    name, text = data.draw(mutated_folder(original))
    try:
        (workdir / name).write_text(text, encoding="utf-8")
        grammar, errors = read_grammar(workdir)  # any other exception fails the test
        for err in errors + list(grammar.warnings):
            check_located(err, workdir)
    finally:
        (workdir / name).write_text(original[name], encoding="utf-8")


def test_unmutated_copy_is_clean(workdir: Path) -> None:
    grammar, errors = read_grammar(workdir)
    assert errors == [] and len(grammar.lexical_actions) > 30


def test_known_mutations_are_caught(original: dict[str, str], workdir: Path) -> None:
    """Single targeted mutations that must be reported (the law above cannot fail open)."""
    cases = {
        LEXICAL_ACTIONS_FILE: ("put(ty(e))", "put(ty(e)"),
        COMPUTATIONAL_ACTIONS_FILE: ("beta-reduce", "beta-reduc"),
        LEXICAL_MACROS_FILE: ("ttrput([head:es|p1==past(head):t])", "ttrput([head:es|p1==past(head):t]"),
        LEXICON_FILE: ("square                          count                       square                        s3                            shape",
                       "square count square s3 shape extra"),
    }
    for name, (old, new) in cases.items():
        assert old in original[name], name
        try:
            (workdir / name).write_text(original[name].replace(old, new, 1), encoding="utf-8")
            _, errors = read_grammar(workdir)
            assert errors, name
            for err in errors:
                check_located(err, workdir)
            with pytest.raises(GrammarError) as info:
                load_grammar(workdir)
            check_located(info.value, workdir)
        finally:
            (workdir / name).write_text(original[name], encoding="utf-8")
