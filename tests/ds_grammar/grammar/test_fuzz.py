"""Fuzzing the loader, lint and the parser with mutated grammar folders.

Laws, on copies (in a temporary folder, never in the project) of lexicon/english and of
DyLan's 2016 grammar, one file mutated per example (lines deleted, duplicated, swapped,
replaced by whitespace, characters deleted or inserted, the file truncated):

- ``loading_raises_only_grammar_errors``: reading, loading, compiling and linting the
  folder raise nothing but :class:`~ds_grammar.errors.GrammarError`;
- ``lint_clean_grammars_never_crash_the_parser``: when lint finds no error, parsing a
  set of utterances (every word's semantics, the speech acts) and a short dialogue raise
  nothing (an unknown word fails, as the parser reports it).

Each example reads a whole grammar folder and, for the second law, parses a dozen
utterances with it, so the number of examples is bounded (a minute at most under the
``ci`` profile).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.dialogue.speech_acts import acts_of_state
from ds_grammar.engine.parser import Parser
from ds_grammar.errors import GrammarError
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.files import GRAMMAR_FILES
from ds_grammar.grammar.lint import has_errors, lint_grammar
from ds_grammar.grammar.loader import load_grammar
from ds_grammar.grammar.syntax import Grammar

DYLAN = "2017-english-ttr-attribute-learning"
UTTERANCES = {
    "english": ["this is red .", "what colour is this ?", "is this a red square ?",
                "a square .", "no , it is a circle .", "i don't know .", "this is not red .",
                "maybe a square ?", "yes .", "so this is ...", "the shape is square .",
                "john likes mary ."],
    DYLAN: ["what is this ?", "this is red", "is this a square ?", "what color is this ?",
            "it is a square", "a red square", "yes"],
}
DIALOGUE = [("T", "what is this ?"), ("L", "a square ."), ("T", "no , it is a circle .")]
# characters that matter to the grammar language, plus some that do not
ALPHABET = "()[]<>\\/¬?!+*|&=.,:^ \t\nIFTHENELSxyzXYZ01Let>ab_-'\"#é"


def _copy(source: Path, target: Path) -> dict[str, str]:
    target.mkdir(parents=True)
    texts = {}
    for name in GRAMMAR_FILES:
        if (source / name).is_file():
            shutil.copy(source / name, target / name)
            texts[name] = (source / name).read_text(encoding="utf-8")
    return texts


@pytest.fixture(scope="module")
def grammars(tmp_path_factory: pytest.TempPathFactory, shared_dir: Path
             ) -> dict[str, tuple[Path, dict[str, str]]]:
    root = tmp_path_factory.mktemp("fuzz")
    out = {}
    for key, source in (("english", Path(DEFAULT_GRAMMAR)),
                        (DYLAN, shared_dir / "dylan-grammars" / DYLAN)):
        out[key] = (root / key, _copy(source, root / key))
    return out


@st.composite
def mutated(draw: st.DrawFn, text: str) -> str:
    """``text`` with one to three mutations of its lines or characters."""
    for _ in range(draw(st.integers(1, 3))):
        lines = text.split("\n")
        kind = draw(st.sampled_from(["delete", "duplicate", "swap", "blank", "whitespace",
                                     "delete_chars", "insert_chars", "truncate"]))
        i = draw(st.integers(0, max(len(lines) - 1, 0)))
        if kind == "delete":
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "swap" and i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        elif kind == "blank":
            lines.insert(i, "")
        elif kind == "whitespace":
            lines.insert(i, draw(st.sampled_from(["\t", " ", "\t\t", "  \t"])))
        elif kind in ("delete_chars", "insert_chars"):
            at = draw(st.integers(0, len(text)))
            if kind == "delete_chars":
                text = text[:at] + text[at + draw(st.integers(1, 6)):]
            else:
                text = text[:at] + draw(st.text(ALPHABET, min_size=1, max_size=6)) + text[at:]
            continue
        else:
            text = text[: draw(st.integers(0, len(text)))]
            continue
        text = "\n".join(lines)
    return text


def _mutate(data: st.DataObject, grammars: dict[str, tuple[Path, dict[str, str]]]
            ) -> tuple[str, Path, str, dict[str, str]]:
    key = data.draw(st.sampled_from(sorted(grammars)), label="grammar")
    folder, texts = grammars[key]
    name = data.draw(st.sampled_from(sorted(texts)), label="file")
    (folder / name).write_text(data.draw(mutated(texts[name]), label="text"), encoding="utf-8")
    return key, folder, name, texts


def _restore(folder: Path, name: str, texts: dict[str, str]) -> None:
    (folder / name).write_text(texts[name], encoding="utf-8")


SETTINGS = {
    "deadline": None,
    "suppress_health_check": [HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                              HealthCheck.data_too_large],
}


@settings(max_examples=min(settings.default.max_examples, 50), **SETTINGS)  # type: ignore[arg-type]
@given(data=st.data())
def test_loading_raises_only_grammar_errors(
    data: st.DataObject, grammars: dict[str, tuple[Path, dict[str, str]]]
) -> None:
    _, folder, name, texts = _mutate(data, grammars)
    try:
        # lint reads the folder as the loader does (read_grammar) and checks the rest
        grammar, _ = lint_grammar(folder)  # any other exception fails the test
        try:
            compile_grammar(grammar)
        except GrammarError:
            pass
    finally:
        _restore(folder, name, texts)


def _parse_everything(key: str, folder: Path, grammar: Grammar) -> None:
    parser = Parser(compile_grammar(grammar))
    for text in UTTERANCES[key]:
        result = parser.parse(text, unknown="fail")
        assert len(result.words) == len(result.tokens)  # every word's semantics computed
        acts_of_state(result.state)
        if result.ok:
            assert result.final is not None
    if key == "english":
        ctx = DialogueContext.new(folder).turns_from(DIALOGUE)
        ctx.agreed()
        assert len(ctx.turns) == len(DIALOGUE)


@pytest.mark.slow
@settings(max_examples=min(settings.default.max_examples, 35), **SETTINGS)  # type: ignore[arg-type]
@given(data=st.data())
def test_lint_clean_grammars_never_crash_the_parser(
    data: st.DataObject, grammars: dict[str, tuple[Path, dict[str, str]]]
) -> None:
    key, folder, name, texts = _mutate(data, grammars)
    try:
        grammar, problems = lint_grammar(folder)
        if not has_errors(problems):
            _parse_everything(key, folder, grammar)  # any exception fails the test
    finally:
        _restore(folder, name, texts)


def test_unmutated_copies_are_clean_and_parse(grammars: dict[str, tuple[Path, dict[str, str]]]
                                             ) -> None:
    """The law above holds of the originals too (and is not vacuous: they lint clean)."""
    for key in ("english", DYLAN):
        folder, _ = grammars[key]
        grammar, problems = lint_grammar(folder)
        assert not has_errors(problems)
        assert grammar == load_grammar(folder)
        _parse_everything(key, folder, grammar)


@pytest.mark.parametrize("old, new", [
    # each once crashed the parser of a grammar lint passed (now lint finds it)
    # be_functor without its go(\\/0): the complement's ?ty(e) lands on the predicate
    (("obj(e1, R1.head):t])))\n\tput(!)\n\tgo(/\\1)\n\tmake(\\/0)\n\tgo(\\/0)\n\tput(?ty(e))\n\n"
      "// The pointed"),
     ("obj(e1, R1.head):t])))\n\tput(!)\n\tgo(/\\1)\n\tmake(\\/0)\n\tput(?ty(e))\n\n"
      "// The pointed")),
    (("\tgo(\\/0)\n\tput(?ty(cn))\n\tmake(\\/0)\n\tgo(\\/0)\n\tput(ty(e))\n\tttrput([x:e|head==x:e])\n"
      "\tgo(/\\0)\n\tmake(\\/1)\n\tgo(\\/1)\n\tput(?ty(e>cn))\n\tgo(/\\1)\n\n// The same for a wh"),
     ("\tgo(\\/0)\n\tput(?ty(cn))\n\tmake(\\/0)\n\tgo(\\/0)\n\tput(ty(e))\n\tttrput([x:e|head==x:e])\n"
      "\n\tgo(/\\0)\n\tmake(\\/1)\n\tgo(\\/1)\n\tput(?ty(e>cn))\n\tgo(/\\1)\n\n// The same for a wh")),
    ("event_link(PRED)\n\tmake(\\/L)\n\tgo(\\/L)\n", "event_link(PRED)\n\tmake(\\/L)\n\tgo(\\/L)\n\t\n"),
])
def test_known_crashes_are_lint_errors(grammars: dict[str, tuple[Path, dict[str, str]]],
                                       old: str, new: str) -> None:
    folder, texts = grammars["english"]
    name = "lexical-macros.txt"
    assert old in texts[name]
    try:
        (folder / name).write_text(texts[name].replace(old, new, 1), encoding="utf-8")
        assert has_errors(lint_grammar(folder)[1])
    finally:
        _restore(folder, name, texts)
