from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.binary_vector import BinaryVector





T = TypeVar("T", bound="SparseMatrixInput")



@_attrs_define
class SparseMatrixInput:
    """ A sparse matrix in coordinate form, as a request gives it: ``im`` may be left out
    (a real matrix; duplicates are summed).

        Attributes:
            col (BinaryVector | list[int]): Non-negative integers in a request: a JSON list or the int64 binary form.
            format_ (Literal['coo']): Always `coo`.
            re (BinaryVector | list[float]): Real numbers in a request: a JSON list or the float64 binary form.
            row (BinaryVector | list[int]): Non-negative integers in a request: a JSON list or the int64 binary form.
            shape (list[int]): [rows, cols].
            im (BinaryVector | list[float] | Unset): Real numbers in a request: a JSON list or the float64 binary form.
     """

    col: BinaryVector | list[int]
    format_: Literal['coo']
    re: BinaryVector | list[float]
    row: BinaryVector | list[int]
    shape: list[int]
    im: BinaryVector | list[float] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        col: dict[str, Any] | list[int]
        if isinstance(self.col, list):
            col = self.col


        else:
            col = self.col.to_dict()


        format_ = self.format_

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



        im: dict[str, Any] | list[float] | Unset
        if isinstance(self.im, Unset):
            im = UNSET
        elif isinstance(self.im, list):
            im = self.im


        else:
            im = self.im.to_dict()



        field_dict: dict[str, Any] = {}

        field_dict.update({
            "col": col,
            "format": format_,
            "re": re,
            "row": row,
            "shape": shape,
        })
        if im is not UNSET:
            field_dict["im"] = im

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        d = dict(src_dict)
        def _parse_col(data: object) -> BinaryVector | list[int]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_index_array_input_type_0 = cast(list[int], data)

                return componentsschemas_index_array_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_index_array_input_type_1 = BinaryVector.from_dict(data)



            return componentsschemas_index_array_input_type_1

        col = _parse_col(d.pop("col"))


        format_ = cast(Literal['coo'] , d.pop("format"))
        if format_ != 'coo':
            raise ValueError(f"format must match const 'coo', got '{format_}'")

        def _parse_re(data: object) -> BinaryVector | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_array_input_type_0 = cast(list[float], data)

                return componentsschemas_real_array_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_array_input_type_1 = BinaryVector.from_dict(data)



            return componentsschemas_real_array_input_type_1

        re = _parse_re(d.pop("re"))


        def _parse_row(data: object) -> BinaryVector | list[int]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_index_array_input_type_0 = cast(list[int], data)

                return componentsschemas_index_array_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_index_array_input_type_1 = BinaryVector.from_dict(data)



            return componentsschemas_index_array_input_type_1

        row = _parse_row(d.pop("row"))


        shape = cast(list[int], d.pop("shape"))


        def _parse_im(data: object) -> BinaryVector | list[float] | Unset:
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_array_input_type_0 = cast(list[float], data)

                return componentsschemas_real_array_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_array_input_type_1 = BinaryVector.from_dict(data)



            return componentsschemas_real_array_input_type_1

        im = _parse_im(d.pop("im", UNSET))


        sparse_matrix_input = cls(
            col=col,
            format_=format_,
            re=re,
            row=row,
            shape=shape,
            im=im,
        )

        return sparse_matrix_input

