from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="ProjectedColumnOut")



@_attrs_define
class ProjectedColumnOut:
    """ An eigenvector column replaced by its closest achievable vector.

        Attributes:
            column (int): 0-based column index.
            distance (float): Relative change ‖v̂ − v‖ / ‖v‖.
     """

    column: int
    distance: float





    def to_dict(self) -> dict[str, Any]:
        column = self.column

        distance = self.distance


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "column": column,
            "distance": distance,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        column = d.pop("column")

        distance = d.pop("distance")

        projected_column_out = cls(
            column=column,
            distance=distance,
        )

        return projected_column_out

