"""``choose_eigenvalues`` at n = 200, 800, 2000 with 3n requested zeros (issue 12, item 9).

Instance: star eigenvectors (the formation ``f ~ U(0.5, 2)`` in column 0) mixed by
random orthogonal matrices inside groups of 7 columns, heterogeneous agents
``a ~ U(−1, 1)``, ``b ~ U(0.5, 2)``; 3n requested zeros drawn among the entries
that are zero for group-wise equal eigenvalues and whose Theorem 2 coefficients
are nonzero (each one a genuine constraint).  Objective: the smallest Frobenius
gain with margin 0.5.

Columns: the whole call (median of 3 after a warm-up; 1 run at n = 2000); the
block-by-block elimination of the zeros inside it; the dense SVD of the same
constraint matrix that it replaces (timed separately on the same matrix, up to
n = 800: about 30 s at n = 2000); the baseline measured in the same run, one
LAPACK solve ``V X = I`` of the same size (``numpy.linalg.solve``), and the
call's time as a multiple of it; Python's peak allocation during one call
(``tracemalloc``, numpy's arrays included); the verification the result
carries (a dense eigen-solve up to n = 300, the Bauer–Fike residual bound
above) and its certified margin; the largest requested entry of the returned
closed loop relative to its largest entry.  One BLAS thread (threadpoolctl), as
the issue measured it: on this shared 2-core machine threaded BLAS on small
matrices mostly waits.  Target (issue 12): n = 2000 under 10 s.
"""

from __future__ import annotations

import statistics
import sys
import time
import tracemalloc
from functools import partial
from pathlib import Path

import numpy as np
import scipy.sparse as sp

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks._common import report, table  # noqa: E402
from designer import choose_eigenvalues  # noqa: E402
from designer.optimize import eigen_setup  # noqa: E402
from designer.optimize.elimination import dense_elimination, eliminate  # noqa: E402

SIZES = (200, 800, 2000)
DENSE_SVD_MAX_N = 800


def instance(n: int, group: int = 7):
    """(a, b, V, zeros): mixed star eigenvectors and 3n genuine requested zeros."""
    rng = np.random.default_rng(n)
    f = rng.uniform(0.5, 2.0, n)
    V = np.eye(n)
    V[:, 0] = f
    members = rng.permutation(np.arange(1, n))
    candidates = []
    for start in range(0, n - 1, group):
        c = members[start : start + group]
        Q, _ = np.linalg.qr(rng.standard_normal((c.size, c.size)))
        V[:, c] = V[:, c] @ Q
        # M = V Λ V⁻¹ is λ I on a group with one eigenvalue: its off-diagonal entries vanish
        candidates += [(int(j), int(i)) for i in c for j in c if i != j]
    candidates = [candidates[k] for k in rng.permutation(len(candidates))]
    # Theorem 2's c_ij = V[i, :] ∘ (V⁻¹)[:, j] (designer.edge_coefficients), in chunks
    W = np.linalg.inv(V)
    pairs = np.asarray(candidates)
    largest = np.concatenate(
        [
            np.abs(V[chunk[:, 1], :] * W[:, chunk[:, 0]].T).max(axis=1)
            for chunk in np.array_split(pairs, max(1, pairs.shape[0] // 1000))
        ]
    )
    genuine = np.flatnonzero(largest > 1e-12)
    zeros = [candidates[k] for k in genuine[: 3 * n]]
    return rng.uniform(-1, 1, n), rng.uniform(0.5, 2.0, n), V, zeros


def _timed(fn, repeats: int):
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out


def bench(sizes=SIZES) -> str:
    rows = []
    for n in sizes:
        a, b, V, zeros = instance(n)
        captured: dict[str, object] = {}

        def recording(R, rhs, captured=captured):
            start = time.perf_counter()
            out = eliminate(R, rhs)
            captured["time"] = time.perf_counter() - start
            captured["system"] = (R, rhs)
            return out

        call = partial(choose_eigenvalues, a, b, V, zero_edges=zeros, objective="gain", margin=0.5)

        eigen_setup.eliminate = recording
        try:
            call()  # warm-up (and the elimination's system)
            wall, out = _timed(call, 1 if n >= 2000 else 3)
            tracemalloc.start()
            call()
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
        finally:
            eigen_setup.eliminate = eliminate
        R, rhs = captured["system"]
        dense_svd = float("nan")
        if n <= DENSE_SVD_MAX_N:
            R_dense = sp.csr_array(R).toarray()
            dense_svd, _ = _timed(lambda: dense_elimination(R_dense, rhs), 1)  # noqa: B023
        baseline, _ = _timed(lambda: np.linalg.solve(V, np.eye(n)), 3)  # noqa: B023
        M = out.closed_loop
        worst = max(abs(M[t, s]) for s, t in zeros) / np.abs(M).max()
        rows.append(
            [
                n,
                len(zeros),
                wall,
                captured["time"],
                dense_svd,
                baseline,
                wall / baseline,
                peak,
                out.verification.method,
                out.verification.margin,
                f"{worst:.1e}",
                out.verification.converges,
            ]
        )
    return table(
        [
            "n",
            "zeros",
            "total s",
            "elimination s",
            "dense SVD s (replaced)",
            "solve V X = I s",
            "× solve",
            "peak MiB",
            "verification",
            "certified margin",
            "max |M_ij|/max|M| (zeros)",
            "converges",
        ],
        rows,
    )


def main() -> None:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):  # one BLAS thread: reproducible on a shared 2-core machine
        measured = bench()
    body = (
        "**choose_eigenvalues** (3n requested zeros, objective gain, margin 0.5; one BLAS "
        "thread)\n\n"
        + measured
        + "\n\nThe zeros are eliminated block by block (the connected components of the "
        "constraint–eigenvalue incidence graph, one small SVD each: the same affine family "
        "as one dense SVD), the Gram matrices of ‖F‖ are sparse products for sparse "
        "eigenvectors, real arithmetic is used for real data, and above n = 300 the result "
        "is verified by the Bauer–Fike bound on the residual of V Λ V⁻¹ instead of dense "
        "eigen-solves (docs/theory.md §6). Timings are on a shared machine: noisy."
    )
    report("eigenvalues", "Choosing eigenvalues at scale", body)


if __name__ == "__main__":
    main()
