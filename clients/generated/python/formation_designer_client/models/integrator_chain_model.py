from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="IntegratorChainModel")



@_attrs_define
class IntegratorChainModel:
    """ ``order`` integrators in series, the last damped (position: the first state).

        Attributes:
            kind (Literal['integrator_chain']): Always `integrator_chain`.
            order (int): The number of integrators.
            damping (float | None | Unset): Linear drag d ≥ 0.
            name (None | str | Unset): What the agent is (tables, errors).
     """

    kind: Literal['integrator_chain']
    order: int
    damping: float | None | Unset = UNSET
    name: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        order = self.order

        damping: float | None | Unset
        if isinstance(self.damping, Unset):
            damping = UNSET
        else:
            damping = self.damping

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
            "order": order,
        })
        if damping is not UNSET:
            field_dict["damping"] = damping
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal['integrator_chain'] , d.pop("kind"))
        if kind != 'integrator_chain':
            raise ValueError(f"kind must match const 'integrator_chain', got '{kind}'")

        order = d.pop("order")

        def _parse_damping(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        damping = _parse_damping(d.pop("damping", UNSET))


        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        integrator_chain_model = cls(
            kind=kind,
            order=order,
            damping=damping,
            name=name,
        )

        return integrator_chain_model

