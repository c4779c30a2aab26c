"""Local TTR operations the DS engine needs, on :mod:`ttr.types` values.

A workaround module (see docs/dev/ds-notes.md): ``ttr/parse.py``, ``ttr/merge.py``,
``ttr/substitute.py`` and ``ttr/relabel.py`` were not in the tree when the engine was
written, so the engine carries DyLan-faithful versions of the few operations it needs:

- :func:`parse_formula` reads DyLan's formula notation (record types, lambda abstracts,
  ``++`` merges, ``||`` disjunctions, epsilon terms ``(iota, r.head, r)``);
- :func:`freshen` renames every label but ``head`` to fresh labels from a counter pool
  (DyLan ``freshenVars``: words never overwrite each other's labels);
- :func:`beta_reduce`, :func:`evaluate` (asymmetric merge, right side wins on ``head``),
  :func:`conjoin` (identifying the heads) and :func:`remove_head`;
- :func:`alpha_equivalent`: equality up to relabelling and field order.

>>> f = parse_formula("R^(R ++ [x==john:e|head==x:e])")
>>> print(f)
R^(R ++ [x==john : e|head==x : e])
>>> print(beta_reduce(f, parse_formula("[y:e|p==man(y):t]")))
[y : e|p==man(y) : t|x==john : e|head==x : e]
>>> alpha_equivalent(parse_formula("[x1:e|head==x1:e]"), parse_formula("[x7:e|head==x7:e]"))
True
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Mapping

from ttr.types import (
    Apply,
    BasicType,
    Const,
    Field,
    JoinType,
    Lambda,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Term,
    Top,
    Type,
    Var,
)

__all__ = [
    "FormulaSyntaxError",
    "alpha_equivalent",
    "beta_reduce",
    "conjoin",
    "evaluate",
    "freshen",
    "label_root",
    "labels_in",
    "merge",
    "parse_formula",
    "remove_head",
    "substitute_var",
]

HEAD = "head"
_BASIC = {"e", "t", "es", "cn", "Ind"}


class FormulaSyntaxError(ValueError):
    """A formula string that is not DyLan notation (message carries the column)."""


# ------------------------------------------------------------------ parsing

_TOKEN = re.compile(
    r"\s*(?:(?P<op>\+\+|\|\||==|\^|\[|\]|\(|\)|\||:|,|&&)|(?P<name>[A-Za-z0-9_.'$\-]+))"
)


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out: list[tuple[str, str, int]] = []
    pos = 0
    n = len(text)
    while pos < n:
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise FormulaSyntaxError(f"unexpected character {text[pos]!r} at column {pos + 1}")
        if m.group("op") is not None:
            out.append(("op", m.group("op"), m.start("op")))
        else:
            out.append(("name", m.group("name"), m.start("name")))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.toks = _tokens(text)
        self.i = 0

    def peek(self, k: int = 0) -> tuple[str, str, int] | None:
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else None

    def error(self, msg: str) -> FormulaSyntaxError:
        t = self.peek()
        col = t[2] + 1 if t else len(self.text) + 1
        return FormulaSyntaxError(f"{msg} at column {col} in {self.text!r}")

    def expect(self, value: str) -> None:
        t = self.peek()
        if t is None or t[1] != value:
            raise self.error(f"expected {value!r}")
        self.i += 1

    def at(self, value: str) -> bool:
        t = self.peek()
        return t is not None and t[0] == "op" and t[1] == value

    # formula := NAME '^' formula | '(' formula (++|'||'|&&) formula ')' | rectype | NAME
    def formula(self) -> Type:
        t = self.peek()
        if t is None:
            raise self.error("expected a formula")
        if t[0] == "name":
            nxt = self.peek(1)
            if nxt is not None and nxt[1] == "^":
                self.i += 2
                return Lambda(t[1], None, self.formula())
            self.i += 1
            if self.at("("):
                # a ptype used as a type: red(x)
                args = self.args()
                return PType(t[1], args)
            if t[1] in _BASIC:
                return BasicType(t[1])
            if t[1] == "Top":
                return Top()
            return Var(t[1])
        if self.at("["):
            return self.rectype()
        if self.at("("):
            self.i += 1
            left = self.formula()
            if self.at(")"):
                self.i += 1
                return left
            op = self.peek()
            if op is None or op[1] not in ("++", "||", "&&"):
                raise self.error("expected '++', '||' or ')'")
            self.i += 1
            right = self.formula()
            self.expect(")")
            if op[1] == "++":
                return MergeType(left, right)
            if op[1] == "||":
                return JoinType(left, right)
            return MeetType(left, right)
        raise self.error("expected a formula")

    def rectype(self) -> RecordType:
        self.expect("[")
        fields: list[Field] = []
        if self.at("]"):
            self.i += 1
            return RecordType(())
        while True:
            fields.append(self.field())
            if self.at("|"):
                self.i += 1
                continue
            self.expect("]")
            break
        return RecordType(tuple(fields))

    def field(self) -> Field:
        t = self.peek()
        if t is None or t[0] != "name":
            raise self.error("expected a label")
        self.i += 1
        label = t[1]
        if self.at("=="):
            self.i += 1
            value = self.term()
            self.expect(":")
            typ = self.formula()
            if isinstance(value, Apply) and value.functor and typ == BasicType("t"):
                return Field(label, PType(value.functor, value.args))
            return Field(label, Singleton(typ, value))
        self.expect(":")
        return Field(label, self.formula())

    def args(self) -> tuple[Term, ...]:
        self.expect("(")
        out: list[Term] = []
        if self.at(")"):
            self.i += 1
            return ()
        while True:
            out.append(self.term())
            if self.at(","):
                self.i += 1
                continue
            self.expect(")")
            return tuple(out)

    def term(self) -> Term:
        t = self.peek()
        if t is None:
            raise self.error("expected a term")
        if t[0] == "op" and t[1] == "(":
            return Apply("", self.args())
        if t[0] != "name":
            raise self.error("expected a term")
        self.i += 1
        if self.at("("):
            return Apply(t[1], self.args())
        if "." in t[1]:
            return Path(tuple(t[1].split(".")))
        return Const(t[1])


def _resolve(t: Type, scope: frozenset[str]) -> Type:
    """Turn constants naming a field label or lambda variable in scope into paths."""
    match t:
        case RecordType():
            inner = scope | {f.label for f in t.fields}
            return RecordType(tuple(Field(f.label, _resolve(f.type, inner)) for f in t.fields))
        case Singleton(base, value):
            return Singleton(_resolve(base, scope), _resolve_term(value, scope))
        case PType(pred, args):
            return PType(pred, tuple(_resolve_term(a, scope) for a in args))
        case Lambda(var, dom, body):
            return Lambda(var, dom, _resolve(body, scope | {var}))
        case MergeType(l, r):
            return MergeType(_resolve(l, scope), _resolve(r, scope))
        case JoinType(l, r):
            return JoinType(_resolve(l, scope), _resolve(r, scope))
        case MeetType(l, r):
            return MeetType(_resolve(l, scope), _resolve(r, scope))
        case _:
            return t


def _resolve_term(term: Term, scope: frozenset[str]) -> Term:
    match term:
        case Const(name):
            return Path((name,)) if name in scope or name == "head" else term
        case Apply(f, args):
            return Apply(f, tuple(_resolve_term(a, scope) for a in args))
        case _:
            return term


def parse_formula(text: str) -> Type:
    """Read a DyLan formula: ``[x==john:e|head==x:e]``, ``R^(R ++ [...])``, ``(A || B)``.

    A bare name that is a label of an enclosing record type (or a lambda variable)
    becomes a :class:`Path`; any other name is a :class:`Const`.

    >>> print(parse_formula("[x==this:e|head==x:e|p==red(x):t]"))
    [x==this : e|head==x : e|p==red(x) : t]
    """
    p = _Parser(text)
    f = p.formula()
    if p.peek() is not None:
        raise p.error("unexpected trailing input")
    return _resolve(f, frozenset())


# ------------------------------------------------------------------ labels


def label_root(label: str) -> str:
    """``x12 -> x``, ``pred1 -> pred``, ``p -> p``."""
    return label.rstrip("0123456789") or label


def labels_in(t: Type) -> set[str]:
    """Every field label occurring anywhere in ``t``."""
    out: set[str] = set()

    def walk(x: Type) -> None:
        match x:
            case RecordType():
                for f in x.fields:
                    out.add(f.label)
                    walk(f.type)
            case Singleton(base, _):
                walk(base)
            case Lambda(_, _, body):
                walk(body)
            case MergeType(l, r) | JoinType(l, r) | MeetType(l, r):
                walk(l)
                walk(r)
            case _:
                pass

    walk(t)
    return out


def _rename_term(term: Term, m: Mapping[str, str]) -> Term:
    match term:
        case Path(labels):
            h = labels[0]
            return Path((m[h],) + labels[1:]) if h in m else term
        case Apply(f, args):
            return Apply(f, tuple(_rename_term(a, m) for a in args))
        case _:
            return term


def _rename(t: Type, m: Mapping[str, str]) -> Type:
    match t:
        case RecordType():
            return RecordType(
                tuple(Field(m.get(f.label, f.label), _rename(f.type, m)) for f in t.fields)
            )
        case Singleton(base, value):
            return Singleton(base, _rename_term(value, m))
        case PType(pred, args):
            return PType(pred, tuple(_rename_term(a, m) for a in args))
        case Lambda(var, dom, body):
            return Lambda(var, dom, _rename(body, m))
        case MergeType(l, r):
            return MergeType(_rename(l, m), _rename(r, m))
        case JoinType(l, r):
            return JoinType(_rename(l, m), _rename(r, m))
        case MeetType(l, r):
            return MeetType(_rename(l, m), _rename(r, m))
        case _:
            return t


def freshen(t: Type, fresh: Callable[[str], str]) -> Type:
    """Rename every field label except ``head`` with ``fresh(root)`` (DyLan freshenVars).

    >>> n = iter(range(5, 99))
    >>> print(freshen(parse_formula("[x:e|head==x:e|p==red(x):t]"), lambda r: f"{r}{next(n)}"))
    [x5 : e|head==x5 : e|p6==red(x5) : t]
    """
    mapping: dict[str, str] = {}
    for lab in _labels_ordered(t):
        if lab != HEAD and lab not in mapping:
            mapping[lab] = fresh(label_root(lab))
    return _rename(t, mapping)


def _labels_ordered(t: Type) -> list[str]:
    out: list[str] = []

    def walk(x: Type) -> None:
        match x:
            case RecordType():
                for f in x.fields:
                    out.append(f.label)
                    walk(f.type)
            case Lambda(_, _, body):
                walk(body)
            case MergeType(l, r) | JoinType(l, r) | MeetType(l, r):
                walk(l)
                walk(r)
            case _:
                pass

    walk(t)
    return out


# ------------------------------------------------------------------ substitution


def _subst_term(term: Term, var: str, arg: Type) -> Term:
    match term:
        case Path(labels) if labels[0] == var:
            if len(labels) == 1:
                return term
            return _project(arg, labels[1:], term)
        case Apply(f, args):
            return Apply(f, tuple(_subst_term(a, var, arg) for a in args))
        case _:
            return term


def _project(arg: Type, rest: tuple[str, ...], original: Path) -> Term:
    """The term ``R.l`` denotes once ``R`` is the record type ``arg`` (merged in)."""
    if isinstance(arg, RecordType):
        ft = arg.get(rest[0])
        if ft is None:
            return Path(rest)
        if len(rest) == 1 and isinstance(ft, Singleton) and isinstance(ft.value, Path):
            return ft.value
        return Path(rest)
    if isinstance(arg, JoinType):
        return _project(arg.left, rest, original)
    return original


def substitute_var(t: Type, var: str, arg: Type) -> Type:
    """Replace the record variable ``var`` by ``arg`` (and ``var.l`` by what ``l`` is)."""
    match t:
        case Var(name):
            return arg if name == var else t
        case RecordType():
            return RecordType(tuple(Field(f.label, substitute_var(f.type, var, arg)) for f in t.fields))
        case Singleton(base, value):
            return Singleton(substitute_var(base, var, arg), _subst_term(value, var, arg))
        case PType(pred, args):
            return PType(pred, tuple(_subst_term(a, var, arg) for a in args))
        case Lambda(v, dom, body):
            if v == var:
                return t
            return Lambda(v, dom, substitute_var(body, var, arg))
        case MergeType(l, r):
            return MergeType(substitute_var(l, var, arg), substitute_var(r, var, arg))
        case JoinType(l, r):
            return JoinType(substitute_var(l, var, arg), substitute_var(r, var, arg))
        case MeetType(l, r):
            return MeetType(substitute_var(l, var, arg), substitute_var(r, var, arg))
        case _:
            return t


def beta_reduce(functor: Type, arg: Type) -> Type:
    """Apply a lambda abstract to an argument and evaluate the merges that became concrete.

    A disjunctive argument (or functor) distributes: ``f(A || B) = f(A) || f(B)``.
    """
    if isinstance(arg, JoinType):
        return JoinType(beta_reduce(functor, arg.left), beta_reduce(functor, arg.right))
    if isinstance(functor, JoinType):
        return JoinType(beta_reduce(functor.left, arg), beta_reduce(functor.right, arg))
    if not isinstance(functor, Lambda):
        raise TypeError(f"cannot apply non-function {functor}")
    return evaluate(substitute_var(functor.body, functor.var, arg))


# ------------------------------------------------------------------ merge & conjoin


def _fresh_like(label: str, used: set[str]) -> str:
    root = label_root(label)
    n = 1
    while f"{root}{n}" in used:
        n += 1
    return f"{root}{n}"


def merge(left: RecordType, right: RecordType) -> RecordType:
    """DyLan's asymmetric merge ``left ++ right`` of two record types.

    Fields of both; on a shared label the right field wins for ``head`` and for equal
    types, and any other clashing right label is renamed fresh.
    """
    lidx = left.index
    rename: dict[str, str] = {}
    used = set(lidx) | set(right.index)
    for f in right.fields:
        if f.label in lidx and f.label != HEAD and lidx[f.label] != f.type:
            new = _fresh_like(f.label, used)
            used.add(new)
            rename[f.label] = new
    if rename:
        right = _rename(right, rename)  # type: ignore[assignment]
        assert isinstance(right, RecordType)
    # a right proposition identical to one on the left is the same field (DyLan keeps one)
    lprops = {f.type: f.label for f in left.fields if isinstance(f.type, PType)}
    same = {f.label: lprops[f.type] for f in right.fields
            if isinstance(f.type, PType) and f.type in lprops and f.label != lprops[f.type]
            and f.label not in lidx}
    if same:
        kept = RecordType(tuple(f for f in right.fields if f.label not in same))
        right = _rename(kept, same)  # type: ignore[assignment]
        assert isinstance(right, RecordType)
    ridx = right.index
    fields = [f for f in left.fields if f.label not in ridx]
    fields.extend(right.fields)
    return _dedup_props(_deref_head(RecordType(tuple(fields))))


def _dedup_props(rt: RecordType) -> RecordType:
    """Keep one of several fields holding the same proposition (renaming references)."""
    first: dict[Type, str] = {}
    same: dict[str, str] = {}
    for f in rt.fields:
        if isinstance(f.type, PType) and f.label != HEAD:
            if f.type in first:
                same[f.label] = first[f.type]
            else:
                first[f.type] = f.label
    if not same:
        return rt
    kept = RecordType(tuple(f for f in rt.fields if f.label not in same))
    out = _rename(kept, same)
    assert isinstance(out, RecordType)
    return out


def _deref_head(rt: RecordType) -> RecordType:
    h = rt.get(HEAD)
    if not (isinstance(h, Singleton) and isinstance(h.value, Path)):
        return rt
    target = h.value
    if target.labels == (HEAD,):
        return rt
    m: dict[str, Term] = {HEAD: target}
    changed = False
    out = []
    for f in rt.fields:
        if f.label == HEAD:
            out.append(f)
            continue
        nt = _replace_path_type(f.type, m)
        changed = changed or nt is not f.type
        out.append(Field(f.label, nt))
    return RecordType(tuple(out)) if changed else rt


def _replace_path_term(term: Term, m: Mapping[str, Term]) -> Term:
    match term:
        case Path(labels) if len(labels) == 1 and labels[0] in m:
            return m[labels[0]]
        case Apply(f, args):
            new = tuple(_replace_path_term(a, m) for a in args)
            return term if new == args else Apply(f, new)
        case _:
            return term


def _replace_path_type(t: Type, m: Mapping[str, Term]) -> Type:
    match t:
        case Singleton(base, value):
            nv = _replace_path_term(value, m)
            return t if nv is value else Singleton(base, nv)
        case PType(pred, args):
            new = tuple(_replace_path_term(a, m) for a in args)
            return t if new == args else PType(pred, new)
        case _:
            return t


def evaluate(t: Type) -> Type:
    """Evaluate every merge whose two sides are (now) record types, bottom-up."""
    match t:
        case MergeType(l, r):
            el, er = evaluate(l), evaluate(r)
            if isinstance(el, RecordType) and isinstance(er, RecordType):
                return merge(el, er)
            if isinstance(el, JoinType):
                return JoinType(evaluate(MergeType(el.left, er)), evaluate(MergeType(el.right, er)))
            if isinstance(er, JoinType):
                return JoinType(evaluate(MergeType(el, er.left)), evaluate(MergeType(el, er.right)))
            return MergeType(el, er)
        case RecordType():
            new = tuple(Field(f.label, evaluate(f.type)) for f in t.fields)
            return _deref_head(RecordType(new))
        case Lambda(v, dom, body):
            return Lambda(v, dom, evaluate(body))
        case JoinType(l, r):
            return JoinType(evaluate(l), evaluate(r))
        case _:
            return t


def conjoin(left: Type, right: Type) -> Type:
    """DyLan's conjunction of two semantic contents, identifying their heads.

    The right side's ``head`` is dropped and what it referred to becomes the left
    side's head; when the left has no head, the right's head stays.

    >>> print(conjoin(parse_formula("[pred1:cn|head==pred1:cn]"),
    ...               parse_formula("[head:cn|p==shape(head):t]")))
    [pred1 : cn|head==pred1 : cn|p==shape(pred1) : t]
    """
    if isinstance(left, JoinType):
        return JoinType(conjoin(left.left, right), conjoin(left.right, right))
    if isinstance(left, Lambda):
        # conjoin inside the abstract: R^(X ++ body) (DyLan's lambda conjunction)
        return Lambda(left.var, left.domain, conjoin(left.body, right))
    if isinstance(left, MergeType):
        return MergeType(right, left)
    if isinstance(right, JoinType):
        return JoinType(conjoin(left, right.left), conjoin(left, right.right))
    if not isinstance(left, RecordType) or not isinstance(right, RecordType):
        if isinstance(left, RecordType) and not left.fields:
            return right
        if isinstance(right, RecordType) and not right.fields:
            return left
        return left
    lh = left.get(HEAD)
    rh = right.get(HEAD)
    if lh is not None and rh is not None:
        target: Term
        if isinstance(lh, Singleton) and isinstance(lh.value, Path):
            target = lh.value
        else:
            target = Path((HEAD,))
        # the right's head (and every reference to it) becomes the left's head
        rfields = []
        for f in right.fields:
            if f.label == HEAD:
                continue
            rfields.append(Field(f.label, _replace_path_type(f.type, {HEAD: target})))
        if isinstance(rh, Singleton) and isinstance(rh.value, Path):
            pass  # a manifest right head stays a separate field
        right = RecordType(tuple(rfields))
        return merge(left, right)
    if lh is None and rh is not None:
        # left's references to head denote the right's head
        hv: Term = rh.value if isinstance(rh, Singleton) and isinstance(rh.value, Path) else Path((HEAD,))
        left = RecordType(tuple(Field(f.label, _replace_path_type(f.type, {HEAD: hv})) for f in left.fields))
    return merge(left, right)


def remove_head(t: Type) -> Type:
    """The record type without its ``head`` field (references to it dereferenced)."""
    if isinstance(t, JoinType):
        return JoinType(remove_head(t.left), remove_head(t.right))
    if not isinstance(t, RecordType):
        return t
    t = _deref_head(t)
    return RecordType(tuple(f for f in t.fields if f.label != HEAD))


# ------------------------------------------------------------------ alpha-equivalence


def _flat(t: Type) -> list[Type]:
    if isinstance(t, JoinType):
        return _flat(t.left) + _flat(t.right)
    return [t]


def _term_shape(term: Term, m: Mapping[str, str] | None) -> object:
    match term:
        case Path(labels):
            h = labels[0]
            if m is None:
                return ("P", len(labels)) if h != HEAD else ("P", labels)
            return ("P", (m.get(h, "?" + h),) + labels[1:])
        case Const(name):
            return ("C", name)
        case Apply(f, args):
            return ("A", f, tuple(_term_shape(a, m) for a in args))
        case _:
            return ("?", str(term))


def _type_shape(t: Type, m: Mapping[str, str] | None) -> object:
    match t:
        case Singleton(base, value):
            return ("S", str(base), _term_shape(value, m))
        case PType(pred, args):
            return ("T", pred, tuple(_term_shape(a, m) for a in args))
        case RecordType():
            return ("R", str(t))
        case _:
            return ("X", str(t))


def _rec_alpha(a: RecordType, b: RecordType) -> bool:
    if len(a.fields) != len(b.fields):
        return False
    afs = list(a.fields)
    bfs = list(b.fields)
    # candidate partners by label-free shape
    cands: dict[int, list[int]] = {}
    for i, f in enumerate(afs):
        s = _type_shape(f.type, None)
        cands[i] = [
            j
            for j, g in enumerate(bfs)
            if _type_shape(g.type, None) == s and ((f.label == HEAD) == (g.label == HEAD))
            and label_root(f.label) == label_root(g.label)
        ]
        if not cands[i]:
            return False
    order = sorted(range(len(afs)), key=lambda i: len(cands[i]))
    mapping: dict[str, str] = {}
    used: set[int] = set()

    def consistent() -> bool:
        for i, f in enumerate(afs):
            if f.label not in mapping:
                continue
            j = next(k for k, g in enumerate(bfs) if g.label == mapping[f.label])
            # only decided once every label it mentions is mapped
            if _type_shape(f.type, mapping) != _type_shape(
                bfs[j].type, _identity_on(bfs)
            ) and _mentions_mapped(f.type, mapping):
                return False
        return True

    def go(k: int) -> bool:
        if k == len(order):
            return all(
                _type_shape(f.type, mapping)
                == _type_shape(next(g for g in bfs if g.label == mapping[f.label]).type, _identity_on(bfs))
                for f in afs
            )
        i = order[k]
        for j in cands[i]:
            if j in used:
                continue
            lab_b = bfs[j].label
            if afs[i].label in mapping:
                continue
            if lab_b in mapping.values():
                continue
            mapping[afs[i].label] = lab_b
            used.add(j)
            if consistent() and go(k + 1):
                return True
            del mapping[afs[i].label]
            used.discard(j)
        return False

    return go(0)


def _identity_on(fields: list[Field]) -> dict[str, str]:
    return {f.label: f.label for f in fields}


def _term_labels(term: Term) -> Iterator[str]:
    match term:
        case Path(labels):
            yield labels[0]
        case Apply(_, args):
            for a in args:
                yield from _term_labels(a)
        case _:
            return


def _mentions_mapped(t: Type, mapping: Mapping[str, str]) -> bool:
    match t:
        case Singleton(_, value):
            return all(lab in mapping for lab in _term_labels(value))
        case PType(_, args):
            return all(lab in mapping for a in args for lab in _term_labels(a))
        case _:
            return True


def alpha_equivalent(a: Type, b: Type) -> bool:
    """Equal up to a bijective renaming of labels (same roots) and field order.

    Disjunctions compare as multisets of their disjuncts.
    """
    fa, fb = _flat(a), _flat(b)
    if len(fa) != len(fb):
        return False
    if len(fa) > 1:
        left = list(fb)
        for x in fa:
            for k, y in enumerate(left):
                if alpha_equivalent(x, y):
                    del left[k]
                    break
            else:
                return False
        return True
    x, y = fa[0], fb[0]
    if isinstance(x, RecordType) and isinstance(y, RecordType):
        return _rec_alpha(x, y)
    return x == y

