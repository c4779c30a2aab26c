"""Scene -> maximal record type; question answering by unification against it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from grounding.classifiers import ClassifierSet
from grounding.dataset import load_dataset
from grounding.evaluate import train_supervised
from grounding.features import FeatureExtractor
from grounding.judge import ClassifierJudge
from grounding.learning import atomic_judgements, update
from grounding.scene import answer, describe
from tests.grounding.conftest import concept, manifest, ptype, rt
from ttr.subtype import is_subtype
from ttr.types import CN, Const, E, Singleton
from ttr.types import Path as TPath


def _what(category: str, deixis: str = "this") -> object:
    """DyLan's parse of "what <category> is this?" (2016 attribute-learning grammar)."""
    return rt(("x5", Singleton(E, Const(deixis))), ("pred1", CN), ("head", Singleton(E, TPath.of("x5"))),
              ("p6", ptype(category, "pred1")), ("p5", ptype("class", "pred1")),
              ("p15", ptype("question", "pred1")), ("p9", ptype("subj", "pred1", "x5")))


@pytest.fixture(scope="module")
def learned() -> tuple[ClassifierSet, dict[str, np.ndarray]]:
    cs = ClassifierSet()
    for c, g in (("red", "color"), ("blue", "color"), ("square", "shape"), ("circle", "shape")):
        cs.set_category(c, g)
    objs = {"o1": np.array([1.0, 0, 1, 0]), "o2": np.array([0, 1.0, 0, 1]),
            "o3": np.array([1.0, 0, 0, 1])}
    for _ in range(30):
        update(cs, objs["o1"], ["red", "square"])
        update(cs, objs["o2"], ["blue", "circle"])
    return cs, objs


@pytest.mark.parametrize("style", ["dylan", "ptype", "english"])
def test_scene_type_holds_exactly_the_atomic_types_above_threshold(learned, style) -> None:
    cs, objs = learned
    judge = ClassifierJudge(cs, objs)
    scene = describe({"x": "o1", "y": "o2"}, judge, cs.concepts, categories=cs.category,
                     threshold=0.7, style=style)
    found = set(atomic_judgements(scene))
    expected = {(c, o) for o in ("o1", "o2") for c in cs.concepts
                if judge.degree(c, (o,)) >= 0.7}
    assert {(j.concept, j.obj) for j in found} == expected
    assert {("red", "o1"), ("square", "o1"), ("blue", "o2"), ("circle", "o2")} <= expected
    # A lower threshold can only add atomic types: the scene type gets more specific.
    richer = describe({"x": "o1", "y": "o2"}, judge, cs.concepts, categories=cs.category,
                      threshold=0.0, style=style)
    assert is_subtype(richer, scene, relabel=True)


def test_ptype_style_is_witnessed_through_the_judge(learned) -> None:
    from ttr.judgement import Model
    from ttr.of_type import of_type
    from ttr.records import Record

    cs, objs = learned
    judge = ClassifierJudge(cs, objs)
    scene = Record.of(x="o1")  # the individuated objects, as a TTR record
    t = describe(scene, judge, cs.concepts, threshold=0.9, style="ptype")
    assert t == rt(("x", manifest("o1")), ("p", ptype("red", "x")), ("p1", ptype("square", "x")))
    model = Model.of().with_judge(judge, threshold=0.9)
    witness = scene.set("p", "e1").set("p1", "e2")  # the scene with proofs of its ptypes
    assert of_type(witness, t, model)
    assert not of_type(Record.of(x="o2", p="e1", p1="e2"), t, model)  # o2 is no red square
    dylan = describe(scene, judge, cs.concepts, categories=cs.category, threshold=0.9,
                     style="dylan")
    labels = {f.label: "w" for f in dylan.fields if f.label not in ("x", "pred", "pred1")}
    assert of_type(Record.of(x="o1", pred="red", pred1="square", **labels), dylan, model)


def test_what_colour_and_what_shape_are_answered_by_unification(learned) -> None:
    cs, objs = learned
    judge = ClassifierJudge(cs, objs)
    scene = describe({"x": "o1", "y": "o2"}, judge, cs.concepts, categories=cs.category,
                     threshold=0.9, style="dylan")
    assert answer(_what("color"), scene, focus="o1").values == {"pred1": "red"}
    assert answer(_what("shape"), scene, focus="o1").values == {"pred1": "square"}
    assert answer(_what("color"), scene, focus="o2").values == {"pred1": "blue"}
    assert answer(_what("shape"), scene, focus="o2").values == {"pred1": "circle"}
    # A category nothing in the scene has: no answer.
    assert not answer(_what("size"), scene, focus="o1").holds


def test_polar_questions(learned) -> None:
    cs, objs = learned
    scene = describe({"x": "o1"}, ClassifierJudge(cs, objs), cs.concepts,
                     categories=cs.category, threshold=0.9, style="dylan")
    def is_it(c: str) -> object:
        return rt(("x", manifest("o1")), ("pred", concept(c)), ("p", ptype("subj", "pred", "x")))
    assert answer(is_it("red"), scene).holds and not answer(is_it("blue"), scene).holds


def test_qa_on_real_features(extractor: FeatureExtractor, small_set: Path) -> None:
    """End to end: images -> features -> classifiers -> scene -> QA. Whatever the classifier
    believes most about colour is what unification returns."""
    ds = load_dataset(small_set)
    X = extractor.features(ds.paths)
    cs = ClassifierSet()
    for _ in range(3):
        train_supervised(cs, X, ds.labels, ds.groups, range(len(ds)))
    judge = ClassifierJudge(cs, {f"o{i}": X[i] for i in range(len(ds))})
    for i in range(4):
        colours = cs.in_category("colour")
        best = colours[int(np.argmax(cs.degrees(X[i], colours)))]
        scene = describe({"x": f"o{i}"}, judge, [best], categories=cs.category, threshold=0.0,
                         style="dylan")
        assert answer(_what("colour"), scene, focus=f"o{i}").values == {"pred1": best}
