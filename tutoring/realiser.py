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
under :func:`grounding.dataset.default_cache_dir`. The disk keeps only the words the
search found; each entry carries :meth:`Language.fingerprint` (a digest of the grammar
folder and of the code of every module a realisation's words, acts and lessons depend
on, :func:`key_sources`), and a stored realisation is used only after its words are
parsed again in context and found to realise the move's goals, everything else being
derived from that parse (law ``test_a_stored_realisation_is_checked_before_use``).

>>> from tutoring.moves import Ask, Tell
>>> lang = Language()
>>> n = lang.say((), "L", Ask(("color",)), cd=True)
>>> [str(a) for a in n.acts]
['ask(colour)']
>>> a = lang.say(n.history, "T", Tell((("color", "red"),)), cd=True)
>>> [str(x) for x in a.acts], a.lessons[0].positives
(['info(colour=red)'], ('red',))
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
from ds_grammar.dialogue.speech_acts import SpeechAct
from ds_grammar.errors import GrammarError
from ds_grammar.generation.generator import context_judge, equivalent, generate
from grounding.dataset import default_cache_dir
from ttr.alpha import alpha_equivalent
from ttr.types import Const, E, Field, RecordType, Singleton, Type
from tutoring.categories import Kind, folder_wording
from tutoring.goals import Goal, established, goal_parts
from tutoring.grounded import Lesson, lesson
from tutoring.moves import History, LanguageError, Move, act_names, exchange, read_act
from tutoring.provenance import files_digest, folder_digest, source_closure
from tutoring.realisation_store import RealisationStore, StoredRealisation

__all__ = ["Language", "Node", "Realised", "books", "default_language", "key_sources"]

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
    acts: tuple[SpeechAct, ...]
    segments: tuple[tuple[str, ...], ...]  # the words of each part of the turn
    fallback: str = ""  # "" when the preferred goal was realised, else what was used
    plan: tuple[int, tuple[str, ...]] = (0, ())  # the option used, and how each part was made
    # made with the node: its context and clauses; computed when first asked: its lessons
    # and agreed text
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
    """The source files whose code decides a realisation's words, acts and lessons, part
    of the disk memo's key: this module and every module of ours it imports, transitively
    (:func:`tutoring.provenance.source_closure`: the goals, the generator, parser and
    context, TTR, and the grounding modules that make lessons)."""
    return source_closure([__name__])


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

    @classmethod
    def on_disk(cls, grammar: str | os.PathLike[str] = DEFAULT_GRAMMAR, *,
                cache_dir: str | os.PathLike[str] | None = None, max_nodes: int = 200_000
                ) -> Language:
        """A language whose realisations are also kept in a :class:`RealisationStore`
        under ``cache_dir`` (default :func:`grounding.dataset.default_cache_dir`), one
        file per grammar folder, each entry marked with :meth:`fingerprint`; read entry by
        entry when needed, written by :meth:`save`."""
        lang = cls(grammar, max_nodes=max_nodes)
        d = FsPath(cache_dir) if cache_dir is not None else default_cache_dir()
        name = f"tutoring-language-{FsPath(lang.grammar).name}-{folder_digest(lang.grammar)}"
        lang.store = RealisationStore(d / f"{name}.sqlite", lang.fingerprint())
        return lang

    @property
    def wording(self) -> dict[str, Kind]:
        """How each category of the grammar folder's lexicon is worded
        (:func:`tutoring.categories.folder_wording`)."""
        return dict(folder_wording(self.grammar))

    def stored(self) -> int:
        """How many realisations of this code and grammar the store holds (0 without a
        store)."""
        return len(self.store) if self.store is not None else 0

    # ------------------------------------------------------------ cache keys
    def fingerprint(self) -> str:
        """A digest of :data:`VERSION`, of the grammar folder's files and of the code of
        :func:`key_sources` (docstrings and comments aside), which every stored entry
        carries: entries of other code or another grammar are misses."""
        h = hashlib.sha256(f"tutoring.realiser {VERSION}".encode())
        h.update(folder_digest(self.grammar).encode())
        h.update(files_digest(key_sources()).encode())
        return h.hexdigest()[:16]

    def save(self) -> None:
        """Write the new realisations to the store."""
        if self.store is not None:
            self.store.save()

    # ------------------------------------------------------------ contexts
    def root(self, cd: bool) -> DialogueContext:
        r = self._roots.get(cd)
        if r is None:
            r = self._roots[cd] = DialogueContext.new(self.grammar, participants=("T", "L"), cd=cd)
        return r

    def context(self, node: Node | None, cd: bool) -> DialogueContext:
        """The dialogue context after ``node``."""
        if node is None:
            return self.root(cd)
        ctx = node._ctx[0]
        assert ctx is not None, "every node is made with its context"
        return ctx

    def _parent(self, history: History, cd: bool) -> Node | None:
        if len(history) <= 1:
            return None
        parent = self._nodes.get((cd, history[:-1]))
        if parent is None:  # evicted: rebuild the path
            parent = self.say(history[:-2], history[-2][0], history[-2][1], cd=cd)
        return parent

    def _bookkeeping(self, cd: bool, acts: tuple[SpeechAct, ...], ctx: DialogueContext,
                     parent: Node | None) -> tuple[tuple[RecordType, ...], tuple[RecordType, ...]]:
        """(the clauses this turn established, every clause established so far)."""
        if parent is None:
            return books(cd, acts, ctx)
        return books(cd, acts, ctx, parent.turn_established, parent.established)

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
        stored = self.store.get(cd, new) if self.store is not None else None
        node = self._from_stored(new, cd, speaker, move, stored, parent) if stored else None
        if node is None:
            self.misses += 1
            node = self._realise(new, cd, speaker, move, parent)
            if self.store is not None:
                self.store.put(cd, new, StoredRealisation(node.segments, node.fallback,
                                                          node.plan))
                if self.store.unsaved >= SAVE_EVERY:
                    self.save()
        if len(self._nodes) >= self.max_nodes:
            self._nodes.clear()
        self._nodes[key] = node
        return node

    def _from_stored(self, history: History, cd: bool, speaker: str, move: Move,
                     stored: StoredRealisation, parent: Node | None) -> Node | None:
        """The node of a stored realisation, if its words still realise the goals of the
        option it stands for, parsed in this context (else None: it is made afresh)."""
        ctx0 = self.context(parent, cd)
        previous = next((m for s, m in reversed(history[:-1]) if s != speaker), None)
        options = goal_parts(move, ctx0, speaker, previous, self.wording)
        rank = stored.plan[0]
        if not 0 <= rank < len(options) or len(options[rank]) != len(stored.segments):
            return None
        done = self._replay(options[rank], stored.segments, ctx0, speaker)
        if done is None:
            return None
        acts, ctx = done
        return self._make(history, cd, speaker, stored.words, acts, stored.segments,
                          stored.fallback, ctx, parent, stored.plan)

    def _make(self, history: History, cd: bool, speaker: str, words: tuple[str, ...],
              acts: tuple[SpeechAct, ...], segments: tuple[tuple[str, ...], ...], fallback: str,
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
        options = goal_parts(move, ctx0, speaker, previous, self.wording)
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

    def in_context(self, ctx: DialogueContext, speaker: str, move: Move,
                   previous: Move | None = None) -> Realised:
        """``move`` realised by ``speaker`` in the dialogue context ``ctx`` itself (any
        context, such as one of a person's free turns; not memoised): the first of its
        options (:func:`tutoring.goals.goal_parts`, ``previous`` the other speaker's
        last move) the grammar realises there, checked by parsing
        (:class:`~tutoring.moves.LanguageError` if none)."""
        options = goal_parts(move, ctx, speaker, previous, self.wording)
        failures: list[str] = []
        for rank, option in enumerate(options):
            try:
                segments, acts, after, notes, _ = self._realise_option(
                    option, ctx, speaker, last=rank == len(options) - 1)
            except LanguageError as exc:
                failures.append(str(exc))
                continue
            words = tuple(w for seg in segments for w in seg)
            return Realised(words, acts, after, "; ".join(notes))
        raise LanguageError(f"{speaker} cannot realise {move!r} in this context: "
                            + " | ".join(failures))

    def _replay(self, option: Sequence[Goal], segments: Sequence[tuple[str, ...]],
                ctx: DialogueContext, speaker: str
                ) -> tuple[tuple[str, ...], DialogueContext] | None:
        acts: list[SpeechAct] = []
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
        acts: list[SpeechAct] = []
        notes: list[str] = []
        made: list[str] = []
        for i, goal in enumerate(option):
            attempts: list[tuple[str, Callable[[], Any]]] = []
            skip = i < len(hows) and hows[i] == "out of context" and goal.fresh is not None
            budget = FALLBACK_STATES if goal.fresh is not None or not last else IN_CONTEXT_STATES
            if not skip:
                attempts.append(("in context", functools.partial(
                    generate, goal.type, ctx, grammar=self.grammar, speaker=speaker,
                    judge=_judge(ctx, goal, speaker), max_states=budget)))
            if goal.fresh is not None:
                attempts.append(("out of context", functools.partial(
                    generate, goal.fresh, None, grammar=self.grammar, speaker=speaker,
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


@attrs.frozen(eq=False)
class Realised:
    """A move realised in a given context: its words, their acts, the context after
    them, and the fallbacks taken ("" when none)."""

    words: tuple[str, ...]
    acts: tuple[SpeechAct, ...]
    context: DialogueContext
    note: str = ""


def books(cd: bool, acts: Sequence[SpeechAct], ctx: DialogueContext,
          previous_turn: Sequence[RecordType] = (), before: Sequence[RecordType] = ()
          ) -> tuple[tuple[RecordType, ...], tuple[RecordType, ...]]:
    """The books of a turn with ``acts`` that led to ``ctx``: (the clauses the turn
    established, every clause established so far). +CD: the context's own clauses (the
    whole dialogue); -CD: each turn is parsed afresh, so the turn's clauses follow
    ``before`` (every clause established before it), a rejection withdrawing
    ``previous_turn`` (the clauses the turn before established)."""
    if cd:
        est = established(ctx)
        if not alpha_equivalent(combine(est), ctx.agreed()):
            raise LanguageError("the clauses established do not make up what the context "
                                f"agrees: {combine(est)} vs {ctx.agreed()}")
        return (), est
    turn_est = established(ctx)
    kept = tuple(before)
    if "reject" in act_names(acts) and previous_turn:
        kept = kept[:len(kept) - len(previous_turn)]
    return turn_est, kept + turn_est


def _check(goal: Goal, words: Sequence[str], after: DialogueContext) -> str | None:
    """Why ``words`` (just parsed into ``after``) do not realise ``goal``, or None."""
    turn = after.turns[-1]
    text = " ".join(words)
    if not turn.ok:
        return f"{text!r} does not parse as a turn in context"
    read = [read_act(a) for a in turn.acts]
    names = [n for n, _ in read]
    if not all(_has_act(names, a) for a in goal.acts):
        return f"{text!r} has the acts {_printed(turn.acts)}, not {goal.acts}"
    if goal.attributes is not None:
        named = {k for n, slots in read if n in ("info", "polar", "ask") for k in slots}
        if named != goal.attributes:
            return (f"{text!r} has the acts {_printed(turn.acts)}, which name {sorted(named)}, "
                    f"not {sorted(goal.attributes)}")
    if goal.mode == "agreed" and not equivalent(_agreed(after), goal.type):
        return f"{text!r} does not establish {goal.type}"
    return None


def _printed(acts: Sequence[SpeechAct]) -> list[str]:
    return [str(a) for a in acts]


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
    before = set(base.trees(base.state))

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
