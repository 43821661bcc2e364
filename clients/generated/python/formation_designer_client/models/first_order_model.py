from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="FirstOrderModel")



@_attrs_define
class FirstOrderModel:
    """ The paper's agent ``ẋ = a x + b u`` (position x).

        Attributes:
            kind (Literal['first_order']): Always `first_order`.
            a (float | None | Unset): The drift a (default 0).
            b (float | None | Unset): The input gain b ≠ 0 (default 1).
            name (None | str | Unset): What the agent is (tables, errors).
     """

    kind: Literal['first_order']
    a: float | None | Unset = UNSET
    b: float | None | Unset = UNSET
    name: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        a: float | None | Unset
        if isinstance(self.a, Unset):
            a = UNSET
        else:
            a = self.a

        b: float | None | Unset
        if isinstance(self.b, Unset):
            b = UNSET
        else:
            b = self.b

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
        })
        if a is not UNSET:
            field_dict["a"] = a
        if b is not UNSET:
            field_dict["b"] = b
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal['first_order'] , d.pop("kind"))
        if kind != 'first_order':
            raise ValueError(f"kind must match const 'first_order', got '{kind}'")

        def _parse_a(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        a = _parse_a(d.pop("a", UNSET))


        def _parse_b(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        b = _parse_b(d.pop("b", UNSET))


        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        first_order_model = cls(
            kind=kind,
            a=a,
            b=b,
            name=name,
        )

        return first_order_model

