"""``POST /v1/simulate``: simulate a design given by the request that makes it.

Which endpoints a simulation can replay is a column of the endpoint table
(:mod:`service.endpoints`), so the request models are made from it by
:func:`simulate_models` rather than listing the paths here again.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, create_model, model_validator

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
    replayable: dict[str, type[BaseModel]],
) -> tuple[Any, type[SimulateOptions]]:
    """``(DesignRequestRef, SimulateRequest)`` for the design endpoints ``{path: request model}``.

    ``design`` is one of ``{endpoint: <path>, body: <that endpoint's request>}``,
    told apart by ``endpoint``: the document states each body's schema, while
    the body is validated by its endpoint's model when the design is replayed
    (its errors located under ``body.design.body``).
    """
    members = []
    example = first_example("/v1/simulate").get("design", {})
    for path, request in replayable.items():

        def schema(
            out: dict[str, Any], *_: Any, ref: str = request.__name__, path: str = path
        ) -> None:
            # the body is validated by its endpoint's model on replay; the document names it
            out["properties"]["body"] = {
                "$ref": f"#/components/schemas/{ref}",
                "description": "Its request body (its own simulate and render are ignored).",
            }
            if example.get("endpoint") == path:
                out["examples"] = [example]
            elif body := first_example(path):
                plain = {k: v for k, v in body.items() if k not in ("simulate", "render")}
                out["examples"] = [{"endpoint": path, "body": plain}]

        members.append(
            create_model(
                request.__name__.removesuffix("Request") + "Replay",
                __base__=RequestModel,
                __doc__=f"A design made by ``POST {path}``, given by its request.",
                __config__=None,
                endpoint=(
                    Literal[path],  # type: ignore[valid-type]
                    Field(description="The design endpoint the body is for."),
                ),
                body=(dict[str, Any], Field(description="Its request body.")),
            )
        )
        members[-1].model_config["json_schema_extra"] = schema
    DesignRequestRef: Any = Annotated[
        Union[tuple(members)],  # noqa: UP007  (a union of made models)
        Field(discriminator="endpoint"),
    ]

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
        method: Literal["auto", "modal", "star", "cycle", "expm_multiply", "ode"] = Field(  # type: ignore[assignment]
            "auto",
            description="How to compute the states: `auto` picks the exact closed form or "
            "modal solution, expm_multiply for sparse loops, an ODE solver for a rigid "
            "formation (`ode` is for /v1/formations/rigid designs only).",
        )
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
