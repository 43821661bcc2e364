from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="JobProgress")



@_attrs_define
class JobProgress:
    """ How far a job is.

        Attributes:
            fraction (float): 0 to 1; never goes back; 1 when succeeded.
            message (str): Human-readable detail (tasks done, attempt, …).
            stage (str): queued, starting, running, done, failed or cancelled, or a step named by the endpoint (a study's
                tasks).
     """

    fraction: float
    message: str
    stage: str





    def to_dict(self) -> dict[str, Any]:
        fraction = self.fraction

        message = self.message

        stage = self.stage


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "fraction": fraction,
            "message": message,
            "stage": stage,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        fraction = d.pop("fraction")

        message = d.pop("message")

        stage = d.pop("stage")

        job_progress = cls(
            fraction=fraction,
            message=message,
            stage=stage,
        )

        return job_progress

