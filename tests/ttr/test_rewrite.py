"""Laws of ttr._rewrite: the structural rewrite shared by flatten, restrict, substitute."""

from __future__ import annotations

from hypothesis import given

from tests.ttr.notation_strategies import types
from ttr._rewrite import Rewrite
from ttr.types import Lambda, Path, PType, RecordType, Type


class _Identity(Rewrite[None]):
    def inside_record(self, t: RecordType, ctx: None) -> None:
        return None

    def inside_lambda(self, var: str, ctx: None) -> None:
        return None


class _Bound(Rewrite[frozenset[str]]):
    """Marks free path heads with a ``free_`` prefix (labels bound by records and lambdas
    in between are left alone)."""

    def rewrite_path(self, term: Path, bound: frozenset[str]) -> Path:
        head = term.labels[0]
        return term if head in bound else Path(("free_" + head,) + term.labels[1:])

    def inside_record(self, t: RecordType, bound: frozenset[str]) -> frozenset[str]:
        return bound | frozenset(t.labels)

    def inside_lambda(self, var: str, bound: frozenset[str]) -> frozenset[str]:
        return bound | {var}


@given(types())
def test_identity_rewrite_is_identity(t: Type) -> None:
    assert _Identity().type(t, None) == t


def test_rewrite_follows_binders() -> None:
    from ttr.parse import parse

    t = parse("R^[x : e|p : red(x)|q : near(y, R.z)]")
    assert isinstance(t, Lambda)
    out = _Bound().type(t, frozenset())
    assert isinstance(out, Lambda) and isinstance(out.body, RecordType)
    q = out.body.index["q"]
    assert isinstance(q, PType)
    assert q.args == (Path(("free_y",)), Path(("R", "z")))
    assert out.body.index["p"] == t.body.index["p"]  # type: ignore[union-attr]
