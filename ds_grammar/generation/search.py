"""One search for the words of a goal: A* (cheapest first: words plus the wording's
surprisal cost, :mod:`ds_grammar.generation.wording`), then, in a dialogue context when
its share of the budget runs out, greedy best-first (see
:mod:`ds_grammar.generation.generator`).

:class:`Search` holds what one goal needs (its shapes, the candidate words, the judge);
each phase is a :class:`Phase`: a queue of lazy (state, word) edges, parsed when they come
first, whose named steps are :meth:`Phase.push` (queue a node's edges),
:meth:`Phase.advance` (parse an edge, once per call), :meth:`Phase.visit` (what the parse
reached: already seen, a solution, or a new node) and :meth:`Phase.finished` (no queued
edge can undercut the cheapest solution).
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import attrs

from ds_grammar.engine.parser import ParseState
from ds_grammar.generation.results import Generation, NoSentence, equivalent
from ds_grammar.generation.shapes import (
    Shape,
    fingerprint,
    is_content,
    lower_bound,
    name_counts,
    same_content,
    shape_distance,
)
from ttr.types import Type

if TYPE_CHECKING:
    from ds_grammar.generation.generator import Generator, Judge

__all__ = ["EXACT_MIN", "LONG_FACTOR", "LONG_GOAL", "MAX_STALL", "MAX_STATES", "TIE_STEPS",
           "Phase", "Search", "SearchNode"]

FAR = 1000
#: parser steps the A* may spend after its first solution looking for a cheaper one
TIE_STEPS = 600
#: parser steps of the A* phase in a context: a quarter of the budget, at least this
EXACT_MIN = 2000
#: the default budget of parser steps
MAX_STATES = 8000
#: a goal whose lower bound is at least this many words gets LONG_FACTOR times the default
#: budget (outside a context): "do you know the colour of this object?"
LONG_GOAL = 4
LONG_FACTOR = 4
#: words in a row that bring no goal content before a search path is given up
MAX_STALL = 2
_EPSILON = 1e-9


@attrs.define
class SearchNode:
    """A state the search reached: by which words, at what cost, and how far it is."""

    state: ParseState
    said: tuple[str, ...]
    cost: float  # of the words said: one each, plus the wording's surprisal cost
    h: int
    missing: frozenset[Shape]  # of the closest clean reading
    lag: int
    distance: int  # of its semantics to the goal's, when judged (else FAR + missing)
    news: frozenset[Shape] = frozenset()  # goal shapes neither agreed nor on its new trees


class Search:
    """One search for the words of ``goal`` (see the module docstring)."""

    def __init__(self, gen: Generator, goal: Type, gshapes: frozenset[Shape],
                 allowed: frozenset[Shape], state0: ParseState, words: Sequence[str],
                 gives: Sequence[frozenset[Shape]], covers: dict[Shape, int], speaker: str,
                 limit: int, max_states: int, lookahead: int, judge: Judge,
                 clauses: bool = True, extend: bool = False) -> None:
        self.gen, self.goal, self.gshapes, self.allowed = gen, goal, gshapes, allowed
        self.state0, self.words, self.gives, self.covers = state0, words, gives, covers
        self.speaker, self.limit, self.max_states = speaker, limit, max_states
        self.lookahead, self.judge = lookahead, judge
        self.clauses, self.extend = clauses, extend
        self.counts = name_counts(goal)
        # in a dialogue context the trees' shapes include the whole context, which says
        # little about what a new clause still needs: the greedy phase counts the shapes
        # already agreed and those of the trees this utterance made
        self.trees0 = frozenset((*state0.first.context, state0.first.tree)) if clauses \
            else frozenset()
        agreed0 = judge(state0) if clauses else None
        self.agreed0 = frozenset(fingerprint(agreed0)) if agreed0 is not None else frozenset()
        self._lb: dict[frozenset[Shape], int | None] = {}
        # in a context the subject and copula of a new clause ("it is a circle") are
        # already on the context's trees: one more word may bring nothing new
        self.stall = MAX_STALL + 1 if clauses else MAX_STALL
        self.memo: dict[Any, ParseState] = {}
        self.judged: dict[Any, int] = {}  # first parse -> semantic distance to the goal
        self.steps = 0

    def lb(self, missing: frozenset[Shape]) -> int | None:
        """The lower bound on the words that put ``missing`` (memoised)."""
        r = self._lb.get(missing, -1)
        if r == -1:
            r = self._lb[missing] = lower_bound(missing, self.covers)
        return r

    def lb_news(self, news: frozenset[Shape]) -> int:
        m = self.lb(news)
        return len(news) if m is None else m

    def score(self, st: ParseState) -> tuple[frozenset[Shape] | None, int | None,
                                             frozenset[Shape], frozenset[Shape]]:
        """(the goal shapes the first parse lacks, None if it says something the goal
        does not; the estimate of the closest clean one of the first ``lookahead``
        parses, None if none is clean; what that one lacks; and, in a context, the goal
        shapes neither agreed nor on the trees this utterance made). The reading reported
        first is not always the one the next words settle on ("this" as a determiner or
        a pronoun; "see" intransitive before its object)."""
        first: frozenset[Shape] | None = None
        best: int | None = None
        best_missing: frozenset[Shape] = frozenset()
        best_i = 0
        for i in range(self.lookahead):
            have = self.gen.shapes(st, i, self.clauses)
            if have is None:
                break
            missing = self.gshapes - have
            if any(is_content(x) for x in have - self.allowed):
                continue  # says something the goal does not: no way back by parsing on
            if i == 0:
                first = missing
            h = self.lb(missing)
            if h is not None and (best is None or h < best):
                best, best_missing, best_i = h, missing, i
        if best is None or not self.clauses:
            return first, best, best_missing, best_missing
        hyp = st.level.get(best_i)
        assert hyp is not None
        have = self.agreed0
        for t in (*hyp.context, hyp.tree):
            if t not in self.trees0:
                have = have | self.gen.tree_shapes(t)
        return first, best, best_missing, self.gshapes - have

    def run(self) -> Generation:
        """A* (cheapest first); in a dialogue context on a quarter of the budget, and if
        that runs out, a greedy best-first search on the rest (fewest goal shapes missing
        by the context-aware measure, then closest semantics: "it is a circle" after a
        question, whose context has nearly every shape, at the price of the cheapest
        guarantee). The default budget (``max_states`` None) is :data:`MAX_STATES`, times
        :data:`LONG_FACTOR` for a goal of at least :data:`LONG_GOAL` words by the lower
        bound, outside a context."""
        g = self.goal
        _, h0, missing0, news0 = self.score(self.state0)
        if h0 is None:
            lacking = sorted(s for s in self.gshapes if s not in self.covers)
            raise NoSentence(f"no sentence has the semantics {g}: no word of the "
                             f"vocabulary can put {lacking or 'its content'}")
        self.root = SearchNode(self.state0, (), 0.0, h0, missing0, 0, FAR, news0)
        budget = self.max_states
        if self.extend and not self.clauses and h0 >= LONG_GOAL:
            budget *= LONG_FACTOR  # a long sentence: the space grows with its length
        # without a context the A* has it all (what it misses, the greedy search did not
        # find either); in a context the A* has a quarter, the greedy search the rest
        exact = min(budget, max(EXACT_MIN, budget // 4)) if self.clauses else budget
        found = Phase(self, False, exact).run()
        if found is None and self.steps >= exact and exact < budget:
            found = Phase(self, True, budget).run()
        if found is None and self.steps >= budget:
            raise NoSentence(f"no sentence for {g} found within {budget} parser steps "
                             f"({self.limit} words at most)")
        if found is None:
            raise NoSentence(f"no sentence of at most {self.limit} words has the semantics "
                             f"{g} ({self.steps} parser steps)")
        return found


@attrs.frozen
class _Solution:
    total: float  # its words' cost and the cost of ending there
    order: int
    result: Generation


class Phase:
    """One search of :class:`Search` (A*, or greedy best-first) until a solution no
    queued edge can undercut (returned), an empty queue or ``budget`` parser steps (the
    cheapest solution found, or None)."""

    def __init__(self, search: Search, greedy: bool, budget: int) -> None:
        self.search, self.greedy, self.budget = search, greedy, budget
        self.nodes = [search.root]
        self.heap: list[tuple[Any, ...]] = []
        self.seq = 0
        self.reached: dict[Any, float] = {search.state0.first: 0.0}  # parse -> its cost
        self.found: list[_Solution] = []
        self.solution_at: dict[Any, int] = {}  # parse -> its solution in ``found``
        self.tie_budget = budget

    def run(self) -> Generation | None:
        """Pop edges cheapest first; parse them; stop at a solution nothing can beat."""
        self.push(0)
        while self.heap:
            if self.finished():
                return self.best()
            *_, ni, wi = heapq.heappop(self.heap)
            nxt = self.advance(ni, wi)
            if nxt is None:
                return self.best()  # out of parser steps
            if not nxt.last_ok:
                continue
            done = self.visit(self.nodes[ni], self.search.words[wi], nxt)
            if done is not None:
                return done
        return self.best()

    def push(self, ni: int) -> None:
        """Queue the edges out of node ``ni``: each candidate word that is no repetition
        and can still reach the goal within the word limit, keyed (A*) by its cost so far
        plus the lower bound, or (greedy) by the goal shapes still missing."""
        s = self.search
        node = self.nodes[ni]
        depth = len(node.said)
        if depth >= s.limit or node.lag > s.stall:
            return
        wording = s.gen.wording
        for wi, w in enumerate(s.words):
            if s.gen.repeats(node.said, w, s.counts):
                continue  # no self-repair, no wasted clause: see the generator's docstring
            h = s.lb(node.missing - s.gives[wi])
            if h is None or depth + 1 + h > s.limit:
                continue
            cost = node.cost + wording.step(node.said, w)
            self.seq += 1
            if self.greedy:
                m = s.lb(node.news - s.gives[wi])
                key: tuple[Any, ...] = (h if m is None else max(h, m), node.distance, cost)
            else:  # A*: cost so far + words still needed, then the closer
                key = (cost + h, h, node.distance)
            heapq.heappush(self.heap, (*key, self.seq, ni, wi))

    def finished(self) -> bool:
        """A solution is found and no queued edge can be cheaper (each word costs at
        least one), or the steps after the first solution are spent."""
        if not self.found:
            return False
        return self.heap[0][0] >= self.cheapest().total - _EPSILON \
            or self.search.steps >= self.tie_budget

    def advance(self, ni: int, wi: int) -> ParseState | None:
        """The state after node ``ni``'s words and word ``wi`` (parsed once per search:
        a step already taken is looked up); None when the budget is spent."""
        s = self.search
        parent, w = self.nodes[ni], s.words[wi]
        mk = (parent.state.level, w)
        nxt = s.memo.get(mk)
        if nxt is None:
            if s.steps >= (self.tie_budget if self.found else self.budget):
                return None
            s.steps += 1
            nxt = s.memo[mk] = parent.state.advance(w, s.speaker, unknown="fail")
        return nxt

    def visit(self, parent: SearchNode, w: str, nxt: ParseState) -> Generation | None:
        """``parent``'s words and ``w`` reached ``nxt``: a parse reached as cheaply before
        is left (one reached more cheaply is searched again from there, and a solution
        takes the new words); a solution is
        recorded (and returned when nothing queued can undercut it, or in the greedy
        phase); a state that can still reach the goal becomes a node."""
        s = self.search
        said = parent.said + (w,)
        cost = parent.cost + s.gen.wording.step(parent.said, w)
        key = nxt.first
        seen = self.reached.get(key)
        if seen is not None and seen <= cost + _EPSILON:
            return None
        self.reached[key] = cost
        if key in self.solution_at:
            self._cheaper(key, said, cost, nxt)  # and searched on from there
        first, h, missing, news = s.score(nxt)
        distance = FAR + len(missing)
        if first is not None and not first:  # every goal shape and nothing else
            distance, done = self._judge(key, said, cost, nxt)
            if done is not None:
                return done
        if h is None:
            return None
        # no goal content came closer ("do" in "i do not know", "the" before its noun)
        # (or, in a context, the new clause none closer to what is to be agreed)
        closer = h < parent.h or s.lb_news(news) < s.lb_news(parent.news)
        lag = 0 if closer else parent.lag + 1
        self.nodes.append(SearchNode(nxt, said, cost, h, missing, lag, distance, news))
        self.push(len(self.nodes) - 1)
        return None

    def _judge(self, key: Any, said: tuple[str, ...], cost: float, nxt: ParseState
               ) -> tuple[int, Generation | None]:
        """Judge a state with every goal shape: its distance to the goal, and the
        solution to return now (greedy, or nothing queued can undercut it)."""
        s = self.search
        distance = s.judged.get(key, -1)
        if distance >= 0:
            return distance, None
        sem = s.judge(nxt)
        if sem is not None and same_content(sem, s.gshapes) and equivalent(sem, s.goal):
            result = Generation(s.goal, said, sem, nxt, s.steps)
            total = cost + s.gen.wording.end(said)
            if self.greedy or (not self.found and (
                    not self.heap or self.heap[0][0] >= total - _EPSILON)):
                return 0, result
            if not self.found:
                self.tie_budget = s.steps + TIE_STEPS
            self.solution_at[key] = len(self.found)
            self.found.append(_Solution(total, len(self.found), result))
            s.judged[key] = 0
            return 0, None  # searched on: a word more may be cheaper ("?" after "what about shape")
        distance = s.judged[key] = FAR if sem is None else shape_distance(sem, s.goal)
        return distance, None

    def _cheaper(self, key: Any, said: tuple[str, ...], cost: float, nxt: ParseState) -> None:
        """A solution's parse reached again more cheaply: it takes the new words."""
        i = self.solution_at[key]
        old = self.found[i]
        total = cost + self.search.gen.wording.end(said)
        if total < old.total - _EPSILON:
            self.found[i] = _Solution(total, old.order,
                                      attrs.evolve(old.result, words=said, state=nxt))

    def cheapest(self) -> _Solution:
        return min(self.found, key=lambda f: (f.total, f.order))

    def best(self) -> Generation | None:
        return self.cheapest().result if self.found else None
