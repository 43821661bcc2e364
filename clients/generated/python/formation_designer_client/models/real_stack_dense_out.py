from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="RealStackDenseOut")



@_attrs_define
class RealStackDenseOut:
    """ Real matrices one after another: ``format: dense`` and ``re[k]``, the k-th matrix.

        Attributes:
            format_ (Literal['dense']): Always `dense`.
            re (list[list[list[float]]]): re[k][i]: row i of matrix k.
     """

    format_: Literal['dense']
    re: list[list[list[float]]]





    def to_dict(self) -> dict[str, Any]:
        format_ = self.format_

        re = []
        for re_item_data in self.re:
            re_item = []
            for re_item_item_data in re_item_data:
                re_item_item = re_item_item_data


                re_item.append(re_item_item)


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
            re_item = []
            _re_item = re_item_data
            for re_item_item_data in (_re_item):
                re_item_item = cast(list[float], re_item_item_data)

                re_item.append(re_item_item)

            re.append(re_item)


        real_stack_dense_out = cls(
            format_=format_,
            re=re,
        )

        return real_stack_dense_out

