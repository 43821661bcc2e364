from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="EdgePairOut")



@_attrs_define
class EdgePairOut:
    """ An edge ``source → target`` named in a response.

        Attributes:
            source (int): 0-based agent whose state is used.
            target (int): 0-based agent that uses it.
     """

    source: int
    target: int





    def to_dict(self) -> dict[str, Any]:
        source = self.source

        target = self.target


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "source": source,
            "target": target,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        source = d.pop("source")

        target = d.pop("target")

        edge_pair_out = cls(
            source=source,
            target=target,
        )

        return edge_pair_out

