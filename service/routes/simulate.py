"""``POST /v1/simulate``: :func:`designer.simulate` for a design given by its request."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from pydantic import ValidationError

from ..body import clean_errors, json_body, request_body_doc
from ..calls import DESIGNERS, run_simulation
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import json_response, svg_body, trajectory_body
from ..schemas.simulate import SimulateRequest, SimulateResponse
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/simulate", tags=["simulate"])

SimulateBody = Annotated[SimulateRequest, json_body(SimulateRequest)]


@router.post(
    "",
    response_model=SimulateResponse,
    responses=PROBLEM_RESPONSES,
    summary="Simulate a design",
    openapi_extra=request_body_doc(SimulateRequest, media_examples(examples_for("/v1/simulate"))),
)
async def simulate(body: SimulateBody, settings: SettingsDep) -> Response:
    """Exact trajectories for linear designs, an ODE for the rigid formation (SPEC §9)."""
    model, design_call = DESIGNERS[body.design.endpoint]
    inner = {k: v for k, v in body.design.body.items() if k not in ("simulate", "render")}
    try:
        request = model.model_validate(inner, context={"settings": settings})
    except ValidationError as err:
        errors = clean_errors(err)
        for e in errors:
            e["loc"] = ["body", "design", "body", *e["loc"][1:]]
        raise RequestValidationError(errors) from None

    def build() -> dict:
        design = design_call(request, settings)
        traj = run_simulation(design, body, settings)
        answer: dict = {"trajectory": trajectory_body(traj, body.encoding)}
        if body.render == "svg":
            answer["svg"] = svg_body(design, traj, settings)
        return answer

    return await json_response(build)
