from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="JobLinks")



@_attrs_define
class JobLinks:
    """ Where to go next.

        Attributes:
            result (str): The answer, once the job succeeded.
            self_ (str): This job's status.
     """

    result: str
    self_: str





    def to_dict(self) -> dict[str, Any]:
        result = self.result

        self_ = self.self_


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "result": result,
            "self": self_,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        result = d.pop("result")

        self_ = d.pop("self")

        job_links = cls(
            result=result,
            self_=self_,
        )

        return job_links

