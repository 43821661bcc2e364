from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.complex_number_input import ComplexNumberInput





T = TypeVar("T", bound="FixedEigenvalue")



@_attrs_define
class FixedEigenvalue:
    """ An eigenvalue kept as given by :func:`choose_eigenvalues`.

        Attributes:
            column (int): 0-based eigenvector column.
            value (ComplexNumberInput | float): A number: plain (real) or {re, im}.
     """

    column: int
    value: ComplexNumberInput | float





    def to_dict(self) -> dict[str, Any]:
        from ..models.complex_number_input import ComplexNumberInput # noqa: PLC0415
        column = self.column

        value: dict[str, Any] | float
        if isinstance(self.value, ComplexNumberInput):
            value = self.value.to_dict()
        else:
            value = self.value


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "column": column,
            "value": value,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.complex_number_input import ComplexNumberInput # noqa: PLC0415
        d = dict(src_dict)
        column = d.pop("column")

        def _parse_value(data: object) -> ComplexNumberInput | float:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_scalar_input_type_1 = ComplexNumberInput.from_dict(data)



                return componentsschemas_scalar_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ComplexNumberInput | float, data)

        value = _parse_value(d.pop("value"))


        fixed_eigenvalue = cls(
            column=column,
            value=value,
        )

        return fixed_eigenvalue

