"""The relabelling search: a one-to-one renaming of one record type's labels under which
the other is its subtype (``is_subtype(left, right, relabel=True)``).

The problem contains subgraph isomorphism (objects are nodes, ptype fields edges), so it
is solved as subgraph-isomorphism solvers do: a constraint problem over the right side's
labels with candidate domains filtered by signature and by degree, propagated to a
fixpoint after every decision, with an all-different (bipartite matching) check over the
domains at every node.

>>> from ttr.parse import parse
>>> sorted(find_relabelling(parse("[x==o1 : e|p==red(x) : t]"), parse("[y : e|c==red(y) : t]")).items())
[('c', 'p'), ('y', 'x')]
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

from ttr.errors import RelabellingBudgetExceeded, TTRError
from ttr.relabelling_problem import RelabellingProblem, exactly_checked
from ttr.types import (
    BasicType,
    RecordType,
    Type,
)

__all__ = ["DEFAULT_BUDGET", "RelabellingBudgetExceeded", "find_relabelling"]

DEFAULT_BUDGET = 20_000
"""Search nodes :func:`find_relabelling` may visit before it gives up."""


def find_relabelling(
    left: RecordType,
    right: RecordType,
    *,
    fixed: Iterable[str] = (),
    budget: int | None = DEFAULT_BUDGET,
    on_budget: str = "raise",
) -> Mapping[str, str] | None:
    """A one-to-one map ``sigma`` of ``right``'s top-level labels into ``left``'s such that
    ``left <= sigma(right)``, or ``None`` if there is none.

    Only top-level labels are renamed (labels inside nested record types are attribute
    names and stay fixed); every path to a renamed label follows it. By default no label is
    fixed, as in DyLan (``head`` may map to any label); pass ``fixed={"head"}`` to keep
    some labels as they are. Deterministic: the same inputs give the same mapping (which
    of several valid mappings is returned is not otherwise specified). Labels inside
    types other than record types, ptypes and singletons are compared as they are.

    Three stages, cheapest first:

    1. the identity, when ``right``'s labels are all ``left``'s (one plain check);
    2. one greedy pass: each right field (those that bind others first) takes the first
       free left field of its signature whose implied bindings agree with those made so
       far, and the guess is checked;
    3. a constraint-satisfaction search over ``right``'s labels, as subgraph-isomorphism
       solvers prune. Each label gets a domain: the ``left`` labels whose field has a
       compatible signature (constructor, basic type name, predicate and arity; a ptype
       field also stands below a field ``: t``; meets, joins, Top and Bottom on the left
       are wildcards) and, for a label that ptype fields read, whose object is read by at
       least as many left ptype fields of each predicate and argument place (a degree
       filter: those fields must go to distinct left fields about the image). A field
       with no dependencies is checked outright. A ptype or manifest field implies
       bindings for the labels it reads (if ``p==red(x)`` goes to ``p'==red(y)`` then
       ``x`` must go to a label whose canonical value is ``y``'s); these are propagated to
       a fixpoint (arc consistency) after every decision, injectivity removes a decided
       label from the other domains, and at every node a maximum bipartite matching of
       labels to candidates (the all-different check, repaired incrementally from the
       parent's) must cover every right label. The label with the smallest domain is
       branched on first, its matched candidate tried first. Fields whose check the
       bindings do not capture exactly (nested record types, functions, lists...) are
       verified with the plain checker as soon as what they read is decided, so the
       result is exact whenever the search finishes.

    Complexity: stage 1 is one plain check, ``O(|right|)``; stage 2 is
    ``O(sum of candidates per field)`` plus one check; stage 3 preprocesses in
    ``O(|left| + sum of candidates * arity)``, each propagation round costs
    ``O(sum of domain sizes * arity)`` on bit-mask domains, and the matching repair
    ``O(changed labels * edges)``. The number of search nodes is exponential in the worst
    case (the problem is NP-complete), so it is capped by ``budget`` nodes (the greedy pass
    counts as one): beyond it a :class:`RelabellingBudgetExceeded` is raised
    (``on_budget="raise"``), or ``None`` is returned (``on_budget="none"``);
    ``budget=None`` searches without a cap. On scenes of objects with colours and shapes,
    and on symmetric ones (many objects of one shape), true cases need no search node
    and false ones are refuted at the root: see ``bench/ttr_subtype.py``.

    Law (``test_subtyping_modulo_relabelling_invariant_under_relabelling``): the answer
    does not change when ``right`` is relabelled one-to-one.

    >>> from ttr.types import *
    >>> scene = RecordType.of(("x1", Singleton(E, Const("o1"))), ("p1", PType("red", (Path.of("x1"),))),
    ...                       ("x2", Singleton(E, Const("o2"))), ("p2", PType("square", (Path.of("x2"),))))
    >>> q = RecordType.of(("y", E), ("c", PType("square", (Path.of("y"),))))
    >>> sorted(find_relabelling(scene, q).items())
    [('c', 'p2'), ('y', 'x2')]
    >>> find_relabelling(scene, RecordType.of(("y", E), ("c", PType("blue", (Path.of("y"),))))) is None
    True
    """
    if on_budget not in ("raise", "none"):
        raise TTRError(f"on_budget must be 'raise' or 'none', not {on_budget!r}")
    problem = RelabellingProblem(left, right, frozenset(fixed), budget)
    try:
        guess = problem.solve()
        return guess if guess is not None else _Search(problem).run()
    except RelabellingBudgetExceeded:
        if on_budget == "none":
            return None
        raise


def _mask(bits: Iterable[int]) -> int:
    out = 0
    for i in bits:
        out |= 1 << i
    return out


def _bits(m: int) -> list[int]:
    out = []
    while m:
        low = m & -m
        m ^= low
        out.append(low)
    return out


class _Search:
    """The constraint search of stage 3.

    Domains are bit masks over the left labels (bit ``i``: ``llabels[i]``), one per right
    label (index ``j``: ``rlabels[j]``); a node copies the list of masks and the matching.
    """

    def __init__(self, problem: RelabellingProblem) -> None:
        self.p = problem
        self.n = len(problem.rlabels)
        self.lpos = {label: i for i, label in enumerate(problem.llabels)}
        self.rpos = {label: j for j, label in enumerate(problem.rlabels)}
        self.clsmask = {c: _mask(self.lpos[x] for x in m) for c, m in problem.cls.items()}
        # per right index: for each candidate bit, the (right index, mask) pairs it forces;
        # the right labels every candidate constrains; the candidates checked exactly
        self.imp: list[dict[int, tuple[tuple[int, int], ...]]] = []
        self.always: list[tuple[int, ...]] = []
        self.exact: list[int] = []
        readers: dict[str, list[str]] = {x: [] for x in problem.rlabels}
        for label in problem.rlabels:
            for x in problem.deps_of(label):
                readers[x].append(label)
        self.rdeps = [tuple(sorted(self.rpos[x] for x in problem.deps[y])) for y in problem.rlabels]
        self.rreaders = [tuple(sorted(self.rpos[g] for g in readers[y])) for y in problem.rlabels]
        self.holders: list[tuple[int, ...]] = [tuple(range(self.n))] * len(problem.llabels)

    def domains(self) -> list[int] | None:
        """The root domains (``None`` when one is empty)."""
        p = self.p
        classes = p.degree_classes()
        out: list[int] = []
        shared: dict[tuple[object, ...], tuple[dict[int, tuple[tuple[int, int], ...]], int]] = {}
        for f in p.right.fields:
            allowed = classes.get(f.label)
            key = (f.type, allowed)
            if type(f.type) is BasicType and f.label not in p.fixed and key in shared:
                imps, exact = shared[key]  # every basic field of a kind has one table
            else:
                cands = p.candidates(f.label)
                if allowed is not None:
                    cands = [x for x in cands if p.canon[x] in allowed]
                imps, exact = self._candidate_table(f.label, f.type, cands)
                if type(f.type) is BasicType and f.label not in p.fixed:
                    shared[key] = (imps, exact)
            if not imps:
                return None
            self.exact.append(exact)
            out.append(_mask(imps))
            self.imp.append(imps)
            common: set[int] | None = None
            for pairs in imps.values():
                xs = {x for x, _ in pairs}
                common = xs if common is None else common & xs
            self.always.append(tuple(sorted(common or ())))
        return out

    def _candidate_table(
        self, label: str, t2: Type, cands: list[str]
    ) -> tuple[dict[int, tuple[tuple[int, int], ...]], int]:
        p, rpos, clsmask = self.p, self.rpos, self.clsmask
        deps = p.deps_of(label)
        closed = not deps or deps == {label}
        imps: dict[int, tuple[tuple[int, int], ...]] = {}
        exact = 0
        for l1 in cands:
            implied = p.implications(label, l1)
            if implied is None or (closed and not p.verify_closed(label, l1)):
                continue
            i = self.lpos[l1]
            if label in implied:  # (a field that reads itself: checked in full)
                imps[i] = tuple((rpos[x], clsmask[c]) for x, c in implied.items() if x != label)
            else:
                imps[i] = tuple((rpos[x], clsmask[c]) for x, c in implied.items())
                if exactly_checked(t2, p.lindex[l1]):
                    exact |= 1 << i
        return imps, exact

    def sigma_of(self, domains: list[int], js: Iterable[int]) -> dict[str, str]:
        p = self.p
        return {p.rlabels[j]: p.llabels[domains[j].bit_length() - 1] for j in js}

    def run(self) -> Mapping[str, str] | None:
        domains = self.domains()
        if domains is None:
            return None
        stack: list[tuple[list[int], list[int], list[int]]] = [
            (domains, list(range(self.n)), [-1] * self.n)
        ]
        root = True
        while stack:
            domains, queue, matched = stack.pop()
            self.p.tick()
            if not self.propagate(domains, queue):
                continue
            matching = self.repair(domains, matched)
            if matching is None:
                continue
            if root:
                self._note_holders(domains)
                root = False
            var = self._branch_var(domains)
            if var < 0:
                found = self._complete(domains)
                if found is not None:
                    return found
                continue
            for low in reversed(self._values(var, domains[var], matching)):
                trial = list(domains)
                trial[var] = low
                stack.append((trial, [var, *self.rreaders[var]], matching))
        return None

    def _note_holders(self, domains: list[int]) -> None:
        """Which right labels may still take each left label (for injectivity)."""
        holders: list[list[int]] = [[] for _ in self.p.llabels]
        for j, dom in enumerate(domains):
            for low in _bits(dom):
                holders[low.bit_length() - 1].append(j)
        self.holders = [tuple(h) for h in holders]

    def _branch_var(self, domains: list[int]) -> int:
        best, best_size = -1, 0
        for j, dom in enumerate(domains):
            size = dom.bit_count()
            if size > 1 and (best < 0 or size < best_size):
                best, best_size = j, size
                if size == 2:
                    break
        return best

    def _values(self, var: int, dom: int, matching: list[int]) -> list[int]:
        """The candidates of ``var`` in the order to try: matched one, own label, the rest."""
        bits = _bits(dom)
        label = self.p.rlabels[var]
        first = [matching[var]] if matching[var] in bits else []
        own = self.lpos.get(label)
        if own is not None and (1 << own) in bits and (1 << own) not in first:
            first.append(1 << own)
        return first + [b for b in bits if b not in first]

    def _complete(self, domains: list[int]) -> Mapping[str, str] | None:
        """A complete assignment: the bindings already decide the exactly captured fields;
        check the others as the plain checker does."""
        sigma = self.sigma_of(domains, range(self.n))
        for j, dom in enumerate(domains):
            if not dom & self.exact[j] and not self.p.verify(sigma, self.p.rlabels[j]):
                return None
        return sigma

    def propagate(self, domains: list[int], queue: list[int]) -> bool:
        """Arc consistency between fields and the labels they read, and injectivity of
        decided labels, to a fixpoint. False when some domain empties."""
        pending = set(queue)

        def touch(j: int) -> None:
            if j not in pending:
                pending.add(j)
                queue.append(j)

        while queue:
            f = queue.pop()
            pending.discard(f)
            dom = domains[f]
            if dom & (dom - 1) == 0 and not self._exclude(domains, f, dom, touch):
                return False
            if self.rdeps[f] and not self._support(domains, f, touch):
                return False
        return True

    def _exclude(self, domains: list[int], f: int, dom: int, touch: Callable[[int], None]) -> bool:
        """``f`` is decided: no other right label may take its left label."""
        for u in self.holders[dom.bit_length() - 1]:
            if u != f and domains[u] & dom:
                left_over = domains[u] & ~dom
                if not left_over:
                    return False
                domains[u] = left_over
                touch(u)
                if left_over & (left_over - 1) == 0:
                    for g in self.rreaders[u]:  # newly decided: its readers can narrow
                        touch(g)
        return True

    def _support(self, domains: list[int], f: int, touch: Callable[[int], None]) -> bool:
        """Prune ``f``'s candidates without support in what it reads, and what it reads
        to what some candidate of ``f`` allows; verify ``f`` once all is decided."""
        dom = domains[f]
        keep = 0
        support = dict.fromkeys(self.always[f], 0)
        imps = self.imp[f]
        for low in _bits(dom):
            pairs = imps[low.bit_length() - 1]
            if all(mask & domains[x] for x, mask in pairs):
                keep |= low
                for x, mask in pairs:
                    if x in support:
                        support[x] |= mask
        if not keep:
            return False
        if keep != dom:
            domains[f] = keep
            touch(f)
            for g in self.rreaders[f]:
                touch(g)
        for x, sup in support.items():
            new = domains[x] & sup
            if new != domains[x]:
                if not new:
                    return False
                domains[x] = new
                touch(x)
                for g in self.rreaders[x]:
                    touch(g)
        keep = domains[f]
        if (
            keep & (keep - 1) == 0
            and not keep & self.exact[f]
            and all(domains[x] & (domains[x] - 1) == 0 for x in self.rdeps[f])
        ):
            label = self.p.rlabels[f]
            return self.p.verify(self.sigma_of(domains, self.rdeps[f] + (f,)), label)
        return True

    def repair(self, domains: list[int], matched: list[int]) -> list[int] | None:
        """All-different: a matching of every right label to a distinct candidate in its
        domain, repaired from ``matched`` (the parent's), or ``None`` if there is none."""
        matching = list(matched)
        owner: dict[int, int] = {}
        for j, low in enumerate(matching):
            if low > 0 and domains[j] & low and low not in owner:
                owner[low] = j
            else:
                matching[j] = -1
        for j in sorted(range(self.n), key=lambda u: domains[u].bit_count()):
            if matching[j] < 0 and not _augment(j, domains, matching, owner):
                return None
        return matching


def _augment(start: int, domains: list[int], matching: list[int], owner: dict[int, int]) -> bool:
    """One augmenting path from the unmatched right label ``start`` (breadth first)."""
    came: dict[int, tuple[int, int]] = {}  # right label -> (previous right label, bit)
    frontier = [start]
    seen = 0
    while frontier:
        nxt: list[int] = []
        for u in frontier:
            for low in _bits(domains[u] & ~seen):
                seen |= low
                w = owner.get(low)
                if w is None:
                    while True:  # flip the path back to start
                        prev = matching[u]
                        matching[u] = low
                        owner[low] = u
                        if u == start:
                            return True
                        u, low = came[u][0], prev
                elif w not in came and w != start:
                    came[w] = (u, low)
                    nxt.append(w)
        frontier = nxt
    return False
