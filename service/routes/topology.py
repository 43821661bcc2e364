"""``/v1/topology/*``: Theorem 2 prediction, eigenvalue choice, topology design."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.responses import Response

from ..body import ParsedBody, json_body, request_body_doc
from ..calls import edge_prediction, eigenvalue_choice, topology_design
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import (
    choice_body,
    design_body,
    graph_body,
    json_response,
    with_extras,
)
from ..schemas.formations import DesignResponse
from ..schemas.topology import (
    EigenvaluesRequest,
    EigenvaluesResponse,
    PredictRequest,
    PredictResponse,
    TopologyDesignRequest,
)
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/topology", tags=["topology"])

PredictBody = Annotated[ParsedBody[PredictRequest], json_body(PredictRequest)]
EigenvaluesBody = Annotated[ParsedBody[EigenvaluesRequest], json_body(EigenvaluesRequest)]
TopologyDesignBody = Annotated[ParsedBody[TopologyDesignRequest], json_body(TopologyDesignRequest)]


@router.post(
    "/predict",
    response_model=PredictResponse,
    responses=PROBLEM_RESPONSES,
    summary="Predict the graph of an eigenstructure (Theorem 2)",
    openapi_extra=request_body_doc(
        PredictRequest, media_examples(examples_for("/v1/topology/predict"))
    ),
)
async def predict(body: PredictBody, settings: SettingsDep) -> Response:
    """The graph of M = V J V⁻¹: every gain assigning this eigenstructure has it."""

    def build(body: PredictRequest) -> dict:
        return {"graph": graph_body(edge_prediction(body, settings))}

    return await json_response(body, build)


@router.post(
    "/eigenvalues",
    response_model=EigenvaluesResponse,
    responses=PROBLEM_RESPONSES,
    summary="Choose eigenvalues for requested zeros (convex)",
    openapi_extra=request_body_doc(
        EigenvaluesRequest, media_examples(examples_for("/v1/topology/eigenvalues"))
    ),
)
async def choose_eigenvalues(body: EigenvaluesBody, settings: SettingsDep) -> Response:
    """With V fixed, zeros of M are linear in λ: an LP/SOCP (cvxpy + Clarabel, docs/theory.md §6).

    Infeasible requests are a 422 `infeasible` naming the conflicting constraints.
    """

    def build(body: EigenvaluesRequest) -> dict:
        choice = eigenvalue_choice(body, settings)
        return choice_body(choice, encoding=body.encoding, output=body.output, settings=settings)

    return await json_response(body, build)


@router.post(
    "/design",
    response_model=DesignResponse,
    responses=PROBLEM_RESPONSES,
    summary="Design a certified gain inside an allowed edge set",
    openapi_extra=request_body_doc(
        TopologyDesignRequest, media_examples(examples_for("/v1/topology/design"))
    ),
)
async def design_topology(body: TopologyDesignBody, settings: SettingsDep) -> Response:
    """A spanning tree of the allowed graph, improved by a certified convex model.

    See docs/theory.md §6.

    No spanning tree in the allowed graph is a 422 `infeasible`.
    """

    def build(body: TopologyDesignRequest) -> dict:
        design = topology_design(body, settings)
        answer = design_body(design, encoding=body.encoding, output=body.output, settings=settings)
        return with_extras(answer, design, body, settings)

    return await json_response(body, build)
