r"""The incremental DS parser: word by word, every live hypothesis kept, DyLan's order.

>>> from ds_grammar.grammar.loader import load_grammar_texts
>>> g = load_grammar_texts({
...     "lexicon.txt": "john proper john\nsnores v snore",
...     "lexical-actions.txt": "proper(NAME)\nIF ?ty(e)\nTHEN put(ty(e))\ndelete(?ty(e))\n"
...         "ttrput([x==NAME:e|head==x:e])\nELSE abort\n\n"
...         "v(PRED)\nIF ?ty(e>t)\nTHEN put(ty(e>t))\ndelete(?ty(e>t))\n"
...         "ttrput(R^(R ++ [e==PRED:es|head==e:es|p==subj(e, R.head):t]))\nELSE abort",
...     "computational-actions.txt": "intro\nIF ?ty(t)\n¬<\\/0>Ex.x\nTHEN make(\\/1)\ngo(\\/1)\n"
...         "put(?ty(e>t))\ngo(/\\1)\nmake(\\/0)\ngo(\\/0)\nput(?ty(e))\nELSE abort\n\n"
...         "completion\nIF ty(X)\n</\\>Ex.x\nTHEN go(/\\)\nELSE abort\n\n"
...         "anticipation\nIF <\\/1>Ex.?x\nTHEN go(\\/1)\nELSE abort\n\n"
...         "*thinning\nIF ?X\nX\nTHEN delete(?X)\nELSE abort\n\n"
...         "*elimination\nIF ?ty(X)\n¬Ex.fo(x)\n<\\/1>ty(Y>X)\n<\\/0>ty(Y)\n"
...         "¬<\\/1>Ex.?x\n¬<\\/0>Ex.?x\nTHEN beta-reduce\nELSE abort"})
>>> from ds_grammar.grammar.compile import compile_grammar
>>> r = Parser(compile_grammar(g)).parse(["john", "snores"])
>>> r.ok
True
>>> print(r.words[0].semantics)
[x1==john : e|e1 : es|head==e1 : es|p1==subj(e1, x1) : t]
>>> print(r.final)
[x1==john : e|e1==snore : es|head==e1 : es|p1==subj(e1, x1) : t]

A :class:`ParseState` is an immutable value: ``state.advance(word)`` returns a new state
and leaves the old one usable (a generator can try every word of the lexicon from one
state). The hypotheses of a state are kept in DyLan's search order (its DAG explores
them depth first), so the first one is the parse DyLan reports; ``state.semantics()`` is
its maximal semantics (:mod:`ds_grammar.engine.semantics`).

Words DyLan's own parser treats specially: in DyLan's order (``order="dylan"``) repair
markers (``sorry``...), disfluencies (``uh``, ``oh``...) and restarts are read as DyLan reads
them, a word after them possibly replacing earlier words (:mod:`~ds_grammar.engine.repair`),
and a search never backtracks above a grounded clause root
(:mod:`~ds_grammar.engine.barrier`); in the other order ``sorry``, ``oops``, ``wait``,
``erm``, ``uh``, ``um``, ``er``, ``oh`` and ``uhu`` leave the state as it is. A word the
lexicon does not know raises
:class:`UnknownWord` (a :class:`~ds_grammar.errors.GrammarError`), unless the parse was
asked to skip it (``unknown="fail"``, as DyLan does: the word fails and parsing goes on).
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable, Iterator, Sequence
from functools import cached_property
from typing import Any, Literal

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Env, IfThenElse
from ds_grammar.engine.chain import Chain
from ds_grammar.engine.barrier import Root, barrier, grounds, within
from ds_grammar.engine.compiled import EngineGrammar, LexAction, Order, in_order
from ds_grammar.engine.interpreter import execute, wants_new_clause
from ds_grammar.engine.java_order import java_lexical_order
from ds_grammar.engine.repair import (
    FORCED_REPAIR,
    MAX_WALK,
    REPAIRANDA,
    RESTARTERS,
    Edge,
    local_repairs,
    restarts,
)
from ds_grammar.engine.computational import (
    CompAction,
    adjust,
    closure_iter,
    may_succeed,
)
from ds_grammar.engine.display.jupyter import state_html
from ds_grammar.engine.display.svg import tree_svg
from ds_grammar.errors import GrammarError
from ds_grammar.engine.semantics import lone_daughter, maximal_semantics
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.engine.tree import Tree
from ttr.types import Type

__all__ = [
    "PASS_THROUGH_WORDS",
    "LoneDaughter",
    "ParseResult",
    "ParseState",
    "Parser",
    "UnknownWord",
    "WordResult",
    "dylan_edge_key",
    "incompleteness",
]

REPAIR_MARKERS = frozenset({"sorry", "oops", "wait", "erm"})
DISFLUENCIES = frozenset({"uh", "um", "er", "oh"})
ACKNOWLEDGEMENTS = frozenset({"uhu"})
PASS_THROUGH_WORDS = REPAIR_MARKERS | DISFLUENCIES | ACKNOWLEDGEMENTS

AXIOM_REQUIREMENT = L.Req(L.Ty("t"))
MAX_PARENTS = 5000  # earlier parses tried for one word before it is declared failed
MAX_BACKTRACK = 256  # words a search may go back over (older words keep the parses found)

Clauses = Chain[Tree]
"""The earlier clauses of a parse, oldest first (a :class:`~ds_grammar.engine.chain.Chain`;
one started with a window keeps only the most recent, see :meth:`Parser.start`)."""

NO_CLAUSES: Clauses = Chain()


def _as_clauses(trees: Iterable[Tree]) -> Clauses:
    return trees if isinstance(trees, Chain) else NO_CLAUSES + tuple(trees)


def _as_words(words: Iterable[str]) -> Chain[str]:
    return words if isinstance(words, Chain) else Chain(words)


class UnknownWord(GrammarError):
    """A word with no lexical action in the grammar."""

    def __init__(self, word: str) -> None:
        super().__init__(f"unknown word {word!r}: not in the lexicon", file="<input>")
        self.word = word


class LoneDaughter(GrammarError):
    """The tree a lexical action left has a fixed daughter without its sister (a grammar
    fault ``dsttr lint`` reports), so it has no semantics: raised when its semantics is
    asked for. DyLan's parser stops with an exception there (its ``getMaximalSemantics``
    finds "only one fixed daughter"); this names the entry (its lexicon line and template)."""

    def __init__(self, la: LexAction | None, address: str) -> None:
        sister = address[:-1] + ("1" if address[-1] == "0" else "0")
        by = "the axiom" if la is None else f"the lexical action {la.name!r} of {la.word!r}"
        super().__init__(
            f"after {by}, node {address} has no sister {sister}, so the tree has no semantics",
            file=(la.where or f"lexical action {la.name!r}") if la is not None else "<tree>",
            hint="make the sister too, or test that it exists first (<\\/1>Ex.x)")
        self.word = None if la is None else la.word
        self.template = None if la is None else la.name
        self.address = address


# ------------------------------------------------------------------ hypotheses & states


@attrs.frozen(cache_hash=True)
class Hypothesis:
    """One live parse: the current tree and the earlier clauses (its context).

    ``ctx`` (DyLan's order only) is the tree ``</\\C>`` reads while this parse is extended:
    DyLan's ``ModalLabel.check`` walks back from the current tuple of its parse graph to
    the first tuple that is the first of a clause (then it reads the tree the clause's
    ``trp`` was applied to) or whose tree is complete (then it reads that tree), see
    :meth:`Parser._child`. It rides along (not part of equality)."""

    tree: Tree
    context: Clauses = attrs.field(default=NO_CLAUSES, converter=_as_clauses)
    ctx: Tree | None = attrs.field(default=None, eq=False)
    edge: Edge | None = attrs.field(default=None, eq=False, repr=False)
    """DyLan's order: the word edge this parse was reached by (:mod:`~ds_grammar.engine.repair`
    walks back over them); None at the start."""
    roots: Root | None = attrs.field(default=None, eq=False, repr=False)
    """DyLan's order: the clause roots on this parse's path, newest first
    (:mod:`~ds_grammar.engine.barrier`)."""
    made_by: LexAction | None = attrs.field(default=None, eq=False, repr=False)
    """The lexical entry whose action made the tree (for error messages); None at the start."""


@attrs.frozen
class WordResult:
    word: str
    ok: bool
    semantics: Type | None
    complete: bool

    def to_json(self) -> dict[str, Any]:
        return {"word": self.word, "ok": self.ok,
                "semantics": None if self.semantics is None else str(self.semantics),
                "complete": self.complete}


class _Lazy:
    """A memoised lazy sequence of hypotheses (shared by the states that reach it).

    Level ``i`` is every parse of the words so far in DyLan's depth-first order: the
    children of the first parent of level ``i-1``, then those of the second, and so on.
    Only as much is computed as is asked for, so a parse follows DyLan's first path and
    backtracks (into earlier words too) only when that path dies.
    """

    __slots__ = ("_dedup", "_items", "_seen", "_source", "depth", "parent")

    def __init__(self, source: Iterable[Hypothesis] | None, items: Sequence[Hypothesis] = (),
                 dedup: bool = True, parent: _Lazy | None = None) -> None:
        self._items: list[Hypothesis] = list(items)
        self._source = iter(source) if source is not None else None
        self._seen: set[Hypothesis] = set(self._items)
        self._dedup = dedup
        self.parent = parent
        self.depth = 0 if parent is None else parent.depth + 1

    def freeze(self) -> None:
        """Compute no more hypotheses here (a search cannot go back this far any more):
        the level keeps those it has and lets go of the levels before it."""
        self._source = None
        self.parent = None

    def back(self, n: int) -> _Lazy | None:
        """The level ``n`` words back (None: not kept)."""
        level: _Lazy | None = self
        for _ in range(n):
            if level is None:
                return None
            level = level.parent
        return level

    def get(self, i: int) -> Hypothesis | None:
        while len(self._items) <= i and self._source is not None:
            try:
                h = next(self._source)
            except StopIteration:
                self._source = None
                self.parent = None
                break
            if not self._dedup or h not in self._seen:
                self._seen.add(h)
                self._items.append(h)
        return self._items[i] if i < len(self._items) else None

    def __iter__(self) -> Iterator[Hypothesis]:
        i = 0
        while True:
            h = self.get(i)
            if h is None:
                return
            yield h
            i += 1


class _EdgeIds:
    """DyLan's edge id pool (``DAG.idPoolEdges``) for one line of parse states: the count of
    word edges made so far. Ids break ties in DyLan's edge order (:func:`java_hashset_order`).
    ``head`` is the number of words of the last state made with it: advancing an earlier
    state (trying another word from it) starts a new pool there."""

    __slots__ = ("count", "head", "search")

    def __init__(self, count: int = 0, head: int = 0) -> None:
        self.count = count
        self.head = head
        self.search: Hypothesis | None = None
        """The parse the latest word's search started from: its grounded clause root is
        the barrier every level's search of this line stops at (DyLan's order)."""

    def take(self, n: int) -> int:
        """The first of ``n`` new ids (they are ``first .. first + n - 1``)."""
        first = self.count + 1
        self.count += n
        return first


@attrs.frozen(eq=False)
class ParseState:
    """An immutable parse state: the live hypotheses after the words so far (lazily)."""

    parser: Parser
    level: _Lazy
    words: Chain[str] = attrs.field(default=Chain(), converter=_as_words)
    prev_speaker: str | None = None
    last_ok: bool = True
    edge_ids: _EdgeIds = attrs.field(factory=_EdgeIds, repr=False)
    edges_made: int = 0
    """DyLan's edge count when this state was made (where a new pool starts from it)."""
    repairing: bool = False
    """DyLan's order: repair processing is on (:mod:`~ds_grammar.engine.repair`)."""
    pending: Literal["repair", "restart"] | None = None
    """DyLan's order: the next word is parsed only as a repair or a restart."""
    exhausted: bool = False
    """DyLan's order: a forced repair failed, so the next word's plain parse fails."""

    @property
    def first(self) -> Hypothesis:
        h = self.level.get(0)
        assert h is not None
        return h

    @property
    def tree(self) -> Tree:
        """The first (DyLan's reported) hypothesis's tree."""
        return self.first.tree

    @property
    def hypotheses(self) -> tuple[Hypothesis, ...]:
        """Every live hypothesis (forces the whole search: use for inspection only)."""
        return tuple(self.level)

    @property
    def complete(self) -> bool:
        return self.tree.is_complete(lambda x: isinstance(x, L.Req))

    @cached_property
    def _semantics(self) -> Type:
        lone = lone_daughter(self.tree)
        if lone is not None:
            raise LoneDaughter(self.first.made_by, lone)
        return maximal_semantics(self.tree)

    def semantics(self) -> Type:
        """The maximal semantics of the first hypothesis (beta-reduced, heads resolved)."""
        return self._semantics

    def advance(self, word: str, speaker: str = "usr", unknown: Literal["error", "fail"] = "error") -> ParseState:
        """The state after ``word``; when the word cannot be parsed, the same hypotheses
        with ``last_ok`` False (DyLan skips a failed word)."""
        return self.parser._advance(self, word, speaker, unknown)

    def can_advance(self, word: str, speaker: str = "usr") -> bool:
        return self.advance(word, speaker, unknown="fail").last_ok

    def _repr_svg_(self) -> str:
        """Jupyter: the tree of the first hypothesis (:mod:`ds_grammar.engine.display`)."""
        return tree_svg(self.tree)

    def _repr_html_(self) -> str:
        """Jupyter: the words, the semantics and the tree (:func:`~ds_grammar.engine.display.jupyter.state_html`)."""
        return state_html(self)


@attrs.frozen
class ParseResult:
    tokens: tuple[str, ...]
    words: tuple[WordResult, ...]
    state: ParseState

    @property
    def ok(self) -> bool:
        return all(w.ok for w in self.words)

    @property
    def final(self) -> Type | None:
        return self.state.semantics() if self.ok else None

    @property
    def complete(self) -> bool:
        return self.state.complete

    def to_json(self, text: str | None = None) -> dict[str, Any]:
        fin = self.final
        return {
            "text": " ".join(self.tokens) if text is None else text,
            "tokens": list(self.tokens),
            "words": [w.to_json() for w in self.words],
            "ok": self.ok,
            "final": None if fin is None else str(fin),
            "complete": self.complete,
        }


class Parser:
    """``Parser(grammar, participants=("usr", "sys"), order="oldest-first")``.

    ``grammar`` is a compiled :class:`~ds_grammar.engine.compiled.EngineGrammar`; to parse
    with a grammar folder use :class:`ds_grammar.Parser`
    (:class:`ds_grammar.grammar.folder.Parser`), which reads and compiles it first.

    ``order`` is the search order among the parses of a word (it decides which parse is
    reported first, never whether a word parses):

    - ``"dylan"``: DyLan's. Computational actions in DyLan's Java ``HashMap`` order, a
      word's lexical entries in the order of DyLan's ``HashSet`` of them
      (:func:`~ds_grammar.engine.java_order.java_lexical_order`); the word edges out of
      one tuple sorted as DyLan's DAG traverses them (:func:`dylan_edge_key`): the edge
      to the least incomplete tree first, ties in creation order, an edge whose closure
      started a new clause (``trp``) after its equals; every edge kept, equal trees too,
      as DyLan's graph keeps them; DyLan's repair processing
      (:mod:`ds_grammar.engine.repair`) and grounding barrier
      (:mod:`ds_grammar.engine.barrier`). ``bench/parity.py`` measures its agreement with
      DyLan's golden files.
    - ``"oldest-first"`` (default, what ``lexicon/english`` is written against): a
      16-bucket ``HashMap`` order, the oldest edge first, lazily (fastest).
    """

    def __init__(self, grammar: EngineGrammar, participants: Sequence[str] = ("usr", "sys"),
                 order: Order = "oldest-first") -> None:
        if order not in ("dylan", "oldest-first"):
            raise ValueError(f"unknown search order {order!r}")
        if not isinstance(grammar, EngineGrammar):
            raise TypeError(f"the engine's Parser runs a compiled EngineGrammar, not {grammar!r} "
                            "(ds_grammar.Parser reads a grammar folder)")
        self.participants = tuple(participants)
        self.order: Order = order
        self._closures = _Recent(2_000)  # (hypothesis, its counters, env) -> its closure
        self._runs = _Recent(20_000)  # (action, tree, its counters, env) -> the result
        self._grounding: dict[int, tuple[LexAction, bool]] = {}  # by the entry's identity
        self._roots = _Recent(20_000)  # id of a hypothesis -> (it, weakly; its clause root)
        self.grammar = in_order(grammar, order)
        if order == "dylan":
            self.grammar = java_lexical_order(self.grammar)

    def knows(self, word: str) -> bool:
        """Is ``word`` in the lexicon (or one the parser handles itself, like ``uh``)?"""
        if self.order == "dylan":
            return word in self.grammar.lexicon or word in REPAIRANDA or word in FORCED_REPAIR \
                or word in RESTARTERS
        return word in self.grammar.lexicon or word in PASS_THROUGH_WORDS

    def start(self, context_window: int | None = None) -> ParseState:
        """The state before the first word. With ``context_window`` the parse keeps only
        the most recent earlier clauses (at least that many; ``</\\C>`` reads the most
        recent ones): a dialogue of any length then holds a bounded context."""
        clauses: Clauses = NO_CLAUSES if context_window is None else Chain(window=context_window)
        return ParseState(self, _Lazy(None, (Hypothesis(Tree.axiom(AXIOM_REQUIREMENT), clauses),)))

    def parse(self, tokens: Sequence[str] | str, speaker: str = "usr",
              unknown: Literal["error", "fail"] = "error") -> ParseResult:
        toks = tuple(tokenize(tokens)) if isinstance(tokens, str) else tuple(tokens)
        state = self.start()
        words = []
        for w in toks:
            state = state.advance(w, speaker, unknown)
            words.append(WordResult(w, state.last_ok, state.semantics(), state.complete))
        return ParseResult(toks, tuple(words), state)

    # ------------------------------------------------------------ the step
    def _advance(self, state: ParseState, word: str, speaker: str,
                 unknown: Literal["error", "fail"]) -> ParseState:
        words = state.words + (word,)
        ids = state.edge_ids
        if ids.head != len(state.words):  # another word was tried from this state
            ids = _EdgeIds(state.edges_made, len(state.words))
        ids.head = len(words)
        dylan = self.order == "dylan"
        if dylan and (word in REPAIRANDA or word in FORCED_REPAIR or state.pending is not None
                      or (word in RESTARTERS and state.repairing)):
            return self._repair_word(state, word, speaker, words, ids, unknown)
        if not dylan and word in PASS_THROUGH_WORDS:
            return attrs.evolve(state, words=words, last_ok=True, prev_speaker=speaker,
                                edge_ids=ids, edges_made=ids.count)
        actions = self.grammar.lexicon.get(word)
        if not actions:
            if unknown == "error":
                raise UnknownWord(word)
            return attrs.evolve(state, words=words, last_ok=False, edge_ids=ids,
                                edges_made=ids.count)
        env = Env(speaker=speaker, prev_speaker=state.prev_speaker,
                  addressee=self._addressee(speaker))
        parents = state.level
        ids.search = state.first

        def children_of_all() -> Iterator[Hypothesis]:
            for n, hyp in enumerate(parents):
                if n >= MAX_PARENTS:  # bounded search: a word that needs more fails
                    return
                if n and dylan and not _reachable(ids, hyp):
                    return
                yield from self._children(hyp, actions, env, ids)

        level: _Lazy | None = None if state.exhausted else \
            _Lazy(children_of_all(), parent=parents, dedup=not dylan)
        if (level is None or level.get(0) is None) and state.repairing:
            level = self._repairs(parents, actions, env, ids, restart=False)
        if level is None or level.get(0) is None:
            return attrs.evolve(state, words=words, last_ok=False, edge_ids=ids,
                                edges_made=ids.count, exhausted=False)
        return self._moved(level, words, speaker, ids)

    def _moved(self, level: _Lazy, words: Chain[str], speaker: str, ids: _EdgeIds) -> ParseState:
        """The state after a word parsed into ``level`` (DyLan's repair flags cleared)."""
        far = level.back(MAX_BACKTRACK)
        if far is not None:
            far.freeze()
        return ParseState(self, level, words, speaker, True, ids, ids.count)

    def _repair_word(self, state: ParseState, word: str, speaker: str, words: Chain[str],
                     ids: _EdgeIds, unknown: Literal["error", "fail"]) -> ParseState:
        """DyLan's order: a disfluency, a repair marker, a restarter, or the word after a
        marker (parsed only as a repair or restart), as DyLan's ``parseWord`` reads them
        (:mod:`~ds_grammar.engine.repair`)."""
        if state.pending is None:
            same = attrs.evolve(state, words=words, last_ok=True, prev_speaker=speaker,
                                edge_ids=ids, edges_made=ids.count)
            if word in REPAIRANDA:
                return attrs.evolve(same, repairing=True)
            if word in FORCED_REPAIR:
                return attrs.evolve(same, repairing=True, pending="repair")
            return attrs.evolve(same, pending="restart")  # a restarter, repair processing on
        actions = self.grammar.lexicon.get(word)
        if not actions and unknown == "error":
            raise UnknownWord(word)
        env = Env(speaker=speaker, prev_speaker=state.prev_speaker,
                  addressee=self._addressee(speaker))
        level = self._repairs(state.level, actions, env, ids,
                              restart=state.pending == "restart") if actions else None
        if level is None:  # DyLan leaves its parse graph exhausted
            return attrs.evolve(state, words=words, last_ok=False, edge_ids=ids,
                                edges_made=ids.count, pending=None, exhausted=True)
        return self._moved(level, words, speaker, ids)

    def _repairs(self, parents: _Lazy, actions: Sequence[LexAction], env: Env, ids: _EdgeIds,
                 restart: bool) -> _Lazy | None:
        """The hypotheses a word makes as a local repair (or a restart) of the parses in
        ``parents``, in DyLan's order: the repairs from the first parse first (the shortest
        walk back first); None when there are none."""

        ids.search = parents.get(0)

        def repaired() -> Iterator[Hypothesis]:
            for n, hyp in enumerate(parents):
                if n >= MAX_PARENTS or n and not _reachable(ids, hyp):
                    return

                def run(cur: Hypothesis, edge: Edge, la: LexAction,
                        hyp: Hypothesis = hyp) -> Hypothesis | None:
                    # DyLan re-runs the edge's actions with no context (DAG.applyActions)
                    if edge.src is None:  # a repair edge: not repaired again
                        return None
                    nh = self._child(cur, edge.src, la, env, edge.via)
                    if nh is None:
                        return None
                    return attrs.evolve(nh, edge=_edge_from(hyp, None, la, env.speaker, None))

                found = list(restarts(hyp, actions, env.speaker, run) if restart
                             else local_repairs(hyp, actions, run))
                ids.take(2 * len(found))  # a backtracking edge and a repairing word edge each
                yield from found

        level = _Lazy(repaired(), parent=parents, dedup=False)
        return level if level.get(0) is not None else None

    def _addressee(self, speaker: str) -> str | None:
        others = [p for p in self.participants if p != speaker]
        return others[0] if len(others) == 1 else None

    def _closure(self, hyp: Hypothesis, env: Env) -> _Memo:
        """The closure of ``hyp`` under the computational actions: lazy and memoised.

        Each item's path is noted (:attr:`_Memo.trp`): the tree ``trp`` was applied to, if
        it was on the path, and whether ``trp`` was its first action (then DyLan's edge
        starts with it; otherwise DyLan splits the edge at ``trp`` into a ``CompletionEdge``
        and a word edge, see :func:`dylan_edge_key`)."""
        key = (hyp, hyp.tree.counters, env)  # the counters decide the fresh variables
        hit = self._closures.get(key)
        if hit is not _MISSING:
            return hit  # type: ignore[no-any-return]
        g = self.grammar
        envs: dict[int, tuple[Clauses, Env]] = {}  # by the identity of the context
        dylan = self.order == "dylan"

        def env_of(context: Clauses) -> Env:
            if dylan or not context:  # DyLan: every run reads the tuple's context tree
                return env
            hit = envs.get(id(context))
            if hit is None or hit[0] is not context:
                hit = envs[id(context)] = (context, attrs.evolve(
                    env, context=_recent_complete(context)))
            return hit[1]

        trp: dict[int, tuple[Tree, bool]] = {}  # by id of the item (kept alive by the memo)

        def run(ca: CompAction, h: Hypothesis) -> Hypothesis | None:
            r = self._execute(ca.action, h.tree, env_of(h.context))
            if r is None:
                return None
            if wants_new_clause(r):
                fresh = Tree.axiom(AXIOM_REQUIREMENT).with_counters(
                    tuple((k, v) for k, v in r.counters if k != "__addaxiom__"))
                clean = r.with_counters(fresh.counters)
                nh = Hypothesis(fresh, h.context + (clean,), h.ctx)
                trp[id(nh)] = trp.get(id(h), (clean, h is hyp))
                return nh
            nh = Hypothesis(r, h.context, h.ctx)
            if id(h) in trp:
                trp[id(nh)] = trp[id(h)]
            return nh

        def adj(h: Hypothesis) -> Hypothesis:
            t = adjust(h.tree, g.nonoptional, env_of(h.context))
            if t is h.tree:
                return h
            nh = Hypothesis(t, h.context, h.ctx)
            if id(h) in trp:  # h is dropped for nh: its id may be reused
                trp[id(nh)] = trp.pop(id(h))
            return nh

        out = _Memo(closure_iter(hyp, g.optional, run, adj), trp)
        self._closures.put(key, out)
        return out

    def _execute(self, action: IfThenElse, tree: Tree, env: Env) -> Tree | None:
        """:func:`~ds_grammar.engine.interpreter.execute`, memoised (actions are pure functions);
        a run :func:`~ds_grammar.engine.computational.may_succeed` rules out is not made."""
        if not may_succeed(action, tree):
            return None
        key = (id(action), tree, tree.counters, env)  # the counters decide the fresh variables
        hit = self._runs.get(key)
        if hit is not _MISSING:
            return hit  # type: ignore[no-any-return]
        r = execute(action, tree, env)
        self._runs.put(key, r)
        return r

    def _children(self, hyp: Hypothesis, actions: Sequence[LexAction], env: Env,
                  ids: _EdgeIds | None = None) -> Iterator[Hypothesis]:
        """Every tree one word's edge leads to from ``hyp``, in the parser's order.

        Edges are made as DyLan's ``applyAllPermutations`` makes them: the word's entries
        without left adjustment on the tree as it is, then for each closure tree in order,
        each left-adjusted entry in order (the creation order, DyLan's edge ids).
        ``"oldest-first"`` yields them in that order, lazily. DyLan's order (``"dylan"``)
        sorts them first, see :func:`dylan_edge_key`.
        """
        seen: set[Hypothesis] = set()
        if self.order == "dylan":
            made = _from_clause_root(list(self._edges(hyp, actions, env)))
            # DyLan's ids: a completion edge takes one before its word edge takes another
            first = (ids or _EdgeIds()).take(sum(2 if c is not None else 1 for c, _ in made))
            own: list[int] = []
            for c, _ in made:
                own.append(first)
                first += 2 if c is not None else 1
            by_id = {e: i for i, e in enumerate(own)}
            hashed = [by_id[e] for e in java_hashset_order(own)]
            order = sorted(hashed, key=lambda i: dylan_edge_key(made[i][1].tree, made[i][0], 0))
            # every edge, equal trees too: DyLan's graph keeps each as its own tuple
            yield from (made[i][1] for i in order)
            return
        for _, nh in self._edges(hyp, actions, env):
            if nh not in seen:
                seen.add(nh)
                yield nh

    def _edges(self, hyp: Hypothesis, actions: Sequence[LexAction],
               env: Env) -> Iterator[tuple[Tree | None, Hypothesis]]:
        """The word edges out of ``hyp`` in creation order: (the tree before ``trp`` when
        the edge is one DyLan splits into a ``CompletionEdge`` and a word edge, else None;
        the hypothesis the edge leads to)."""
        dylan = self.order == "dylan"
        if dylan:
            env = attrs.evolve(env, context=(hyp.ctx,), context_as_is=True) \
                if hyp.ctx is not None else env
            for la in actions:
                if not la.left_adjust:
                    nh = self._child(hyp, hyp, la, env, None)
                    if nh is not None:
                        yield None, nh
        closure = self._closure(hyp, env)
        for k, h in enumerate(closure):
            henv = env if dylan or not h.context else \
                attrs.evolve(env, context=_recent_complete(h.context))
            via = closure.trp.get(id(h))
            for la in actions:
                if la.left_adjust:
                    nh = self._child(hyp, h, la, henv, via)
                elif dylan or k:
                    continue
                else:
                    nh = self._child(hyp, hyp, la, env, None)
                if nh is not None:
                    yield (via[0] if via is not None and not via[1] else None), nh

    def _child(self, hyp: Hypothesis, src: Hypothesis, la: LexAction, env: Env,
               via: tuple[Tree, bool] | None) -> Hypothesis | None:
        """The hypothesis ``la`` makes from the closure item ``src`` of ``hyp`` (None when
        it aborts). In DyLan's order it carries the tree ``</\\C>`` will read
        (:class:`Hypothesis`): the tree before ``trp`` when the edge started a clause
        (``via``), else the new tree when complete, else ``hyp``'s."""
        r = self._execute(la.action, src.tree, env)
        if r is None:
            return None
        if wants_new_clause(r):  # a word's addaxiom ("and", "no"): a new clause
            fresh = Tree.axiom(AXIOM_REQUIREMENT).with_counters(
                tuple((k, v) for k, v in r.counters if k != "__addaxiom__"))
            tree, context = fresh, src.context + (r.with_counters(fresh.counters),)
        else:
            tree, context = r, src.context
        if self.order != "dylan":
            return Hypothesis(tree, context, made_by=la)
        if via is not None:
            ctx: Tree | None = via[0]
        elif tree.is_complete(_is_req):
            ctx = tree
        else:
            ctx = hyp.ctx
        if self._grounds(la) and hyp.roots is not None:
            hyp.roots.ground()  # DyLan grounds the clause the parse extended
        roots = self._root_of(hyp) if via is not None else hyp.roots
        return Hypothesis(tree, context, ctx, _edge_from(hyp, src, la, env.speaker, via), roots,
                          made_by=la)

    def _root_of(self, hyp: Hypothesis) -> Root:
        """The clause root ``hyp`` is when an edge from it starts a new clause: one for all
        such edges (DyLan: the one tuple they leave)."""
        hit = self._roots.get(id(hyp))
        if hit is _MISSING or hit[0]() is not hyp:
            hit = (weakref.ref(hyp), Root(weakref.ref(hyp), hyp.roots))
            self._roots.put(id(hyp), hit)
        return hit[1]  # type: ignore[no-any-return]

    def _grounds(self, la: LexAction) -> bool:
        """The entry runs ``ground`` whenever it succeeds (memoised)."""
        hit = self._grounding.get(id(la))
        if hit is None or hit[0] is not la:
            hit = self._grounding[id(la)] = (la, grounds((la.action,)))
        return hit[1]


def _is_req(label: object) -> bool:
    return isinstance(label, L.Req)


def _reachable(ids: _EdgeIds, hyp: Hypothesis) -> bool:
    """DyLan's search, started from ``ids.search``, can reach ``hyp`` without backtracking
    above its grounded clause root."""
    start = ids.search
    if start is None:
        return True
    bar = barrier(start.roots)
    if bar is None or within(bar, hyp, hyp.roots):
        return True
    # an edge out of the root that goes on with the root's clause
    root = bar.source()
    e = hyp.edge
    while e is not None and root is not None:
        if e.source is root or e.source == root:
            return True
        if e.from_clause_root:
            return False
        e = e.source.edge
    return False


def _edge_from(hyp: Hypothesis, src: Hypothesis | None, la: LexAction, speaker: str | None,
               via: tuple[Tree, bool] | None) -> Edge:
    """The edge from ``hyp`` by which ``la`` (run on ``src``) made a hypothesis: its source
    keeps its own edge only while a repair walk can go on past it."""
    back = hyp.edge
    if back is None or via is not None or back.length >= MAX_WALK:
        return Edge(_detached(hyp), src, la.name, la.word, speaker, via)
    return Edge(hyp, src, la.name, la.word, speaker, via, length=back.length + 1)


def _detached(hyp: Hypothesis) -> Hypothesis:
    return hyp if hyp.edge is None else attrs.evolve(hyp, edge=None)


_Made = list[tuple[Tree | None, Hypothesis]]


def _from_clause_root(made: _Made) -> _Made:
    """The edges made from one hypothesis, each noting whether one of them starts a new
    clause with ``trp`` (DyLan's ``isClauseRoot`` of their source, where a walk stops)."""
    if not any(nh.edge is not None and nh.edge.via is not None and nh.edge.via[1]
               for _, nh in made):
        return made
    source = _detached(made[0][1].edge.source) if made[0][1].edge is not None else None
    return [(c, attrs.evolve(nh, edge=attrs.evolve(nh.edge, source_clause_root=True,
                                                   source=source, length=1))
             if nh.edge is not None else nh) for c, nh in made]


def _recent_complete(context: Clauses) -> tuple[Tree, ...]:
    """The tree ``</\\C>`` reads in the ``oldest-first`` order: the most recent earlier
    clause whose tree is complete (none: ``()``)."""
    for t in reversed(context):
        if t.is_complete(_is_req):
            return (t,)
    return ()


def java_hashset_order(ids: Sequence[int]) -> list[int]:
    """The iteration order of a ``java.util.HashSet<Long>`` after adding ``ids`` in order
    (DyLan's parse graph keeps a tuple's out-edges in one, keyed by edge id): by bucket
    (``hash ^ hash >>> 16`` modulo the table size, 16 doubling past a 0.75 load), then in
    insertion order.

    >>> java_hashset_order([14, 15, 16, 17])
    [16, 17, 14, 15]
    >>> java_hashset_order(list(range(1, 14)))[:3]  # 13 entries: 32 buckets
    [1, 2, 3]
    """
    cap = 16
    while len(ids) > cap * 0.75:
        cap *= 2
    buckets: dict[int, list[int]] = {}
    for i in ids:
        h = (i ^ (i >> 32)) & 0xFFFFFFFF
        buckets.setdefault((h ^ (h >> 16)) & (cap - 1), []).append(i)
    return [i for b in sorted(buckets) for i in buckets[b]]


def incompleteness(tree: Tree) -> float:
    """DyLan's ``Tree.getIncompletenessMeasure``: the share of the tree's nodes that still
    carry a requirement (``Node.isComplete`` is "no :class:`~ds_grammar.engine.labels.Req`").

    >>> incompleteness(Tree.axiom(AXIOM_REQUIREMENT))
    1.0
    """
    nodes = tree.by_address.values()
    open_ = sum(1 for n in nodes if any(isinstance(x, L.Req) for x in n.labels))
    return open_ / len(nodes)


def dylan_edge_key(tree: Tree, completion: Tree | None, made: int) -> tuple[bool, float, int]:
    """The order in which DyLan's DAG explores the word edges out of one tuple
    (``WordLevelContextDAG.getOutEdgesForTraversal``: a ``TreeSet`` sorted by
    ``EdgeComparatorByEndPointCompleteness``).

    An edge whose computational actions apply ``trp`` after some other action is made by
    DyLan as a ``CompletionEdge`` (the actions before ``trp``) to the tree ``trp`` was
    applied to (``completion``), from which the word edge leaves; completion edges come
    after every other edge, in the order of their own trees. Otherwise the edge whose
    resulting ``tree`` is least incomplete (:func:`incompleteness`) first. Among equals
    the edge made first (lowest id).

    Law ``less_incomplete_edges_first``: of two edges of the same kind, the one to a less
    incomplete tree comes first, whatever their creation order.

    >>> axiom, done = Tree.axiom(AXIOM_REQUIREMENT), Tree.axiom()
    >>> dylan_edge_key(done, None, 7) < dylan_edge_key(axiom, None, 0)
    True
    >>> dylan_edge_key(axiom, None, 9) < dylan_edge_key(done, done, 0)
    True
    """
    if completion is not None:
        return True, incompleteness(completion), made
    return False, incompleteness(tree), made


_MISSING = object()


class _Recent:
    """A memo of the entries used most recently, in two generations of ``size``: when the
    new one is full it becomes the old one (the old one is forgotten); a hit in the old
    one moves to the new. Memory stays bounded and a long parse keeps what it reuses."""

    __slots__ = ("new", "old", "size")

    def __init__(self, size: int) -> None:
        self.size = size
        self.new: dict[Any, Any] = {}
        self.old: dict[Any, Any] = {}

    def get(self, key: Any) -> Any:
        """The value memoised under ``key``, or ``_MISSING``."""
        hit = self.new.get(key, _MISSING)
        if hit is _MISSING:
            hit = self.old.get(key, _MISSING)
            if hit is not _MISSING:
                self.put(key, hit)
        return hit

    def put(self, key: Any, value: Any) -> None:
        if len(self.new) >= self.size:
            self.old, self.new = self.new, {}
        self.new[key] = value

    def clear(self) -> None:
        self.new.clear()
        self.old.clear()

    def __len__(self) -> int:
        return len(self.new) + len(self.old)


class _Memo:
    """A memoised lazy sequence (no de-duplication)."""

    __slots__ = ("_items", "_source", "trp")

    def __init__(self, source: Iterable[Hypothesis],
                 trp: dict[int, tuple[Tree, bool]] | None = None) -> None:
        self._items: list[Hypothesis] = []
        self._source: Iterator[Hypothesis] | None = iter(source)
        self.trp = {} if trp is None else trp

    def __iter__(self) -> Iterator[Hypothesis]:
        i = 0
        while True:
            if i < len(self._items):
                yield self._items[i]
                i += 1
                continue
            if self._source is None:
                return
            try:
                self._items.append(next(self._source))
            except StopIteration:
                self._source = None
                return

