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

DyLan text is read into these values by :func:`ds_grammar.grammar.readers.read_label`.

>>> str(Req(Ty(Fn("e", Fn("e", "t")))))
'?ty(e>(e>t))'
>>> str(Not(Modal(Modality.parse("\\\\/1"), Exists("x"))))
'¬<\\\\/1>Ex.x'
"""

from __future__ import annotations

import re
from typing import TypeAlias

import attrs

from ds_grammar.engine.modality import Modality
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
    "arrow_text",
    "bracketed",
]


def arrow_text(argument: object, result: object, function_class: type) -> str:
    """``a>b``, a side that is itself a function type (a ``function_class``) in brackets
    (shared by the engine's :class:`Fn` and the grammar syntax's ``FunctionDSType``)."""
    return ">".join(
        f"({side})" if isinstance(side, function_class) else str(side) for side in (argument, result)
    )


def bracketed(separator: str, items: tuple[object, ...]) -> str:
    """``(a & b)``: the items joined by ``separator``, in brackets."""
    return "(" + separator.join(str(x) for x in items) + ")"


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
        return arrow_text(self.arg, self.res, Fn)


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
        return bracketed(" || ", self.options)


@attrs.frozen(cache_hash=True)
class And:
    parts: tuple[Label, ...]

    def __str__(self) -> str:
        return bracketed(" & ", self.parts)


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

