"""Run many independent tasks on an engine: serial, a process pool, or a Dask cluster.

One function, :func:`run_tasks`, is the only place the designer fans work out.  A study
(``designer.robustness``) or a large design by groups hands it a picklable function and a
list of items; the engine is chosen by the caller:

``None``
    a :class:`concurrent.futures.ProcessPoolExecutor` started with the *spawn* method (a
    fork of a multi-threaded server can deadlock; spawn cannot), ``workers`` processes
    (default ``min(2, os.cpu_count())``), shut down when the call returns.
``"serial"``
    a plain loop in this process (tests, debugging, tiny inputs).
an :class:`concurrent.futures.Executor`
    used as it is and left running (a caller that keeps a pool between calls).
a ``dask.distributed.Client``
    ``client.map`` on the cluster it is connected to, left connected.
a string
    the address of a Dask scheduler (``"tcp://host:8786"``): a client is connected for
    the call and closed after it.

Dask is imported only for the last two, so it is needed only by those who use it.

Results come back in input order.  The first task that raises stops the call: the
remaining tasks are cancelled and the task's own exception is raised again, its
``task_index`` attribute (and a note) naming the item, so a :class:`DesignError` keeps
its class and its problem+json mapping.  ``progress(done, total)`` is called in the
calling process as tasks finish (``done`` counts the weights of the finished tasks when
``weights`` are given, e.g. the sizes of chunks).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
from collections.abc import Callable, Iterable, Sequence
from typing import Any, TypeVar

from .errors import InvalidInputError

__all__ = ["run_tasks", "default_workers", "TaskEngine"]

T = TypeVar("T")
R = TypeVar("R")

#: What ``engine=`` accepts (a Dask client or an executor is passed as an object).
TaskEngine = Any

Progress = Callable[[int, int], None]


def default_workers() -> int:
    """``min(2, os.cpu_count())``: the process pool's size when none is asked for."""
    return max(1, min(2, os.cpu_count() or 1))


def run_tasks(
    fn: Callable[[T], R],
    items: Iterable[T],
    *,
    engine: TaskEngine = None,
    workers: int | None = None,
    progress: Progress | None = None,
    weights: Sequence[int] | None = None,
) -> list[R]:
    """``[fn(item) for item in items]`` on an engine, in input order.

    Parameters
    ----------
    fn : callable
        A function of one item.  For a process pool or Dask it must be picklable: a
        module-level function (or a :func:`functools.partial` of one).
    items : iterable
        The inputs; each is sent to a worker as it is (pickled).
    engine : None, "serial", Executor, dask.distributed.Client or str
        Where to run (see the module docstring).
    workers : int, optional
        Size of the process pool started for ``engine=None`` (default
        :func:`default_workers`); ignored by the other engines.
    progress : callable, optional
        ``progress(done, total)``, called once with ``done = 0`` and then after each
        finished task, in the calling process; ``done`` never decreases and ends at
        ``total``.
    weights : sequence of int, optional
        One non-negative weight per item (default 1 each): what ``progress`` counts.

    Returns
    -------
    list
        ``fn(items[i])`` at position ``i``.

    Raises
    ------
    InvalidInputError
        An unknown engine, ``workers < 1``, or weights that do not match the items.
    Exception
        The first exception raised by a task, with ``task_index`` set to its item's index.
    """
    tasks = list(items)
    sizes = _weights(weights, len(tasks))
    total = sum(sizes)
    report = _Reporter(progress, total)
    if not tasks:
        return []
    if workers is not None and (isinstance(workers, bool) or int(workers) < 1):
        raise InvalidInputError(f"workers must be a positive integer, got {workers!r}")

    if engine is None:
        n_workers = min(int(workers) if workers is not None else default_workers(), len(tasks))
        context = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=context) as pool:
            return _run_executor(pool, fn, tasks, sizes, report)
    if isinstance(engine, str):
        if engine == "serial":
            return _run_serial(fn, tasks, sizes, report)
        client = _dask_client(engine)
        try:
            return _run_dask(client, fn, tasks, sizes, report)
        finally:
            client.close()
    if isinstance(engine, cf.Executor):
        return _run_executor(engine, fn, tasks, sizes, report)
    if _is_dask_client(engine):
        return _run_dask(engine, fn, tasks, sizes, report)
    raise InvalidInputError(
        f"unknown engine {engine!r}: use None (a process pool), 'serial', an Executor, "
        "a dask.distributed.Client or a Dask scheduler address"
    )


class _Reporter:
    """Counts finished weight and calls ``progress`` (never backwards)."""

    def __init__(self, progress: Progress | None, total: int) -> None:
        self.progress = progress
        self.total = total
        self.done = 0
        if progress is not None:
            progress(0, total)

    def add(self, weight: int) -> None:
        self.done += weight
        if self.progress is not None:
            self.progress(self.done, self.total)


def _weights(weights: Sequence[int] | None, n: int) -> list[int]:
    if weights is None:
        return [1] * n
    sizes = [int(w) for w in weights]
    if len(sizes) != n:
        raise InvalidInputError(f"weights has {len(sizes)} entries for {n} items: give one each")
    if any(w < 0 for w in sizes):
        raise InvalidInputError("weights must be non-negative")
    return sizes


def _failed(exc: BaseException, index: int, total: int) -> BaseException:
    """The task's exception, naming its item (the class is kept for error mappings)."""
    try:
        exc.task_index = index  # type: ignore[attr-defined]
    except AttributeError:  # pragma: no cover - exceptions with __slots__
        pass
    exc.add_note(f"raised by task {index} of {total} (run_tasks)")
    return exc


def _run_serial(
    fn: Callable[[T], R], tasks: list[T], sizes: list[int], report: _Reporter
) -> list[R]:
    results: list[R] = []
    for index, item in enumerate(tasks):
        try:
            results.append(fn(item))
        except Exception as exc:
            raise _failed(exc, index, len(tasks)) from None
        report.add(sizes[index])
    return results


def _run_executor(
    pool: cf.Executor, fn: Callable[[T], R], tasks: list[T], sizes: list[int], report: _Reporter
) -> list[R]:
    futures = {pool.submit(fn, item): index for index, item in enumerate(tasks)}
    results: list[Any] = [None] * len(tasks)
    try:
        for future in cf.as_completed(futures):
            index = futures[future]
            exc = future.exception()
            if exc is not None:
                raise _failed(exc, index, len(tasks)) from None
            results[index] = future.result()
            report.add(sizes[index])
    finally:
        for future in futures:
            future.cancel()
    return results


def _is_dask_client(engine: object) -> bool:
    cls = type(engine)
    return cls.__name__ == "Client" and cls.__module__.startswith("distributed")


def _dask_client(address: str) -> Any:
    try:
        from distributed import Client
    except ImportError as err:  # pragma: no cover - distributed is a dependency
        raise InvalidInputError(
            f"engine {address!r} is a Dask scheduler address, but dask.distributed is not "
            "installed: pip install 'dask[distributed]'"
        ) from err
    return Client(address)


def _run_dask(
    client: Any, fn: Callable[[T], R], tasks: list[T], sizes: list[int], report: _Reporter
) -> list[R]:
    from distributed import as_completed

    # pure=False: every item is a task of its own, even when two items are equal
    futures = client.map(fn, tasks, pure=False)
    index_of = {future.key: index for index, future in enumerate(futures)}
    results: list[Any] = [None] * len(tasks)
    try:
        for future in as_completed(futures):
            index = index_of[future.key]
            if future.status == "error":
                exc = future.exception()
                raise _failed(exc, index, len(tasks)) from None
            results[index] = future.result()
            report.add(sizes[index])
    finally:
        client.cancel(futures)
    return results
