"""Labels of grammar files (what a node carries, and what ``IF`` lines check): the closed
union :data:`Label` (see :mod:`ds_grammar.grammar.syntax`)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Literal, TypeAlias

import attrs

from ds_grammar.engine.labels import bracketed
from ds_grammar.engine.modality import Modality
from ds_grammar.grammar.terms import (
    Argument,
    BoundVariable,
    DSType,
    Formula,
    MetaVariable,
)

__all__ = ["AddresseeLabel", "AssertionLabel", "BottomLabel", "CompleteTreeLabel", "ExistentialLabel", "FeatureLabel", "FormulaEqualityLabel", "FormulaLabel", "Label", "LabelConjunction", "LabelDisjunction", "ModalLabel", "ModalityTerm", "NegatedLabel", "PredicateLabel", "PrevSpeakerLabel", "Requirement", "SpeakerLabel", "SpeechActLabel", "SubsumesLabel", "SubtypeLabel", "TreeNodeLabel", "TypeLabel", "modality_text", "walk_labels"]


@attrs.frozen
class TypeLabel:
    """``ty(T)``: the node's DS type."""

    type: DSType

    def __str__(self) -> str:
        return f"ty({self.type})"


@attrs.frozen
class FormulaLabel:
    """``fo(F)`` (also written ``Fo(F)``): the node's content, a TTR formula."""

    formula: Formula

    def __str__(self) -> str:
        return f"fo({self.formula})"


@attrs.frozen
class TreeNodeLabel:
    """``tn(A)``: the node's address (``0``, ``0*``, ``01``), a metavariable or bound var."""

    address: str | MetaVariable | BoundVariable

    def __str__(self) -> str:
        return f"tn({self.address})"


@attrs.frozen
class FeatureLabel:
    """``+NAME``: a feature such as ``+Q``, ``+eval``, ``+BE``, ``+indef``, ``+eoc``."""

    name: str

    def __str__(self) -> str:
        return f"+{self.name}"


@attrs.frozen
class BottomLabel:
    """``!``: the bottom restriction (nothing may be built below this node)."""

    def __str__(self) -> str:
        return "!"


@attrs.frozen
class PredicateLabel:
    """A unary predicate label: ``person(s3)``, ``class(obj)``, ``tense(pres)``, ``accept(x)``.

    ``functor`` is normalised to DyLan's capitalised form (``Person``, ``Class``, ``Tense``,
    ``Accept``); the grammar files write either case.
    """

    functor: Literal["Person", "Class", "Tense", "Accept"]
    argument: Argument

    def __str__(self) -> str:
        return f"{self.functor}({self.argument})"


@attrs.frozen
class SpeakerLabel:
    """``Speaker(X)``: the current speaker (context label checked/bound by matching)."""

    argument: Formula

    def __str__(self) -> str:
        return f"Speaker({self.argument})"


@attrs.frozen
class PrevSpeakerLabel:
    """``PrevSpeaker(X)``: the speaker of the previous turn."""

    argument: Formula

    def __str__(self) -> str:
        return f"PrevSpeaker({self.argument})"


@attrs.frozen
class AddresseeLabel:
    """``Addressee(X)``: the current addressee."""

    argument: Formula

    def __str__(self) -> str:
        return f"Addressee({self.argument})"


@attrs.frozen
class AssertionLabel:
    """``Assert(X)``: the node's content is asserted by ``X``."""

    argument: Formula

    def __str__(self) -> str:
        return f"Assert({self.argument})"


@attrs.frozen
class SpeechActLabel:
    """``sa:NAME`` or ``sa:NAME(arg, slot:arg, ...)``: a speech act (DyLan's speech-act
    inference grammar puts these on the root).

    ``arguments`` pairs an optional slot name with a value (``Const`` or ``MetaVariable``):
    ``sa:info(colour:X,shape:Y)`` has ``(("colour", X), ("shape", Y))``; ``sa:ask(colour)``
    has ``((None, Const("colour")),)``.
    """

    act: str
    arguments: tuple[tuple[str | None, Argument], ...] = ()

    def __str__(self) -> str:
        if not self.arguments:
            return f"sa:{self.act}"
        parts = [f"{k}:{v}" if k is not None else str(v) for k, v in self.arguments]
        return f"sa:{self.act}({','.join(parts)})"


@attrs.frozen
class CompleteTreeLabel:
    """``complete``: the whole tree is complete (no outstanding requirements)."""

    def __str__(self) -> str:
        return "complete"


@attrs.frozen
class FormulaEqualityLabel:
    """``X=Y``: the two (bound) formulas are equal."""

    left: Formula
    right: Formula

    def __str__(self) -> str:
        return f"{self.left}={self.right}"


@attrs.frozen
class SubsumesLabel:
    """``subsumes(Y)``: the current node's address subsumes the node reached by ``Y``."""

    target: ModalityTerm

    def __str__(self) -> str:
        t = self.target
        return f"subsumes({t if isinstance(t, MetaVariable) else modality_text(t)})"


@attrs.frozen
class SubtypeLabel:
    """``W << [x:e|...]``: the formula bound to ``W`` is a subtype of the record type."""

    left: Formula
    right: Formula

    def __str__(self) -> str:
        return f"{self.left} << {self.right}"


@attrs.frozen
class Requirement:
    """``?L``: the node requires label ``L`` (``?ty(e)``, ``?Ex.fo(x)``, ``?+eval``, ``?X``)."""

    label: Label

    def __str__(self) -> str:
        return f"?{self.label}"


@attrs.frozen
class ExistentialLabel:
    """``Ex.L``: some value of ``variable`` makes ``L`` hold.

    ``Ex.x`` is ``ExistentialLabel("x", BoundVariable("x"))`` (the node exists / has some
    label), ``Ex.?x`` has some requirement, ``Ex.fo(x)`` has some formula, ``Ex.tn(x)``
    has some address.
    """

    variable: str
    label: Label

    def __str__(self) -> str:
        return f"E{self.variable}.{self.label}"


ModalityTerm: TypeAlias = "Modality | MetaVariable"


def modality_text(m: ModalityTerm) -> str:
    return str(m) if isinstance(m, Modality) else f"<{m}>"


@attrs.frozen
class ModalLabel:
    """``<M>L`` (``universal=False``) or ``[M]L`` (``universal=True``).

    ``modality`` is a :class:`ds_grammar.engine.modality.Modality` (``<\\/0>``, ``</\\1\\/0>``,
    ``</\\C>``, ``</\\>``) or a :class:`MetaVariable` (``<Y>+Q``) bound by matching to the
    path of a node where the label holds.
    """

    modality: ModalityTerm
    label: Label
    universal: bool = False

    def __str__(self) -> str:
        inner = modality_text(self.modality)
        if self.universal:
            inner = "[" + inner[1:-1] + "]"
        return f"{inner}{self.label}"


@attrs.frozen
class NegatedLabel:
    """``¬L``."""

    label: Label

    def __str__(self) -> str:
        return f"¬{self.label}"


@attrs.frozen
class LabelConjunction:
    """``(A & B & ...)``: all hold at the node (used under modalities)."""

    labels: tuple[Label, ...]

    def __str__(self) -> str:
        return bracketed(" & ", self.labels)


@attrs.frozen
class LabelDisjunction:
    """``(A || B || ...)``: at least one holds (first success binds metavariables)."""

    labels: tuple[Label, ...]

    def __str__(self) -> str:
        return bracketed(" || ", self.labels)


Label: TypeAlias = (
    "TypeLabel | FormulaLabel | TreeNodeLabel | FeatureLabel | BottomLabel | PredicateLabel"
    " | SpeakerLabel | PrevSpeakerLabel | AddresseeLabel | AssertionLabel | SpeechActLabel"
    " | CompleteTreeLabel"
    " | FormulaEqualityLabel | SubsumesLabel | SubtypeLabel | Requirement | ExistentialLabel"
    " | ModalLabel | NegatedLabel | LabelConjunction | LabelDisjunction"
    " | MetaVariable | BoundVariable"
)


def walk_labels(label: Label) -> Iterator[Label]:
    """``label`` and every label inside it (preorder)."""
    yield label
    match label:
        case Requirement(inner) | ExistentialLabel(_, inner) | NegatedLabel(inner):
            yield from walk_labels(inner)
        case ModalLabel(_, inner, _):
            yield from walk_labels(inner)
        case LabelConjunction(labels) | LabelDisjunction(labels):
            for x in labels:
                yield from walk_labels(x)
        case _:
            pass
