"""The team form on /v1/formations, /v1/hierarchical and /v1/simulate (docs/teams.md)."""

from __future__ import annotations

import cmath

import numpy as np
import pytest

from formation_client import DesignerClient
from service.examples import EXAMPLES

W5 = [cmath.exp(2j * cmath.pi * k / 5) for k in range(1, 6)]


def _cplx(values):
    return {"re": [v.real for v in values], "im": [v.imag for v in values]}


def _example(name):
    return next(e for e in EXAMPLES if e.name == name)


def _dense(m):
    if m["format"] == "dense":
        return np.asarray(m["re"]) + 1j * np.asarray(m["im"] if "im" in m else 0)
    out = np.zeros(m["shape"], complex)
    im = m.get("im", [0.0] * len(m["re"]))
    for r, c, vr, vi in zip(m["row"], m["col"], m["re"], im, strict=True):
        out[r, c] += vr + 1j * vi
    return out


@pytest.mark.parametrize("name", ["team_pentagon", "mixed_team"])
def test_team_examples_converge_with_positions_only(client, name) -> None:
    body = _example(name).body
    r = client.post("/v1/formations", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["verification"]["converges"] and d["verification"]["method"] == "structure"
    assert all(e["uses"] == "position" for e in d["structure"]["agent_edges"])
    # M x* = 0 recomputed here from the answer: x* = (f_i ξ_i)
    M = _dense(d["closed_loop"])
    xs = np.asarray(d["structure"]["target_state"]["re"]) + 1j * np.asarray(
        d["structure"]["target_state"]["im"]
    )
    assert np.linalg.norm(M @ xs) <= 1e-12 * np.linalg.norm(M) * np.linalg.norm(xs)
    table = d["extras"]["controller_table"]
    assert {row["signal"] for row in table if row["source"] != "self"} == {"position"}


def test_team_hierarchical_and_simulate(client) -> None:
    body = _example("team_hierarchical").body
    r = client.post("/v1/hierarchical", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["verification"]["converges"]
    assert d["structure"]["parent"] == [-1, 0, 1, 0, 3, 4, 0, 6, 7]
    x0 = _cplx([complex(k, -k) for k in range(9)])
    s = client.post(
        "/v1/simulate",
        json={"design": {"endpoint": "/v1/hierarchical", "body": body}, "x0": x0,
              "t_final": 40.0, "samples": 5},  # fmt: skip
    )
    assert s.status_code == 200, s.text
    traj = s.json()["trajectory"]
    assert traj["method"] == "expm_multiply"
    assert traj["limit_distance"] < 1e-6 and traj["target_distance"] < 1e-6


def test_team_errors_are_clear(client) -> None:
    f = _cplx([1, 2, 3])
    velocity_output = {"kind": "matrices", "A": [[0, 1], [0, 0]], "B": [[0], [1]], "C": [0, 1]}
    r = client.post(
        "/v1/formations", json={"agents": {"models": [velocity_output], "count": 3}, "formation": f}
    )
    assert r.status_code == 422 and "models[0]" in r.json()["detail"]
    assert "cannot hold a position" in r.json()["detail"]
    r = client.post(
        "/v1/formations",
        json={"agents": {"models": [{"kind": "double_integrator"}], "count": 3}, "formation": f,
              "topology": "cycle"},  # fmt: skip
    )
    assert r.status_code == 422 and "topology must be one of" in r.json()["detail"]
    r = client.post(
        "/v1/formations",
        json={"agents": {"models": [{"kind": "first_order", "order": 2}], "count": 3},
              "formation": f},  # fmt: skip
    )
    assert r.status_code == 422


def test_client_sends_the_team_form(client) -> None:
    api = DesignerClient(http_client=client)
    agents = {"models": [{"kind": "double_integrator", "damping": 0.2}], "count": 5}
    design = api.formation(agents, np.array(W5), topology="line")
    assert design.verification.converges
    assert design.graph.kind == "line"
