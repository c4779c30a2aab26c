"""The atomic actions that read the same in a grammar file and in the engine.

``abort``, ``do_nothing``, ``beta-reduce``, ``addaxiom`` and ``unreduce`` carry nothing;
``put``, ``delete``, ``ttrput`` and ``conjoin`` are generic over what they carry: a grammar
file's label or formula syntax (:mod:`ds_grammar.grammar.syntax`) or the engine's label or
formula value (:mod:`ds_grammar.engine.labels`, ``ttr`` types). One class serves both, so
compiling a grammar keeps the class and swaps the contents.

>>> str(Put("?ty(e)")), str(Abort())
('put(?ty(e))', 'abort')
"""

from __future__ import annotations

from typing import Generic, TypeVar

import attrs

__all__ = ["Abort", "AddAxiom", "BetaReduce", "Conjoin", "Delete", "DoNothing", "Put", "TTRPut",
           "Unreduce"]

LabelT = TypeVar("LabelT")
FormulaT = TypeVar("FormulaT")


@attrs.frozen
class Put(Generic[LabelT]):
    """``put(L)``: add a label at the pointed node."""

    label: LabelT

    def __str__(self) -> str:
        return f"put({self.label})"


@attrs.frozen
class Delete(Generic[LabelT]):
    """``delete(L)``: remove a label from the pointed node."""

    label: LabelT

    def __str__(self) -> str:
        return f"delete({self.label})"


@attrs.frozen
class TTRPut(Generic[FormulaT]):
    """``ttrput(F)``: put ``fo(F)`` with F's labels made fresh from the context's pools
    (nothing when the node already has a formula)."""

    formula: FormulaT

    def __str__(self) -> str:
        return f"ttrput({self.formula})"


@attrs.frozen
class Abort:
    """``abort``: the action fails."""

    def __str__(self) -> str:
        return "abort"


@attrs.frozen
class DoNothing:
    """``do_nothing``: succeed without change."""

    def __str__(self) -> str:
        return "do_nothing"


@attrs.frozen
class BetaReduce:
    """``beta-reduce``: functor daughter applied to argument daughter (elimination)."""

    def __str__(self) -> str:
        return "beta-reduce"


@attrs.frozen
class Conjoin(Generic[FormulaT]):
    """``conjoin(X)``: conjoin formula ``X`` into the pointed node's formula (LINK eval)."""

    formula: FormulaT

    def __str__(self) -> str:
        return f"conjoin({self.formula})"


@attrs.frozen
class AddAxiom:
    """``addaxiom``: start a new clause (turn-taking, ``trp``): the tree is put into
    context and a fresh axiom replaces it."""

    def __str__(self) -> str:
        return "addaxiom"


@attrs.frozen
class Unreduce:
    """``unreduce``: undo beta-reduction above the pointed node (late merge): the types
    above the pointer turn back into requirements, their formulas dropped."""

    def __str__(self) -> str:
        return "unreduce"
