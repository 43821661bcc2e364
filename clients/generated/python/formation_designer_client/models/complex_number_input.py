from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="ComplexNumberInput")



@_attrs_define
class ComplexNumberInput:
    """ A complex number ``re + j·im`` in a request.

        Attributes:
            im (float): Imaginary part.
            re (float): Real part.
     """

    im: float
    re: float





    def to_dict(self) -> dict[str, Any]:
        im = self.im

        re = self.re


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "im": im,
            "re": re,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        im = d.pop("im")

        re = d.pop("re")

        complex_number_input = cls(
            im=im,
            re=re,
        )

        return complex_number_input

