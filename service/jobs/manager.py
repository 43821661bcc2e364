"""The jobs of one application: its store and its runner, opened on first use."""

from __future__ import annotations

import asyncio
import threading
from pathlib import Path
from typing import Any

import orjson

from ..settings import Settings
from .problems import problem_text
from .runner import JobRunner
from .store import JobStore, open_store

__all__ = ["Jobs", "jobs_of", "close_jobs", "store_exists", "run_as_job"]

_lock = threading.Lock()


class Jobs:
    def __init__(self, settings: Settings) -> None:
        self.store: JobStore = open_store(settings.database_url, settings.data_dir)
        self.runner = JobRunner(self.store, settings)
        self.runner.start()

    def close(self) -> None:
        self.runner.close()


def store_exists(settings: Settings) -> bool:
    """Whether jobs may have been kept before (then a start must recover them)."""
    return bool(settings.database_url) or (Path(settings.data_dir) / "jobs.sqlite3").exists()


def jobs_of(app: Any) -> Jobs:
    """The application's jobs, opened (and the runner started) on first use."""
    jobs = getattr(app.state, "jobs", None)
    if jobs is None:
        with _lock:
            jobs = getattr(app.state, "jobs", None)
            if jobs is None:
                jobs = Jobs(app.state.settings)
                app.state.jobs = jobs
    return jobs  # type: ignore[no-any-return]


def close_jobs(app: Any) -> None:
    jobs = getattr(app.state, "jobs", None)
    if jobs is not None:
        jobs.close()
        app.state.jobs = None


async def run_as_job(app: Any, endpoint: str, body: bytes) -> tuple[str, int, str, bytes]:
    """Answer ``POST endpoint`` with ``body`` in a job worker and wait for it (a large
    synchronous request, ``FORMATION_WORKER_AGENTS``): ``(job id, status, media type, body)``.

    The job is an ordinary one (listed, kept under its id); a job that ends without an
    answer of the endpoint (time limit, crash) gives its problem document.
    """
    jobs = jobs_of(app)
    settings = app.state.settings
    job, _ = await asyncio.to_thread(
        jobs.store.submit,
        endpoint,
        body,
        time_limit=settings.job_time_limit,
        max_attempts=settings.job_max_attempts,
    )
    jobs.runner.wake.set()
    delay = 0.02
    while True:
        await asyncio.sleep(delay)
        delay = min(delay * 1.5, 0.25)
        current = await asyncio.to_thread(jobs.store.get, job.id)
        if current is None or current.done:
            break
    stored = await asyncio.to_thread(jobs.store.result, job.id)
    if stored is not None:
        return (job.id, *stored)
    return (job.id, *_problem(current))


def _problem(job: Any) -> tuple[int, str, bytes]:
    """The problem document of a job that ended without its endpoint's answer."""
    if job is not None and job.error:
        try:
            status = int(orjson.loads(job.error)["status"])
        except (orjson.JSONDecodeError, KeyError, TypeError, ValueError):
            status = 500
        return status, "application/problem+json", job.error.encode()
    detail = "the job answering this request was cancelled or expired before it finished."
    text = problem_text(409, "job_cancelled", "Job cancelled", detail)
    return 409, "application/problem+json", text.encode()
