"""Robustness: whatever ``parse`` accepts (up to ``MAX_DEPTH``) every operation handles,
even called from deep in a caller's stack; deeper input is rejected."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from ttr import alpha_equivalent, is_subtype, join, meet, merge, relabel, symmetric_merge
from ttr.canonical import normalise
from ttr.cooper import to_cooper
from ttr.depth import depth
from ttr.json_form import dumps, loads
from ttr.latex import to_latex
from ttr.parse import MAX_DEPTH, parse
from ttr.pretty import to_pretty, to_readable
from ttr.substitute import evaluate_merges
from ttr.types import Type
from ttr.wellformed import check


def _records(d: int) -> str:
    s = "[x : e]"
    for _ in range(d - 2):
        s = f"[r : {s}|y : e]"
    return s


DEEPEST = {
    "records": _records(MAX_DEPTH),
    "merges": " ++ ".join(["[x : e]"] * (MAX_DEPTH - 2)),
    "meets": " && ".join(["[x : e]"] * (MAX_DEPTH - 2)),
    "lambdas": "^".join(f"R{i}" for i in range(MAX_DEPTH - 1)) + "^[]",
    "terms": "[x : e|p==red(" + "f(" * (MAX_DEPTH - 4) + "x" + ")" * (MAX_DEPTH - 4) + ") : t]",
}

OPERATIONS: dict[str, Callable[[Type], object]] = {
    "str": str,
    "repr": repr,
    "hash": hash,
    "eq": lambda t: t == parse(str(t)),
    "meet": lambda t: meet(t, t),
    "meet with another": lambda t: meet(t, parse("[x : e]")),
    "join": lambda t: join(t, parse("[y : e]")),
    "merge": lambda t: merge(t, parse("[z : e]")),
    "symmetric merge": lambda t: symmetric_merge(t, t),
    "subtype": lambda t: is_subtype(t, t),
    "subtype up to relabelling": lambda t: is_subtype(t, t, relabel=True),
    "relabel": lambda t: relabel(t, {"y": "w"}, deep=True),
    "normalise": normalise,
    "evaluate": evaluate_merges,
    "pretty": to_pretty,
    "readable": lambda t: parse(to_readable(t)) == t,
    "cooper": lambda t: parse(to_cooper(t)) == t,
    "latex": to_latex,
    "json": lambda t: loads(dumps(t)) == t,
    "alpha": lambda t: alpha_equivalent(t, t),
    "check": check,
}


def _deep_in_the_stack(frames: int, fn: Callable[[], object]) -> object:
    return fn() if frames == 0 else _deep_in_the_stack(frames - 1, fn)


@pytest.mark.parametrize("shape", sorted(DEEPEST))
def test_every_operation_handles_the_deepest_input(shape: str) -> None:
    t = parse(DEEPEST[shape])
    assert depth(t) >= MAX_DEPTH - 1
    for name, op in OPERATIONS.items():
        try:
            _deep_in_the_stack(150, lambda: op(t))  # noqa: B023
        except RecursionError:  # pragma: no cover - the failure being tested for
            pytest.fail(f"{name} of the deepest {shape} overflows the stack")


def test_one_level_more_is_rejected() -> None:
    from ttr.errors import TTRSyntaxError

    with pytest.raises(TTRSyntaxError, match="nested too deeply"):
        parse(_records(MAX_DEPTH + 1))
