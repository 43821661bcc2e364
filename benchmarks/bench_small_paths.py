"""The designer's n ≤ 16 paths against ``scipy.signal.place_poles`` on the same system (issue 18).

For n = 5, 8 and 16, in the same run and timed interleaved (one call of each in
turn, medians over many rounds, after a warm-up):

- ``formation`` (Problem 1: the closed-form star / cycle / line / binary tree, and
  ``custom`` — ``f`` for the eigenvalue 0 and ``e_1 … e_{n−1}`` for ``−1 … −3``,
  through :func:`designer.assign`), ``rigid_formation`` and ``circular_motion``
  (Problems 2 and 3, two leaders) and ``hierarchical`` (Section V, its default
  balanced star groups under a star of leaders) on diagonal agents
  ``ẋᵢ = aᵢxᵢ + bᵢuᵢ``, against ``place_poles(diag(a), diag(b), poles)`` with
  ``n`` real distinct poles (``place_poles`` places eigenvalues only: the
  formation designs also fix the eigenvectors, verify and build the graph);
- ``assign`` on the system and eigenstructure ``place_poles`` produced —
  ``A = diag(a)``, ``B = diag(b)``, the poles and the eigenvectors of
  ``place_poles``'s own closed loop.  (With fewer inputs than states
  ``place_poles`` iterates on the eigenvector choice, up to ``maxiter``,
  which would make it a slower baseline than the placement itself.)

Every designer call includes its verification on the returned numbers and
the communication graph; ``place_poles`` returns a gain.  The target (issue
18) is a ratio of at most 2.  Shared 2-core machine: absolute times are
noisy, the ratios of interleaved timings much less so.

    python benchmarks/bench_small_paths.py
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.signal import place_poles

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import report, table  # noqa: E402

import designer  # noqa: E402

SIZES = (5, 8, 16)
ROUNDS = 300
WARMUP = 30


def interleaved(a: Callable[[], object], b: Callable[[], object]) -> tuple[float, float]:
    """Median wall times of ``a()`` and ``b()``, called alternately."""
    for _ in range(WARMUP):
        a()
        b()
    ta, tb = [], []
    for _ in range(ROUNDS):
        start = time.perf_counter()
        a()
        ta.append(time.perf_counter() - start)
        start = time.perf_counter()
        b()
        tb.append(time.perf_counter() - start)
    return statistics.median(ta), statistics.median(tb)


def _cases(n: int) -> list[tuple[str, Callable[[], object], Callable[[], object]]]:
    rng = np.random.default_rng(n)
    a = rng.normal(size=n)
    b = rng.uniform(0.5, 2.0, size=n)
    f = np.exp(2j * np.pi * np.arange(n) / n)
    poles = -np.linspace(1.0, 3.0, n)
    A_diag, B_diag = np.diag(a), np.diag(b)
    agents = (a, b)  # the library's one-API form (docs/library.md)
    cases: list[tuple[str, Callable[[], object], Callable[[], object]]] = []
    # a binary tree (agent i listens to (i − 1) // 2), and a custom eigenstructure: f for the
    # eigenvalue 0, the unit vectors e_1 … e_{n−1} for −1 … −3 (a star's, through assign)
    parent = np.array([-1] + [(i - 1) // 2 for i in range(1, n)])
    custom_values = np.concatenate(([0.0], -np.linspace(1.0, 3.0, n - 1)))
    custom_vectors = np.eye(n, dtype=np.complex128)
    custom_vectors[:, 0] = f
    options: dict[str, dict[str, object]] = {
        "star": {},
        "cycle": {},
        "line": {},
        "tree": {"parent": parent},
        "custom": {"eigenvalues": custom_values, "eigenvectors": custom_vectors},
    }
    for topology, extra in options.items():
        design = designer.formation(agents, f, topology=topology, **extra)
        assert design.verification.converges

        def run(topology: str = topology, extra: dict[str, object] = extra) -> object:
            return designer.formation(agents, f, topology=topology, **extra)

        cases.append((f"formation {topology}", run, lambda: place_poles(A_diag, B_diag, poles)))
    for label, design_call in (
        ("rigid", lambda: designer.rigid_formation(agents, f, 2.0)),
        ("circular", lambda: designer.circular_motion(agents, f, 0.5)),
        # Section V with its default ⌊√n⌉ balanced star groups and a star of leaders
        ("hierarchical", lambda: designer.hierarchical(agents, f)),
    ):
        assert design_call().verification.converges
        cases.append((label, design_call, lambda: place_poles(A_diag, B_diag, poles)))
    for label, A, B in (("assign", A_diag, B_diag),):
        placed = place_poles(A, B, poles)
        closed = A - B @ placed.gain_matrix
        lam, V = np.linalg.eig(closed)
        result = designer.assign(A, B, lam, V)
        assert result.residual < 1e-8

        def run_assign(A: np.ndarray = A, B: np.ndarray = B, lam=lam, V=V) -> object:  # noqa: ANN001
            return designer.assign(A, B, lam, V)

        cases.append((label, run_assign, lambda A=A, B=B: place_poles(A, B, poles)))
    return cases


def main() -> None:
    load = os.getloadavg()[0]
    rows = []
    for n in SIZES:
        for label, call, baseline in _cases(n):
            t_call, t_pp = interleaved(call, baseline)
            rows.append([label, n, t_call * 1e3, t_pp * 1e3, t_call / t_pp])
    headers = ["design", "n", "designer (ms)", "place_poles (ms)", "designer / place_poles"]
    body = (
        f"Median wall time of one call, {ROUNDS} rounds alternating the designer call and "
        "`scipy.signal.place_poles` on the same system (after a warm-up).  formation: diagonal "
        "agents, place_poles with n real distinct poles on diag(a), diag(b); assign: the "
        "poles and the eigenvectors of place_poles's own closed loop.  The designer's calls "
        "include their verification and the graph; tree: agent i listens to (i − 1) // 2; "
        "custom: f for the eigenvalue 0 and e_1 … e_{n−1} for −1 … −3 (through assign); rigid and "
        "circular are Problems 2 and 3 (two leaders), hierarchical Section V with its default "
        "balanced star groups, on the same agents.  Target (issue 18): at most 2.  Load "
        f"average at the start of the run: {load:.1f} (2 cores)."
        "\n\n" + table(headers, rows)
    )
    report("small_paths", "The n ≤ 16 paths against place_poles, same system, same run", body)


if __name__ == "__main__":
    main()
