from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.graph_out import GraphOut





T = TypeVar("T", bound="PredictResponse")



@_attrs_define
class PredictResponse:
    """ The graph every gain assigning this eigenstructure has, whatever the agents.

        Attributes:
            graph (GraphOut): The communication graph read off the closed loop (docs/theory.md §1, §4).
     """

    graph: GraphOut





    def to_dict(self) -> dict[str, Any]:
        from ..models.graph_out import GraphOut # noqa: PLC0415
        graph = self.graph.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "graph": graph,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.graph_out import GraphOut # noqa: PLC0415
        d = dict(src_dict)
        graph = GraphOut.from_dict(d.pop("graph"))




        predict_response = cls(
            graph=graph,
        )

        return predict_response

