from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Problem")



@_attrs_define
class Problem:
    """ An RFC 9457 problem document, with the designer's machine-readable ``code``.

        Attributes:
            code (str): Stable machine-readable name, one of: `design_error`, `invalid_input`, `not_achievable`,
                `ill_conditioned`, `infeasible`, `solver_failed`, `limit_exceeded`, `body_too_large`, `unsupported_media_type`,
                `request_timeout`, `busy`, `not_found`, `unauthorized`, `forbidden`, `internal_error`, `idempotency_conflict`,
                `job_not_finished`, `job_cancelled`, `job_time_limit`, `worker_crashed`, `worker_lost`, `method_not_allowed`,
                `http_error`.
            detail (str): What was wrong with this request, and what to do.
            status (int): The HTTP status code.
            title (str): Short human-readable summary of the problem type.
            type_ (str): URI reference naming the problem type: `urn:formation-designer:<code>`.
            columns (list[int] | None | Unset): 0-based eigenvector columns at fault (not_achievable, invalid_input).
            condition (float | None | Unset): Condition number of the eigenvector matrix (ill_conditioned).
            nodes (list[int] | None | Unset): 0-based agents at fault, when some are.
            residuals (list[float] | None | Unset): For each failing column, its relative distance from achievability.
     """

    code: str
    detail: str
    status: int
    title: str
    type_: str
    columns: list[int] | None | Unset = UNSET
    condition: float | None | Unset = UNSET
    nodes: list[int] | None | Unset = UNSET
    residuals: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        code = self.code

        detail = self.detail

        status = self.status

        title = self.title

        type_ = self.type_

        columns: list[int] | None | Unset
        if isinstance(self.columns, Unset):
            columns = UNSET
        elif isinstance(self.columns, list):
            columns = self.columns


        else:
            columns = self.columns

        condition: float | None | Unset
        if isinstance(self.condition, Unset):
            condition = UNSET
        else:
            condition = self.condition

        nodes: list[int] | None | Unset
        if isinstance(self.nodes, Unset):
            nodes = UNSET
        elif isinstance(self.nodes, list):
            nodes = self.nodes


        else:
            nodes = self.nodes

        residuals: list[float] | None | Unset
        if isinstance(self.residuals, Unset):
            residuals = UNSET
        elif isinstance(self.residuals, list):
            residuals = self.residuals


        else:
            residuals = self.residuals


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "code": code,
            "detail": detail,
            "status": status,
            "title": title,
            "type": type_,
        })
        if columns is not UNSET:
            field_dict["columns"] = columns
        if condition is not UNSET:
            field_dict["condition"] = condition
        if nodes is not UNSET:
            field_dict["nodes"] = nodes
        if residuals is not UNSET:
            field_dict["residuals"] = residuals

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        code = d.pop("code")

        detail = d.pop("detail")

        status = d.pop("status")

        title = d.pop("title")

        type_ = d.pop("type")

        def _parse_columns(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                columns_type_0 = cast(list[int], data)

                return columns_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        columns = _parse_columns(d.pop("columns", UNSET))


        def _parse_condition(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        condition = _parse_condition(d.pop("condition", UNSET))


        def _parse_nodes(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                nodes_type_0 = cast(list[int], data)

                return nodes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        nodes = _parse_nodes(d.pop("nodes", UNSET))


        def _parse_residuals(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                residuals_type_0 = cast(list[float], data)

                return residuals_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        residuals = _parse_residuals(d.pop("residuals", UNSET))


        problem = cls(
            code=code,
            detail=detail,
            status=status,
            title=title,
            type_=type_,
            columns=columns,
            condition=condition,
            nodes=nodes,
            residuals=residuals,
        )


        problem.additional_properties = d
        return problem

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
