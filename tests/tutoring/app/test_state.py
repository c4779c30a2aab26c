from __future__ import annotations

import io
import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from grounding.classifiers import ClassifierSet
from tutoring.app.state import StateError, dump_classifiers, load_classifiers

steps = st.lists(st.tuples(st.sampled_from(["red", "blue", "square"]),
                           st.lists(st.floats(-1, 1), min_size=3, max_size=3), st.booleans()),
                 min_size=0, max_size=12)


def _train(cs: ClassifierSet, plan: list) -> None:  # type: ignore[type-arg]
    for concept, x, y in plan:
        cs.learn(concept, np.array([x]), [y])
        cs.set_category(concept, "shape" if concept == "square" else "color")


@given(steps, steps)
def test_state_round_trip(before: list, after: list) -> None:  # type: ignore[type-arg]
    cs = ClassifierSet()
    _train(cs, before)
    back = load_classifiers(dump_classifiers(cs))
    probe = np.array([0.3, -0.2, 0.9])
    assert back.concepts == cs.concepts
    for c in cs.concepts:
        assert back.counts(c) == cs.counts(c) and back.category(c) == cs.category(c)
        assert back.degree(c, probe) == cs.degree(c, probe)
    _train(cs, after)
    _train(back, after)  # it learns on as the original does
    for c in cs.concepts:
        assert back.degree(c, probe) == pytest.approx(cs.degree(c, probe), abs=1e-12)


def test_damaged_or_foreign_state_is_refused() -> None:
    cs = ClassifierSet()
    cs.learn("red", np.array([[1.0, 0.0]]), [True])
    blob = dump_classifiers(cs)
    for bad in (b"", b"not an archive", blob[: len(blob) // 2]):
        with pytest.raises(StateError):
            load_classifiers(bad)
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps({"format": "dsttr-classifiers", "version": 99})),
             W=np.zeros((0, 0)), b=np.zeros(0), t=np.zeros(0), pos=np.zeros(0), neg=np.zeros(0))
    with pytest.raises(StateError, match="version"):
        load_classifiers(buf.getvalue())


def test_state_holds_no_pickle() -> None:
    cs = ClassifierSet()
    cs.learn("red", np.array([[1.0, 0.0]]), [True])
    with np.load(io.BytesIO(dump_classifiers(cs)), allow_pickle=False) as z:
        assert all(z[k].dtype != object for k in z.files)


def test_a_version_one_archive_is_still_read() -> None:
    cs = ClassifierSet()
    cs.learn("red", np.array([[1.0, 0.0], [0.0, 1.0]]), [True, False])
    cs.set_category("red", "color")
    cs.set_category("pink", "color")
    a = cs.to_arrays()
    meta = {"format": "dsttr-classifiers", "version": 1, "concepts": ["red"],
            "categories": {"red": "color", "pink": "color"},
            "settings": json.loads(str(a["settings"])), "optimal_init": 0.0}
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps(meta)), **{k: a[k] for k in ("W", "b", "t", "pos", "neg")})
    back = load_classifiers(buf.getvalue())
    assert back.concepts == ("red",) and back.in_category("color") == ("red", "pink")
    assert back.counts("red") == (1, 1)
    assert back.degree("red", np.array([1.0, 0.0])) == cs.degree("red", np.array([1.0, 0.0]))
