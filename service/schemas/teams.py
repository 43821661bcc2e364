"""The team form of the agents: named agent models with their own dynamics (docs/teams.md).

``agents: {"models": [...], "count": N}`` (every agent the one model) or
``{"models": [...], "kinds": [k₀, k₁, …]}`` (agent ``i`` is ``models[kᵢ]``), accepted by
``/v1/formations`` (Problem 1: star, line, tree, custom) and ``/v1/hierarchical``.
Each model is one of the designer's constructors (docs/theory.md §12).
"""

from __future__ import annotations

from typing import Literal

from pydantic import ConfigDict, Field, model_validator

from .common import IntList, Matrix, RequestModel, Vector

__all__ = ["TeamModel", "TeamAgents", "MODEL_FIELDS"]

#: the fields each kind of model takes (besides ``kind`` and ``name``)
MODEL_FIELDS: dict[str, frozenset[str]] = {
    "first_order": frozenset({"a", "b"}),
    "double_integrator": frozenset({"damping", "gain"}),
    "integrator_chain": frozenset({"order", "damping"}),
    "matrices": frozenset({"A", "B", "C"}),
}


class TeamModel(RequestModel):
    """One agent model: ``ẋ = A x + B u``, position ``y = C x``."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [{"kind": "double_integrator", "damping": 0.2}]}
    )

    kind: Literal["first_order", "double_integrator", "integrator_chain", "matrices"] = Field(
        description="first_order: the paper's ẋ = a x + b u; double_integrator: ṗ = v, "
        "v̇ = −damping·v + gain·u; integrator_chain: `order` integrators in series, the last "
        "damped; matrices: any (A, B, C)."
    )
    name: str | None = Field(None, max_length=64, description="What the agent is (tables, errors).")
    a: float | None = Field(None, description="first_order: the drift a.")
    b: float | None = Field(None, description="first_order: the input gain b ≠ 0.")
    damping: float | None = Field(None, ge=0, le=1e6, description="Linear drag d ≥ 0.")
    gain: float | None = Field(None, description="double_integrator: the input gain (1/mass).")
    order: int | None = Field(None, ge=1, le=8, description="integrator_chain: the order.")
    A: Matrix | None = Field(None, description="matrices: the state matrix (n×n).")
    B: Matrix | None = Field(None, description="matrices: the input matrix (n×m).")
    C: Vector | None = Field(None, description="matrices: the position row (n).")

    @model_validator(mode="after")
    def _fields_of_kind(self) -> TeamModel:
        given = {k for k in ("a", "b", "damping", "gain", "order", "A", "B", "C")
                 if getattr(self, k) is not None}  # fmt: skip
        extra = given - MODEL_FIELDS[self.kind]
        if extra:
            raise ValueError(
                f"a {self.kind} model takes {sorted(MODEL_FIELDS[self.kind])}, not {sorted(extra)}."
            )
        if self.kind == "integrator_chain" and self.order is None:
            raise ValueError("an integrator_chain model needs its order.")
        if self.kind == "matrices" and len(given) != 3:
            raise ValueError("a matrices model needs A, B and C.")
        return self


class TeamAgents(RequestModel):
    """Agents with their own dynamics: distinct models, and which one each agent is."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [{"models": [{"kind": "double_integrator", "damping": 0.2}], "count": 5}]
        }
    )

    models: list[TeamModel] = Field(
        min_length=1, max_length=256, description="The distinct agent models."
    )
    count: int | None = Field(
        None, ge=1, description="A homogeneous team: this many agents, all of models[0]."
    )
    kinds: IntList | None = Field(
        None, description="kinds[i]: the index in models of agent i's model."
    )

    @model_validator(mode="after")
    def _count_or_kinds(self) -> TeamAgents:
        if (self.count is None) == (self.kinds is None):
            raise ValueError("give count (one model for every agent) or kinds, not both.")
        if self.count is not None and len(self.models) != 1:
            raise ValueError("count makes a homogeneous team: give exactly one model, or kinds.")
        if self.kinds is not None:
            bad = [i for i, k in enumerate(self.kinds) if not 0 <= k < len(self.models)]
            if bad:
                raise ValueError(
                    f"kinds of agent(s) {bad[:20]} are not indices of models "
                    f"(0..{len(self.models) - 1})."
                )
            if not self.kinds:
                raise ValueError("kinds must name at least one agent.")
        return self

    @property
    def n(self) -> int:
        """The number of agents."""
        return int(self.count) if self.count is not None else len(self.kinds or ())
