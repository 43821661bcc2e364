"""``/v1/topology/*``: graphs from eigenstructures (Theorem 2) and convex topology design."""

from __future__ import annotations

from pydantic import ConfigDict, Field

from ..examples import first_example
from .common import GraphOut, IntList, Matrix, RequestModel, ResponseModel, TolField, Vector

__all__ = ["PredictRequest", "PredictResponse"]


class PredictRequest(RequestModel):
    """Predict the communication graph of M = V J V⁻¹ without computing a gain (Theorem 2)."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [first_example("/v1/topology/predict")]}
    )

    eigenvalues: Vector = Field(description="One eigenvalue per eigenvector column (n values).")
    eigenvectors: Matrix = Field(description="n×n matrix of eigenvectors as columns.")
    block_sizes: IntList | None = Field(
        None, description="Jordan block sizes summing to n (default all 1)."
    )
    tol: TolField = 1e-9


class PredictResponse(ResponseModel):
    """The graph every gain assigning this eigenstructure has, whatever the agents."""

    graph: GraphOut = Field(description="The predicted communication graph.")
