from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="DenseMatrixInput")



@_attrs_define
class DenseMatrixInput:
    """ A dense matrix as a request gives it: ``format: dense``, ``re`` and (complex) ``im``.

        Attributes:
            format_ (Literal['dense']): Always `dense`.
            re (list[list[float]]): Real parts, one list per row.
            im (list[list[float]] | Unset): Imaginary parts, same shape as re; left out for a real matrix.
     """

    format_: Literal['dense']
    re: list[list[float]]
    im: list[list[float]] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        format_ = self.format_

        re = []
        for re_item_data in self.re:
            re_item = re_item_data


            re.append(re_item)



        im: list[list[float]] | Unset = UNSET
        if not isinstance(self.im, Unset):
            im = []
            for im_item_data in self.im:
                im_item = im_item_data


                im.append(im_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "format": format_,
            "re": re,
        })
        if im is not UNSET:
            field_dict["im"] = im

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


        _im = d.pop("im", UNSET)
        im: list[list[float]] | Unset = UNSET
        if _im is not UNSET:
            im = []
            for im_item_data in _im:
                im_item = cast(list[float], im_item_data)

                im.append(im_item)


        dense_matrix_input = cls(
            format_=format_,
            re=re,
            im=im,
        )

        return dense_matrix_input

