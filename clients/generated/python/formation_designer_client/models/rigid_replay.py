from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.rigid_request import RigidRequest





T = TypeVar("T", bound="RigidReplay")



@_attrs_define
class RigidReplay:
    """ A design made by ``POST /v1/formations/rigid``, given by its request.

        Attributes:
            body (RigidRequest): Problem 2: a rigid formation of size d, free in translation and rotation.
            endpoint (Literal['/v1/formations/rigid']): The design endpoint the body is for.
     """

    body: RigidRequest
    endpoint: Literal['/v1/formations/rigid']





    def to_dict(self) -> dict[str, Any]:
        from ..models.rigid_request import RigidRequest # noqa: PLC0415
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
        from ..models.rigid_request import RigidRequest # noqa: PLC0415
        d = dict(src_dict)
        body = RigidRequest.from_dict(d.pop("body"))




        endpoint = cast(Literal['/v1/formations/rigid'] , d.pop("endpoint"))
        if endpoint != '/v1/formations/rigid':
            raise ValueError(f"endpoint must match const '/v1/formations/rigid', got '{endpoint}'")

        rigid_replay = cls(
            body=body,
            endpoint=endpoint,
        )

        return rigid_replay

