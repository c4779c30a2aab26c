"""Laws of ttr.alpha: alpha-equivalence is an equivalence relation containing ``==``,
decided exactly (checked against brute force) and within its budget."""

from __future__ import annotations

import itertools
import sys

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tests.ttr.helpers import fresh_mappings, nested_record_types, shuffled
from ttr.alpha import alpha_equivalent
from ttr.errors import TTRError
from ttr.relabel import relabel
from ttr.strategies import record_types, relabellings, supertypes_of
from ttr.types import (
    E,
    Field,
    Lambda,
    MeetType,
    MergeType,
    Path,
    PType,
    RecordType,
    Singleton,
    Type,
    Var,
)
from ttr.unify import rename_top_labels

# -------------------------------------------------------------------- alpha-equivalence


@st.composite
def alpha_variants(draw: st.DrawFn, rt: RecordType) -> RecordType:
    """``rt`` renamed (at every depth) and shuffled: always alpha-equivalent to ``rt``."""
    m = draw(fresh_mappings(rt, deep=True))
    out = relabel(rt, {k: v for k, v in m.items() if k != "head"}, deep=True)
    assert isinstance(out, RecordType)
    return shuffled(draw, out)


@given(nested_record_types())
def test_alpha_equivalent_is_reflexive(rt: RecordType) -> None:
    assert alpha_equivalent(rt, rt)


@given(st.data(), nested_record_types())
def test_alpha_equivalent_is_symmetric(data: st.DataObject, a: RecordType) -> None:
    b = data.draw(st.one_of(alpha_variants(a), supertypes_of(a), record_types()))
    assert alpha_equivalent(a, b) == alpha_equivalent(b, a)


@given(st.data(), nested_record_types())
def test_alpha_equivalent_is_transitive(data: st.DataObject, a: RecordType) -> None:
    b = data.draw(alpha_variants(a))
    c = data.draw(alpha_variants(b))
    assert alpha_equivalent(a, b) and alpha_equivalent(b, c)
    assert alpha_equivalent(a, c)


@given(record_types(max_depth=2))
def test_alpha_equivalent_contains_equality(a: RecordType) -> None:
    b = RecordType(tuple(reversed(a.fields)))
    assert a == b
    assert alpha_equivalent(a, b)


def _brute_force(a: RecordType, b: RecordType, fixed: frozenset[str]) -> bool:
    """Reference: try every one-to-one renaming of a's (flat) labels onto b's."""
    la, lb = list(a.labels), list(b.labels)
    if len(la) != len(lb):
        return False
    for perm in itertools.permutations(lb):
        m = dict(zip(la, perm, strict=True))
        if any((k in fixed or v in fixed) and k != v for k, v in m.items()):
            continue
        # rename through temporaries so that swaps do not collide
        tmp = {k: f"#{i}" for i, k in enumerate(la)}
        step = rename_top_labels(a, tmp)
        if rename_top_labels(step, {tmp[k]: v for k, v in m.items()}) == b:
            return True
    return False


@st.composite
def near_misses(draw: st.DrawFn, rt: RecordType) -> RecordType:
    """An alpha-variant of ``rt`` with one path retargeted: usually not equivalent."""
    b = draw(alpha_variants(rt))
    fields = list(b.fields)
    spots = [i for i, f in enumerate(fields) if isinstance(f.type, (PType, Singleton))]
    if not spots:
        return b
    i = draw(st.sampled_from(spots))
    f = fields[i]
    target = Path((draw(st.sampled_from(b.labels)),))
    if isinstance(f.type, PType) and f.type.args:
        k = draw(st.integers(0, len(f.type.args) - 1))
        args = f.type.args[:k] + (target,) + f.type.args[k + 1 :]
        fields[i] = Field(f.label, PType(f.type.pred, args))
    elif isinstance(f.type, Singleton):
        fields[i] = Field(f.label, Singleton(f.type.base, target))
    return RecordType(tuple(fields))


@given(st.data(), record_types(max_fields=5, max_depth=0))
def test_alpha_equivalent_matches_brute_force(data: st.DataObject, a: RecordType) -> None:
    pool = st.one_of(
        alpha_variants(a),
        near_misses(a),
        data.draw(st.just(record_types(max_fields=5, max_depth=0))),
        supertypes_of(a, steps=1).flatmap(lambda s: relabellings(s).map(lambda p: p[0])),
    )
    b = data.draw(pool)
    assume(len(a) == len(b))
    assert alpha_equivalent(a, b) == _brute_force(a, b, frozenset({"head"}))


def test_alpha_equivalent_distinguishes_structure() -> None:
    # same colours locally, different wiring: red and blue on one object vs on two
    one = RecordType.of(
        ("x", E),
        ("y", E),
        ("p", PType("red", (Path.of("x"),))),
        ("q", PType("blue", (Path.of("x"),))),
    )
    two = RecordType.of(
        ("x", E),
        ("y", E),
        ("p", PType("red", (Path.of("x"),))),
        ("q", PType("blue", (Path.of("y"),))),
    )
    assert not alpha_equivalent(one, two)
    ring = [(f"x{i}", E) for i in range(6)]
    hexagon = RecordType.of(
        *ring,
        *[
            (f"p{i}", PType("near", (Path.of(f"x{i}"), Path.of(f"x{(i + 1) % 6}"))))
            for i in range(6)
        ],
    )
    triangles = RecordType.of(
        *ring,
        *[
            (f"p{i}", PType("near", (Path.of(f"x{i}"), Path.of(f"x{3 * (i // 3) + (i + 1) % 3}"))))
            for i in range(6)
        ],
    )
    assert not alpha_equivalent(hexagon, triangles)
    assert alpha_equivalent(
        hexagon, relabel(hexagon, {f"x{i}": f"y{(i + 2) % 6}" for i in range(6)})
    )


def _graph(edges: list[tuple[int, int]]) -> RecordType:
    """Six objects and a symmetric ``near`` for each edge: an undirected graph as a type."""
    fields: list[tuple[str, Type]] = [(f"x{i}", E) for i in range(6)]
    for k, (u, v) in enumerate(edges):
        fields.append((f"p{k}", PType("near", (Path.of(f"x{u}"), Path.of(f"x{v}")))))
        fields.append((f"q{k}", PType("near", (Path.of(f"x{v}"), Path.of(f"x{u}")))))
    return RecordType.of(*fields)


def test_alpha_equivalent_beyond_colour_refinement() -> None:
    # the triangular prism and K3,3 are both connected and 3-regular: colour refinement
    # cannot split them, so only the individualisation search and verification can
    prism = _graph([(0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 3), (0, 3), (1, 4), (2, 5)])
    k33 = _graph([(u, v) for u in (0, 1, 2) for v in (3, 4, 5)])
    assert not alpha_equivalent(prism, k33)
    assert alpha_equivalent(k33, relabel(k33, {"x0": "x3", "x3": "x0"} | {"x1": "z1"}))
    # a relabelled prism with its objects permuted is found
    perm = {f"x{i}": f"y{j}" for i, j in enumerate([4, 2, 0, 5, 1, 3])}
    assert alpha_equivalent(prism, relabel(prism, perm))


def test_alpha_equivalent_lambdas_and_fixed_labels() -> None:
    f = Lambda(
        "R", None, MergeType(Var("R"), RecordType.of(("p", PType("red", (Path.of("R.head"),)))))
    )
    g = Lambda(
        "S", None, MergeType(Var("S"), RecordType.of(("q", PType("red", (Path.of("S.head"),)))))
    )
    assert alpha_equivalent(f, g)
    h = Lambda(
        "S", None, MergeType(Var("S"), RecordType.of(("q", PType("red", (Path.of("S.x"),)))))
    )
    assert not alpha_equivalent(f, h)
    a = RecordType.of(("head", E))
    assert not alpha_equivalent(a, RecordType.of(("x", E)))
    assert alpha_equivalent(a, RecordType.of(("x", E)), fixed=frozenset())
    assert alpha_equivalent(
        MeetType(a, RecordType.of(("y", E))), MeetType(a, RecordType.of(("z", E)))
    )


def test_alpha_equivalent_search_is_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    module = sys.modules["ttr.alpha"]
    prism = _graph([(0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 3), (0, 3), (1, 4), (2, 5)])
    twin = relabel(prism, {f"x{i}": f"y{i}" for i in range(6)})
    monkeypatch.setattr(module, "ALPHA_SEARCH_BUDGET", 0)
    with pytest.raises(TTRError, match="budget"):
        alpha_equivalent(prism, twin)
    monkeypatch.setattr(module, "ALPHA_SEARCH_BUDGET", 100)
    assert alpha_equivalent(prism, twin)
