"""POST /v1/topology/predict: Theorem 2 agrees with the graph of the assigned gain."""

from __future__ import annotations

import numpy as np

from service.schemas.topology import PredictResponse
from tests import paper_data as paper

from .helpers import as_wire


def _edges(graph):
    return {(e["source"], e["target"]) for e in graph["edges"]}


def test_predicted_graph_of_the_square_is_the_assigned_one(client):
    body = {"eigenvalues": paper.SQUARE_EIG.tolist(), "eigenvectors": as_wire(paper.SQUARE_V)}
    r = client.post("/v1/topology/predict", json=body)
    assert r.status_code == 200, r.text
    PredictResponse.model_validate(r.json())
    graph = r.json()["graph"]
    M = paper.SQUARE_CLOSED_LOOP
    assert _edges(graph) == {(j, i) for i in range(4) for j in range(4) if i != j and M[i, j]}
    assert graph["roots"] == [3]
    weights = {
        (e["source"], e["target"]): e["weight"]["re"] + 1j * e["weight"]["im"]
        for e in graph["edges"]
    }
    for (j, i), w in weights.items():
        assert abs(w - M[i, j]) < 1e-12


def test_predicted_graph_whatever_the_agents(client):
    """The same eigenstructure on the heterogeneous agents of Section VII: same graph."""
    body = {"eigenvalues": paper.EXAMPLE2_EIG.tolist(), "eigenvectors": paper.EXAMPLE2_V.tolist()}
    predicted = _edges(client.post("/v1/topology/predict", json=body).json()["graph"])
    A, B = paper.SEC7_A, paper.SEC7_B
    assigned = client.post("/v1/assign", json={"A": A.tolist(), "B": B.tolist(), **body}).json()
    assert predicted == _edges(assigned["graph"])
    assert (3, 1) in predicted  # the paper's entry (2,4)
    F = paper.EXAMPLE2_F
    assert predicted == {(j, i) for i in range(5) for j in range(5) if i != j and F[i, j]}


def test_jordan_blocks_are_accepted(client):
    V = np.array([[1.0, 0, 0], [1, 1, 0], [1, 0, 1]])
    body = {"eigenvalues": [0, -1, -1], "eigenvectors": V.tolist(), "block_sizes": [1, 2]}
    r = client.post("/v1/topology/predict", json=body)
    assert r.status_code == 200, r.text
    # M = V J V⁻¹ recomputed here
    J = np.array([[0, 0, 0], [0, -1, 1], [0, 0, -1.0]])
    M = V @ J @ np.linalg.inv(V)
    expected = {(j, i) for i in range(3) for j in range(3) if i != j and abs(M[i, j]) > 1e-9}
    assert _edges(r.json()["graph"]) == expected
