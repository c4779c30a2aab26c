"""ttr.display: str() is DyLan's notation; records and types show as text, boxes and LaTeX
in IPython and Jupyter."""

from __future__ import annotations

from typing import Any

from ttr.latex import to_latex
from ttr.parse import parse
from ttr.pretty import to_pretty
from ttr.records import Proof, Record
from ttr.types import Const, Field, Path


class _Printer:
    def __init__(self) -> None:
        self.out: list[str] = []

    def text(self, s: str) -> None:
        self.out.append(s)


def _ipython(value: Any) -> str:
    p = _Printer()
    value._repr_pretty_(p, False)
    return "".join(p.out)


def test_str_of_types_terms_and_fields() -> None:
    t = parse("[x==o1 : e|p==red(x) : t]")
    assert str(t) == "[x==o1 : e|p==red(x) : t]"
    assert str(Const("john")) == "john" and str(Path.of("r.x")) == "r.x"
    assert str(Field("x", t)) == "x : [x==o1 : e|p==red(x) : t]"


def test_records_display_like_types() -> None:
    r = Record.of(x="o1", p=Proof("red", ("o1",)), r=Record.of(y="o2"))
    assert str(r) == "[x=o1|p=red(o1)|r=[y=o2]]"
    assert (
        _ipython(r) == to_pretty(r) == "⎡ x = o1         ⎤\n⎢ p = red(o1)    ⎥\n⎣ r = [ y = o2 ] ⎦"
    )
    assert r._repr_latex_() == "$" + to_latex(r) + "$"  # type: ignore[attr-defined]


def test_types_in_ipython_and_jupyter() -> None:
    t = parse("[x==o1 : e|p==red(x) : t]")
    assert _ipython(t) == to_pretty(t)
    assert t._repr_latex_() == "$" + to_latex(t, macros=False) + "$"  # type: ignore[attr-defined]
