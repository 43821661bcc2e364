from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="VerificationOut")



@_attrs_define
class VerificationOut:
    """ What was checked on the returned numbers.

        Attributes:
            condition_number (float | None): cond(V) of the eigenvector matrix, when one was inverted.
            converges (bool | None): The problem's convergence conditions hold on the actual closed loop; null when the
                request poses no formation problem (plain /v1/assign).
            is_real (bool): The gain is real.
            margin (float | None): Convergence rate −max Re λ over the non-formation eigenvalues; null when not applicable.
            residual (float): Relative residual on the returned closed loop M = A + B F: for /v1/assign (‖M V − V J‖ + ρ‖V‖)
                / ((‖M‖ + max|λ|)‖V‖), ρ bounding the rounding of M, so a gain that cancels a large A shows here; above
                `tolerance` the eigenvalues are not certified and `notes` says why.
            tolerance (float): Relative tolerance used for zeros and achievability.
            formation_residual (float | None | Unset): ‖M f‖ / (‖M‖ ‖f‖) (and the analogue for Problems 2, 3).
            method (None | str | Unset): How convergence was checked: structure, residual or eigensolve.
            notes (list[str] | Unset): Anything worth knowing.
     """

    condition_number: float | None
    converges: bool | None
    is_real: bool
    margin: float | None
    residual: float
    tolerance: float
    formation_residual: float | None | Unset = UNSET
    method: None | str | Unset = UNSET
    notes: list[str] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        condition_number: float | None
        condition_number = self.condition_number

        converges: bool | None
        converges = self.converges

        is_real = self.is_real

        margin: float | None
        margin = self.margin

        residual = self.residual

        tolerance = self.tolerance

        formation_residual: float | None | Unset
        if isinstance(self.formation_residual, Unset):
            formation_residual = UNSET
        else:
            formation_residual = self.formation_residual

        method: None | str | Unset
        if isinstance(self.method, Unset):
            method = UNSET
        else:
            method = self.method

        notes: list[str] | Unset = UNSET
        if not isinstance(self.notes, Unset):
            notes = self.notes




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "condition_number": condition_number,
            "converges": converges,
            "is_real": is_real,
            "margin": margin,
            "residual": residual,
            "tolerance": tolerance,
        })
        if formation_residual is not UNSET:
            field_dict["formation_residual"] = formation_residual
        if method is not UNSET:
            field_dict["method"] = method
        if notes is not UNSET:
            field_dict["notes"] = notes

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        def _parse_condition_number(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        condition_number = _parse_condition_number(d.pop("condition_number"))


        def _parse_converges(data: object) -> bool | None:
            if data is None:
                return data
            return cast(bool | None, data)

        converges = _parse_converges(d.pop("converges"))


        is_real = d.pop("is_real")

        def _parse_margin(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        margin = _parse_margin(d.pop("margin"))


        residual = d.pop("residual")

        tolerance = d.pop("tolerance")

        def _parse_formation_residual(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        formation_residual = _parse_formation_residual(d.pop("formation_residual", UNSET))


        def _parse_method(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        method = _parse_method(d.pop("method", UNSET))


        notes = cast(list[str], d.pop("notes", UNSET))


        verification_out = cls(
            condition_number=condition_number,
            converges=converges,
            is_real=is_real,
            margin=margin,
            residual=residual,
            tolerance=tolerance,
            formation_residual=formation_residual,
            method=method,
            notes=notes,
        )

        return verification_out

