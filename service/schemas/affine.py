"""``POST /v1/formations/affine``: formations in 2-D and 3-D (docs/theory.md §13)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, PlainValidator, RootModel, ValidationInfo

from .. import wire
from ..examples import first_example
from .common import (
    DiagonalAgents,
    EdgeRef,
    EncodingField,
    IntList,
    IntLists,
    MatrixOut,
    OutputField,
    RealMatrixInput,
    RealVector,
    RealVectorOut,
    RequestModel,
    ResponseModel,
    TolField,
)
from .forms import discriminated

__all__ = ["AffineRequest", "AffineResponse", "AffinePose", "AffineSimulate"]


class RealDenseOut(BaseModel):
    """A real matrix as an object: ``format: dense`` and its rows ``re``."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["dense"] = Field(description="Always `dense`.")
    re: list[list[float]] = Field(description="The rows.")


class RealBinaryOut(BaseModel):
    """A real array in binary form, tagged ``format: binary`` (float64; see BinaryArray)."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["binary"] = Field(description="Always `binary`.")
    dtype: Literal["float64"] = Field(description="Element type: float64 (8 bytes).")
    shape: list[int] = Field(description="Array shape.")
    base64: str = Field(description="The raw little-endian bytes in C order, base64-encoded.")


# The answers' real matrices are objects tagged by ``format`` (as the complex ones are):
# a union of a plain nested list and an object is what client generators misread
# (typescript-fetch turned every plain answer into an empty binary object).
_REAL_TAGS = discriminated("format", {"dense": "RealDenseOut", "binary": "RealBinaryOut"})


class RealMatrixOut(
    RootModel[Annotated[RealDenseOut | RealBinaryOut, Field(discriminator="format")]]
):
    """A real matrix: ``{format: dense, re: rows}`` or ``{format: binary}`` (float64)."""

    model_config = ConfigDict(json_schema_extra=_REAL_TAGS)


class RealStackDenseOut(BaseModel):
    """Real matrices one after another: ``format: dense`` and ``re[k]``, the k-th matrix."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["dense"] = Field(description="Always `dense`.")
    re: list[list[list[float]]] = Field(description="re[k][i]: row i of matrix k.")


class RealStackOut(
    RootModel[Annotated[RealStackDenseOut | RealBinaryOut, Field(discriminator="format")]]
):
    """Real matrices one after another (a 3-D array), dense or binary (float64)."""

    model_config = ConfigDict(
        json_schema_extra=discriminated(
            "format", {"dense": "RealStackDenseOut", "binary": "RealBinaryOut"}
        )
    )


def _real_matrix(value: Any, info: ValidationInfo) -> np.ndarray:
    return wire.decode_real(value, info.field_name or "matrix", ndim=2)


#: a real 2-D array (rows of numbers, or float64 binary)
RealMatrix = Annotated[
    np.ndarray, PlainValidator(_real_matrix, json_schema_input_type=RealMatrixInput)
]


class AffinePose(RequestModel):
    """Pin the leaders at a similar copy of their points: ``s · P Rᵀ + τ`` for everyone."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "scale": 2.0,
                    "rotation": [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
                    "translation": [0.0, 0.0, 20.0],
                }
            ]
        }
    )

    scale: float = Field(1.0, gt=0, le=1e12, description="s > 0.")
    rotation: RealMatrix | None = Field(
        None, description="R (d × d, orthogonal: R Rᵀ = I); default the identity."
    )
    translation: list[float] | None = Field(None, description="τ (d numbers); default 0.")


class AffineSimulate(RequestModel):
    """Exact trajectories from ``initial_positions`` on ``linspace(0, t_final, samples)``."""

    model_config = ConfigDict(json_schema_extra={"examples": [{"t_final": 30.0, "samples": 31}]})

    t_final: float = Field(gt=0, le=1e6, description="Final time (the grid starts at 0).")
    samples: int = Field(
        51,
        ge=2,
        description="Sample times, end points included (samples × agents × d at most the "
        "server's FORMATION_MAX_TRAJECTORY_VALUES).",
    )


class AffineRequest(RequestModel):
    """A formation of real points in 2-D or 3-D: d + 1 leaders, barycentric anchors."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/formations/affine")]}
    )

    positions: RealMatrix = Field(
        description="The formation P: one row (x, y) or (x, y, z) per agent (N × 2 or N × 3)."
    )
    agents: DiagonalAgents | None = Field(
        None,
        description="First-order agents per axis ẋᵢ = aᵢ xᵢ + bᵢ uᵢ (real); default a = 0, b = 1.",
    )
    leaders: IntList | None = Field(
        None, description="d + 1 affinely independent leaders (0-based); default chosen."
    )
    anchors: IntLists | None = Field(
        None,
        description="Given anchors: N rows of d + 1 agents, rows of −1 for the d + 1 leaders.",
    )
    allowed_links: list[EdgeRef] | None = Field(
        None, description="Anchors only among these links (target may listen to source)."
    )
    eigenvalues: RealVector | None = Field(
        None, description="One real eigenvalue per agent (negative at followers; leaders' ignored)."
    )
    margin: float = Field(1.0, gt=0, le=1e6, description="Default follower eigenvalue −margin.")
    targets: RealMatrix | None = Field(
        None,
        description="Pin the leaders: (d + 1) × d targets, in the order of `leaders` (or of the "
        "chosen leaders in the answer). Omitted with `pose`: free leaders.",
    )
    pose: AffinePose | None = Field(
        None, description="Pin the leaders at a similar copy of their points (instead of targets)."
    )
    leader_gain: float = Field(
        1.0, gt=0, le=1e6, description="kₗ of the pinned leaders' ẋₗ = −kₗ (xₗ − Tₗ)."
    )
    initial_positions: RealMatrix | None = Field(
        None, description="X(0) (N × d): predict the limit, and simulate with `simulate`."
    )
    simulate: AffineSimulate | None = Field(
        None, description="Also return exact trajectories from `initial_positions`."
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"


class AffineMapOut(ResponseModel):
    """``X = P G + 1 tᵀ``: an affine image of the formation."""

    linear: RealMatrixOut = Field(description="G (d × d).")
    translation: RealVectorOut = Field(description="t (d).")
    singular_values: RealVectorOut = Field(description="Of G; all equal iff a similar copy.")
    is_similarity: bool = Field(description="A rotated (or reflected), scaled, translated copy.")
    scale: float = Field(description="Mean singular value of G (s for a similarity).")
    reflection: bool = Field(description="det G < 0.")
    description: str = Field(description="What the image is, in words.")


class AffineVerificationOut(ResponseModel):
    """What was checked on the returned closed loop (docs/affine.md)."""

    converges: bool = Field(description="Every check below holds.")
    kernel_residual: float = Field(description="‖M [P 1]‖_F / (‖M‖_F ‖[P 1]‖_F), followers' rows.")
    kernel_bound_ratio: float = Field(description="Largest row residual over its rounding bound.")
    zero_multiplicity: int = Field(
        description="Zero eigenvalues by structure (d + 1 free, 0 pinned)."
    )
    semisimple: bool = Field(description="The zero eigenvalue has d + 1 eigenvectors.")
    margin: float = Field(description="−max Re of the other eigenvalues (by structure).")
    left_residual: float = Field(description="‖W [P 1] − I‖ (free leaders).")
    equilibrium_residual: float = Field(description="At the predicted limit (pinned leaders).")
    dense: dict[str, float] | None = Field(description="Dense eigvals/rank check (small N).")
    method: str = Field(description="structure or structure+dense.")
    tolerance: float = Field(description="Relative tolerance used.")
    max_amplification: float = Field(
        description="Largest gᵢ = Σ|αᵢₖ| g(anchor): a leader displacement δ moves agent i by ≤ gᵢδ."
    )
    max_depth: int = Field(description="Longest anchor chain from a leader.")
    notes: list[str] = Field(description="Anything worth knowing.")


class AffineTrajectoryOut(ResponseModel):
    """Exact positions over time (``X* + e^{Mt}(X(0) − X*)``)."""

    times: RealVectorOut = Field(description="Sample times.")
    positions: RealStackOut = Field(
        description="positions[k][i] = agent i at times[k] (T × N × d)."
    )
    final_distance: float = Field(description="max_i ‖Xᵢ(T) − X*ᵢ‖ (absolute).")
    target_distance: float = Field(
        description="final_distance / max(1, max_i ‖X*ᵢ‖): relative to the formation's size."
    )
    method: str = Field(description="expm_multiply.")


class AffineResponse(ResponseModel):
    """An affine formation design: anchors, closed loop, affine control, verification."""

    dimension: int = Field(description="d (2 or 3).")
    leaders: list[int] = Field(description="The d + 1 leaders (sorted).")
    order: list[int] = Field(description="Leaders first; every follower after its anchors.")
    anchors: list[list[int]] = Field(
        description="N × (d + 1) anchors, −1 rows for leaders (rows of integers, always)."
    )
    weights: RealMatrixOut = Field(description="Barycentric weights αᵢ (rows sum to 1).")
    eigenvalues: RealVectorOut = Field(description="The diagonal of M (its spectrum).")
    closed_loop: MatrixOut = Field(description="M (the same on every axis): Ẋ = M X + C.")
    gain: MatrixOut = Field(description="F = B⁻¹ (M − A): u = F x + g on every axis.")
    offset: RealMatrixOut = Field(description="g (N × d), nonzero on pinned leaders only.")
    targets: RealMatrixOut | None = Field(description="Pinned leaders' targets, leaders' order.")
    target_map: AffineMapOut | None = Field(description="Pinned: the limit's map from P.")
    predicted_map: AffineMapOut | None = Field(
        description="The limit's map from P for `initial_positions` (pinned: target_map)."
    )
    limit: RealMatrixOut | None = Field(description="X(∞) (N × d), when it can be predicted.")
    verification: AffineVerificationOut = Field(description="Checks on the returned numbers.")
    trajectory: AffineTrajectoryOut | None = Field(description="With `simulate`.")
