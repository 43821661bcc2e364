from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.affine_verification_out_dense_type_0 import AffineVerificationOutDenseType0





T = TypeVar("T", bound="AffineVerificationOut")



@_attrs_define
class AffineVerificationOut:
    """ What was checked on the returned closed loop (docs/affine.md).

        Attributes:
            converges (bool): Every check below holds.
            dense (AffineVerificationOutDenseType0 | None): Dense eigvals/rank check (small N).
            equilibrium_residual (float): At the predicted limit (pinned leaders).
            kernel_bound_ratio (float): Largest row residual over its rounding bound.
            kernel_residual (float): ‖M [P 1]‖_F / (‖M‖_F ‖[P 1]‖_F), followers' rows.
            left_residual (float): ‖W [P 1] − I‖ (free leaders).
            margin (float): −max Re of the other eigenvalues (by structure).
            max_amplification (float): Largest gᵢ = Σ|αᵢₖ| g(anchor): a leader displacement δ moves agent i by ≤ gᵢδ.
            max_depth (int): Longest anchor chain from a leader.
            method (str): structure or structure+dense.
            notes (list[str]): Anything worth knowing.
            semisimple (bool): The zero eigenvalue has d + 1 eigenvectors.
            tolerance (float): Relative tolerance used.
            zero_multiplicity (int): Zero eigenvalues by structure (d + 1 free, 0 pinned).
     """

    converges: bool
    dense: AffineVerificationOutDenseType0 | None
    equilibrium_residual: float
    kernel_bound_ratio: float
    kernel_residual: float
    left_residual: float
    margin: float
    max_amplification: float
    max_depth: int
    method: str
    notes: list[str]
    semisimple: bool
    tolerance: float
    zero_multiplicity: int





    def to_dict(self) -> dict[str, Any]:
        from ..models.affine_verification_out_dense_type_0 import AffineVerificationOutDenseType0 # noqa: PLC0415
        converges = self.converges

        dense: dict[str, Any] | None
        if isinstance(self.dense, AffineVerificationOutDenseType0):
            dense = self.dense.to_dict()
        else:
            dense = self.dense

        equilibrium_residual = self.equilibrium_residual

        kernel_bound_ratio = self.kernel_bound_ratio

        kernel_residual = self.kernel_residual

        left_residual = self.left_residual

        margin = self.margin

        max_amplification = self.max_amplification

        max_depth = self.max_depth

        method = self.method

        notes = self.notes



        semisimple = self.semisimple

        tolerance = self.tolerance

        zero_multiplicity = self.zero_multiplicity


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "converges": converges,
            "dense": dense,
            "equilibrium_residual": equilibrium_residual,
            "kernel_bound_ratio": kernel_bound_ratio,
            "kernel_residual": kernel_residual,
            "left_residual": left_residual,
            "margin": margin,
            "max_amplification": max_amplification,
            "max_depth": max_depth,
            "method": method,
            "notes": notes,
            "semisimple": semisimple,
            "tolerance": tolerance,
            "zero_multiplicity": zero_multiplicity,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.affine_verification_out_dense_type_0 import AffineVerificationOutDenseType0 # noqa: PLC0415
        d = dict(src_dict)
        converges = d.pop("converges")

        def _parse_dense(data: object) -> AffineVerificationOutDenseType0 | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dense_type_0 = AffineVerificationOutDenseType0.from_dict(data)



                return dense_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AffineVerificationOutDenseType0 | None, data)

        dense = _parse_dense(d.pop("dense"))


        equilibrium_residual = d.pop("equilibrium_residual")

        kernel_bound_ratio = d.pop("kernel_bound_ratio")

        kernel_residual = d.pop("kernel_residual")

        left_residual = d.pop("left_residual")

        margin = d.pop("margin")

        max_amplification = d.pop("max_amplification")

        max_depth = d.pop("max_depth")

        method = d.pop("method")

        notes = cast(list[str], d.pop("notes"))


        semisimple = d.pop("semisimple")

        tolerance = d.pop("tolerance")

        zero_multiplicity = d.pop("zero_multiplicity")

        affine_verification_out = cls(
            converges=converges,
            dense=dense,
            equilibrium_residual=equilibrium_residual,
            kernel_bound_ratio=kernel_bound_ratio,
            kernel_residual=kernel_residual,
            left_residual=left_residual,
            margin=margin,
            max_amplification=max_amplification,
            max_depth=max_depth,
            method=method,
            notes=notes,
            semisimple=semisimple,
            tolerance=tolerance,
            zero_multiplicity=zero_multiplicity,
        )

        return affine_verification_out

