from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="AffineSimulate")



@_attrs_define
class AffineSimulate:
    """ Exact trajectories from ``initial_positions`` on ``linspace(0, t_final, samples)``.

        Attributes:
            t_final (float): Final time (the grid starts at 0).
            samples (int | Unset): Sample times, end points included (samples × agents × d at most the server's
                FORMATION_MAX_TRAJECTORY_VALUES). Default: 51.
     """

    t_final: float
    samples: int | Unset = 51





    def to_dict(self) -> dict[str, Any]:
        t_final = self.t_final

        samples = self.samples


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "t_final": t_final,
        })
        if samples is not UNSET:
            field_dict["samples"] = samples

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        t_final = d.pop("t_final")

        samples = d.pop("samples", UNSET)

        affine_simulate = cls(
            t_final=t_final,
            samples=samples,
        )

        return affine_simulate

