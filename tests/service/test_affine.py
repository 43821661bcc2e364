"""POST /v1/formations/affine: the examples, recomputed from the wire, refusals, client and CLI."""

from __future__ import annotations

import copy
import io
import json

import numpy as np
from scipy.integrate import solve_ivp

from service.examples import EXAMPLES
from service.schemas.affine import AffineResponse

from .helpers import decode

PATH = "/v1/formations/affine"


def _example(name: str) -> dict:
    return copy.deepcopy(next(e for e in EXAMPLES if e.name == name).body)


def _post(client, body: dict, status: int = 200) -> dict:
    r = client.post(PATH, json=body)
    assert r.status_code == status, r.text
    if status == 200:
        AffineResponse.model_validate(r.json())
    return r.json()


def test_tetrahedron_drones_reach_the_pinned_copy(client) -> None:
    body = _example("tetrahedron_drones")
    data = _post(client, body)
    P = np.asarray(body["positions"])
    n = P.shape[0]
    M = decode(data["closed_loop"]).real
    F = decode(data["gain"]).real
    g = decode(data["offset"])
    assert np.allclose(M, F, atol=1e-14)  # a = 0, b = 1: M = F
    # M [P 1] = 0 on the followers' rows, recomputed from the wire
    ext = np.hstack([P, np.ones((n, 1))])
    followers = [i for i in range(n) if i not in data["leaders"]]
    assert np.abs((M @ ext)[followers]).max() < 1e-12
    target = 3.0 * P + [0.0, 0.0, 10.0]
    X0 = np.asarray(body["initial_positions"], dtype=float)
    sol = solve_ivp(
        lambda _t, x: (M @ x.reshape(n, 3) + g).ravel(),
        (0.0, 60.0),
        X0.ravel(),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    assert np.abs(sol.y[:, -1].reshape(n, 3) - target).max() < 1e-6
    assert np.allclose(decode(data["limit"]), target)
    assert data["verification"]["converges"] is True
    assert data["target_map"]["is_similarity"] is True


def test_octahedron_with_trajectory_and_base64(client) -> None:
    body = _example("octahedron_drones")
    body["encoding"] = "base64"
    data = _post(client, body)
    P = np.asarray(body["positions"])
    R = np.asarray(body["pose"]["rotation"])
    positions = decode(data["trajectory"]["positions"])
    assert positions.shape == (31, 14, 3)
    assert np.abs(positions[-1] - (2.0 * P @ R.T + [0, 0, 20])).max() < 1e-6
    assert np.allclose(positions[0], body["initial_positions"])


def test_refusals_say_what_to_change(client) -> None:
    flat = {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]]}
    err = _post(client, flat, 422)
    assert err["code"] == "invalid_input" and "plane" in err["detail"]
    rng = np.random.default_rng(1)
    P = rng.normal(size=(8, 3)).tolist()
    links = [{"source": j, "target": i} for i in range(8) for j in range(8) if j != i and j < 2]
    err = _post(client, {"positions": P, "allowed_links": links}, 422)
    assert err["code"] == "infeasible"
    assert err["agents"] == list(range(8)) or len(err["agents"]) > 4
    err = _post(client, {"positions": P, "simulate": {"t_final": 1.0}}, 422)
    assert "initial_positions" in err["detail"]


def test_client_method_and_command_line(client, tmp_path) -> None:
    from formation_client import DesignerClient
    from formation_client.cli import main

    body = _example("tetrahedron_drones")
    with DesignerClient(http_client=client) as api:
        result = api.affine_formation(
            body["positions"], leaders=body["leaders"], pose=body["pose"], leader_gain=2.0
        )
    assert result.converges and result.dimension == 3
    P = np.asarray(body["positions"])
    assert np.allclose(result.limit, 3.0 * P + [0, 0, 10])
    path = tmp_path / "tetra.json"
    path.write_text(json.dumps(body))
    out, err = io.StringIO(), io.StringIO()
    assert main(["design", str(path), "--no-progress"], stdout=out, stderr=err) == 0
    text = out.getvalue()
    assert "affine formation in 3-D: 10 agents" in text and "similar copy" in text


def test_binary_answers_read_back_as_the_json_ones(client):
    """``encoding: base64``: every real matrix (weights, offset, a map's linear part, the
    trajectory) decodes, in the client and independently, to the JSON answer's numbers."""
    from formation_client._affine import AffineFormation

    body = _example("octahedron_drones")
    plain = _post(client, body)
    binary = _post(client, {**body, "encoding": "base64"})
    assert plain["weights"]["format"] == "dense" and binary["weights"]["format"] == "binary"
    for key in ("weights", "offset"):
        np.testing.assert_array_equal(decode(binary[key]), decode(plain[key]))
    np.testing.assert_array_equal(
        decode(binary["trajectory"]["positions"]), decode(plain["trajectory"]["positions"])
    )
    a, b = AffineFormation.from_wire(plain), AffineFormation.from_wire(binary)
    assert a.target_map is not None and b.target_map is not None
    np.testing.assert_array_equal(a.target_map.linear, b.target_map.linear)
    np.testing.assert_array_equal(a.weights, b.weights)
    np.testing.assert_array_equal(a.anchors, b.anchors)
