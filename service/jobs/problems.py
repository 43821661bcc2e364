"""problem+json documents for what happens to a job outside its endpoint (time limit, crash)."""

from __future__ import annotations

from typing import Any

from ..wire import dumps

__all__ = ["problem_text", "worker_lost", "time_limit", "worker_crashed"]


def problem_text(status: int, code: str, title: str, detail: str, **details: Any) -> str:
    body = {
        "type": f"urn:formation-designer:{code}",
        "title": title,
        "status": status,
        "detail": detail,
        "code": code,
        **details,
    }
    return dumps(body).decode()


def worker_lost(attempt: int) -> str:
    return problem_text(
        500,
        "worker_lost",
        "Job worker lost",
        f"attempt {attempt} stopped with the server that ran it (killed or crashed) and no "
        "attempt is left; submit the job again.",
        attempt=attempt,
    )


def time_limit(seconds: float) -> str:
    return problem_text(
        504,
        "job_time_limit",
        "Job time limit",
        f"the job ran longer than its time limit of {seconds:g} s and its worker was stopped "
        "(FORMATION_JOB_TIME_LIMIT); ask for less work or raise the limit.",
        time_limit=seconds,
    )


def worker_crashed(exitcode: int | None) -> str:
    return problem_text(
        500,
        "worker_crashed",
        "Job worker crashed",
        f"the job's worker process ended without an answer (exit code {exitcode}); it may "
        "have run out of memory. Ask for less work.",
        exitcode=exitcode,
    )
