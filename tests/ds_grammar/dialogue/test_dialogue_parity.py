"""Dialogue parity with Java DyLan on the ``dlg-*`` records of golden_2017.jsonl.

Every golden dialogue is parsed turn by turn, with its speakers, in one
:class:`ds_grammar.dialogue.context.DialogueContext`, by :func:`ds_grammar.dialogue.golden.compare_dialogue`; the
test fails if the share of turns that agree with DyLan (same success, same semantics up to
relabelling) drops below the floor measured when the harness was last improved.
"""

from __future__ import annotations

from pathlib import Path

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.engine.semantics import reported_semantics
from ds_grammar.dialogue import golden
from ttr.types import JoinType


# the figures bench/dialogue_parity.py prints; no slack
FLOOR_AGREE = 173
FLOOR_OK = 173



def _turns(shared_dir: Path) -> list[dict[str, object]]:
    grammar = shared_dir / "dylan-grammars" / "2017-english-ttr"
    recs = golden.dialogue_records(shared_dir / "golden" / "golden_2017.jsonl")
    return [t for r in recs for t in golden.compare_dialogue(r, grammar)]


def test_dialogue_parity_floor(shared_dir: Path) -> None:
    turns = _turns(shared_dir)
    assert len(turns) == 173
    agree = sum(bool(t["agree"]) for t in turns)
    ok = sum(bool(t["ok_match"]) for t in turns)
    bad = [f"{t['id']} turn {t['turn']}: {' '.join(t['tokens'])!r}"  # type: ignore[arg-type]
           for t in turns if not t["agree"]][:5]
    assert ok >= FLOOR_OK, bad
    assert agree >= FLOOR_AGREE, bad


def test_disjunction_after_an_unmerged_unfixed_node(shared_dir: Path) -> None:
    """"good ." after "orange circle": DyLan reports the turn as ``( A || B )``: the unfixed
    node left as it is (the praise about some other x) or merged (about the circle)."""
    grammar = shared_dir / "dylan-grammars" / "2017-english-ttr"
    ctx = DialogueContext.new(grammar, ("usr", "sys"), release_turns=False,
                              order="dylan")
    for who, words in [("usr", ["what", "is", "this", "?"]), ("sys", ["orange", "circle"]),
                       ("usr", ["good", "."])]:
        ctx = ctx.turn(who, words)
    sem = ctx.turns[-1].semantics
    assert isinstance(sem, JoinType)
    left, right = sem.left, sem.right
    assert "good(" in str(left) and "good(" in str(right)
    assert str(left).count(" : e|") + str(left).count(" : e]") > \
        str(right).count(" : e|") + str(right).count(" : e]")  # unmerged has one more entity


def test_accept_after_a_finished_assertion(shared_dir: Path) -> None:
    """"ok" by the other speaker after "this is a purple triangle ." parses (DyLan's
    ``accept``: ``ty(X)`` and ``Assert(X)`` bind different metavariables) and leaves the
    semantics unchanged."""
    grammar = shared_dir / "dylan-grammars" / "2017-english-ttr"
    ctx = DialogueContext.new(grammar, ("usr", "sys"), release_turns=False,
                              order="dylan")
    ctx = ctx.turn("usr", ["this", "is", "a", "purple", "triangle", "."])
    before = ctx.turns[-1].semantics
    ctx = ctx.turn("sys", ["ok"])
    assert ctx.turns[-1].ok
    assert str(ctx.turns[-1].semantics) == str(before)
    assert reported_semantics(ctx.state.tree) == ctx.turns[-1].semantics


def _context_after(shared_dir: Path, turns: list[tuple[str, list[str]]]) -> DialogueContext:
    grammar = shared_dir / "dylan-grammars" / "2017-english-ttr"
    ctx = DialogueContext.new(grammar, ("usr", "sys"), release_turns=False, order="dylan")
    for who, words in turns:
        ctx = ctx.turn(who, words)
    return ctx


def test_bare_shape_fragment_is_a_subject(shared_dir: Path) -> None:
    """"triangle" alone: DyLan takes the edge to the least incomplete tree, the word as the
    subject at ``00`` (2 of 3 nodes open) rather than the unfixed ``0*`` one (2 of 2), so
    its semantics has ``subj(e, x)``; a bare colour adjective stays unfixed (its ``0*`` tree
    is the least incomplete) and has none."""
    sem = str(_context_after(shared_dir, [("sys", ["triangle"])]).turns[-1].semantics)
    assert "x1==triangle" in sem and "subj(" in sem
    sem = str(_context_after(shared_dir, [("sys", ["green"])]).turns[-1].semantics)
    assert "green(" in sem and "subj(" not in sem


def test_context_substitution_reads_the_last_complete_clause(shared_dir: Path) -> None:
    """"the color is ?" after "the shape is square ." and the fragment "square" (the next
    clause, incomplete): DyLan's ``</\\C>`` looks at the most recent *complete* tree only, so
    the copula's object is "the shape" of the finished clause, not the fragment's square."""
    ctx = _context_after(shared_dir, [
        ("usr", ["it", "is", "red", "."]), ("sys", ["red"]),
        ("usr", ["yes", ".", "and", "the", "shape", "is", "square", "."]), ("sys", ["square"]),
        ("usr", ["yes", ".", "and", "the", "color", "is", "?"])])
    sem = str(ctx.turns[-1].semantics)
    assert "question(" in sem and "shape(" in sem and "==square" not in sem
