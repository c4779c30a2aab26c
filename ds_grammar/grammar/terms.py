"""The terms of grammar files: source positions, metavariables and bound variables,
constants, DS types and TTR formulas (kept as written, parsed on first use)."""

from __future__ import annotations

from typing import Any, TypeAlias

import attrs

from ds_grammar.engine.labels import arrow_text
from ds_grammar.errors import GrammarError
from ttr.errors import TTRError
from ttr.memo import memoised
from ttr.parse import parse as parse_ttr

__all__ = ["Argument", "BasicDSType", "BoundVariable", "Const", "DSType", "Formula",
           "FunctionDSType", "Location", "MetaVariable", "TTRFormula"]


# --------------------------------------------------------------------------- positions


@attrs.frozen
class Location:
    """A place in a grammar file: ``file:line:col`` (1-based) and the line's text."""

    file: str
    line: int
    column: int = 1
    text: str = attrs.field(default="", repr=False)

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


# Every ``location`` field: optional, keyword-only, never part of equality, hash or repr.


# --------------------------------------------------------------------------- variables


@attrs.frozen
class MetaVariable:
    """A rule metavariable (DyLan ``V``..``Z``, also ``R``/``A``.. inside formulas).

    Bound by matching an ``IF`` line against the tree; the binding holds for the rest of
    the action (a label, a DS type, a formula, a modality or a predicate argument).
    """

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class BoundVariable:
    """A variable bound by ``Ex.`` (``x`` in ``Ex.x``, ``Ex.fo(x)``, ``Ex.tn(x)``)."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class Const:
    """A constant argument of a predicate label (``s3`` in ``person(s3)``)."""

    name: str

    def __str__(self) -> str:
        return self.name


Argument: TypeAlias = "Const | MetaVariable | BoundVariable"





# --------------------------------------------------------------------------- DS types


@attrs.frozen
class BasicDSType:
    """A basic DS type: ``e``, ``t``, ``es``, ``cn``, ``cnev``, ..."""

    name: str

    def __str__(self) -> str:
        return self.name


@attrs.frozen
class FunctionDSType:
    """``argument>result`` (right-associative: ``e>e>t`` is ``e>(e>t)``)."""

    argument: DSType
    result: DSType

    def __str__(self) -> str:
        return arrow_text(self.argument, self.result, FunctionDSType)


DSType: TypeAlias = "BasicDSType | FunctionDSType | MetaVariable | BoundVariable"


# --------------------------------------------------------------------------- formulas


@memoised(4096)
def _parse_ttr(text: str) -> Any:
    return parse_ttr(text)


@attrs.frozen
class TTRFormula:
    """A TTR formula as written in the grammar (``[x:e|head==x:e]``, ``R1^(R1 ++ [...])``).

    The text is kept verbatim; :meth:`value` parses it with ``ttr.parse.parse`` on first use
    (cached per text) and re-raises a TTR syntax error as :class:`GrammarError` at the
    formula's place in the grammar file.
    """

    text: str
    location: Location | None = attrs.field(default=None, eq=False, repr=False, kw_only=True)

    def value(self) -> Any:
        """The parsed ``ttr`` value (record type, lambda abstract, merge, ...)."""
        try:
            return _parse_ttr(self.text)
        except GrammarError:
            raise
        except (TTRError, ValueError) as exc:
            loc = self.location
            col = getattr(exc, "column", 1) or 1
            raise GrammarError(
                f"bad TTR formula: {getattr(exc, 'message', exc)}",
                file=loc.file if loc else "<string>",
                line=loc.line if loc else 0,
                column=(loc.column + col - 1) if loc else col,
                text=loc.text if loc else self.text,
            ) from exc

    def __str__(self) -> str:
        return self.text


Formula: TypeAlias = "TTRFormula | MetaVariable | BoundVariable"
