"""One relabelling problem and its cheap stages: what pairing a right field with a left one
implies, the identity and greedy stages, and the degree filter (see
:func:`ttr.relabelling.find_relabelling`, whose search runs on this).

>>> from ttr.parse import parse
>>> p = RelabellingProblem(parse("[x==o1 : e|p==red(x) : t]"), parse("[y : e|c==red(y) : t]"))
>>> p.implications("c", "p")
{'y': ('c', 'o1')}
>>> sorted(p.greedy().items())
[('c', 'p'), ('y', 'x')]
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping

from ttr.canonical import WILD, CTerm, path_heads, signature
from ttr.checker import SubtypeChecker
from ttr.errors import RelabellingBudgetExceeded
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

__all__ = ["RelabellingProblem", "exactly_checked"]

_T_SIG = ("b", "t")


def _simple_term(term: Term) -> bool:
    return isinstance(term, Const) or (isinstance(term, Path) and len(term.labels) == 1)


def exactly_checked(t2: Type, t1: Type) -> bool:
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


class RelabellingProblem:
    """One relabelling problem ``left <= sigma(right)``: the two record types, the
    canonical values of ``left``'s fields, and what pairing one right field with one left
    field implies (the bindings it forces, the plain check of the pair), with the cheap
    stages of :func:`ttr.relabelling.find_relabelling` (the identity, the greedy pass)
    and the degree filter its search starts from."""

    def __init__(
        self,
        left: RecordType,
        right: RecordType,
        fixed: frozenset[str] = frozenset(),
        budget: int | None = None,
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
        """The identity, else the greedy pass (``None`` when both fail)."""
        left, right = self.left, self.right
        if len(right.fields) > len(left.fields):
            return None
        if all(label in left.index for label in right.labels):  # the identity first
            self.checker.sigma = None
            if self.checker.records(left, (), right, ()):
                return {label: label for label in right.labels}
        return self.greedy()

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
        if exactly_checked(t2, t1) and not isinstance(t2, Singleton):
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
        settled: set[str] = set()  # fields whose check is what their bindings enforced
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
            if exactly_checked(f.type, self.lindex[sigma[f.label]]):
                settled.add(f.label)  # placed by its own bindings, which decide its check
        rindex, lsig = self.rindex, self.lsig
        for label in self.rlabels:
            if label in settled:
                continue
            t2, l1 = rindex[label], sigma[label]
            if type(t2) is BasicType and lsig[l1] == ("b", t2.name):
                continue  # a basic type, or a singleton over it: below
            if not self.verify(sigma, label):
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
        assert isinstance(t2, PType)
        for a in t2.args:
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
        return self.calls.get((t2.pred, tuple(cargs)), [])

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
                for place, n in sorted(profile, key=repr):
                    if n <= spare:
                        continue
                    ok = {c for c, got in have.get(place, {}).items() if got + spare >= n}
                    allowed = ok if allowed is None else allowed & ok
                by_profile[profile] = None if allowed is None else frozenset(allowed)
            out[x] = by_profile[profile]
        return out
