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
