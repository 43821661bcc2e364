"""``make load``: a bounded load run against uvicorn with 2 workers (issue 8, item 3).

One ``httpx.AsyncClient`` (HTTP/1.1, loopback only) drives three fixed-length
phases against ``uvicorn service.main:app --workers 2`` on 127.0.0.1:

1. ``/health`` alone, ``--concurrency`` requests in flight: the baseline;
2. small designs alone (the paper's n = 4…10 examples on five endpoints),
   same concurrency: both saturate the server, so their throughputs compare
   capacities;
3. small designs at ``--mixed-concurrency`` (below saturation, so that
   their latency shows the interference, not a queue) while one more client
   keeps a large design in flight at all times, alternating n = 1000 dense
   (``/v1/assign``) and n = 10⁵ hierarchical (``/v1/hierarchical``), both
   sent and answered in the binary base64 form.

Before the phases, each request kind is sent 40 times one after the other and
the workers' CPU time (from ``/proc``) per request is reported: what a
request costs the server, apart from the client and the queue.

Bodies are serialised once, before the clock starts.  Every answer must be
200; one answer of each large kind is checked afterwards (off the clock):
the dense gain satisfies ``(A + B F) V = V Λ`` and the hierarchical design
says it converges on its own closed loop.

Reported per endpoint and phase: requests, throughput, p50/p95/p99 latency.
The issue's targets (small designs ≥ 50 % of ``/health``'s throughput; p99
of small designs < 100 ms while large ones run) are reported as met or
missed; the exit status is non-zero on any error (and on a missed target with
``--strict``).  The machine is shared with other work: figures are noisy.

    python -m scripts.load [--seconds 8] [--concurrency 8] [--mixed-concurrency 4]
"""

from __future__ import annotations

import argparse
import asyncio
import base64
import os
import platform
import sys
import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import orjson

from scripts.server import ROOT, LiveServer, write_result
from service.examples import EXAMPLES

#: the small designs: (label, endpoint, example) — n = 4 to 10, no convex solve
SMALL = (
    ("assign square (n=4)", "/v1/assign", "square"),
    ("assign pentagon (n=5)", "/v1/assign", "pentagon"),
    ("formation star (n=5)", "/v1/formations", "pentagon_star"),
    ("formation custom (n=5)", "/v1/formations", "pentagon_formation"),
    ("rigid (n=5)", "/v1/formations/rigid", "rigid_pentagon"),
    ("hierarchical (n=10)", "/v1/hierarchical", "hierarchical_decagon"),
    ("predict (n=4)", "/v1/topology/predict", "predict_square"),
)
HEADERS = {"content-type": "application/json"}


def _binary(arr: np.ndarray, dtype: str) -> dict[str, Any]:
    np_dtype = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}[dtype]
    data = np.ascontiguousarray(arr, dtype=np_dtype)
    return {"dtype": dtype, "shape": list(data.shape), "base64": base64.b64encode(data).decode()}


def _decode(value: dict[str, Any]) -> np.ndarray:
    dtype = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}[value["dtype"]]
    raw = base64.b64decode(value["base64"])
    return np.frombuffer(raw, dtype=dtype).reshape(value["shape"])


def _coo_diagonal(values: np.ndarray) -> dict[str, Any]:
    n = values.size
    idx = np.arange(n, dtype=np.int64)
    return {
        "format": "coo",
        "shape": [n, n],
        "row": _binary(idx, "int64"),
        "col": _binary(idx, "int64"),
        "re": _binary(values, "float64"),
    }


@dataclass
class Large:
    """A large request, its body, and what checks its answer."""

    label: str
    endpoint: str
    body: bytes
    inputs: dict[str, np.ndarray] = field(default_factory=dict)


def large_requests(seed: int = 11) -> list[Large]:
    rng = np.random.default_rng(seed)
    n = 1000
    a = rng.uniform(-1.0, 1.0, n)
    # eigenvectors: identity plus a random upper band (well conditioned, all achievable for
    # B = I), eigenvalues −1 … −2: a dense n = 1000 assignment with a banded closed loop
    V = np.eye(n, dtype=complex)
    for k in range(1, 4):
        V += np.diag(0.3 * (rng.standard_normal(n - k) + 1j * rng.standard_normal(n - k)), k)
    lam = -1.0 - np.arange(n) / n
    dense = {
        "A": _coo_diagonal(a),
        "B": _coo_diagonal(np.ones(n)),
        "eigenvalues": _binary(lam, "float64"),
        "eigenvectors": _binary(V, "complex128"),
        "encoding": "base64",
    }
    m = 100_000
    angles = 2 * np.pi * np.arange(m) / m
    hier = {
        "agents": {"a": _binary(rng.uniform(-1, 1, m), "float64"),
                   "b": _binary(rng.uniform(0.5, 2.0, m), "float64")},
        "formation": _binary(np.exp(1j * angles) * (1 + 0.1 * np.cos(7 * angles)), "complex128"),
        "encoding": "base64",
    }  # fmt: skip
    return [
        Large(
            "assign dense (n=1000)", "/v1/assign", orjson.dumps(dense), {"a": a, "V": V, "lam": lam}
        ),
        Large("hierarchical (n=100000)", "/v1/hierarchical", orjson.dumps(hier)),
    ]


def check_large(item: Large, answer: bytes) -> str:
    """An independent check of one large answer ('' when it holds)."""
    data = orjson.loads(answer)
    if item.endpoint == "/v1/assign":
        F = _decode(data["gain"])
        a, V, lam = item.inputs["a"], item.inputs["V"], item.inputs["lam"]
        residual = np.linalg.norm((np.diag(a) + F) @ V - V * lam) / np.linalg.norm(V)
        return "" if residual < 1e-8 else f"dense residual {residual:.2e}"
    verification = data["verification"]
    shape = data["closed_loop"]["shape"]
    if shape != [100_000, 100_000] or verification.get("converges") is not True:
        return f"hierarchical: shape {shape}, converges {verification.get('converges')}"
    return ""


@dataclass
class Stats:
    latencies: dict[tuple[str, str], list[float]] = field(default_factory=lambda: defaultdict(list))
    errors: list[str] = field(default_factory=list)
    durations: dict[str, float] = field(default_factory=dict)
    kept: dict[str, bytes] = field(default_factory=dict)


async def _loop(
    client: httpx.AsyncClient,
    requests: list[tuple[str, str, bytes | None]],
    phase: str,
    stop: float,
    stats: Stats,
    offset: int,
    keep: bool = False,
) -> None:
    i = offset
    while time.perf_counter() < stop:
        label, endpoint, body = requests[i % len(requests)]
        i += 1
        start = time.perf_counter()
        try:
            if body is None:
                r = await client.get(endpoint)
            else:
                r = await client.post(endpoint, content=body, headers=HEADERS)
            content = r.content
        except httpx.HTTPError as err:
            stats.errors.append(f"{phase} {label}: {type(err).__name__} {err}")
            continue
        elapsed = time.perf_counter() - start
        if r.status_code != 200:
            stats.errors.append(f"{phase} {label}: {r.status_code} {content[:200]!r}")
            continue
        stats.latencies[(phase, label)].append(elapsed)
        if keep and label not in stats.kept:
            stats.kept[label] = content


async def drive(
    base_url: str, seconds: float, concurrency: int, mixed: int, larges: list[Large]
) -> Stats:
    health = [("GET /health", "/health", None)]
    small = []
    for label, endpoint, name in SMALL:
        example = next(e for e in EXAMPLES if e.name == name)
        assert example.endpoint == endpoint, (name, example.endpoint)
        body = {k: v for k, v in example.body.items() if k not in ("simulate", "render")}
        small.append((label, endpoint, orjson.dumps(body)))
    large = [(item.label, item.endpoint, item.body) for item in larges]
    stats = Stats()
    limits = httpx.Limits(
        max_connections=concurrency + 2, max_keepalive_connections=concurrency + 2
    )
    timeout = httpx.Timeout(300.0)
    async with httpx.AsyncClient(base_url=base_url, limits=limits, timeout=timeout) as client:
        warm = time.perf_counter() + 2.0  # connections, imports, first designs
        await asyncio.gather(*(_loop(client, health + small, "warm-up", warm, Stats(), k)
                               for k in range(concurrency)))  # fmt: skip
        for phase, requests, extra in (
            ("health", health, False),
            ("small", small, False),
            ("small + large", small, True),
        ):
            begin = time.perf_counter()
            stop = begin + (2 * seconds if extra else seconds)
            clients = mixed if extra else concurrency
            tasks = [_loop(client, requests, phase, stop, stats, k) for k in range(clients)]
            if extra:
                tasks.append(_loop(client, large, phase, stop, stats, 0, keep=True))
            await asyncio.gather(*tasks)
            stats.durations[phase] = stop - begin  # nominal: no new request after stop
    return stats


def _cpu_seconds(pids: list[int]) -> float:
    total = 0.0
    for pid in pids:
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    return total


def server_cpu(base_url: str, workers: list[int], repeat: int = 40) -> dict[str, float]:
    """Milliseconds of worker CPU per request of each small kind (sequential, one client)."""
    out: dict[str, float] = {}
    kinds = [("GET /health", "/health", None)]
    for label, endpoint, name in SMALL:
        example = next(e for e in EXAMPLES if e.name == name)
        body = {k: v for k, v in example.body.items() if k not in ("simulate", "render")}
        kinds.append((label, endpoint, orjson.dumps(body)))
    with httpx.Client(base_url=base_url, timeout=60) as client:
        for label, endpoint, body in kinds:

            def call(endpoint: str = endpoint, body: bytes | None = body) -> None:
                r = (
                    client.get(endpoint)
                    if body is None
                    else client.post(endpoint, content=body, headers=HEADERS)
                )
                r.raise_for_status()

            call()
            before = _cpu_seconds(workers)
            for _ in range(repeat):
                call()
            out[label] = 1e3 * (_cpu_seconds(workers) - before) / repeat
    return out


def _ms(values: np.ndarray, q: float) -> str:
    return f"{1e3 * float(np.percentile(values, q)):.1f}"


def report(
    stats: Stats, args: argparse.Namespace, problems: list[str], cpu: dict[str, float]
) -> tuple[str, list[str]]:
    lines = [
        "## Load (`make load`)",
        "",
        f"uvicorn with 2 workers on 127.0.0.1, one httpx.AsyncClient on the same machine "
        f"({platform.machine()}, {os.cpu_count()} cores, shared with other work: load average "
        f"{os.getloadavg()[0]:.1f} at the end); {args.concurrency} requests in flight in the first "
        f"two phases, {args.mixed_concurrency} small ones and a large one in the third; phases of "
        f"{args.seconds:g} s, {args.seconds:g} s and {2 * args.seconds:g} s.",
        "",
        "| phase | endpoint | requests | throughput (1/s) | p50 (ms) | p95 (ms) | p99 (ms) |",
        "|---|---|---|---|---|---|---|",
    ]
    totals: dict[str, int] = defaultdict(int)
    small_lat: dict[str, list[float]] = defaultdict(list)
    for (phase, label), values in sorted(stats.latencies.items(), key=lambda kv: kv[0]):
        arr = np.asarray(values)
        rate = arr.size / stats.durations[phase]
        lines.append(
            f"| {phase} | {label} | {arr.size} | {rate:.1f} | {_ms(arr, 50)} | {_ms(arr, 95)} "
            f"| {_ms(arr, 99)} |"
        )
        totals[phase] += arr.size
        if not label.startswith(("GET", "assign dense", "hierarchical (n=100000)")):
            small_lat[phase] += values
    for phase in ("small", "small + large"):
        arr = np.asarray(small_lat[phase] or [np.nan])
        lines.append(
            f"| {phase} | **all small designs** | {arr.size} | "
            f"{len(small_lat[phase]) / stats.durations[phase]:.1f} | {_ms(arr, 50)} | "
            f"{_ms(arr, 95)} | {_ms(arr, 99)} |"
        )
    health_rate = totals["health"] / stats.durations["health"]
    small_rate = len(small_lat["small"]) / stats.durations["small"]
    ratio = small_rate / health_rate if health_rate else 0.0
    loaded = np.asarray(small_lat["small + large"] or [np.inf])
    p99 = 1e3 * float(np.percentile(loaded, 99))
    larges = sum(len(v) for (p, lbl), v in stats.latencies.items() if p == "small + large"
                 and lbl.startswith(("assign dense", "hierarchical (n=100000)")))  # fmt: skip
    missed = []
    lines += ["", "| target | measured | |", "|---|---|---|"]
    for name, ok, value in (
        ("small designs ≥ 50 % of /health's throughput", ratio >= 0.5, f"{100 * ratio:.0f} %"),
        ("p99 of small designs < 100 ms while large ones run", p99 < 100.0, f"{p99:.1f} ms"),
        ("large designs completed during the mixed phase", larges > 0, f"{larges}"),
        ("no errors", not stats.errors and not problems, f"{len(stats.errors) + len(problems)}"),
    ):
        lines.append(f"| {name} | {value} | {'met' if ok else '**missed**'} |")
        if not ok:
            missed.append(name)
    lines += [
        "",
        "Server CPU per request (both workers, requests sent one at a time; the clock ticks "
        "every 10 ms, so ±0.3 ms): "
        + ", ".join(f"{label} {ms:.1f} ms" for label, ms in cpu.items())
        + ".",
    ]
    if stats.errors or problems:
        lines += ["", "Errors:", ""] + [f"- {e}" for e in (stats.errors + problems)[:20]]
    return "\n".join(lines) + "\n", missed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=8.0, help="length of phases 1 and 2")
    parser.add_argument("--concurrency", type=int, default=8)
    parser.add_argument("--mixed-concurrency", type=int, default=4)
    parser.add_argument("--strict", action="store_true", help="also fail on a missed target")
    args = parser.parse_args(argv)
    larges = large_requests()
    with LiveServer(workers=2) as server:
        cpu = server_cpu(server.base_url, server.worker_pids())
        stats = asyncio.run(
            drive(server.base_url, args.seconds, args.concurrency, args.mixed_concurrency, larges)
        )
    problems = []
    for item in larges:
        if item.label not in stats.kept:
            continue
        message = check_large(item, stats.kept[item.label])
        if message:
            problems.append(f"{item.label}: wrong answer: {message}")
    text, missed = report(stats, args, problems, cpu)
    print(text)
    path = write_result("load", text)
    print(f"written to {path.relative_to(ROOT)}")
    if stats.errors or problems:
        return 1
    if missed and args.strict:
        return 1
    if missed:
        print("targets missed: " + "; ".join(missed) + " (not an error without --strict)",
              file=sys.stderr)  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
