"""Shared set-up of the tutoring app's tests: the built-in image source (rendered and its
features cached once) and a fresh app over a database in a temporary folder."""

from __future__ import annotations

from pathlib import Path

import pytest

from tutoring.app.images import ImageSource, builtin_source
from tutoring.app.service import Tutoring
from tutoring.app.store import Store


@pytest.fixture(scope="session")
def source() -> ImageSource:
    return builtin_source()


@pytest.fixture
def make_app(tmp_path: Path, source: ImageSource):  # type: ignore[no-untyped-def]
    """A factory of apps over the same database (a second call is a restart)."""

    def make(condition: str = "L+UC+CD") -> Tutoring:
        return Tutoring(Store(tmp_path / "tutor.db"), source, tmp_path / "files",
                        condition=condition)

    return make


def truthful(acts: list[str], truth: dict[str, str]) -> str:
    """What a truthful person answers to a learner turn with ``acts``."""
    from ds_grammar.dialogue.speech_acts import SpeechAct
    from tutoring.moves import read_act

    c, s = truth["color"], truth["shape"]
    for act in acts:
        name, slots = read_act(SpeechAct.from_text(act))
        if name == "ask":
            return c if set(slots) == {"color"} else f"a {s}" if set(slots) == {"shape"} \
                else f"this is a {c} {s}"
        if name in ("polar", "info"):
            wrong = {a for a, v in slots.items() if v is not None and truth.get(a) != v}
            if not wrong:
                return "yes"
            return f"no, it's {c}" if "color" in wrong else f"no, it's a {s}"
    return f"this is a {c} {s}"
