"""``/v1/jobs``: long work submitted, followed, fetched and cancelled (docs/jobs.md)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field

from ..examples import EXAMPLES, Example
from .common import RequestModel, ResponseModel

#: every worked example, as a job (the bodies of POST /v1/jobs)
JOB_EXAMPLES = [
    Example(
        f"{e.name}_job",
        "/v1/jobs",
        f"As a job: {e.description}",
        {"endpoint": e.endpoint, "body": e.body},
    )
    for e in EXAMPLES
    if e.name in ("pentagon_star", "pentagon_star_link_failures")
]

__all__ = [
    "JOB_EXAMPLES",
    "JobRequest",
    "JobOut",
    "JobProgress",
    "JobLinks",
    "JobList",
    "JobStatus",
]

JobStatus = Literal["queued", "running", "succeeded", "failed", "cancelled"]


def _endpoint_enum(schema: dict[str, Any]) -> None:
    """The document lists the paths a job takes: the endpoint table's rows."""
    # the table imports this module: read it when the document is built, not at import
    from ..endpoints import ENDPOINTS  # noqa: PLC0415

    schema["enum"] = [e.path for e in ENDPOINTS]


class JobRequest(RequestModel):
    """A request of any POST endpoint, to be answered in the background."""

    model_config = ConfigDict(json_schema_extra={"examples": [JOB_EXAMPLES[0].body]})

    endpoint: str = Field(
        description="Path of the endpoint that answers `body`, e.g. `/v1/formations` or "
        "`/v1/simulate` (any POST endpoint under /v1 except /v1/jobs).",
        examples=["/v1/formations"],
        json_schema_extra=_endpoint_enum,
    )
    body: dict[str, Any] = Field(
        description="The request body exactly as the endpoint takes it synchronously."
    )


class JobProgress(ResponseModel):
    """How far a job is."""

    fraction: float = Field(description="0 to 1; never goes back; 1 when succeeded.")
    stage: str = Field(
        description="queued, starting, running, done, failed or cancelled, or "
        "a step named by the endpoint (a study's tasks)."
    )
    message: str = Field(description="Human-readable detail (tasks done, attempt, …).")


class JobLinks(ResponseModel):
    """Where to go next."""

    self: str = Field(description="This job's status.")
    result: str = Field(description="The answer, once the job succeeded.")


class JobOut(ResponseModel):
    """A job's status."""

    id: str = Field(description="Job id (32 hex digits).")
    endpoint: str = Field(description="The endpoint that answers the job.")
    status: JobStatus = Field(description="Where the job is.")
    progress: JobProgress = Field(description="How far the job is.")
    created_at: float = Field(description="Submission time, seconds since the Unix epoch.")
    started_at: float | None = Field(description="Start of the latest attempt.")
    finished_at: float | None = Field(description="When it succeeded, failed or was cancelled.")
    elapsed_seconds: float | None = Field(
        description="Run time of the latest attempt (so far, while running)."
    )
    attempts: int = Field(description="Attempts started (a server that died mid-job re-queues).")
    result_bytes: int | None = Field(description="Size of the stored answer.")
    error: dict[str, Any] | None = Field(
        description="Why the job failed, a problem document (RFC 9457, like `Problem`): the "
        "endpoint's own problem+json answer, or the job's "
        "(job_time_limit, worker_crashed, worker_lost)."
    )
    links: JobLinks = Field(description="This job's status and answer.")


class JobList(ResponseModel):
    """A page of jobs, newest first."""

    jobs: list[JobOut] = Field(description="The jobs of this page, newest first.")
    next: str | None = Field(description="Link to the next page (absent on the last).")
