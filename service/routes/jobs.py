"""``/v1/jobs``: any POST request answered in the background, durably (docs/jobs.md).

Routes here only translate: the store (:mod:`service.jobs.store`) keeps jobs, the runner
(:mod:`service.jobs.runner`) runs them in worker processes, and the answer is the
synchronous endpoint's own (:mod:`service.jobs.invoke`).
"""

from __future__ import annotations

import time
from typing import Annotated, Any

import anyio.to_thread
import orjson
from fastapi import APIRouter, Header, Query, Request
from fastapi.responses import Response

from ..body import ParsedBody, json_body, request_body_doc
from ..decoding import unparse
from ..endpoints import ENDPOINTS
from ..errors import PROBLEM_CONTENT, PROBLEM_MEDIA_TYPE, PROBLEM_RESPONSES, ServiceError
from ..jobs.manager import jobs_of
from ..jobs.store import IdempotencyConflict, Job
from ..openapi import media_examples
from ..schemas.jobs import JOB_EXAMPLES, JobList, JobOut, JobRequest
from ..wire import dumps

router = APIRouter(prefix="/v1/jobs", tags=["jobs"])

JobBody = Annotated[ParsedBody[JobRequest], json_body(JobRequest)]

_NOT_FOUND = {404: {"description": "No such job (not_found).", "content": PROBLEM_CONTENT}}


def job_links(job_id: str) -> dict[str, str]:
    return {"self": f"/v1/jobs/{job_id}", "result": f"/v1/jobs/{job_id}/result"}


def job_document(job: Job, now: float | None = None) -> dict[str, Any]:
    """The JobOut body of a stored job."""
    now = time.time() if now is None else now
    elapsed = None
    if job.started is not None:
        end = job.finished if job.finished is not None and job.status != "queued" else now
        elapsed = max(0.0, end - job.started)
    return {
        "id": job.id,
        "endpoint": job.endpoint,
        "status": job.status,
        "progress": {"fraction": job.fraction, "stage": job.stage, "message": job.message},
        "created_at": job.created,
        "started_at": job.started,
        "finished_at": job.finished,
        "elapsed_seconds": elapsed,
        "attempts": job.attempt,
        "result_bytes": job.result_size,
        "error": _problem(job),
        "links": job_links(job.id),
    }


def _problem(job: Job) -> dict[str, Any] | None:
    if job.status != "failed" or not job.error:
        return None
    try:
        error = orjson.loads(job.error)
    except orjson.JSONDecodeError:
        error = None
    if isinstance(error, dict) and "type" in error and "code" in error:
        return error
    # FastAPI's schema-violation body ({"detail": [...]}) as a problem document
    status = job.result_status or 422
    return {
        "type": "urn:formation-designer:invalid_input",
        "title": "Invalid input",
        "status": status,
        "detail": f"the body does not match the schema of {job.endpoint}; see errors.",
        "code": "invalid_input",
        "errors": error.get("detail") if isinstance(error, dict) else job.error,
    }


def _json(body: Any, status: int = 200, headers: dict[str, str] | None = None) -> Response:
    return Response(dumps(body), status_code=status, media_type="application/json", headers=headers)


def _endpoints() -> list[str]:
    """The POST endpoints a job may name: every row of the endpoint table."""
    return [e.path for e in ENDPOINTS]


def _job(request: Request, job_id: str) -> Job:
    job = jobs_of(request.app).store.get(job_id)
    if job is None:
        raise ServiceError(404, "not_found", f"no job {job_id!r} (it may have expired).")
    return job


@router.post(
    "",
    status_code=202,
    response_model=JobOut,
    responses={
        **PROBLEM_RESPONSES,
        409: {
            "description": "Idempotency key reused for another request (idempotency_conflict).",
            "content": PROBLEM_CONTENT,
        },
    },
    summary="Submit a job",
    openapi_extra=request_body_doc(JobRequest, media_examples(JOB_EXAMPLES)),
)
async def submit_job(
    request: Request,
    body: JobBody,
    idempotency_key: Annotated[
        str | None,
        Header(
            alias="Idempotency-Key",
            description="A key of your choice: the same key with the same request gives the "
            "same job instead of a second one (409 with a different request).",
            max_length=200,
        ),
    ] = None,
) -> Response:
    """Queue `body` for `endpoint`; answers 202 at once with the job's id and links."""
    parsed = await anyio.to_thread.run_sync(body.validate)
    endpoints = _endpoints()
    if parsed.endpoint not in endpoints:
        raise ServiceError(
            422,
            "invalid_input",
            f"endpoint {parsed.endpoint!r} is not a POST endpoint of this service; use one of "
            + ", ".join(endpoints)
            + ".",
            endpoints=endpoints,
        )
    settings = request.app.state.settings
    jobs = jobs_of(request.app)
    raw = await anyio.to_thread.run_sync(unparse, parsed.body)

    def submit() -> tuple[Job, bool]:
        return jobs.store.submit(
            parsed.endpoint,
            raw,
            time_limit=settings.job_time_limit,
            max_attempts=settings.job_max_attempts,
            idempotency_key=idempotency_key,
        )

    try:
        job, created = await anyio.to_thread.run_sync(submit)
    except IdempotencyConflict as err:
        raise ServiceError(
            409,
            "idempotency_conflict",
            f"Idempotency-Key was used for job {err.job.id} with a different request; use a "
            "new key for a new request.",
            job=err.job.id,
        ) from None
    jobs.runner.wake.set()
    headers = {"Location": f"/v1/jobs/{job.id}"}
    if not created:
        headers["Idempotent-Replayed"] = "true"
    return _json(job_document(job), 202, headers)


@router.get(
    "", response_model=JobList, responses={422: PROBLEM_RESPONSES[422]}, summary="List jobs"
)
async def list_jobs(
    request: Request,
    limit: Annotated[int, Query(ge=1, le=200, description="Jobs per page.")] = 50,
    cursor: Annotated[str | None, Query(description="From a previous page's `next`.")] = None,
    status: Annotated[
        str | None,
        Query(
            pattern="^(queued|running|succeeded|failed|cancelled)$",
            description="Only jobs in this state.",
        ),
    ] = None,
) -> Response:
    """Jobs newest first, `limit` per page; follow `next` for the following page."""
    before = None
    if cursor:
        created, _, last = cursor.partition("_")
        try:
            before = (float(created), last)
        except ValueError:
            raise ServiceError(
                422,
                "invalid_input",
                "cursor is not one this service gave; start from the first page.",
            ) from None
    store = jobs_of(request.app).store
    page = await anyio.to_thread.run_sync(
        lambda: store.page(limit=limit, before=before, status=status)
    )
    next_link = None
    if len(page) == limit:
        last_job = page[-1]
        next_link = f"/v1/jobs?limit={limit}&cursor={last_job.created!r}_{last_job.id}" + (
            f"&status={status}" if status else ""
        )
    return _json({"jobs": [job_document(j) for j in page], "next": next_link})


@router.get("/{job_id}", response_model=JobOut, responses=_NOT_FOUND, summary="A job's status")
async def get_job(request: Request, job_id: str) -> Response:
    """Status, progress, timing and (when failed) the error as problem+json."""
    job = await anyio.to_thread.run_sync(_job, request, job_id)
    return _json(job_document(job))


@router.get(
    "/{job_id}/result",
    responses={
        200: {
            "description": "The endpoint's answer, as the synchronous call gives it.",
            "content": {"application/json": {}},
        },
        409: {
            "description": "Not finished (job_not_finished) or cancelled (job_cancelled).",
            "content": PROBLEM_CONTENT,
        },
        **_NOT_FOUND,
    },
    summary="A job's answer",
)
async def get_job_result(request: Request, job_id: str) -> Response:
    """The same body (and status) the synchronous endpoint answers; a failed job gives its
    problem+json with its status."""
    job = await anyio.to_thread.run_sync(_job, request, job_id)
    if job.status in ("queued", "running"):
        raise ServiceError(
            409,
            "job_not_finished",
            f"job {job.id} is {job.status} ({job.fraction:.0%}); poll /v1/jobs/{job.id} until "
            "it has finished.",
            job_status=job.status,
        )
    if job.status == "cancelled":
        raise ServiceError(409, "job_cancelled", f"job {job.id} was cancelled: it has no answer.")
    stored = await anyio.to_thread.run_sync(jobs_of(request.app).store.result, job.id)
    if stored is None:  # failed outside the endpoint (time limit, crash, lost worker)
        problem = _problem(job) or {}
        return Response(
            dumps(problem),
            status_code=int(problem.get("status", 500)),
            media_type=PROBLEM_MEDIA_TYPE,
        )
    status, media_type, answer = stored
    return Response(answer, status_code=status, media_type=media_type)


@router.delete("/{job_id}", response_model=JobOut, responses=_NOT_FOUND, summary="Cancel a job")
async def cancel_job(request: Request, job_id: str) -> Response:
    """A queued job is cancelled at once; a running one's worker is stopped within a second.
    Finished jobs are left as they are."""
    _job(request, job_id)
    jobs = jobs_of(request.app)
    job = await anyio.to_thread.run_sync(jobs.store.request_cancel, job_id)
    jobs.runner.wake.set()
    assert job is not None
    return _json(job_document(job), 202 if job.status == "running" else 200)
