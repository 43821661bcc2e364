"""Server memory after large requests: synchronous, and as jobs in recycled worker processes.

Starts a real uvicorn (one worker) three times on 127.0.0.1.  The first run answers ``COUNT``
large star designs synchronously in the server, the second synchronously with
``FORMATION_WORKER_AGENTS`` below their size (each made in a job worker), the third runs them
as jobs (each in a worker process that ends with its job).  The server's resident memory is
read from /proc before and after; the last two must stay within ``BOUND_MB`` of their idle
size.  Prints a Markdown
table (also written to scripts/results/jobs_memory.md) and exits non-zero when the bound is
missed.

``python -m scripts.jobs_memory [agents] [count]`` (defaults 100000 and 20).
"""

from __future__ import annotations

import sys
import tempfile
import time

import httpx
import numpy as np

from scripts.fault import resident_mb
from scripts.server import LiveServer, binary, write_result

#: the jobs run's server may grow by at most this much over its idle size
BOUND_MB = 100.0


def star_body(n: int) -> dict:
    f = np.exp(2j * np.pi * np.arange(n) / n) * (1 + 0.2 * np.cos(np.arange(n)))
    return {
        "agents": {"a": binary(np.zeros(n)), "b": binary(np.ones(n))},
        "formation": binary(f),
        "topology": "star",
    }


def _settle(pid: int) -> float:
    time.sleep(2.0)
    return resident_mb(pid)


def synchronous(
    body: dict, count: int, worker_agents: int | None = None
) -> tuple[float, float, float, float]:
    """Synchronous requests; with ``worker_agents`` (FORMATION_WORKER_AGENTS) the large ones
    are made in job workers."""
    env = {} if worker_agents is None else {"FORMATION_WORKER_AGENTS": str(worker_agents)}
    with (
        tempfile.TemporaryDirectory() as data,
        LiveServer(env={"FORMATION_DATA_DIR": data, **env}) as server,
    ):
        if worker_agents is not None:  # the first request starts the runner and its spare
            small = {"agents": {"a": [0, 0, 0], "b": [1, 1, 1]}, "formation": [1, 2, 3]}
            httpx.post(f"{server.base_url}/v1/jobs", json={"endpoint": "/v1/formations",
                       "body": small}).raise_for_status()  # fmt: skip
            time.sleep(5.0)
        idle = _settle(server.pid)
        start = time.monotonic()
        peak = idle
        for _ in range(count):
            r = httpx.post(f"{server.base_url}/v1/formations", json=body, timeout=600)
            r.raise_for_status()
            assert (worker_agents is None) == ("formation-job" not in r.headers)
            peak = max(peak, resident_mb(server.pid))
        return idle, _settle(server.pid), peak, time.monotonic() - start


def as_jobs(body: dict, count: int) -> tuple[float, float, float, float]:
    with (
        tempfile.TemporaryDirectory() as data,
        LiveServer(env={"FORMATION_DATA_DIR": data}) as server,
    ):
        base = server.base_url
        # the first (small) job opens the store and starts the runner and its spare worker
        first = httpx.post(
            f"{base}/v1/jobs",
            json={
                "endpoint": "/v1/formations",
                "body": {"agents": {"a": [0, 0, 0], "b": [1, 1, 1]}, "formation": [1, 2, 3]},
            },
        ).json()
        _wait(base, first["id"])
        idle = _settle(server.pid)
        start = time.monotonic()
        peak = idle
        for _ in range(count):
            job = httpx.post(
                f"{base}/v1/jobs", json={"endpoint": "/v1/formations", "body": body}, timeout=600
            ).json()
            _wait(base, job["id"])
            r = httpx.get(f"{base}/v1/jobs/{job['id']}/result", timeout=600)
            r.raise_for_status()
            peak = max(peak, resident_mb(server.pid))
        return idle, _settle(server.pid), peak, time.monotonic() - start


def _wait(base: str, job_id: str) -> None:
    while True:
        status = httpx.get(f"{base}/v1/jobs/{job_id}", timeout=60).json()
        if status["status"] == "succeeded":
            return
        if status["status"] in ("failed", "cancelled"):
            raise RuntimeError(f"job {job_id} {status['status']}: {status['error']}")
        time.sleep(0.2)


def main(argv: list[str]) -> int:
    n = int(argv[0]) if argv else 100_000
    count = int(argv[1]) if len(argv) > 1 else 20
    body = star_body(n)
    s_idle, s_after, s_peak, s_time = synchronous(body, count)
    w_idle, w_after, w_peak, w_time = synchronous(body, count, worker_agents=n // 2)
    j_idle, j_after, j_peak, j_time = as_jobs(body, count)
    ok = j_after - j_idle <= BOUND_MB and w_after - w_idle <= BOUND_MB
    table = "\n".join(
        [
            f"Server resident memory, {count} star designs of {n} agents one after another "
            f"(bound for jobs and worker-made requests: {BOUND_MB:.0f} MB over idle).",
            "",
            "| path | idle (MB) | after (MB) | growth (MB) | peak during (MB) | wall (s) |",
            "|---|---|---|---|---|---|",
            f"| synchronous | {s_idle:.0f} | {s_after:.0f} | {s_after - s_idle:+.0f} | "
            f"{s_peak:.0f} | {s_time:.1f} |",
            f"| synchronous, FORMATION_WORKER_AGENTS={n // 2} | {w_idle:.0f} | {w_after:.0f} | "
            f"{w_after - w_idle:+.0f} | {w_peak:.0f} | {w_time:.1f} |",
            f"| jobs (a worker process per job) | {j_idle:.0f} | {j_after:.0f} | "
            f"{j_after - j_idle:+.0f} | {j_peak:.0f} | {j_time:.1f} |",
            "",
            f"jobs and worker-made requests within the bound: {'yes' if ok else 'NO'}",
        ]
    )
    print(table)
    write_result("jobs_memory", table + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
