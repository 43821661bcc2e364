"""Teams of double integrators: Problem 1 designed and verified at 10⁴–10⁶ agents (issue 14).

Each size runs in its own fresh subprocess (no size inherits another's heap):
a homogeneous team of double integrators (damping 0.2) in a pentagon-like
ring formation ``f``, designed by :func:`designer.team_formation` as a star
and as a random spanning tree.  The time is the whole call: the two local
gains by ``assign``, the sparse gain, ``M = A + B F`` recomputed from it, the
verification by block-triangular structure (pattern, diagonal blocks against
the certified local loops, ``M x* = 0`` with its rounding bound) and the
agent graph.  Peak memory is ``VmHWM`` after the first design minus
``VmRSS`` before it.  Beside it, the same run times the scalar baseline
:func:`designer.formation` (first-order agents, star) at the same ``N``, so
the ratio "team / scalar" is measured on the same machine at the same moment.
The machine is shared (2 cores, other engineers' jobs): medians, noisy.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import report, table  # noqa: E402

from designer import Team, double_integrator, formation, team_formation  # noqa: E402

SIZES = (10_000, 100_000, 1_000_000)
TARGET_SECONDS = 5.0
TARGET_MIB = 2048.0


def _status_mib(field: str) -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return float(line.split()[1]) / 1024.0
    return float("nan")


def problem(n: int, topology: str) -> tuple[Team, np.ndarray, dict[str, object]]:
    rng = np.random.default_rng(n)
    team = Team.homogeneous(double_integrator(damping=0.2), n)
    f = np.exp(2j * np.pi * np.arange(n) / n) * (1.0 + 0.1 * rng.random(n))
    options: dict[str, object] = {"topology": topology}
    if topology == "tree":
        parent = np.empty(n, dtype=np.int64)
        parent[0] = -1
        parent[1:] = (rng.random(n - 1) * np.arange(1, n)).astype(np.int64)
        options["parent"] = parent
    return team, f, options


def child(n: int, topology: str, repeats: int) -> None:
    """One size in a fresh process: memory of the first design, then timings (JSON line)."""
    team, f, options = problem(n, topology)
    before = _status_mib("VmRSS")
    start = time.perf_counter()
    design = team_formation(team, f, **options)  # type: ignore[arg-type]
    first = time.perf_counter() - start
    peak = _status_mib("VmHWM")
    times = [first]
    for _ in range(repeats - 1):
        start = time.perf_counter()
        team_formation(team, f, **options)  # type: ignore[arg-type]
        times.append(time.perf_counter() - start)
    scalar = []
    for _ in range(repeats):
        start = time.perf_counter()
        formation(np.zeros(n), np.ones(n), f, topology="star")
        scalar.append(time.perf_counter() - start)
    v = design.verification
    print(
        json.dumps(
            {
                "times": times,
                "scalar": scalar,
                "peak_mib": peak - before,
                "states": design.n,
                "nnz": int(design.closed_loop.nnz),
                "converges": bool(v.converges),
                "formation_residual": float(v.formation_residual),
                "position_only": bool(design.graph.position_only.all()),
            }
        )
    )


def main() -> None:
    load = os.getloadavg()[0]
    rows = []
    previous: dict[str, float] = {}
    verdicts = []
    for topology in ("star", "tree"):
        for n in SIZES:
            repeats = 5 if n < 1_000_000 else 3
            out = subprocess.run(
                [sys.executable, __file__, "--child", str(n), topology, str(repeats)],
                capture_output=True,
                text=True,
                check=True,
            )
            data = json.loads(out.stdout.strip().splitlines()[-1])
            t = statistics.median(data["times"])
            s = statistics.median(data["scalar"])
            growth = t / previous[topology] if topology in previous else float("nan")
            previous[topology] = t
            rows.append(
                [
                    n,
                    topology,
                    data["states"],
                    data["nnz"],
                    t,
                    growth,
                    data["peak_mib"],
                    s,
                    t / s,
                    "✓" if data["converges"] else "✗",
                    f"{data['formation_residual']:.1e}",
                    "✓" if data["position_only"] else "✗",
                ]
            )
            if n == 1_000_000:
                verdicts.append(
                    f"{topology}: {t:.2f} s (target < {TARGET_SECONDS:g} s: "
                    f"{'met' if t < TARGET_SECONDS else 'missed'}), {data['peak_mib']:.0f} MiB "
                    f"(target < {TARGET_MIB:g} MiB: "
                    f"{'met' if data['peak_mib'] < TARGET_MIB else 'missed'})"
                )
            print(f"  {topology} n = {n}: done", file=sys.stderr, flush=True)
    body = table(
        [
            "agents",
            "topology",
            "states",
            "nnz(M)",
            "design + verify (s)",
            "growth per decade",
            "peak memory (MiB)",
            "scalar `formation` star (s)",
            "team / scalar",
            "converges",
            "‖M x*‖ rel.",
            "positions only",
        ],
        rows,
    )
    body += (
        "\n\n10⁶ double integrators: "
        + "; ".join(verdicts)
        + f". Load average at the start: {load:.1f} on 2 cores."
    )
    report("team", "Teams of double integrators (issue 14)", body)


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "--child":
        child(int(sys.argv[2]), sys.argv[3], int(sys.argv[4]))
    else:
        main()
