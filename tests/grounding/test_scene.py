"""Scene -> maximal record type; question answering by unification against it."""

from __future__ import annotations

from pathlib import Path

import attrs
import numpy as np
import pytest

from grounding.classifiers import PRESETS, ClassifierSet
from grounding.dataset import load_dataset
from grounding.evaluate import train_supervised
from grounding.features import FeatureExtractor
from grounding.judge import ClassifierJudge
from grounding.learning import atomic_judgements, update
from grounding.scene import answer, describe, predicative
from tests.grounding.conftest import concept, dylan_what, en, manifest, ptype, rt
from ttr.subtype import is_subtype
from ttr.types import CN, Singleton
from ttr.types import Path as TPath


@pytest.fixture(scope="module")
def learned() -> tuple[ClassifierSet, dict[str, np.ndarray]]:
    cs = ClassifierSet(attrs.evolve(PRESETS["calibrated"], negatives="category"))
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
    assert answer(dylan_what("color"), scene, focus="o1").values == {"pred1": "red"}
    assert answer(dylan_what("shape"), scene, focus="o1").values == {"pred1": "square"}
    assert answer(dylan_what("color"), scene, focus="o2").values == {"pred1": "blue"}
    assert answer(dylan_what("shape"), scene, focus="o2").values == {"pred1": "circle"}
    # A category nothing in the scene has: no answer.
    assert not answer(dylan_what("size"), scene, focus="o1").holds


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
        assert answer(dylan_what("colour"), scene, focus=f"o{i}").values == {"pred1": best}


# ---- lexicon/english's conventions (the parses are the grammar's literal output; the
# grounding tests do not import ds_grammar, tests/tutoring/test_exchange.py parses them) ----

@pytest.fixture(scope="module")
def english_scene(learned):
    cs, objs = learned
    return describe({"x": "o1", "y": "o2"}, ClassifierJudge(cs, objs), cs.concepts,
                     categories=cs.category, threshold=0.9, style="english")


def test_english_wh_questions_are_answered_by_unification(english_scene) -> None:
    assert answer(en("what color is this ?"), english_scene, focus="o1").values == {"x1": "red"}
    assert answer(en("what shape is this ?"), english_scene, focus="o1").values == {"x1": "square"}
    assert answer(en("what color is this ?"), english_scene, focus="o2").values == {"x1": "blue"}
    assert answer(en("what shape is this ?"), english_scene, focus="o2").values == {"x1": "circle"}
    # "this object" (def + here) is the object in focus too
    assert answer(en("what colour is this object ?"), english_scene, focus="o2").values == {"x1": "blue"}
    size = en("what shape is this ?")
    size = type(size)(tuple(f if f.label != "pred1" else type(f)("pred1", concept_of("size", "x1"))
                            for f in size.fields))
    assert not answer(size, english_scene, focus="o1").holds


def concept_of(pred: str, label: str) -> object:
    from ttr.types import Apply

    return Singleton(CN, Apply(pred, (TPath.of(label),)))


def test_english_answer_is_the_answered_clause(english_scene) -> None:
    a = answer(en("what color is this ?"), english_scene, focus="o1")
    assert str(a.record_type) == (
        "[x1==red : e|pred1==color(x1) : t|x2==o1 : e|p3==eq(x2, x1) : t]")
    # the scene's clause it unified with: o1's colour, not o2's
    assert a.relabelling["x2"] == "x"


@pytest.mark.parametrize(("utterance", "focus", "holds"), [
    ("is this red ?", "o1", True), ("is this red ?", "o2", False),
    ("is this blue ?", "o1", False), ("is this blue ?", "o2", True),
    ("is this a square ?", "o1", True), ("is this a square ?", "o2", False),
    ("is this a red square ?", "o1", True), ("is this a red square ?", "o2", False),
    ("is this not red ?", "o1", False), ("is this not red ?", "o2", True),
])
def test_english_polar_questions(english_scene, utterance: str, focus: str, holds: bool) -> None:
    assert predicative(en(utterance), focus=focus).polar
    assert answer(en(utterance), english_scene, focus=focus).holds is holds


def test_english_scene_writes_a_colour_column_as_the_grammars_color(learned) -> None:
    cs, objs = learned
    cats = {c: ("colour" if cs.category(c) == "color" else cs.category(c)) for c in cs.concepts}
    scene = describe({"x": "o1"}, ClassifierJudge(cs, objs), cs.concepts, categories=cats,
                     threshold=0.9)
    assert answer(en("what color is this ?"), scene, focus="o1").values == {"x1": "red"}


class _Fixed:
    """A judge with fixed degrees (the classifiers of a confused learner)."""

    def __init__(self, degrees: dict[str, float]) -> None:
        self.degrees = degrees

    def degree(self, pred: str, args: tuple[object, ...]) -> float | None:
        return self.degrees.get(pred)


def test_exclusive_scene_states_the_most_probable_value_per_category() -> None:
    judge = _Fixed({"black": 0.62, "purple": 0.83, "square": 0.61, "triangle": 0.49, "big": 0.7})
    cats = {"black": "colour", "purple": "colour", "square": "shape", "triangle": "shape"}
    concepts = ["black", "purple", "square", "triangle", "big"]
    both = describe({"x": "o1"}, judge, concepts, categories=cats, threshold=0.5)
    one = describe({"x": "o1"}, judge, concepts, categories=cats, threshold=0.5, exclusive=True)
    assert {j.concept for j in atomic_judgements(both)} == {"black", "purple", "square", "big"}
    assert {j.concept for j in atomic_judgements(one)} == {"purple", "square", "big"}
    assert answer(en("what color is this ?"), one, focus="o1").values == {"x1": "purple"}
    assert is_subtype(both, one, relabel=True)
