"""`designer.assign` against one bare LAPACK solve and scipy's `place_poles` (issue 2).

Diagonal A, B (every agent with its own input) and generic complex eigenvectors.
The baselines are one `numpy.linalg.solve(V, W)` and one `scipy.linalg.solve(V, W)`
of the same size and type — the unavoidable core of `F = W V⁻¹` — measured in the
same process, interleaved with the assignments.  `place_poles`
places eigenvalues only (no eigenvectors) and needs a real self-conjugate set,
so it gets the same agents with real distinct poles.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla
from scipy.signal import place_poles

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import report, table  # noqa: E402

from designer import assign  # noqa: E402

SIZES = (100, 500, 1000, 2000)
PLACE_POLES_BUDGET = 60.0  # seconds: skip larger sizes once one run took this long


def interleaved_medians(fns: list, repeats: int) -> list[float]:
    """Median wall time of each of ``fns``, timed in turn ``repeats`` times after a warm-up."""
    for fn in fns:
        fn()
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for k, fn in enumerate(fns):
            start = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - start)
    return [float(np.median(t)) for t in times]


def main() -> None:
    rows = []
    load_before = os.getloadavg()[0]
    place_poles_too_slow = False
    for n in SIZES:
        rng = np.random.default_rng(n)
        a = rng.normal(size=n)
        b = rng.uniform(0.5, 2.0, size=n) * rng.choice([-1, 1], size=n)
        A, B = np.diag(a), np.diag(b)
        f = np.exp(2j * np.pi * np.arange(n) / n)
        V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
        V[:, 0] = f
        eig = np.r_[0.0, -np.linspace(1, 3, n - 1)].astype(complex)
        W = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
        repeats = 15 if n <= 1000 else 3
        # interleaved, so that a change of the machine's load hits all three alike
        t_solve, t_scipy, t_assign = interleaved_medians(
            [
                lambda: np.linalg.solve(V, W),  # noqa: B023
                lambda: sla.solve(V, W, check_finite=False),  # noqa: B023
                lambda: assign(A, B, eig, V),  # noqa: B023
            ],
            repeats,
        )
        result = assign(A, B, eig, V)
        t_pp = float("nan")
        if not place_poles_too_slow:
            poles = -np.linspace(1, 3, n)
            start = time.perf_counter()
            place_poles(A, B, poles)
            t_pp = time.perf_counter() - start
            place_poles_too_slow = t_pp > PLACE_POLES_BUDGET / 8
        rows.append(
            [
                n,
                t_solve,
                t_scipy,
                t_assign,
                t_assign / t_solve,
                t_assign / t_scipy,
                t_pp,
                t_pp / t_solve,
                f"{result.residual:.1e}",
            ]
        )
    body = table(
        [
            "n",
            "numpy solve (s)",
            "scipy solve (s)",
            "assign (s)",
            "assign / solve",
            "assign / scipy solve",
            "place_poles (s)",
            "place_poles / solve",
            "assign residual",
        ],
        rows,
    )
    body += (
        "\n\n`assign` computes the gain *and* verifies it (residual ‖MV − VJ‖ on the returned "
        "gain — exact up to n = 512, from 8 random probes above —, cond(V) estimate); its "
        "graph is built when first read, not here. Medians of "
        "15 runs (3 at n = 2000) alternating the two solves and `assign`, after a warm-up. "
        "`place_poles` assigns eigenvalues only (one run per size; larger sizes are skipped, "
        "shown as —, once a run exceeds ~8 s). Load average (1 min, 2 cores shared with other "
        f"work): {load_before:.1f} before the run, {os.getloadavg()[0]:.1f} after."
    )
    report("assign", "Eigenstructure assignment vs a bare solve and place_poles", body)


if __name__ == "__main__":
    main()
