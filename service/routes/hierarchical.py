"""``POST /v1/hierarchical``: :func:`designer.hierarchical`."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.responses import Response

from ..body import ParsedBody, json_body, request_body_doc
from ..calls import hierarchical_design
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import design_body, json_response, with_extras
from ..schemas.formations import DesignResponse
from ..schemas.hierarchical import HierarchicalRequest
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/hierarchical", tags=["hierarchical"])

HierarchicalBody = Annotated[ParsedBody[HierarchicalRequest], json_body(HierarchicalRequest)]


@router.post(
    "",
    response_model=DesignResponse,
    responses=PROBLEM_RESPONSES,
    summary="Hierarchical synthesis (Section V)",
    openapi_extra=request_body_doc(
        HierarchicalRequest, media_examples(examples_for("/v1/hierarchical"))
    ),
)
async def hierarchical(body: HierarchicalBody, settings: SettingsDep) -> Response:
    """Groups converge to their local shapes, leaders to theirs; O(n) and sparse."""

    def build(body: HierarchicalRequest) -> dict:
        design = hierarchical_design(body, settings)
        answer = design_body(design, encoding=body.encoding, output=body.output, settings=settings)
        return with_extras(answer, design, body, settings)

    return await json_response(body, build)
