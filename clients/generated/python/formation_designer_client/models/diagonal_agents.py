from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.complex_vector import ComplexVector





T = TypeVar("T", bound="DiagonalAgents")



@_attrs_define
class DiagonalAgents:
    """ Uncoupled agents ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ`` (A and B diagonal).

        Attributes:
            a (BinaryArray | ComplexVector | list[float]): A vector: {re, im}, a plain array of real numbers, or the binary
                form.
            b (BinaryArray | ComplexVector | list[float]): A vector: {re, im}, a plain array of real numbers, or the binary
                form.
     """

    a: BinaryArray | ComplexVector | list[float]
    b: BinaryArray | ComplexVector | list[float]





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        a: dict[str, Any] | list[float]
        if isinstance(self.a, ComplexVector):
            a = self.a.to_dict()
        elif isinstance(self.a, BinaryArray):
            a = self.a.to_dict()
        else:
            a = self.a




        b: dict[str, Any] | list[float]
        if isinstance(self.b, ComplexVector):
            b = self.b.to_dict()
        elif isinstance(self.b, BinaryArray):
            b = self.b.to_dict()
        else:
            b = self.b





        field_dict: dict[str, Any] = {}

        field_dict.update({
            "a": a,
            "b": b,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        d = dict(src_dict)
        def _parse_a(data: object) -> BinaryArray | ComplexVector | list[float]:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = ComplexVector.from_dict(data)



                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = BinaryArray.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_vector_input_type_2 = cast(list[float], data)

            return componentsschemas_vector_input_type_2

        a = _parse_a(d.pop("a"))


        def _parse_b(data: object) -> BinaryArray | ComplexVector | list[float]:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = ComplexVector.from_dict(data)



                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = BinaryArray.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            componentsschemas_vector_input_type_2 = cast(list[float], data)

            return componentsschemas_vector_input_type_2

        b = _parse_b(d.pop("b"))


        diagonal_agents = cls(
            a=a,
            b=b,
        )

        return diagonal_agents

