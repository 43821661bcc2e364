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
200; one answer of each large kind is checked afterwards (off the clock),
from the request's own numbers: the dense gain satisfies ``(A + B F) V = V Λ``;
for the hierarchical design, the returned gain gives the returned closed loop
(``M = A + B F``), ``M f = 0``, ``M`` is block triangular over the returned
groups (leaders listen to leaders only, followers to their own group), and
numpy's eigenvalues of the leader block and of two groups' follower blocks
have one zero (the leaders') and otherwise real parts at most ``−margin``.

Reported per endpoint and phase: requests, throughput, p50/p95/p99 latency.
When ``wrk`` (a load generator in C) is on PATH, the same server is then
measured with it — 16 connections, 2 threads: ``/health``, each small design,
``/health`` again (:mod:`scripts.wrk`) — because this Python generator
saturates at a few hundred requests per second on ``/health``, so its ratio
measures the client; the issue-18 targets (the 5-agent star ≥ 50 % of
``/health``, p99 < 25 ms) are judged on wrk's figures.  Without ``wrk`` the
report says so and states the generator's own ceiling.
The issue's targets (small designs ≥ 50 % of ``/health``'s throughput; p99
of small designs < 100 ms while large ones run) are the point of the run: a
missed target exits 2 (``FAIL``), unless ``--lenient`` is given for a machine
known to be loaded (the misses are still reported).  An error, a wrong
answer, or no large design completed during the mixed phase (which leaves
the p99 beside large designs unmeasured) exits 1 even with ``--lenient``.
The machine is shared with other work: figures are noisy.

    python -m scripts.load [--seconds 8] [--concurrency 8] [--mixed-concurrency 4] [--lenient]
"""

from __future__ import annotations

import argparse
import asyncio
import os
import platform
import sys
import tempfile
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

import httpx
import numpy as np
import orjson
import scipy.sparse as sp

from scripts import wrk
from scripts.server import (
    ROOT,
    LiveServer,
    binary,
    cpu_seconds,
    decode_array,
    decode_matrix,
    write_result,
)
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
        "A": binary(sp.diags_array(a).tocoo()),
        "B": binary(sp.eye_array(n).tocoo()),
        "eigenvalues": binary(lam),
        "eigenvectors": binary(V),
        "encoding": "base64",
    }
    m = 100_000
    angles = 2 * np.pi * np.arange(m) / m
    ha, hb = rng.uniform(-1, 1, m), rng.uniform(0.5, 2.0, m)
    hf = np.exp(1j * angles) * (1 + 0.1 * np.cos(7 * angles))
    hier = {
        "agents": {"a": binary(ha), "b": binary(hb)},
        "formation": binary(hf),
        "encoding": "base64",
    }
    return [
        Large(
            "assign dense (n=1000)", "/v1/assign", orjson.dumps(dense), {"a": a, "V": V, "lam": lam}
        ),
        Large(
            "hierarchical (n=100000)", "/v1/hierarchical", orjson.dumps(hier),
            {"a": ha, "b": hb, "f": hf},
        ),
    ]  # fmt: skip


def check_hierarchical(data: dict[str, Any], a: np.ndarray, b: np.ndarray, f: np.ndarray) -> str:
    """Recompute what makes the hierarchical answer converge, from the request's numbers.

    The structure (docs/theory.md §8): with leaders listening only to leaders and
    followers only to their own group, ``M`` is block lower triangular in the
    leaders-first order, so its spectrum is the leader block's together with
    each group's follower block; the zero eigenvalue (eigenvector ``f``) must
    be the leader block's only one on the imaginary axis.  Dense eigenvalues
    of the leader block (about √n leaders) and of the first and last groups'
    follower blocks, by numpy; the other groups are checked for the pattern
    only (the same closed form made every group).
    """
    n = f.size
    M, F = (
        sp.csr_array(decode_matrix(data["closed_loop"])),
        sp.csr_array(decode_matrix(data["gain"])),
    )
    scale = float(abs(M).max())
    mismatch = float(abs(M - (sp.diags_array(a) + sp.diags_array(b) @ F)).max()) / scale
    if not mismatch < 1e-12:
        return f"hierarchical: the gain does not give the closed loop (relative {mismatch:.1e})"
    Mf = float(np.linalg.norm(M @ f)) / (float(abs(M).sum(axis=0).max()) * np.linalg.norm(f))
    if not Mf < 1e-12:
        return f"hierarchical: ‖M f‖ / (‖M‖₁ ‖f‖) = {Mf:.1e}, f is not an equilibrium"
    groups = [decode_array(g).astype(np.int64) for g in data["structure"]["groups"]]
    members = np.concatenate(groups)
    if members.size != n or not np.array_equal(np.sort(members), np.arange(n)):
        return "hierarchical: the groups are not a partition of the agents"
    group_of = np.empty(n, dtype=np.int64)
    for k, g in enumerate(groups):
        group_of[g] = k
    leaders = np.array([g[0] for g in groups])
    is_leader = np.zeros(n, dtype=bool)
    is_leader[leaders] = True
    coo = M.tocoo()
    i, j = coo.row, coo.col
    wrong = np.where(is_leader[i], ~is_leader[j], group_of[i] != group_of[j])
    if wrong.any():
        return f"hierarchical: {int(wrong.sum())} entries of M break the block structure"
    margin = float(data["verification"]["margin"])
    blocks = [("leader block", leaders, 1)]
    for k in (0, len(groups) - 1):
        blocks.append((f"group {k}'s followers", groups[k][1:], 0))
    for name, idx, zeros in blocks:
        lam = np.linalg.eigvals(M[idx][:, idx].toarray())
        order = np.argsort(-lam.real)
        if zeros and not abs(lam[order[0]]) <= 1e-9 * scale:
            return f"hierarchical: {name} has no zero eigenvalue (largest {lam[order[0]]:.2e})"
        rest = lam[order[zeros:]].real
        if rest.size and not rest.max() <= -margin * (1 - 1e-9):
            return (
                f"hierarchical: {name} has an eigenvalue with real part {rest.max():.3g}, "
                f"above −margin = {-margin:.3g}"
            )
    if not margin > 0:
        return f"hierarchical: margin {margin}"
    return ""


def check_large(item: Large, answer: bytes) -> str:
    """An independent check of one large answer ('' when it holds)."""
    data = orjson.loads(answer)
    if item.endpoint == "/v1/assign":
        F = decode_array(data["gain"])
        a, V, lam = item.inputs["a"], item.inputs["V"], item.inputs["lam"]
        residual = np.linalg.norm((np.diag(a) + F) @ V - V * lam) / np.linalg.norm(V)
        return "" if residual < 1e-8 else f"dense residual {residual:.2e}"
    return check_hierarchical(data, item.inputs["a"], item.inputs["b"], item.inputs["f"])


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
            before = cpu_seconds(workers)
            for _ in range(repeat):
                call()
            out[label] = 1e3 * (cpu_seconds(workers) - before) / repeat
    return out


#: the design the wrk targets are stated for (issue 18): the paper's 5-agent star
WRK_TARGET = "formation star (n=5)"
WRK_CONNECTIONS = 16


@dataclass
class WrkPhases:
    """wrk's figures: /health before and after, and each small design, on one server."""

    health: list[wrk.WrkResult]
    small: dict[str, wrk.WrkResult]

    @property
    def health_rate(self) -> float:
        return float(np.mean([h.throughput for h in self.health]))


def wrk_phases(base_url: str, seconds: float) -> WrkPhases:
    """``wrk`` with 16 connections and 2 threads: /health, each small design, /health again."""
    bodies = []
    for label, endpoint, name in SMALL:
        example = next(e for e in EXAMPLES if e.name == name)
        body = {k: v for k, v in example.body.items() if k not in ("simulate", "render")}
        bodies.append((label, endpoint, orjson.dumps(body)))
    wrk.run(base_url, "/health", connections=WRK_CONNECTIONS, seconds=1)  # warm-up
    health = [wrk.run(base_url, "/health", connections=WRK_CONNECTIONS, seconds=seconds)]
    small = {
        label: wrk.run(base_url, endpoint, body, connections=WRK_CONNECTIONS, seconds=seconds)
        for label, endpoint, body in bodies
    }
    health.append(wrk.run(base_url, "/health", connections=WRK_CONNECTIONS, seconds=seconds))
    return WrkPhases(health, small)


def wrk_report(
    phases: WrkPhases | None, python_health_rate: float, seconds: float
) -> tuple[list[str], list[str], list[str]]:
    """(Markdown lines, missed targets, errors) of the wrk phases."""
    if phases is None:
        return (
            [
                "",
                "`wrk` is not on PATH, so the throughput ratio above is the Python generator's: "
                f"one httpx client reached {python_health_rate:.0f} /health requests per second "
                "here, its own ceiling rather than the server's (install `wrk` for the server's "
                "figures).",
            ],
            [],
            [],
        )
    lines = [
        "",
        f"### wrk ({WRK_CONNECTIONS} connections, 2 threads, {seconds:g} s per row, same server)",
        "",
        "| endpoint | requests | throughput (1/s) | of /health | p50 (ms) | p90 (ms) | p99 (ms) |",
        "|---|---|---|---|---|---|---|",
    ]
    rate = phases.health_rate
    rows = [("GET /health (before)", phases.health[0])]
    rows += list(phases.small.items())
    rows.append(("GET /health (after)", phases.health[1]))
    errors = []
    for label, r in rows:
        lines.append(
            f"| {label} | {r.requests} | {r.throughput:.0f} | {r.throughput / rate:.2f} | "
            f"{r.p50:.1f} | {r.p90:.1f} | {r.p99:.1f} |"
        )
        if r.non_2xx or r.socket_errors:
            errors.append(
                f"wrk {label}: {r.non_2xx} non-2xx answers, {r.socket_errors} socket errors"
            )
    target = phases.small[WRK_TARGET]
    ratio = target.throughput / rate
    missed = []
    lines += ["", "| target (wrk) | measured | |", "|---|---|---|"]
    for name, ok, value in (
        (f"{WRK_TARGET} ≥ 50 % of /health's throughput", ratio >= 0.5, f"{100 * ratio:.0f} %"),
        (f"{WRK_TARGET}: p99 < 25 ms at {WRK_CONNECTIONS} connections", target.p99 < 25.0,
         f"{target.p99:.1f} ms"),
    ):  # fmt: skip
        lines.append(f"| {name} | {value} | {'met' if ok else '**missed**'} |")
        if not ok:
            missed.append(name)
    return lines, missed, errors


def _ms(values: np.ndarray, q: float) -> str:
    return f"{1e3 * float(np.percentile(values, q)):.1f}"


def report(
    stats: Stats, args: argparse.Namespace, problems: list[str], cpu: dict[str, float]
) -> tuple[str, list[str], list[str]]:
    """The Markdown report, the missed targets, and the errors (given and found here)."""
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
    if larges == 0:
        problems = [*problems, "no large design completed during the mixed phase"]
    missed = []
    lines += ["", "| target | measured | |", "|---|---|---|"]
    for name, ok, value in (
        ("small designs ≥ 50 % of /health's throughput", ratio >= 0.5, f"{100 * ratio:.0f} %"),
        ("p99 of small designs < 100 ms while large ones run", p99 < 100.0, f"{p99:.1f} ms"),
    ):
        lines.append(f"| {name} | {value} | {'met' if ok else '**missed**'} |")
        if not ok:
            missed.append(name)
    for name, ok, value in (
        ("large designs completed during the mixed phase", larges > 0, f"{larges}"),
        ("no errors, every checked answer right", not stats.errors and not problems,
         f"{len(stats.errors) + len(problems)}"),
    ):  # fmt: skip
        lines.append(f"| {name} | {value} | {'met' if ok else '**error**'} |")
    lines += [
        "",
        "Server CPU per request (both workers, requests sent one at a time; the clock ticks "
        "every 10 ms, so ±0.3 ms): "
        + ", ".join(f"{label} {ms:.1f} ms" for label, ms in cpu.items())
        + ".",
    ]
    if stats.errors or problems:
        lines += ["", "Errors:", ""] + [f"- {e}" for e in (stats.errors + problems)[:20]]
    return "\n".join(lines) + "\n", missed, problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=8.0, help="length of phases 1 and 2")
    parser.add_argument("--concurrency", type=int, default=8)
    parser.add_argument("--mixed-concurrency", type=int, default=4)
    parser.add_argument(
        "--lenient",
        action="store_true",
        help="report missed targets without failing (for a machine known to be loaded); "
        "errors, wrong answers and a mixed phase without a large design still fail",
    )
    parser.add_argument(
        "--wrk-seconds", type=float, default=5.0, help="length of each wrk row (when on PATH)"
    )
    parser.add_argument("--no-wrk", action="store_true", help="skip the wrk phases")
    args = parser.parse_args(argv)
    larges = large_requests()
    phases = None
    # a data folder of its own: a job store of an earlier run would start its job runner
    data = tempfile.TemporaryDirectory(prefix="load-")
    with data, LiveServer(workers=2, env={"FORMATION_DATA_DIR": data.name}) as server:
        cpu = server_cpu(server.base_url, server.worker_pids())
        stats = asyncio.run(
            drive(server.base_url, args.seconds, args.concurrency, args.mixed_concurrency, larges)
        )
        if wrk.available() and not args.no_wrk:
            phases = wrk_phases(server.base_url, args.wrk_seconds)
    problems = []
    for item in larges:
        if item.label not in stats.kept:
            continue
        message = check_large(item, stats.kept[item.label])
        if message:
            problems.append(f"{item.label}: wrong answer: {message}")
    text, missed, problems = report(stats, args, problems, cpu)
    python_rate = len(stats.latencies[("health", "GET /health")]) / stats.durations["health"]
    wrk_lines, wrk_missed, wrk_errors = wrk_report(phases, python_rate, args.wrk_seconds)
    text += "\n".join(wrk_lines) + "\n"
    missed += wrk_missed
    problems += wrk_errors
    print(text)
    path = write_result("load", text)
    print(f"written to {path.relative_to(ROOT)}")
    if stats.errors or problems:
        print("FAIL: " + "; ".join((stats.errors + problems)[:5]), file=sys.stderr)
        return 1
    if missed:
        verdict = "missed (--lenient: not a failure)" if args.lenient else "FAIL: missed"
        print(f"{verdict}: " + "; ".join(missed), file=sys.stderr)
        return 0 if args.lenient else 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
