"""``POST /v1/simulate``: simulate a design given by the request that makes it.

Which endpoints a simulation can replay is a column of the endpoint table
(:mod:`service.endpoints`), so the request models are made from it by
:func:`simulate_models` rather than listing the paths here again.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, model_validator

from ..examples import first_example
from .common import (
    EncodingField,
    RenderField,
    RequestModel,
    ResponseModel,
    SimulateOptions,
    SvgOut,
    TrajectoryOut,
)

__all__ = ["simulate_models", "SimulateResponse", "DesignIdField", "one_design"]

#: ``design_id``: a kept answer's id (``?keep=true``, or a succeeded job), instead of the
#: request that makes the design (service.designs)
DesignIdField = Annotated[
    str | None,
    Field(
        description="Id of a kept design (an answer kept with `?keep=true`, or a succeeded "
        "job's id) instead of `design`: its request is made again (docs/jobs.md).",
        pattern="^[0-9a-f]{32}$",
    ),
]


def one_design(request: Any) -> None:
    """Exactly one of ``design`` and ``design_id``."""
    if (request.design is None) == (request.design_id is None):
        raise ValueError(
            "give the design either as design (the request that makes it) or "
            "as design_id (a kept design's id), not both or neither."
        )


def simulate_models(
    replayable: tuple[str, ...],
) -> tuple[type[RequestModel], type[SimulateOptions]]:
    """``(DesignRequestRef, SimulateRequest)`` for the design endpoints in ``replayable``."""
    endpoint_path: Any = Literal.__getitem__(replayable)

    class DesignRequestRef(RequestModel):
        """A design request, as it would be posted to its endpoint."""

        model_config = ConfigDict(
            json_schema_extra={"examples": [first_example("/v1/simulate").get("design", {})]}
        )

        endpoint: endpoint_path = Field(description="The design endpoint the body is for.")
        body: dict[str, Any] = Field(
            description="Its request body (validated by that endpoint's schema; its own "
            "simulate and render are ignored)."
        )

    class SimulateRequest(SimulateOptions):
        """A design (given by the request that makes it), an initial state and a time grid.

        Simulation uses what the designer knows about the design — its
        eigenstructure or closed form — so the design is recomputed from its
        request rather than taken as a bare gain (a design is cheap next to a
        trustworthy trajectory of a non-normal closed loop).
        """

        model_config = ConfigDict(
            extra="forbid",
            arbitrary_types_allowed=True,
            json_schema_extra={"examples": [first_example("/v1/simulate")]},
        )

        design: DesignRequestRef | None = Field(
            None, description="The request that makes the design (or give `design_id`)."
        )
        design_id: DesignIdField = None
        encoding: EncodingField = "json"
        render: RenderField = None

        @model_validator(mode="after")
        def _one_design(self) -> Any:
            one_design(self)
            return self

    return DesignRequestRef, SimulateRequest


class SimulateResponse(ResponseModel):
    """The trajectory (and, with render, its picture)."""

    trajectory: TrajectoryOut = Field(description="The simulated trajectory.")
    svg: SvgOut | None = Field(None, description="Pictures, when `render` was `svg`.")
