"""lexicon/english/grammar-tests.txt, the English grammar's own test file, passes (this is
how `make test` runs it), and every kind of item in it can fail."""

from __future__ import annotations

from pathlib import Path

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.testing.runner import run_tests
from ds_grammar.testing.testfile import DialogueTest, FailTest, ParseTest, read_test_file

TEST_FILE = Path(DEFAULT_GRAMMAR) / "grammar-tests.txt"


def test_english_grammar_test_file_passes() -> None:
    report = run_tests(read_test_file(TEST_FILE), DEFAULT_GRAMMAR)
    assert [str(f) for f in report.failures] == []
    assert report.passed >= 150


def test_the_file_covers_the_tutoring_phenomena() -> None:
    items = read_test_file(TEST_FILE).items
    texts = [i.text for i in items if isinstance(i, (ParseTest, FailTest))]
    turns = [t.text for i in items if isinstance(i, DialogueTest) for t in i.turns]
    for phrase in ("what colour is this ?", "is this red ?", "i don't know .",
                   "errm , maybe a square ?", "john likes mary ."):
        assert phrase in texts, phrase
    for phrase in ("a square .", "no , a circle .", "yes .", "so this is ...", "red ."):
        assert phrase in turns, phrase
    failing = [i.text for i in items if isinstance(i, FailTest)]
    for phrase in ("john like mary .", "i likes it .", "this are red ."):
        assert phrase in failing, phrase
