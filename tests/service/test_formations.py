"""Problems 1–3, hierarchical synthesis, convex topology endpoints and simulation, on the paper."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from service.examples import EXAMPLES
from service.schemas.formations import DesignResponse
from service.schemas.simulate import SimulateResponse
from service.schemas.topology import EigenvaluesResponse
from tests import paper_data as paper

from .helpers import decode


def _example(name):
    return copy.deepcopy(next(e for e in EXAMPLES if e.name == name).body)


def _post(client, endpoint, body, model=DesignResponse):
    r = client.post(endpoint, json=body)
    assert r.status_code == 200, r.text
    model.model_validate(r.json())
    return r.json()


def _edges(graph):
    return {(e["source"], e["target"]) for e in graph["edges"]}


def _check_loop(data, A, B):
    """M = A + B F and the graph is M's off-diagonal pattern (recomputed here)."""
    F, M = decode(data["gain"]), decode(data["closed_loop"])
    np.testing.assert_allclose(M, A + B @ F, atol=1e-12)
    n = M.shape[0]
    assert _edges(data["graph"]) == {
        (j, i) for i in range(n) for j in range(n) if i != j and abs(M[i, j]) > 1e-9
    }
    return F, M


def test_pentagon_custom_gain_to_four_digits(client):
    data = _post(client, "/v1/formations", _example("pentagon_formation"))
    F, M = _check_loop(data, paper.SEC7_A, paper.SEC7_B)
    np.testing.assert_allclose(F, paper.PENTAGON_F, atol=6e-4)
    assert data["verification"]["converges"] is True
    assert np.abs(M @ paper.W5).max() < 1e-12  # M f = 0
    lam = np.sort(np.linalg.eigvals(M).real)
    np.testing.assert_allclose(lam, [-4, -3, -2, -1, 0], atol=1e-8)
    assert data["graph"]["has_spanning_tree"] is True
    # the trajectory ends on span{f}, as Fig. 2
    traj = data["trajectory"]
    states = decode(traj["states"])
    assert states.shape == (101, 5)
    np.testing.assert_allclose(decode(traj["times"])[[0, -1]], [0, 10])
    x_T = states[-1]
    c = (paper.W5.conj() @ x_T) / (paper.W5.conj() @ paper.W5)
    assert np.linalg.norm(x_T - c * paper.W5) / np.linalg.norm(x_T) < 1e-3
    assert traj["target_distance"] < 1e-3


def test_pentagon_star_is_sparse_and_a_star(client):
    data = _post(client, "/v1/formations", _example("pentagon_star"))
    assert data["gain"]["format"] == "coo"
    F, M = _check_loop(data, paper.SEC7_A, paper.SEC7_B)
    assert data["graph"]["kind"] == "star" and data["graph"]["roots"] == [0]
    assert np.abs(M @ paper.W5).max() < 1e-12
    assert np.linalg.eigvals(M).real.max() < 1e-12
    assert data["structure"]["kind"] == "tree" and data["structure"]["root"] == 0
    dense = _post(client, "/v1/formations", {**_example("pentagon_star"), "output": "dense"})
    np.testing.assert_array_equal(decode(dense["gain"]), F)


def test_rigid_pentagon_to_four_digits(client):
    data = _post(client, "/v1/formations/rigid", _example("rigid_pentagon"))
    F, M = _check_loop(data, paper.SEC7_A, paper.SEC7_B)
    np.testing.assert_allclose(F, paper.RIGID_F, atol=6e-4)
    # 2-rooted at the leaders 0 and 1 (Problem 2): two singleton source components
    assert data["graph"]["source_components"] == [[0], [1]]
    assert data["extras"]["size"] == 5.0
    # the leaders end at distance d |f₁ − f₀| (Fig. 3)
    x_T = decode(data["trajectory"]["states"])[-1]
    target = 5.0 * abs(paper.W5[1] - paper.W5[0])
    assert abs(abs(x_T[1] - x_T[0]) - target) < 1e-3 * target
    assert data["trajectory"]["method"] == "ode"


def test_target_encircling_to_four_digits(client):
    data = _post(client, "/v1/formations/circular", _example("target_encircling"))
    F, M = _check_loop(data, paper.ENCIRCLE_A, paper.ENCIRCLE_B)
    np.testing.assert_allclose(F, paper.ENCIRCLE_F, atol=6e-4)
    assert data["graph"]["roots"] == [5]  # the target is the root
    lam = np.linalg.eigvals(M)
    assert np.min(np.abs(lam - 1j)) < 1e-9
    states = decode(data["trajectory"]["states"])
    np.testing.assert_allclose(states[:, 5], 1 + 1j, atol=1e-12)  # the target stays put
    radii = np.abs(states[-1, :5] - states[-1, 5])
    assert radii.max() - radii.min() < 1e-3 * radii.max()  # a regular pentagon around it


def test_hierarchical_decagon(client):
    body = _example("hierarchical_decagon")
    data = _post(client, "/v1/hierarchical", body)
    a, b = np.array(body["agents"]["a"]), np.array(body["agents"]["b"])
    F, M = _check_loop(data, np.diag(a), np.diag(b))
    f = decode(data["formation"])
    assert np.abs(M @ f).max() < 1e-12 * np.abs(M).max()
    assert np.linalg.eigvals(M).real.max() < 1e-9
    assert data["verification"]["converges"] is True
    assert data["graph"]["roots"] == [0]
    assert data["gain"]["format"] == "coo"
    assert data["structure"]["groups"] == body["groups"]


def test_hierarchical_groups_that_overlap_are_a_problem(client):
    body = {**_example("hierarchical_decagon"), "groups": [[0, 1, 2, 3, 4, 5], [5, 6, 7, 8, 9]]}
    r = client.post("/v1/hierarchical", json=body)
    assert r.status_code == 422
    assert r.headers["content-type"] == "application/problem+json"
    assert r.json()["code"] == "invalid_input"
    assert "5" in r.json()["detail"]


def test_chosen_eigenvalues_respect_the_zero(client):
    data = _post(
        client, "/v1/topology/eigenvalues", _example("eigenvalues_example2"), EigenvaluesResponse
    )
    lam = decode(data["eigenvalues"])
    assert lam[0] == 0
    assert abs(lam[1] - lam[4]) < 1e-6  # docs/theory.md §6: the zero (3 → 1) forces λ₁ = λ₄
    assert lam.real[1:].max() <= -1 + 1e-6
    M = decode(data["closed_loop"])
    assert abs(M[1, 3]) < 1e-9 and (3, 1) not in _edges(data["graph"])
    np.testing.assert_allclose(M @ paper.EXAMPLE2_V, paper.EXAMPLE2_V * lam, atol=1e-9)
    assert data["solver"]["status"] in {"optimal", "not_needed"}


def test_designed_consensus_avoids_the_forbidden_edge(client):
    data = _post(client, "/v1/topology/design", _example("design_consensus"))
    M = decode(data["closed_loop"])
    assert (3, 1) not in _edges(data["graph"])
    assert np.abs(M @ np.ones(5)).max() < 1e-9
    others = np.sort(np.linalg.eigvals(M).real)[:-1]
    assert others.max() < -0.5 + 1e-6  # certified rate alpha
    assert data["verification"]["converges"] is True
    assert data["extras"]["solver"]["status"] == "optimal"


def test_design_from_an_allowed_graph_without_spanning_tree_is_infeasible(client):
    body = {
        **_example("design_consensus"),
        "forbidden_edges": None,
        "allowed_edges": [{"source": 0, "target": 1}, {"source": 2, "target": 3}],
    }
    r = client.post("/v1/topology/design", json=body)
    assert r.status_code == 422
    assert r.json()["code"] == "infeasible"


def test_simulate_endpoint_equals_the_simulate_option(client):
    via_endpoint = _post(client, "/v1/simulate", _example("simulate_pentagon"), SimulateResponse)
    via_option = _post(client, "/v1/formations", _example("pentagon_formation"))
    np.testing.assert_allclose(
        decode(via_endpoint["trajectory"]["states"]),
        decode(via_option["trajectory"]["states"]),
        atol=1e-12,
    )
    # the exact solution x(t) = e^{Mt} x(0), checked against an independent integrator
    from scipy.integrate import solve_ivp

    M = decode(via_option["closed_loop"])
    x0 = decode(_example("simulate_pentagon")["x0"])
    ref = solve_ivp(
        lambda t, x: M @ x,
        (0, 10),
        x0.astype(complex),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        t_eval=[5.0, 10.0],
    )
    states = decode(via_endpoint["trajectory"]["states"])
    np.testing.assert_allclose(states[[50, 100]], ref.y.T, atol=1e-8)


def test_simulate_replays_assign_requests(client):
    body = {
        "design": {
            "endpoint": "/v1/assign",
            "body": next(e for e in EXAMPLES if e.name == "square").body,
        },
        "x0": [1, 2, 3, 4],
        "t_final": 5.0,
        "samples": 11,
        "encoding": "base64",
    }
    data = _post(client, "/v1/simulate", body, SimulateResponse)
    assert data["trajectory"]["states"]["dtype"] == "complex128"
    assert decode(data["trajectory"]["states"]).shape == (11, 4)


def test_simulate_inner_body_errors_point_into_the_design(client):
    body = _example("simulate_pentagon")
    body["design"]["body"]["formation"] = "pentagon"
    r = client.post("/v1/simulate", json=body)
    assert r.status_code == 422
    assert r.json()["detail"][0]["loc"][:4] == ["body", "design", "body", "formation"]


def test_render_svg(client):
    data = _post(client, "/v1/formations", {**_example("pentagon_formation"), "render": "svg"})
    for key in ("graph", "trajectory"):
        assert data["svg"][key].lstrip().startswith("<?xml") and "<svg" in data["svg"][key]
    again = _post(client, "/v1/formations", {**_example("pentagon_formation"), "render": "svg"})
    assert again["svg"]["graph"] == data["svg"]["graph"]  # deterministic pictures
    plain = _post(client, "/v1/formations", _example("pentagon_star"))
    assert plain.get("svg") is None


@pytest.mark.parametrize(
    ("endpoint", "example", "change", "words"),
    [
        ("/v1/formations/rigid", "rigid_pentagon", {"size": -5}, ["greater than 0"]),
        (
            "/v1/formations",
            "pentagon_formation",
            {"simulate": {"x0": [1] * 5, "t_final": 1, "samples": 20_001}},
            ["samples", "FORMATION_MAX_SAMPLES"],
        ),
        (
            "/v1/formations",
            "pentagon_formation",
            {"simulate": {"x0": [1] * 4, "t_final": 1}},
            ["x0"],
        ),
        ("/v1/formations", "pentagon_star", {"topology": "spiral"}, ["star"]),
        ("/v1/formations", "pentagon_star", {"formation": [0, 0, 0, 0, 0]}, ["f"]),
        ("/v1/hierarchical", "hierarchical_decagon", {"group_size": 3}, ["groups"]),
        ("/v1/formations/circular", "target_encircling", {"rate": 0}, ["rate"]),
        (
            "/v1/formations/rigid",
            "rigid_pentagon",
            {"simulate": {"x0": [1, 1, 0, 0, 0], "t_final": 1}},
            ["leaders"],
        ),
    ],
    ids=[
        "negative-size",
        "samples-over-limit",
        "x0-length",
        "unknown-topology",
        "zero-formation",
        "groups-and-group-size",
        "zero-rate",
        "leaders-together",
    ],
)
def test_bad_design_requests(client, endpoint, example, change, words):
    r = client.post(endpoint, json={**_example(example), **change})
    assert 400 <= r.status_code < 500, r.text
    assert r.status_code == 422
    text = r.text.lower()
    for word in words:
        assert word.lower() in text, r.text


def test_render_over_the_limit(make_client):
    c = make_client(max_render_agents=4)
    r = c.post("/v1/formations", json={**_example("pentagon_star"), "render": "svg"})
    assert r.status_code == 422 and r.json()["code"] == "limit_exceeded"


def test_structured_limit_applies_to_structured_designs(make_client):
    c = make_client(max_structured_agents=4, max_dense_agents=4)
    r = c.post("/v1/formations", json=_example("pentagon_star"))
    assert r.status_code == 422 and "structured limit" in r.json()["detail"]
