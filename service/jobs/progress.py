"""Progress of the job this worker process runs (a no-op outside a job worker).

A designer call that can say how far it is (a study on :func:`designer.parallel.run_tasks`)
passes :func:`report` as its ``progress``; in a job worker it lands in the store, elsewhere
(the synchronous path) it costs a function call.
"""

from __future__ import annotations

from collections.abc import Callable

__all__ = ["report", "set_reporter", "task_progress", "in_job"]

_reporter: Callable[[float, str, str], None] | None = None


def set_reporter(reporter: Callable[[float, str, str], None] | None) -> None:
    global _reporter
    _reporter = reporter


def in_job() -> bool:
    """Whether this process is running a job (a job worker's reporter is set)."""
    return _reporter is not None


def report(fraction: float, stage: str = "running", message: str = "") -> None:
    """Record that the job is ``fraction`` (0..1) done, in ``stage``."""
    if _reporter is not None:
        _reporter(fraction, stage, message)


def task_progress(stage: str, start: float = 0.0, end: float = 1.0) -> Callable[[int, int], None]:
    """A ``progress(done, total)`` for run_tasks mapping tasks done onto ``start..end``."""

    def progress(done: int, total: int) -> None:
        share = done / total if total else 1.0
        report(start + (end - start) * share, stage, f"{done} of {total} tasks done")

    return progress
