"""The start-up warm-up: the in-process part, and the background tutoring that fills the
realiser's memo."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tutoring.app.warm import start_warming, truthful_reply, warm


@pytest.mark.parametrize(("acts", "said"), [
    (["ask(colour)"], "red"), (["ask(shape)"], "a square"), (["ask"], "this is a red square"),
    (["polar(colour=red)"], "yes"), (["polar(colour=blue)"], "no, it's red"),
    (["polar(shape=circle)"], "no, it's a square"),
    (["info(colour=red, shape=circle)"], "no, it's a square"), ([], "this is a red square")])
def test_the_warm_up_answers_as_a_truthful_person(acts: list[str], said: str) -> None:
    assert truthful_reply(acts, {"color": "red", "shape": "square"}) == said


def test_no_warm_up_without_a_memo_on_disk(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setenv("DSTTR_LANGUAGE_DISK", "0")
    assert start_warming("L+UC+CD") is None


def test_warming_tutors_and_leaves_realisations_in_the_apps_memo() -> None:
    from ds_grammar import DEFAULT_GRAMMAR
    from tutoring.app.service import app_cache_dir, language_for

    assert warm("L+UC+CD", dialogues=2) == language_for(DEFAULT_GRAMMAR).stored() > 0
    assert language_for(DEFAULT_GRAMMAR).store.path.parent == app_cache_dir()


def test_an_app_warmed_up_answers_as_before(make_app, source) -> None:  # type: ignore[no-untyped-def]
    app = make_app()
    app.warm_up()
    agent = app.create_agent()
    d = app.new_dialogue(agent)
    truth = source.train[0][1]
    r = app.turn(d["dialogue"], f"this is a {truth['color']} {truth['shape']}")
    assert r["turns"][0]["ok"] and r["turns"][0]["acts"][0].startswith("info(")


_STUDY = """
import json, sys
import numpy as np
from grounding.features import FeatureExtractor
from tutoring.app.images import builtin_source
from tutoring.conditions import Condition
from tutoring.dialogue import tutoring_dialogue
from tutoring.learner import Learner
from tutoring.realiser import default_language
from tutoring.tutor import Tutor

src = builtin_source()
X = np.asarray(FeatureExtractor(n_jobs=1).features([p for p, _ in src.train[:4]]), dtype=np.float64)
out = []
for cond in ("L+UC+CD", "L-UC-CD"):
    learner = Learner(Condition.parse(cond))
    for i in range(4):
        rec = tutoring_dialogue(learner, Tutor(), X[i], src.train[i][1])
        out.append([[t.speaker, t.text, [str(a) for a in t.acts], t.cost] for t in rec.turns]
                   + [rec.cost, rec.agreed, rec.updates])
default_language().save()
print(json.dumps(out))
"""


def _run(code: str, cache: Path, disk: bool) -> str:
    import os
    import subprocess
    import sys

    env = dict(os.environ, DSTTR_CACHE=str(cache), DSTTR_LANGUAGE_DISK="1" if disk else "0")
    return subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True,
                          text=True, cwd=Path(__file__).resolve().parents[3]).stdout.strip()


def test_what_the_app_stores_leaves_a_study_as_it_is_without_a_memo(tmp_path: Path) -> None:
    """The app's realisations (after histories a person's turns led to) are kept apart:
    a study run after the app has run, and one reading its own memo, make the same
    dialogues as a study without any memo."""
    from grounding.dataset import default_cache_dir

    real = default_cache_dir()
    for name in ("images", "features", "dictionary"):
        if (real / name).is_dir():
            (tmp_path / name).symlink_to(real / name, target_is_directory=True)
    _run("from tutoring.app.warm import warm; warm('L-UC-CD', 3); warm('L+UC+CD', 3)", tmp_path,
         disk=True)
    without = _run(_STUDY, tmp_path, disk=False)
    after_app = _run(_STUDY, tmp_path, disk=True)
    reading_itself = _run(_STUDY, tmp_path, disk=True)
    assert json.loads(without) and after_app == without and reading_itself == without
