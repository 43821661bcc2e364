from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.binary_vector_dtype import BinaryVectorDtype
from typing import cast






T = TypeVar("T", bound="BinaryVector")



@_attrs_define
class BinaryVector:
    """ A vector in binary form (request): ``shape`` is ``[n]``.

        Attributes:
            base64 (str): The raw little-endian bytes in C order, base64-encoded.
            dtype (BinaryVectorDtype): Element type: float64 (8 bytes), complex128 (16 bytes: re, im) or int64.
            shape (list[int]): [n]: the number of entries.
     """

    base64: str
    dtype: BinaryVectorDtype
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

        dtype = BinaryVectorDtype(d.pop("dtype"))




        shape = cast(list[int], d.pop("shape"))


        binary_vector = cls(
            base64=base64,
            dtype=dtype,
            shape=shape,
        )

        return binary_vector

