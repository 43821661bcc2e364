"""The team form of the agents: named agent models with their own dynamics (docs/teams.md).

``agents: {"models": [...], "count": N}`` (every agent the one model) or
``{"models": [...], "kinds": [k₀, k₁, …]}`` (agent ``i`` is ``models[kᵢ]``), accepted by
``/v1/formations`` (Problem 1: star, line, tree, custom) and ``/v1/hierarchical``.
Each model is one of the designer's constructors (docs/theory.md §12).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import ConfigDict, Field, Tag, model_validator

from .common import (
    DiagonalAgents,
    IntList,
    Matrix,
    MatrixAgents,
    RequestModel,
    Vector,
    agents_discriminator,
    tag_required,
)

__all__ = [
    "TeamModel",
    "TeamAgents",
    "MODEL_FIELDS",
    "FirstOrderModel",
    "DoubleIntegratorModel",
    "IntegratorChainModel",
    "MatricesModel",
    "AnyAgents",
    "ScalarOrTeamAgents",
]

#: the fields each kind of model takes (besides ``kind`` and ``name``)
MODEL_FIELDS: dict[str, frozenset[str]] = {
    "first_order": frozenset({"a", "b"}),
    "double_integrator": frozenset({"damping", "gain"}),
    "integrator_chain": frozenset({"order", "damping"}),
    "matrices": frozenset({"A", "B", "C"}),
}

_NAME = Field(None, max_length=64, description="What the agent is (tables, errors).")
_DAMPING = Field(None, ge=0, le=1e6, description="Linear drag d ≥ 0.")


class FirstOrderModel(RequestModel):
    """The paper's agent ``ẋ = a x + b u`` (position x)."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [{"kind": "first_order", "a": 1.6, "b": 0.2}]}
    )

    kind: Literal["first_order"] = Field(description="Always `first_order`.")
    name: str | None = _NAME
    a: float | None = Field(None, description="The drift a (default 0).")
    b: float | None = Field(None, description="The input gain b ≠ 0 (default 1).")


class DoubleIntegratorModel(RequestModel):
    """Position and velocity: ``ṗ = v``, ``v̇ = −damping·v + gain·u``."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [{"kind": "double_integrator", "damping": 0.2}]}
    )

    kind: Literal["double_integrator"] = Field(description="Always `double_integrator`.")
    name: str | None = _NAME
    damping: float | None = _DAMPING
    gain: float | None = Field(None, description="The input gain (1/mass, default 1).")


class IntegratorChainModel(RequestModel):
    """``order`` integrators in series, the last damped (position: the first state)."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [{"kind": "integrator_chain", "order": 3, "damping": 0.3}]}
    )

    kind: Literal["integrator_chain"] = Field(description="Always `integrator_chain`.")
    name: str | None = _NAME
    order: int = Field(ge=1, le=8, description="The number of integrators.")
    damping: float | None = _DAMPING


class MatricesModel(RequestModel):
    """Any agent ``ẋ = A x + B u`` with position ``y = C x``."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {"kind": "matrices", "A": [[0, 1], [0, -0.2]], "B": [[0], [1]], "C": [1, 0]}
            ]
        }
    )

    kind: Literal["matrices"] = Field(description="Always `matrices`.")
    name: str | None = _NAME
    A: Matrix = Field(description="The state matrix (n×n).")
    B: Matrix = Field(description="The input matrix (n×m).")
    C: Vector = Field(description="The position row (n).")


#: one agent model, told apart by its ``kind`` (docs/theory.md §12)
TeamModel = Annotated[
    FirstOrderModel | DoubleIntegratorModel | IntegratorChainModel | MatricesModel,
    Field(discriminator="kind"),
]


def _team_schema(schema: dict[str, object]) -> None:
    tag_required("kind")(schema)
    schema["examples"] = [
        {"kind": "team", "models": [{"kind": "double_integrator", "damping": 0.2}], "count": 5}
    ]


class TeamAgents(RequestModel):
    """Agents with their own dynamics: distinct models, and which one each agent is."""

    model_config = ConfigDict(json_schema_extra=_team_schema)  # type: ignore[typeddict-item]

    kind: Literal["team"] = Field(
        "team", description="Always `team` (may be left out: {models, …} says it)."
    )
    models: list[TeamModel] = Field(
        min_length=1, max_length=256, description="The distinct agent models."
    )
    count: int | None = Field(
        None, ge=1, description="A homogeneous team: this many agents, all of models[0]."
    )
    kinds: IntList | None = Field(
        None, min_length=1, description="kinds[i]: the index in models of agent i's model."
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
        return self

    @property
    def n(self) -> int:
        """The number of agents."""
        return int(self.count) if self.count is not None else len(self.kinds or ())


#: the agents of /v1/formations: ``kind`` diagonal, matrix or team
AnyAgents = Annotated[
    Annotated[DiagonalAgents, Tag("diagonal")]
    | Annotated[MatrixAgents, Tag("matrix")]
    | Annotated[TeamAgents, Tag("team")],
    agents_discriminator("diagonal", "matrix", "team"),
]
#: the agents of /v1/hierarchical: ``kind`` diagonal or team
ScalarOrTeamAgents = Annotated[
    Annotated[DiagonalAgents, Tag("diagonal")] | Annotated[TeamAgents, Tag("team")],
    agents_discriminator("diagonal", "team"),
]
