"""/v1/studies/link-failures: the designer's study, synchronously, as a job, and on Dask."""

from __future__ import annotations

import time

import numpy as np
import pytest

import designer
from designer.robustness import link_failures
from service.examples import examples_for

EXAMPLE = examples_for("/v1/studies/link-failures")[0].body
PATH = "/v1/studies/link-failures"


def test_answer_is_the_designers_study(client):
    answer = client.post(PATH, json=EXAMPLE)
    assert answer.status_code == 200, answer.text
    body = answer.json()
    design_body = EXAMPLE["design"]["body"]
    agents = design_body["agents"]
    f = np.asarray(design_body["formation"]["re"]) + 1j * np.asarray(design_body["formation"]["im"])
    design = designer.formation(agents["a"], agents["b"], f, topology="star")
    study = link_failures(design, k=2)
    assert body["sets"] == body["total_sets"] == 4 + 6
    assert body["summary"]["counts"] == study.counts()
    assert body["summary"]["counts"]["converges"] == 10
    # an agent cut from the root goes to 0: distance ‖f_cut‖ / ‖f‖ (|f_i| = 1)
    assert body["summary"]["by_size"]["1"]["distance"]["max"] == pytest.approx(1 / np.sqrt(5))
    assert body["worst"][0]["distance"] == pytest.approx(np.sqrt(2 / 5))
    assert len(body["worst"]) == EXAMPLE["worst"]
    assert all(len(pair) == 2 for case in body["worst"] for pair in case["links"])


def test_limits_and_wrong_designs(make_client, client):
    small = make_client(max_study_sets=5)
    too_many = small.post(PATH, json=EXAMPLE)
    assert too_many.status_code == 422 and too_many.json()["code"] == "limit_exceeded"
    sampled = small.post(PATH, json={**EXAMPLE, "sample": 4})
    assert sampled.status_code == 200 and sampled.json()["sets"] == 4
    assert sampled.json()["sampled"] is True
    rigid = {
        "design": {
            "endpoint": "/v1/formations/rigid",
            "body": {
                "agents": EXAMPLE["design"]["body"]["agents"],
                "formation": EXAMPLE["design"]["body"]["formation"],
                "size": 2.0,
            },
        }
    }
    wrong = client.post(PATH, json=rigid)
    assert wrong.status_code == 422 and "Problem 1" in wrong.json()["detail"]
    assert client.post(PATH, json={**EXAMPLE, "k": 4}).status_code == 422


def test_on_a_dask_cluster_same_answer(make_client, client):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        on_dask = make_client(dask_address=cluster.scheduler_address)
        answer = on_dask.post(PATH, json=EXAMPLE)
    assert answer.status_code == 200, answer.text
    assert answer.content == client.post(PATH, json=EXAMPLE).content


@pytest.mark.slow
def test_as_a_job_same_answer_and_progress(make_client, tmp_path):
    c = make_client(data_dir=str(tmp_path))
    sync = c.post(PATH, json=EXAMPLE)
    job = c.post("/v1/jobs", json={"endpoint": PATH, "body": EXAMPLE}).json()
    fractions = []
    deadline = time.monotonic() + 180
    while (status := c.get(f"/v1/jobs/{job['id']}").json())["status"] not in (
        "succeeded",
        "failed",
    ):
        fractions.append(status["progress"]["fraction"])
        assert time.monotonic() < deadline
        time.sleep(0.1)
    assert status["status"] == "succeeded", status
    fractions.append(status["progress"]["fraction"])
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert c.get(f"/v1/jobs/{job['id']}/result").content == sync.content
