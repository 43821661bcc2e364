"""This project against its peers, in one table (issue 8, item 6).

One problem per size, the paper's Table setting: n heterogeneous first-order
agents ``ẋᵢ = aᵢxᵢ + bᵢuᵢ`` (diagonal A, B) and the star formation
eigenstructure (eq. (star eig): ``f`` for the eigenvalue 0, unit vectors for
the others, distinct eigenvalues ``0, −1, …, −(n−1)``).  Timed here, in the same
process and run:

- **LAPACK solve**: one ``numpy.linalg.solve`` of an n×n complex system with n
  right-hand sides — the unavoidable core of ``F = W V⁻¹``; every ratio is
  against it;
- ``designer.assign`` (the full gain with its verification: residual,
  cond(V), graph) and ``designer.hierarchical`` (the paper's Section V with
  balanced star groups, sparse, verified by structure);
- the paper's own centralized procedure (Section II: an SVD kernel of
  ``[λI − A, B]`` per eigenvalue, O(n⁴); ``benchmarks/baselines.py``), run in
  full up to a time budget and extrapolated beyond it;
- ``scipy.signal.place_poles`` and python-control's ``control.place`` (a
  wrapper of the former with the Tits–Yang method): they place *eigenvalues
  only* — no eigenvectors, hence no formation and no topology — and need a real
  self-conjugate set, so they get the same agents with the real poles
  ``−1, …, −n``.

The paper's published seconds (Matlab R2014b, i7-4510U laptop; docs/theory.md §8) are
quoted next to them.  Medians of several runs; the machine is shared with other
engineers' test runs, so absolute times are noisy — the ratios are measured in
the same run.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

# one BLAS thread, as the service runs (FORMATION_BLAS_THREADS): on two shared cores a
# multithreaded OpenBLAS makes small factorizations orders of magnitude slower under load
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import control  # noqa: E402
from _common import median_time, report, table  # noqa: E402
from baselines import moore_time  # noqa: E402
from scipy.signal import place_poles  # noqa: E402

from designer import assign, hierarchical  # noqa: E402

SIZES = (100, 500, 900, 1000)
#: the paper's Table (docs/theory.md §8): n → (centralized, hierarchical) seconds
PAPER = {100: (0.398, 0.027), 500: (57.308, 0.179), 900: (552.8419, 0.394), 1000: (1068.729, 0.525)}
#: the paper's O(n⁴) procedure runs in full only below this many seconds (else extrapolated)
MOORE_BUDGET = 20.0


def problem(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(n)
    a = rng.uniform(-1.0, 2.0, size=n)
    b = rng.uniform(0.5, 2.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    f = np.exp(2j * np.pi * np.arange(n) / n) * (1.0 + 0.2 * rng.uniform(size=n))
    V = np.eye(n, dtype=np.complex128)
    V[:, 0] = f
    lam = -np.arange(n, dtype=np.complex128)
    return a, b, f, V, lam


def load() -> str:
    try:
        one, five, _ = os.getloadavg()
    except OSError:  # pragma: no cover - not on Linux
        return "unknown"
    return f"{one:.1f} (1 min), {five:.1f} (5 min)"


def main() -> None:
    rows = []
    checks = []
    load_before = load()
    for n in SIZES:
        a, b, f, V, lam = problem(n)
        A, B = np.diag(a), np.diag(b)
        rng = np.random.default_rng(n + 1)
        W = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
        repeats = 5 if n <= 500 else 3
        t_solve = median_time(lambda: np.linalg.solve(V, W), repeats)  # noqa: B023
        t_assign = median_time(lambda: assign(A, B, lam, V), repeats)  # noqa: B023
        t_hier = median_time(lambda: hierarchical(a, b, f), repeats)  # noqa: B023
        result = assign(A, B, lam, V)
        design = hierarchical(a, b, f)
        t_moore, estimated, F_moore = moore_time(A, B, lam, V, budget=MOORE_BUDGET)
        poles = -np.arange(1.0, n + 1.0)
        t_pp = median_time(lambda: place_poles(A, B, poles), 3, warmup=0)  # noqa: B023
        t_ct = median_time(lambda: control.place(A, B, poles), 3, warmup=0)  # noqa: B023
        placed = place_poles(A, B, poles)
        pole_error = float(np.max(np.abs(np.sort(placed.computed_poles.real) - np.sort(poles))))
        paper_central, paper_hier = PAPER[n]
        moore_cell = f"{t_moore:.3g}" + (" (est.)" if estimated else "")
        rows.append(
            [
                n,
                t_solve,
                t_assign,
                f"{t_assign / t_solve:.2g}×",
                t_hier,
                f"{t_hier / t_solve:.2g}×",
                moore_cell,
                f"{t_moore / t_solve:.3g}×",
                paper_central,
                paper_hier,
                t_pp,
                f"{t_pp / t_solve:.2g}×",
                t_ct,
                f"{t_ct / t_solve:.2g}×",
            ]
        )
        agree = ""
        if F_moore is not None:
            gap = np.linalg.norm(F_moore - result.gain) / np.linalg.norm(result.gain)
            agree = f"; paper's procedure vs assign ‖ΔF‖/‖F‖ = {gap:.1e}"
        checks.append(
            f"n = {n}: assign residual {result.residual:.1e}, cond(V) {result.condition:.2g}; "
            f"hierarchical converges={design.verification.converges} "
            f"(‖Mf‖/(‖M‖‖f‖) = {design.verification.formation_residual:.1e}); "
            f"place_poles max pole error {pole_error:.1e}{agree}"
        )
    body = table(
        [
            "n",
            "LAPACK solve (s)",
            "assign (s)",
            "assign / solve",
            "hierarchical (s)",
            "hier. / solve",
            "paper's procedure here (s)",
            "paper's proc. / solve",
            "paper: centralized (s)",
            "paper: hierarchical (s)",
            "place_poles (s)",
            "place_poles / solve",
            "control.place (s)",
            "control.place / solve",
        ],
        rows,
    )
    body += (
        "\n\nWhat is compared. *LAPACK solve*: one `numpy.linalg.solve(V, W)`, complex n×n with "
        "n right-hand sides, the core of `F = W V⁻¹` (the baseline of every ratio). *assign*: "
        "the gain for the full eigenstructure (eigenvalues and eigenvectors) with its "
        "verification (residual on the returned gain, cond(V), graph). *hierarchical*: Section V "
        "with balanced star groups (about √n groups), Erratum 1 fixed, sparse, verified by "
        "structure. *paper's procedure here*: Section II as the paper runs it (one SVD kernel per "
        f'eigenvalue, O(n⁴)) on the same dense A, B; "(est.)" = longer than {MOORE_BUDGET:.0f} s, '
        "so a few kernels were timed and multiplied by n (all kernels have the same size). "
        "*paper*: the published Table (Matlab R2014b, i7-4510U; docs/theory.md §8). "
        "*place_poles* and "
        "*control.place* (python-control, which wraps `place_poles` with the Tits–Yang method) "
        "place **eigenvalues only** — no eigenvectors, so neither the formation nor the "
        "topology is assigned — and need real poles here (−1 … −n); each ran 3 times, "
        "no warm-up.\n\n"
        + "\n".join(f"- {line}" for line in checks)
        + f"\n\nLoad average before the run: {load_before}; after: {load()} (2 shared cores; "
        "other engineers' test suites were running). BLAS threads: "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}. "
        f"python-control {control.__version__}. Run at {time.strftime('%Y-%m-%d %H:%M')}."
    )
    report("peers", "This project against its peers (issue 8, item 6)", body)


if __name__ == "__main__":
    main()
