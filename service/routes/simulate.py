"""``POST /v1/simulate``: :func:`designer.simulate` for a design given by its request."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from pydantic import BaseModel

from ..body import ParsedBody, json_body, request_body_doc
from ..calls import DESIGNERS, check_extras, run_simulation
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import json_response, svg_body, trajectory_body
from ..schemas.simulate import SimulateRequest, SimulateResponse
from ..settings import Settings, SettingsDep

router = APIRouter(prefix="/v1/simulate", tags=["simulate"])

SimulateBody = Annotated[ParsedBody[SimulateRequest], json_body(SimulateRequest)]


@router.post(
    "",
    response_model=SimulateResponse,
    responses=PROBLEM_RESPONSES,
    summary="Simulate a design",
    openapi_extra=request_body_doc(SimulateRequest, media_examples(examples_for("/v1/simulate"))),
)
async def simulate(body: SimulateBody, settings: SettingsDep) -> Response:
    """Exact trajectories for linear designs, an ODE for the rigid formation (docs/theory.md §9)."""

    def build(body: SimulateRequest) -> dict:
        model, design_call = DESIGNERS[body.design.endpoint]
        request = _design_request(model, body, settings)
        # the trajectory and render limits, from the request, before the design runs
        check_extras(request, settings, simulate=body, render=body.render)
        design = design_call(request, settings)
        traj = run_simulation(design, body, settings)
        answer: dict = {"trajectory": trajectory_body(traj, body.encoding)}
        if body.render == "svg":
            answer["svg"] = svg_body(design, traj, settings)
        return answer

    return await json_response(body, build)


def _design_request(model: type[BaseModel], body: SimulateRequest, settings: Settings) -> Any:
    """The request that made the design, validated (errors located under body.design.body)."""
    inner = {k: v for k, v in body.design.body.items() if k not in ("simulate", "render")}
    try:
        return ParsedBody(model, inner, settings).validate()
    except RequestValidationError as err:
        raise RequestValidationError(
            [{**e, "loc": ["body", "design", "body", *e["loc"][1:]]} for e in err.errors()]
        ) from None
