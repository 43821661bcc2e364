from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.real_binary_out import RealBinaryOut
  from ..models.real_stack_dense_out import RealStackDenseOut





T = TypeVar("T", bound="AffineTrajectoryOut")



@_attrs_define
class AffineTrajectoryOut:
    """ Exact positions over time (``X* + e^{Mt}(X(0) − X*)``).

        Attributes:
            final_distance (float): max_i ‖Xᵢ(T) − X*ᵢ‖ (absolute).
            method (str): expm_multiply.
            positions (RealBinaryOut | RealStackDenseOut): Real matrices one after another (a 3-D array), dense or binary
                (float64).
            target_distance (float): final_distance / max(1, max_i ‖X*ᵢ‖): relative to the formation's size.
            times (BinaryArray | list[float]): A real vector: a JSON list, or float64 binary when asked.
     """

    final_distance: float
    method: str
    positions: RealBinaryOut | RealStackDenseOut
    target_distance: float
    times: BinaryArray | list[float]





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.real_binary_out import RealBinaryOut # noqa: PLC0415
        from ..models.real_stack_dense_out import RealStackDenseOut # noqa: PLC0415
        final_distance = self.final_distance

        method = self.method

        positions: dict[str, Any]
        if isinstance(self.positions, RealStackDenseOut):
            positions = self.positions.to_dict()
        else:
            positions = self.positions.to_dict()


        target_distance = self.target_distance

        times: dict[str, Any] | list[float]
        if isinstance(self.times, list):
            times = self.times


        else:
            times = self.times.to_dict()



        field_dict: dict[str, Any] = {}

        field_dict.update({
            "final_distance": final_distance,
            "method": method,
            "positions": positions,
            "target_distance": target_distance,
            "times": times,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.real_binary_out import RealBinaryOut # noqa: PLC0415
        from ..models.real_stack_dense_out import RealStackDenseOut # noqa: PLC0415
        d = dict(src_dict)
        final_distance = d.pop("final_distance")

        method = d.pop("method")

        def _parse_positions(data: object) -> RealBinaryOut | RealStackDenseOut:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_stack_out_type_0 = RealStackDenseOut.from_dict(data)



                return componentsschemas_real_stack_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_stack_out_type_1 = RealBinaryOut.from_dict(data)



            return componentsschemas_real_stack_out_type_1

        positions = _parse_positions(d.pop("positions"))


        target_distance = d.pop("target_distance")

        def _parse_times(data: object) -> BinaryArray | list[float]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_vector_out_type_0 = cast(list[float], data)

                return componentsschemas_real_vector_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_vector_out_type_1 = BinaryArray.from_dict(data)



            return componentsschemas_real_vector_out_type_1

        times = _parse_times(d.pop("times"))


        affine_trajectory_out = cls(
            final_distance=final_distance,
            method=method,
            positions=positions,
            target_distance=target_distance,
            times=times,
        )

        return affine_trajectory_out

