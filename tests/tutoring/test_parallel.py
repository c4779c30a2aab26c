"""Executors: this process, local processes, a Dask cluster; the same numbers on each."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from tests.tutoring.fakes import FAKE, FakeCosts, synthetic
from tutoring.conditions import Condition
from tutoring.experiment import run_study
from tutoring.parallel import DaskExecutor, JoblibExecutor, SerialExecutor, executor
from tutoring.results import ExperimentError

DATA = synthetic()
ARMS = [Condition.parse("L+UC+CD"), Condition.parse("T-UC-CD")]


def _times(shared: int, t: int) -> int:
    return shared * t


def test_executor_choice() -> None:
    assert isinstance(executor(1), SerialExecutor)
    assert isinstance(executor(2), JoblibExecutor)
    assert isinstance(executor(scheduler="tcp://127.0.0.1:1"), DaskExecutor)
    with pytest.raises(ExperimentError, match="exclude"):
        executor(scheduler="tcp://127.0.0.1:1", dask_local=2)
    with pytest.raises(ExperimentError, match="at least 1 worker"):
        executor(dask_local=0)


def test_joblib_maps_every_task() -> None:
    assert sorted(JoblibExecutor(2).map(_times, [1, 2, 3], shared=5)) == [5, 10, 15]


def test_without_distributed_the_message_says_what_to_install(monkeypatch: Any) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if not installed
    with pytest.raises(ExperimentError, match=r"pip install 'dsttr\[cluster\]'"):
        list(DaskExecutor(local=1).map(_times, [1], shared=1))


@pytest.fixture(scope="module")
def dask() -> Iterator[DaskExecutor]:
    pytest.importorskip("distributed")  # the optional cluster extra
    ex = DaskExecutor(local=2)
    yield ex
    ex.close()


def _study(runner: Any, **kw: Any) -> Any:
    return run_study(ARMS, DATA, folds=3, n_train=40, step=10, costs=FakeCosts(), agents=FAKE,
                     runner=runner, **kw)


def test_dask_equals_local(dask: DaskExecutor) -> None:
    assert sorted(dask.map(_times, [1, 2, 3], shared=7)) == [7, 14, 21]
    local = _study(SerialExecutor())
    assert _study(dask) == local == _study(JoblibExecutor(2))
    assert dask.client().scheduler_info()["workers"].__len__() == 2


def test_dask_resumes_from_a_local_journal(dask: DaskExecutor, tmp_path: Any) -> None:
    journal = tmp_path / "folds.jsonl"
    run_study(ARMS[:1], DATA, folds=2, n_train=40, step=10, costs=FakeCosts(), agents=FAKE,
              runner=SerialExecutor(), journal=journal)
    calls: list[int] = []
    r = _study(dask, journal=journal, progress=lambda f, d, t: calls.append(d))
    assert len(calls) == 4 and r == _study(SerialExecutor())


def test_an_unreachable_scheduler_is_one_error() -> None:
    pytest.importorskip("distributed")
    ex = DaskExecutor("tcp://127.0.0.1:9", timeout=1.0)
    with pytest.raises(ExperimentError, match="cannot reach the Dask scheduler"):
        list(ex.map(_times, [1], shared=1))


def test_real_dialogues_on_dask_equal_local(dask: DaskExecutor) -> None:
    from tutoring.studydata import load_study_data

    data = load_study_data()
    kw: dict[str, Any] = {"folds": 2, "n_train": 6, "step": 3}
    arms = [Condition.parse("T+UC+CD"), Condition.parse("L+UC-CD")]
    assert run_study(arms, data, runner=dask, **kw) == run_study(arms, data, n_jobs=1, **kw)
