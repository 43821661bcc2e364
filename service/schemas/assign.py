"""``POST /v1/assign``: exact eigenstructure assignment (docs/theory.md §2)."""

from __future__ import annotations

from pydantic import ConfigDict, Field

from ..examples import first_example
from .common import (
    BlockSizes,
    EncodingField,
    GraphOut,
    Matrix,
    MatrixOut,
    OutputField,
    RenderField,
    RequestModel,
    ResponseModel,
    SimulateField,
    SvgOut,
    TolField,
    TrajectoryOut,
    Vector,
    VectorOut,
    VerificationOut,
)

__all__ = ["AssignRequest", "AssignResponse", "ProjectedColumnOut"]


class AssignRequest(RequestModel):
    """Find F with (A + B F) V = V J for the given eigenvalues, eigenvectors and Jordan blocks."""

    model_config = ConfigDict(json_schema_extra={"examples": [first_example("/v1/assign")]})

    A: Matrix = Field(description="State matrix, n×n, real or complex.")
    B: Matrix = Field(description="Input matrix, n×m with m ≤ n and independent columns.")
    eigenvalues: Vector = Field(description="One eigenvalue per eigenvector column (n values).")
    eigenvectors: Matrix = Field(
        description="n×n matrix whose columns are the desired (generalized) eigenvectors."
    )
    block_sizes: BlockSizes | None = Field(
        None,
        description="Jordan block sizes summing to n (default all 1); inside a block the "
        "columns form a chain (M − λI) v_j = v_{j−1}.",
    )
    project: bool = Field(
        False,
        description="Replace non-achievable columns by the closest achievable vectors "
        "(Andry–Shapiro–Chung) instead of failing with not_achievable.",
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"
    simulate: SimulateField = None
    render: RenderField = None

    def closed_loop_size(self) -> int:
        """Agents of the closed loop this request designs (for the limits, before designing)."""
        return int(self.A.shape[0])


class ProjectedColumnOut(ResponseModel):
    """An eigenvector column replaced by its closest achievable vector."""

    column: int = Field(description="0-based column index.")
    distance: float = Field(description="Relative change ‖v̂ − v‖ / ‖v‖.")


class AssignResponse(ResponseModel):
    """The gain, its closed loop, graph and verification."""

    gain: MatrixOut = Field(description="The state-feedback gain F (m×n).")
    closed_loop: MatrixOut = Field(description="M = A + B F (n×n), from the returned gain.")
    eigenvalues: VectorOut = Field(description="The assigned eigenvalues (certified by residual).")
    eigenvectors: MatrixOut = Field(
        description="The assigned eigenvectors as columns (after projection, if asked)."
    )
    block_sizes: list[int] = Field(description="Jordan block sizes used.")
    graph: GraphOut = Field(description="Communication graph of the closed loop.")
    verification: VerificationOut = Field(description="Checks made on the returned numbers.")
    projected: list[ProjectedColumnOut] = Field(
        description="Columns replaced by projection (empty unless project was true)."
    )
    controllable: bool = Field(description="(A, B) passes the PBH controllability test.")
    trajectory: TrajectoryOut | None = Field(
        None, description="The simulated trajectory, when `simulate` was given."
    )
    svg: SvgOut | None = Field(None, description="Pictures, when `render` was `svg`.")
