"""POST /v1/repair: the paper's Example 2 to four digits, re-verified here."""

from __future__ import annotations

import copy

import numpy as np

from service.examples import EXAMPLES
from service.schemas.repair import RepairResponse

from .helpers import decode


def _example2():
    return copy.deepcopy(next(e for e in EXAMPLES if e.name == "repair_example2").body)


def test_example2_repair_to_four_digits(client):
    r = client.post("/v1/repair", json=_example2())
    assert r.status_code == 200, r.text
    data = r.json()
    RepairResponse.model_validate(data)
    F = decode(data["gain"])
    np.testing.assert_allclose(F[1], [1.8571, -1.4286, 0.8571, 0, -1.2857], atol=6e-5)
    assert F[1, 3] == 0
    # spectrum recomputed independently: {0, −1.4286, −2, −3, −4}
    got = np.sort(np.linalg.eigvals(decode(data["closed_loop"])).real)
    np.testing.assert_allclose(got, [-4, -3, -2, -1.4286, 0], atol=6e-5)
    assert data["verification"]["converges"] is True
    assert (3, 1) not in {(e["source"], e["target"]) for e in data["graph"]["edges"]}
    np.testing.assert_allclose(data["change"], np.linalg.norm(F - decode(data["original_gain"])))
    # Problem 1 with f = 1: M 1 = 0
    assert np.abs(decode(data["closed_loop"]) @ np.ones(5)).max() < 1e-12
    w = decode(data["verification"]["left_eigenvector"])
    assert abs(w @ np.ones(5) - 1) < 1e-12


def test_matrix_agents_give_the_same_repair(client):
    body = _example2()
    body["agents"] = {"A": np.zeros((5, 5)).tolist(), "B": np.eye(5).tolist()}
    r = client.post("/v1/repair", json=body)
    assert r.status_code == 200, r.text
    ref = decode(client.post("/v1/repair", json=_example2()).json()["gain"])
    np.testing.assert_allclose(decode(r.json()["gain"]), ref, atol=1e-12)


def test_a_diagonal_forbidden_edge_is_a_problem(client):
    body = {**_example2(), "forbidden": [{"source": 2, "target": 2}]}
    r = client.post("/v1/repair", json=body)
    assert r.status_code == 422
    assert r.headers["content-type"] == "application/problem+json"
    assert r.json()["code"] == "invalid_input"
    assert "diagonal" in r.json()["detail"]
    assert r.json()["edges"] == [[2, 2]]


def test_certified_convex_repair_of_example2(client):
    r = client.post("/v1/repair", json={**_example2(), "method": "convex"})
    assert r.status_code == 200, r.text
    data = r.json()
    RepairResponse.model_validate(data)
    F, M = decode(data["gain"]), decode(data["closed_loop"])
    assert F[1, 3] == 0 and (3, 1) not in {
        (e["source"], e["target"]) for e in data["graph"]["edges"]
    }
    assert np.abs(M @ np.ones(5)).max() < 1e-9  # M f = 0
    others = np.sort(np.linalg.eigvals(M).real)[:-1]
    assert others.max() < 0
    assert data["verification"]["converges"] is True
    assert data["certificate"] is not None and data["solver"]["status"] == "optimal"
    # docs/theory.md §5: the certified change is below the paper's method's 1.82
    assert data["change"] < 1.82
