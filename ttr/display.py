"""How values show themselves: ``str()``, IPython's text display and Jupyter's LaTeX.

Importing :mod:`ttr` installs these methods on the value classes (the classes themselves,
in :mod:`ttr.types` and :mod:`ttr.records`, import no printer):

- ``str(T)`` of a type, term or field is DyLan's notation (:func:`ttr.printing.to_dylan`),
  ``str(r)`` of a record ``[x=o1|p=e1]`` (:class:`ttr.records.Record`);
- IPython prints types and records with :func:`ttr.pretty.to_pretty` (boxes), Jupyter
  renders them with :func:`ttr.latex.to_latex` (``_repr_latex_``, no macros needed).

>>> from ttr.parse import parse
>>> t = parse("[x==o1 : e|p==red(x) : t]")
>>> str(t)
'[x==o1 : e|p==red(x) : t]'
>>> print(t._repr_latex_())
$\\left[\\begin{array}{@{}l@{\\ :\\ }l@{}} x_{=\\mathit{o1}} & e\\\\ p & \\mathit{red}(x)\\end{array}\\right]$
"""

from __future__ import annotations

from typing import Any

from ttr.latex import to_latex
from ttr.pretty import to_pretty
from ttr.printing import to_dylan
from ttr.records import Record
from ttr.types import TERM_CLASSES, TYPE_CLASSES, Field

__all__ = ["install"]


def _str(self: Any) -> str:
    return to_dylan(self)


def _repr_latex_(self: Any) -> str:
    return "$" + to_latex(self, macros=False) + "$"


def _repr_pretty_(self: Any, p: Any, cycle: bool) -> None:
    p.text(to_pretty(self))


def install() -> None:
    """Give the value classes their displays (idempotent; done when :mod:`ttr` is imported)."""
    # (setattr: the classes declare no such attributes for a type checker to know)
    for cls in (*TYPE_CLASSES, *TERM_CLASSES, Field):
        setattr(cls, "__str__", _str)  # noqa: B010
    for cls in (*TYPE_CLASSES, Record):
        setattr(cls, "_repr_latex_", _repr_latex_)  # noqa: B010
        setattr(cls, "_repr_pretty_", _repr_pretty_)  # noqa: B010


install()
