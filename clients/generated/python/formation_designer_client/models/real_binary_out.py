from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="RealBinaryOut")



@_attrs_define
class RealBinaryOut:
    """ A real array in binary form, tagged ``format: binary`` (float64; see BinaryArray).

        Attributes:
            base64 (str): The raw little-endian bytes in C order, base64-encoded.
            dtype (Literal['float64']): Element type: float64 (8 bytes).
            format_ (Literal['binary']): Always `binary`.
            shape (list[int]): Array shape.
     """

    base64: str
    dtype: Literal['float64']
    format_: Literal['binary']
    shape: list[int]





    def to_dict(self) -> dict[str, Any]:
        base64 = self.base64

        dtype = self.dtype

        format_ = self.format_

        shape = self.shape




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "base64": base64,
            "dtype": dtype,
            "format": format_,
            "shape": shape,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        base64 = d.pop("base64")

        dtype = cast(Literal['float64'] , d.pop("dtype"))
        if dtype != 'float64':
            raise ValueError(f"dtype must match const 'float64', got '{dtype}'")

        format_ = cast(Literal['binary'] , d.pop("format"))
        if format_ != 'binary':
            raise ValueError(f"format must match const 'binary', got '{format_}'")

        shape = cast(list[int], d.pop("shape"))


        real_binary_out = cls(
            base64=base64,
            dtype=dtype,
            format_=format_,
            shape=shape,
        )

        return real_binary_out

