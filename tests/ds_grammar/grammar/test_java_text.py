"""Lexical entries printed and hashed as Java DyLan does (ds_grammar.grammar.java_text)."""

from __future__ import annotations

from pathlib import Path

import pytest

from ds_grammar.grammar.compile import compile_grammar, engine_effect, engine_label
from ds_grammar.grammar.java_text import java_hash, java_texts, templated_macros
from ds_grammar.grammar.loader import load_grammar, load_grammar_texts

# LexicalAction.hashCode of entries of the 2017 grammar, printed by a JVM running DyLan
# at the golden files' commit: a single IF (".", with nested IFs and ground/infer-sa), one
# with a macro keyed by its whole line ("is": event_restrictor(pres) inlined as written),
# one with several top-level IFs and a macro with metavariables ("describe")
JAVA_HASHES = [
    (".", "assert", 717462476),
    ("is", "v_be", 1553144528),
    ("'m", "v_be", 87360659),
    ("describe", "v_tran_inf", -1709284452),
    ("describe", "v_tran_fin", -1687072372),
    ("what", "pron_whq", -589208868),
    ("square", "count", -391357496),
    ("good", "accept", -637668552),
]

DOT_TEXT = """\
IF    Ty(Y>Z)
THEN  abort
ELSE  IF    complete
            Speaker(V)
      THEN  IF    Assert(V)
            THEN  ground
                  put(+eoc)
                  infer-sa
            ELSE  put(Assert(V))
                  ground
                  put(+eoc)
                  infer-sa"""


@pytest.fixture(scope="module")
def grammar_2017(shared_dir: Path):  # type: ignore[no-untyped-def]
    return load_grammar(shared_dir / "dylan-grammars" / "2017-english-ttr")


@pytest.mark.parametrize("word, template, expected", JAVA_HASHES)
def test_hash_is_java_dylans(grammar_2017, word: str, template: str, expected: int) -> None:  # type: ignore[no-untyped-def]
    templated = templated_macros(grammar_2017)
    got = [java_hash(la, engine_label, engine_effect, templated)
           for la in grammar_2017.lexical_actions if la.word == word and la.name == template]
    assert expected in got


def test_text_has_dylans_layout(grammar_2017) -> None:  # type: ignore[no-untyped-def]
    dot = next(la for la in grammar_2017.lexical_actions if la.word == ".")
    text = java_texts(dot, engine_label, engine_effect, templated_macros(grammar_2017))
    assert len(text) == 1
    assert text[0].startswith(DOT_TEXT)


def test_record_type_fields_in_dylans_order() -> None:
    """DyLan's ``TTRRecordType.add`` puts a field after those it depends on, before the
    first with as many variables: ``[e1==eq|head==e1|p2==subj(e1, R.head)|p3==...]``
    prints ``[e1==eq|p3==..|p2==..|head==e1]``."""
    g = load_grammar_texts({
        "lexicon.txt": "is v eq",
        "lexical-actions.txt": "v(PRED)\nIF ?ty(e>t)\nTHEN ttrput(R1^R2^(R1 ++ (R2 ++ "
                               "[e1==PRED:es|head==e1:es|p2==subj(e1, R2.head):t|"
                               "p3==obj(e1, R1.head):t])))\nELSE abort",
        "computational-actions.txt": ""})
    text = java_texts(g.lexical_actions[0], engine_label, engine_effect)[0]
    assert "[e1==eq : es|p3==obj(e1, R1.head) : t|p2==subj(e1, R2.head) : t|head==e1 : es]" \
        in text


def test_compiled_entries_carry_the_hash(grammar_2017) -> None:  # type: ignore[no-untyped-def]
    """Entries of a word with several carry DyLan's hash (the JVM's values for "yes"); a
    word's only entry needs none."""
    eg = compile_grammar(grammar_2017)
    assert {la.name: la.java_hash for la in eg.lexicon["yes"]} == {
        "accept": -732502450, "yes": 1108472623}
    assert [la.java_hash for la in eg.lexicon["'m"]] == [None]
