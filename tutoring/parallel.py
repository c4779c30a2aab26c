"""Where a study's folds run: in this process, in local worker processes (joblib's loky),
or on a Dask cluster (``distributed``, the optional ``cluster`` extra).

Every executor maps a task function over tasks and yields the results as they finish, in
any order; the caller sorts them. A fold's result depends only on its task, so every
executor gives the same numbers (law ``test_dask_equals_local``). The data every task
shares is sent once: joblib memory-maps its large arrays for the workers, Dask scatters
it to every worker.

>>> ex = executor(workers=1)
>>> sorted(ex.map(lambda shared, t: shared * t, [1, 2, 3], shared=10))
[10, 20, 30]
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Protocol, TypeVar

import attrs

from tutoring.results import ExperimentError

__all__ = ["DaskExecutor", "Executor", "JoblibExecutor", "SerialExecutor", "executor",
           "workers_for"]

T = TypeVar("T")
R = TypeVar("R")

MISSING_DASK = ("running on a Dask cluster needs the 'distributed' package "
                "(pip install 'dsttr[cluster]')")


class Executor(Protocol):
    """Runs ``fn(shared, task)`` for every task, yielding results as they finish."""

    def map(self, fn: Callable[[Any, T], R], tasks: Sequence[T], *, shared: Any) -> Iterator[R]:
        ...

    def describe(self) -> str:
        """Where the tasks run, for the user (``"2 local processes"``)."""
        ...


def workers_for(n_jobs: int) -> int:
    """Worker processes for ``n_jobs`` (negative: every core).

    >>> workers_for(3), workers_for(-1) == (os.cpu_count() or 1)
    (3, True)
    """
    return (os.cpu_count() or 1) if n_jobs < 0 else max(1, n_jobs)


@attrs.frozen
class SerialExecutor:
    """Every task in this process, in order."""

    def map(self, fn: Callable[[Any, T], R], tasks: Sequence[T], *, shared: Any) -> Iterator[R]:
        return (fn(shared, t) for t in tasks)

    def describe(self) -> str:
        return "this process"


@attrs.frozen
class JoblibExecutor:
    """``workers`` local processes (joblib's loky backend)."""

    workers: int

    def map(self, fn: Callable[[Any, T], R], tasks: Sequence[T], *, shared: Any) -> Iterator[R]:
        from joblib import Parallel, delayed

        if self.workers == 1 or len(tasks) <= 1:
            return SerialExecutor().map(fn, tasks, shared=shared)
        n = min(self.workers, len(tasks))
        out: Iterator[R] = Parallel(n_jobs=n, backend="loky", return_as="generator_unordered")(
            delayed(fn)(shared, t) for t in tasks
        )
        return out

    def describe(self) -> str:
        return f"{self.workers} local process{'es' if self.workers != 1 else ''}"


def _distributed() -> Any:
    try:
        import distributed  # optional: the cluster extra
    except ImportError:
        raise ExperimentError(MISSING_DASK) from None
    return distributed


@attrs.define
class DaskExecutor:
    """A Dask cluster: the scheduler at ``address`` (``tcp://host:8786``), or, with
    ``local`` workers, a ``distributed.LocalCluster`` of that many single-threaded worker
    processes started here and closed when the executor is."""

    address: str | None = None
    local: int | None = None
    timeout: float = 20.0
    """Seconds to wait for the scheduler."""
    _client: Any = attrs.field(default=None, init=False, repr=False)
    _cluster: Any = attrs.field(default=None, init=False, repr=False)

    def __attrs_post_init__(self) -> None:
        if (self.address is None) == (self.local is None):
            raise ExperimentError("a Dask executor needs a scheduler address or a number of "
                                  "local workers (one of them)")
        if self.local is not None and self.local < 1:
            raise ExperimentError(f"a local Dask cluster needs at least 1 worker, got {self.local}")

    def client(self) -> Any:
        if self._client is None:
            distributed = _distributed()
            if self.local is not None:
                self._cluster = distributed.LocalCluster(
                    n_workers=self.local, threads_per_worker=1, processes=True,
                    dashboard_address=None, silence_logs=logging.ERROR,
                )
                self._client = distributed.Client(self._cluster)
            else:
                try:
                    self._client = distributed.Client(self.address, timeout=f"{self.timeout}s")
                except (OSError, TimeoutError) as exc:
                    raise ExperimentError(
                        f"cannot reach the Dask scheduler at {self.address}: {exc}") from None
        return self._client

    def map(self, fn: Callable[[Any, T], R], tasks: Sequence[T], *, shared: Any) -> Iterator[R]:
        if not tasks:
            return iter(())
        client = self.client()
        distributed = _distributed()
        data = client.scatter(shared, broadcast=True)
        futures = [client.submit(fn, data, t, pure=False) for t in tasks]

        def results() -> Iterator[R]:
            try:
                for f in distributed.as_completed(futures):
                    yield f.result()
            finally:
                client.cancel(futures)

        return results()

    def describe(self) -> str:
        if self.local is not None:
            return f"a local Dask cluster of {self.local} workers"
        return f"the Dask cluster at {self.address}"

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None


def executor(workers: int = 1, *, scheduler: str | None = None,
             dask_local: int | None = None) -> Executor:
    """The executor for the options: a Dask cluster when ``scheduler`` (an address) or
    ``dask_local`` (workers of a local cluster) is given, else ``workers`` local
    processes (1: this process)."""
    if scheduler is not None and dask_local is not None:
        raise ExperimentError("a Dask scheduler address and a local Dask cluster exclude "
                              "each other")
    if scheduler is not None or dask_local is not None:
        return DaskExecutor(scheduler, dask_local)
    return SerialExecutor() if workers <= 1 else JoblibExecutor(workers)
