from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.assign_request import AssignRequest





T = TypeVar("T", bound="AssignReplay")



@_attrs_define
class AssignReplay:
    """ A design made by ``POST /v1/assign``, given by its request.

        Attributes:
            body (AssignRequest): Find F with (A + B F) V = V J for the given eigenvalues, eigenvectors and Jordan blocks.
            endpoint (Literal['/v1/assign']): The design endpoint the body is for.
     """

    body: AssignRequest
    endpoint: Literal['/v1/assign']





    def to_dict(self) -> dict[str, Any]:
        from ..models.assign_request import AssignRequest # noqa: PLC0415
        body = self.body.to_dict()

        endpoint = self.endpoint


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "body": body,
            "endpoint": endpoint,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.assign_request import AssignRequest # noqa: PLC0415
        d = dict(src_dict)
        body = AssignRequest.from_dict(d.pop("body"))




        endpoint = cast(Literal['/v1/assign'] , d.pop("endpoint"))
        if endpoint != '/v1/assign':
            raise ValueError(f"endpoint must match const '/v1/assign', got '{endpoint}'")

        assign_replay = cls(
            body=body,
            endpoint=endpoint,
        )

        return assign_replay

