from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.binary_matrix_dtype import BinaryMatrixDtype
from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="BinaryMatrix")



@_attrs_define
class BinaryMatrix:
    """ A matrix in binary form, tagged ``format: binary`` (see BinaryArray).

        Attributes:
            base64 (str): The raw little-endian bytes in C order, base64-encoded.
            dtype (BinaryMatrixDtype): Element type: float64 (8 bytes), complex128 (16 bytes: re, im) or int64.
            format_ (Literal['binary']): Always `binary`.
            shape (list[int]): [rows, cols].
     """

    base64: str
    dtype: BinaryMatrixDtype
    format_: Literal['binary']
    shape: list[int]





    def to_dict(self) -> dict[str, Any]:
        base64 = self.base64

        dtype = self.dtype.value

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

        dtype = BinaryMatrixDtype(d.pop("dtype"))




        format_ = cast(Literal['binary'] , d.pop("format"))
        if format_ != 'binary':
            raise ValueError(f"format must match const 'binary', got '{format_}'")

        shape = cast(list[int], d.pop("shape"))


        binary_matrix = cls(
            base64=base64,
            dtype=dtype,
            format_=format_,
            shape=shape,
        )

        return binary_matrix

