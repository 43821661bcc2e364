"""``design_topology`` with the diagonal-Lyapunov certificate beside sparse Gershgorin (issue 12).

Instances: random geometric communication graphs (mean degree 6, both
directions; each smaller component linked to the nearest agent of the largest),
heterogeneous agents ``a ~ U(−1, 1)``, ``b ~ U(0.5, 2)``,
``f`` = the x coordinates shifted by 0.5, ``alpha = 0.5``; the same instance for
both certificates.  Two objectives: ``gain`` (smallest ‖F‖_F at rate 0.5) and
``margin`` (largest certified rate with ‖F‖_F at most the spanning-tree start's).
Columns: wall seconds (one run), Python's peak allocation during the call
(``tracemalloc``, numpy's arrays included), the rate certified on the returned
numbers, the rate by a dense eigen-solve of the returned closed loop
(``numpy.linalg.eigvals``, the zero eigenvalue removed; independent of both
certificates), ‖F‖_F beside the spanning-tree start's, the links used, and
whether the model's answer was returned (``improved``).  ``lyapunov_diagonal``
runs 2 rounds (gain step, P step, gain step); Gershgorin 2 rounds (its
re-scaling).  One BLAS thread.
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks._common import report, table  # noqa: E402
from designer import design_topology  # noqa: E402

SIZES = (60, 200, 1000)


def geometric(n: int, seed: int = 0, degree: float = 6.0):
    """A random geometric graph of mean degree ``degree`` (both directions), made connected by
    one link pair from each smaller component to the nearest agent of the largest."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0, 1, (n, 2))
    tree = cKDTree(pos)
    pairs = tree.query_pairs(np.sqrt(degree / (np.pi * n)), output_type="ndarray")
    adjacency = sp.csr_array((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    count, label = sp.csgraph.connected_components(adjacency, directed=False)
    main = np.flatnonzero(label == np.bincount(label).argmax())
    main_tree = cKDTree(pos[main])
    extra = []
    for c in range(count):
        members = np.flatnonzero(label == c)
        if members[0] in main:
            continue
        _, k = main_tree.query(pos[members[0]])
        extra.append((int(members[0]), int(main[k])))
    pairs = np.concatenate([pairs, np.asarray(extra, dtype=pairs.dtype).reshape(-1, 2)])
    edges = np.concatenate([pairs, pairs[:, ::-1]])
    a, b = rng.uniform(-1, 1, n), rng.uniform(0.5, 2, n)
    return a, b, pos[:, 0] + 0.5, [tuple(e) for e in edges.tolist()]


def _dense_rate(M) -> float:
    lam = np.linalg.eigvals(M.toarray() if sp.issparse(M) else np.asarray(M))
    return float(-np.delete(lam, int(np.argmin(np.abs(lam)))).real.max())


def bench(sizes=SIZES) -> str:
    rows = []
    for n in sizes:
        a, b, f, allowed = geometric(n)
        for objective in ("gain", "margin"):
            for certificate in ("sparse_gershgorin", "lyapunov_diagonal"):
                tracemalloc.start()
                start = time.perf_counter()
                design = design_topology(
                    a, b, f, allowed_edges=allowed, alpha=0.5, objective=objective,
                    certificate=certificate, rounds=2,
                )  # fmt: skip
                wall = time.perf_counter() - start
                peak = tracemalloc.get_traced_memory()[1] / 2**20
                tracemalloc.stop()
                extras = design.extras
                rows.append(
                    [
                        n,
                        len(allowed),
                        objective,
                        certificate,
                        wall,
                        peak,
                        extras["certificate"]["certified_rate"],
                        _dense_rate(design.closed_loop),
                        extras["gain_norm"],
                        extras["start"]["gain_norm"],
                        extras["links"],
                        extras["improved"],
                        design.verification.converges,
                    ]
                )
    return table(
        [
            "n",
            "allowed edges",
            "objective",
            "certificate",
            "s",
            "peak MiB",
            "certified rate",
            "rate by eigvals",
            "‖F‖_F",
            "start ‖F‖_F",
            "links",
            "improved",
            "converges",
        ],
        rows,
    )


def main() -> None:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        measured = bench()
    body = (
        "**design_topology**: diagonal Lyapunov P (kept scaled diagonally dominant, "
        "alternated with the gain) beside scaled Gershgorin discs, same instances, alpha = 0.5, "
        "2 rounds, one BLAS thread\n\n"
        + measured
        + "\n\nThe certified rate is recomputed on the returned numbers (Lyapunov: eigvalsh of "
        "P^{-1/2}(Gᴴ P + P G)P^{-1/2} with rounding margins; Gershgorin: the scaled discs with "
        "rounding bounds); the rate by eigvals is an independent dense eigen-solve of the "
        "returned closed loop (docs/theory.md §5). One run each on a shared machine: noisy."
    )
    report("lyapunov", "Diagonal Lyapunov beside scaled Gershgorin", body)


if __name__ == "__main__":
    main()
