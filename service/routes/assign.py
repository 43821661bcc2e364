"""``POST /v1/assign``: :func:`designer.assign`."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.responses import Response

from ..body import ParsedBody, json_body, request_body_doc
from ..calls import assign_design
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import assignment_body, json_response, with_extras
from ..schemas.assign import AssignRequest, AssignResponse
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/assign", tags=["assign"])

AssignBody = Annotated[ParsedBody[AssignRequest], json_body(AssignRequest)]


@router.post(
    "",
    response_model=AssignResponse,
    responses=PROBLEM_RESPONSES,
    summary="Exact eigenstructure assignment",
    openapi_extra=request_body_doc(AssignRequest, media_examples(examples_for("/v1/assign"))),
)
async def assign(body: AssignBody, settings: SettingsDep) -> Response:
    """Find F with (A + B F) V = V J (Moore 1976; Klein–Moore 1977; docs/theory.md §2).

    Non-achievable columns are a 422 `not_achievable` naming them, unless
    `project` is true; an ill-conditioned V is a 422 `ill_conditioned`.
    """

    def build(body: AssignRequest) -> dict:
        result = assign_design(body, settings)
        answer = assignment_body(
            result, encoding=body.encoding, output=body.output, settings=settings
        )
        return with_extras(answer, result, body, settings)

    return await json_response(body, build)
