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
  from ..models.binary_array import BinaryArray





T = TypeVar("T", bound="SparseMatrixInput")



@_attrs_define
class SparseMatrixInput:
    """ A sparse matrix in coordinate form, as a request gives it: ``im`` may be left out
    (a real matrix; duplicates are summed).

        Attributes:
            col (BinaryArray | list[int]): Non-negative integers: a JSON list or the int64 binary form.
            format_ (Literal['coo']): Always `coo`.
            re (BinaryArray | list[float]): Real numbers: a JSON list or the float64 binary form.
            row (BinaryArray | list[int]): Non-negative integers: a JSON list or the int64 binary form.
            shape (list[int]): [rows, cols].
            im (BinaryArray | list[float] | Unset): Real numbers: a JSON list or the float64 binary form.
     """

    col: BinaryArray | list[int]
    format_: Literal['coo']
    re: BinaryArray | list[float]
    row: BinaryArray | list[int]
    shape: list[int]
    im: BinaryArray | list[float] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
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
        field_dict.update(self.additional_properties)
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


        def _parse_im(data: object) -> BinaryArray | list[float] | Unset:
            if isinstance(data, Unset):
                return data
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

        im = _parse_im(d.pop("im", UNSET))


        sparse_matrix_input = cls(
            col=col,
            format_=format_,
            re=re,
            row=row,
            shape=shape,
            im=im,
        )


        sparse_matrix_input.additional_properties = d
        return sparse_matrix_input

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
