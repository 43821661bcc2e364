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
