"""``wrk`` (a load generator in C) against a live server: throughput and latency percentiles.

Used by ``make load`` when ``wrk`` is on PATH: the Python generator of
:mod:`scripts.load` saturates at a few hundred requests per second on this
kind of machine, so against ``/health`` it measures itself.  ``wrk`` with a
few threads does not, so the ratio of a small design's throughput to
``/health``'s on the same server is the server's.  A POST body is given to
``wrk`` by a generated Lua script (``wrk.method``, ``wrk.body``,
``wrk.headers``); ``--latency`` prints the percentiles parsed here.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

__all__ = ["WrkResult", "available", "run"]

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
