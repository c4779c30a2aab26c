"""ds_grammar/testing/runner.py: running grammar test files, each kind of failure."""

from __future__ import annotations

from pathlib import Path

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.testing.runner import equivalent, grammar_of, run_tests
from ds_grammar.testing.testfile import read_test_text
from ttr.parse import parse

RED = ("[x==this : e|y==red : e|p==color(y) : t|e==eq : es|head==e : es|q==pres(e) : t"
       "|r==subj(e, x) : t|s==obj(e, y) : t]")


def run(text: str) -> tuple[int, list[str]]:
    report = run_tests(read_test_text(text, "t.txt"), DEFAULT_GRAMMAR)
    return report.passed, [str(f) for f in report.failures]


def test_passing_checks() -> None:
    passed, failures = run(f"parse: this is red .\n  semantics: {RED}\n  acts: info(colour=red)\n"
                           "  complete: yes\nfail: this are red .\n")
    assert failures == [] and passed == 5


def test_semantics_failure_shows_the_field_diff() -> None:
    _, (failure,) = run("parse: this is red .\n  semantics: " + RED.replace("red", "blue"))
    assert failure.splitlines() == [
        "t.txt:2:3: semantics: not the expected record type for 'this is red .'",
        "    different  y==blue : e  (got x2==red : e)"]


def test_missing_and_extra_fields() -> None:
    expected = RED.replace("|s==obj(e, y) : t", "|s==obj(e, y) : t|n==neg(e) : t")
    _, (failure,) = run(f"parse: this is red .\n  semantics: {expected}")
    assert "    missing    n==neg(e) : t" in failure.splitlines()
    _, (failure,) = run(f"parse: this is not red .\n  semantics: {RED}")
    assert "    extra      p4==neg(e1) : t" in failure.splitlines()


def test_a_word_that_fails() -> None:
    _, (failure,) = run("parse: this are red .\n  acts: info(colour=red)")
    assert failure.splitlines() == ["t.txt:1:1: parse: 'this are red .' does not parse",
                                    "    word 2 'are' does not parse",
                                    "    word 4 '.' does not parse"]
    _, (failure,) = run("parse: what is blorf ?")
    assert "word 3 'blorf' does not parse" in failure


def test_fail_item_that_parses() -> None:
    _, (failure,) = run("fail: this is red .")
    assert failure.startswith("t.txt:1:1: fail: 'this is red .' parses, every word")
    assert "final: [" in failure


def test_acts_and_complete_failures() -> None:
    _, failures = run("parse: this is red .\n  acts: ask\n  complete: no")
    assert failures == [
        ("t.txt:2:3: acts: not the expected acts for 'this is red .'\n"
         "    expected ask\n    got      info(colour=red)"),
        "t.txt:3:3: complete: no, but 'this is red .' is complete"]


def test_dialogue_checks() -> None:
    text = ("dialogue: d\n  T: what is this ?\n    acts: ask\n  L: a square .\n"
            "    acts: info(shape=circle)\n    agreed: [x : e]\n  L: you is right .\n")
    passed, failures = run(text)
    assert passed == 3
    assert failures[0].startswith("t.txt:5:5: acts: not the expected acts for L: 'a square .'")
    assert failures[1].startswith("t.txt:6:5: agreed: not the expected record type")
    assert "extra" in failures[1]
    assert failures[2].startswith("t.txt:7:3: L: 'you is right .' does not parse")
    passed, failures = run("dialogue: d\n  T: this is red .\n    ok: no\n")
    assert failures == ["t.txt:2:3: ok: no, but every word of T: 'this is red .' parses"]


def test_one_speaker_dialogue() -> None:
    assert run("dialogue: d\n  T: this is red .\n  T: it is red .\n")[1] == []


def test_equivalent_is_up_to_relabelling_both_ways() -> None:
    a, b = parse("[x==o : e|p==red(x) : t]"), parse("[y==o : e|q==red(y) : t]")
    assert equivalent(a, b) and not equivalent(a, parse("[y==o : e]"))


def test_grammar_of_a_test_file(tmp_path: Path) -> None:
    assert grammar_of(Path(DEFAULT_GRAMMAR) / "grammar-tests.txt") == DEFAULT_GRAMMAR
    assert grammar_of(tmp_path / "t.txt") == DEFAULT_GRAMMAR
    (tmp_path / "lexicon.txt").write_text("", encoding="utf-8")
    assert grammar_of(tmp_path / "t.txt") == str(tmp_path)
