from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.complex_number import ComplexNumber





T = TypeVar("T", bound="EdgeOut")



@_attrs_define
class EdgeOut:
    """ Edge ``source → target``: agent ``target`` uses agent ``source``'s state.

        Attributes:
            source (int): 0-based agent whose state is used (column j of M).
            target (int): 0-based agent that uses it (row i of M).
            weight (ComplexNumber): A complex number ``re + j·im``.
     """

    source: int
    target: int
    weight: ComplexNumber





    def to_dict(self) -> dict[str, Any]:
        from ..models.complex_number import ComplexNumber # noqa: PLC0415
        source = self.source

        target = self.target

        weight = self.weight.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "source": source,
            "target": target,
            "weight": weight,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.complex_number import ComplexNumber # noqa: PLC0415
        d = dict(src_dict)
        source = d.pop("source")

        target = d.pop("target")

        weight = ComplexNumber.from_dict(d.pop("weight"))




        edge_out = cls(
            source=source,
            target=target,
            weight=weight,
        )

        return edge_out

