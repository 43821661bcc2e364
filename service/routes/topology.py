"""``/v1/topology/*``: Theorem 2 prediction, eigenvalue choice, topology design."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.responses import Response

import designer

from ..body import json_body, request_body_doc
from ..errors import PROBLEM_RESPONSES
from ..examples import examples_for
from ..openapi import media_examples
from ..responses import check_agents, graph_body, json_response
from ..schemas.topology import PredictRequest, PredictResponse
from ..settings import SettingsDep

router = APIRouter(prefix="/v1/topology", tags=["topology"])

PredictBody = Annotated[PredictRequest, json_body(PredictRequest)]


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
    check_agents(int(body.eigenvectors.shape[0]), settings, dense=True)

    def build() -> dict:
        graph = designer.predict_edges(
            body.eigenvalues, body.eigenvectors, body.block_sizes, tol=body.tol
        )
        return {"graph": graph_body(graph)}

    return await json_response(build)
