from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.hierarchical_request import HierarchicalRequest





T = TypeVar("T", bound="HierarchicalReplay")



@_attrs_define
class HierarchicalReplay:
    """ A design made by ``POST /v1/hierarchical``, given by its request.

        Attributes:
            body (HierarchicalRequest): Groups with leaders: each group converges to its local shape, leaders to theirs.
            endpoint (Literal['/v1/hierarchical']): The design endpoint the body is for.
     """

    body: HierarchicalRequest
    endpoint: Literal['/v1/hierarchical']





    def to_dict(self) -> dict[str, Any]:
        from ..models.hierarchical_request import HierarchicalRequest # noqa: PLC0415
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
        from ..models.hierarchical_request import HierarchicalRequest # noqa: PLC0415
        d = dict(src_dict)
        body = HierarchicalRequest.from_dict(d.pop("body"))




        endpoint = cast(Literal['/v1/hierarchical'] , d.pop("endpoint"))
        if endpoint != '/v1/hierarchical':
            raise ValueError(f"endpoint must match const '/v1/hierarchical', got '{endpoint}'")

        hierarchical_replay = cls(
            body=body,
            endpoint=endpoint,
        )

        return hierarchical_replay

