from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="DenseMatrix")



@_attrs_define
class DenseMatrix:
    """ A dense complex matrix, tagged with ``format: dense``.

        Attributes:
            format_ (Literal['dense']): Always `dense`.
            im (list[list[float]]): Imaginary parts, same shape as re.
            re (list[list[float]]): Real parts, one list per row.
     """

    format_: Literal['dense']
    im: list[list[float]]
    re: list[list[float]]





    def to_dict(self) -> dict[str, Any]:
        format_ = self.format_

        im = []
        for im_item_data in self.im:
            im_item = im_item_data


            im.append(im_item)



        re = []
        for re_item_data in self.re:
            re_item = re_item_data


            re.append(re_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "format": format_,
            "im": im,
            "re": re,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        format_ = cast(Literal['dense'] , d.pop("format"))
        if format_ != 'dense':
            raise ValueError(f"format must match const 'dense', got '{format_}'")

        im = []
        _im = d.pop("im")
        for im_item_data in (_im):
            im_item = cast(list[float], im_item_data)

            im.append(im_item)


        re = []
        _re = d.pop("re")
        for re_item_data in (_re):
            re_item = cast(list[float], re_item_data)

            re.append(re_item)


        dense_matrix = cls(
            format_=format_,
            im=im,
            re=re,
        )

        return dense_matrix

