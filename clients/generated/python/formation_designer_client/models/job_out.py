from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.job_out_status import JobOutStatus
from typing import cast

if TYPE_CHECKING:
  from ..models.job_links import JobLinks
  from ..models.job_out_error_type_0 import JobOutErrorType0
  from ..models.job_progress import JobProgress





T = TypeVar("T", bound="JobOut")



@_attrs_define
class JobOut:
    """ A job's status.

        Attributes:
            attempts (int): Attempts started (a server that died mid-job re-queues).
            created_at (float): Submission time, seconds since the Unix epoch.
            elapsed_seconds (float | None): Run time of the latest attempt (so far, while running).
            endpoint (str): The endpoint that answers the job.
            error (JobOutErrorType0 | None): Why the job failed, a problem document (RFC 9457, like `Problem`): the
                endpoint's own problem+json answer, or the job's (job_time_limit, worker_crashed, worker_lost).
            finished_at (float | None): When it succeeded, failed or was cancelled.
            id (str): Job id (32 hex digits).
            links (JobLinks): Where to go next.
            progress (JobProgress): How far a job is.
            result_bytes (int | None): Size of the stored answer.
            started_at (float | None): Start of the latest attempt.
            status (JobOutStatus): Where the job is.
     """

    attempts: int
    created_at: float
    elapsed_seconds: float | None
    endpoint: str
    error: JobOutErrorType0 | None
    finished_at: float | None
    id: str
    links: JobLinks
    progress: JobProgress
    result_bytes: int | None
    started_at: float | None
    status: JobOutStatus





    def to_dict(self) -> dict[str, Any]:
        from ..models.job_links import JobLinks # noqa: PLC0415
        from ..models.job_out_error_type_0 import JobOutErrorType0 # noqa: PLC0415
        from ..models.job_progress import JobProgress # noqa: PLC0415
        attempts = self.attempts

        created_at = self.created_at

        elapsed_seconds: float | None
        elapsed_seconds = self.elapsed_seconds

        endpoint = self.endpoint

        error: dict[str, Any] | None
        if isinstance(self.error, JobOutErrorType0):
            error = self.error.to_dict()
        else:
            error = self.error

        finished_at: float | None
        finished_at = self.finished_at

        id = self.id

        links = self.links.to_dict()

        progress = self.progress.to_dict()

        result_bytes: int | None
        result_bytes = self.result_bytes

        started_at: float | None
        started_at = self.started_at

        status = self.status.value


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "attempts": attempts,
            "created_at": created_at,
            "elapsed_seconds": elapsed_seconds,
            "endpoint": endpoint,
            "error": error,
            "finished_at": finished_at,
            "id": id,
            "links": links,
            "progress": progress,
            "result_bytes": result_bytes,
            "started_at": started_at,
            "status": status,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.job_links import JobLinks # noqa: PLC0415
        from ..models.job_out_error_type_0 import JobOutErrorType0 # noqa: PLC0415
        from ..models.job_progress import JobProgress # noqa: PLC0415
        d = dict(src_dict)
        attempts = d.pop("attempts")

        created_at = d.pop("created_at")

        def _parse_elapsed_seconds(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        elapsed_seconds = _parse_elapsed_seconds(d.pop("elapsed_seconds"))


        endpoint = d.pop("endpoint")

        def _parse_error(data: object) -> JobOutErrorType0 | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                error_type_0 = JobOutErrorType0.from_dict(data)



                return error_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobOutErrorType0 | None, data)

        error = _parse_error(d.pop("error"))


        def _parse_finished_at(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        finished_at = _parse_finished_at(d.pop("finished_at"))


        id = d.pop("id")

        links = JobLinks.from_dict(d.pop("links"))




        progress = JobProgress.from_dict(d.pop("progress"))




        def _parse_result_bytes(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        result_bytes = _parse_result_bytes(d.pop("result_bytes"))


        def _parse_started_at(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        started_at = _parse_started_at(d.pop("started_at"))


        status = JobOutStatus(d.pop("status"))




        job_out = cls(
            attempts=attempts,
            created_at=created_at,
            elapsed_seconds=elapsed_seconds,
            endpoint=endpoint,
            error=error,
            finished_at=finished_at,
            id=id,
            links=links,
            progress=progress,
            result_bytes=result_bytes,
            started_at=started_at,
            status=status,
        )

        return job_out

