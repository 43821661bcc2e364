from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.svg_out import SvgOut
  from ..models.trajectory_out import TrajectoryOut





T = TypeVar("T", bound="SimulateResponse")



@_attrs_define
class SimulateResponse:
    """ The trajectory (and, with render, its picture).

        Attributes:
            trajectory (TrajectoryOut): A sampled closed-loop trajectory and how close it ends to the target set.

                See docs/theory.md §9.
            svg (None | SvgOut | Unset): Pictures, when `render` was `svg`.
     """

    trajectory: TrajectoryOut
    svg: None | SvgOut | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.svg_out import SvgOut # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut # noqa: PLC0415
        trajectory = self.trajectory.to_dict()

        svg: dict[str, Any] | None | Unset
        if isinstance(self.svg, Unset):
            svg = UNSET
        elif isinstance(self.svg, SvgOut):
            svg = self.svg.to_dict()
        else:
            svg = self.svg


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "trajectory": trajectory,
        })
        if svg is not UNSET:
            field_dict["svg"] = svg

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.svg_out import SvgOut # noqa: PLC0415
        from ..models.trajectory_out import TrajectoryOut # noqa: PLC0415
        d = dict(src_dict)
        trajectory = TrajectoryOut.from_dict(d.pop("trajectory"))




        def _parse_svg(data: object) -> None | SvgOut | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                svg_type_0 = SvgOut.from_dict(data)



                return svg_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SvgOut | Unset, data)

        svg = _parse_svg(d.pop("svg", UNSET))


        simulate_response = cls(
            trajectory=trajectory,
            svg=svg,
        )

        return simulate_response

