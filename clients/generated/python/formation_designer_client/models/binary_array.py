from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.binary_array_dtype import BinaryArrayDtype
from typing import cast






T = TypeVar("T", bound="BinaryArray")



@_attrs_define
class BinaryArray:
    """ An array in binary form: little-endian, C order, standard padded base64.

        Attributes:
            base64 (str): The raw little-endian bytes in C order, base64-encoded.
            dtype (BinaryArrayDtype): Element type: float64 (8 bytes), complex128 (16 bytes: re, im) or int64.
            shape (list[int]): Array shape, e.g. [n] or [rows, cols].
     """

    base64: str
    dtype: BinaryArrayDtype
    shape: list[int]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        base64 = self.base64

        dtype = self.dtype.value

        shape = self.shape




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "base64": base64,
            "dtype": dtype,
            "shape": shape,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        base64 = d.pop("base64")

        dtype = BinaryArrayDtype(d.pop("dtype"))




        shape = cast(list[int], d.pop("shape"))


        binary_array = cls(
            base64=base64,
            dtype=dtype,
            shape=shape,
        )


        binary_array.additional_properties = d
        return binary_array

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
