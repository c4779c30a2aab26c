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
from collections.abc import Iterator, Sequence
from typing import Literal

import attrs

from ds_grammar.engine.actions import Env, IfThenElse
from ds_grammar.engine.barrier import Root, grounds
from ds_grammar.engine.chain import Chain
from ds_grammar.engine.compiled import EngineGrammar, LexAction, Order, in_order
from ds_grammar.engine.computational import CompAction, adjust, closure_iter, may_succeed
from ds_grammar.engine.dylan_search import (
    EdgeIds,
    dylan_edge_key,
    edge_from,
    from_clause_root,
    incompleteness,
    java_hashset_order,
    reachable,
)
from ds_grammar.engine.hypothesis import (
    AXIOM_REQUIREMENT,
    NO_CLAUSES,
    Clauses,
    Hypothesis,
    is_req,
    recent_complete,
)
from ds_grammar.engine.interpreter import execute, wants_new_clause
from ds_grammar.engine.java_order import java_lexical_order
from ds_grammar.engine.lazy import Lazy, Memo
from ds_grammar.engine.recent import MISSING, Recent
from ds_grammar.engine.repair import (
    FORCED_REPAIR,
    REPAIRANDA,
    RESTARTERS,
    Edge,
    local_repairs,
    restarts,
)
from ds_grammar.engine.state import LoneDaughter, ParseResult, ParseState, WordResult
from ds_grammar.engine.tokenize import tokenize
from ds_grammar.engine.tree import Tree
from ds_grammar.errors import GrammarError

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

MAX_PARENTS = 5000  # earlier parses tried for one word before it is declared failed
MAX_BACKTRACK = 256  # words a search may go back over (older words keep the parses found)
RUNS_KEPT = 20_000  # action runs a parser memoises, in each of two generations
CLOSURES_KEPT = 2_000  # closures a parser memoises, in each of two generations


class UnknownWord(GrammarError):
    """A word with no lexical action in the grammar."""

    def __init__(self, word: str) -> None:
        super().__init__(f"unknown word {word!r}: not in the lexicon", file="<input>")
        self.word = word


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
        self._closures = Recent(CLOSURES_KEPT)  # (hypothesis, its counters, env) -> its closure
        self._runs = Recent(RUNS_KEPT)  # (action, tree, its counters, env) -> the result
        self._grounding: dict[int, tuple[LexAction, bool]] = {}  # by the entry's identity
        self._roots = Recent(20_000)  # id of a hypothesis -> (it, weakly; its clause root)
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
        return ParseState(self, Lazy(None, (Hypothesis(Tree.axiom(AXIOM_REQUIREMENT), clauses),)))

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
    def step(self, state: ParseState, word: str, speaker: str,
             unknown: Literal["error", "fail"]) -> ParseState:
        """The state after ``word`` from ``state`` (what :meth:`ParseState.advance` asks)."""
        words = state.words + (word,)
        ids = state.edge_ids
        if ids.head != len(state.words):  # another word was tried from this state
            ids = EdgeIds(state.edges_made, len(state.words))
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
                if n and dylan and not reachable(ids, hyp):
                    return
                yield from self._children(hyp, actions, env, ids)

        level: Lazy | None = None if state.exhausted else \
            Lazy(children_of_all(), parent=parents, dedup=not dylan)
        if (level is None or level.get(0) is None) and state.repairing:
            level = self._repairs(parents, actions, env, ids, restart=False)
        if level is None or level.get(0) is None:
            return attrs.evolve(state, words=words, last_ok=False, edge_ids=ids,
                                edges_made=ids.count, exhausted=False)
        return self._moved(level, words, speaker, ids)

    def _moved(self, level: Lazy, words: Chain[str], speaker: str, ids: EdgeIds) -> ParseState:
        """The state after a word parsed into ``level`` (DyLan's repair flags cleared)."""
        far = level.back(MAX_BACKTRACK)
        if far is not None:
            far.freeze()
        return ParseState(self, level, words, speaker, True, ids, ids.count)

    def _repair_word(self, state: ParseState, word: str, speaker: str, words: Chain[str],
                     ids: EdgeIds, unknown: Literal["error", "fail"]) -> ParseState:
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

    def _repairs(self, parents: Lazy, actions: Sequence[LexAction], env: Env, ids: EdgeIds,
                 restart: bool) -> Lazy | None:
        """The hypotheses a word makes as a local repair (or a restart) of the parses in
        ``parents``, in DyLan's order: the repairs from the first parse first (the shortest
        walk back first); None when there are none."""

        ids.search = parents.get(0)

        def repaired() -> Iterator[Hypothesis]:
            for n, hyp in enumerate(parents):
                if n >= MAX_PARENTS or n and not reachable(ids, hyp):
                    return

                def run(cur: Hypothesis, edge: Edge, la: LexAction,
                        hyp: Hypothesis = hyp) -> Hypothesis | None:
                    # DyLan re-runs the edge's actions with no context (DAG.applyActions)
                    if edge.src is None:  # a repair edge: not repaired again
                        return None
                    nh = self._child(cur, edge.src, la, env, edge.via)
                    if nh is None:
                        return None
                    return attrs.evolve(nh, edge=edge_from(hyp, None, la, env.speaker, None))

                found = list(restarts(hyp, actions, env.speaker, run) if restart
                             else local_repairs(hyp, actions, run))
                ids.take(2 * len(found))  # a backtracking edge and a repairing word edge each
                yield from found

        level = Lazy(repaired(), parent=parents, dedup=False)
        return level if level.get(0) is not None else None

    def _addressee(self, speaker: str) -> str | None:
        others = [p for p in self.participants if p != speaker]
        return others[0] if len(others) == 1 else None

    def _closure(self, hyp: Hypothesis, env: Env) -> Memo:
        """The closure of ``hyp`` under the computational actions: lazy and memoised.

        Each item's path is noted (:attr:`Memo.trp`): the tree ``trp`` was applied to, if
        it was on the path, and whether ``trp`` was its first action (then DyLan's edge
        starts with it; otherwise DyLan splits the edge at ``trp`` into a ``CompletionEdge``
        and a word edge, see :func:`dylan_edge_key`)."""
        key = (hyp, hyp.tree.counters, env)  # the counters decide the fresh variables
        hit = self._closures.get(key)
        if hit is not MISSING:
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
                    env, context=recent_complete(context)))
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

        out = Memo(closure_iter(hyp, g.optional, run, adj), trp)
        self._closures.put(key, out)
        return out

    def _execute(self, action: IfThenElse, tree: Tree, env: Env) -> Tree | None:
        """:func:`~ds_grammar.engine.interpreter.execute`, memoised (actions are pure functions);
        a run :func:`~ds_grammar.engine.computational.may_succeed` rules out is not made."""
        if not may_succeed(action, tree):
            return None
        key = (id(action), tree, tree.counters, env)  # the counters decide the fresh variables
        hit = self._runs.get(key)
        if hit is not MISSING:
            return hit  # type: ignore[no-any-return]
        r = execute(action, tree, env)
        self._runs.put(key, r)
        return r

    def _children(self, hyp: Hypothesis, actions: Sequence[LexAction], env: Env,
                  ids: EdgeIds | None = None) -> Iterator[Hypothesis]:
        """Every tree one word's edge leads to from ``hyp``, in the parser's order.

        Edges are made as DyLan's ``applyAllPermutations`` makes them: the word's entries
        without left adjustment on the tree as it is, then for each closure tree in order,
        each left-adjusted entry in order (the creation order, DyLan's edge ids).
        ``"oldest-first"`` yields them in that order, lazily. DyLan's order (``"dylan"``)
        sorts them first, see :func:`dylan_edge_key`.
        """
        seen: set[Hypothesis] = set()
        if self.order == "dylan":
            made = from_clause_root(list(self._edges(hyp, actions, env)))
            # DyLan's ids: a completion edge takes one before its word edge takes another
            first = (ids or EdgeIds()).take(sum(2 if c is not None else 1 for c, _ in made))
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
                attrs.evolve(env, context=recent_complete(h.context))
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
        elif tree.is_complete(is_req):
            ctx = tree
        else:
            ctx = hyp.ctx
        if self._grounds(la) and hyp.roots is not None:
            hyp.roots.ground()  # DyLan grounds the clause the parse extended
        roots = self._root_of(hyp) if via is not None else hyp.roots
        return Hypothesis(tree, context, ctx, edge_from(hyp, src, la, env.speaker, via), roots,
                          made_by=la)

    def _root_of(self, hyp: Hypothesis) -> Root:
        """The clause root ``hyp`` is when an edge from it starts a new clause: one for all
        such edges (DyLan: the one tuple they leave)."""
        hit = self._roots.get(id(hyp))
        if hit is MISSING or hit[0]() is not hyp:
            hit = (weakref.ref(hyp), Root(weakref.ref(hyp), hyp.roots))
            self._roots.put(id(hyp), hit)
        return hit[1]  # type: ignore[no-any-return]

    def _grounds(self, la: LexAction) -> bool:
        """The entry runs ``ground`` whenever it succeeds (memoised)."""
        hit = self._grounding.get(id(la))
        if hit is None or hit[0] is not la:
            hit = self._grounding[id(la)] = (la, grounds((la.action,)))
        return hit[1]

