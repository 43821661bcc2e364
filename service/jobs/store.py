"""The durable job store: SQLite by default (WAL mode), Postgres through the same interface.

One table, ``jobs``.  Every state change is one SQL statement whose ``WHERE`` names the
state it leaves (``status = 'running' AND attempt = ?``), so several uvicorn workers, the
job worker processes and a server restarting after a crash can all write at once without
a job running twice or a late writer overwriting a newer state:

- :meth:`JobStore.claim` moves the oldest queued job to ``running`` for one owner
  (SQLite serialises it with ``BEGIN IMMEDIATE``; Postgres with ``FOR UPDATE SKIP LOCKED``);
- a worker's :meth:`JobStore.finish` only lands while its attempt is still the job's;
- :meth:`JobStore.recover` finds jobs whose owner stopped beating (a server killed
  mid-job) and re-queues them while attempts remain, or marks them failed — never left
  ``running``.

Request bodies and answers are stored with their large arrays in binary
(:mod:`service.jobs.packing`), zlib-compressed (``BLOB``/``BYTEA``), never as JSON text
columns; they read back byte for byte.  SQLite needs nothing; Postgres needs ``psycopg``
(``pip install 'formation-designer[postgres]'``) and a ``postgresql://`` URL in
``FORMATION_DATABASE_URL``.
"""

from __future__ import annotations

import contextlib
import hashlib
import sqlite3
import time
import uuid
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .packing import pack, unpack

__all__ = ["Job", "Kept", "JobStore", "STATES", "FINISHED", "open_store", "body_digest"]

#: every state a job can be in
STATES = ("queued", "running", "succeeded", "failed", "cancelled")
FINISHED = ("succeeded", "failed", "cancelled")

_COLUMNS = (
    "id, endpoint, status, stage, fraction, message, created, started, finished, heartbeat, "
    "owner, attempt, max_attempts, time_limit, cancel_requested, idempotency_key, digest, "
    "error, result_status, result_type, result_size"
)

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY,
    endpoint TEXT NOT NULL,
    body {blob} NOT NULL,
    status TEXT NOT NULL,
    stage TEXT NOT NULL DEFAULT 'queued',
    fraction {real} NOT NULL DEFAULT 0,
    message TEXT NOT NULL DEFAULT '',
    created {real} NOT NULL,
    started {real},
    finished {real},
    heartbeat {real},
    owner TEXT,
    attempt INTEGER NOT NULL DEFAULT 0,
    max_attempts INTEGER NOT NULL DEFAULT 2,
    time_limit {real} NOT NULL,
    cancel_requested INTEGER NOT NULL DEFAULT 0,
    idempotency_key TEXT UNIQUE,
    digest TEXT NOT NULL,
    error TEXT,
    result {blob},
    result_status INTEGER,
    result_type TEXT,
    result_size INTEGER
);
CREATE INDEX IF NOT EXISTS jobs_status_created ON jobs (status, created);
CREATE INDEX IF NOT EXISTS jobs_created ON jobs (created, id);
CREATE TABLE IF NOT EXISTS designs (
    id TEXT PRIMARY KEY,
    endpoint TEXT NOT NULL,
    body {blob} NOT NULL,
    result {blob} NOT NULL,
    result_type TEXT NOT NULL,
    result_size INTEGER NOT NULL,
    created {real} NOT NULL
);
CREATE INDEX IF NOT EXISTS designs_created ON designs (created);
"""


@dataclass(frozen=True)
class Kept:
    """A kept answer: the request that made it and the answer itself (decompressed)."""

    id: str
    endpoint: str
    body: bytes
    answer: bytes
    media_type: str
    created: float


@dataclass(frozen=True)
class Job:
    """One row of the store, without the body and the answer (read those on demand)."""

    id: str
    endpoint: str
    status: str
    stage: str
    fraction: float
    message: str
    created: float
    started: float | None
    finished: float | None
    heartbeat: float | None
    owner: str | None
    attempt: int
    max_attempts: int
    time_limit: float
    cancel_requested: bool
    idempotency_key: str | None
    digest: str
    error: str | None  # problem+json text of a failed job
    result_status: int | None
    result_type: str | None
    result_size: int | None

    @property
    def done(self) -> bool:
        return self.status in FINISHED


def _stored(text: bytes) -> bytes:
    """What a column holds: the JSON with its large arrays in binary (packing), zlib'd."""
    return zlib.compress(pack(text), 6)


def _read(value: Any) -> bytes:
    return unpack(zlib.decompress(bytes(value)))


def body_digest(endpoint: str, body: bytes) -> str:
    """What identifies a submission for idempotency: the endpoint and the body's bytes."""
    return hashlib.sha256(endpoint.encode() + b"\0" + body).hexdigest()


def open_store(database_url: str | None, data_dir: str | Path) -> JobStore:
    """The store the settings name: Postgres for a ``postgresql://`` URL, else SQLite.

    SQLite's file is ``<data_dir>/jobs.sqlite3`` unless the URL is ``sqlite:///<path>``.
    """
    url = (database_url or "").strip()
    if url.startswith(("postgresql://", "postgres://")):
        return JobStore(_Postgres(url))
    if url.startswith("sqlite:///"):
        return JobStore(_SQLite(Path(url[len("sqlite:///") :])))
    if url:
        raise ValueError(
            f"FORMATION_DATABASE_URL must start with postgresql:// or sqlite:///, got "
            f"{url.split(':', 1)[0]}://…"
        )
    return JobStore(_SQLite(Path(data_dir) / "jobs.sqlite3"))


class _SQLite:
    """One short-lived connection per operation (safe across threads and processes)."""

    placeholder = "?"
    blob, real = "BLOB", "REAL"

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        with self.connect() as db:
            db.execute("PRAGMA journal_mode=WAL")

    @contextlib.contextmanager
    def connect(self, write: bool = False) -> Iterator[Any]:
        db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
        try:
            db.execute("PRAGMA busy_timeout = 30000")
            db.execute("PRAGMA synchronous = NORMAL")
            if write:
                db.execute("BEGIN IMMEDIATE")
                try:
                    yield db
                except BaseException:
                    db.execute("ROLLBACK")
                    raise
                db.execute("COMMIT")
            else:
                yield db
        finally:
            db.close()

    def claim_sql(self) -> str:
        return (
            "UPDATE jobs SET status = 'running', stage = 'starting', owner = ?, started = ?, "
            "heartbeat = ?, attempt = attempt + 1 WHERE id = (SELECT id FROM jobs WHERE "
            "status = 'queued' AND cancel_requested = 0 ORDER BY created, id LIMIT 1) "
            f"AND status = 'queued' RETURNING {_COLUMNS}"
        )

    def script(self, db: Any, sql: str) -> None:
        db.executescript(sql)

    @staticmethod
    def integrity_error() -> type[Exception]:
        return sqlite3.IntegrityError


class _Postgres:
    """psycopg 3, one connection per operation."""

    placeholder = "%s"
    blob, real = "BYTEA", "DOUBLE PRECISION"

    def __init__(self, url: str) -> None:
        try:
            import psycopg
        except ImportError as err:  # pragma: no cover - depends on the installation
            raise RuntimeError(
                "FORMATION_DATABASE_URL names Postgres but psycopg is not installed: "
                "pip install 'formation-designer[postgres]'"
            ) from err
        self.psycopg = psycopg
        self.url = url

    @contextlib.contextmanager
    def connect(self, write: bool = False) -> Iterator[Any]:
        with self.psycopg.connect(self.url, autocommit=not write) as db:
            yield db

    def claim_sql(self) -> str:
        return (
            "UPDATE jobs SET status = 'running', stage = 'starting', owner = %s, started = %s, "
            "heartbeat = %s, attempt = attempt + 1 WHERE id = (SELECT id FROM jobs WHERE "
            "status = 'queued' AND cancel_requested = 0 ORDER BY created, id LIMIT 1 "
            f"FOR UPDATE SKIP LOCKED) AND status = 'queued' RETURNING {_COLUMNS}"
        )

    def script(self, db: Any, sql: str) -> None:
        for statement in sql.split(";"):
            if statement.strip():
                db.execute(statement)

    def integrity_error(self) -> type[Exception]:
        return self.psycopg.errors.UniqueViolation  # type: ignore[no-any-return]


class JobStore:
    """Jobs and their answers (see the module docstring)."""

    def __init__(self, backend: _SQLite | _Postgres) -> None:
        self.backend = backend
        with backend.connect() as db:  # executescript manages its own transaction
            backend.script(db, _SCHEMA.format(blob=backend.blob, real=backend.real))

    @property
    def kind(self) -> str:
        return "postgres" if isinstance(self.backend, _Postgres) else "sqlite"

    def _sql(self, sql: str) -> str:
        return sql if self.backend.placeholder == "?" else sql.replace("?", "%s")

    def _one(self, sql: str, args: tuple = (), *, write: bool = False) -> Any:
        with self.backend.connect(write=write) as db:
            return db.execute(self._sql(sql), args).fetchone()

    def _run(self, sql: str, args: tuple = ()) -> int:
        with self.backend.connect(write=True) as db:
            return int(db.execute(self._sql(sql), args).rowcount)

    # -- submitting and reading ---------------------------------------------------------

    def submit(
        self,
        endpoint: str,
        body: bytes,
        *,
        time_limit: float,
        max_attempts: int = 2,
        idempotency_key: str | None = None,
        now: float | None = None,
    ) -> tuple[Job, bool]:
        """A new queued job, or the job already submitted under ``idempotency_key``.

        Returns ``(job, created)``.  A key reused for a different endpoint or body raises
        :class:`IdempotencyConflict`.
        """
        digest = body_digest(endpoint, body)
        if idempotency_key is not None:
            existing = self.by_key(idempotency_key)
            if existing is not None:
                return self._same_submission(existing, digest), False
        job_id = uuid.uuid4().hex
        stamp = time.time() if now is None else now
        try:
            self._run(
                "INSERT INTO jobs (id, endpoint, body, status, created, time_limit, "
                "max_attempts, idempotency_key, digest) VALUES (?, ?, ?, 'queued', ?, ?, ?, ?, ?)",
                (
                    job_id,
                    endpoint,
                    _stored(body),
                    stamp,
                    float(time_limit),
                    int(max_attempts),
                    idempotency_key,
                    digest,
                ),
            )
        except self.backend.integrity_error():  # a concurrent submit with the same key won
            existing = self.by_key(idempotency_key) if idempotency_key else None
            if existing is None:  # pragma: no cover - a unique id collided
                raise
            return self._same_submission(existing, digest), False
        job = self.get(job_id)
        assert job is not None
        return job, True

    @staticmethod
    def _same_submission(job: Job, digest: str) -> Job:
        if job.digest != digest:
            raise IdempotencyConflict(job)
        return job

    def get(self, job_id: str) -> Job | None:
        row = self._one(f"SELECT {_COLUMNS} FROM jobs WHERE id = ?", (job_id,))
        return Job(*row) if row else None

    def by_key(self, key: str) -> Job | None:
        row = self._one(f"SELECT {_COLUMNS} FROM jobs WHERE idempotency_key = ?", (key,))
        return Job(*row) if row else None

    def body(self, job_id: str) -> bytes:
        row = self._one("SELECT body FROM jobs WHERE id = ?", (job_id,))
        if row is None:
            raise KeyError(job_id)
        return _read(row[0])

    def result(self, job_id: str) -> tuple[int, str, bytes] | None:
        """``(status, media type, body)`` of a finished job's answer."""
        row = self._one(
            "SELECT result_status, result_type, result FROM jobs WHERE id = ? AND result IS NOT "
            "NULL",
            (job_id,),
        )
        if row is None:
            return None
        return int(row[0]), str(row[1]), _read(row[2])

    def page(
        self, *, limit: int, before: tuple[float, str] | None = None, status: str | None = None
    ) -> list[Job]:
        """Jobs newest first; ``before``: (created, id) of the previous page's last job."""
        where, args = [], []
        if before is not None:
            where.append("(created < ? OR (created = ? AND id < ?))")
            args += [before[0], before[0], before[1]]
        if status is not None:
            where.append("status = ?")
            args.append(status)
        clause = f"WHERE {' AND '.join(where)}" if where else ""
        with self.backend.connect() as db:
            rows = db.execute(
                self._sql(
                    f"SELECT {_COLUMNS} FROM jobs {clause} ORDER BY created DESC, id DESC LIMIT ?"
                ),
                (*args, int(limit)),
            ).fetchall()
        return [Job(*row) for row in rows]

    # -- running -----------------------------------------------------------------------------

    def claim(self, owner: str, now: float | None = None) -> Job | None:
        """The oldest queued job, now ``running`` for ``owner`` (None when there is none)."""
        stamp = time.time() if now is None else now
        row = self._one(self.backend.claim_sql(), (owner, stamp, stamp), write=True)
        return Job(*row) if row else None

    def progress(
        self, job_id: str, attempt: int, fraction: float, stage: str, message: str = ""
    ) -> bool:
        """Record progress of a running attempt; the fraction never goes back."""
        return (
            self._run(
                "UPDATE jobs SET fraction = MAX(fraction, ?), stage = ?, message = ? "
                "WHERE id = ? AND status = 'running' AND attempt = ?"
                if self.kind == "sqlite"
                else "UPDATE jobs SET fraction = GREATEST(fraction, ?), stage = ?, message = ? "
                "WHERE id = ? AND status = 'running' AND attempt = ?",
                (min(max(float(fraction), 0.0), 1.0), stage, message[:500], job_id, attempt),
            )
            == 1
        )

    def beat(self, owner: str, job_ids: list[str], now: float | None = None) -> None:
        """The owner is alive and still running these jobs."""
        stamp = time.time() if now is None else now
        for job_id in job_ids:
            self._run(
                "UPDATE jobs SET heartbeat = ? WHERE id = ? AND owner = ? AND status = 'running'",
                (stamp, job_id, owner),
            )

    def finish(
        self,
        job_id: str,
        attempt: int,
        *,
        status: int,
        media_type: str,
        answer: bytes,
        now: float | None = None,
    ) -> bool:
        """Store the endpoint's answer: ``succeeded`` for a 2xx, else ``failed`` with it."""
        stamp = time.time() if now is None else now
        ok = 200 <= status < 300
        return (
            self._run(
                "UPDATE jobs SET status = ?, stage = ?, fraction = ?, message = '', finished = ?, "
                "result = ?, result_status = ?, result_type = ?, result_size = ?, error = ? "
                "WHERE id = ? AND status = 'running' AND attempt = ?",
                (
                    "succeeded" if ok else "failed",
                    "done" if ok else "failed",
                    1.0 if ok else 0.0,
                    stamp,
                    _stored(answer),
                    status,
                    media_type,
                    len(answer),
                    None if ok else answer.decode("utf-8", "replace"),
                    job_id,
                    attempt,
                ),
            )
            == 1
        )

    def fail(
        self, job_id: str, problem: str, *, attempt: int | None = None, now: float | None = None
    ) -> bool:
        """Mark a running (that attempt) or queued job failed with a problem+json text."""
        stamp = time.time() if now is None else now
        guard = (
            "status = 'running' AND attempt = ?"
            if attempt is not None
            else ("status IN ('queued', 'running')")
        )
        return (
            self._run(
                f"UPDATE jobs SET status = 'failed', stage = 'failed', finished = ?, error = ? "
                f"WHERE id = ? AND {guard}",
                (stamp, problem, job_id, *(() if attempt is None else (attempt,))),
            )
            == 1
        )

    def request_cancel(self, job_id: str, now: float | None = None) -> Job | None:
        """Cancel: a queued job at once; a running one is flagged for its owner to stop."""
        stamp = time.time() if now is None else now
        self._run(
            "UPDATE jobs SET status = 'cancelled', stage = 'cancelled', finished = ?, "
            "cancel_requested = 1 WHERE id = ? AND status = 'queued'",
            (stamp, job_id),
        )
        self._run(
            "UPDATE jobs SET cancel_requested = 1 WHERE id = ? AND status = 'running'", (job_id,)
        )
        return self.get(job_id)

    def cancelled(self, job_id: str, attempt: int, now: float | None = None) -> bool:
        """The owner stopped a running attempt on request."""
        stamp = time.time() if now is None else now
        return (
            self._run(
                "UPDATE jobs SET status = 'cancelled', stage = 'cancelled', finished = ? "
                "WHERE id = ? AND status = 'running' AND attempt = ?",
                (stamp, job_id, attempt),
            )
            == 1
        )

    def release(self, job_id: str, attempt: int) -> bool:
        """Give a running attempt back to the queue uncounted (a server shutting down)."""
        return (
            self._run(
                "UPDATE jobs SET status = 'queued', stage = 'queued', owner = NULL, fraction = 0, "
                "attempt = attempt - 1 WHERE id = ? AND status = 'running' AND attempt = ?",
                (job_id, attempt),
            )
            == 1
        )

    def recover(self, stale_after: float, now: float | None = None) -> list[tuple[str, str]]:
        """Jobs left ``running`` by an owner that stopped beating: re-queued or failed.

        A job is re-queued while it has attempts left (every endpoint is a pure
        computation, so running it again is safe) and failed after that.  Returns
        ``(id, new status)`` pairs.
        """
        stamp = time.time() if now is None else now
        limit = stamp - stale_after
        with self.backend.connect() as db:
            stale = db.execute(
                self._sql(
                    "SELECT id, attempt, max_attempts FROM jobs WHERE status = 'running' AND "
                    "(heartbeat IS NULL OR heartbeat < ?)"
                ),
                (limit,),
            ).fetchall()
        changed = []
        for job_id, attempt, max_attempts in stale:
            if attempt < max_attempts:
                n = self._run(
                    "UPDATE jobs SET status = 'queued', stage = 'queued', owner = NULL, "
                    "message = ?, fraction = 0 WHERE id = ? AND status = 'running' AND "
                    "attempt = ? AND (heartbeat IS NULL OR heartbeat < ?)",
                    (
                        f"re-queued: attempt {attempt} stopped with its server",
                        job_id,
                        attempt,
                        limit,
                    ),
                )
                if n:
                    changed.append((job_id, "queued"))
            else:
                from .problems import worker_lost

                n = self._run(
                    "UPDATE jobs SET status = 'failed', stage = 'failed', finished = ?, "
                    "error = ? WHERE id = ? AND status = 'running' AND attempt = ? AND "
                    "(heartbeat IS NULL OR heartbeat < ?)",
                    (stamp, worker_lost(attempt), job_id, attempt, limit),
                )
                if n:
                    changed.append((job_id, "failed"))
        return changed

    def expire(self, ttl: float, now: float | None = None) -> int:
        """Delete finished jobs and kept answers older than ``ttl`` seconds; how many went."""
        stamp = time.time() if now is None else now
        jobs = self._run(
            "DELETE FROM jobs WHERE status IN ('succeeded', 'failed', 'cancelled') AND "
            "finished < ?",
            (stamp - ttl,),
        )
        return jobs + self._run("DELETE FROM designs WHERE created < ?", (stamp - ttl,))

    # -- kept answers (designs by id) ------------------------------------------------------

    def keep(
        self,
        endpoint: str,
        body: bytes,
        answer: bytes,
        media_type: str = "application/json",
        now: float | None = None,
    ) -> str:
        """Keep a synchronous answer and the request that made it; its new id."""
        kept_id = uuid.uuid4().hex
        stamp = time.time() if now is None else now
        self._run(
            "INSERT INTO designs (id, endpoint, body, result, result_type, result_size, created) "
            "VALUES (?, ?, ?, ?, ?, ?, ?)",
            (
                kept_id,
                endpoint,
                _stored(body),
                _stored(answer),
                media_type,
                len(answer),
                stamp,
            ),
        )
        return kept_id

    def kept(self, kept_id: str) -> Kept | None:
        """A kept answer by id: a synchronous answer kept, or a job that succeeded."""
        row = self._one(
            "SELECT id, endpoint, body, result, result_type, created FROM designs WHERE id = ?",
            (kept_id,),
        )
        if row is None:
            row = self._one(
                "SELECT id, endpoint, body, result, result_type, created FROM jobs WHERE id = ? "
                "AND status = 'succeeded' AND result IS NOT NULL",
                (kept_id,),
            )
        if row is None:
            return None
        return Kept(
            id=str(row[0]),
            endpoint=str(row[1]),
            body=_read(row[2]),
            answer=_read(row[3]),
            media_type=str(row[4]),
            created=float(row[5]),
        )


class IdempotencyConflict(Exception):
    """An idempotency key reused for a different submission."""

    def __init__(self, job: Job) -> None:
        super().__init__(job.id)
        self.job = job
