"""``POST /v1/repair``: remove forbidden edges from a gain (Section III.B; docs/theory.md §5)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field, model_validator

from ..examples import first_example
from .common import (
    AgentsInput,
    BlockSizes,
    DesignVerificationOut,
    EdgePairOut,
    EdgeRef,
    EncodingField,
    GraphOut,
    Matrix,
    MatrixOut,
    OutputField,
    RequestModel,
    ResponseModel,
    SolverStatsOut,
    TolField,
    Vector,
    VectorOut,
)
from .topology import CertificateName

__all__ = ["RepairRequest", "RepairResponse"]


class RepairRequest(RequestModel):
    """A gain, the eigenstructure it assigned, and the edges that must disappear."""

    model_config = ConfigDict(json_schema_extra={"examples": [first_example("/v1/repair")]})

    agents: AgentsInput | None = Field(
        None, description="The agents the gain was designed for (not with `design_id`)."
    )
    gain: Matrix | None = Field(None, description="The gain F to repair (m×n).")
    eigenvalues: Vector | None = Field(None, description="The eigenvalues the gain assigned.")
    eigenvectors: Matrix | None = Field(
        None, description="The eigenvectors the gain assigned (columns)."
    )
    design_id: str | None = Field(
        None,
        description="Instead of agents, gain, eigenvalues and eigenvectors: the id of a kept "
        "design (an answer kept with `?keep=true`, or a succeeded job's id) whose gain is "
        "repaired (its request is made again, docs/jobs.md).",
        pattern="^[0-9a-f]{32}$",
    )
    block_sizes: BlockSizes | None = Field(
        None, description="Jordan block sizes of the assigned structure (default all 1)."
    )
    formation: Vector | None = Field(
        None,
        description="Formation f for the Problem 1 check; default the eigenvector of the "
        "eigenvalue 0.",
    )
    forbidden: list[EdgeRef] = Field(
        min_length=1,
        description="Edges source → target that must disappear: F[target, source] becomes 0.",
    )
    method: Literal["pseudoinverse", "convex"] = Field(
        "pseudoinverse",
        description="`pseudoinverse`: the paper's least-squares repair (may fail; reported). "
        "`convex`: a certified repair by convex optimisation (docs/theory.md §5).",
    )
    certificate: CertificateName = Field(
        "auto",
        description="method convex: the stability certificate (as in /v1/topology/design; "
        "sparse_gershgorin needs a nominal design with a root).",
    )
    alpha: float = Field(0.5, gt=0, le=1e6, description="method convex: decay rate to certify.")
    hops: int = Field(
        1,
        ge=0,
        le=20,
        description="method convex, sparse_gershgorin: the rows that change are those losing "
        "an edge and their neighbourhood of this many hops.",
    )
    time_limit: float | None = Field(
        None,
        gt=0,
        le=3600,
        description="method convex: seconds for the solve (at most the server's "
        "FORMATION_CONVEX_TIME_LIMIT, its default).",
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"

    @model_validator(mode="after")
    def _gain_or_design(self) -> Any:
        given = [k for k in _GAIN_FIELDS if getattr(self, k) is not None]
        if self.design_id is not None and given:
            raise ValueError(f"design_id gives the gain: leave out {', '.join(given)}.")
        missing = [k for k in _GAIN_FIELDS if getattr(self, k) is None]
        if self.design_id is None and missing:
            raise ValueError(
                f"give {', '.join(missing)} (the gain and what it assigned), or design_id."
            )
        return self


#: what design_id stands for in a repair request
_GAIN_FIELDS = ("agents", "gain", "eigenvalues", "eigenvectors")


class RepairResponse(ResponseModel):
    """The repaired gain and whether Problem 1 still holds."""

    method: str = Field(description="The repair method used.")
    gain: MatrixOut = Field(description="The repaired gain F̂; forbidden entries are exact zeros.")
    original_gain: MatrixOut = Field(description="The gain before repair.")
    closed_loop: MatrixOut = Field(description="A + B F̂.")
    eigenvalues: VectorOut = Field(description="Eigenvalues of the repaired closed loop.")
    eigenvectors: MatrixOut | None = Field(
        description="Eigenvectors of the repaired closed loop (columns), when computed."
    )
    graph: GraphOut = Field(description="Communication graph of the repaired closed loop.")
    verification: DesignVerificationOut = Field(
        description="Problem 1 re-checked on the repaired closed loop (converges may be false)."
    )
    change: float = Field(description="‖F̂ − F‖_F.")
    forbidden: list[EdgePairOut] = Field(description="The forbidden edges, as applied.")
    certificate: dict[str, Any] | None = Field(
        description="Convex repair: the stability certificate (arrays in the wire format)."
    )
    solver: SolverStatsOut | None = Field(description="Convex repair: the solver's report.")
