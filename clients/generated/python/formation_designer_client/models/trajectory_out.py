from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.binary_array import BinaryArray
  from ..models.binary_matrix import BinaryMatrix
  from ..models.complex_vector import ComplexVector
  from ..models.dense_matrix import DenseMatrix
  from ..models.sparse_matrix import SparseMatrix
  from ..models.trajectory_out_metrics import TrajectoryOutMetrics





T = TypeVar("T", bound="TrajectoryOut")



@_attrs_define
class TrajectoryOut:
    """ A sampled closed-loop trajectory and how close it ends to the target set.

    See docs/theory.md §9.

        Attributes:
            condition (float | None): cond(V) when the modal solution factored V.
            limit (BinaryArray | ComplexVector | None): The final state predicted from x0 alone, when it can be predicted.
            limit_distance (float | None): ‖x(T) − limit‖ / ‖x(T)‖, when there is a limit.
            method (str): How the states were computed.
            metrics (TrajectoryOutMetrics): Problem-specific final-time numbers.
            notes (list[str]): Why a method was chosen, what could not be predicted.
            problem (None | str): scalable, rigid, circular, or null (assign).
            states (BinaryMatrix | DenseMatrix | SparseMatrix): A complex matrix: {format: dense}, {format: coo} or {format:
                binary} (complex128).
            target (str): The target set, in words.
            target_distance (float | None): Distance of the final state to the target set, relative to its norm.
            times (BinaryArray | list[float]): A real vector: a JSON list, or float64 binary when asked.
     """

    condition: float | None
    limit: BinaryArray | ComplexVector | None
    limit_distance: float | None
    method: str
    metrics: TrajectoryOutMetrics
    notes: list[str]
    problem: None | str
    states: BinaryMatrix | DenseMatrix | SparseMatrix
    target: str
    target_distance: float | None
    times: BinaryArray | list[float]





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        from ..models.trajectory_out_metrics import TrajectoryOutMetrics # noqa: PLC0415
        condition: float | None
        condition = self.condition

        limit: dict[str, Any] | None
        if isinstance(self.limit, ComplexVector):
            limit = self.limit.to_dict()
        elif isinstance(self.limit, BinaryArray):
            limit = self.limit.to_dict()
        else:
            limit = self.limit

        limit_distance: float | None
        limit_distance = self.limit_distance

        method = self.method

        metrics = self.metrics.to_dict()

        notes = self.notes



        problem: None | str
        problem = self.problem

        states: dict[str, Any]
        if isinstance(self.states, DenseMatrix):
            states = self.states.to_dict()
        elif isinstance(self.states, SparseMatrix):
            states = self.states.to_dict()
        else:
            states = self.states.to_dict()


        target = self.target

        target_distance: float | None
        target_distance = self.target_distance

        times: dict[str, Any] | list[float]
        if isinstance(self.times, list):
            times = self.times


        else:
            times = self.times.to_dict()



        field_dict: dict[str, Any] = {}

        field_dict.update({
            "condition": condition,
            "limit": limit,
            "limit_distance": limit_distance,
            "method": method,
            "metrics": metrics,
            "notes": notes,
            "problem": problem,
            "states": states,
            "target": target,
            "target_distance": target_distance,
            "times": times,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_array import BinaryArray # noqa: PLC0415
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.complex_vector import ComplexVector # noqa: PLC0415
        from ..models.dense_matrix import DenseMatrix # noqa: PLC0415
        from ..models.sparse_matrix import SparseMatrix # noqa: PLC0415
        from ..models.trajectory_out_metrics import TrajectoryOutMetrics # noqa: PLC0415
        d = dict(src_dict)
        def _parse_condition(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        condition = _parse_condition(d.pop("condition"))


        def _parse_limit(data: object) -> BinaryArray | ComplexVector | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_out_type_0 = ComplexVector.from_dict(data)



                return componentsschemas_vector_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_out_type_1 = BinaryArray.from_dict(data)



                return componentsschemas_vector_out_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryArray | ComplexVector | None, data)

        limit = _parse_limit(d.pop("limit"))


        def _parse_limit_distance(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        limit_distance = _parse_limit_distance(d.pop("limit_distance"))


        method = d.pop("method")

        metrics = TrajectoryOutMetrics.from_dict(d.pop("metrics"))




        notes = cast(list[str], d.pop("notes"))


        def _parse_problem(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        problem = _parse_problem(d.pop("problem"))


        def _parse_states(data: object) -> BinaryMatrix | DenseMatrix | SparseMatrix:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_0 = DenseMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_out_type_1 = SparseMatrix.from_dict(data)



                return componentsschemas_matrix_out_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_matrix_out_type_2 = BinaryMatrix.from_dict(data)



            return componentsschemas_matrix_out_type_2

        states = _parse_states(d.pop("states"))


        target = d.pop("target")

        def _parse_target_distance(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        target_distance = _parse_target_distance(d.pop("target_distance"))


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


        trajectory_out = cls(
            condition=condition,
            limit=limit,
            limit_distance=limit_distance,
            method=method,
            metrics=metrics,
            notes=notes,
            problem=problem,
            states=states,
            target=target,
            target_distance=target_distance,
            times=times,
        )

        return trajectory_out

