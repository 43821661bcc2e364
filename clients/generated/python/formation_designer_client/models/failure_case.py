from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="FailureCase")



@_attrs_define
class FailureCase:
    """ One failure set and what it does.

        Attributes:
            distance (float | None): Converging sets: the new limit's distance from f (sine of the angle between the new
                right null vector and f; 0 keeps the shape).
            index (int): Position of the set in the study.
            links (list[list[int]]): The failed links as [source, target] pairs.
            margin (float | None): −max Re λ over the other eigenvalues.
            residual (float | None): ‖M′r‖ / (‖M‖_F ‖r‖) of the new null vector.
            status (str): converges, to_origin (no zero eigenvalue: every agent goes to 0), zero_not_simple (the limit
                depends on x(0)) or not_stable.
     """

    distance: float | None
    index: int
    links: list[list[int]]
    margin: float | None
    residual: float | None
    status: str





    def to_dict(self) -> dict[str, Any]:
        distance: float | None
        distance = self.distance

        index = self.index

        links = []
        for links_item_data in self.links:
            links_item = links_item_data


            links.append(links_item)



        margin: float | None
        margin = self.margin

        residual: float | None
        residual = self.residual

        status = self.status


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "distance": distance,
            "index": index,
            "links": links,
            "margin": margin,
            "residual": residual,
            "status": status,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        def _parse_distance(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        distance = _parse_distance(d.pop("distance"))


        index = d.pop("index")

        links = []
        _links = d.pop("links")
        for links_item_data in (_links):
            links_item = cast(list[int], links_item_data)

            links.append(links_item)


        def _parse_margin(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        margin = _parse_margin(d.pop("margin"))


        def _parse_residual(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        residual = _parse_residual(d.pop("residual"))


        status = d.pop("status")

        failure_case = cls(
            distance=distance,
            index=index,
            links=links,
            margin=margin,
            residual=residual,
            status=status,
        )

        return failure_case

