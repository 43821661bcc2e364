"""``POST /v1/repair``: :func:`designer.repair`."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.responses import Response

from ..body import ParsedBody, json_body, request_body_doc
from ..calls import gain_repair
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import json_response, repair_body
from ..schemas.repair import RepairRequest, RepairResponse
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/repair", tags=["repair"])

RepairBody = Annotated[ParsedBody[RepairRequest], json_body(RepairRequest)]


@router.post(
    "",
    response_model=RepairResponse,
    responses=PROBLEM_RESPONSES,
    summary="Remove forbidden edges from a gain",
    openapi_extra=request_body_doc(RepairRequest, media_examples(examples_for("/v1/repair"))),
)
async def repair(body: RepairBody, settings: SettingsDep) -> Response:
    """The paper's pseudo-inverse repair, or a certified convex one (docs/theory.md §5).

    Whether Problem 1 still holds after the repair is reported in
    `verification.converges` (with notes), not raised: the paper's method
    carries no guarantee.
    """

    def build(body: RepairRequest) -> dict:
        result = gain_repair(body, settings)
        return repair_body(result, encoding=body.encoding, output=body.output, settings=settings)

    return await json_response(body, build)
