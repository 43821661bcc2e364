"""The job runner of one server process: claims queued jobs, runs each in a worker process.

A thread of the server process (one per uvicorn worker) loops every quarter second:

- it claims queued jobs from the store while fewer than ``FORMATION_JOB_WORKERS`` of its
  own run, and starts one fresh worker process (spawn) per job — the process ends with
  the job, so whatever a large job allocated goes back to the system;
- it stops a worker (SIGKILL) whose job was cancelled or ran past its time limit, and
  records which;
- it marks failed a job whose worker ended without an answer (killed by the kernel, …);
- it beats for its running jobs, and re-queues or fails jobs whose owner stopped beating
  (a server killed mid-job, see :meth:`service.jobs.store.JobStore.recover`);
- it deletes finished jobs older than ``FORMATION_JOB_TTL``.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import socket
import threading
import time
import uuid
from dataclasses import dataclass
from typing import Any

from ..settings import Settings
from .problems import time_limit, worker_crashed
from .store import JobStore

__all__ = ["JobRunner"]

log = logging.getLogger("formation.jobs")

#: seconds between two passes of the runner's loop (a submit wakes it at once)
TICK = 0.25
#: seconds between heartbeats, and between recovery and expiry sweeps
BEAT = 2.0
SWEEP = 5.0


@dataclass
class _Running:
    process: Any
    attempt: int
    started: float
    time_limit: float


class JobRunner:
    """Runs this server process's share of the jobs (see the module docstring)."""

    def __init__(self, store: JobStore, settings: Settings) -> None:
        self.store = store
        self.settings = settings
        self.owner = f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:8]}"
        self.running: dict[str, _Running] = {}
        self.wake = threading.Event()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._context = multiprocessing.get_context("spawn")
        self._values = settings.model_dump()
        self._last_beat = self._last_sweep = 0.0
        # a worker process started ahead, its imports done, waiting for its job on a pipe
        self._spare: tuple[Any, Any] | None = None

    def start(self) -> None:
        """Recover what a dead server left running, then start the loop."""
        if self._thread is not None:
            return
        self._sweep()
        self._thread = threading.Thread(target=self._loop, name="formation-jobs", daemon=True)
        self._thread.start()

    def close(self) -> None:
        """Stop the loop and the workers; their jobs go back to the queue (not counted)."""
        self._stop.set()
        self.wake.set()
        if self._thread is not None:
            self._thread.join(timeout=10)
        for job_id, run in list(self.running.items()):
            run.process.kill()
            run.process.join(timeout=5)
            self.store.release(job_id, run.attempt)
        self.running.clear()
        if self._spare is not None:
            process, conn = self._spare
            conn.close()
            process.kill()
            process.join(timeout=5)
            self._spare = None

    def _loop(self) -> None:
        while not self._stop.is_set():
            try:
                self._tick()
            except Exception:  # pragma: no cover - a store hiccup must not end the runner
                log.exception("job runner pass failed")
            self.wake.wait(TICK)
            self.wake.clear()

    def _tick(self) -> None:
        now = time.time()
        for job_id, run in list(self.running.items()):
            self._watch(job_id, run, now)
        if now - self._last_beat >= BEAT:
            self._last_beat = now
            self.store.beat(self.owner, list(self.running))
        if now - self._last_sweep >= SWEEP:
            self._sweep()
        while len(self.running) < self.settings.job_workers and not self._stop.is_set():
            job = self.store.claim(self.owner)
            if job is None:
                break
            process = self._start(job.id, job.attempt)
            self.running[job.id] = _Running(process, job.attempt, time.time(), job.time_limit)
        if self.settings.job_warm_worker and self._spare is None and not self._stop.is_set():
            self._spare = self._new_spare()

    def _start(self, job_id: str, attempt: int) -> Any:
        """A worker process for the job: the spare when there is one alive, else a new one."""
        if self._spare is not None:
            process, conn = self._spare
            self._spare = None
            if process.is_alive():
                try:
                    conn.send((job_id, attempt))
                    conn.close()
                    return process
                except OSError:  # pragma: no cover - the spare died just now
                    pass
            process.kill()
        process = self._context.Process(
            target=_run_job,
            args=(self._values, job_id, attempt, os.getpid()),
            name=f"formation-job-{job_id[:8]}",
        )
        process.start()
        return process

    def _new_spare(self) -> tuple[Any, Any]:
        ours, theirs = self._context.Pipe()
        process = self._context.Process(
            target=_spare_worker, args=(self._values, theirs, os.getpid()), name="formation-job"
        )
        process.start()
        theirs.close()
        return process, ours

    def _watch(self, job_id: str, run: _Running, now: float) -> None:
        process = run.process
        if not process.is_alive():
            process.join()
            job = self.store.get(job_id)
            if job is not None and job.status == "running" and job.attempt == run.attempt:
                self.store.fail(job_id, worker_crashed(process.exitcode), attempt=run.attempt)
            del self.running[job_id]
            return
        job = self.store.get(job_id)
        if job is None or job.cancel_requested:
            process.kill()
            process.join()
            self.store.cancelled(job_id, run.attempt)
            del self.running[job_id]
        elif now - run.started > run.time_limit:
            process.kill()
            process.join()
            self.store.fail(job_id, time_limit(run.time_limit), attempt=run.attempt)
            del self.running[job_id]

    def _sweep(self) -> None:
        self._last_sweep = time.time()
        for job_id, status in self.store.recover(self.settings.job_stale_after):
            log.warning("job %s was left running by a stopped server: now %s", job_id, status)
        self.store.expire(self.settings.job_ttl)


def _run_job(values: dict[str, Any], job_id: str, attempt: int, parent: int) -> None:
    from .worker import run_job

    run_job(values, job_id, attempt, parent)


def _spare_worker(values: dict[str, Any], conn: Any, parent: int) -> None:
    from .worker import prepare, run_job, watch_parent

    watch_parent(parent)
    prepare()  # the imports, before the job is known
    try:
        job_id, attempt = conn.recv()
    except EOFError:  # the runner closed: no job for this spare
        return
    conn.close()
    run_job(values, job_id, attempt, parent, watching=True)
