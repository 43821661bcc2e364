from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.job_out import JobOut





T = TypeVar("T", bound="JobList")



@_attrs_define
class JobList:
    """ A page of jobs, newest first.

        Attributes:
            jobs (list[JobOut]): The jobs of this page, newest first.
            next_ (None | str): Link to the next page (absent on the last).
     """

    jobs: list[JobOut]
    next_: None | str





    def to_dict(self) -> dict[str, Any]:
        from ..models.job_out import JobOut # noqa: PLC0415
        jobs = []
        for jobs_item_data in self.jobs:
            jobs_item = jobs_item_data.to_dict()
            jobs.append(jobs_item)



        next_: None | str
        next_ = self.next_


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "jobs": jobs,
            "next": next_,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.job_out import JobOut # noqa: PLC0415
        d = dict(src_dict)
        jobs = []
        _jobs = d.pop("jobs")
        for jobs_item_data in (_jobs):
            jobs_item = JobOut.from_dict(jobs_item_data)



            jobs.append(jobs_item)


        def _parse_next_(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        next_ = _parse_next_(d.pop("next"))


        job_list = cls(
            jobs=jobs,
            next_=next_,
        )

        return job_list

