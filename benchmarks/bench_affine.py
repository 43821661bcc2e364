"""`designer.affine_formation`: 10⁵ agents in 3-D designed and verified (issue 15).

1. Free leaders, automatic anchors (leaders a locally maximal-volume simplex,
   followers in doubling rounds anchored to their nearest earlier agents),
   N = 10⁴ and 10⁵ random points in a cube: design + verification (kernel
   residual against its rounding bound, triangular structure, d + 1 zeros).
   Baseline in the same run: one k-d tree of the same points queried for the
   5 nearest neighbours of every point (``scipy.spatial.cKDTree``), the least
   any nearest-anchor choice has to do.
2. Pinned leaders at a rotated, scaled copy (N = 10⁵) and allowed links
   (N = 10⁴: every agent may hear its 12 nearest neighbours and four spread
   beacon agents, which lead; with the 12 nearest alone the anchors
   extrapolate from a tight leader simplex and the design is refused as
   ill-conditioned).
3. Exact trajectories of the N = 10⁵ pinned design (``expm_multiply``, 11 samples).

Time: median of 3 runs; memory: peak traced by ``tracemalloc`` in one run.
"""

from __future__ import annotations

import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import median_time, report, table  # noqa: E402

from designer import affine_formation, simulate_affine  # noqa: E402
from designer.anchors import select_leaders  # noqa: E402


def _peak(fn: object) -> tuple[object, float]:
    tracemalloc.start()
    out = fn()  # type: ignore[operator]
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return out, peak / 2**20


def _rotation() -> np.ndarray:
    q, _ = np.linalg.qr(np.random.default_rng(7).normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def main() -> None:
    rows: list[list[object]] = []
    for n in (10_000, 100_000):
        P = np.random.default_rng(n).uniform(0, 100, size=(n, 3))
        t_base = median_time(lambda P=P: cKDTree(P).query(P, k=5), 3)
        t_design = median_time(lambda P=P: affine_formation(P), 3)
        design, mem = _peak(lambda P=P: affine_formation(P))
        v = design.verification  # type: ignore[attr-defined]
        s = design.plan.summary()  # type: ignore[attr-defined]
        rows.append(
            [
                f"free, automatic anchors, N = {n}",
                t_design,
                mem,
                t_base,
                t_design / t_base,
                v.converges,
                v.kernel_residual,
                v.kernel_bound_ratio,
                s["max_depth"],
                s["max_amplification"],
            ]
        )
    n = 100_000
    P = np.random.default_rng(n).uniform(0, 100, size=(n, 3))
    pose = {"scale": 2.0, "rotation": _rotation(), "translation": [10.0, 0.0, 50.0]}
    t_pin = median_time(lambda: affine_formation(P, pose=pose), 3)
    pinned, mem = _peak(lambda: affine_formation(P, pose=pose))
    v = pinned.verification  # type: ignore[attr-defined]
    s = pinned.plan.summary()  # type: ignore[attr-defined]
    t_base = median_time(lambda: cKDTree(P).query(P, k=5), 3)
    rows.append(
        [
            f"pinned at a rotated copy, N = {n}",
            t_pin,
            mem,
            t_base,
            t_pin / t_base,
            v.converges,
            v.kernel_residual,
            v.kernel_bound_ratio,
            s["max_depth"],
            s["max_amplification"],
        ]
    )
    m = 10_000
    Q = np.random.default_rng(m).uniform(0, 100, size=(m, 3))
    _, near = cKDTree(Q).query(Q, k=13)
    beacons = select_leaders(Q)
    links = np.vstack(
        [
            np.column_stack([near[:, 1:].ravel(), np.repeat(np.arange(m), 12)]),
            np.column_stack([np.repeat(beacons, m), np.tile(np.arange(m), beacons.size)]),
        ]
    )
    t_allowed = median_time(lambda: affine_formation(Q, allowed=links, leaders=beacons), 3)
    allowed, mem = _peak(lambda: affine_formation(Q, allowed=links, leaders=beacons))
    t_base = median_time(lambda: cKDTree(Q).query(Q, k=5), 3)
    v = allowed.verification  # type: ignore[attr-defined]
    s = allowed.plan.summary()  # type: ignore[attr-defined]
    rows.append(
        [
            f"allowed links (12 nearest + 4 beacons), N = {m}",
            t_allowed,
            mem,
            t_base,
            t_allowed / t_base,
            v.converges,
            v.kernel_residual,
            v.kernel_bound_ratio,
            s["max_depth"],
            s["max_amplification"],
        ]
    )
    body = (
        "Design and verification of `affine_formation` in 3-D on random points in a cube "
        "(median of 3 runs; peak memory traced in one run).  Baseline in the same run: a "
        "k-d tree of the same points queried for every point's 5 nearest neighbours.  "
        "Residual: `‖M [P 1]‖_F / (‖M‖_F ‖[P 1]‖_F)`; bound ratio: the largest row residual "
        "over its rounding bound (≤ 1 passes).  Shared 2-core machine: noisy.\n\n"
    )
    body += table(
        [
            "design",
            "time (s)",
            "peak memory (MB)",
            "k-d tree 5-NN (s)",
            "time / k-d tree",
            "converges",
            "kernel residual",
            "bound ratio",
            "depth",
            "max amplification",
        ],
        rows,
    )
    X0 = np.random.default_rng(1).normal(scale=50, size=(n, 3))
    start = time.perf_counter()
    traj, mem = _peak(lambda: simulate_affine(pinned, X0, t_end=60.0, samples=11))
    t_sim = time.perf_counter() - start
    target = 2.0 * P @ pose["rotation"].T + np.asarray(pose["translation"])  # type: ignore[union-attr]
    err = float(np.abs(traj.final - target).max())  # type: ignore[attr-defined]
    body += "\n\n" + table(
        ["trajectory", "time (s)", "peak memory (MB)", "largest error of X(60) against the copy"],
        [[f"pinned N = {n}, 11 samples to t = 60 (expm_multiply)", t_sim, mem, err]],
    )
    report("affine", "Affine formations in 3-D: 10⁵ agents designed and verified", body)


if __name__ == "__main__":
    main()
