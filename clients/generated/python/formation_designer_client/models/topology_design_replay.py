from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.topology_design_request import TopologyDesignRequest





T = TypeVar("T", bound="TopologyDesignReplay")



@_attrs_define
class TopologyDesignReplay:
    """ A design made by ``POST /v1/topology/design``, given by its request.

        Attributes:
            body (TopologyDesignRequest): Design a certified formation gain inside an allowed edge set (docs/theory.md §6).
            endpoint (Literal['/v1/topology/design']): The design endpoint the body is for.
     """

    body: TopologyDesignRequest
    endpoint: Literal['/v1/topology/design']





    def to_dict(self) -> dict[str, Any]:
        from ..models.topology_design_request import TopologyDesignRequest # noqa: PLC0415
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
        from ..models.topology_design_request import TopologyDesignRequest # noqa: PLC0415
        d = dict(src_dict)
        body = TopologyDesignRequest.from_dict(d.pop("body"))




        endpoint = cast(Literal['/v1/topology/design'] , d.pop("endpoint"))
        if endpoint != '/v1/topology/design':
            raise ValueError(f"endpoint must match const '/v1/topology/design', got '{endpoint}'")

        topology_design_replay = cls(
            body=body,
            endpoint=endpoint,
        )

        return topology_design_replay

