"""A grammar folder extended by appended lexicon lines, read incrementally, is the folder
read whole."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from hypothesis import Phase, example, given, settings
from hypothesis import strategies as st

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.engine.compiled import EngineGrammar
from ds_grammar.errors import GrammarError
from ds_grammar.grammar.compile import compile_grammar
from ds_grammar.grammar.folder import engine_grammar, extended_grammar
from ds_grammar.grammar.loader import load_grammar

_WORDS = st.one_of(st.sampled_from(["red", "square", "pink", "wooden", "this"]),
                   st.text("abcdefghijklmnopqrstuvwxyz", min_size=3, max_size=8))
_LINE = st.one_of(
    st.builds(lambda w, c: f"{w} attr_adj {w} {c}", _WORDS, st.sampled_from(["color", "shape"])),
    st.builds(lambda w, c: f"{w} concept {w} {c}", _WORDS, st.sampled_from(["color", "material"])),
    st.builds(lambda w: f"{w} noun {w} shape", _WORDS),
    st.builds(lambda w: f"{w}  adj   {w}   // a comment", _WORDS),
    st.builds(lambda w: f"{w} no_such_template {w}", _WORDS),      # a warning: read whole
    st.builds(lambda w: f"{w} adj {w} one two three", _WORDS),       # an error: read whole
    st.just("red attr_adj red color"),                               # a base line again
    st.just("// only a comment"),
)
_LINES = st.lists(_LINE, min_size=1, max_size=4)


def _copy_with(base: Path, lines: list[str], into: Path) -> Path:
    into.mkdir(parents=True)
    for p in base.iterdir():
        if p.is_file():
            shutil.copyfile(p, into / p.name)
    lex = into / "lexicon.txt"
    lex.write_text(lex.read_text().rstrip("\n") + "\n\n// added\n" + "\n".join(lines) + "\n")
    return into


def _same(a: EngineGrammar, b: EngineGrammar) -> bool:
    return (list(a.lexicon.items()) == list(b.lexicon.items()) and a.optional == b.optional
            and a.nonoptional == b.nonoptional and a.name == b.name and a.skipped == b.skipped
            and a.speech_act_rules == b.speech_act_rules)


def _whole(folder: Path) -> EngineGrammar | str:
    try:
        return compile_grammar(load_grammar(folder))
    except GrammarError as exc:
        return str(exc)


def _extended(folder: Path, base: Path | str) -> EngineGrammar | str:
    try:
        return extended_grammar(folder, base)
    except GrammarError as exc:
        return str(exc)


def _check(got: EngineGrammar | str, want: EngineGrammar | str) -> None:
    if isinstance(want, str) or isinstance(got, str):
        assert got == want
    else:
        assert _same(got, want)


_FAST = [Phase.explicit, Phase.reuse, Phase.generate]  # each example reads a folder whole


@settings(max_examples=6, deadline=None, phases=_FAST)
@given(_LINES)
@example(["pink attr_adj pink color", "pink concept pink color"])
def test_an_extended_grammar_is_the_folder_read_whole(lines: list[str]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = _copy_with(Path(DEFAULT_GRAMMAR), lines, Path(tmp) / "g")
        want = _whole(folder)
        got = _extended(folder, DEFAULT_GRAMMAR)
        _check(got, want)
        if not isinstance(got, str):
            assert engine_grammar(folder) is got  # memoised as the folder's grammar


@settings(max_examples=3, deadline=None, phases=_FAST)
@given(_LINES, _LINES)
@example(["red attr_adj red color"], ["red attr_adj red shape"])
@example(["pink attr_adj pink color"], ["teal attr_adj teal color"])
def test_an_extended_grammar_is_the_folder_read_whole_when_extended_twice(
        first: list[str], then: list[str]) -> None:
    """Related inputs: an extension of an extension, against its own base and the
    original base."""
    with tempfile.TemporaryDirectory() as tmp:
        one = _copy_with(Path(DEFAULT_GRAMMAR), first, Path(tmp) / "one")
        if isinstance(_whole(one), str):
            return
        two = _copy_with(one, then, Path(tmp) / "two")
        want = _whole(two)
        _check(_extended(two, one), want)
        other = _copy_with(one, then, Path(tmp) / "three")
        _check(_extended(other, DEFAULT_GRAMMAR), _whole(other))


def test_a_folder_that_is_no_extension_is_read_whole(tmp_path: Path) -> None:
    folder = _copy_with(Path(DEFAULT_GRAMMAR), ["pink attr_adj pink color"], tmp_path / "g")
    actions = folder / "lexical-actions.txt"
    actions.write_text(actions.read_text() + "\n")  # another file differs
    got = extended_grammar(folder, DEFAULT_GRAMMAR)
    assert _same(got, compile_grammar(load_grammar(folder))) and "pink" in got.lexicon
