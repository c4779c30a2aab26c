"""DyLan's action language as engine values: ``IF ... THEN ... ELSE ...`` over atomic actions.

An :class:`Action` is a named :class:`IfThenElse` (or a bare sequence of effects). Atomic
effects: :class:`Make`, :class:`Go`, :class:`Put`, :class:`Delete`, :class:`TTRPut`,
:class:`BetaReduce`, :class:`Conjoin`, :class:`Merge`, :class:`Abort`, :class:`DoNothing`,
:class:`AddAxiom`, :class:`Unreduce` and the no-op dialogue effects (``ground``,
``infer-sa``). The effects that are the same in a grammar file and in the engine are one
class (:mod:`ds_grammar.engine.effects`: ``Abort``, ``DoNothing``, ``BetaReduce``,
``AddAxiom``, ``Unreduce``; ``Put``, ``Delete``, ``TTRPut`` and ``Conjoin`` over the
engine's labels and formulas), re-exported here. DyLan text is read into these values by
:mod:`ds_grammar.grammar.readers`.

:mod:`ds_grammar.engine.interpreter` executes them (``Tree -> Tree | None``), checking
conditions with :mod:`ds_grammar.engine.conditions`; :class:`Env` is what they may read
beyond the tree.

>>> from ds_grammar.engine.interpreter import execute
>>> from ds_grammar.engine.tree import Tree
>>> from ds_grammar.grammar.readers import read_action, read_label
>>> intro = read_action(["IF ?ty(t)", "THEN make(\\\\/0)", "go(\\\\/0)", "put(?ty(e))", "ELSE abort"])
>>> t = execute(intro, Tree.axiom(read_label("?ty(t)")), Env())
>>> t.pointer, sorted(str(l) for l in t.pointed.labels)
('00', ['?ty(e)'])
>>> execute(intro, t, Env()) is None
True
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeAlias

import attrs

from ds_grammar.engine import labels as L
from ds_grammar.engine.effects import (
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
from ds_grammar.engine.modality import Modality
from ds_grammar.engine.tree import Tree
from ttr.types import Type

__all__ = [
    "Abort",
    "ActionSyntaxError",
    "AddAxiom",
    "BetaReduce",
    "Bindings",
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


# ------------------------------------------------------------------ environment


@attrs.frozen(cache_hash=True)
class Env:
    """What actions may read beyond the tree: the dialogue context.

    ``context`` holds earlier trees, oldest first: ``</\\C>`` reads the most recent
    complete one, or with ``context_as_is`` the last one whatever it is (DyLan's order:
    the parser puts there the one tree DyLan's context walk reaches); speakers are names
    or None.
    """

    speaker: str | None = "usr"
    prev_speaker: str | None = None
    addressee: str | None = None
    context: tuple[Tree, ...] = ()
    context_as_is: bool = False
