"""Deprecated: the engine's old local TTR operations, now aliases of the real ones.

The DS engine runs on :mod:`ttr` (parse, relabel, substitute, merge, restrict) and on
:mod:`ds_grammar.formulas` (what DyLan does beyond general TTR). This module only keeps old
imports working (``bench/dialogue_parity.py``); import from those modules instead. It holds
no logic of its own: ``parse_formula`` is :func:`ttr.parse.parse` with syntax errors
reported as :class:`ValueError` (as the old reader did), ``alpha_equivalent`` is
:func:`ttr.relabel.alpha_equivalent`, ``beta_reduce`` is :func:`ds_grammar.formulas.apply`.

>>> print(beta_reduce(parse_formula("R^(R ++ [p==red(R.head):t])"), parse_formula("[x:e|head==x:e]")))
[x : e|head==x : e|p==red(x) : t]
"""

from __future__ import annotations

from ds_grammar.formulas import apply as beta_reduce
from ds_grammar.formulas import conjoin, evaluate, freshen, merge, remove_head
from ttr.errors import TTRError
from ttr.parse import parse
from ttr.relabel import alpha_equivalent
from ttr.types import Type

__all__ = [
    "FormulaSyntaxError",
    "alpha_equivalent",
    "beta_reduce",
    "conjoin",
    "evaluate",
    "freshen",
    "merge",
    "parse_formula",
    "remove_head",
]


class FormulaSyntaxError(ValueError):
    """A formula string that is not DyLan notation (the :class:`ttr.errors.TTRError`'s text)."""


def parse_formula(text: str) -> Type:
    """:func:`ttr.parse.parse`, raising :class:`FormulaSyntaxError` on malformed input."""
    try:
        return parse(text)
    except TTRError as e:
        raise FormulaSyntaxError(str(e)) from e
