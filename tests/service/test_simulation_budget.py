"""The work bound of a simulation (review S1-1): a request whose expm_multiply run would take
minutes is refused at once with 422, before it runs.

Refusals are bounded by a client-side timeout (a thread joined with a limit), never by a
duration assert.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np

from designer import hierarchical
from designer.trajectory_solutions import expm_work
from service.examples import EXAMPLES
from service.settings import Settings

#: the client gives up after this long; the unbounded request ran 460 s on this machine
CLIENT_TIMEOUT = 120.0


def _decagon(**changes: Any) -> dict[str, Any]:
    body = next(e for e in EXAMPLES if e.name == "hierarchical_decagon").body
    return {**body, **changes}


def _post(client, path: str, body: dict[str, Any]):
    """POST from a daemon thread joined with CLIENT_TIMEOUT (the test fails, not hangs)."""
    out: dict[str, Any] = {}

    def run() -> None:
        out["response"] = client.post(path, json=body)

    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    worker.join(CLIENT_TIMEOUT)
    assert not worker.is_alive(), f"no answer within the client timeout of {CLIENT_TIMEOUT} s"
    return out["response"]


def _x0() -> dict[str, list[float]]:
    return {"re": [float(k) for k in range(10)], "im": [0.0] * 10}


def test_the_460_second_simulation_is_refused_before_it_runs(client):
    body = _decagon(margin=1e3, simulate={"x0": _x0(), "t_final": 1000.0, "samples": 201})
    r = _post(client, "/v1/hierarchical", body)
    assert r.status_code == 422, r.text
    problem = r.json()
    assert problem["code"] == "invalid_input"
    assert "max_work" in problem["detail"] and "Shorten the horizon (t_final)" in problem["detail"]
    # the estimate the service refused on is the designer's, above the service's setting
    a, b = np.asarray(body["agents"]["a"]), np.asarray(body["agents"]["b"])
    f = np.asarray(body["formation"]["re"]) + 1j * np.asarray(body["formation"]["im"])
    design = hierarchical(a, b, f, groups=body["groups"], margin=1e3)
    _, work = expm_work(design.closed_loop, np.linspace(0.0, 1000.0, 201))
    assert work > Settings().max_simulation_work


def test_the_work_setting_is_what_the_service_applies(make_client):
    """The paper's decagon to t = 20 fits the default; a budget below its estimate refuses it."""
    body = _decagon(simulate={"x0": _x0(), "t_final": 20.0, "samples": 201})
    a, b = np.asarray(body["agents"]["a"]), np.asarray(body["agents"]["b"])
    f = np.asarray(body["formation"]["re"]) + 1j * np.asarray(body["formation"]["im"])
    design = hierarchical(a, b, f, groups=body["groups"])
    _, work = expm_work(design.closed_loop, np.linspace(0.0, 20.0, 201))
    ok = _post(make_client(), "/v1/hierarchical", body)
    assert ok.status_code == 200, ok.text
    assert ok.json()["trajectory"]["method"] == "expm_multiply"
    refused = _post(make_client(max_simulation_work=work / 2), "/v1/hierarchical", body)
    assert refused.status_code == 422, refused.text
    assert "max_work" in refused.json()["detail"]
