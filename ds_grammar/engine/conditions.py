"""Checking the conditions of an ``IF`` on a tree: :func:`check` yields every way of
binding the metavariables a label mentions (``X``, ``Y``...) at the pointed node, through
modalities, existentials, negation, disjunction and the dialogue context."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeAlias

from ds_grammar.engine import labels as L
from ds_grammar.engine.actions import Bindings, Env
from ds_grammar.engine.modality import Modality, path_to, reach
from ds_grammar.engine.modality import go as modal_go
from ds_grammar.engine.tree import Node, Tree
from ttr.memo import IdentityMemo, Memo, memoised

__all__ = ["ATOMIC_LABELS", "Predicate", "bind", "check", "check_all", "check_at", "has_meta",
           "has_metavariables", "instantiate", "is_requirement", "match_type", "predicate_of",
           "search_at"]


def type_key(name: str) -> str:
    """Type metavariables have their own namespace, as in DyLan (its ``MetaType`` pool is
    apart from the formula/label ones): in ``ty(X) & Assert(X)`` the two ``X`` differ."""
    return "ty:" + name


def bind(b: Bindings, name: str, value: Any) -> Bindings | None:
    """``b`` with metavariable ``name`` bound to ``value``: extended when it is unbound,
    ``b`` itself when it is already bound to ``value``, None when bound to another value."""
    bound = b.get(name)
    if bound is None:
        nb = dict(b)
        nb[name] = value
        return nb
    return b if bound == value else None


def match_type(pattern: L.DSType, value: L.DSType, b: Bindings) -> Bindings | None:
    if isinstance(pattern, L.Meta):
        return bind(b, type_key(pattern.name), value)
    if isinstance(pattern, L.Fn):
        if not isinstance(value, L.Fn):
            return None
        b2 = match_type(pattern.arg, value.arg, b)
        if b2 is None:
            return None
        return match_type(pattern.res, value.res, b2)
    return b if pattern == value else None


def instantiate(label: L.Label, b: Bindings) -> L.Label:
    """The label with its bound metavariables replaced by their values."""
    match label:
        case L.Ty(t):
            return L.Ty(instantiate_type(t, b))
        case L.Fo(f):
            if isinstance(f, L.Meta) and f.name in b:
                v = b[f.name]
                return L.Fo(v) if not isinstance(v, L.Meta) else label
            return label
        case L.Req(inner):
            return L.Req(instantiate(inner, b))
        case L.Not(inner):
            return L.Not(instantiate(inner, b))
        case L.Pred(f, args):
            return L.Pred(f, tuple(b.get(a.name, a) if isinstance(a, L.Meta) else a for a in args))
        case L.Meta(name):
            v = b.get(name)
            return v if v is not None and not isinstance(v, (str, Modality)) else label
        case _:
            return label


def instantiate_type(t: L.DSType, b: Bindings) -> L.DSType:
    if isinstance(t, L.Meta):
        v = b.get(type_key(t.name))
        return v if v is not None else t
    if isinstance(t, L.Fn):
        return L.Fn(instantiate_type(t.arg, b), instantiate_type(t.res, b))
    return t


def match_node_label(pattern: L.Label, have: Any, b: Bindings) -> Bindings | None:
    """Does the decoration ``have`` match ``pattern`` (binding metavariables)?"""
    match pattern:
        case L.Ty(t):
            return match_type(t, have.type, b) if isinstance(have, L.Ty) else None
        case L.Fo(f):
            if not isinstance(have, L.Fo):
                return None
            if isinstance(f, L.Meta):
                return bind(b, f.name, have.formula)
            return b if f == have.formula else None
        case L.Req(inner):
            if not isinstance(have, L.Req):
                return None
            if isinstance(inner, L.Meta):
                return bind(b, inner.name, have.label)
            return match_node_label(inner, have.label, b)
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
                    nb = bind(pb, pa.name, ha)
                    if nb is None:
                        return None
                    pb = nb
                elif pa != ha:
                    return None
            return pb
        case L.Meta(name):
            return bind(b, name, have)
        case _:
            return None


def is_fixed(address: str) -> bool:
    return "*" not in address and "U" not in address


_PARTICIPANTS = ("Speaker", "PrevSpeaker", "Addressee")


def check_at(label: L.Label, tree: Tree, addr: str, b: Bindings, env: Env) -> Iterator[Bindings]:
    """Every extension of the bindings ``b`` under which ``label`` holds at ``addr``.

    A label that binds nothing (:func:`predicate_of`) yields ``b`` once when it holds,
    however many nodes it holds at: the same bindings again would only repeat the same
    work."""
    test = predicate_of(label)
    if test is not None:
        return iter((b,) if test(tree, addr, b, env) else ())
    return search_at(label, tree, addr, b, env)


def search_at(label: L.Label, tree: Tree, addr: str, b: Bindings, env: Env) -> Iterator[Bindings]:
    """The bindings :func:`check_at` yields, by search alone (every label,
    :func:`predicate_of` not consulted at this level): for a label that binds nothing,
    ``b`` once for each way it holds."""
    match label:
        case L.Not() | L.Modal() | L.MetaModal() | L.Or() | L.And():
            yield from _check_compound(label, tree, addr, b, env)
        case L.Complete() | L.Equals() | L.Subsumes():
            yield from _check_relation(label, tree, addr, b)
        case L.Pred(f, args) if f in _PARTICIPANTS:
            yield from _check_participant(f, args, b, env)
        case L.Meta(name) if name in b and not isinstance(b[name], (str, Modality)):
            yield from check_at(b[name], tree, addr, b, env)
        case L.Pred("tn", args):
            yield from _check_address(args, tree, addr, b)
        case _:
            node = tree.get(addr)
            if node is not None:
                yield from _check_on_node(label, node, addr, b)


Predicate: TypeAlias = Callable[[Tree, str, Bindings, Env], bool]
"""``holds(tree, addr, bindings, env)``: does a label hold at ``addr``? (:func:`predicate_of`)"""

_TESTS: Memo[L.Label, tuple[Predicate | None]] = Memo(50_000)


def predicate_of(label: L.Label) -> Predicate | None:
    """A predicate deciding ``label`` at a node, for a label whose check can only give
    back the bindings it was given (it binds no metavariable: ``¬L``, ``Ex.x``, ``?ty(t)``,
    ``<\\/1>Ex.?x``, ``X=Y``...); None for a label that may bind one (``ty(X)``, ``<Y>L``).
    Memoised by the label (the predicate is a function of it alone).

    Law ``predicate_of_agrees_with_check_at``: ``predicate_of(label)(tree, addr, b, env)``
    exactly when :func:`check_at` yields something for the same arguments, and then
    everything it yields is ``b``.

    >>> from ds_grammar.grammar.readers import read_label
    >>> t = Tree.axiom(read_label("?ty(t)"))
    >>> holds = predicate_of(read_label("?ty(t)"))
    >>> holds(t, "0", {}, Env()), predicate_of(read_label("ty(X)")) is None
    (True, True)
    """
    hit = _TESTS.get(label)
    if hit is None:
        hit = _TESTS.put(label, (_compile_test(label),))
    return hit[0]


def _compile_test(label: L.Label) -> Predicate | None:
    """:func:`predicate_of`, uncached: the cases of :func:`check_at`, in its order."""
    cls = type(label)
    if cls is L.Not:
        inner = predicate_of(label.label)  # type: ignore[union-attr]
        if inner is not None:
            return lambda tree, addr, b, env: not inner(tree, addr, b, env)
        lab = label.label  # type: ignore[union-attr]
        return lambda tree, addr, b, env: next(check_at(lab, tree, addr, b, env), None) is None
    if cls is L.Modal:
        return _modal_test(label)  # type: ignore[arg-type]
    if cls is L.MetaModal:
        return None
    if cls is L.Or or cls is L.And:
        parts = label.options if cls is L.Or else label.parts  # type: ignore[union-attr]
        tests = tuple(predicate_of(p) for p in parts)
        if any(t is None for t in tests):
            return None
        if cls is L.Or:
            return lambda tree, addr, b, env: any(
                t(tree, addr, b, env) for t in tests)  # type: ignore[misc]
        return lambda tree, addr, b, env: all(
            t(tree, addr, b, env) for t in tests)  # type: ignore[misc]
    if cls is L.Complete:
        return lambda tree, addr, b, env: tree.is_complete(is_requirement)
    if cls is L.Equals:
        left, right = label.left.name, label.right.name  # type: ignore[union-attr]
        return lambda tree, addr, b, env: (lv := b.get(left)) is not None and lv == b.get(right)
    if cls is L.Subsumes:
        return lambda tree, addr, b, env: \
            next(_check_relation(label, tree, addr, b), None) is not None
    if cls is L.Pred and label.functor in _PARTICIPANTS or cls is L.Meta \
            or cls is L.Pred and label.functor == "tn":  # type: ignore[union-attr]
        return None  # they may bind (or read a bound label)
    return _node_test(label)


def _modal_test(label: L.Modal) -> Predicate | None:
    mod, inner = label.modality, predicate_of(label.label)
    if inner is None:
        return None
    if mod.is_context:
        def in_context(tree: Tree, addr: str, b: Bindings, env: Env) -> bool:
            ctx = _context_tree(env)
            return ctx is not None and any(inner(ctx, a, b, env) for a in ctx.addresses)
        return in_context
    ops = mod.ops
    if len(ops) == 1 and ops[0].path in ("0", "1", "L"):
        op = ops[0]
        step = op.path
        if not op.up:
            return lambda tree, addr, b, env: \
                (addr + step) in tree and inner(tree, addr + step, b, env)
    return lambda tree, addr, b, env: any(inner(tree, a, b, env) for a in reach(tree, addr, mod))


def _member(label: L.Label) -> Predicate:
    """The node carries ``label``."""
    return lambda tree, addr, b, env: (n := tree.get(addr)) is not None and label in n.labels


def _node_test(label: L.Label) -> Predicate | None:
    """A decoration of the node itself (:func:`_check_on_node`) that binds nothing."""
    if type(label) in ATOMIC_LABELS and not has_metavariables(label):
        return _member(label)
    match label:
        case L.Exists("x"):
            return lambda tree, addr, b, env: (n := tree.get(addr)) is not None and bool(n.labels)
        case L.Exists("fo"):
            return lambda tree, addr, b, env: (n := tree.get(addr)) is not None \
                and any(isinstance(x, L.Fo) for x in n.labels)
        case L.Exists("tn"):
            return lambda tree, addr, b, env: addr in tree and not addr.endswith(("*", "U"))
        case L.Exists("?"):
            return lambda tree, addr, b, env: (n := tree.get(addr)) is not None \
                and any(isinstance(x, L.Req) for x in n.labels)
        case L.Ty(t) if not isinstance(t, L.Meta) and not isinstance(t, L.Fn):
            return _member(label)
        case L.Feature(_):
            return _member(label)
        case _:
            return None


def _check_compound(label: L.Label, tree: Tree, addr: str, b: Bindings,
                    env: Env) -> Iterator[Bindings]:
    """``¬L``, ``<M>L``, ``<X>L`` (a modality metavariable), ``(A || B)``, ``(A & B)``."""
    match label:
        case L.Not(inner):
            for _ in check_at(inner, tree, addr, b, env):
                return
            yield b
        case L.Modal(mod, inner):
            if mod.is_context:
                yield from _check_context(mod, inner, tree, addr, b, env)
                return
            for a in reach(tree, addr, mod):
                yield from check_at(inner, tree, a, b, env)
        case L.MetaModal(meta, inner):
            bound = b.get(meta.name)
            if bound is not None:
                target = modal_go(tree, addr, bound) if isinstance(bound, Modality) else None
                if target is not None and target in tree:
                    yield from check_at(inner, tree, target, b, env)
                return
            for a in tree.addresses:
                nb = dict(b)
                nb[meta.name] = path_to(addr, a)
                yield from check_at(inner, tree, a, nb, env)
        case L.Or(options):
            for o in options:
                yield from check_at(o, tree, addr, b, env)
        case L.And(parts):
            yield from check_all(parts, tree, addr, b, env)
        case _:
            raise TypeError(f"not a compound label: {label!r}")


def _check_relation(label: L.Label, tree: Tree, addr: str, b: Bindings) -> Iterator[Bindings]:
    """``complete``, ``X=Y`` and ``subsumes(Y)``."""
    match label:
        case L.Complete():
            if tree.is_complete(is_requirement):
                yield b
        case L.Equals(left, right):
            lv, rv = b.get(left.name), b.get(right.name)
            if lv is not None and lv == rv:
                yield b
        case L.Subsumes(meta):
            y = b.get(meta.name)
            if isinstance(y, Modality):
                ya = modal_go(tree, addr, y)
                if ya is not None and _address_subsumes(ya, addr):
                    yield b
        case _:
            raise TypeError(f"not a relational label: {label!r}")


def _check_participant(role: str, args: tuple[Any, ...], b: Bindings,
                       env: Env) -> Iterator[Bindings]:
    """``Speaker(X)``, ``PrevSpeaker(X)``, ``Addressee(X)``: read against the context."""
    who = {"Speaker": env.speaker, "PrevSpeaker": env.prev_speaker,
           "Addressee": env.addressee}[role]
    if who is None or len(args) != 1:
        return
    who_arg = args[0]
    if isinstance(who_arg, L.Meta):
        wb = bind(b, who_arg.name, who)
        if wb is not None:
            yield wb
    elif who_arg == who:
        yield b


def _check_address(args: tuple[Any, ...], tree: Tree, addr: str, b: Bindings) -> Iterator[Bindings]:
    """``tn(A)``: the node's address (a metavariable is bound to it)."""
    if tree.get(addr) is None or len(args) != 1:
        return
    arg = args[0]
    if isinstance(arg, L.Meta):
        nb = dict(b)
        nb[arg.name] = addr
        yield nb
    elif arg == addr:
        yield b


def _check_on_node(label: L.Label, node: Node, addr: str, b: Bindings) -> Iterator[Bindings]:
    """A decoration of the node itself: by membership when it has no metavariable, the
    existentials, else matched against each decoration (in a fixed order)."""
    if type(label) in ATOMIC_LABELS and not has_metavariables(label):
        if label in node.labels:
            yield b
        return
    match label:
        case L.Exists("x"):  # DyLan: some label of the node matches ".*"
            if node.labels:
                yield b
            return
        case L.Exists("fo"):
            if any(isinstance(x, L.Fo) for x in node.labels):
                yield b
            return
        case L.Exists("tn"):  # DyLan (ExistentialLabel.check): a locally fixed address
            if not addr.endswith(("*", "U")):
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
    seen: list[Bindings] = []
    for have in ordered_labels(node):
        mb = match_node_label(label, have, b)
        if mb is not None and mb not in seen:
            seen.append(mb)
            yield mb


def _label_key(x: Any) -> tuple[str, str]:
    if isinstance(x, L.Fo):
        return ("Fo", "")
    return (type(x).__name__, str(x))


_KEYS: Memo[Any, tuple[str, str]] = Memo(100_000)
_ORDERED: IdentityMemo[tuple[Any, ...]] = IdentityMemo(4096)


def ordered_labels(node: Node) -> tuple[Any, ...]:
    """The node's decorations in a fixed order (independent of hash seeds); memoised by
    the identity of the set of labels (nodes share it from tree to tree; two formulas
    keep the set's own order, so an equal set is not the same key)."""
    labels = node.labels
    if len(labels) < 2:
        return tuple(labels)
    hit = _ORDERED.get((labels,))
    if hit is None:
        hit = _ORDERED.put((labels,), _ordered(labels))
    return hit


def _ordered(labels: frozenset[Any]) -> tuple[Any, ...]:
    keys = _KEYS
    out = []
    for x in labels:
        if isinstance(x, L.Fo):
            out.append((("Fo", ""), x))
            continue
        k = keys.get(x)
        if k is None:
            k = keys.put(x, _label_key(x))
        out.append((k, x))
    out.sort(key=lambda kx: kx[0])
    return tuple(x for _, x in out)


def _address_subsumes(unfixed: str, fixed: str) -> bool:
    """Can the unfixed address ``unfixed`` (``0*``, ``01U``) be resolved to ``fixed``?"""
    if unfixed.endswith("*"):
        base = unfixed[:-1]
        rest = fixed[len(base):]
        return fixed.startswith(base) and len(rest) >= 1 and "L" not in rest and is_fixed(fixed)
    if unfixed.endswith("U"):
        base = unfixed[:-1]
        rest = fixed[len(base):]
        return fixed.startswith(base) and len(rest) >= 1 and set(rest[:-1]) <= {"1"} and rest[-1] == "0"
    return unfixed == fixed


def _check_context(mod: Modality, inner: L.Label, tree: Tree, addr: str, b: Bindings,
                   env: Env) -> Iterator[Bindings]:
    """``</\\C>L``: L holds at some node of the context tree. DyLan's ``ModalLabel.check``
    looks at one tree (search depth 1): with ``env.context_as_is`` the last of
    ``env.context`` (the parser chose it, see :class:`~ds_grammar.engine.parser.Parser`),
    else the most recent complete one. Nodes are tried in address order.
    """
    ctx_tree = _context_tree(env)
    if ctx_tree is None:
        return
    for a in ctx_tree.addresses:
        yield from check_at(inner, ctx_tree, a, b, env)


def _context_tree(env: Env) -> Tree | None:
    """The one context tree ``</\\C>`` reads (see :func:`_check_context`), or None."""
    for t in reversed(env.context):
        if env.context_as_is or t.is_complete(is_requirement):
            return t
    return None


def check_all(labels: Sequence[L.Label], tree: Tree, addr: str, b: Bindings,
               env: Env) -> Iterator[Bindings]:
    if not labels:
        yield b
        return
    first, rest = labels[0], labels[1:]
    for nb in check_at(first, tree, addr, b, env):
        yield from check_all(rest, tree, addr, nb, env)


def check(label: L.Label, tree: Tree, env: Env, bindings: Bindings | None = None) -> Iterator[Bindings]:
    """Every binding under which ``label`` holds at the pointed node of ``tree``."""
    return check_at(label, tree, tree.pointer, bindings or {}, env)


def is_requirement(label: Any) -> bool:
    return isinstance(label, L.Req)


ATOMIC_LABELS = (L.Ty, L.Req, L.Feature, L.Pred, L.Fo)
"""The label classes a node carries as they are (checked by membership)."""


@memoised(8192)
def has_metavariables(label: Any) -> bool:
    """Does ``label`` mention a metavariable to bind (``ty(X)``; not ``?Ex.x``)? Cached."""
    if isinstance(label, L.Req) and isinstance(label.label, L.Exists):
        return False
    return has_meta(label)


def has_meta(label: Any) -> bool:
    match label:
        case L.Meta():
            return True
        case L.Ty(t):
            return _type_has_meta(t)
        case L.Fo(f):
            return isinstance(f, L.Meta)
        case L.Req(inner) | L.Not(inner):
            return has_meta(inner)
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
