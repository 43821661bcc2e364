"""The jobs of one application: its store and its runner, opened on first use."""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Any

from ..settings import Settings
from .runner import JobRunner
from .store import JobStore, open_store

__all__ = ["Jobs", "jobs_of", "close_jobs", "store_exists"]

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
