"""Jobs from the clients: ``client.submit(...)`` → :class:`Job` (``status``, ``wait``, ``cancel``,
``result``), and its asynchronous twin :class:`AsyncJob`.

A job is any endpoint's request answered in the background by the service's ``/v1/jobs``
(docs/jobs.md).  ``submit`` takes the name of a client method and its arguments (or a
path and a request body), builds the same request the method would send, and posts it as
a job; :meth:`Job.result` parses the answer with the method's own parser, so it is the same
typed object the synchronous call returns.  A failed job raises the synchronous call's
exception (the endpoint's own problem+json).
"""

from __future__ import annotations

import asyncio
import sys
import time
import uuid
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import IO, Any
from urllib.parse import quote

from ._endpoints import Call, Options
from ._post import post

__all__ = [
    "Job",
    "AsyncJob",
    "JobStatus",
    "job_request",
    "submit_call",
    "status_call",
    "cancel_call",
    "result_call",
]

#: seconds between two polls of a waiting job: from the first, growing to the last
_POLL_FIRST, _POLL_LAST = 0.2, 2.0


@dataclass(frozen=True)
class JobStatus:
    """``GET /v1/jobs/{id}``: where a job is."""

    id: str
    endpoint: str
    status: str
    fraction: float
    stage: str
    message: str
    created_at: float
    started_at: float | None
    finished_at: float | None
    elapsed_seconds: float | None
    attempts: int
    error: dict[str, Any] | None
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def done(self) -> bool:
        """Whether the job has finished (succeeded, failed or cancelled)."""
        return self.status in ("succeeded", "failed", "cancelled")

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> JobStatus:
        progress = data["progress"]
        return cls(
            id=str(data["id"]),
            endpoint=str(data["endpoint"]),
            status=str(data["status"]),
            fraction=float(progress["fraction"]),
            stage=str(progress["stage"]),
            message=str(progress["message"]),
            created_at=float(data["created_at"]),
            started_at=data.get("started_at"),
            finished_at=data.get("finished_at"),
            elapsed_seconds=data.get("elapsed_seconds"),
            attempts=int(data["attempts"]),
            error=data.get("error"),
            raw=dict(data),
        )


def job_request(
    opts: Options,
    builders: Mapping[str, Callable[..., Call[Any]]],
    endpoint: str,
    args: tuple[Any, ...],
    kwargs: dict[str, Any],
) -> Call[Any]:
    """The call a client method ``endpoint`` (or ``post`` to a path) would send."""
    if endpoint.startswith("/"):
        return post(opts, endpoint, *args, **kwargs)
    if endpoint not in builders or endpoint in ("examples", "example", "health", "post"):
        names = ", ".join(n for n in builders if n not in ("examples", "example", "health"))
        raise ValueError(
            f"submit: {endpoint!r} is not a client method that posts a request; give one of "
            f"{names}, or a path such as /v1/formations and its body."
        )
    call = builders[endpoint](opts, *args, **kwargs)
    if call.method != "POST":  # pragma: no cover - every builder above posts
        raise ValueError(f"submit: {endpoint} is not a POST endpoint.")
    return call


def submit_call(call: Call[Any], idempotency_key: str | None) -> Call[JobStatus]:
    """``POST /v1/jobs`` of ``call``'s request, with an ``Idempotency-Key`` (made up when none
    is given: then a retried submit cannot run the job twice)."""
    key = idempotency_key or uuid.uuid4().hex
    return Call(
        "POST",
        "/v1/jobs",
        {"endpoint": call.path, "body": call.body},
        JobStatus.from_wire,
        headers={"Idempotency-Key": key},
    )


def status_call(job_id: str) -> Call[JobStatus]:
    return Call("GET", f"/v1/jobs/{quote(job_id, safe='')}", None, JobStatus.from_wire)


def cancel_call(job_id: str) -> Call[JobStatus]:
    return Call("DELETE", f"/v1/jobs/{quote(job_id, safe='')}", None, JobStatus.from_wire)


def result_call(job_id: str, parse: Callable[[Any], Any]) -> Call[Any]:
    return Call("GET", f"/v1/jobs/{quote(job_id, safe='')}/result", None, parse)


class _ProgressLine:
    """``job 5f0c…  running  42%  link failures: 840 of 2000 tasks done`` on a terminal."""

    def __init__(self, enabled: bool, stream: IO[str] | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled and bool(getattr(self.stream, "isatty", lambda: False)())
        self.width = 0

    def show(self, status: JobStatus) -> None:
        if not self.enabled:
            return
        filled = int(round(20 * status.fraction))
        bar = "█" * filled + "·" * (20 - filled)
        text = f"job {status.id[:8]} {status.status:<9} {bar} {status.fraction:4.0%}"
        detail = status.message or status.stage
        if detail:
            text += f"  {detail}"
        text = text[:120]
        self.stream.write("\r" + text.ljust(self.width))
        self.stream.flush()
        self.width = len(text)

    def close(self) -> None:
        if self.enabled and self.width:
            self.stream.write("\n")
            self.stream.flush()


def _timed_out(job_id: str, timeout: float) -> TimeoutError:
    return TimeoutError(
        f"job {job_id} has not finished after {timeout:g} s; wait() again, or cancel() it."
    )


class Job:
    """A job of a :class:`~formation_client.DesignerClient` (``client.submit(...)``)."""

    def __init__(self, client: Any, status: JobStatus, parse: Callable[[Any], Any]) -> None:
        self._client = client
        self._parse = parse
        self.id = status.id
        self.endpoint = status.endpoint
        self.last = status

    def __repr__(self) -> str:
        return f"Job({self.id!r}, endpoint={self.endpoint!r}, status={self.last.status!r})"

    def status(self) -> JobStatus:
        """``GET /v1/jobs/{id}``: status, progress, timing, error."""
        self.last = self._client._send(status_call(self.id))
        return self.last

    def cancel(self) -> JobStatus:
        """``DELETE /v1/jobs/{id}``: a queued job is cancelled at once, a running one's worker
        stopped within a second; a finished job stays as it is."""
        self.last = self._client._send(cancel_call(self.id))
        return self.last

    def result(self) -> Any:
        """The answer, as the synchronous method returns it; a failed job raises its error
        (a job still running or cancelled: :class:`~formation_client.ConflictError`)."""
        return self._client._send(result_call(self.id, self._parse))

    def wait(
        self, *, progress: bool = False, timeout: float | None = None, stream: IO[str] | None = None
    ) -> Any:
        """Poll until the job has finished, then :meth:`result`.

        ``progress`` draws a progress line on ``stream`` (default stderr) when it is a
        terminal; ``timeout`` (seconds) raises ``TimeoutError``, the job still running.
        """
        line = _ProgressLine(progress, stream)
        start = time.monotonic()
        delay = _POLL_FIRST
        try:
            while True:
                status = self.status()
                line.show(status)
                if status.done:
                    break
                if timeout is not None and time.monotonic() - start >= timeout:
                    raise _timed_out(self.id, timeout)
                time.sleep(delay)
                delay = min(delay * 1.5, _POLL_LAST)
        finally:
            line.close()
        return self.result()


class AsyncJob:
    """A job of an :class:`~formation_client.AsyncDesignerClient` (the same, awaited)."""

    def __init__(self, client: Any, status: JobStatus, parse: Callable[[Any], Any]) -> None:
        self._client = client
        self._parse = parse
        self.id = status.id
        self.endpoint = status.endpoint
        self.last = status

    def __repr__(self) -> str:
        return f"AsyncJob({self.id!r}, endpoint={self.endpoint!r}, status={self.last.status!r})"

    async def status(self) -> JobStatus:
        """See :meth:`Job.status`."""
        self.last = await self._client._send(status_call(self.id))
        return self.last

    async def cancel(self) -> JobStatus:
        """See :meth:`Job.cancel`."""
        self.last = await self._client._send(cancel_call(self.id))
        return self.last

    async def result(self) -> Any:
        """See :meth:`Job.result`."""
        return await self._client._send(result_call(self.id, self._parse))

    async def wait(
        self, *, progress: bool = False, timeout: float | None = None, stream: IO[str] | None = None
    ) -> Any:
        """See :meth:`Job.wait`."""
        line = _ProgressLine(progress, stream)
        start = time.monotonic()
        delay = _POLL_FIRST
        try:
            while True:
                status = await self.status()
                line.show(status)
                if status.done:
                    break
                if timeout is not None and time.monotonic() - start >= timeout:
                    raise _timed_out(self.id, timeout)
                await asyncio.sleep(delay)
                delay = min(delay * 1.5, _POLL_LAST)
        finally:
            line.close()
        return await self.result()
