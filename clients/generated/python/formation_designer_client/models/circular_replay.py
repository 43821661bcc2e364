from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.circular_request import CircularRequest





T = TypeVar("T", bound="CircularReplay")



@_attrs_define
class CircularReplay:
    """ A design made by ``POST /v1/formations/circular``, given by its request.

        Attributes:
            body (CircularRequest): Problem 3: circle around a common centre at rate b, keeping the formation.
            endpoint (Literal['/v1/formations/circular']): The design endpoint the body is for.
     """

    body: CircularRequest
    endpoint: Literal['/v1/formations/circular']





    def to_dict(self) -> dict[str, Any]:
        from ..models.circular_request import CircularRequest # noqa: PLC0415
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
        from ..models.circular_request import CircularRequest # noqa: PLC0415
        d = dict(src_dict)
        body = CircularRequest.from_dict(d.pop("body"))




        endpoint = cast(Literal['/v1/formations/circular'] , d.pop("endpoint"))
        if endpoint != '/v1/formations/circular':
            raise ValueError(f"endpoint must match const '/v1/formations/circular', got '{endpoint}'")

        circular_replay = cls(
            body=body,
            endpoint=endpoint,
        )

        return circular_replay

