from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.job_request_endpoint import JobRequestEndpoint
from typing import cast

if TYPE_CHECKING:
  from ..models.job_request_body import JobRequestBody





T = TypeVar("T", bound="JobRequest")



@_attrs_define
class JobRequest:
    """ A request of any POST endpoint, to be answered in the background.

        Attributes:
            body (JobRequestBody): The request body exactly as the endpoint takes it synchronously.
            endpoint (JobRequestEndpoint): Path of the endpoint that answers `body`, e.g. `/v1/formations` or `/v1/simulate`
                (any POST endpoint under /v1 except /v1/jobs).
     """

    body: JobRequestBody
    endpoint: JobRequestEndpoint





    def to_dict(self) -> dict[str, Any]:
        from ..models.job_request_body import JobRequestBody # noqa: PLC0415
        body = self.body.to_dict()

        endpoint = self.endpoint.value


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "body": body,
            "endpoint": endpoint,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.job_request_body import JobRequestBody # noqa: PLC0415
        d = dict(src_dict)
        body = JobRequestBody.from_dict(d.pop("body"))




        endpoint = JobRequestEndpoint(d.pop("endpoint"))




        job_request = cls(
            body=body,
            endpoint=endpoint,
        )

        return job_request

