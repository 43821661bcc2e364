"""``POST /v1/simulate``: simulate a design given by the request that makes it."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import ConfigDict, Field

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

__all__ = ["DesignRequestRef", "SimulateRequest", "SimulateResponse", "DESIGN_ENDPOINTS"]

DESIGN_ENDPOINTS = (
    "/v1/assign",
    "/v1/formations",
    "/v1/formations/rigid",
    "/v1/formations/circular",
    "/v1/hierarchical",
    "/v1/topology/design",
)


class DesignRequestRef(RequestModel):
    """A design request, as it would be posted to its endpoint."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/simulate").get("design", {})]}
    )

    endpoint: Literal[
        "/v1/assign",
        "/v1/formations",
        "/v1/formations/rigid",
        "/v1/formations/circular",
        "/v1/hierarchical",
        "/v1/topology/design",
    ] = Field(description="The design endpoint the body is for.")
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

    design: DesignRequestRef = Field(description="The request that makes the design.")
    encoding: EncodingField = "json"
    render: RenderField = None


class SimulateResponse(ResponseModel):
    """The trajectory (and, with render, its picture)."""

    trajectory: TrajectoryOut = Field(description="The simulated trajectory.")
    svg: SvgOut | None = Field(None, description="Pictures, when `render` was `svg`.")
