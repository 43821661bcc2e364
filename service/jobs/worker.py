"""The job worker process: one job, then exit (so its memory goes back to the system).

Started by :class:`service.jobs.runner.JobRunner` with the *spawn* method.  It builds the
application with the server's settings (no API keys: the job was authorised when it was
submitted; bodies parsed in this process), answers the job's request through it
(:func:`service.jobs.invoke.call_app`), and stores the answer under its attempt.  It stops
by itself when the server that started it is gone.
"""

from __future__ import annotations

import os
import threading
import time
from typing import Any

__all__ = ["run_job"]

#: progress is written at most this often (seconds), except the first and the last
PROGRESS_INTERVAL = 0.25


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(0.5)
        if os.getppid() != parent:
            os._exit(3)  # the server is gone: nobody will read the answer of this attempt


def watch_parent(parent: int) -> None:
    """End this process (in a thread) as soon as the server process ``parent`` is gone."""
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()


def prepare() -> None:
    """Import what a job needs (the application and the designer), ahead of the job."""
    from .. import app, routing  # noqa: F401


def job_app(settings: Any) -> Any:
    """The application a job is answered by: the endpoint table's routes, as the server's.

    Built by :func:`service.app.build_app` like :func:`service.main.create_app`'s, without
    the jobs router and the pages (so this module does not import the server's).
    """
    from ..app import build_app
    from ..routing import ROUTERS, SERVED

    return build_app(settings, ROUTERS, pages=False, served=SERVED)


def run_job(
    settings_values: dict[str, Any],
    job_id: str,
    attempt: int,
    parent: int,
    *,
    watching: bool = False,
) -> None:
    """Answer job ``job_id`` (attempt ``attempt``) and store the answer."""
    if not watching:
        watch_parent(parent)
    from ..app import limit_blas_threads
    from ..settings import Settings
    from . import progress
    from .store import open_store

    values = {**settings_values, "api_keys": None, "process_decode_bytes": 0}
    settings = Settings(**values)
    limit_blas_threads(settings.blas_threads)
    store = open_store(settings.database_url, settings.data_dir)
    job = store.get(job_id)
    if job is None or job.status != "running" or job.attempt != attempt:
        return
    last = [0.0]

    def reporter(fraction: float, stage: str, message: str) -> None:
        now = time.monotonic()
        if now - last[0] >= PROGRESS_INTERVAL or fraction >= 1.0:
            last[0] = now
            store.progress(job_id, attempt, fraction, stage, message)

    store.progress(job_id, attempt, 0.0, "running", f"attempt {attempt}, pid {os.getpid()}")
    progress.set_reporter(reporter)
    from .invoke import call_app

    status, media_type, answer = call_app(job_app(settings), job.endpoint, store.body(job_id))
    progress.set_reporter(None)
    store.finish(job_id, attempt, status=status, media_type=media_type, answer=answer)
