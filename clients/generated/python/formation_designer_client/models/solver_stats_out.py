from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="SolverStatsOut")



@_attrs_define
class SolverStatsOut:
    """ What the convex solver reported.

        Attributes:
            compile_time (float): Problem compilation time in seconds.
            iterations (int | None): Solver iterations, when reported.
            objective (float | None): Optimal objective value, when there is one.
            solve_time (float): Solver time in seconds.
            status (str): cvxpy status, e.g. optimal.
     """

    compile_time: float
    iterations: int | None
    objective: float | None
    solve_time: float
    status: str





    def to_dict(self) -> dict[str, Any]:
        compile_time = self.compile_time

        iterations: int | None
        iterations = self.iterations

        objective: float | None
        objective = self.objective

        solve_time = self.solve_time

        status = self.status


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "compile_time": compile_time,
            "iterations": iterations,
            "objective": objective,
            "solve_time": solve_time,
            "status": status,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        compile_time = d.pop("compile_time")

        def _parse_iterations(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        iterations = _parse_iterations(d.pop("iterations"))


        def _parse_objective(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        objective = _parse_objective(d.pop("objective"))


        solve_time = d.pop("solve_time")

        status = d.pop("status")

        solver_stats_out = cls(
            compile_time=compile_time,
            iterations=iterations,
            objective=objective,
            solve_time=solve_time,
            status=status,
        )

        return solver_stats_out

