from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast






T = TypeVar("T", bound="DoubleIntegratorModel")



@_attrs_define
class DoubleIntegratorModel:
    """ Position and velocity: ``ṗ = v``, ``v̇ = −damping·v + gain·u``.

        Attributes:
            kind (Literal['double_integrator']): Always `double_integrator`.
            damping (float | None | Unset): Linear drag d ≥ 0.
            gain (float | None | Unset): The input gain (1/mass, default 1).
            name (None | str | Unset): What the agent is (tables, errors).
     """

    kind: Literal['double_integrator']
    damping: float | None | Unset = UNSET
    gain: float | None | Unset = UNSET
    name: None | str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        damping: float | None | Unset
        if isinstance(self.damping, Unset):
            damping = UNSET
        else:
            damping = self.damping

        gain: float | None | Unset
        if isinstance(self.gain, Unset):
            gain = UNSET
        else:
            gain = self.gain

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
        })
        if damping is not UNSET:
            field_dict["damping"] = damping
        if gain is not UNSET:
            field_dict["gain"] = gain
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal['double_integrator'] , d.pop("kind"))
        if kind != 'double_integrator':
            raise ValueError(f"kind must match const 'double_integrator', got '{kind}'")

        def _parse_damping(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        damping = _parse_damping(d.pop("damping", UNSET))


        def _parse_gain(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        gain = _parse_gain(d.pop("gain", UNSET))


        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        double_integrator_model = cls(
            kind=kind,
            damping=damping,
            gain=gain,
            name=name,
        )

        return double_integrator_model

