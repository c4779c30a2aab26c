"""Our English tutoring grammar (lexicon/english/): the files, and what it parses to.

The grammar is data; these tests check the folder (data only, loads and lints clean, the
domain vocabulary is there as plain lexicon lines), the record types the parser builds
from it for the key tutoring utterances and exchanges, and the BURCHAK template extraction of :mod:`tutoring.burchak`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from ds_grammar import Parser
from ds_grammar.dialogue.speech_acts import acts_of_state
from ds_grammar.grammar.lint import lint
from ttr.parse import parse as rt
from tutoring import burchak
from ttr.alpha import alpha_equivalent
from ttr.subtype import is_subtype

ROOT = Path(__file__).resolve().parents[2]
GRAMMAR = ROOT / "lexicon" / "english"
COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")



def _lexicon() -> list[list[str]]:
    rows = []
    for line in (GRAMMAR / "lexicon.txt").read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.lstrip().startswith("//"):
            rows.append(line.split())
    return rows


# ------------------------------------------------------------------ the folder


def test_lexicon_folder_is_data_only() -> None:
    py = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "lexicon").rglob("*.py"))
    assert py == ["lexicon/__init__.py"]
    assert (ROOT / "lexicon" / "__init__.py").read_text() == ""
    for name in ("lexicon.txt", "lexical-actions.txt", "computational-actions.txt",
                 "lexical-macros.txt", "speech-act-inference-grammar.txt", "README.md"):
        assert (GRAMMAR / name).is_file(), name


def test_domain_words_are_plain_lexicon_lines() -> None:
    rows = _lexicon()
    senses = {(r[0], r[1]) for r in rows}
    for c in COLOURS:
        assert {(c, "concept"), (c, "attr_adj")} <= senses, c
    for s in SHAPES:
        assert {(s, "concept"), (s, "noun")} <= senses, s
    for w in ("colour", "color", "shape"):
        assert {(w, "noun"), (w, "noun_bare")} <= senses, w
    words = {r[0] for r in rows}
    for w in ("this", "that", "it", "one", "is", "'s", "are", "what", "which", "about", "not",
              "n't", "and", "so", "maybe", "errm", "uh", "um", "sorry", "yes", "no", "ok",
              "okay", "good", "job", "correct", "right", "great", "yep", "yeah", "do", "you",
              "know", "i", "show", "me", "another", "next", "a", "the", ".", "?", ","):
        assert w in words, w


def test_grammar_loads_and_lints_clean() -> None:
    problems = lint(GRAMMAR)
    assert [str(p) for p in problems] == []


# ------------------------------------------------------------------ parsing


@pytest.fixture(scope="module")
def parser() -> Any:
    return Parser(str(GRAMMAR))


def _tokens(text: str) -> list[str]:
    from ds_grammar.engine.tokenize import tokenize

    return tokenize(text)


def _state(parser: Any, turns: list[tuple[str, str]]) -> Any:
    st = parser.start()
    for speaker, text in turns:
        for w in _tokens(text):
            st = st.advance(w, speaker=speaker, unknown="fail")
            assert st.last_ok, f"{w!r} failed in {text!r}"
    return st


def _semantics(parser: Any, *turns: tuple[str, str]) -> Any:
    return _state(parser, list(turns)).semantics()


SENTENCES = [
    ("this is a red square.",
     ("[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==red(x2) : t|p5==color(p4) : t|"
     "x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    ("it is red.",
     ("[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
     "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    ("is this red?",
     ("[p5==question(e1) : t|x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|"
     "p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    ("what colour is this?",
     ("[p5==question(x1) : t|x1 : e|pred1==color(x1) : cn|p1==attr(pred1) : t|x2==this : e|"
     "e1==eq : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x2) : t|p4==obj(e1, x1) : t]")),
    ("what is this?",
     ("[p4==question(x1) : t|x1 : e|x2==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
     "p2==subj(e1, x2) : t|p3==obj(e1, x1) : t]")),
    ("the shape is square.",
     ("[x2==square : e|p6==shape(x2) : t|x1 : e|pred1==shape(x1) : cn|p2==attr(pred1) : t|"
     "p1==def(x1) : t|e1==eq : es|head==e1 : es|p3==pres(e1) : t|p4==subj(e1, x1) : t|p5==obj(e1, x2) : t]")),
    ("no, it is a circle.",
     ("[x2 : e|pred1==circle(x2) : cn|p4==shape(pred1) : t|x1==this : e|e2==eq : es|head==e2 : es|"
     "p1==pres(e2) : t|p2==subj(e2, x1) : t|p3==obj(e2, x2) : t]")),
    ("yes. and the shape is square.",
     ("[x2==square : e|p6==shape(x2) : t|x1 : e|pred1==shape(x1) : cn|p2==attr(pred1) : t|"
     "p1==def(x1) : t|e2==eq : es|head==e2 : es|p3==pres(e2) : t|p4==subj(e2, x1) : t|p5==obj(e2, x2) : t]")),
    # self-repair: a second value of the same attribute replaces the first
    ("this is a red uh blue square.",
     ("[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==blue(x2) : t|p5==color(p4) : t|"
     "x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    ("it is red uh blue.",
     ("[x2==blue : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
     "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    ("what is it called?",
     ("[p4==question(x1) : t|x1 : e|x2==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
     "p2==subj(e1, x2) : t|p3==obj(e1, x1) : t]")),
    # a PP joins its object to the noun phrase: the colour of this object
    ("the color of this is red.",
     ("[x3==red : e|p7==color(x3) : t|x1 : e|pred1==color(x1) : cn|p2==attr(pred1) : t|p1==def(x1) : t|"
     "x2==this : e|p3==of(x1, x2) : t|e1==eq : es|head==e1 : es|p4==pres(e1) : t|p5==subj(e1, x1) : t|"
     "p6==obj(e1, x3) : t]")),
    # an attribute noun on its own asks for its value: "the shape is what?"
    ("and the shape?",
     ("[p6==question(x2) : t|x2 : e|x1 : e|pred1==shape(x1) : cn|p2==attr(pred1) : t|p1==def(x1) : t|"
     "e1==eq : es|head==e1 : es|p3==pres(e1) : t|p4==subj(e1, x1) : t|p5==obj(e1, x2) : t]")),
    ("ok", "[e1==ok : es|head==e1 : es]"),
    ("good job", "[e1==good : es|head==e1 : es]"),
    ("next", "[e1==next : es|head==e1 : es]"),
    # case: an accusative pronoun is an object
    ("john likes me.",
     ("[x2==T : e|x1==john : e|e1==like : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|"
     "p3==obj(e1, x2) : t]")),
    # plural nouns: the plural marker on the noun phrase's variable
    ("these are red squares.",
     ("[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p7==plural(x2) : t|p4==red(x2) : t|"
     "p5==color(p4) : t|x1==these : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|"
     "p3==obj(e1, x2) : t]")),
    ("the squares are red.",
     ("[x2==red : e|p7==color(x2) : t|x1 : e|pred1==square(x1) : cn|p2==shape(pred1) : t|"
     "p3==plural(x1) : t|p1==def(x1) : t|e1==eq : es|head==e1 : es|p4==pres(e1) : t|"
     "p5==subj(e1, x1) : t|p6==obj(e1, x2) : t]")),
    ("are these circles?",
     ("[p6==question(e1) : t|x2 : e|pred1==circle(x2) : cn|p4==shape(pred1) : t|p5==plural(x2) : t|"
     "x1==these : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    # an auxiliary's tense is the clause's tense
    ("did john like mary?",
     ("[p4==question(e1) : t|x2==mary : e|x1==john : e|e1==like : es|head==e1 : es|p1==past(e1) : t|"
     "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    ("does john like mary?",
     ("[p4==question(e1) : t|x2==mary : e|x1==john : e|e1==like : es|head==e1 : es|p1==pres(e1) : t|"
     "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
]


@pytest.mark.parametrize(("text", "expected"), SENTENCES, ids=[s for s, _ in SENTENCES])
def test_sentence_semantics(parser: Any, text: str, expected: str) -> None:
    got = _semantics(parser, ("T", text))
    assert alpha_equivalent(got, rt(expected)), str(got)


# Fragments and partial sentences: the record type must contain these fields (up to
# relabelling); the parser may add the fields of the clause still being built.
CONTAINS = [
    ("a square", "[x : e|pred==square(x) : cn|p==shape(pred) : t]"),
    ("red", "[x==red : e|p==color(x) : t]"),
    ("a red square", "[x : e|pred==square(x) : cn|p==shape(pred) : t|p1==red(x) : t|p2==color(p1) : t]"),
    ("and the shape?", "[x : e|p==def(x) : t|pred==shape(x) : cn|p1==attr(pred) : t]"),
    ("what about this colour?",
     ("[x : e|y : e|p==def(y) : t|p1==here(y) : t|pred==color(y) : cn|p2==attr(pred) : t|e==eq : es|"
     "p3==about(e) : t|p4==subj(e, y) : t|p5==obj(e, x) : t|p6==question(x) : t]")),
    ("errm, maybe a square?", "[x : e|pred==square(x) : cn|p==shape(pred) : t|p1==question(x) : t]"),
    ("i don't know the colour",
     "[x : e|pred==color(x) : cn|p==attr(pred) : t|p1==def(x) : t|e==know : es|p2==neg(e) : t|p3==obj(e, x) : t]"),
    ("i don't know", "[e==know : es|p==neg(e) : t|x : e|p1==subj(e, x) : t]"),
    ("do you know this colour?",
     "[x : e|pred==color(x) : cn|p==attr(pred) : t|e==know : es|p1==obj(e, x) : t|p2==question(e) : t]"),
    ("show me another one",
     "[e==show : es|p==imper(e) : t|x : e|p1==another(x) : t|p2==obj(e, x) : t|y : e|p3==ind_obj(e, y) : t]"),
    ("i'm not sure.", "[e==eq : es|p==neg(e) : t|x : e|p1==sure(x) : t|p2==obj(e, x) : t]"),
    ("do you know what it is?",
     "[e==know : es|e1==eq : es|p==obj(e, e1) : t|x : e|p1==obj(e1, x) : t|p2==question(x) : t]"),
    ("do you want to repeat it?",
     "[e==want : es|e1==repeat : es|p==obj(e, e1) : t|x : e|p1==subj(e, x) : t|p2==subj(e1, x) : t]"),
    ("yes it is.", "[x==this : e|e==eq : es|p==subj(e, x) : t|p1==pres(e) : t]"),
    ("the shape is not.", "[x : e|pred==shape(x) : cn|p==attr(pred) : t|e==eq : es|p1==subj(e, x) : t|p2==neg(e) : t]"),
    ("the colour is?", "[x : e|pred==color(x) : cn|p==attr(pred) : t|e==eq : es|y : e|p1==obj(e, y) : t|p2==question(y) : t]"),
]


@pytest.mark.parametrize(("text", "pattern"), CONTAINS, ids=[s for s, _ in CONTAINS])
def test_fragment_semantics_contains(parser: Any, text: str, pattern: str) -> None:
    got = _semantics(parser, ("T", text))
    assert is_subtype(got, rt(pattern), relabel=True), str(got)


# Agreement, case and number: each utterance fails at the word named (counting from 1),
# the words before it parsing.
REJECTED = [
    ("john like mary .", 2), ("i likes it .", 2), ("this are red .", 2),
    ("me like it .", 2), ("me likes it .", 2), ("john likes i .", 3), ("them like it .", 2),
    ("does us like it ?", 2), ("these is red .", 2), ("this are squares .", 2),
    ("a squares .", 2), ("these square is red .", 2), ("the squares is red .", 3),
    ("are the square red ?", 3), ("did john liked mary ?", 3),
]


@pytest.mark.parametrize(("text", "at"), REJECTED, ids=[s for s, _ in REJECTED])
def test_agreement_case_and_number_reject_at_the_word(parser: Any, text: str, at: int) -> None:
    st = parser.start()
    words = _tokens(text)
    for i, w in enumerate(words, start=1):
        st = st.advance(w, speaker="T", unknown="fail")
        if not st.last_ok:
            break
    assert (i, st.last_ok) == (at, False), f"{text!r}: word {i} {words[i - 1]!r} ok={st.last_ok}"


def _final(parser: Any, text: str) -> Any:
    return _semantics(parser, ("T", text))


@pytest.mark.parametrize(("simple", "with_aux"), [
    ("john liked mary .", "did john like mary ?"),
    ("john likes mary .", "does john like mary ?"),
    ("you liked it .", "did you like it ?"),
    ("i knew it .", "did i know it ?"),
])
def test_an_auxiliary_gives_the_tense_of_the_simple_form(parser: Any, simple: str,
                                                         with_aux: str) -> None:
    """The question is the statement with ``question(e)``: the same tense field."""
    question = _final(parser, with_aux)
    statement = _final(parser, simple)
    asked = [f for f in question.fields if "question" not in str(f.type)]
    assert alpha_equivalent(type(question)(tuple(asked)), statement), (str(question), str(statement))


@pytest.mark.parametrize(("nominative", "accusative", "referent", "verb"), [
    ("i", "me", "T", "like"), ("we", "us", "we", "like"), ("they", "them", "they", "like"),
    ("he", "him", "he", "likes"), ("she", "her", "she", "likes"),
])
def test_case_pairs_denote_the_same_and_differ_in_position(
        parser: Any, nominative: str, accusative: str, referent: str, verb: str) -> None:
    """The nominative is the subject, the accusative the object, of the same referent (the
    speaker T for "i" / "me"); swapped, neither parses."""
    subject = _final(parser, f"{nominative} {verb} it .")
    obj = _final(parser, f"it likes {accusative} .")
    role = "[x=={r} : e|e==like : es|p=={role}(e, x) : t]"
    assert is_subtype(subject, rt(role.format(r=referent, role="subj")), relabel=True), str(subject)
    assert is_subtype(obj, rt(role.format(r=referent, role="obj")), relabel=True), str(obj)
    for text in (f"it likes {nominative} .", f"{accusative} {verb} it ."):
        assert not parser.parse(_tokens(text), speaker="T").ok, text


def test_every_shape_has_a_plural_with_its_predicate_and_class() -> None:
    rows = _lexicon()
    plurals = {(r[2], r[3]) for r in rows if r[1] == "noun_pl"}
    for s in SHAPES:
        assert (s, "shape") in plurals, s
    singular = {(r[2], r[3]) for r in rows if r[1] == "noun"}
    assert plurals <= singular


def test_two_adjectives_of_different_classes(tmp_path: Path) -> None:
    """A second attribute class ("wooden", as a grammar author or the app adds it) stacks
    with a colour in either order; a second colour is still a self-repair of the first."""
    import shutil

    folder = tmp_path / "english"
    shutil.copytree(GRAMMAR, folder)
    with (folder / "lexicon.txt").open("a", encoding="utf-8") as f:
        f.write("wooden\tconcept\twooden\tmaterial\nwooden\tattr_adj\twooden\tmaterial\n")
    p = Parser(str(folder))
    both = rt("[x : e|pred==square(x) : cn|p==shape(pred) : t|p1==red(x) : t|p2==color(p1) : t|"
              "p3==wooden(x) : t|p4==material(p3) : t]")
    for text in ("this is a red wooden square .", "this is a wooden red square ."):
        r = p.parse(_tokens(text), speaker="T")
        assert r.ok and r.complete, text
        assert is_subtype(r.state.semantics(), both, relabel=True), str(r.state.semantics())
        assert "info(material=wooden)" in [str(a) for a in acts_of_state(r.state)]
    # a second colour repairs the first, across the other class
    repaired = p.parse(_tokens("this is a red wooden uh blue square ."), speaker="T").state.semantics()
    assert is_subtype(repaired, rt("[x : e|p==blue(x) : t|p1==wooden(x) : t]"), relabel=True), \
        str(repaired)
    assert not is_subtype(repaired, rt("[x : e|p==red(x) : t]"), relabel=True), str(repaired)


def test_self_repair_replaces_the_noun(parser: Any) -> None:
    got = _semantics(parser, ("L", "a square sorry circle"))
    assert is_subtype(got, rt("[x : e|pred==circle(x) : cn|p==shape(pred) : t]"), relabel=True), str(got)
    assert not is_subtype(got, rt("[x : e|pred==square(x) : cn]"), relabel=True), str(got)


# Exchanges between a tutor T and a learner L, parsed in one context.
DIALOGUES = [
    # wh-question and short answer: the answer completes the question's proposition
    ([("T", "what is this?"), ("L", "a square.")],
     ("[x3 : e|pred1==square(x3) : cn|p4==shape(pred1) : t|x2==this : e|e1==eq : es|head==e1 : es|"
     "p1==pres(e1) : t|p2==subj(e1, x2) : t|p3==obj(e1, x3) : t]")),
    ([("T", "what colour is this?"), ("L", "red.")],
     ("[x3==red : e|p5==color(x3) : t|pred1==color(x3) : cn|p1==attr(pred1) : t|x2==this : e|"
     "e1==eq : es|head==e1 : es|p2==pres(e1) : t|p3==subj(e1, x2) : t|p4==obj(e1, x3) : t]")),
    # a short answer left open, accepted by the tutor in the next turn
    ([("T", "what is this?"), ("L", "a red square"), ("T", "yes.")],
     ("[x3 : e|pred1==square(x3) : cn|p6==shape(pred1) : t|p4==red(x3) : t|p5==color(p4) : t|"
     "x2==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x2) : t|p3==obj(e1, x3) : t]")),
    # polar question accepted: the question's content, now asserted
    ([("T", "is this red?"), ("L", "yes.")],
     ("[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
     "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
    # polar question rejected: the question's content, negated
    (
        [("T", "is this red?"), ("L", "no.")],
        ("[x2==red : e|p4==color(x2) : t|x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|"
        "p2==subj(e1, x1) : t|p3==obj(e1, x2) : t|p5==neg(e1) : t]"),
    ),
    # rejection and correction in one turn: the correction is the last clause
    (
        [("T", "is this red?"), ("L", "no, it is blue.")],
        ("[x4==blue : e|p9==color(x4) : t|x3==this : e|e2==eq : es|head==e2 : es|p6==pres(e2) : t|"
        "p7==subj(e2, x3) : t|p8==obj(e2, x4) : t]"),
    ),
    # correction after an assertion
    ([("L", "this is red."), ("T", "no, it is a circle.")],
     ("[x4 : e|pred1==circle(x4) : cn|p8==shape(pred1) : t|x3==this : e|e3==eq : es|head==e3 : es|"
     "p5==pres(e3) : t|p6==subj(e3, x3) : t|p7==obj(e3, x4) : t]")),
    # a fragment correction reuses the rejected clause: "no, [this is] a circle"
    ([("T", "is this a square?"), ("L", "no, a circle.")],
     ("[x3 : e|pred2==circle(x3) : cn|p6==shape(pred2) : t|x1==this : e|e1==eq : es|head==e1 : es|"
     "p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x3) : t]")),
    ([("L", "this is a square."), ("T", "no. a circle.")],
     ("[x3 : e|pred2==circle(x3) : cn|p6==shape(pred2) : t|x1==this : e|e1==eq : es|head==e1 : es|"
     "p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x3) : t]")),
    # the attribute question answered
    ([("T", "the shape?"), ("L", "square.")],
     ("[x3==square : e|p6==shape(x3) : t|x1 : e|pred1==shape(x1) : cn|p2==attr(pred1) : t|p1==def(x1) : t|"
     "e1==eq : es|head==e1 : es|p3==pres(e1) : t|p4==subj(e1, x1) : t|p5==obj(e1, x3) : t]")),
    # split utterances: the other speaker completes the clause
    ([("T", "so this one is"), ("L", "red.")],
     ("[x2==red : e|p6==color(x2) : t|x1 : e|p1==def(x1) : t|p2==here(x1) : t|e1==eq : es|"
     "head==e1 : es|p3==pres(e1) : t|p4==subj(e1, x1) : t|p5==obj(e1, x2) : t]")),
    ([("L", "this is a red"), ("T", "square.")],
     ("[x2 : e|pred1==square(x2) : cn|p6==shape(pred1) : t|p4==red(x2) : t|p5==color(p4) : t|"
     "x1==this : e|e1==eq : es|head==e1 : es|p1==pres(e1) : t|p2==subj(e1, x1) : t|p3==obj(e1, x2) : t]")),
]


@pytest.mark.parametrize(("turns", "expected"), DIALOGUES,
                         ids=[" / ".join(t for _, t in turns) for turns, _ in DIALOGUES])
def test_dialogue_semantics(parser: Any, turns: list[tuple[str, str]], expected: str) -> None:
    got = _state(parser, turns).semantics()
    assert alpha_equivalent(got, rt(expected)), str(got)


# ------------------------------------------------------------------ speech acts


def _acts(parser: Any, text: str) -> list[str]:
    return [str(a) for a in acts_of_state(parser.parse(_tokens(text), speaker="T").state)]


ACTS = [
    ("this is a red square.", ["info(colour=red, shape=square)"]),
    ("it is red.", ["info(colour=red)"]),
    ("is this red?", ["polar(colour=red)"]),
    ("what shape is this?", ["ask(shape)"]),
    ("and the colour?", ["ask(colour)"]),
    ("i don't know the colour.", ["dontknow(colour)"]),
    ("ok.", ["ack"]),
    ("no.", ["reject"]),
    ("this is not red.", ["reject"]),
    ("got it.", ["ack"]),
    ("next.", ["next"]),
]


@pytest.mark.parametrize(("text", "expected"), ACTS, ids=[s for s, _ in ACTS])
def test_speech_acts(parser: Any, text: str, expected: list[str]) -> None:
    assert _acts(parser, text) == expected


# ------------------------------------------------------------------ the BURCHAK templates


def test_burchak_templates_and_fillings(shared_dir: Path) -> None:
    corpus = shared_dir / "corpora" / "burchak"
    values = burchak.read_slot_values(corpus / "slot-values.txt")
    assert values["%colorvalue"] == ("red", "blue", "green", "black", "purple", "orange")
    assert values["%shapevalue"] == ("square", "triangle", "circle")
    templates = burchak.read_templates(corpus / "dialogues.txt")
    texts = [t.text for t in templates]
    assert len(texts) == len(set(texts)) > 300
    assert "<none>" not in texts and all("<rt>" not in t for t in texts)
    by_text = {t.text: t for t in templates}
    assert by_text["yes."].label == "Ack()" and by_text["yes."].count > 50
    assert by_text["it is %colorvalue."].label == "Info(color=%colorvalue)"
    filled = [f for t in templates for f in burchak.fill(t, values)]
    assert all("%" not in f.text for f in filled)
    both = burchak.fill(by_text["a %colorvalue %shapevalue"], values)
    assert [f.text for f in both][:3] == ["a red square", "a blue triangle", "a green circle"]
    assert len(both) == 6 and {f.values["%colorvalue"] for f in both} == set(COLOURS)
    assert len(burchak.fill(by_text["yes."], values)) == 1


def test_burchak_labels_as_acts() -> None:
    vals = {"%colorvalue": "red", "%shapevalue": "square"}
    assert [str(a) for a in burchak.label_acts("Reject()&&Info(color=%colorvalue)", vals)] == [
        "reject", "info(colour=red)"]
    assert [str(a) for a in burchak.label_acts("info(color&shape)", vals)] == [
        "info(colour=red, shape=square)"]
    assert [str(a) for a in burchak.label_acts("Ask(shape)", vals)] == ["ask(shape)"]
    assert [str(a) for a in burchak.label_acts("donotknow(color)", vals)] == ["dontknow(colour)"]
    assert burchak.acts_match([burchak.parse_act("accept"), burchak.parse_act("info(colour=red)")],
                        burchak.label_acts("Ack()&&Info(color=%colorvalue)", vals))
    assert not burchak.acts_match([burchak.parse_act("info(colour=blue)")],
                            burchak.label_acts("Info(color=%colorvalue)", vals))


def test_the_utterance_file_lists_the_utterances_of_these_tests() -> None:
    """``lexicon/english/test-utterances.txt`` (what ``bench/ds_generate.py`` round-trips)."""
    text = (GRAMMAR / "test-utterances.txt").read_text(encoding="utf-8")
    listed = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    here = [row[0] for table in (SENTENCES, CONTAINS, ACTS) for row in table]
    here += [text for turns, _ in DIALOGUES for _, text in turns]
    assert listed == here
