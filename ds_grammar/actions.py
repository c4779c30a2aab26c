"""DyLan's action language: ``IF ... THEN ... ELSE ...`` over atomic actions, and its interpreter.

An :class:`Action` is a named :class:`IfThenElse` (or a bare sequence of effects). Atomic
effects: :class:`Make`, :class:`Go`, :class:`Put`, :class:`Delete`, :class:`TTRPut`,
:class:`BetaReduce`, :class:`Conjoin`, :class:`Merge`, :class:`Abort`, :class:`DoNothing`,
:class:`AddAxiom`, :class:`Unreduce` and the no-op dialogue effects (``ground``,
``infer-sa``). The effects that are the same in a grammar file and in the engine are one
class, :mod:`ds_grammar.syntax`'s (``Abort``, ``DoNothing``, ``BetaReduce``, ``AddAxiom``,
``Unreduce``; ``Put``, ``Delete``, ``TTRPut`` and ``Conjoin`` over the engine's labels and
formulas), re-exported here.

Executing an action is a function ``Tree -> Tree | None`` (``None``: the action aborted).
The conditions of an ``IF`` are checked in order; each check yields every way of binding
the metavariables it mentions (``X``, ``Y``...), and when an effect sequence aborts under
one binding the next binding is tried (DyLan's backtracker). When a condition fails the
``ELSE`` branch runs. A branch with no effects fails (DyLan's ``IfThenElse.exec``), so an
``IF`` without ``ELSE`` aborts when its condition fails.

>>> from ds_grammar.tree import Tree
>>> from ds_grammar.labels import parse_label
>>> intro = parse_action(["IF ?ty(t)", "THEN make(\\\\/0)", "go(\\\\/0)", "put(?ty(e))", "ELSE abort"])
>>> t = execute(intro, Tree.axiom(parse_label("?ty(t)")), Env())
>>> t.pointer, sorted(str(l) for l in t.pointed.labels)
('00', ['?ty(e)'])
>>> execute(intro, t, Env()) is None
True
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, TypeAlias

import attrs

from ds_grammar import labels as L
from ds_grammar.formulas import apply, conjoin, freshen
from ds_grammar.modality import Modality, path_to, reach
from ds_grammar.modality import go as modal_go
from ds_grammar.syntax import (
    Abort,
    AddAxiom,
    BetaReduce,
    Conjoin,
    Delete,
    DoNothing,
    Put,
    TTRPut,
    Unreduce,
)
from ds_grammar.tree import Node, Tree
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

__all__ = [
    "Abort",
    "ActionSyntaxError",
    "AddAxiom",
    "BetaReduce",
    "Conjoin",
    "Delete",
    "DoNothing",
    "Effect",
    "Env",
    "Go",
    "IfThenElse",
    "Make",
    "Merge",
    "NoOp",
    "Put",
    "TTRPut",
    "Unreduce",
    "check",
    "execute",
    "parse_action",
    "parse_effect",
]


class ActionSyntaxError(ValueError):
    """An action line DyLan's action language cannot read."""


Bindings: TypeAlias = Mapping[str, Any]


@attrs.frozen
class Make:
    op: str  # one of 0 1 L * U

    def __str__(self) -> str:
        return f"make(\\/{self.op})"


@attrs.frozen
class Go:
    target: Modality | L.Meta

    def __str__(self) -> str:
        return f"go({self.target})"


@attrs.frozen
class Merge:
    target: Modality | L.Meta

    def __str__(self) -> str:
        return f"merge({self.target})"


@attrs.frozen
class NoOp:
    """Dialogue bookkeeping effects with no effect on the tree (``ground``, ``infer-sa``)."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class IfThenElse:
    conditions: tuple[L.Label, ...]
    then: tuple[Effect, ...]
    else_: tuple[Effect, ...]

    def __str__(self) -> str:
        return (
            "IF " + ", ".join(map(str, self.conditions))
            + " THEN " + "; ".join(map(str, self.then))
            + " ELSE " + "; ".join(map(str, self.else_))
        )


Effect: TypeAlias = (
    Make | Go | Put[L.Label] | Delete[L.Label] | TTRPut[Type] | BetaReduce
    | Conjoin[Type | L.Meta] | Merge | Abort | DoNothing | AddAxiom | Unreduce | NoOp
    | IfThenElse
)


# ------------------------------------------------------------------ parsing


def parse_effect(text: str) -> Effect:
    """Read one atomic action: ``make(\\/1)``, ``put(?ty(e))``, ``ttrput([x:e])``...

    The grammar loader reads it (:func:`ds_grammar.loader.parse_action`) and
    :func:`ds_grammar.compile.engine_effect` gives the engine's value; any problem is an
    :class:`ActionSyntaxError`.

    >>> parse_effect("go(/\\\\1)")
    Go(target=Modality(ops=(Op(up=True, path='1'),)))
    """
    from ds_grammar.compile import engine_effect
    from ds_grammar.errors import GrammarError
    from ds_grammar.loader import parse_action as read_action

    try:
        return engine_effect(read_action(text))
    except ActionSyntaxError:
        raise
    except (GrammarError, L.LabelSyntaxError) as e:
        raise ActionSyntaxError(f"{e} in action {text!r}") from e


def parse_action(lines: Sequence[str]) -> IfThenElse:
    """Read an action body (lines, comments already removed), as the grammar loader does
    (:func:`ds_grammar.loader.parse_actions`, :func:`ds_grammar.compile.compile_action`).

    A body that does not start with ``IF`` is a plain effect sequence (a macro body),
    read as ``IF THEN effects``.
    """
    from ds_grammar.compile import compile_action
    from ds_grammar.errors import GrammarError
    from ds_grammar.loader import parse_actions as read_actions

    ls = [ln for ln in lines if ln.strip()]
    if not ls:
        raise ActionSyntaxError("empty action")
    if not ls[0].lstrip().startswith("IF"):
        return IfThenElse((), tuple(parse_effect(x) for x in ls), ())
    try:
        return compile_action(read_actions("\n".join(ls)))
    except (GrammarError, L.LabelSyntaxError) as e:
        raise ActionSyntaxError(str(e)) from e


# ------------------------------------------------------------------ environment


@attrs.frozen
class Env:
    """What actions may read beyond the tree: the dialogue context.

    ``context`` holds earlier trees (for ``</\\C>``); speakers are names or None.
    """

    speaker: str | None = "usr"
    prev_speaker: str | None = None
    addressee: str | None = None
    context: tuple[Tree, ...] = ()


# ------------------------------------------------------------------ checking


def _type_key(name: str) -> str:
    """Type metavariables have their own namespace, as in DyLan (its ``MetaType`` pool is
    apart from the formula/label ones): in ``ty(X) & Assert(X)`` the two ``X`` differ."""
    return "ty:" + name


def _bind(b: Bindings, name: str, value: Any) -> Bindings | None:
    """``b`` with metavariable ``name`` bound to ``value``: extended when it is unbound,
    ``b`` itself when it is already bound to ``value``, None when bound to another value."""
    bound = b.get(name)
    if bound is None:
        nb = dict(b)
        nb[name] = value
        return nb
    return b if bound == value else None


def _match_type(pattern: L.DSType, value: L.DSType, b: Bindings) -> Bindings | None:
    if isinstance(pattern, L.Meta):
        return _bind(b, _type_key(pattern.name), value)
    if isinstance(pattern, L.Fn):
        if not isinstance(value, L.Fn):
            return None
        b2 = _match_type(pattern.arg, value.arg, b)
        if b2 is None:
            return None
        return _match_type(pattern.res, value.res, b2)
    return b if pattern == value else None


def _instantiate(label: L.Label, b: Bindings) -> L.Label:
    """The label with its bound metavariables replaced by their values."""
    match label:
        case L.Ty(t):
            return L.Ty(_inst_type(t, b))
        case L.Fo(f):
            if isinstance(f, L.Meta) and f.name in b:
                v = b[f.name]
                return L.Fo(v) if not isinstance(v, L.Meta) else label
            return label
        case L.Req(inner):
            return L.Req(_instantiate(inner, b))
        case L.Not(inner):
            return L.Not(_instantiate(inner, b))
        case L.Pred(f, args):
            return L.Pred(f, tuple(b.get(a.name, a) if isinstance(a, L.Meta) else a for a in args))
        case L.Meta(name):
            v = b.get(name)
            return v if v is not None and not isinstance(v, (str, Modality)) else label
        case _:
            return label


def _inst_type(t: L.DSType, b: Bindings) -> L.DSType:
    if isinstance(t, L.Meta):
        v = b.get(_type_key(t.name))
        return v if v is not None else t
    if isinstance(t, L.Fn):
        return L.Fn(_inst_type(t.arg, b), _inst_type(t.res, b))
    return t


def _match_node_label(pattern: L.Label, have: Any, b: Bindings) -> Bindings | None:
    """Does the decoration ``have`` match ``pattern`` (binding metavariables)?"""
    match pattern:
        case L.Ty(t):
            return _match_type(t, have.type, b) if isinstance(have, L.Ty) else None
        case L.Fo(f):
            if not isinstance(have, L.Fo):
                return None
            if isinstance(f, L.Meta):
                return _bind(b, f.name, have.formula)
            return b if f == have.formula else None
        case L.Req(inner):
            if not isinstance(have, L.Req):
                return None
            if isinstance(inner, L.Meta):
                return _bind(b, inner.name, have.label)
            return _match_node_label(inner, have.label, b)
        case L.Feature(_):
            return b if have == pattern else None
        case L.Exists(_):
            return b if have == pattern else None
        case L.Pred(f, args):
            if not isinstance(have, L.Pred) or have.functor != f or len(have.args) != len(args):
                return None
            pb = b
            for pa, ha in zip(args, have.args):
                if isinstance(pa, L.Meta):
                    nb = _bind(pb, pa.name, ha)
                    if nb is None:
                        return None
                    pb = nb
                elif pa != ha:
                    return None
            return pb
        case L.Meta(name):
            return _bind(b, name, have)
        case _:
            return None


def _is_fixed(address: str) -> bool:
    return "*" not in address and "U" not in address


def _check_at(label: L.Label, tree: Tree, addr: str, b: Bindings, env: Env) -> Iterator[Bindings]:
    node = tree.get(addr)
    match label:
        case L.Not(inner):
            for _ in _check_at(inner, tree, addr, b, env):
                return
            yield b
            return
        case L.Modal(mod, inner):
            if mod.is_context:
                yield from _check_context(mod, inner, tree, addr, b, env)
                return
            for a in reach(tree, addr, mod):
                yield from _check_at(inner, tree, a, b, env)
            return
        case L.MetaModal(meta, inner):
            bound = b.get(meta.name)
            if bound is not None:
                target = modal_go(tree, addr, bound) if isinstance(bound, Modality) else None
                if target is not None and target in tree:
                    yield from _check_at(inner, tree, target, b, env)
                return
            for a in tree.addresses:
                nb = dict(b)
                nb[meta.name] = path_to(addr, a)
                yield from _check_at(inner, tree, a, nb, env)
            return
        case L.Or(options):
            for o in options:
                yield from _check_at(o, tree, addr, b, env)
            return
        case L.And(parts):
            yield from _check_all(parts, tree, addr, b, env)
            return
        case L.Complete():
            if tree.is_complete(_is_requirement):
                yield b
            return
        case L.Equals(left, right):
            lv, rv = b.get(left.name), b.get(right.name)
            if lv is not None and lv == rv:
                yield b
            return
        case L.Subsumes(meta):
            y = b.get(meta.name)
            if isinstance(y, Modality):
                ya = modal_go(tree, addr, y)
                if ya is not None and _address_subsumes(ya, addr):
                    yield b
            return
        case L.Pred(f, args) if f in ("Speaker", "PrevSpeaker", "Addressee"):
            who = {"Speaker": env.speaker, "PrevSpeaker": env.prev_speaker,
                   "Addressee": env.addressee}[f]
            if who is None or len(args) != 1:
                return
            who_arg = args[0]
            if isinstance(who_arg, L.Meta):
                wb = _bind(b, who_arg.name, who)
                if wb is not None:
                    yield wb
            elif who_arg == who:
                yield b
            return
        case L.Meta(name) if name in b and not isinstance(b[name], (str, Modality)):
            yield from _check_at(b[name], tree, addr, b, env)
            return
        case L.Pred("tn", args):
            if node is None or len(args) != 1:
                return
            arg = args[0]
            if isinstance(arg, L.Meta):
                nb = dict(b)
                nb[arg.name] = addr
                yield nb
            elif arg == addr:
                yield b
            return
        case _:
            pass
    if node is None:
        return
    if type(label) in _ATOMIC and not _has_meta_cached(label):
        if label in node.labels:
            yield b
        return
    match label:
        case L.Exists("x"):
            yield b
            return
        case L.Exists("fo"):
            if any(isinstance(x, L.Fo) for x in node.labels):
                yield b
            return
        case L.Exists("tn"):
            if _is_fixed(addr):
                yield b
            return
        case L.Exists("?"):
            if any(isinstance(x, L.Req) for x in node.labels):
                yield b
            return
        case L.Ty(t) if not isinstance(t, L.Meta) and not isinstance(t, L.Fn):
            if label in node.labels:
                yield b
            return
        case L.Feature(_):
            if label in node.labels:
                yield b
            return
        case _:
            pass
    # generic: match against each decoration (deterministic order)
    seen: list[Bindings] = []
    for have in _ordered(node):
        mb = _match_node_label(label, have, b)
        if mb is not None and mb not in seen:
            seen.append(mb)
            yield mb


def _label_key(x: Any) -> tuple[str, str]:
    if isinstance(x, L.Fo):
        return ("Fo", "")
    return (type(x).__name__, str(x))


_KEYS: dict[Any, tuple[str, str]] = {}


def _ordered(node: Node) -> list[Any]:
    """The node's decorations in a fixed order (independent of hash seeds)."""
    labels = node.labels
    if len(labels) < 2:
        return list(labels)
    keys = _KEYS
    out = []
    for x in labels:
        if isinstance(x, L.Fo):
            out.append((("Fo", ""), x))
            continue
        k = keys.get(x)
        if k is None:
            k = _label_key(x)
            if len(keys) < 100_000:
                keys[x] = k
        out.append((k, x))
    out.sort(key=lambda kx: kx[0])
    return [x for _, x in out]


def _address_subsumes(unfixed: str, fixed: str) -> bool:
    """Can the unfixed address ``unfixed`` (``0*``, ``01U``) be resolved to ``fixed``?"""
    if unfixed.endswith("*"):
        base = unfixed[:-1]
        rest = fixed[len(base):]
        return fixed.startswith(base) and len(rest) >= 1 and "L" not in rest and _is_fixed(fixed)
    if unfixed.endswith("U"):
        base = unfixed[:-1]
        rest = fixed[len(base):]
        return fixed.startswith(base) and len(rest) >= 1 and set(rest[:-1]) <= {"1"} and rest[-1] == "0"
    return unfixed == fixed


def _check_context(mod: Modality, inner: L.Label, tree: Tree, addr: str, b: Bindings,
                   env: Env) -> Iterator[Bindings]:
    """``</\\C>L``: L holds at some node of the context tree DyLan looks at.

    DyLan (``ModalLabel.check``) walks back from the current tuple of its context DAG and
    checks only the first *complete* tree it meets (search depth 1; incomplete trees are
    skipped): here the most recent earlier clause whose tree is complete. Nodes are tried
    in address order.
    """
    for ctx_tree in reversed(env.context):
        if not ctx_tree.is_complete(_is_requirement):
            continue
        for a in ctx_tree.addresses:
            yield from _check_at(inner, ctx_tree, a, b, env)
        return


def _check_all(labels: Sequence[L.Label], tree: Tree, addr: str, b: Bindings,
               env: Env) -> Iterator[Bindings]:
    if not labels:
        yield b
        return
    first, rest = labels[0], labels[1:]
    for nb in _check_at(first, tree, addr, b, env):
        yield from _check_all(rest, tree, addr, nb, env)


def check(label: L.Label, tree: Tree, env: Env, bindings: Bindings | None = None) -> Iterator[Bindings]:
    """Every binding under which ``label`` holds at the pointed node of ``tree``."""
    return _check_at(label, tree, tree.pointer, bindings or {}, env)


def _is_requirement(label: Any) -> bool:
    return isinstance(label, L.Req)


# ------------------------------------------------------------------ effects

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
            lab = _instantiate(label, b)
            if _has_meta(lab):
                return None
            return tree.put(lab)
        case Delete(label):
            lab = _instantiate(label, b)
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


_ATOMIC = (L.Ty, L.Req, L.Feature, L.Pred, L.Fo)


@functools.lru_cache(maxsize=8192)
def _has_meta_cached(label: Any) -> bool:
    if isinstance(label, L.Req) and isinstance(label.label, L.Exists):
        return False
    return _has_meta(label)


def _subst_metas(formula: Type, b: Bindings) -> Type:
    """Replace constants named by bound metavariables (``[x==X:e]``) by their values."""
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
        return PType(t.pred, tuple(_map_term(a, m) for a in t.args))
    if isinstance(t, Lambda):
        return Lambda(t.var, t.domain, _map_consts(t.body, m))
    if isinstance(t, (MergeType, JoinType)):
        return type(t)(_map_consts(t.left, m), _map_consts(t.right, m))
    return t


def _has_meta(label: Any) -> bool:
    match label:
        case L.Meta():
            return True
        case L.Ty(t):
            return _type_has_meta(t)
        case L.Fo(f):
            return isinstance(f, L.Meta)
        case L.Req(inner) | L.Not(inner):
            return _has_meta(inner)
        case L.Pred(_, args):
            return any(isinstance(a, L.Meta) for a in args)
        case _:
            return False


def _type_has_meta(t: L.DSType) -> bool:
    if isinstance(t, L.Meta):
        return True
    if isinstance(t, L.Fn):
        return _type_has_meta(t.arg) or _type_has_meta(t.res)
    return False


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


def _leaves(conds: Sequence[L.Label], tree: Tree, b: Bindings, env: Env) -> Iterator[tuple[bool, Bindings]]:
    """DyLan's search order: every binding path; a failing condition yields (False, b)."""
    if not conds:
        yield True, b
        return
    first, rest = conds[0], conds[1:]
    any_ok = False
    for nb in _check_at(first, tree, tree.pointer, b, env):
        any_ok = True
        yield from _leaves(rest, tree, nb, env)
    if not any_ok:
        yield False, b


def _ite(ite: IfThenElse, tree: Tree, b: Bindings, env: Env) -> _Result:
    # DyLan's IfThenElse.exec: the result starts as null and is the last effect's, so a
    # branch with no effects (an IF without ELSE whose condition fails) fails.
    tried_else = False
    for ok, nb in _leaves(ite.conditions, tree, b, env):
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
    if type(label) in _ATOMIC and not _has_meta_cached(label):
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


def _quick_fail(action: IfThenElse, tree: Tree) -> bool:
    """True when the first condition cannot hold and the ELSE branch is ``abort`` (most
    actions, most of the time): no search needed."""
    if not action.conditions or action.else_ != (Abort(),):
        return False
    return not _may_hold(action.conditions[0], tree, tree.pointer)


def execute(action: IfThenElse, tree: Tree, env: Env) -> Tree | None:
    """Run an action on a tree: the new tree, or None when it aborts."""
    if _quick_fail(action, tree):
        return None
    return _ite(action, tree, {}, env)
