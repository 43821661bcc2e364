from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="ComplexVector")



@_attrs_define
class ComplexVector:
    """ A complex vector as two real arrays of equal length.

        Attributes:
            im (list[float]): Imaginary parts (same length as re).
            re (list[float]): Real parts.
     """

    im: list[float]
    re: list[float]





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
        im = cast(list[float], d.pop("im"))


        re = cast(list[float], d.pop("re"))


        complex_vector = cls(
            im=im,
            re=re,
        )

        return complex_vector

