from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray





T = TypeVar("T", bound="SparseMatrix")



@_attrs_define
class SparseMatrix:
    """ A sparse complex matrix in coordinate form (duplicates are summed on input).

        Attributes:
            col (BinaryArray | list[int]): Non-negative integers: a JSON list or the int64 binary form.
            format_ (Literal['coo']): Always `coo`.
            im (BinaryArray | list[float]): Real numbers: a JSON list or the float64 binary form.
            re (BinaryArray | list[float]): Real numbers: a JSON list or the float64 binary form.
            row (BinaryArray | list[int]): Non-negative integers: a JSON list or the int64 binary form.
            shape (list[int]): [rows, cols].
     """

    col: BinaryArray | list[int]
    format_: Literal['coo']
    im: BinaryArray | list[float]
    re: BinaryArray | list[float]
    row: BinaryArray | list[int]
    shape: list[int]





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        col: dict[str, Any] | list[int]
        if isinstance(self.col, list):
            col = self.col


        else:
            col = self.col.to_dict()


        format_ = self.format_

        im: dict[str, Any] | list[float]
        if isinstance(self.im, list):
            im = self.im


        else:
            im = self.im.to_dict()


        re: dict[str, Any] | list[float]
        if isinstance(self.re, list):
            re = self.re


        else:
            re = self.re.to_dict()


        row: dict[str, Any] | list[int]
        if isinstance(self.row, list):
            row = self.row


        else:
            row = self.row.to_dict()


        shape = self.shape




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "col": col,
            "format": format_,
            "im": im,
            "re": re,
            "row": row,
            "shape": shape,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        d = dict(src_dict)
        def _parse_col(data: object) -> BinaryArray | list[int]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_index_array_type_0 = cast(list[int], data)

                return componentsschemas_index_array_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_index_array_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_index_array_type_1

        col = _parse_col(d.pop("col"))


        format_ = cast(Literal['coo'] , d.pop("format"))
        if format_ != 'coo':
            raise ValueError(f"format must match const 'coo', got '{format_}'")

        def _parse_im(data: object) -> BinaryArray | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_array_type_0 = cast(list[float], data)

                return componentsschemas_real_array_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_array_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_real_array_type_1

        im = _parse_im(d.pop("im"))


        def _parse_re(data: object) -> BinaryArray | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_array_type_0 = cast(list[float], data)

                return componentsschemas_real_array_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_array_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_real_array_type_1

        re = _parse_re(d.pop("re"))


        def _parse_row(data: object) -> BinaryArray | list[int]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_index_array_type_0 = cast(list[int], data)

                return componentsschemas_index_array_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_index_array_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_index_array_type_1

        row = _parse_row(d.pop("row"))


        shape = cast(list[int], d.pop("shape"))


        sparse_matrix = cls(
            col=col,
            format_=format_,
            im=im,
            re=re,
            row=row,
            shape=shape,
        )

        return sparse_matrix

