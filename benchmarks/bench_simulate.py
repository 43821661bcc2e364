"""`designer.simulate`: exact trajectories against one dense solve, and at n = 10⁵ (issue 4).

1. Dense: a random diagonal-agent design of n = 1000 (generic complex
   eigenvectors, distinct eigenvalues), 500 samples by the modal solution
   ``V e^{Λt} V⁻¹ x(0)``.  Baseline: one ``numpy.linalg.solve(V, x0)`` of the
   same size and type, measured in the same process; target ≤ 3×.  The
   modal cost is one LU of ``V`` (the baseline itself) plus the
   ``500 × n`` by ``n × n`` product of the samples.
2. Structured, n = 10⁵, 200 samples: a random tree, a line (one Jordan
   block of size n − 1) and a cycle by ``expm_multiply`` on the sparse
   closed loop, and the star and cycle closed forms.  Time and peak traced
   memory (``tracemalloc``; numpy reports its buffers to it); the returned
   states alone are ``200 × 10⁵ × 16`` bytes = 320 MB.
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import median_time, report, table  # noqa: E402

from designer import assign, cycle, line, simulate, star, tree  # noqa: E402

DENSE_N = 1000
DENSE_SAMPLES = 500
BIG_N = 100_000
BIG_SAMPLES = 200


def dense_rows() -> list[list[object]]:
    n = DENSE_N
    rng = np.random.default_rng(n)
    a = rng.normal(size=n)
    b = rng.uniform(0.5, 2.0, size=n) * rng.choice([-1, 1], size=n)
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    V[:, 0] = np.exp(2j * np.pi * np.arange(n) / n)
    eig = np.r_[0.0, -np.linspace(1, 3, n - 1)] + 0j
    design = assign(np.diag(a), np.diag(b), eig, V)
    x0 = rng.normal(size=n) + 1j * rng.normal(size=n)
    t = np.linspace(0, 20, DENSE_SAMPLES)
    t_solve = median_time(lambda: np.linalg.solve(V, x0), 5)
    t_modal = median_time(lambda: simulate(design, x0, t), 5)
    traj = simulate(design, x0, t)
    start = time.perf_counter()
    expm = simulate(design, x0, t, method="expm_multiply")
    t_expm = time.perf_counter() - start
    agree = float(np.abs(expm.states - traj.states).max() / np.abs(traj.states).max())
    return [
        [
            f"dense n = {n}, {DENSE_SAMPLES} samples",
            traj.method,
            t_solve,
            t_modal,
            t_modal / t_solve,
            f"{traj.target_distance:.1e}",
            f"cond(V) ≈ {traj.condition:.2g}",
        ],
        [
            "same, expm_multiply on the dense M",
            expm.method,
            t_solve,
            t_expm,
            t_expm / t_solve,
            f"{expm.target_distance:.1e}",
            f"agrees with modal to {agree:.1e}",
        ],
    ]


def _measure(label: str, build, t: np.ndarray, method: str = "auto") -> list[object]:  # noqa: ANN001
    loop = build()
    rng = np.random.default_rng(1)
    x0 = rng.normal(size=loop.n) + 1j * rng.normal(size=loop.n)
    tracemalloc.start()
    start = time.perf_counter()
    traj = simulate(loop, x0, t, method=method)
    elapsed = time.perf_counter() - start
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    out_mb = traj.states.nbytes / 2**20
    return [label, traj.method, elapsed, peak / 2**20, out_mb, f"{traj.target_distance:.1e}"]


def structured_rows() -> list[list[object]]:
    n = BIG_N
    rng = np.random.default_rng(n)
    f = np.exp(2j * np.pi * rng.uniform(size=n)) * rng.uniform(0.5, 1.5, size=n)
    parent = np.r_[-1, rng.integers(0, np.arange(1, n))]  # random recursive tree
    t_tree = np.linspace(0, 30, BIG_SAMPLES)
    return [
        _measure("random tree (depth ~ log n)", lambda: tree(f, parent), t_tree),
        _measure("line (Jordan block n − 1)", lambda: line(f), np.linspace(0, 30, BIG_SAMPLES)),
        _measure(
            "cycle", lambda: cycle(f), np.linspace(0, 30, BIG_SAMPLES), method="expm_multiply"
        ),
        _measure("cycle", lambda: cycle(f), np.linspace(0, 30, BIG_SAMPLES)),
        _measure("star", lambda: star(f), np.linspace(0, 30, BIG_SAMPLES)),
    ]


def main() -> None:
    dense = dense_rows()
    body = table(
        [
            "case",
            "method",
            "one dense solve (s)",
            "simulate (s)",
            "simulate / solve",
            "final distance",
            "note",
        ],
        dense,
    )
    structured = structured_rows()
    body += "\n\n" + table(
        [
            f"n = {BIG_N}, {BIG_SAMPLES} samples",
            "method",
            "time (s)",
            "peak traced memory (MiB)",
            "of which the states (MiB)",
            "final distance",
        ],
        structured,
    )
    body += (
        "\n\nDense: target ≤ 3× one dense complex solve of the same n (the LU of V is one "
        "such solve; the samples are one 500 × n by n × n product). Structured: the tree and "
        "line by expm_multiply on the sparse closed loop (never a dense matrix); the cycle both "
        "ways; the star by its closed form. The line and the cycle have not converged at t = 30 "
        "(a Jordan block of size n − 1 needs t ≳ n, the cycle's rate is 2π²/n²): the final "
        "distance is reported, not hidden. The machine is shared with other test runs; timings "
        "are noisy."
    )
    report("simulate", "Exact trajectories: dense modal vs one solve; structured n = 10⁵", body)


if __name__ == "__main__":
    main()
