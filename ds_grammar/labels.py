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
from ds_grammar.syntax import _arrow_text, _bracketed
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
        return _arrow_text(self.arg, self.res, Fn)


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
        return _bracketed(" || ", self.options)


@attrs.frozen(cache_hash=True)
class And:
    parts: tuple[Label, ...]

    def __str__(self) -> str:
        return _bracketed(" & ", self.parts)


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
    label = parse_label(f"ty({text})")
    if not isinstance(label, Ty):
        raise LabelSyntaxError(f"bad DS type {text!r}")
    return label.type


def parse_label(text: str) -> Label:
    """Read one DyLan label (a node decoration or a condition).

    The grammar loader reads it (:func:`ds_grammar.loader.parse_label`, the one reader of
    DyLan notation) and :func:`ds_grammar.compile.engine_label` gives the engine's value;
    any problem is a :class:`LabelSyntaxError`.
    """
    from ds_grammar.compile import engine_label
    from ds_grammar.errors import GrammarError
    from ds_grammar.loader import parse_label as read_label

    try:
        return engine_label(read_label(text))
    except GrammarError as e:
        raise LabelSyntaxError(str(e)) from e
