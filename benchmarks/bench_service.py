"""The service's cost of a small design, in-process: `/health` against the 5-agent star.

The application object is called directly (an ASGI scope, ``receive`` and ``send`` of our
own, one request after another; no socket, no HTTP parser), so what is timed is the
application: middleware, routing, reading and parsing the body, validation, the designer
call, the answer's dictionary and its JSON, the log line.  Four rows, timed in alternating
rounds: ``GET /health``; ``POST /v1/formations`` with the paper's 5-agent star
(``pentagon_star``, without simulation or pictures); the same request with the designer
call replaced by its first result (what the service adds around the designer); and the
designer call alone.  Reported: median wall and process-CPU time per request over the
rounds, and each row's CPU minus ``/health``'s.

Why it matters: under ``wrk`` the server's throughput ratio of the star to ``/health`` is
about ``(U + H) / (U + S)``, with ``U`` what uvicorn and the socket cost per request (both
the same) and ``H``, ``S`` the in-app costs measured here; the target ratio of 0.5 needs
``S − H`` at most about ``U + H``.  The log line goes to a null stream (it is formatted all
the same).  The machine is shared: CPU time is steadier than wall time.

    python benchmarks/bench_service.py
"""

from __future__ import annotations

import asyncio
import logging
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import orjson  # noqa: E402
from _common import report, table  # noqa: E402

from service.endpoints import endpoint  # noqa: E402
from service.examples import EXAMPLES  # noqa: E402
from service.jobs.invoke import call_asgi  # noqa: E402
from service.main import create_app  # noqa: E402
from service.settings import Settings  # noqa: E402

ROUNDS = 7
CALLS = {"health": 400, "star": 150, "service": 300, "designer": 300}


def _caller(app: Any, method: str, path: str, body: bytes = b"") -> Callable[[], Awaitable[None]]:
    async def call() -> None:
        status, _, _ = await call_asgi(app, method, path, body)
        if status != 200:
            raise RuntimeError(f"{method} {path} answered {status}")

    return call


async def _time(call: Callable[[], Awaitable[None]], n: int) -> tuple[float, float]:
    """(wall, CPU) seconds per call over ``n`` calls."""
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(n):
        await call()
    return (time.perf_counter() - wall) / n, (time.process_time() - cpu) / n


async def _measure() -> dict[str, tuple[float, float]]:
    # a data folder of its own: a job store left in the default one would start its runner
    app = create_app(Settings(data_dir=tempfile.mkdtemp(prefix="bench-service-")))
    for handler in logging.getLogger("service.requests").handlers:
        if isinstance(handler, logging.StreamHandler):
            handler.setStream(open(os.devnull, "w"))  # noqa: SIM115 (for the process's life)
    example = next(e for e in EXAMPLES if e.name == "pentagon_star")
    star = orjson.dumps({k: v for k, v in example.body.items() if k not in ("simulate", "render")})
    row = endpoint("/v1/formations")
    design = row.design
    kept: dict[str, Any] = {}

    def reused(request: Any, settings: Settings) -> Any:
        if "result" not in kept:
            kept["result"] = design(request, settings)
        return kept["result"]

    request = row.request.model_validate(orjson.loads(star))
    settings = app.state.settings

    async def designer_call() -> None:
        design(request, settings)

    calls = {
        "health": _caller(app, "GET", "/health"),
        "star": _caller(app, "POST", "/v1/formations", star),
        "service": _caller(app, "POST", "/v1/formations", star),
        "designer": designer_call,
    }
    samples: dict[str, list[tuple[float, float]]] = {k: [] for k in calls}
    async with app.router.lifespan_context(app):
        for call in calls.values():  # warm-up
            for _ in range(30):
                await call()
        for _ in range(ROUNDS):
            for name, call in calls.items():
                if name == "service":
                    object.__setattr__(row, "design", reused)
                try:
                    samples[name].append(await _time(call, CALLS[name]))
                finally:
                    object.__setattr__(row, "design", design)
    return {
        name: (statistics.median(w for w, _ in got), statistics.median(c for _, c in got))
        for name, got in samples.items()
    }


def main() -> None:
    result = _measure_sync()
    health_cpu = result["health"][1]
    labels = {
        "health": "`GET /health`",
        "star": "`POST /v1/formations`, 5-agent star",
        "service": "the star, designer call reused (the service's part)",
        "designer": "the designer call alone (`designer.formation`)",
    }
    rows = []
    for name, (wall, cpu) in result.items():
        over = "" if name in ("health", "designer") else f"{1e6 * (cpu - health_cpu):.0f}"
        rows.append((labels[name], f"{1e6 * wall:.0f}", f"{1e6 * cpu:.0f}", over))
    body = table(("request (in-process)", "wall (µs)", "CPU (µs)", "CPU over /health (µs)"), rows)
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    body += f"\n\nMedians of {ROUNDS} alternating rounds; load average {load} at the end."
    report("service", "The service's cost of a small design (in-process)", body)


def _measure_sync() -> dict[str, tuple[float, float]]:
    return asyncio.run(_measure())


if __name__ == "__main__":
    main()
