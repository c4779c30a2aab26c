"""One search for the words of a goal: A* (shortest first, ties broken by
dispreference), then, in a dialogue context when its share of the budget runs out, greedy
best-first (see :mod:`ds_grammar.generation.generator`)."""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import attrs

from ds_grammar.engine.parser import ParseState
from ds_grammar.generation.results import Generation, NoSentence, equivalent
from ds_grammar.generation.shapes import (
    Shape,
    content_names,
    shape_distance,
    fingerprint,
    is_content,
    lower_bound,
    same_content,
)
from ttr.types import Type

if TYPE_CHECKING:
    from ds_grammar.generation.generator import Generator, Judge

__all__ = ["EXACT_MIN", "LONG_FACTOR", "LONG_GOAL", "MAX_STALL", "MAX_STATES", "TIE_STEPS",
           "Search", "SearchNode"]

FAR = 1000
#: parser steps the A* may spend after its first solution looking for an equally short one
#: that is less dispreferred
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


@attrs.define
class SearchNode:
    state: ParseState
    said: tuple[str, ...]
    h: int
    missing: frozenset[Shape]  # of the closest clean reading
    lag: int
    distance: int  # of its semantics to the goal's, when judged (else FAR + missing)
    news: frozenset[Shape] = frozenset()  # goal shapes neither agreed nor on its new trees


class Search:
    """One A* search (see the module docstring)."""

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
        # in a dialogue context the trees' shapes include the whole context, which says
        # little about what a new clause still needs: the greedy phase counts the shapes
        # already agreed and those of the trees this utterance made
        self.trees0 = frozenset((*state0.first.context, state0.first.tree)) if clauses \
            else frozenset()
        agreed0 = judge(state0) if clauses else None
        self.agreed0 = frozenset(fingerprint(agreed0)) if agreed0 is not None else frozenset()
        self._lb: dict[frozenset[Shape], int | None] = {}
        self.question = "question" in content_names(goal)
        # in a context the subject and copula of a new clause ("it is a circle") are
        # already on the context's trees: one more word may bring nothing new
        self.stall = MAX_STALL + 1 if clauses else MAX_STALL

    def lb(self, missing: frozenset[Shape]) -> int | None:
        r = self._lb.get(missing, -1)
        if r == -1:
            r = self._lb[missing] = lower_bound(missing, self.covers)
        return r

    def _lb_news(self, news: frozenset[Shape]) -> int:
        m = self.lb(news)
        return len(news) if m is None else m

    def score(self, st: ParseState) -> tuple[frozenset[Shape] | None, int | None,
                                             frozenset[Shape], frozenset[Shape]]:
        """(the goal shapes the first parse lacks, None if it says something the goal
        does not; the estimate of the closest clean one
        of the first ``lookahead`` parses, None if none is clean; what that one lacks).
        The reading reported first is not always the one the next words settle on
        ("this" as a determiner or a pronoun)."""
        first: frozenset[Shape] | None = None
        best: int | None = None
        best_missing: frozenset[Shape] = frozenset()
        best_i = 0
        for i in range(self.lookahead):
            have = self.gen._shapes(st, i, self.clauses)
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
            if i == 0:
                break  # the reported reading is clean: no need to look further
        if best is None or not self.clauses:
            return first, best, best_missing, best_missing
        hyp = st.level.get(best_i)
        assert hyp is not None
        have = self.agreed0
        for t in (*hyp.context, hyp.tree):
            if t not in self.trees0:
                have = have | self.gen._tree_shapes(t)
        return first, best, best_missing, self.gshapes - have

    def run(self) -> Generation:
        """A* (shortest first); in a dialogue context on a quarter of the budget, and if
        that runs out, a greedy best-first search on the rest (fewest goal shapes missing
        by the context-aware measure, then closest semantics: "it is a circle" after a
        question, whose context has nearly every shape, at the price of the shortest
        guarantee). The default budget (``max_states`` None) is :data:`MAX_STATES`, times
        :data:`LONG_FACTOR` for a goal of at least :data:`LONG_GOAL` words by the lower
        bound, outside a context."""
        g = self.goal
        _, h0, missing0, news0 = self.score(self.state0)
        if h0 is None:
            lacking = sorted(s for s in self.gshapes if s not in self.covers)
            raise NoSentence(f"no sentence has the semantics {g}: no word of the "
                             f"vocabulary can put {lacking or 'its content'}")
        self.root = SearchNode(self.state0, (), h0, missing0, 0, FAR, news0)
        self.memo: dict[Any, ParseState] = {}
        self.judged: dict[Any, int] = {}  # first parse -> semantic distance to the goal
        self.steps = 0
        budget = self.max_states
        if self.extend and not self.clauses and h0 >= LONG_GOAL:
            budget *= LONG_FACTOR  # a long sentence: the space grows with its length
        # without a context the A* has it all (what it misses, the greedy search did not
        # find either); in a context the A* has a quarter, the greedy search the rest
        exact = min(budget, max(EXACT_MIN, budget // 4)) if self.clauses else budget
        found = self._phase(False, exact)
        if found is None and self.steps >= exact and exact < budget:
            found = self._phase(True, budget)
        if found is None and self.steps >= budget:
            raise NoSentence(f"no sentence for {g} found within {budget} parser steps "
                             f"({self.limit} words at most)")
        if found is None:
            raise NoSentence(f"no sentence of at most {self.limit} words has the semantics "
                             f"{g} ({self.steps} parser steps)")
        return found

    def _prefer(self, key: Any, said: tuple[str, ...], state: ParseState, nodes: list[SearchNode],
                node_at: dict[Any, int], found: list[tuple[float, int, Generation]],
                sol_at: dict[Any, int]) -> None:
        """``said`` reaches the parse ``key`` again: a solution keeps the cheaper words
        (words plus dispreference: "a red square" for "red square"), another node the
        less dispreferred of as many words (its descendants then say them too)."""
        d = self.gen.dispreference
        if key in sol_at:
            cost, order, r = found[sol_at[key]]
            c = d(said, self.question)
            if (len(said) + c, c) < (len(r.words) + cost, cost):
                found[sol_at[key]] = (c, order, attrs.evolve(r, words=said, state=state))
        elif key in node_at:
            n = nodes[node_at[key]]
            if d(said, self.question) < d(n.said, self.question):
                n.said = said

    def _phase(self, greedy: bool, budget: int) -> Generation | None:
        """One search until a solution (returned), an empty queue or ``budget`` parser
        steps (None)."""
        g, words = self.goal, self.words
        nodes = [self.root]
        best_depth: dict[Any, int] = {self.state0.first: 0}
        heap: list[tuple[int, ...]] = []
        seq = 0

        def push(ni: int) -> None:
            nonlocal seq
            node = nodes[ni]
            depth = len(node.said)
            if depth >= self.limit or node.lag > self.stall:
                return
            for wi, w in enumerate(words):
                if self.gen._repeats(node.said, w):
                    continue  # no self-repair, no wasted clause: see the module doc
                h = self.lb(node.missing - self.gives[wi])
                if h is None or depth + 1 + h > self.limit:
                    continue
                seq += 1
                if greedy:
                    m = self.lb(node.news - self.gives[wi])
                    heapq.heappush(heap, (h if m is None else max(h, m), node.distance,
                                          depth + 1, seq, ni, wi))
                else:  # A*: words said + words still needed, then the closer
                    heapq.heappush(heap, (depth + 1 + h, h, node.distance, seq, ni, wi))

        # A*: the first solution is a shortest one; a solution costs its words plus its
        # dispreference (:meth:`Generator.dispreference`), so the search goes on (within
        # TIE_STEPS more parser steps) while the queue may still hold a cheaper one
        # ("what is this ?" for "this is ?"), and the cheapest found is returned
        found: list[tuple[float, int, Generation]] = []
        node_at: dict[Any, int] = {}  # parse -> the node that reached it
        sol_at: dict[Any, int] = {}  # parse -> its solution in ``found``
        tie_budget = budget

        def total(f: tuple[float, int, Generation]) -> tuple[float, float, int]:
            return (len(f[2].words) + f[0], f[0], f[1])

        def best() -> Generation | None:
            return min(found, key=total)[2] if found else None

        push(0)
        while heap:
            if found and (heap[0][0] > min(total(f) for f in found)[0]
                          or self.steps >= tie_budget):
                return best()
            *_, ni, wi = heapq.heappop(heap)
            parent, w = nodes[ni], words[wi]
            mk = (parent.state.level, w)
            nxt = self.memo.get(mk)
            if nxt is None:
                if self.steps >= (tie_budget if found else budget):
                    return best()
                self.steps += 1
                nxt = self.memo[mk] = parent.state.advance(w, self.speaker, unknown="fail")
            if not nxt.last_ok:
                continue
            depth = len(parent.said) + 1
            key = nxt.first
            if best_depth.get(key, depth + 1) <= depth:
                # this parse was reached already with as few words: by the words the
                # preference table ranks first ("what color is this" for "what color this is")
                if not greedy and (best_depth[key] == depth or key in sol_at):
                    self._prefer(key, parent.said + (w,), nxt, nodes, node_at, found, sol_at)
                continue
            best_depth[key] = depth
            first, h, missing, news = self.score(nxt)
            said = parent.said + (w,)
            distance = FAR + len(missing)
            # a candidate: the first parse has all the goal's content and nothing else
            if first is not None and not first:
                distance = self.judged.get(key, -1)
                if distance < 0:
                    sem = self.judge(nxt)
                    if sem is not None and same_content(sem, self.gshapes) and equivalent(sem, g):
                        result = Generation(g, said, sem, nxt, self.steps)
                        if greedy:
                            return result
                        cost = self.gen.dispreference(said, self.question)
                        if cost == 0 and not found:
                            return result
                        if not found:
                            tie_budget = self.steps + TIE_STEPS
                        sol_at[key] = len(found)
                        found.append((cost, len(found), result))
                        distance = self.judged[key] = 0
                        if cost == 0:
                            continue
                        # dispreferred: a word more may mend it ("?" after "what about
                        # shape"), so it is searched on
                    distance = self.judged[key] = FAR if sem is None else shape_distance(sem, g)
            if h is None:
                continue
            # no goal content came closer ("do" in "i do not know", "the" before its noun)
            # (or, in a context, the new clause none closer to what is to be agreed)
            closer = h < parent.h or self._lb_news(news) < self._lb_news(parent.news)
            lag = 0 if closer else parent.lag + 1
            nodes.append(SearchNode(nxt, said, h, missing, lag, distance, news))
            node_at[key] = len(nodes) - 1
            push(len(nodes) - 1)
        return best()
