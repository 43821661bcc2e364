"""A real uvicorn killed with SIGKILL mid-job: after a restart the job is re-run (or failed),
never left running, and every finished result is intact."""

from __future__ import annotations

import os
import signal
import time

import httpx
import pytest

from scripts.fault import convex_repair_body
from scripts.server import LiveServer, alive

pytestmark = [pytest.mark.live, pytest.mark.slow]

SQUARE = {"agents": {"a": [0, 0, 0, 0], "b": [1, 1, 1, 1]}, "formation": [1, 2, 3, 4]}


def _untimed(value):
    if isinstance(value, dict):
        return {k: _untimed(v) for k, v in value.items() if not k.endswith("_time")}
    if isinstance(value, list):
        return [_untimed(v) for v in value]
    return value


def _status(base: str, job_id: str) -> dict:
    return httpx.get(f"{base}/v1/jobs/{job_id}", timeout=30).json()


def _wait(base, job_id, pred, timeout=180.0) -> dict:
    deadline = time.monotonic() + timeout
    while True:
        status = _status(base, job_id)
        if pred(status):
            return status
        assert time.monotonic() < deadline, status
        time.sleep(0.2)


def test_sigkill_mid_job_then_restart(tmp_path):
    env = {"FORMATION_DATA_DIR": str(tmp_path), "FORMATION_JOB_STALE_AFTER": "3"}
    slow = {"endpoint": "/v1/repair", "body": convex_repair_body(24)}
    with LiveServer(env=env) as first:
        base = first.base_url
        small = httpx.post(
            f"{base}/v1/jobs", json={"endpoint": "/v1/formations", "body": SQUARE}, timeout=30
        ).json()
        _wait(base, small["id"], lambda s: s["status"] == "succeeded")
        kept = httpx.get(f"{base}/v1/jobs/{small['id']}/result", timeout=30).content
        job = httpx.post(f"{base}/v1/jobs", json=slow, timeout=30).json()
        running = _wait(base, job["id"], lambda s: "pid" in s["progress"]["message"])
        worker = int(running["progress"]["message"].rsplit(" ", 1)[-1])
        assert running["status"] == "running" and alive(worker)
        os.kill(first.pid, signal.SIGKILL)
        first.process.wait(timeout=30)
        # the orphaned worker notices its server is gone and stops
        deadline = time.monotonic() + 15
        while alive(worker):
            assert time.monotonic() < deadline, "the job's worker outlived its server"
            time.sleep(0.2)
    with LiveServer(env=env) as second:
        base = second.base_url
        final = _wait(
            base, job["id"], lambda s: s["status"] in ("succeeded", "failed"), timeout=240
        )
        assert final["attempts"] == 2
        if final["status"] == "succeeded":
            sync = httpx.post(f"{base}/v1/repair", json=slow["body"], timeout=240)
            result = httpx.get(f"{base}/v1/jobs/{job['id']}/result", timeout=30)
            assert result.status_code == sync.status_code == 200
            # the same answer; only the solver's own timings differ from run to run
            assert _untimed(result.json()) == _untimed(sync.json())
        else:
            assert final["error"]["code"] == "worker_lost"
        assert httpx.get(f"{base}/v1/jobs/{small['id']}/result", timeout=30).content == kept
        assert _status(base, small["id"])["status"] == "succeeded"


def test_the_store_under_several_uvicorn_workers(tmp_path):
    """Two uvicorn workers share the SQLite store: concurrent submits (half of them retries
    of the same Idempotency-Key) make one job per key, and every job runs once."""
    from concurrent.futures import ThreadPoolExecutor

    env = {"FORMATION_DATA_DIR": str(tmp_path)}
    bodies = [{**SQUARE, "formation": [1, 2, 3, 4 + k]} for k in range(4)]
    with LiveServer(env=env, workers=2) as server:
        base = server.base_url

        def submit(i: int) -> str:
            body = {"endpoint": "/v1/formations", "body": bodies[i % 4]}
            headers = {"Idempotency-Key": f"key-{i % 4}"}
            r = httpx.post(f"{base}/v1/jobs", json=body, headers=headers, timeout=60)
            assert r.status_code == 202, r.text
            return r.json()["id"]

        with ThreadPoolExecutor(8) as pool:
            ids = list(pool.map(submit, range(16)))
        by_key = {i % 4: set() for i in range(16)}
        for i, job_id in enumerate(ids):
            by_key[i % 4].add(job_id)
        assert all(len(v) == 1 for v in by_key.values())  # one job per key
        finals = [
            _wait(base, next(iter(v)), lambda s: s["status"] == "succeeded", timeout=240)
            for v in by_key.values()
        ]
        assert all(f["attempts"] == 1 for f in finals)  # each ran once
        listed = httpx.get(f"{base}/v1/jobs", params={"limit": 50}, timeout=30).json()
        assert len(listed["jobs"]) == 4
        for k, v in by_key.items():
            sync = httpx.post(f"{base}/v1/formations", json=bodies[k], timeout=60).content
            result = httpx.get(f"{base}/v1/jobs/{next(iter(v))}/result", timeout=30).content
            assert result == sync
