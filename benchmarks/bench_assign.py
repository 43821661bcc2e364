"""`designer.assign` against one bare LAPACK solve and scipy's `place_poles` (issue 2).

Diagonal A, B (every agent with its own input) and generic complex eigenvectors.
The baseline is one `numpy.linalg.solve(V, W)` of the same size and type — the
unavoidable core of `F = W V⁻¹` — measured in the same process.  `place_poles`
places eigenvalues only (no eigenvectors) and needs a real self-conjugate set,
so it gets the same agents with real distinct poles.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.signal import place_poles

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import median_time, report, table  # noqa: E402

from designer import assign  # noqa: E402

SIZES = (100, 500, 1000, 2000)
PLACE_POLES_BUDGET = 60.0  # seconds: skip larger sizes once one run took this long


def main() -> None:
    rows = []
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
        repeats = 5 if n <= 1000 else 3
        t_solve = median_time(lambda: np.linalg.solve(V, W), repeats)  # noqa: B023
        t_assign = median_time(lambda: assign(A, B, eig, V), repeats)  # noqa: B023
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
                t_assign,
                t_assign / t_solve,
                t_pp,
                t_pp / t_solve,
                f"{result.residual:.1e}",
            ]
        )
    body = table(
        [
            "n",
            "numpy solve (s)",
            "assign (s)",
            "assign / solve",
            "place_poles (s)",
            "place_poles / solve",
            "assign residual",
        ],
        rows,
    )
    body += (
        "\n\n`assign` computes the gain *and* verifies it (residual ‖MV − VJ‖ on the returned "
        "gain, cond(V) estimate, graph). `place_poles` assigns eigenvalues only (one run per "
        "size; larger sizes are skipped, shown as —, once a run exceeds ~8 s)."
    )
    report("assign", "Eigenstructure assignment vs a bare solve and place_poles", body)


if __name__ == "__main__":
    main()
