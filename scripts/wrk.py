"""``wrk`` (a load generator in C) against a live server: throughput and latency percentiles.

Used by ``make load`` when ``wrk`` is on PATH: the Python generator of
:mod:`scripts.load` saturates at a few hundred requests per second on this
kind of machine, so against ``/health`` it measures itself.  ``wrk`` with a
few threads does not, so the ratio of a small design's throughput to
``/health``'s on the same server is the server's.  A POST body is given to
``wrk`` by a generated Lua script (``wrk.method``, ``wrk.body``,
``wrk.headers``); ``--latency`` prints the percentiles parsed here.

``python -m scripts.wrk`` is the short form of the issue-18 measurement: one
server (uvicorn, 2 workers), ``/health`` and the paper's 5-agent star (no
trajectory, no pictures) in alternating rounds of 16 connections, each
round's ratio and their median, the workers' CPU time per request of each run
(from ``/proc``: their ratio is the throughput ratio the server itself allows,
steadier than wrk's on a shared machine) and the load average before and
after (the machine is shared: a ratio within one round is what counts).  ``--baseline
DIR`` starts a second server from another checkout of the project
(uvicorn's ``--app-dir``) and measures it in the same rounds (the two servers
in alternating order), for a before / after comparison under the same load.

    python -m scripts.wrk [--seconds 5] [--rounds 3] [--baseline DIR]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

__all__ = ["WrkResult", "available", "run", "main"]

_UNITS = {"us": 1e-3, "ms": 1.0, "s": 1e3, "m": 6e4}


@dataclass(frozen=True)
class WrkResult:
    """One ``wrk`` run: requests, throughput, latency percentiles (ms), non-2xx answers."""

    requests: int
    throughput: float
    p50: float
    p90: float
    p99: float
    non_2xx: int
    socket_errors: int


def available() -> str | None:
    """The path of ``wrk`` when it is on PATH."""
    return shutil.which("wrk")


def _ms(text: str) -> float:
    match = re.fullmatch(r"([0-9.]+)(us|ms|s|m)", text.strip())
    if not match:
        raise ValueError(f"wrk latency {text!r} not understood")
    return float(match.group(1)) * _UNITS[match.group(2)]


def parse(output: str) -> WrkResult:
    """Read the summary ``wrk --latency`` prints."""

    def percentile(q: str) -> float:
        match = re.search(rf"^\s*{q}%\s+(\S+)", output, re.MULTILINE)
        if not match:
            raise ValueError(f"no {q}% line in wrk's output:\n{output}")
        return _ms(match.group(1))

    requests = re.search(r"(\d+) requests in", output)
    rate = re.search(r"Requests/sec:\s+([0-9.]+)", output)
    if not requests or not rate:
        raise ValueError(f"wrk's summary not understood:\n{output}")
    non_2xx = re.search(r"Non-2xx or 3xx responses:\s+(\d+)", output)
    errors = re.search(
        r"Socket errors: connect (\d+), read (\d+), write (\d+), timeout (\d+)", output
    )
    return WrkResult(
        requests=int(requests.group(1)),
        throughput=float(rate.group(1)),
        p50=percentile("50"),
        p90=percentile("90"),
        p99=percentile("99"),
        non_2xx=int(non_2xx.group(1)) if non_2xx else 0,
        socket_errors=sum(int(g) for g in errors.groups()) if errors else 0,
    )


def _lua(method: str, body: bytes | None) -> str:
    lines = [f'wrk.method = "{method}"']
    if body is not None:
        text = body.decode()
        level = "=" * 4
        while f"]{level}]" in text:
            level += "="
        lines += [
            f"wrk.body = [{level}[{text}]{level}]",
            'wrk.headers["Content-Type"] = "application/json"',
        ]
    return "\n".join(lines) + "\n"


def run(
    base_url: str,
    path: str,
    body: bytes | None = None,
    *,
    connections: int = 16,
    threads: int = 2,
    seconds: float = 8.0,
) -> WrkResult:
    """``wrk -t threads -c connections -d seconds --latency`` on ``base_url + path``."""
    wrk = available()
    if wrk is None:
        raise RuntimeError("wrk is not on PATH")
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "request.lua"
        script.write_text(_lua("GET" if body is None else "POST", body))
        out = subprocess.run(
            [wrk, "-t", str(threads), "-c", str(connections), "-d", f"{seconds:g}s",
             "--latency", "--timeout", "10s", "-s", str(script), base_url + path],
            capture_output=True, text=True, check=True, timeout=seconds + 60,
        )  # fmt: skip
    return parse(out.stdout)


def _star_body() -> bytes:
    import orjson

    from service.examples import EXAMPLES

    example = next(e for e in EXAMPLES if e.name == "pentagon_star")
    body = {k: v for k, v in example.body.items() if k not in ("simulate", "render")}
    return orjson.dumps(body)


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main(argv: list[str] | None = None) -> int:
    """/health and the 5-agent star on one server (or two, ``--baseline``), in rounds."""
    from scripts.server import LiveServer, cpu_seconds

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="length of each wrk run")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of /health then the star")
    parser.add_argument("--connections", type=int, default=16)
    parser.add_argument(
        "--baseline", type=Path, help="another checkout of the project, measured alongside"
    )
    args = parser.parse_args(argv)
    if available() is None:
        print("wrk is not on PATH (apt-get install wrk)", file=sys.stderr)
        return 1
    body = _star_body()
    data = tempfile.TemporaryDirectory(prefix="wrk-")  # no job store of an earlier run
    env = {"FORMATION_DATA_DIR": data.name}
    servers = {"this tree": LiveServer(workers=2, env=env)}
    if args.baseline is not None:
        app_dir = str(args.baseline.resolve())
        servers["baseline"] = LiveServer(workers=2, env=env, extra_args=("--app-dir", app_dir))
    #: (server, round, (/health, its worker CPU ms per request), (star, the same))
    rows: list[tuple[str, int, tuple[WrkResult, float], tuple[WrkResult, float]]] = []
    load_before = _load()
    try:
        for server in servers.values():
            server.start()
            run(server.base_url, "/health", connections=args.connections, seconds=1)  # warm-up
            run(server.base_url, "/v1/formations", body, connections=args.connections, seconds=1)
        for k in range(args.rounds):
            order = list(servers.items())
            for name, server in order if k % 2 == 0 else order[::-1]:  # ABBA: no order bias
                workers = server.worker_pids()
                measured = []
                for path, payload in (("/health", None), ("/v1/formations", body)):
                    before = cpu_seconds(workers)
                    result = run(
                        server.base_url,
                        path,
                        payload,
                        connections=args.connections,
                        seconds=args.seconds,
                    )
                    used = cpu_seconds(workers) - before
                    measured.append((result, 1e3 * used / max(1, result.requests)))
                rows.append((name, k + 1, *measured))
    finally:
        for server in servers.values():
            server.stop()
        data.cleanup()
    print(
        f"wrk, {args.connections} connections, 2 threads, {args.seconds:g} s per run; uvicorn "
        f"2 workers; load average before {load_before}, after {_load()}\n"
    )
    print(
        "| server | round | /health (1/s) | star (1/s) | star / health | star p50 (ms) "
        "| star p99 (ms) | worker CPU per request: /health, star (ms) | CPU ratio |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    failed = 0
    for name, k, (health, health_cpu), (star, star_cpu) in rows:
        failed += health.non_2xx + star.non_2xx + health.socket_errors + star.socket_errors
        print(
            f"| {name} | {k} | {health.throughput:.0f} | {star.throughput:.0f} | "
            f"{star.throughput / health.throughput:.2f} | {star.p50:.1f} | {star.p99:.1f} | "
            f"{health_cpu:.2f}, {star_cpu:.2f} | {health_cpu / star_cpu:.2f} |"
        )
    print()
    for name in servers:
        mine = [(h, s) for n, _, h, s in rows if n == name]
        ratio = statistics.median(s[0].throughput / h[0].throughput for h, s in mine)
        cpu = statistics.median(h[1] / s[1] for h, s in mine)
        p99 = statistics.median(s[0].p99 for _, s in mine)
        print(
            f"{name}: median star / health {ratio:.2f} (worker CPU ratio {cpu:.2f}), "
            f"median star p99 {p99:.1f} ms"
        )
    if failed:
        print(f"{failed} non-2xx answers or socket errors", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
