from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput





T = TypeVar("T", bound="DiagonalAgents")



@_attrs_define
class DiagonalAgents:
    """ Uncoupled agents ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ`` (A and B diagonal), ``kind: diagonal``.

        Attributes:
            a (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im}, or the
                binary form.
            b (BinaryVector | ComplexVectorInput | list[float]): A vector: a plain array of real numbers, {re, im}, or the
                binary form.
            kind (Literal['diagonal']): Always `diagonal` (may be left out: {a, b} says it).
     """

    a: BinaryVector | ComplexVectorInput | list[float]
    b: BinaryVector | ComplexVectorInput | list[float]
    kind: Literal['diagonal']





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        a: dict[str, Any] | list[float]
        if isinstance(self.a, list):
            a = self.a


        elif isinstance(self.a, ComplexVectorInput):
            a = self.a.to_dict()
        else:
            a = self.a.to_dict()


        b: dict[str, Any] | list[float]
        if isinstance(self.b, list):
            b = self.b


        elif isinstance(self.b, ComplexVectorInput):
            b = self.b.to_dict()
        else:
            b = self.b.to_dict()


        kind = self.kind


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "a": a,
            "b": b,
            "kind": kind,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        d = dict(src_dict)
        def _parse_a(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = cast(list[float], data)

                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = ComplexVectorInput.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



            return componentsschemas_vector_input_type_2

        a = _parse_a(d.pop("a"))


        def _parse_b(data: object) -> BinaryVector | ComplexVectorInput | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = cast(list[float], data)

                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = ComplexVectorInput.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



            return componentsschemas_vector_input_type_2

        b = _parse_b(d.pop("b"))


        kind = cast(Literal['diagonal'] , d.pop("kind"))
        if kind != 'diagonal':
            raise ValueError(f"kind must match const 'diagonal', got '{kind}'")

        diagonal_agents = cls(
            a=a,
            b=b,
            kind=kind,
        )

        return diagonal_agents

