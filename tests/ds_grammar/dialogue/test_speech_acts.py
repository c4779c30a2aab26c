"""Speech acts inferred by the grammar folder's rules (ds_grammar/dialogue/speech_acts.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ds_grammar.grammar.loader import load_grammar
from ds_grammar import Parser
from ds_grammar.dialogue.speech_acts import (
    DEFAULT_GRAMMAR,
    SpeechAct,
    SpeechActs,
    acts_of_state,
    format_act,
    match_pattern,
)
from ds_grammar.engine.tokenize import tokenize
from ttr.parse import parse as rt

COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")


@pytest.fixture(scope="module")
def parser() -> Parser:
    return Parser(DEFAULT_GRAMMAR)


def _acts(parser: Parser, text: str) -> list[str]:
    acts = [str(a) for a in acts_of_state(parser.parse(tokenize(text), speaker="T").state)]
    assert acts is not None
    return acts


@pytest.mark.parametrize("text, expected", [
    ("this is a red square.", ["info(colour=red, shape=square)"]),
    ("the shape is square.", ["info(shape=square)"]),
    ("is this a red square?", ["polar(colour=red, shape=square)"]),
    ("red?", ["polar(colour=red)"]),
    ("what is this?", ["ask"]),
    ("what colour is this?", ["ask(colour)"]),
    ("do you know this colour?", ["ask(colour)"]),
    ("i don't know.", ["dontknow"]),
    ("i don't know the shape.", ["dontknow(shape)"]),
    ("yes.", ["ack"]),
    ("no.", ["reject"]),
    ("next.", ["next"]),
    ("the colour is wrong.", ["reject"]),
    ("the shape is right.", ["ack"]),
    ("no, it is blue.", ["reject", "info(colour=blue)"]),
])
def test_acts_of_utterances(parser: Parser, text: str, expected: list[str]) -> None:
    assert _acts(parser, text) == expected


def test_unfinished_clause_has_no_act(parser: Parser) -> None:
    assert _acts(parser, "this is a") == []
    assert _acts(parser, "so this one is") == []


def test_end_of_words_is_a_turn_end(parser: Parser) -> None:
    """The release-turn word closes a finished clause or fragment: "red" is an answer."""
    assert _acts(parser, "this is a red square") == ["info(colour=red, shape=square)"]
    assert _acts(parser, "red square") == ["info(colour=red, shape=square)"]


def test_rules_come_from_the_grammar_folder(tmp_path: Path) -> None:
    """The acts are data: a folder whose rule file says otherwise infers otherwise."""
    src = Path(DEFAULT_GRAMMAR)
    for f in src.iterdir():
        if f.suffix == ".txt":
            (tmp_path / f.name).write_text(f.read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "speech-act-inference-grammar.txt").write_text(
        "greet\nIF\t\t+ack\nTHEN\tput(sa:hello)\nELSE\tabort\n", encoding="utf-8")
    p = Parser(str(tmp_path))
    assert acts_of_state(p.parse(tokenize("ok.")).state) == [SpeechAct("hello")]
    assert acts_of_state(p.parse(tokenize("this is red.")).state) == []


def test_every_rule_of_our_grammar_is_read() -> None:
    rules = SpeechActs.for_folder(DEFAULT_GRAMMAR).rules
    assert [r.name for r in rules] == [r.name for r in load_grammar(DEFAULT_GRAMMAR).speech_act_rules]
    assert len(rules) >= 10


def test_format_act() -> None:
    assert format_act("info", [("colour", "red")]) == "info(colour=red)"
    assert str(SpeechAct("ask", ((None, "colour"), (None, "shape")))) == "ask(colour, shape)"
    assert str(SpeechAct("accept")) == "accept"


def test_match_pattern_binds_values_and_predicates() -> None:
    w = rt("[x1 : e|p1==red(x1) : t|p2==color(p1) : t|x2==blue : e|p3==color(x2) : t]")
    got = list(match_pattern(rt("[x:e|p==X(x):t|p1==color(p):t]"), w, {}))
    assert got == [{"X": "red"}]
    assert list(match_pattern(rt("[x==X:e|p==color(x):t]"), w, {})) == [{"X": "blue"}]
    assert list(match_pattern(rt("[x==X:e|p==color(x):t]"), w, {"X": "red"})) == []


@settings(max_examples=15)
@given(st.sampled_from(COLOURS), st.sampled_from(SHAPES))
def test_info_names_the_values(colour: str, shape: str) -> None:
    """Law ``info_names_the_values``: "this is a C S." is ``info(colour=C, shape=S)`` and
    "is this a C S?" is ``polar(colour=C, shape=S)``."""
    p = Parser(DEFAULT_GRAMMAR)
    assert _acts(p, f"this is a {colour} {shape}.") == [f"info(colour={colour}, shape={shape})"]
    assert _acts(p, f"is this a {colour} {shape}?") == [f"polar(colour={colour}, shape={shape})"]


def test_parse_json_has_acts() -> None:
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "tutoring.cli", "parse", "--json", "is this red?"],
                         capture_output=True, text=True, check=True)
    assert json.loads(out.stdout)["acts"] == ["polar(colour=red)"]


_WORD = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=8)


@given(_WORD, st.lists(st.tuples(st.none() | _WORD, _WORD), max_size=4))
def test_act_text_round_trips(name: str, slots: list[tuple[str | None, str]]) -> None:
    act = SpeechAct(name, tuple(slots))
    assert SpeechAct.from_text(str(act)) == act
