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

from collections import Counter
from collections.abc import Callable, Iterable, Mapping

from ttr.canonical import WILD, CTerm, path_heads, signature
from ttr.checker import SubtypeChecker
from ttr.errors import TTRError
from ttr.types import (
    Apply,
    BasicType,
    Const,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Type,
)

__all__ = ["DEFAULT_BUDGET", "RelabellingBudgetExceeded", "find_relabelling"]

DEFAULT_BUDGET = 20_000
"""Search nodes :func:`find_relabelling` may visit before it gives up."""


class RelabellingBudgetExceeded(TTRError):
    """The relabelling search visited more nodes than its budget allowed."""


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
    problem = _Problem(left, right, frozenset(fixed), budget)
    try:
        return problem.solve()
    except RelabellingBudgetExceeded:
        if on_budget == "none":
            return None
        raise


_T_SIG = ("b", "t")


def _compatible(sig1: tuple[object, ...], sig2: tuple[object, ...]) -> bool:
    """Can a left field of signature ``sig1`` stand below a right one of ``sig2``?"""
    return sig1 == sig2 or sig1 == WILD or (sig2 == _T_SIG and sig1[0] == "p")


def _simple_term(term: Term) -> bool:
    return isinstance(term, Const) or (isinstance(term, Path) and len(term.labels) == 1)


def _captured(t2: Type, t1: Type) -> bool:
    """Do the bindings that mapping a right field ``t2`` onto a left field ``t1`` implies
    decide the check exactly (so no plain check is needed once they hold)?"""
    if isinstance(t2, BasicType):
        sig = signature(t1)
        return sig == ("b", t2.name) or (t2.name == "t" and sig[0] == "p")
    if isinstance(t2, PType):
        return isinstance(t1, PType) and all(_simple_term(a) for a in t2.args)
    if isinstance(t2, Singleton):
        return (
            isinstance(t2.base, BasicType)
            and _simple_term(t2.value)
            and signature(t1) == ("b", t2.base.name)
        )
    return False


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


class _Problem:
    """The two record types, their canonical values, and the checks of single fields."""

    def __init__(
        self, left: RecordType, right: RecordType, fixed: frozenset[str], budget: int | None
    ) -> None:
        self.left, self.right = left, right
        self.budget = budget
        self.nodes = 0
        self.checker = SubtypeChecker.rooted(left, right)
        self.fixed = fixed
        self.lindex, self.rindex = left.index, right.index
        self.llabels, self.rlabels = left.labels, right.labels
        self.lorder = {label: i for i, label in enumerate(self.llabels)}
        self.canon: dict[str, CTerm] = {}
        groups: dict[CTerm, set[str]] = {}
        lside = self.checker.left
        for f in left.fields:
            t = f.type
            if type(t) is Singleton and type(t.value) is Const:
                c: CTerm = ("c", t.value.name)
            elif type(t) is not Singleton:
                c = ("p", (f.label,))
            else:
                c = lside.walk((), (f.label,))
            self.canon[f.label] = c
            groups.setdefault(c, set()).add(f.label)
        self.cls: dict[CTerm, frozenset[str]] = {c: frozenset(g) for c, g in groups.items()}
        self.deps: dict[str, frozenset[str]] = {}
        self.largs: dict[str, tuple[CTerm, ...]] = {}
        self.verified: dict[tuple[object, ...], bool] = {}
        self.calls: dict[tuple[str, tuple[CTerm, ...]], list[str]] | None = None
        self.by_sig: dict[tuple[object, ...], list[str]] = {}
        self.wild: list[str] = []
        self.lsig: dict[str, tuple[object, ...]] = {}
        for f in left.fields:
            sig = self.lsig[f.label] = signature(f.type)
            if sig == WILD:
                self.wild.append(f.label)
            else:
                self.by_sig.setdefault(sig, []).append(f.label)

    def tick(self) -> None:
        self.nodes += 1
        if self.budget is not None and self.nodes > self.budget:
            raise RelabellingBudgetExceeded(
                f"relabelling search exceeded its budget of {self.budget} nodes "
                f"({len(self.right.fields)} fields against {len(self.left.fields)})"
            )

    def solve(self) -> Mapping[str, str] | None:
        left, right = self.left, self.right
        if len(right.fields) > len(left.fields):
            return None
        if all(label in left.index for label in right.labels):  # the identity first
            self.checker.sigma = None
            if self.checker.records(left, (), right, ()):
                return {label: label for label in right.labels}
        guess = self.greedy()
        if guess is not None:
            return guess
        return _Search(self).run()

    # --------------------------------------------------------------- field constraints

    def deps_of(self, label: str) -> frozenset[str]:
        """The right top-level labels that right field ``label`` reads."""
        ds = self.deps.get(label)
        if ds is None:
            t2 = self.rindex[label]
            ds = frozenset() if type(t2) is BasicType else path_heads(t2) & self.rindex.keys()
            self.deps[label] = ds
        return ds

    def candidates(self, label: str) -> list[str]:
        """The left labels whose field's signature is compatible with right ``label``'s."""
        if label in self.fixed:
            return [label] if label in self.lindex else []
        sig = signature(self.rindex[label])
        if sig == WILD:
            return list(self.llabels)
        out = self.by_sig.get(sig, []) + self.wild
        if sig == _T_SIG:
            out += [x for s, xs in self.by_sig.items() if s[0] == "p" for x in xs]
        return out

    def implications(self, f2: str, l1: str) -> dict[str, CTerm] | None:
        """Bindings ``x -> canonical left term`` that mapping ``f2`` to ``l1`` forces, or
        ``None`` if the two fields cannot match whatever the other labels map to."""
        t2 = self.rindex[f2]
        if isinstance(t2, Singleton):
            return self._bind_term(t2.value, self.canon[l1], {})
        if not isinstance(t2, PType):
            return {}
        t1 = self.lindex[l1]
        base1 = t1.base if isinstance(t1, Singleton) else t1
        if not isinstance(base1, PType):
            return {}
        if base1.pred != t2.pred or len(base1.args) != len(t2.args):
            return None
        out: dict[str, CTerm] | None = {}
        rindex, cls = self.rindex, self.cls
        for c1, a2 in zip(self.left_args(l1, base1), t2.args):
            if type(a2) is Path and len(a2.labels) == 1 and a2.labels[0] in rindex:
                x = a2.labels[0]  # the common case, inlined
                if c1 not in cls or out.get(x, c1) != c1:  # type: ignore[union-attr]
                    return None
                out[x] = c1  # type: ignore[index]
                continue
            out = self._bind_term(a2, c1, out)
            if out is None:
                return None
        return out

    def left_args(self, l1: str, t1: PType) -> tuple[CTerm, ...]:
        """The canonical values of the arguments of left field ``l1``'s ptype ``t1``."""
        cargs = self.largs.get(l1)
        if cargs is None:
            canon, lindex = self.canon, self.lindex
            cargs = tuple(
                canon[a.labels[0]]  # a top-level label: its canonical value is known
                if type(a) is Path and len(a.labels) == 1 and a.labels[0] in lindex
                else self.checker.left.canon_term((l1,), a)
                for a in t1.args
            )
            self.largs[l1] = cargs
        return cargs

    def _bind_term(
        self, a2: Term, c1: CTerm, out: dict[str, CTerm] | None
    ) -> dict[str, CTerm] | None:
        if out is None:
            return None
        match a2:
            case Const(name):
                return out if c1 == ("c", name) else None
            case Path(labels):
                if len(labels) == 1 and labels[0] in self.rindex:
                    x = labels[0]
                    if (x in out and out[x] != c1) or c1 not in self.cls:
                        return None
                    out[x] = c1
                return out
            case Apply(functor, args):
                if c1[0] != "a" or c1[1] != functor or len(c1[2]) != len(args):  # type: ignore[arg-type]
                    return None
                for s, c in zip(args, c1[2]):  # type: ignore[call-overload]
                    out = self._bind_term(s, c, out)
                return out

    def verify_closed(self, f2: str, l1: str) -> bool:
        """The plain check of a right field that reads no other right label, shared by
        all left fields of the same type (and, for a manifest field, canonical value)."""
        t2, t1 = self.rindex[f2], self.lindex[l1]
        if _captured(t2, t1) and not isinstance(t2, Singleton):
            return True
        key = ("closed", t2, t1, self.canon[l1] if isinstance(t2, Singleton) else None)
        hit = self.verified.get(key)
        if hit is None:
            hit = self.verify({f2: l1}, f2)
            self.verified[key] = hit
        return hit

    def verify(self, sigma: Mapping[str, str], f2: str) -> bool:
        """The plain check of right field ``f2`` under the (partial) relabelling."""
        ds = self.deps_of(f2)
        key = (f2,) + tuple(sorted((x, sigma[x]) for x in ds | {f2}))
        hit = self.verified.get(key)
        if hit is not None:
            return hit
        ch = self.checker
        ch.sigma = sigma
        l1 = sigma[f2]
        ok = ch.field((), l1, self.lindex[l1], (), f2, self.rindex[f2])
        self.verified[key] = ok
        return ok

    # -------------------------------------------------------------------------- greedy

    def greedy(self) -> Mapping[str, str] | None:
        """One cheap pass before the search: give each right field the first free left
        field of its signature that agrees with the bindings made so far (fields that
        bind others first), then check the guess with the plain checker. Counts as one
        search node."""
        self.tick()
        sigma: dict[str, str] = {}
        used: set[str] = set()
        settled: set[str] = set()  # fields whose check the bindings made are
        order = sorted(self.right.fields, key=lambda f: not isinstance(f.type, (PType, Singleton)))
        for f in order:
            if f.label in sigma:
                continue
            exact = self._bound_candidates(f.type, sigma)
            if exact is not None:  # a ptype about objects already placed: look it up
                pick = next((x for x in exact if x not in used), None)
                if pick is None:
                    return None
                sigma[f.label] = pick
                used.add(pick)
                settled.add(f.label)
                continue
            if not self._greedy_field(f.label, sigma, used):
                return None
        rindex, lindex, lsig = self.rindex, self.lindex, self.lsig
        for label in self.rlabels:
            if label in settled:
                continue
            t2, l1 = rindex[label], sigma[label]
            if type(t2) is BasicType and lsig[l1] == ("b", t2.name):
                continue  # (the common case of _captured, inlined)
            if not _captured(t2, lindex[l1]) and not self.verify(sigma, label):
                return None
        return sigma

    def _greedy_field(self, label: str, sigma: dict[str, str], used: set[str]) -> bool:
        """Place right field ``label`` (and the labels it binds) greedily; False if no
        candidate agrees with ``sigma``."""
        cands = self.candidates(label)
        if label in self.lindex and label in cands:
            cands = [label, *cands]
        for l1 in cands:
            picks = None if l1 in used else self._greedy_picks(label, l1, sigma, used)
            if picks is not None:
                sigma[label] = l1
                used.add(l1)
                for x, pick in picks.items():
                    sigma[x] = pick
                    used.add(pick)
                return True
        return False

    def _bound_candidates(self, t2: Type, sigma: Mapping[str, str]) -> list[str] | None:
        """For a ptype whose arguments are all labels ``sigma`` has bound already (or
        constants), the left ptype fields that state exactly it (``None``: not such a
        ptype). Found in an index, so the greedy pass stays linear."""
        if type(t2) is not PType or self.wild:
            return None
        cargs: list[CTerm] = []
        for a in t2.args:  # type: ignore[union-attr]
            if type(a) is Const:
                cargs.append(("c", a.name))
            elif type(a) is Path and len(a.labels) == 1 and a.labels[0] in sigma:
                cargs.append(self.canon[sigma[a.labels[0]]])
            else:
                return None
        if self.calls is None:
            self.calls = {}
            for f in self.left.fields:
                if type(f.type) is PType:
                    key = (f.type.pred, self.left_args(f.label, f.type))
                    self.calls.setdefault(key, []).append(f.label)
        return self.calls.get((t2.pred, tuple(cargs)), [])  # type: ignore[union-attr]

    def _greedy_picks(
        self, f2: str, l1: str, sigma: Mapping[str, str], used: set[str]
    ) -> dict[str, str] | None:
        """The labels ``f2 -> l1`` binds, given ``sigma`` so far (``None``: it cannot)."""
        implied = self.implications(f2, l1)
        if implied is None:
            return None
        tentative: dict[str, str] = {}
        taken: set[str] = {l1}
        for x, c in implied.items():
            have = sigma.get(x, tentative.get(x))
            if have is not None:
                if self.canon[have] != c:
                    return None
                continue
            members = self.cls.get(c, frozenset())
            if x == f2:
                if l1 not in members:
                    return None
                continue
            free = [m for m in members if m not in used and m not in taken]
            if x in self.fixed:
                free = [x] if x in free else []
            if not free:
                return None
            pick = x if x in free else min(free, key=self.lorder.__getitem__)
            tentative[x] = pick
            taken.add(pick)
        return tentative

    # ---------------------------------------------------------------------- degrees

    def degree_classes(self) -> dict[str, frozenset[CTerm] | None]:
        """The degree filter: for each right label that ptype fields read, the canonical
        classes of the left labels it may go to, since those fields need distinct left
        ptype fields reading the image's object at the same predicate and argument place
        (``None``: any class; wildcard left fields count for every place)."""
        need: dict[str, Counter[tuple[object, ...]]] = {}
        for f in self.right.fields:
            if isinstance(f.type, PType):
                for k, a in enumerate(f.type.args):
                    if isinstance(a, Path) and len(a.labels) == 1 and a.labels[0] in self.rindex:
                        key = (f.type.pred, len(f.type.args), k)
                        need.setdefault(a.labels[0], Counter())[key] += 1
        # per predicate and place, the classes of the objects read there, and how often
        have: dict[tuple[object, ...], Counter[CTerm]] = {}
        for f in self.left.fields:
            t = f.type.base if isinstance(f.type, Singleton) else f.type
            if isinstance(t, PType):
                for k, c in enumerate(self.left_args(f.label, t)):
                    have.setdefault((t.pred, len(t.args), k), Counter())[c] += 1
        spare = len(self.wild)
        by_profile: dict[frozenset[tuple[tuple[object, ...], int]], frozenset[CTerm] | None] = {}
        out: dict[str, frozenset[CTerm] | None] = {}
        for x, counts in need.items():
            profile = frozenset(counts.items())
            if profile not in by_profile:
                allowed: set[CTerm] | None = None
                for key, n in sorted(profile, key=repr):
                    if n <= spare:
                        continue
                    ok = {c for c, got in have.get(key, {}).items() if got + spare >= n}
                    allowed = ok if allowed is None else allowed & ok
                by_profile[profile] = None if allowed is None else frozenset(allowed)
            out[x] = by_profile[profile]
        return out


class _Search:
    """The constraint search of stage 3.

    Domains are bit masks over the left labels (bit ``i``: ``llabels[i]``), one per right
    label (index ``j``: ``rlabels[j]``); a node copies the list of masks and the matching.
    """

    def __init__(self, problem: _Problem) -> None:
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
                if _captured(t2, p.lindex[l1]):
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
