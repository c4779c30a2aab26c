"""Node labels of DS trees and the label language of DyLan action conditions.

Decorations a node carries: :class:`Ty` (``ty(e>t)``), :class:`Fo` (a TTR formula),
:class:`Req` (``?ty(e)``, ``?Ex.fo(x)``, ``?Ex.tn(x)``, ``?+eval``), :class:`Feature`
(``+Q``, ``+eoc``, ``!`` the bottom restriction) and :class:`Pred` (``person(s3)``,
``class(obj)``). Conditions add :class:`Not` (``¬``), :class:`Modal` (``<\\/0>L``),
:class:`Or` / :class:`And`, the existentials :class:`Exists` (``Ex.x``, ``Ex.fo(x)``,
``Ex.tn(x)``, ``Ex.?x``), :class:`Complete`, :class:`Subsumes`, :class:`Equals`,
``Speaker(X)`` and friends (as :class:`Pred` read against the context) and metavariables
:class:`Meta` (``X``, ``Y``: bound by matching, one binding per successful match).

DS types are strings for basic types (``e``, ``t``, ``es``, ``cn``), :class:`Fn` for
``a>b`` and :class:`Meta` for a type metavariable.

>>> parse_label("¬<\\\\/1>Ex.x")
Not(label=Modal(modality=Modality(ops=(Op(up=False, path='1'),)), label=Exists(what='x')))
>>> parse_label("?ty(e>(e>t))")
Req(label=Ty(type=Fn(arg='e', res=Fn(arg='e', res='t'))))
>>> str(parse_label("?ty(e>(e>t))"))
'?ty(e>(e>t))'
"""

from __future__ import annotations

import re
from typing import TypeAlias

import attrs

from ds_grammar.modality import Modality
from ttr.errors import TTRError
from ttr.parse import parse as parse_formula
from ttr.types import Type

__all__ = [
    "BOTTOM_LABEL",
    "And",
    "Complete",
    "DSType",
    "Equals",
    "Exists",
    "Feature",
    "Fn",
    "Fo",
    "Label",
    "LabelSyntaxError",
    "Meta",
    "MetaModal",
    "Modal",
    "Not",
    "Or",
    "Pred",
    "Req",
    "Subsumes",
    "Ty",
    "is_meta_name",
    "parse_dstype",
    "parse_label",
]


class LabelSyntaxError(ValueError):
    """A label string DyLan's label language cannot read."""


@attrs.frozen(cache_hash=True)
class Meta:
    """A metavariable (``X``, ``Y``, ``V``): bound to a value by the first match."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen(cache_hash=True)
class Fn:
    """The DS function type ``arg>res``."""

    arg: DSType
    res: DSType

    def __str__(self) -> str:
        a = str(self.arg)
        if isinstance(self.arg, Fn):
            a = f"({a})"
        r = str(self.res)
        if isinstance(self.res, Fn):
            r = f"({r})"
        return f"{a}>{r}"


DSType: TypeAlias = str | Fn | Meta


@attrs.frozen(cache_hash=True)
class Ty:
    type: DSType

    def __str__(self) -> str:
        return f"ty({self.type})"


@attrs.frozen(cache_hash=True)
class Fo:
    """A formula decoration; ``formula`` is a TTR type or a formula metavariable."""

    formula: Type | Meta

    def __str__(self) -> str:
        return f"fo({self.formula})"


@attrs.frozen(cache_hash=True)
class Req:
    """A requirement ``?L``."""

    label: Label

    def __str__(self) -> str:
        return f"?{self.label}"


@attrs.frozen(cache_hash=True)
class Feature:
    """A feature label: ``+Q``, ``+eval``, ``+indef``, or ``!`` (the bottom restriction)."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen(cache_hash=True)
class Pred:
    """A predicate label ``f(a1, ..)``: ``person(s3)``, ``class(obj)``, ``tn(0)``, ``Speaker(X)``."""

    functor: str
    args: tuple[str | Meta, ...]

    def __str__(self) -> str:
        return f"{self.functor}({', '.join(str(a) for a in self.args)})"


@attrs.frozen(cache_hash=True)
class Exists:
    """``Ex.x`` (the node exists), ``Ex.fo(x)``, ``Ex.tn(x)`` (fixed address), ``Ex.?x``."""

    what: str  # 'x' | 'fo' | 'tn' | '?'

    def __str__(self) -> str:
        return {"x": "Ex.x", "fo": "Ex.fo(x)", "tn": "Ex.tn(x)", "?": "Ex.?x"}[self.what]


@attrs.frozen(cache_hash=True)
class Not:
    label: Label

    def __str__(self) -> str:
        return f"¬{self.label}"


@attrs.frozen(cache_hash=True)
class Modal:
    """``<modality>label``: the label holds at some node the modality leads to."""

    modality: Modality
    label: Label

    def __str__(self) -> str:
        return f"{self.modality}{self.label}"


@attrs.frozen(cache_hash=True)
class MetaModal:
    """``<Y>label``: some node where ``label`` holds; ``Y`` is bound to the path there."""

    meta: Meta
    label: Label

    def __str__(self) -> str:
        return f"<{self.meta}>{self.label}"


@attrs.frozen(cache_hash=True)
class Or:
    options: tuple[Label, ...]

    def __str__(self) -> str:
        return "(" + " || ".join(str(o) for o in self.options) + ")"


@attrs.frozen(cache_hash=True)
class And:
    parts: tuple[Label, ...]

    def __str__(self) -> str:
        return "(" + " & ".join(str(o) for o in self.parts) + ")"


@attrs.frozen(cache_hash=True)
class Complete:
    """``complete``: the whole tree has no outstanding requirement."""

    def __str__(self) -> str:
        return "complete"


@attrs.frozen(cache_hash=True)
class Subsumes:
    """``subsumes(Y)``: the pointed node's decorations are compatible with node ``Y``'s."""

    meta: Meta

    def __str__(self) -> str:
        return f"subsumes({self.meta})"


@attrs.frozen(cache_hash=True)
class Equals:
    """``X=Y``: two bound metavariables hold the same value."""

    left: Meta
    right: Meta

    def __str__(self) -> str:
        return f"{self.left}={self.right}"


Label: TypeAlias = (
    Ty | Fo | Req | Feature | Pred | Exists | Not | Modal | MetaModal | Or | And | Complete
    | Subsumes | Equals | Meta
)

BOTTOM_LABEL = Feature("!")

_META = re.compile(r"^[A-Z][0-9]*$")


def is_meta_name(s: str) -> bool:
    """Rule metavariables are one capital letter, optionally numbered (``X``, ``Y1``)."""
    return bool(_META.match(s))


def parse_dstype(text: str) -> DSType:
    """``e``, ``e>t``, ``e>(e>t)``, ``cn>(e>t)``, ``Y>X`` (right associative).

    >>> str(parse_dstype("e>e>t")), str(parse_dstype("(e>t)>t"))
    ('e>(e>t)', '(e>t)>t')
    """
    s = text.strip()
    parts = _split_top(s, ">")
    if len(parts) == 1:
        p = parts[0].strip()
        if p.startswith("(") and p.endswith(")") and _balanced_outer(p):
            return parse_dstype(p[1:-1])
        if not p or not re.match(r"^[A-Za-z][A-Za-z0-9_]*$", p):
            raise LabelSyntaxError(f"bad DS type {text!r}")
        return Meta(p) if is_meta_name(p) else p
    out = parse_dstype(parts[-1])
    for p in reversed(parts[:-1]):
        out = Fn(parse_dstype(p), out)
    return out


def _balanced_outer(s: str) -> bool:
    depth = 0
    for i, c in enumerate(s):
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
            if depth == 0 and i != len(s) - 1:
                return False
    return depth == 0


def _split_top(s: str, sep: str) -> list[str]:
    out = []
    depth = 0
    cur = 0
    i = 0
    n = len(s)
    while i < n:
        c = s[i]
        if c in "([<":
            if c == "<" and sep != ">" or c != "<":
                depth += 1
        elif c in ")]" or c == ">" and sep != ">" and depth > 0:
            depth -= 1
        if depth == 0 and s.startswith(sep, i):
            out.append(s[cur:i])
            i += len(sep)
            cur = i
            continue
        i += 1
    out.append(s[cur:])
    return out


def _split_conj(s: str, sep: str) -> list[str]:
    """Split at top-level ``sep`` (``||`` or ``&``), ignoring brackets."""
    out = []
    depth = 0
    cur = 0
    i = 0
    while i < len(s):
        c = s[i]
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
        if depth == 0 and s.startswith(sep, i) and not (sep == "&" and s.startswith("&&", i)):
            out.append(s[cur:i])
            i += len(sep)
            cur = i
            continue
        i += 1
    out.append(s[cur:])
    return out


_MODALITY = re.compile(r"^<((?:/\\|\\/)[01L*UC]?)*>|^<[A-Z][0-9]*>")


def parse_label(text: str) -> Label:
    """Read one DyLan label (a node decoration or a condition)."""
    s = text.strip()
    if not s:
        raise LabelSyntaxError("empty label")
    if s[0] == "¬" or s[0] == "~":
        return Not(parse_label(s[1:]))
    if s.startswith("<"):
        m = _MODALITY.match(s)
        if m is None:
            raise LabelSyntaxError(f"bad modality in {text!r}")
        inner = m.group(0)[1:-1]
        rest = s[m.end():]
        if not rest.strip():
            raise LabelSyntaxError(f"modality without a label in {text!r}")
        if is_meta_name(inner):
            return MetaModal(Meta(inner), parse_label(rest))
        return Modal(Modality.parse(m.group(0)), parse_label(rest))
    if s.startswith("(") and _balanced_outer(s):
        inner = s[1:-1]
        opts = _split_conj(inner, "||")
        if len(opts) > 1:
            return Or(tuple(parse_label(o) for o in opts))
        parts = _split_conj(inner, "&")
        if len(parts) > 1:
            return And(tuple(parse_label(p) for p in parts))
        return parse_label(inner)
    if s.startswith("?"):
        return Req(parse_label(s[1:]))
    if s == "Ex.x":
        return Exists("x")
    if s in ("Ex.fo(x)", "Ex.Fo(x)"):
        return Exists("fo")
    if s in ("Ex.tn(x)", "Ex.Tn(x)"):
        return Exists("tn")
    if s == "Ex.?x":
        return Exists("?")
    if s == "!":
        return BOTTOM_LABEL
    if s.startswith("+"):
        if not re.match(r"^\+[A-Za-z0-9_]+$", s):
            raise LabelSyntaxError(f"bad feature label {text!r}")
        return Feature(s)
    if s == "complete":
        return Complete()
    if is_meta_name(s):
        return Meta(s)
    m = re.match(r"^([A-Z][0-9]*)\s*=\s*([A-Z][0-9]*)$", s)
    if m:
        return Equals(Meta(m.group(1)), Meta(m.group(2)))
    m = re.match(r"^([A-Za-z_][A-Za-z0-9_\-]*)\((.*)\)$", s, re.DOTALL)
    if m is None:
        raise LabelSyntaxError(f"unknown label {text!r}")
    functor, arg = m.group(1), m.group(2).strip()
    low = functor.lower()
    if low == "ty":
        return Ty(parse_dstype(arg))
    if low == "fo":
        if is_meta_name(arg):
            return Fo(Meta(arg))
        try:
            return Fo(parse_formula(arg))
        except (ValueError, TTRError) as e:
            raise LabelSyntaxError(f"bad formula in {text!r}: {e}") from e
    if low == "subsumes":
        if not is_meta_name(arg):
            raise LabelSyntaxError(f"subsumes needs a metavariable: {text!r}")
        return Subsumes(Meta(arg))
    args = tuple(a.strip() for a in arg.split(",")) if arg else ()
    if any(not re.match(r"^[A-Za-z0-9_\-*]+$", a) for a in args):
        raise LabelSyntaxError(f"bad predicate arguments in {text!r}")
    name = functor if functor in _CONTEXT_PREDICATES else low
    return Pred(name, tuple(Meta(a) if is_meta_name(a) else a for a in args))


_CONTEXT_PREDICATES = frozenset({"Speaker", "PrevSpeaker", "Addressee", "Assert"})
