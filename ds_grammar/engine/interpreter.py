"""Executing an action: a function ``Tree -> Tree | None`` (``None``: the action aborted).

The conditions of an ``IF`` are checked in order (:mod:`ds_grammar.engine.conditions`);
when an effect sequence aborts under one binding the next binding is tried (DyLan's
backtracker). When a condition fails the ``ELSE`` branch runs. A branch with no effects
fails (DyLan's ``IfThenElse.exec``), so an ``IF`` without ``ELSE`` aborts when its
condition fails.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, TypeAlias

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import (
    Abort,
    AddAxiom,
    BetaReduce,
    Bindings,
    Conjoin,
    Delete,
    DoNothing,
    Effect,
    Env,
    Go,
    IfThenElse,
    Make,
    Merge,
    NoOp,
    Put,
    TTRPut,
    Unreduce,
)
from ds_grammar.engine.conditions import (
    ATOMIC_LABELS,
    Predicate,
    check_at,
    has_meta,
    has_metavariables,
    instantiate,
    predicate_of,
)
from ds_grammar.engine.formulas import apply, conjoin, freshen
from ds_grammar.engine.modality import Modality
from ds_grammar.engine.modality import go as modal_go
from ds_grammar.engine.tree import Node, Tree
from ttr.memo import IdentityMemo
from ttr.types import (
    Apply,
    Const,
    Field,
    JoinType,
    Lambda,
    MergeType,
    PType,
    RecordType,
    Singleton,
    Type,
)

__all__ = ["execute", "run_effects", "wants_new_clause"]

_Result: TypeAlias = Tree | None


def _fresh_fn(counter: dict[str, int]) -> Callable[[str], str]:
    def fresh(root: str) -> str:
        n = counter.get(root, 0) + 1
        counter[root] = n
        return f"{root}{n}"

    return fresh


def _formula_of(node: Node) -> Any:
    for x in node.labels:
        if isinstance(x, L.Fo):
            return x.formula
    return None


def _type_of(node: Node) -> L.DSType | None:
    for x in node.labels:
        if isinstance(x, L.Ty):
            return x.type
    return None


def _target_address(target: Modality | L.Meta, tree: Tree, b: Bindings) -> str | None:
    """The address of an existing node that ``go``/``merge``'s target leads to from the
    pointer (a metavariable target must be bound to a modality), or None."""
    if isinstance(target, L.Meta):
        mod = b.get(target.name)
        if not isinstance(mod, Modality):
            return None
    else:
        mod = target
    a = modal_go(tree, tree.pointer, mod)
    return a if a is not None and a in tree else None


def _effect(e: Effect, tree: Tree, b: Bindings, env: Env) -> _Result:
    match e:
        case Make(op):
            return tree.make(op)
        case Go(target):
            a = _target_address(target, tree, b)
            return None if a is None else tree.go_to(a)
        case Put(label):
            lab = instantiate(label, b)
            if has_meta(lab):
                return None
            return tree.put(lab)
        case Delete(label):
            lab = instantiate(label, b)
            return tree.delete(lab)
        case TTRPut(formula):
            if _formula_of(tree.pointed) is not None:
                return tree
            counter = dict(tree.counters)
            if b:
                formula = _subst_metas(formula, b)
            fresh = freshen(formula, _fresh_fn(counter))
            t2 = tree.put(L.Fo(fresh))
            return t2.with_counters(tuple(sorted(counter.items())))
        case BetaReduce():
            return _beta(tree)
        case Conjoin(formula):
            x = b.get(formula.name) if isinstance(formula, L.Meta) else formula
            if x is None:
                return None
            node = tree.pointed
            old = _formula_of(node)
            if old is None:
                return tree.put(L.Fo(x))
            t2 = tree.delete(L.Fo(old))
            return t2.put(L.Fo(conjoin(old, x)))
        case Merge(target):
            a = _target_address(target, tree, b)
            if a is None or a == tree.pointer:
                return None
            if tree.pointer.startswith(a):
                return None
            return tree.merge_node(a)
        case Abort():
            return None
        case DoNothing() | NoOp(_):
            return tree
        case AddAxiom():
            return _AXIOM_MARK.mark(tree)
        case Unreduce():
            return _unreduce(tree)
        case IfThenElse():
            return _ite(e, tree, b, env)
        case _:
            raise TypeError(f"not an effect: {e!r}")


def _subst_metas(formula: Type, b: Bindings) -> Type:
    """Replace constants and predicate names named by bound metavariables (``[x==X:e]``,
    ``[p==X(x):t]``) by their values, as DyLan instantiates its metavariables (a
    ``MetaPredicate`` becomes the predicate it is bound to).

    >>> from ttr.parse import parse
    >>> print(_subst_metas(parse("[x==V:e|p==V(x):t|q==like(x):t]"), {"V": "past"}))
    [x==past : e|p==past(x) : t|q==like(x) : t]
    """
    consts = {k: v for k, v in b.items() if isinstance(v, str)}
    if not consts:
        return formula
    out: Type = _map_consts(formula, consts)
    return out


def _map_term(t: Any, m: Mapping[str, str]) -> Any:
    if isinstance(t, Const) and t.name in m:
        return Const(m[t.name])
    if isinstance(t, Apply):
        return Apply(t.functor, tuple(_map_term(a, m) for a in t.args))
    return t


def _map_consts(t: Any, m: Mapping[str, str]) -> Any:
    if isinstance(t, RecordType):
        return RecordType(tuple(Field(f.label, _map_consts(f.type, m)) for f in t.fields))
    if isinstance(t, Singleton):
        return Singleton(t.base, _map_term(t.value, m))
    if isinstance(t, PType):
        return PType(m.get(t.pred, t.pred), tuple(_map_term(a, m) for a in t.args))
    if isinstance(t, Lambda):
        return Lambda(t.var, t.domain, _map_consts(t.body, m))
    if isinstance(t, (MergeType, JoinType)):
        return type(t)(_map_consts(t.left, m), _map_consts(t.right, m))
    return t


def _beta(tree: Tree) -> _Result:
    p = tree.pointer
    fn = tree.get(p + "1")
    arg = tree.get(p + "0")
    if fn is None or arg is None:
        return None
    f, a = _formula_of(fn), _formula_of(arg)
    ft = _type_of(fn)
    if f is None or a is None or not isinstance(ft, L.Fn):
        return None
    try:
        r = apply(f, a)
    except TypeError:
        return None
    return tree.put(L.Ty(ft.res)).put(L.Fo(r))


def _unreduce(tree: Tree) -> _Result:
    cur = tree.pointer
    t = tree
    while cur != "0" and len(cur) > 1:
        cur = cur[:-1]
        node = t.get(cur)
        if node is None:
            return t
        ty = _type_of(node)
        if ty is None:
            return t
        labels = set(node.labels)
        labels = {x for x in labels if not isinstance(x, (L.Ty, L.Fo)) and x != L.BOTTOM_LABEL}
        labels.add(L.Req(L.Ty(ty)))
        t = t.replace_node(Node(cur, frozenset(labels)))
    return t


class _AxiomMark:
    """``addaxiom`` is carried out by the parser (it owns the context): mark the tree."""

    label = L.Feature("+__addaxiom__")

    def mark(self, tree: Tree) -> Tree:
        return tree.with_counters(tree.counters + (("__addaxiom__", 1),))


_AXIOM_MARK = _AxiomMark()


def wants_new_clause(tree: Tree) -> bool:
    return any(k == "__addaxiom__" for k, _ in tree.counters)


def _seq(effects: Sequence[Effect], tree: Tree, b: Bindings, env: Env) -> _Result:
    t: Tree | None = tree
    for e in effects:
        assert t is not None
        t = _effect(e, t, b, env)
        if t is None:
            return None
    return t


def run_effects(effects: Sequence[Effect], tree: Tree, bindings: Bindings, env: Env) -> _Result:
    """The effects in order under ``bindings`` (a THEN or ELSE branch without its IF): the
    tree after the last, or None when one aborts. Not on the parser's path: the seam
    :mod:`ds_grammar.engine.explain` steps through actions with."""
    return _seq(effects, tree, bindings, env)


_Conds: TypeAlias = tuple[tuple[L.Label, Predicate | None], ...]


class _Plan:
    """How to run an ``IF``: its conditions with their
    :func:`~ds_grammar.engine.conditions.predicate_of`, whether every one has a test (then no
    binding search is needed: ``decided``) and, when the ELSE branch is ``abort`` and the
    first condition needs a search, that condition (``screen``: :func:`_may_hold` rules
    most runs out before the search)."""

    __slots__ = ("conds", "decided", "screen")

    def __init__(self, ite: IfThenElse) -> None:
        self.conds: _Conds = tuple((c, predicate_of(c)) for c in ite.conditions)
        self.decided = all(t is not None for _, t in self.conds)
        first = self.conds[0] if self.conds else None
        self.screen: L.Label | None = first[0] if first is not None and first[1] is None \
            and ite.else_ == (Abort(),) else None


_PLANS: IdentityMemo[_Plan] = IdentityMemo(50_000)


def _plan(ite: IfThenElse) -> _Plan:
    """The :class:`_Plan` of ``ite``, by identity (actions are grammar values that live as
    long as the grammar)."""
    hit = _PLANS.get((ite,))
    if hit is None:
        hit = _PLANS.put((ite,), _Plan(ite))
    return hit


def _leaves(conds: _Conds, i: int, tree: Tree, b: Bindings,
            env: Env) -> Iterator[tuple[bool, Bindings]]:
    """DyLan's search order: every binding path from condition ``i`` on; a failing
    condition yields (False, b). A condition that binds nothing is decided by its test."""
    addr = tree.pointer
    n = len(conds)
    while i < n:
        label, test = conds[i]
        if test is None:
            break
        if not test(tree, addr, b, env):
            yield False, b
            return
        i += 1
    else:
        yield True, b
        return
    any_ok = False
    for nb in check_at(label, tree, addr, b, env):
        any_ok = True
        yield from _leaves(conds, i + 1, tree, nb, env)
    if not any_ok:
        yield False, b


def _ite(ite: IfThenElse, tree: Tree, b: Bindings, env: Env, plan: _Plan | None = None) -> _Result:
    # DyLan's IfThenElse.exec: the result starts as null and is the last effect's, so a
    # branch with no effects (an IF without ELSE whose condition fails) fails.
    if plan is None:
        plan = _plan(ite)
    if plan.decided:  # no bindings to search: one path, THEN or ELSE
        addr = tree.pointer
        for _, test in plan.conds:
            if not test(tree, addr, b, env):  # type: ignore[misc]
                return _seq(ite.else_, tree, b, env) if ite.else_ else None
        return _seq(ite.then, tree, b, env) if ite.then else None
    tried_else = False
    for ok, nb in _leaves(plan.conds, 0, tree, b, env):
        if ok:
            r = _seq(ite.then, tree, nb, env) if ite.then else None
        else:
            if tried_else:
                continue
            tried_else = True
            r = _seq(ite.else_, tree, b, env) if ite.else_ else None
        if r is not None:
            return r
    return None


def _may_hold(label: L.Label, tree: Tree, addr: str) -> bool:
    """A cheap necessary condition for ``label`` at ``addr`` (False: it cannot hold)."""
    node = tree.get(addr)
    match label:
        case L.Modal(mod, inner) if len(mod.ops) == 1 and not mod.is_context:
            op = mod.ops[0]
            if not op.up and op.path in ("0", "1", "L"):
                return addr + op.path in tree and _may_hold(inner, tree, addr + op.path)
            if op.up and op.path in ("0", "1", "L"):
                return addr.endswith(op.path) and len(addr) > 1
            return True
        case L.Not() | L.MetaModal() | L.Or() | L.And() | L.Complete() | L.Equals() | L.Subsumes():
            return True
        case L.Pred(f, _) if f in ("Speaker", "PrevSpeaker", "Addressee", "tn"):
            return True
        case _:
            pass
    if node is None:
        return False
    if type(label) in ATOMIC_LABELS and not has_metavariables(label):
        return label in node.labels
    match label:
        case L.Req(inner):
            if isinstance(inner, L.Ty):
                return any(isinstance(x, L.Req) and isinstance(x.label, L.Ty) for x in node.labels)
            return any(isinstance(x, L.Req) for x in node.labels)
        case L.Ty(_):
            return any(isinstance(x, L.Ty) for x in node.labels)
        case L.Fo(_):
            return any(isinstance(x, L.Fo) for x in node.labels)
        case L.Exists("fo"):
            return any(isinstance(x, L.Fo) for x in node.labels)
        case L.Exists("?"):
            return any(isinstance(x, L.Req) for x in node.labels)
        case _:
            return True


def execute(action: IfThenElse, tree: Tree, env: Env) -> Tree | None:
    """Run an action on a tree: the new tree, or None when it aborts. When the ELSE
    branch is ``abort`` and the first condition cannot hold (:func:`_may_hold`; most
    actions, most of the time) no search is made."""
    plan = _plan(action)
    if plan.screen is not None and not _may_hold(plan.screen, tree, tree.pointer):
        return None
    return _ite(action, tree, {}, env, plan)
