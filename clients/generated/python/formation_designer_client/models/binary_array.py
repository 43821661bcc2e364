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
            shape (list[int]): Array shape, e.g. [n] or [rows, cols] (at most 2 entries in a request).
     """

    base64: str
    dtype: BinaryArrayDtype
    shape: list[int]





    def to_dict(self) -> dict[str, Any]:
        base64 = self.base64

        dtype = self.dtype.value

        shape = self.shape




        field_dict: dict[str, Any] = {}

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

        return binary_array

