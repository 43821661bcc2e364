"""The convex options of /v1/topology/design and /v1/repair (docs/convex.md)."""

from __future__ import annotations

import typing

import numpy as np
from scipy.spatial import cKDTree

from designer.optimize.certificates import CERTIFICATE_NAMES, DESIGN_CERTIFICATE_NAMES
from formation_client import _endpoints
from service.schemas.topology import CertificateName, DesignCertificateName

from .helpers import decode


def test_the_schema_offers_the_registry_of_certificates():
    assert typing.get_args(CertificateName) == CERTIFICATE_NAMES
    assert typing.get_args(DesignCertificateName) == DESIGN_CERTIFICATE_NAMES
    assert typing.get_args(_endpoints.Certificate) == CERTIFICATE_NAMES
    assert typing.get_args(_endpoints.DesignCertificate) == DESIGN_CERTIFICATE_NAMES


def _geometric_body(n: int, seed: int = 1, **extra):
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0, 1, (n, 2))
    pairs = cKDTree(pos).query_pairs(np.sqrt(9.0 / (np.pi * n)), output_type="ndarray")
    edges = np.concatenate([pairs, pairs[:, ::-1]]).tolist()
    return {
        "agents": {"a": rng.uniform(-1, 1, n).tolist(), "b": rng.uniform(0.5, 2, n).tolist()},
        "formation": {"re": pos[:, 0].tolist(), "im": pos[:, 1].tolist()},
        "allowed_edges": [{"source": s, "target": t} for s, t in edges],
        **extra,
    }


def test_sparse_design_beyond_the_dense_convex_limit(make_client):
    n = 60
    c = make_client(max_convex_agents=40)
    r = c.post("/v1/topology/design", json=_geometric_body(n))
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["extras"]["certificate"]["kind"] == "sparse_gershgorin"
    assert data["extras"]["improved"] is True and data["verification"]["converges"] is True
    body = _geometric_body(n)
    a, b = np.array(body["agents"]["a"]), np.array(body["agents"]["b"])
    f = np.array(body["formation"]["re"]) + 1j * np.array(body["formation"]["im"])
    F = decode(data["gain"])
    M = np.diag(a) + np.diag(b) @ F
    assert np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)
    lam = np.linalg.eigvals(M)
    lam = np.delete(lam, np.argmin(np.abs(lam)))
    assert -lam.real.max() >= 0.5 * (1 - 1e-6)
    # the dense certificate keeps its limit
    r = c.post("/v1/topology/design", json=_geometric_body(n, certificate="gershgorin"))
    assert r.status_code == 422 and r.json()["code"] == "limit_exceeded"


def test_a_diagonal_lyapunov_design_through_the_service(make_client):
    n = 40
    c = make_client(max_convex_agents=30)  # a sparse model: not held to the dense limit
    body = _geometric_body(n, certificate="lyapunov_diagonal", rounds=2)
    r = c.post("/v1/topology/design", json=body)
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["extras"]["certificate"]["kind"] == "lyapunov_diagonal"
    assert data["extras"]["improved"] is True and data["verification"]["converges"] is True
    a, b = np.array(body["agents"]["a"]), np.array(body["agents"]["b"])
    f = np.array(body["formation"]["re"]) + 1j * np.array(body["formation"]["im"])
    M = np.diag(a) + np.diag(b) @ decode(data["gain"])
    assert np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)
    lam = np.delete(np.linalg.eigvals(M), np.argmin(np.abs(np.linalg.eigvals(M))))
    assert -lam.real.max() >= 0.5 * (1 - 1e-6)
    # repair does not offer it: a validation error, not another certificate
    r = c.post("/v1/repair", json={"certificate": "lyapunov_diagonal"})
    assert r.status_code == 422


def test_a_caller_time_limit_that_stops_the_solver_is_reported(client):
    r = client.post("/v1/topology/design", json=_geometric_body(60, time_limit=1e-6))
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["extras"]["improved"] is False
    assert data["extras"]["time_limit"] == 1e-6
    status = data["extras"]["solver"]["status"]
    assert status != "optimal"
    assert any(status in note for note in data["verification"]["notes"])


def test_fewest_and_cheapest_links_on_the_wire(client):
    body = _geometric_body(40, seed=3)
    base = client.post("/v1/topology/design", json=body)
    links = client.post("/v1/topology/design", json={**body, "objective": "links"})
    assert base.status_code == 200 and links.status_code == 200, links.text
    d_base, d_links = base.json(), links.json()
    assert d_links["extras"]["certificate"]["kind"] == "sparse_gershgorin"
    assert d_links["verification"]["converges"] is True
    assert d_links["extras"]["links"] <= d_base["extras"]["links"]
    F = decode(d_links["gain"])
    assert np.count_nonzero(F - np.diag(np.diag(F))) == d_links["extras"]["links"]
    cost = np.linspace(1.0, 2.0, len(body["allowed_edges"])).tolist()
    cheap = client.post(
        "/v1/topology/design", json={**body, "objective": "cost", "link_cost": cost}
    )
    assert cheap.status_code == 200, cheap.text
    assert cheap.json()["verification"]["converges"] is True
    wrong = client.post(
        "/v1/topology/design", json={**body, "objective": "cost", "link_cost": cost[:3]}
    )
    assert wrong.status_code == 422 and "one cost per allowed edge" in wrong.text
