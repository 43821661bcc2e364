from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="SvgOut")



@_attrs_define
class SvgOut:
    """ SVG pictures of the design (``render: svg``).

        Attributes:
            graph (str): The communication graph, agents at the formation's points.
            trajectory (None | str): The agents' paths in the plane, when the request also simulated.
     """

    graph: str
    trajectory: None | str





    def to_dict(self) -> dict[str, Any]:
        graph = self.graph

        trajectory: None | str
        trajectory = self.trajectory


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "graph": graph,
            "trajectory": trajectory,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        graph = d.pop("graph")

        def _parse_trajectory(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        trajectory = _parse_trajectory(d.pop("trajectory"))


        svg_out = cls(
            graph=graph,
            trajectory=trajectory,
        )

        return svg_out

