"""/v1/jobs in process: a job's answer is the synchronous one; progress, cancel, limits."""

from __future__ import annotations

import os
import time

import pytest

from scripts.fault import convex_repair_body

SQUARE = {"agents": {"a": [0, 0, 0, 0], "b": [1, 1, 1, 1]}, "formation": [1, 2, 3, 4]}


def _wait(client, job_id, until=("succeeded", "failed", "cancelled"), timeout=180.0):
    seen = []
    deadline = time.monotonic() + timeout
    while True:
        status = client.get(f"/v1/jobs/{job_id}").json()
        seen.append(status)
        if status["status"] in until:
            return status, seen
        assert time.monotonic() < deadline, f"job still {status['status']} after {timeout} s"
        time.sleep(0.1)


@pytest.fixture
def jobs_client(make_client, tmp_path):
    return make_client(data_dir=str(tmp_path))


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie (exited, not yet reaped) is gone too
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.slow
def test_job_answer_is_the_synchronous_answer_and_progress_reaches_one(jobs_client):
    sync = jobs_client.post("/v1/formations", json=SQUARE)
    assert sync.status_code == 200
    submitted = jobs_client.post("/v1/jobs", json={"endpoint": "/v1/formations", "body": SQUARE})
    assert submitted.status_code == 202
    job = submitted.json()
    assert submitted.headers["location"] == f"/v1/jobs/{job['id']}"
    assert job["status"] == "queued" and job["links"]["result"] == f"/v1/jobs/{job['id']}/result"
    final, seen = _wait(jobs_client, job["id"])
    assert final["status"] == "succeeded", final
    fractions = [s["progress"]["fraction"] for s in seen]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert final["elapsed_seconds"] > 0 and final["finished_at"] >= final["started_at"]
    result = jobs_client.get(f"/v1/jobs/{job['id']}/result")
    assert result.status_code == 200 and result.content == sync.content
    assert final["result_bytes"] == len(sync.content)
    listed = jobs_client.get("/v1/jobs").json()
    assert [j["id"] for j in listed["jobs"]] == [job["id"]] and listed["next"] is None


@pytest.mark.slow
def test_failed_job_gives_the_endpoints_problem(jobs_client):
    bad = {**SQUARE, "formation": [1, 2, 3]}  # wrong length: the endpoint's own 422
    sync = jobs_client.post("/v1/formations", json=bad)
    job = jobs_client.post("/v1/jobs", json={"endpoint": "/v1/formations", "body": bad}).json()
    final, _ = _wait(jobs_client, job["id"])
    assert final["status"] == "failed" and final["error"]["status"] == 422
    result = jobs_client.get(f"/v1/jobs/{job['id']}/result")
    assert result.status_code == sync.status_code == 422
    assert result.content == sync.content


def test_submission_errors_and_idempotency(jobs_client):
    unknown = jobs_client.post("/v1/jobs", json={"endpoint": "/v1/nope", "body": {}})
    assert unknown.status_code == 422 and "/v1/formations" in unknown.json()["endpoints"]
    assert "/v1/jobs" not in unknown.json()["endpoints"]
    assert jobs_client.post("/v1/jobs", json={"endpoint": "/v1/formations"}).status_code == 422
    assert jobs_client.get("/v1/jobs/0123").status_code == 404
    submit = {"endpoint": "/v1/formations", "body": SQUARE}
    first = jobs_client.post("/v1/jobs", json=submit, headers={"Idempotency-Key": "abc"})
    again = jobs_client.post("/v1/jobs", json=submit, headers={"Idempotency-Key": "abc"})
    assert first.status_code == again.status_code == 202
    assert first.json()["id"] == again.json()["id"]
    assert again.headers["idempotent-replayed"] == "true"
    other = jobs_client.post(
        "/v1/jobs",
        json={"endpoint": "/v1/formations", "body": {**SQUARE, "formation": [4, 3, 2, 1]}},
        headers={"Idempotency-Key": "abc"},
    )
    assert other.status_code == 409 and other.json()["code"] == "idempotency_conflict"
    assert len(jobs_client.get("/v1/jobs").json()["jobs"]) == 1
    # paging
    for _ in range(2):
        jobs_client.post("/v1/jobs", json=submit)
    page = jobs_client.get("/v1/jobs", params={"limit": 2}).json()
    assert len(page["jobs"]) == 2 and page["next"]
    rest = jobs_client.get(page["next"]).json()
    assert len(rest["jobs"]) == 1 and rest["next"] is None
    ids = [j["id"] for j in page["jobs"] + rest["jobs"]]
    assert len(set(ids)) == 3


def _running_pid(client, job_id, timeout=120.0) -> int:
    deadline = time.monotonic() + timeout
    while True:
        status = client.get(f"/v1/jobs/{job_id}").json()
        if status["progress"]["stage"] == "running" and "pid" in status["progress"]["message"]:
            return int(status["progress"]["message"].rsplit(" ", 1)[-1])
        assert status["status"] in ("queued", "running"), status
        assert time.monotonic() < deadline, "the job's worker did not start"
        time.sleep(0.1)


@pytest.mark.slow
def test_cancel_stops_the_worker(jobs_client):
    long = {"endpoint": "/v1/repair", "body": convex_repair_body(30)}
    job = jobs_client.post("/v1/jobs", json=long).json()
    queued = jobs_client.post("/v1/jobs", json=long).json()  # one worker: this one waits
    assert jobs_client.delete(f"/v1/jobs/{queued['id']}").json()["status"] == "cancelled"
    pid = _running_pid(jobs_client, job["id"])
    assert _pid_alive(pid)
    assert jobs_client.delete(f"/v1/jobs/{job['id']}").status_code == 202
    final, _ = _wait(jobs_client, job["id"], timeout=30)
    assert final["status"] == "cancelled"
    deadline = time.monotonic() + 10
    while _pid_alive(pid):
        assert time.monotonic() < deadline, "the cancelled job's worker is still running"
        time.sleep(0.1)
    result = jobs_client.get(f"/v1/jobs/{job['id']}/result")
    assert result.status_code == 409 and result.json()["code"] == "job_cancelled"


@pytest.mark.slow
def test_time_limit_stops_the_worker(make_client, tmp_path):
    client = make_client(data_dir=str(tmp_path), job_time_limit=3.0)
    job = client.post("/v1/jobs", json={"endpoint": "/v1/repair", "body": convex_repair_body(30)})
    job_id = job.json()["id"]
    runner = client.app.state.jobs.runner
    deadline = time.monotonic() + 30
    while job_id not in runner.running:  # the worker process given the job
        assert time.monotonic() < deadline
        time.sleep(0.05)
    pid = runner.running[job_id].process.pid
    final, _ = _wait(client, job_id, timeout=60)
    assert final["status"] == "failed" and final["error"]["code"] == "job_time_limit"
    assert not _pid_alive(pid)
    result = client.get(f"/v1/jobs/{job_id}/result")
    assert result.status_code == 504 and result.json()["code"] == "job_time_limit"


@pytest.mark.slow
def test_large_synchronous_requests_are_answered_in_a_worker(make_client, tmp_path):
    """FORMATION_WORKER_AGENTS: a request designing that many agents is made by a job worker;
    the answer (and an error) is the one the server would give itself."""
    plain = make_client(data_dir=str(tmp_path / "plain"))
    offloading = make_client(data_dir=str(tmp_path / "jobs"), worker_agents=4)
    here = plain.post("/v1/formations", json=SQUARE)
    there = offloading.post("/v1/formations", json=SQUARE)
    assert there.status_code == here.status_code == 200
    assert there.content == here.content
    job_id = there.headers["formation-job"]
    job = offloading.get(f"/v1/jobs/{job_id}").json()
    assert job["status"] == "succeeded" and job["endpoint"] == "/v1/formations"
    assert there.headers["design-id"] == job_id  # and it is a kept design
    small = {"agents": {"a": [0, 0, 0], "b": [1, 1, 1]}, "formation": [1, 2, 3]}
    answered_here = offloading.post("/v1/formations", json=small)
    assert answered_here.status_code == 200 and "formation-job" not in answered_here.headers
    bad = {**SQUARE, "formation": {"re": [0, 0, 0, 0], "im": [0, 0, 0, 0]}}
    refused_here = plain.post("/v1/formations", json=bad)
    refused_there = offloading.post("/v1/formations", json=bad)
    assert refused_there.status_code == refused_here.status_code == 422
    assert refused_there.content == refused_here.content
