"""Generation in dialogue context (ds_grammar/generation/generator.py): every move of the tutoring
study, for all six colours and three shapes, in +CD and -CD.

The goal of a move is the record type the context should have established after it:
``ctx.turn(speaker, reference).agreed()`` (-CD: the same in a ``DialogueContext.new(cd=False)``
context). The generated words, parsed in the same context, must be accepted as a turn,
establish a record type equivalent to the goal, and take no more words than the reference.
Moves whose goals coincide (a question establishes nothing, so its goal is what was agreed
before it) are realised by the shortest words with that goal: shortest wins.
"""

from __future__ import annotations

from functools import cache

import pytest

from ds_grammar.dialogue.context import DialogueContext
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.generation.generator import Generator, NoSentence, equivalent, generate
from ttr.memo import clear_caches

COLOURS = ("black", "blue", "green", "orange", "purple", "red")
SHAPES = ("circle", "square", "triangle")

History = tuple[tuple[str, str], ...]


def _next(values: tuple[str, ...], v: str) -> str:
    return values[(values.index(v) + 1) % len(values)]


def _moves() -> list[tuple[bool, History, str, str]]:
    """(cd, turns before, speaker, reference) for every move of the study."""
    out: list[tuple[bool, History, str, str]] = []

    def add(cd: bool, history: History, speaker: str, reference: str) -> None:
        out.append((cd, history, speaker, reference))

    what, colour_q, shape_q = "what is this ?", "what colour is this ?", "what shape is this ?"
    for cd in (True, False):
        # tutor questions and statements, at the start
        for q in (what, colour_q, shape_q, *(f"is this a {s} ?" for s in SHAPES),
                  *(f"is this {v} ?" for v in COLOURS)):
            add(cd, (), "T", q)
        for v in COLOURS:
            for s in SHAPES:
                add(cd, (), "T", f"this is a {v} {s}")
                add(cd, (("T", what),), "L", f"this is a {v} {s}")
                if cd:
                    add(cd, (("T", what),), "L", f"a {v} {s}")
        # learner answers, full and short
        for v in COLOURS:
            add(cd, (("T", colour_q),), "L", f"it is {v}")
            if cd:
                add(cd, (("T", colour_q),), "L", v)
        for s in SHAPES:
            add(cd, (("T", shape_q),), "L", f"it is a {s}")
            if cd:
                add(cd, (("T", shape_q),), "L", f"a {s}")
                add(cd, (("T", shape_q),), "L", f"errm , maybe a {s} ?")
                add(cd, (("T", what),), "L", f"errm , maybe a {s} ?")
        for q in (what, colour_q, shape_q, "is this red ?"):
            add(cd, (("T", q),), "L", "I don't know")
        # polar answers and corrections
        for v in COLOURS:
            h: History = (("T", f"is this {v} ?"),)
            add(cd, h, "L", f"no , it is {_next(COLOURS, v)}")
            if cd:
                add(cd, h, "L", "yes")
                add(cd, h, "L", "no")
        for s in SHAPES:
            h = (("T", f"is this a {s} ?"),)
            add(cd, h, "L", f"no , it is a {_next(SHAPES, s)}")
            if cd:
                add(cd, h, "L", "yes")
                add(cd, h, "L", "no")
                add(cd, h, "L", f"no , a {_next(SHAPES, s)}")
        # tutor feedback on the learner's answer, and the learner's acknowledgement
        for v in COLOURS:
            w = _next(COLOURS, v)
            h = (("T", colour_q), ("L", v if cd else f"it is {v}"))
            add(cd, h, "T", f"no , it is {w}")
            add(cd, (*h, ("T", f"no , it is {w}")), "L", "ok" if cd else f"it is {w}")
            if cd:
                add(cd, h, "T", "yes")
                add(cd, h, "T", "no")
        for s in SHAPES:
            t = _next(SHAPES, s)
            h = (("T", shape_q), ("L", f"a {s}" if cd else f"it is a {s}"))
            add(cd, h, "T", f"no , it is a {t}")
            if cd:
                add(cd, h, "T", "yes")
                add(cd, h, "T", f"no , a {t}")
        for v, s in zip(COLOURS, SHAPES * 2):
            add(cd, (("T", f"this is a {v} {s}"),), "L", "ok" if cd else f"this is a {v} {s}")
        # split utterances (+CD only: the tutor's part is no full sentence)
        if cd:
            add(cd, (), "T", "so this is")
            for v in COLOURS:
                add(cd, (("T", "so this is"),), "L", v)
            for s in SHAPES:
                add(cd, (("T", "so this is"),), "L", f"a {s}")
        # learner questions, and the tutor's answers
        add(cd, (), "L", colour_q)
        for v in COLOURS:
            add(cd, (), "L", f"is this {v} ?")
            add(cd, (("L", colour_q),), "T", f"it is {v}")
            add(cd, (("L", f"is this {v} ?"),), "T", f"no , it is {_next(COLOURS, v)}")
            if cd:
                add(cd, (("L", colour_q),), "T", v)
                add(cd, (("L", f"is this {v} ?"),), "T", "yes")
                add(cd, (("L", f"is this {v} ?"),), "T", "no")
    return out


MOVES = _moves()

def _id(move: tuple[bool, History, str, str]) -> str:
    cd, history, speaker, reference = move
    before = " / ".join(f"{s}: {t}" for s, t in history)
    return f"{'+' if cd else '-'}CD [{before}] {speaker}: {reference}"


@cache
def _context(cd: bool, history: History) -> DialogueContext:
    ctx = DialogueContext.new(cd=cd)
    for speaker, text in history:
        ctx = ctx.turn(speaker, text)
        assert ctx.turns[-1].ok, f"the history turn {speaker}: {text!r} does not parse"
    return ctx


@pytest.mark.parametrize("move", [pytest.param(m, id=_id(m)) for m in MOVES])
def test_move_is_generated(move: tuple[bool, History, str, str]) -> None:
    cd, history, speaker, reference = move
    ctx = _context(cd, history)
    ref = ctx.turn(speaker, reference)
    assert ref.turns[-1].ok, f"the reference {reference!r} is not accepted as a turn"
    goal = ref.agreed()
    try:
        r = generate(goal, ctx, speaker=speaker)
    except NoSentence as e:
        pytest.fail(f"no realisation of the goal of {reference!r}: {e}")
    after = ctx.turn(speaker, list(r.words))
    assert after.turns[-1].ok, (r.words, "not accepted as a turn")
    assert equivalent(after.agreed(), goal), (r.words, str(after.agreed()), str(goal))
    assert len(r.words) <= len(tokenize(reference)), (r.words, reference)


def test_the_short_answer_wins_in_cd_and_a_full_sentence_in_minus_cd() -> None:
    plus, minus = _context(True, (("T", "what shape is this ?"),)), \
        _context(False, (("T", "what shape is this ?"),))
    short = generate(plus.turn("L", "a circle").agreed(), plus, speaker="L")
    assert short.words == ("a", "circle")
    full = generate(minus.turn("L", "it is a circle").agreed(), minus, speaker="L")
    assert len(full.words) == 4 and full.words[-1] == "circle"
    assert not minus.turn("L", ["a", "circle"]).turns[-1].ok  # -CD takes no fragment


def test_polar_answers_in_context() -> None:
    ctx = _context(True, (("T", "is this red ?"),))
    yes = generate(ctx.turn("L", "yes").agreed(), ctx, speaker="L")
    no = generate(ctx.turn("L", "no").agreed(), ctx, speaker="L")
    assert len(yes.words) == len(no.words) == 1
    assert not equivalent(yes.semantics, no.semantics)  # "no" negates what "yes" accepts


def test_repeated_generation_is_cached() -> None:
    ctx = _context(True, (("T", "what colour is this ?"),))
    goal = ctx.turn("L", "red").agreed()
    first = generate(goal, ctx, speaker="L")
    assert generate(goal, ctx, speaker="L") is first
    # a context rebuilt from the same turns (a new dialogue of the study) hits the cache
    again = DialogueContext.new().turn("T", "what colour is this ?")
    assert again is not ctx and generate(goal, again, speaker="L") is first
    # another speaker, goal or context is another entry
    assert generate(goal, ctx, speaker="T") is not first


def test_no_sentence_is_cached_too(monkeypatch: pytest.MonkeyPatch) -> None:
    ctx = _context(True, (("T", "what colour is this ?"),))
    from ttr.parse import parse

    searches: list[object] = []
    search = Generator.generate

    def counted(self: Generator, goal: object, *args: object, **kwargs: object) -> object:
        searches.append(goal)
        return search(self, goal, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(Generator, "generate", counted)
    clear_caches()
    goal = parse("[x1==blorp : e|head==x1 : e]")
    for _ in range(2):
        with pytest.raises(NoSentence):
            generate(goal, ctx, speaker="L")
    assert len(searches) == 1  # the second answer came from the cache
    with pytest.raises(NoSentence):
        generate(parse("[x1==blorp2 : e|head==x1 : e]"), ctx, speaker="L")
    assert len(searches) == 2


def test_the_cache_never_changes_a_result() -> None:
    ctx = _context(True, (("T", "what colour is this ?"),))
    for v in COLOURS[:3]:
        goal = ctx.turn("L", v).agreed()
        cached = generate(goal, ctx, speaker="L")
        clear_caches()
        fresh = generate(goal, ctx, speaker="L")
        assert fresh is not cached and fresh.words == cached.words == (v,)
