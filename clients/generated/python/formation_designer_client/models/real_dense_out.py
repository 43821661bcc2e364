from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="RealDenseOut")



@_attrs_define
class RealDenseOut:
    """ A real matrix as an object: ``format: dense`` and its rows ``re``.

        Attributes:
            format_ (Literal['dense']): Always `dense`.
            re (list[list[float]]): The rows.
     """

    format_: Literal['dense']
    re: list[list[float]]





    def to_dict(self) -> dict[str, Any]:
        format_ = self.format_

        re = []
        for re_item_data in self.re:
            re_item = re_item_data


            re.append(re_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "format": format_,
            "re": re,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        format_ = cast(Literal['dense'] , d.pop("format"))
        if format_ != 'dense':
            raise ValueError(f"format must match const 'dense', got '{format_}'")

        re = []
        _re = d.pop("re")
        for re_item_data in (_re):
            re_item = cast(list[float], re_item_data)

            re.append(re_item)


        real_dense_out = cls(
            format_=format_,
            re=re,
        )

        return real_dense_out

