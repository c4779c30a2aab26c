r"""The realisation of moves by the grammar in one shared dialogue context, memoised by
dialogue history.

A move's goals (:func:`tutoring.goals.goal_parts`) are record types;
:func:`ds_grammar.generation.generator.generate` finds the words that realise each goal
*in context*, and the words are parsed into the one shared
:class:`ds_grammar.dialogue.context.DialogueContext` (``cd=False`` is the -CD condition).
No string is picked: "red", "a square", "yes" (+CD) and "this is red" (-CD) are what the
generator finds for the same goal in different contexts.

Every realisation is checked by parsing it: its acts must be the ones the move intends and
an informative goal must be equivalent to what the context then agrees; when the grammar
cannot realise the preferred goal the next-best one is tried (recorded in
:attr:`Node.fallback`), else :class:`~tutoring.moves.LanguageError`.

:class:`Language` memoises ``(cd, history of (speaker, move)) -> Node`` (the words, acts,
new context and the clauses established), bounded in memory and, with a
:class:`~tutoring.realisation_store.RealisationStore` (:meth:`Language.on_disk`), on disk
under :func:`grounding.dataset.default_cache_dir`, keyed by a hash of the grammar folder
and of the modules that decide the words.

>>> from tutoring.moves import Ask, Tell
>>> lang = Language()
>>> n = lang.say((), "L", Ask(("color",)), cd=True)
>>> n.acts
('ask(colour)',)
>>> a = lang.say(n.history, "T", Tell((("color", "red"),)), cd=True)
>>> a.acts, a.lessons[0].positives
(('info(colour=red)',), ('red',))
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import os
from collections.abc import Callable, Sequence
from pathlib import Path as FsPath
from typing import Any

import attrs

from ds_grammar import DEFAULT_GRAMMAR
from ds_grammar.dialogue.context import DialogueContext, combine
from ds_grammar.errors import GrammarError
from ds_grammar.generation.generator import context_judge, equivalent, generate
from grounding.dataset import default_cache_dir
from ttr.alpha import alpha_equivalent
from ttr.types import E, Field, RecordType, Singleton, Const, Type
from tutoring.goals import Goal, established, goal_parts
from tutoring.grounded import Lesson, lesson
from tutoring.moves import History, LanguageError, Move, exchange, parse_act
from tutoring.realisation_store import RealisationStore

__all__ = ["Language", "Node", "default_language", "key_sources"]

IN_CONTEXT_STATES = 3000
"""Parser steps the generator may spend on a goal in context (the realisations it finds
take at most ~2,500; a failing search is what costs)."""
FALLBACK_STATES = 2000
"""... when the goal has a next-best realisation to fall back on ("this is a circle" after
"i don't know" takes ~1,700)."""
SAVE_EVERY = 100
"""New realisations after which a store is written (the shared language also saves at
exit): worker processes of a parallel study may never run their exit handlers."""
VERSION = 4
"""Bump when what a move means (its goals) changes: part of the disk cache's key."""


@attrs.frozen(eq=False)
class Node:
    """A point of a dialogue: the history that led here and the last turn."""

    history: History
    cd: bool
    speaker: str
    words: tuple[str, ...]
    acts: tuple[str, ...]
    segments: tuple[tuple[str, ...], ...]  # the words of each part of the turn
    fallback: str = ""  # "" when the preferred goal was realised, else what was used
    plan: tuple[int, tuple[str, ...]] = (0, ())  # the option used, and how each part was made
    # lazily known: a node loaded from the disk cache has its lessons and agreed text but
    # parses its turn (to get its context and clauses) only when a longer dialogue needs it
    _ctx: list[DialogueContext | None] = attrs.field(factory=lambda: [None], repr=False)
    _books: list[tuple[tuple[RecordType, ...], tuple[RecordType, ...]] | None] = attrs.field(
        factory=lambda: [None], repr=False)
    _lessons: list[tuple[Lesson, ...] | None] = attrs.field(factory=lambda: [None], repr=False)
    _agreed: list[str | None] = attrs.field(factory=lambda: [None], repr=False)
    _owner: list[Language | None] = attrs.field(factory=lambda: [None], repr=False)

    def _the_books(self) -> tuple[tuple[RecordType, ...], tuple[RecordType, ...]]:
        books = self._books[0]
        if books is None:
            owner = self._owner[0]
            assert owner is not None, "a node without its context knows its books"
            owner.context(self, self.cd)
            books = self._books[0]
            assert books is not None
        return books

    @property
    def turn_established(self) -> tuple[RecordType, ...]:
        """-CD: the clauses this turn established (its own fresh clauses)."""
        return self._the_books()[0]

    @property
    def established(self) -> tuple[RecordType, ...]:
        """Every clause established so far, in order."""
        return self._the_books()[1]

    @property
    def agreed(self) -> str:
        """Every clause established so far as one record type, in DyLan notation
        (memoised)."""
        text = self._agreed[0]
        if text is None:
            text = self._agreed[0] = str(combine(self.established))
        return text

    @property
    def text(self) -> str:
        return " ".join(self.words)

    @property
    def lessons(self) -> tuple[Lesson, ...]:
        """The lessons of every clause established so far (memoised)."""
        got = self._lessons[0]
        if got is None:
            got = self._lessons[0] = tuple(dict.fromkeys(lesson(rt) for rt in self.established))
        return got


def key_sources() -> tuple[FsPath, ...]:
    """The source files whose code decides a realisation, part of the disk cache's key:
    every module of ``ds_grammar`` and ``ttr``, and the tutoring modules that build goals
    and realise them."""
    import ds_grammar
    import ttr

    out: list[FsPath] = []
    for pkg in (ds_grammar, ttr):
        assert pkg.__file__ is not None
        root = FsPath(pkg.__file__).parent
        out += sorted(root.rglob("*.py"), key=lambda p: p.relative_to(root).as_posix())
    here = FsPath(__file__).parent
    out += [here / name for name in ("moves.py", "goals.py", "grounded.py", "realiser.py")]
    return tuple(out)


@functools.lru_cache(maxsize=8)
def _sources_digest(paths: tuple[FsPath, ...]) -> str:
    h = hashlib.sha256()
    for p in paths:
        h.update(p.parent.name.encode() + b"/" + p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()


class Language:
    """Realises moves in context for both conditions of context-dependency, memoised by
    dialogue history (``(cd, ((speaker, move), ...))``)."""

    def __init__(self, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR, *,
                 max_nodes: int = 200_000, store: RealisationStore | None = None) -> None:
        self.grammar = os.fspath(grammar)
        self.max_nodes = max_nodes
        self.store = store
        self._nodes: dict[tuple[bool, History], Node] = {}
        self._roots: dict[bool, DialogueContext] = {}
        self.misses = 0
        self.hits = 0
        self._stored: dict[tuple[bool, History], tuple[Any, ...]] | None = None
        self._dirty = False
        self._unsaved = 0

    @classmethod
    def on_disk(cls, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR, *,
                cache_dir: str | os.PathLike[str] | None = None, max_nodes: int = 200_000
                ) -> Language:
        """A language whose realisations are also kept in a :class:`RealisationStore`
        under ``cache_dir`` (default :func:`grounding.dataset.default_cache_dir`), in a
        file named by :meth:`fingerprint`; read when first needed, written by
        :meth:`save`."""
        lang = cls(grammar, max_nodes=max_nodes)
        d = FsPath(cache_dir) if cache_dir is not None else default_cache_dir()
        lang.store = RealisationStore(d / f"tutoring-language-{lang.fingerprint()}.pkl")
        return lang

    def stored(self) -> dict[tuple[bool, History], tuple[Any, ...]]:
        """The stored realisations (read from the store on first use)."""
        if self._stored is None:
            self._stored = self.store.load() if self.store is not None else {}
        return self._stored

    # ------------------------------------------------------------ cache keys
    def fingerprint(self) -> str:
        """A hash of the grammar folder's files, of the source files that decide a
        realisation (:func:`key_sources`: the generator, parser and context, TTR, this
        module) and of :data:`VERSION` (a stored realisation is also parsed again when
        loaded, and dropped if its acts differ)."""
        h = hashlib.sha256(f"tutoring.realiser {VERSION}".encode())
        folder = FsPath(self.grammar)
        for p in sorted(folder.rglob("*")):
            if p.is_file():
                h.update(p.relative_to(folder).as_posix().encode())
                h.update(p.read_bytes())
        h.update(_sources_digest(key_sources()).encode())
        return h.hexdigest()[:16]

    def save(self) -> None:
        """Write the new realisations to the store (merged with what is there)."""
        if self.store is None or not self._dirty:
            return
        self.store.save(self.stored())
        self._dirty = False
        self._unsaved = 0

    # ------------------------------------------------------------ contexts
    def root(self, cd: bool) -> DialogueContext:
        r = self._roots.get(cd)
        if r is None:
            r = self._roots[cd] = DialogueContext.new(self.grammar, participants=("T", "L"), cd=cd)
        return r

    def context(self, node: Node | None, cd: bool) -> DialogueContext:
        """The dialogue context after ``node`` (rebuilt by parsing when it came from disk)."""
        if node is None:
            return self.root(cd)
        ctx = node._ctx[0]
        if ctx is None:
            parent = self._parent(node.history, cd)
            ctx = self.context(parent, cd)
            parsed: list[str] = []
            for seg in node.segments:
                ctx = ctx.turn(node.speaker, seg)
                parsed.extend(ctx.turns[-1].acts)
            if tuple(parsed) != node.acts:
                raise LanguageError(
                    f"stale language cache: {node.text!r} now has the acts {tuple(parsed)}, "
                    f"stored {node.acts} (delete {self.store.path if self.store else 'the store'})")
            node._ctx[0] = ctx
            node._books[0] = self._bookkeeping(cd, node.acts, ctx, parent)
        return ctx

    def _parent(self, history: History, cd: bool) -> Node | None:
        if len(history) <= 1:
            return None
        parent = self._nodes.get((cd, history[:-1]))
        if parent is None:  # evicted: rebuild the path
            parent = self.say(history[:-2], history[-2][0], history[-2][1], cd=cd)
        return parent

    def _bookkeeping(self, cd: bool, acts: tuple[str, ...], ctx: DialogueContext,
                     parent: Node | None) -> tuple[tuple[RecordType, ...], tuple[RecordType, ...]]:
        """(the clauses this turn established, every clause established so far)."""
        if cd:
            est = established(ctx)
            if not alpha_equivalent(combine(est), ctx.agreed()):
                raise LanguageError("the clauses established do not make up what the context "
                                    f"agrees: {combine(est)} vs {ctx.agreed()}")
            return (), est
        turn_est = established(ctx)
        before = parent.established if parent is not None else ()
        if "reject" in acts and parent is not None and parent.turn_established:
            before = before[:len(before) - len(parent.turn_established)]
        return turn_est, before + turn_est

    def node(self, history: History, cd: bool) -> Node | None:
        return self._nodes.get((cd, history)) if history else None

    # ------------------------------------------------------------ saying
    def say(self, history: History, speaker: str, move: Move, *, cd: bool) -> Node:
        """The node after ``speaker`` makes ``move`` following ``history``."""
        new = history + ((speaker, move),)
        key = (cd, new)
        hit = self._nodes.get(key)
        if hit is not None:
            self.hits += 1
            return hit
        parent = self._parent(new, cd)
        stored = self.stored().get(key)
        node = self._from_stored(new, cd, speaker, stored, parent) if stored is not None else None
        if node is None:
            self.misses += 1
            node = self._realise(new, cd, speaker, move, parent)
            self.stored()[key] = (node.words, node.acts, node.segments, node.fallback, node.plan,
                                 node.lessons, node.agreed)
            self._dirty = True
            self._unsaved += 1
            if self.store is not None and self._unsaved >= SAVE_EVERY:
                self.save()
        if len(self._nodes) >= self.max_nodes:
            self._nodes.clear()
        self._nodes[key] = node
        return node

    def _from_stored(self, history: History, cd: bool, speaker: str, stored: tuple[Any, ...],
                     parent: Node | None) -> Node | None:
        if len(stored) != 7:
            return None
        words, acts, segments, fallback, plan, lessons, agreed = stored
        node = Node(history, cd, speaker, words, acts, segments, fallback, plan)
        node._lessons[0] = lessons
        node._agreed[0] = agreed
        node._owner[0] = self
        return node

    def _make(self, history: History, cd: bool, speaker: str, words: tuple[str, ...],
              acts: tuple[str, ...], segments: tuple[tuple[str, ...], ...], fallback: str,
              ctx: DialogueContext, parent: Node | None,
              plan: tuple[int, tuple[str, ...]] = (0, ())) -> Node:
        node = Node(history, cd, speaker, words, acts, segments, fallback, plan)
        node._books[0] = self._bookkeeping(cd, acts, ctx, parent)
        node._ctx[0] = ctx
        node._owner[0] = self
        return node

    def _realise(self, history: History, cd: bool, speaker: str, move: Move,
                 parent: Node | None) -> Node:
        ctx0 = self.context(parent, cd)
        previous = next((m for s, m in reversed(history[:-1]) if s != speaker), None)
        options = goal_parts(move, ctx0, speaker, previous)
        reduced = exchange(history)
        start: int = 0
        hows: tuple[str, ...] = ()
        if reduced != history:
            # the words the move got in its own exchange, if they still do in this context
            small = self.say(reduced[:-1], speaker, move, cd=cd)
            for rank, option in enumerate(options):
                if len(option) != len(small.segments):
                    continue
                done = self._replay(option, small.segments, ctx0, speaker)
                if done is not None:
                    acts, ctx = done
                    fallback = small.fallback if rank == 0 else (
                        f"preferred goal not realised; used option {rank + 1}")
                    return self._make(history, cd, speaker, small.words, acts, small.segments,
                                      fallback, ctx, parent, (rank, small.plan[1]))
            # what the grammar could not realise in the exchange alone is not tried again
            start, hows = small.plan
        failures: list[str] = []
        for rank, option in enumerate(options):
            if rank < start:
                continue
            try:
                segments, acts, ctx, notes, made = self._realise_option(
                    option, ctx0, speaker, hows if rank == start else (),
                    last=rank == len(options) - 1)
            except LanguageError as exc:
                failures.append(str(exc))
                continue
            words = tuple(w for seg in segments for w in seg)
            fallback = "; ".join(
                ([f"option {rank + 1} ({failures[0][:300]})"] if rank else []) + notes)
            return self._make(history, cd, speaker, words, acts, segments, fallback, ctx, parent,
                              (rank, made))
        raise LanguageError(
            f"{speaker} cannot realise {move!r} ({'+' if cd else '-'}CD) after "
            f"{[(s, m) for s, m in history[:-1]]}: " + " | ".join(failures))

    def _replay(self, option: Sequence[Goal], segments: Sequence[tuple[str, ...]],
                ctx: DialogueContext, speaker: str
                ) -> tuple[tuple[str, ...], DialogueContext] | None:
        acts: list[str] = []
        for goal, words in zip(option, segments, strict=True):
            after = ctx.turn(speaker, words)
            if _check(goal, words, after) is not None:
                return None
            acts.extend(after.turns[-1].acts)
            ctx = after
        return tuple(acts), ctx

    def _realise_option(self, option: Sequence[Goal], ctx: DialogueContext, speaker: str,
                        hows: Sequence[str] = (), last: bool = True
                        ) -> tuple[tuple[tuple[str, ...], ...], tuple[str, ...], DialogueContext,
                                   list[str], tuple[str, ...]]:
        """Realise each goal of ``option`` in turn; a goal with ``fresh`` falls back to
        that clause generated out of context (then checked in context); ``hows``: go
        straight out of context for the parts made so in the move's own exchange. Returns
        the segments, acts, context after, the fallbacks taken and how each part was
        made."""
        segments: list[tuple[str, ...]] = []
        acts: list[str] = []
        notes: list[str] = []
        made: list[str] = []
        for i, goal in enumerate(option):
            attempts: list[tuple[str, Callable[[], Any]]] = []
            skip = i < len(hows) and hows[i] == "out of context" and goal.fresh is not None
            budget = FALLBACK_STATES if goal.fresh is not None or not last else IN_CONTEXT_STATES
            if not skip:
                attempts.append(("in context", functools.partial(
                    generate, goal.type, ctx, speaker=speaker, judge=_judge(ctx, goal, speaker),
                    max_states=budget)))
            if goal.fresh is not None:
                attempts.append(("out of context", functools.partial(
                    generate, goal.fresh, None, speaker=speaker,
                    full_sentences=goal.mode == "agreed")))
            problems: list[str] = []
            for how, attempt in attempts:
                try:
                    gen = attempt()
                except GrammarError as exc:
                    problems.append(f"no words {how} for {goal.mode} goal {goal.type}: {exc}")
                    continue
                words = tuple(w for w in gen.words if w != "<rt>")
                after = ctx.turn(speaker, words)
                problem = _check(goal, words, after)
                if problem is not None:
                    problems.append(problem)
                    continue
                if problems:
                    notes.append(f"{' '.join(words)!r} generated {how}: " + problems[0][:300])
                segments.append(words)
                acts.extend(after.turns[-1].acts)
                made.append(how)
                ctx = after
                break
            else:
                raise LanguageError(" / ".join(problems))
        return tuple(segments), tuple(acts), ctx, notes, tuple(made)


def _check(goal: Goal, words: Sequence[str], after: DialogueContext) -> str | None:
    """Why ``words`` (just parsed into ``after``) do not realise ``goal``, or None."""
    turn = after.turns[-1]
    text = " ".join(words)
    if not turn.ok:
        return f"{text!r} does not parse as a turn in context"
    read = [parse_act(a) for a in turn.acts]
    names = [n for n, _ in read]
    if not all(_has_act(names, a) for a in goal.acts):
        return f"{text!r} has the acts {turn.acts}, not {goal.acts}"
    if goal.attributes is not None:
        named = {k for n, slots in read if n in ("info", "polar", "ask") for k in slots}
        if named != goal.attributes:
            return (f"{text!r} has the acts {turn.acts}, which name {sorted(named)}, "
                    f"not {sorted(goal.attributes)}")
    if goal.mode == "agreed" and not equivalent(_agreed(after), goal.type):
        return f"{text!r} does not establish {goal.type}"
    return None


def _has_act(names: Sequence[str], wanted: str) -> bool:
    if wanted == "accept":
        return "accept" in names or "ack" in names
    return wanted in names


def _agreed(ctx: DialogueContext) -> RecordType:
    return ctx.agreed()


_NEVER = RecordType((Field("never", Singleton(E, Const("never"))),))


def _judge(ctx: DialogueContext, goal: Goal, speaker: str) -> Callable[[Any], Type | None]:
    """What the generator compares with the goal after some words from ``ctx``: what the
    context then agrees, or the content of the clauses the words add (a question's must
    be a closed question)."""
    base = ctx if ctx.cd else attrs.evolve(ctx, state=ctx.parser.start())
    if goal.mode == "agreed":
        # as ``ctx.turn(speaker, words)`` takes the words: the turn released, -CD full
        # sentences only (a clause left unreleased is not yet agreed)
        return context_judge(ctx, speaker)
    before = set(base._trees(base.state))

    def turn(st: Any) -> Type:
        c2 = attrs.evolve(base, state=st)
        new = [c for c in c2.clauses() if c.tree not in before]
        if not new or new[-1].question != goal.question or (goal.question and not new[-1].closed):
            return _NEVER
        sem = [c.semantics for c in new if isinstance(c.semantics, RecordType)]
        return combine(sem) if sem else _NEVER

    return turn


_DEFAULT: dict[str, Language] = {}


def default_language(disk: bool | None = None) -> Language:
    """The shared :class:`Language` of this process (kept on disk, and saved at exit,
    unless ``$DSTTR_LANGUAGE_DISK`` is ``0``)."""
    lang = _DEFAULT.get("lang")
    if lang is None:
        use_disk = disk if disk is not None else os.environ.get("DSTTR_LANGUAGE_DISK", "1") != "0"
        lang = _DEFAULT["lang"] = Language.on_disk() if use_disk else Language()
        if use_disk:
            atexit.register(lang.save)
    return lang
