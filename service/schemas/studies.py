"""``POST /v1/studies/link-failures``: what failed links do to a design (docs/jobs.md)."""

from __future__ import annotations

from typing import Any

from pydantic import ConfigDict, Field, model_validator

from ..examples import first_example
from .common import RequestModel, ResponseModel
from .simulate import DesignIdField, one_design

__all__ = ["link_failure_model", "LinkFailureResponse", "FailureCase"]


def link_failure_model(design_ref: type[RequestModel]) -> type[RequestModel]:
    """The request model, with the design given as for ``/v1/simulate`` (``design_ref``)."""

    class LinkFailureRequest(RequestModel):
        """A Problem 1 design (the request that makes it) and which failure sets to study."""

        model_config = ConfigDict(
            extra="forbid",
            strict=True,
            arbitrary_types_allowed=True,
            json_schema_extra={"examples": [first_example("/v1/studies/link-failures")]},
        )

        design: design_ref | None = Field(  # type: ignore[valid-type]
            None,
            description="The request that makes the design (a Problem 1 design: "
            "/v1/formations, /v1/hierarchical, /v1/assign of a formation, …), or give "
            "`design_id`.",
        )
        design_id: DesignIdField = None
        k: int = Field(1, ge=1, le=3, description="Largest number of links failing together.")
        sample: int | None = Field(
            None,
            ge=1,
            description="Study this many random failure sets (uniform over all sets of up to k "
            "links) instead of every one; needed above FORMATION_MAX_STUDY_SETS.",
        )
        seed: int = Field(0, ge=0, description="Seed of the sample.")
        worst: int = Field(10, ge=0, le=100, description="How many worst cases to list.")

        @model_validator(mode="after")
        def _one_design(self) -> Any:
            one_design(self)
            return self

    return LinkFailureRequest


class FailureCase(ResponseModel):
    """One failure set and what it does."""

    index: int = Field(description="Position of the set in the study.")
    links: list[list[int]] = Field(description="The failed links as [source, target] pairs.")
    status: str = Field(
        description="converges, to_origin (no zero eigenvalue: every agent goes to 0), "
        "zero_not_simple (the limit depends on x(0)) or not_stable."
    )
    distance: float | None = Field(
        description="Converging sets: the new limit's distance from f (sine of the angle "
        "between the new right null vector and f; 0 keeps the shape)."
    )
    margin: float | None = Field(description="−max Re λ over the other eigenvalues.")
    residual: float | None = Field(description="‖M′r‖ / (‖M‖_F ‖r‖) of the new null vector.")


class LinkFailureResponse(ResponseModel):
    """Summary statistics and the worst cases of a link-failure study."""

    agents: int = Field(description="Number of agents.")
    links: int = Field(description="Links of the design (each can fail).")
    sets: int = Field(description="Failure sets studied.")
    total_sets: int = Field(description="Failure sets of up to k links there are.")
    sampled: bool = Field(description="Whether the sets are a random sample.")
    nominal: dict[str, Any] = Field(
        description="The design without failures (status, distance, margin, residual)."
    )
    summary: dict[str, Any] = Field(
        description="counts per status, converging_fraction, distance (max, median, mean) and "
        "margin (min, median) over the converging sets, and the same by set size (by_size)."
    )
    worst: list[FailureCase] = Field(
        description="The worst sets: not converging first, then farthest, then slowest."
    )
    notes: list[str] = Field(description="What the reader should know.")
