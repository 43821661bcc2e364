"""``/v1/topology/*``: graphs from eigenstructures (Theorem 2) and convex topology design."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field

from designer.optimize.certificates import CERTIFICATE_NAMES, DESIGN_CERTIFICATE_NAMES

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
    RenderField,
    RequestModel,
    ResponseModel,
    Scalar,
    SimulateField,
    SolverStatsOut,
    TolField,
    Vector,
    VectorOut,
)

#: the certificates a request may name, from the registry
#: (designer.optimize.certificates.CERTIFICATE_NAMES: a new certificate needs no edit here)
CertificateName: Any = Literal.__getitem__(CERTIFICATE_NAMES)
#: the certificates of a design (…DESIGN_CERTIFICATE_NAMES: the repair's and the design-only ones)
DesignCertificateName: Any = Literal.__getitem__(DESIGN_CERTIFICATE_NAMES)

__all__ = [
    "PredictRequest",
    "PredictResponse",
    "FixedEigenvalue",
    "EigenvaluesRequest",
    "EigenvaluesResponse",
    "TopologyDesignRequest",
]


class PredictRequest(RequestModel):
    """Predict the communication graph of M = V J V⁻¹ without computing a gain (Theorem 2)."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/topology/predict")]}
    )

    eigenvalues: Vector = Field(description="One eigenvalue per eigenvector column (n values).")
    eigenvectors: Matrix = Field(description="n×n matrix of eigenvectors as columns.")
    block_sizes: BlockSizes | None = Field(
        None, description="Jordan block sizes summing to n (default all 1)."
    )
    tol: TolField = 1e-9


class PredictResponse(ResponseModel):
    """The graph every gain assigning this eigenstructure has, whatever the agents."""

    graph: GraphOut = Field(description="The predicted communication graph.")


class FixedEigenvalue(RequestModel):
    """An eigenvalue kept as given by :func:`choose_eigenvalues`."""

    model_config = ConfigDict(json_schema_extra={"examples": [{"column": 2, "value": -2.0}]})

    column: int = Field(ge=0, description="0-based eigenvector column.")
    value: Scalar = Field(description="Its eigenvalue (a number or {re, im}).")


class EigenvaluesRequest(RequestModel):
    """Choose eigenvalues for fixed eigenvectors by convex optimisation (docs/theory.md §6)."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/topology/eigenvalues")]}
    )

    agents: AgentsInput = Field(description="The agents' dynamics.")
    eigenvectors: Matrix = Field(description="V (n×n); column formation_index is f.")
    zero_edges: list[EdgeRef] = Field(
        default_factory=list, description="Edges that must be absent: M[target, source] = 0."
    )
    objective: Literal["margin", "gain", "sparsity"] = Field(
        "margin",
        description="margin: fastest convergence with ‖F‖ ≤ max_gain; gain: smallest ‖F‖ "
        "with rate ≥ margin; sparsity: fewest edges (reweighted ℓ1).",
    )
    margin: float | None = Field(None, gt=0, le=1e6, description="Required convergence rate.")
    max_gain: float | None = Field(
        None, gt=0, le=1e12, description="Bound on ‖F‖ (required for objective margin)."
    )
    gain_norm: Literal["fro", "max"] = Field("fro", description="Norm of the gain bound.")
    real_gain: bool | None = Field(
        None, description="Ask for a real gain (default: whenever the data allow it)."
    )
    formation_index: int = Field(0, ge=0, description="Which column of V is f.")
    fixed: list[FixedEigenvalue] = Field(
        default_factory=list, description="Eigenvalues to keep as given."
    )
    separation: float | None = Field(
        None, gt=0, le=1e6, description="Force distinct eigenvalues this far apart (real parts)."
    )
    rounds: int = Field(3, ge=1, le=20, description="Reweighting rounds for sparsity.")
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"


class EigenvaluesResponse(ResponseModel):
    """The chosen eigenvalues, the gain they give, and the solver's report."""

    eigenvalues: VectorOut = Field(description="One eigenvalue per column of V (f's is 0).")
    gain: MatrixOut = Field(description="F, recomputed by exact assignment.")
    closed_loop: MatrixOut = Field(description="M = A + B F.")
    graph: GraphOut = Field(description="The closed loop's graph; requested zeros are absent.")
    verification: DesignVerificationOut = Field(description="Problem 1 checked on M.")
    objective: str = Field(description="The objective optimised.")
    objective_value: float | None = Field(
        description="Recomputed on the returned numbers: the margin, ‖F‖ or the edge count."
    )
    zero_edges: list[EdgePairOut] = Field(description="The requested zeros.")
    solver: SolverStatsOut = Field(description="The final solve's report.")


class TopologyDesignRequest(RequestModel):
    """Design a certified formation gain inside an allowed edge set (docs/theory.md §6)."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/topology/design")]}
    )

    agents: AgentsInput = Field(description="The agents (B square and invertible).")
    formation: Vector = Field(description="The formation f.")
    allowed_edges: list[EdgeRef] | None = Field(
        None, description="Edges the design may use (default: every pair)."
    )
    forbidden_edges: list[EdgeRef] | None = Field(
        None, description="Edges removed from the allowed set."
    )
    alpha: float = Field(0.5, gt=0, le=1e6, description="Decay rate to certify.")
    objective: Literal["gain", "margin", "links", "cost"] = Field(
        "gain",
        description="gain: smallest ‖F‖ at rate alpha; margin: fastest with max_gain; links: "
        "fewest links at rate alpha (reweighted ℓ1, sparse certificate); cost: cheapest links "
        "at rate alpha, min Σ link_cost·|F| (sparse certificate). docs/convex.md.",
    )
    certificate: DesignCertificateName = Field(
        "auto",
        description="auto: sparse_gershgorin for scalar agents above 30, else gershgorin; "
        "sparse_gershgorin: scaled discs, one cone per allowed edge (O(edges + n), large "
        "teams); gershgorin: discs in the nominal eigen-coordinates (dense, small n); "
        "lyapunov: an LMI (tighter, small n); lyapunov_diagonal: a diagonal Lyapunov P kept "
        "scaled diagonally dominant, one cone per allowed pair, alternated with P over the "
        "rounds (O(edges + n), scalar agents). docs/convex.md.",
    )
    max_gain: float | None = Field(
        None,
        gt=0,
        le=1e12,
        description="objective margin: bound on ‖F‖_F (default the start's); links, cost: "
        "an optional bound.",
    )
    root: int | None = Field(None, ge=0, description="Preferred root of the start tree.")
    rounds: int = Field(1, ge=1, le=10, description="Certificate re-centring rounds.")
    link_cost: list[float] | None = Field(
        None,
        description="objective cost: one nonnegative cost per allowed edge, in the order of "
        "allowed_edges (default: the distance between the two agents' formation points).",
    )
    time_limit: float | None = Field(
        None,
        gt=0,
        le=3600,
        description="Seconds for each solve (at most the server's FORMATION_CONVEX_TIME_LIMIT, "
        "its default). A solver stopped by it is reported (extras.improved false, the status "
        "in the notes), never passed off as optimised.",
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"
    simulate: SimulateField = None
    render: RenderField = None

    def closed_loop_size(self) -> int:
        """Agents of the closed loop this request designs (for the limits, before designing)."""
        return int(self.agents.n)
