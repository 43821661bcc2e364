"""``/v1/formations``: Problems 1–3 (:func:`designer.formation`, ``rigid_formation``,
``circular_motion``)."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.responses import Response

from ..body import ParsedBody, json_body, request_body_doc
from ..calls import circular_design, formation_design, rigid_design
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import design_body, json_response, with_extras
from ..schemas.formations import CircularRequest, DesignResponse, FormationRequest, RigidRequest
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/formations", tags=["formations"])

FormationBody = Annotated[ParsedBody[FormationRequest], json_body(FormationRequest)]
RigidBody = Annotated[ParsedBody[RigidRequest], json_body(RigidRequest)]
CircularBody = Annotated[ParsedBody[CircularRequest], json_body(CircularRequest)]


def _doc(model: type, endpoint: str) -> dict:
    return request_body_doc(model, media_examples(examples_for(endpoint)))


@router.post(
    "",
    response_model=DesignResponse,
    responses=PROBLEM_RESPONSES,
    summary="Problem 1: scalable formation",
    openapi_extra=_doc(FormationRequest, "/v1/formations"),
)
async def scalable(body: FormationBody, settings: SettingsDep) -> Response:
    """x(t) → c f for every x(0): 0 simple with eigenvector f, the rest stable."""

    def build(body: FormationRequest) -> dict:
        design = formation_design(body, settings)
        answer = design_body(design, encoding=body.encoding, output=body.output, settings=settings)
        return with_extras(answer, design, body, settings)

    return await json_response(body, build)


@router.post(
    "/rigid",
    response_model=DesignResponse,
    responses=PROBLEM_RESPONSES,
    summary="Problem 2: rigid formation of size d",
    openapi_extra=_doc(RigidRequest, "/v1/formations/rigid"),
)
async def rigid(body: RigidBody, settings: SettingsDep) -> Response:
    """x → c·1 + d f e^{jθ}: two leaders keep distance d|f₁ − f₀| (nonlinear law)."""

    def build(body: RigidRequest) -> dict:
        design = rigid_design(body, settings)
        answer = design_body(design, encoding=body.encoding, output=body.output, settings=settings)
        return with_extras(answer, design, body, settings)

    return await json_response(body, build)


@router.post(
    "/circular",
    response_model=DesignResponse,
    responses=PROBLEM_RESPONSES,
    summary="Problem 3: circular motion (target encircling)",
    openapi_extra=_doc(CircularRequest, "/v1/formations/circular"),
)
async def circular(body: CircularBody, settings: SettingsDep) -> Response:
    """x → c·1 + c' f e^{jbt}: eigenvalue j·rate with eigenvector f."""

    def build(body: CircularRequest) -> dict:
        design = circular_design(body, settings)
        answer = design_body(design, encoding=body.encoding, output=body.output, settings=settings)
        return with_extras(answer, design, body, settings)

    return await json_response(body, build)
