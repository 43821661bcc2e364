"""``POST /v1/hierarchical``: hierarchical synthesis (Section V, with Erratum 1 fixed)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field, model_validator

from designer.hierarchical import LEADER_TOPOLOGIES, LOCAL_TOPOLOGIES

from ..examples import first_example
from .common import (
    EncodingField,
    Groups,
    OutputField,
    RenderField,
    RequestModel,
    SimulateField,
    TolField,
    Vector,
    agents_schema,
)
from .teams import ScalarOrTeamAgents

__all__ = ["HierarchicalRequest"]

#: designer.hierarchical's named topologies (custom eigenstructures are library-only callables)
LocalTopology: Any = Literal.__getitem__(tuple(t for t in LOCAL_TOPOLOGIES if t != "custom"))
LeaderTopology: Any = Literal.__getitem__(tuple(t for t in LEADER_TOPOLOGIES if t != "custom"))


class HierarchicalRequest(RequestModel):
    """Groups with leaders: each group converges to its local shape, leaders to theirs."""

    model_config = ConfigDict(json_schema_extra={"examples": [first_example("/v1/hierarchical")]})

    agents: ScalarOrTeamAgents = Field(
        description="Decoupled agents {kind: diagonal, a, b} (every b nonzero), or the team form "
        "{kind: team, models, count | kinds} (docs/teams.md): one tree of trees, local and "
        "leaders 'star' or 'line'.",
        json_schema_extra=agents_schema("diagonal", "team"),
    )
    formation: Vector = Field(description="The formation f; nonzero on every leader.")
    groups: Groups | None = Field(
        None,
        description="The partition into groups (0-based); each group's first member is its "
        "leader. Default: about √n balanced consecutive groups.",
    )
    group_size: int | None = Field(
        None, ge=1, description="Instead of groups: consecutive groups of at most this size."
    )
    local: LocalTopology = Field(
        "star", description="Each group's topology, rooted at its leader."
    )
    leaders: LeaderTopology = Field(
        "star", description="The leader level's topology (designed for zero drift, Erratum 1)."
    )
    margin: float = Field(1.0, gt=0, le=1e6, description="Convergence rate of the leader level.")
    local_margin: float | None = Field(
        None, gt=0, le=1e6, description="Groups' rate; default twice margin."
    )
    tol: TolField = 1e-9
    encoding: EncodingField = "json"
    output: OutputField = "auto"
    simulate: SimulateField = None
    render: RenderField = None

    def closed_loop_size(self) -> int:
        """Agents of the closed loop this request designs (for the limits, before designing)."""
        return self.agents.n

    @model_validator(mode="after")
    def _groups_or_group_size(self) -> HierarchicalRequest:
        if self.groups is not None and self.group_size is not None:
            raise ValueError("give groups or group_size, not both.")
        return self
