"""Designs by id: answers kept with ?keep=true (or a job's), and requests that refer to them."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import designer
from tests.service.helpers import as_binary, decode
from tests.service.test_jobs import SQUARE, _wait


def dense(value):
    """A wire matrix (dense or coo) as a dense array."""
    if isinstance(value, dict) and value.get("format") == "coo":
        data = decode({"re": value["re"], "im": value["im"]})
        return sp.coo_array((data, (value["row"], value["col"])), shape=value["shape"]).toarray()
    return decode(value)


#: the paper's pentagon: five integrators, a star formation (Problem 1)
PENTAGON = {
    "agents": {"a": [0.0] * 5, "b": [1.0] * 5},
    "formation": {
        "re": [1.0, 0.309, -0.809, -0.809, 0.309],
        "im": [0.0, 0.951, 0.588, -0.588, -0.951],
    },
    "topology": "cycle",
}
X0 = {"re": [1.0, 1.0, 1.0, 0.0, -1.0], "im": [1.0, -0.5, 0.0, 1.0, 1.0]}


@pytest.fixture
def kept_client(make_client, tmp_path):
    return make_client(data_dir=str(tmp_path))


def _keep(client, path, body):
    answer = client.post(f"{path}?keep=true", json=body)
    assert answer.status_code == 200, answer.text
    design_id = answer.headers["design-id"]
    assert answer.headers["location"] == f"/v1/designs/{design_id}"
    return design_id, answer


def test_a_kept_answer_is_the_answer_and_is_read_back_with_its_request(kept_client):
    design_id, kept = _keep(kept_client, "/v1/formations", PENTAGON)
    plain = kept_client.post("/v1/formations", json=PENTAGON)
    assert kept.content == plain.content and "design-id" not in plain.headers
    got = kept_client.get(f"/v1/designs/{design_id}")
    assert got.status_code == 200
    doc = got.json()
    assert doc["id"] == design_id and doc["endpoint"] == "/v1/formations"
    assert doc["request"] == PENTAGON and doc["answer"] == plain.json()
    assert kept_client.get(f"/v1/designs/{'0' * 32}").json()["code"] == "not_found"


def test_simulate_by_id_equals_simulate_with_the_body(kept_client):
    design_id, _ = _keep(kept_client, "/v1/formations", PENTAGON)
    grid = {"x0": X0, "t_final": 8.0, "samples": 41}
    with_body = kept_client.post(
        "/v1/simulate", json={"design": {"endpoint": "/v1/formations", "body": PENTAGON}, **grid}
    )
    by_id = kept_client.post("/v1/simulate", json={"design_id": design_id, **grid})
    assert with_body.status_code == by_id.status_code == 200
    assert by_id.content == with_body.content
    # and the trajectory goes where the design says: c f with c = (1ᵀ... ) of the kept answer
    states = by_id.json()["trajectory"]["states"]
    final = np.asarray(states["re"])[-1] + 1j * np.asarray(states["im"])[-1]
    f = np.asarray(PENTAGON["formation"]["re"]) + 1j * np.asarray(PENTAGON["formation"]["im"])
    c = np.vdot(f, final) / np.vdot(f, f)
    assert np.linalg.norm(final - c * f) < 1e-3 * np.linalg.norm(final)


def test_the_study_by_id_equals_the_study_with_the_body(kept_client):
    design_id, _ = _keep(kept_client, "/v1/formations", PENTAGON)
    ref = {"endpoint": "/v1/formations", "body": PENTAGON}
    with_body = kept_client.post("/v1/studies/link-failures", json={"design": ref, "k": 2})
    by_id = kept_client.post("/v1/studies/link-failures", json={"design_id": design_id, "k": 2})
    assert with_body.status_code == 200 and by_id.content == with_body.content


def test_repair_by_id_repairs_the_kept_gain(kept_client):
    design_id, kept = _keep(kept_client, "/v1/formations", PENTAGON)
    by_id = kept_client.post(
        "/v1/repair", json={"design_id": design_id, "forbidden": [{"source": 3, "target": 1}]}
    )
    assert by_id.status_code == 200, by_id.text
    repaired = by_id.json()
    # the kept design's gain is the one repaired
    np.testing.assert_array_equal(dense(repaired["original_gain"]), dense(kept.json()["gain"]))
    gain = dense(repaired["gain"])
    assert gain[1, 3] == 0  # F[target, source] is an exact zero
    # the library, on the design made here, repairs it the same way
    f = decode(PENTAGON["formation"])
    design = designer.formation(np.zeros(5), np.ones(5), f, topology="cycle")
    local = designer.repair(None, None, design, [(3, 1)])
    np.testing.assert_allclose(gain, np.asarray(local.gain), atol=1e-12 * np.abs(gain).max())
    assert repaired["verification"]["converges"] == local.verification.converges


def test_a_job_id_is_a_design_id(kept_client):
    job = kept_client.post("/v1/jobs", json={"endpoint": "/v1/formations", "body": SQUARE}).json()
    final, _ = _wait(kept_client, job["id"])
    assert final["status"] == "succeeded"
    grid = {"x0": [1.0, 0.0, -1.0, 2.0], "t_final": 5.0, "samples": 11}
    ref = {"endpoint": "/v1/formations", "body": SQUARE}
    with_body = kept_client.post("/v1/simulate", json={"design": ref, **grid})
    by_job = kept_client.post("/v1/simulate", json={"design_id": job["id"], **grid})
    assert by_job.status_code == 200 and by_job.content == with_body.content
    doc = kept_client.get(f"/v1/designs/{job['id']}").json()
    assert doc["request"] == SQUARE
    assert doc["answer"] == kept_client.get(f"/v1/jobs/{job['id']}/result").json()


def test_design_and_design_id_errors(kept_client):
    design_id, _ = _keep(kept_client, "/v1/formations", PENTAGON)
    grid = {"x0": X0, "t_final": 1.0}
    ref = {"endpoint": "/v1/formations", "body": PENTAGON}
    both = kept_client.post("/v1/simulate", json={"design": ref, "design_id": design_id, **grid})
    neither = kept_client.post("/v1/simulate", json=grid)
    assert both.status_code == neither.status_code == 422
    assert "design_id" in both.text and "design_id" in neither.text
    bad = kept_client.post("/v1/simulate", json={"design_id": "not-an-id", **grid})
    assert bad.status_code == 422
    predict = {"eigenvalues": [0, -1], "eigenvectors": [[1, 0], [1, 1]]}
    other_id, _ = _keep(kept_client, "/v1/topology/predict", predict)
    not_design = kept_client.post("/v1/simulate", json={"design_id": other_id, **grid})
    assert not_design.status_code == 422 and "/v1/topology/predict" in not_design.text
    mixed = kept_client.post(
        "/v1/repair",
        json={"design_id": design_id, "gain": [[0.0]], "forbidden": [{"source": 0, "target": 1}]},
    )
    assert mixed.status_code == 422 and "gain" in mixed.text


def test_requests_parsed_into_arrays_are_kept_as_they_validate(make_client, tmp_path):
    """Bodies above FORMATION_PROCESS_DECODE_BYTES arrive as numpy arrays (service.decoding):
    kept and submitted requests are written back as JSON that validates the same."""
    n = 300
    rng = np.random.default_rng(5)
    f = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    body = {
        "agents": {"a": [0.0] * n, "b": as_binary(np.ones(n), "float64")},
        "formation": as_binary(f),
        "topology": "star",
    }
    packed = make_client(data_dir=str(tmp_path), process_decode_bytes=100)
    design_id, kept = _keep(packed, "/v1/formations", body)
    stored = packed.get(f"/v1/designs/{design_id}").json()["request"]
    np.testing.assert_array_equal(decode(stored["formation"]), f)
    assert stored["agents"]["a"] == [0.0] * n
    grid = {"x0": as_binary(f), "t_final": 2.0, "samples": 5}
    ref = {"endpoint": "/v1/formations", "body": body}
    by_id = packed.post("/v1/simulate", json={"design_id": design_id, **grid})
    with_body = packed.post("/v1/simulate", json={"design": ref, **grid})
    assert by_id.status_code == 200 and by_id.content == with_body.content
    job = packed.post("/v1/jobs", json={"endpoint": "/v1/formations", "body": body}).json()
    final, _ = _wait(packed, job["id"])
    assert final["status"] == "succeeded", final
    assert packed.get(f"/v1/jobs/{job['id']}/result").content == kept.content
