"""Laws and examples of ``ttr.relabelling``: the search behind ``is_subtype(relabel=True)``.

It is exact (checked against brute force on small types), invariant under relabelling,
and answers symmetric problems within a small node budget (counted, not timed).
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from tests.ttr.helpers import CAPPED, nested_labels
from ttr.parse import parse
from ttr.relabelling import RelabellingBudgetExceeded, find_relabelling
from ttr.strategies import (
    CONSTS,
    independent_pairs,
    record_types,
    relabelled,
    relabellings,
    related_pairs,
    supertypes_of,
)
from ttr.subtype import is_subtype
from ttr.types import E, Field, Path, PType, RecordType, Singleton
from ttr.unify import rename_top_labels

R = RecordType.of
AUXILIARY = settings(max_examples=40)


def ptype(pred: str, *args: str) -> PType:
    return PType(pred, tuple(Path.of(a) for a in args))


def _brute_force(left: RecordType, right: RecordType) -> bool:
    """Reference: try every one-to-one map of right's labels into left's."""
    rl, ll = list(right.labels), list(left.labels)
    inner = nested_labels(right)
    for image in itertools.permutations(ll, len(rl)):
        sigma = dict(zip(rl, image, strict=True))
        if set(sigma.values()) & inner:
            continue  # (renaming onto a nested label would capture: not a relabelling)
        tmp = {k: f"#{i}" for i, k in enumerate(rl)}
        renamed = rename_top_labels(
            rename_top_labels(right, tmp), {tmp[k]: v for k, v in sigma.items()}
        )
        if is_subtype(left, renamed):
            return True
    return False


small = record_types(max_fields=4, max_depth=1)


@st.composite
def near_misses(draw: st.DrawFn) -> tuple[RecordType, RecordType]:
    """A relabelled supertype with one manifest value changed: usually no relabelling."""
    a = draw(record_types(max_fields=5, max_depth=0))
    b = draw(relabelled(draw(supertypes_of(a))))
    manifest = [i for i, f in enumerate(b.fields) if isinstance(f.type, Singleton)]
    if manifest:
        i = draw(st.sampled_from(manifest))
        f = b.fields[i]
        assert isinstance(f.type, Singleton)
        other = draw(st.sampled_from([c for c in CONSTS if c != f.type.value]))
        fields = list(b.fields)
        fields[i] = Field(f.label, Singleton(f.type.base, other))
        b = RecordType(tuple(fields))
    return a, b


@CAPPED
@given(st.one_of(st.tuples(small, small), related_pairs(max_depth=0), near_misses()))
def test_find_relabelling_matches_brute_force(pair: tuple[RecordType, RecordType]) -> None:
    left, right = pair
    if len(right) > 5 or len(left) > 6:
        return
    found = find_relabelling(left, right)
    event(f"answer {found is not None}")
    if not set(left.labels) & nested_labels(right):
        assert (found is not None) == _brute_force(left, right)
    if found is not None and not set(found.values()) & nested_labels(right):
        assert is_subtype(left, rename_top_labels(right, found))


@given(st.data())
def test_subtyping_modulo_relabelling_invariant_under_relabelling(data: st.DataObject) -> None:
    a, b = data.draw(st.one_of(related_pairs(), independent_pairs()))
    b2, _ = data.draw(relabellings(b))
    plain = is_subtype(a, b)
    r1 = is_subtype(a, b, relabel=True)
    r2 = is_subtype(a, b2, relabel=True)
    event(f"relabel answer {r1}")
    assert r1 == r2
    if plain:
        assert r1
    # a found relabelling is a witness: renaming right by it gives a plain subtype (when
    # the renaming does not make a nested label capture a path: that is inexpressible)
    sigma = find_relabelling(a, b2)
    if sigma is not None and not set(sigma.values()) & nested_labels(b2):
        assert is_subtype(a, rename_top_labels(b2, sigma))


@AUXILIARY
@given(st.data())
def test_relabelled_supertype_is_found(data: st.DataObject) -> None:
    a = data.draw(record_types())
    b = data.draw(relabelled(data.draw(supertypes_of(a))))
    assert is_subtype(a, b, relabel=True)


# ------------------------------------------------------------------ symmetric problems


def _objects(n: int, x: str, p: str, man_of: list[int] | None = None) -> RecordType:
    """``n`` objects ``[x_i : e|p_i==man(x_(man_of[i])) : t]``."""
    targets = man_of if man_of is not None else list(range(n))
    fields = [Field(f"{x}{i}", E) for i in range(n)]
    fields += [Field(f"{p}{i}", ptype("man", f"{x}{j}")) for i, j in enumerate(targets)]
    return RecordType(tuple(fields))


def _cycles(sizes: list[int], x: str, p: str) -> RecordType:
    fields, start = [], 0
    n = sum(sizes)
    fields = [Field(f"{x}{i}", E) for i in range(n)]
    for size in sizes:
        for i in range(size):
            a, b = start + i, start + (i + 1) % size
            fields.append(Field(f"{p}{a}", ptype("near", f"{x}{a}", f"{x}{b}")))
        start += size
    return RecordType(tuple(fields))


@pytest.mark.parametrize("n", [4, 8, 16])
def test_symmetric_objects_answer_within_a_few_nodes(n: int) -> None:
    left = _objects(n, "x", "p")
    assert find_relabelling(left, _objects(n, "y", "q"), budget=3) is not None
    # two man fields about one object: no relabelling, refuted at the root
    two_on_one = _objects(n, "y", "q", [*range(n - 1), n - 2])
    assert find_relabelling(left, two_on_one, budget=3) is None


@pytest.mark.parametrize("n", [8, 16])
def test_symmetric_cycles_answer_within_the_budget(n: int) -> None:
    # two cycles of n/2 objects against one of n: the same degrees everywhere
    left = _cycles([n // 2, n // 2], "x", "p")
    assert find_relabelling(left, _cycles([n], "y", "q"), budget=4 * n) is None
    assert find_relabelling(left, _cycles([n // 2, n // 2], "y", "q"), budget=4 * n) is not None


def test_pigeonhole_is_refuted_at_the_root() -> None:
    # n entities on the right, all red; on the left only n - 1 red entities
    n = 8
    left = R(
        *[(f"x{i}", E) for i in range(n)],
        *[(f"p{i}", ptype("red", f"x{min(i, n - 2)}")) for i in range(n)],
    )
    right = R(
        *[(f"y{i}", E) for i in range(n)], *[(f"q{i}", ptype("red", f"y{i}")) for i in range(n)]
    )
    assert find_relabelling(left, right, budget=3) is None


# -------------------------------------------------------------------------- examples


def test_relabel_fixed_head() -> None:
    left = R(("head", E), ("x", E), ("p", ptype("red", "x")))
    right = R(("head", E), ("c", ptype("red", "head")))
    assert find_relabelling(left, right) is not None
    assert find_relabelling(left, right, fixed={"head"}) is None


def test_relabel_budget() -> None:
    # the greedy first pass maps y1 to x0 and fails; the search proper needs another node
    left = R(
        ("x0", E),
        ("x1", E),
        ("p0", ptype("red", "x0")),
        ("s0", ptype("square", "x0")),
        ("p1", ptype("red", "x1")),
    )
    right = R(("y0", E), ("y1", E), ("q", ptype("red", "y1")), ("r", ptype("square", "y0")))
    with pytest.raises(RelabellingBudgetExceeded):
        find_relabelling(left, right, budget=1)
    assert find_relabelling(left, right, budget=1, on_budget="none") is None
    sigma = find_relabelling(left, right)
    assert sigma == {"y0": "x0", "y1": "x1", "q": "p1", "r": "s0"}


def test_dylan_t_fields_up_to_relabelling() -> None:
    left = parse("[x==john : e|p==man(x) : t|q==tall(x) : t]")
    assert find_relabelling(left, parse("[y : e|c : t|d==tall(y) : t]")) is not None
    assert find_relabelling(left, parse("[y : e|c : t|d : t|e2 : t]")) is None


def test_a_label_bound_on_the_way_is_still_checked() -> None:
    # mapping c to p binds y to x; y's own manifest value (o2) must still be checked
    left = parse("[x==o1 : e|p==red(x) : t]")
    assert find_relabelling(left, parse("[c==red(y) : t|y==o2 : e]")) is None
    assert find_relabelling(left, parse("[c==red(y) : t|y==o1 : e]")) is not None
