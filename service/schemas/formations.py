"""``/v1/formations``: Problems 1–3 (scalable, rigid, circular), and the design answer."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field

from designer.closed_forms import TOPOLOGIES

from ..examples import first_example
from .common import (
    AgentsInput,
    BlockSizes,
    DesignVerificationOut,
    EncodingField,
    GraphOut,
    IntList,
    Matrix,
    MatrixOut,
    OutputField,
    RenderField,
    RequestModel,
    ResponseModel,
    RigidSimulateField,
    SimulateField,
    SvgOut,
    TolField,
    TrajectoryOut,
    Vector,
    VectorOut,
    agents_schema,
)
from .teams import AnyAgents

__all__ = ["FormationRequest", "RigidRequest", "CircularRequest", "DesignResponse"]

#: designer.formation's topologies (the closed-form registry, then custom)
Topology: Any = Literal.__getitem__(TOPOLOGIES)


class FormationRequest(RequestModel):
    """Problem 1: drive the agents to c·f for any initial state (Proposition 1)."""

    model_config = ConfigDict(json_schema_extra={"examples": [first_example("/v1/formations")]})

    agents: AnyAgents = Field(
        description="The agents' dynamics: {kind: diagonal, a, b}, {kind: matrix, A, B}, or "
        "{kind: team, models, count | kinds} for agents with their own dynamics (docs/teams.md: "
        "star, line, tree, custom; followers use only their parent's position).",
        json_schema_extra=agents_schema("diagonal", "matrix", "team"),
    )
    formation: Vector = Field(description="The formation f: one point of the plane per agent.")
    topology: Topology = Field(
        "star",
        description="star, cycle, line, tree: O(n) closed forms answered sparse "
        "(docs/theory.md §4); "
        "custom: the given eigenstructure, through exact assignment (O(n³)).",
    )
    eigenvalues: Vector | None = Field(
        None,
        description="star/tree: per agent (0 at the root) or for the n − 1 others; custom: one "
        "per eigenvector column. Default −margin.",
    )
    eigenvectors: Matrix | None = Field(
        None, description="custom only: n×n eigenvectors as columns, f the column of 0."
    )
    block_sizes: BlockSizes | None = Field(None, description="custom only: Jordan block sizes.")
    margin: float = Field(
        1.0, gt=0, le=1e6, description="Convergence rate of the structured designs."
    )
    parent: IntList | None = Field(
        None, description="tree only: parent[i] is the agent i listens to, −1 at the root."
    )
    root: int | None = Field(None, ge=0, description="star/line/tree: the root agent.")
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"
    simulate: SimulateField = None
    render: RenderField = None

    def closed_loop_size(self) -> int:
        """Agents of the closed loop this request designs (for the limits, before designing)."""
        return int(self.agents.n)


class RigidRequest(RequestModel):
    """Problem 2: a rigid formation of size d, free in translation and rotation."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/formations/rigid")]}
    )

    agents: AgentsInput = Field(description="The agents (B square and invertible).")
    formation: Vector = Field(description="The formation f (n ≥ 2, f₀ ≠ f₁).")
    size: float = Field(gt=0, le=1e6, description="The size d: leaders end at distance d|f₁ − f₀|.")
    eigenvalues: Vector | None = Field(
        None,
        description="The n − 2 followers' eigenvalues (or all n starting 0, 0). Default −1.",
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"
    simulate: RigidSimulateField = None
    render: RenderField = None

    def closed_loop_size(self) -> int:
        """Agents of the closed loop this request designs (for the limits, before designing)."""
        return int(self.agents.n)


class CircularRequest(RequestModel):
    """Problem 3: circle around a common centre at rate b, keeping the formation."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/formations/circular")]}
    )

    agents: AgentsInput = Field(description="The agents (B square and invertible).")
    formation: Vector = Field(
        description="The formation f (relative to the target when there is one)."
    )
    rate: float = Field(
        ge=-1e6, le=1e6, description="Angular rate b ≠ 0: counter-clockwise for b > 0."
    )
    target: bool = Field(
        False,
        description="Encircle a static target: it is appended as agent n (a = 0, b = 1, "
        "f = 0) and made the root; its position is the last entry of simulate.x0.",
    )
    eigenvalues: Vector | None = Field(
        None,
        description="The followers' eigenvalues, or all of them starting 0, j·rate. Default −1.",
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"
    simulate: SimulateField = None
    render: RenderField = None

    def closed_loop_size(self) -> int:
        """Agents of the closed loop this request designs (for the limits, before designing)."""
        return int(self.agents.n) + int(self.target)  # the target is an agent


class DesignResponse(ResponseModel):
    """A formation design: the gain, its closed loop, graph and verification."""

    problem: Literal["scalable", "rigid", "circular"] = Field(
        description="Problem 1, 2 or 3 of the paper."
    )
    topology: str = Field(description="star, cycle, line, tree, custom, hierarchical, …")
    gain: MatrixOut = Field(description="The gain F (m×n); sparse for structured designs.")
    closed_loop: MatrixOut = Field(description="M = A + B F, from the returned gain.")
    eigenvalues: VectorOut = Field(description="The closed loop's eigenvalues.")
    eigenvectors: MatrixOut | None = Field(
        description="V, when the design went through a dense eigenstructure."
    )
    block_sizes: list[int] = Field(description="Jordan block sizes matching the eigenvalues.")
    formation: VectorOut = Field(description="The formation f (with the target, if any).")
    graph: GraphOut = Field(description="Communication graph of the closed loop.")
    verification: DesignVerificationOut = Field(
        description="Convergence checked on the returned numbers."
    )
    structure: dict[str, Any] = Field(
        description="Closed-form data of structured designs (kind, parent, root, groups, …)."
    )
    extras: dict[str, Any] = Field(
        description="Problem-specific data: rigid size, leaders, leader distance; circular "
        "rate, target index; convex solver reports."
    )
    trajectory: TrajectoryOut | None = Field(
        None, description="The simulated trajectory, when `simulate` was given."
    )
    svg: SvgOut | None = Field(None, description="Pictures, when `render` was `svg`.")
