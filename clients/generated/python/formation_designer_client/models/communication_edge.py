from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="CommunicationEdge")



@_attrs_define
class CommunicationEdge:
    """ Input ``target`` reads state ``source``: ``F[target, source] ≠ 0``.

        Attributes:
            source (int): 0-based agent whose state is read.
            target (int): 0-based input (agent) that reads it.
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

        communication_edge = cls(
            source=source,
            target=target,
        )

        return communication_edge

