"""Hierarchical synthesis against the paper's centralized procedure (issue 3, item 9).

Random heterogeneous agents (``a ~ U(−2, 2)``, unstable ones included;
``b = ±U(0.5, 2)``) and a random complex formation ``f``.  Columns:

(a) the paper's centralized procedure — a kernel of ``[λI − A, B]`` per
    eigenvalue (Moore), ``O(n⁴)`` — on the star eigenstructure with distinct
    eigenvalues; timed in full when that fits in ~60 s, otherwise extrapolated
    from a few timed kernels (every kernel is the same SVD) and marked "est.";
(b) :func:`designer.assign` on the same centralized problem (dense ``A``, ``B``);
(c) :func:`designer.hierarchical` with dense group and leader designs
    (``local="dense", leaders="dense"``: :func:`designer.assign` per group, the
    paper's own step (i)/(ii), with the leader level for zero drift);
(d) :func:`designer.hierarchical` with the closed-form star groups and leaders
    (the default), sparse, O(n);
then (d) alone at 10⁴, 10⁵, 10⁶ agents with peak memory measured in a fresh
subprocess.  Every design is verified (``verification.converges``) and the
time includes the verification and the graph.  Times are medians of a few runs
on a shared machine: other jobs were running, so expect noise.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

# One BLAS thread unless the caller says otherwise: on a shared, oversubscribed machine
# OpenBLAS's spinning threads slow small SVDs and LUs down by 10–30× and make every
# column noise.  The same setting applies to all columns (and the memory subprocess).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import median_time, report, table  # noqa: E402
from baselines import moore_time  # noqa: E402

from designer import assign, hierarchical  # noqa: E402

#: the paper's Table (Matlab R2014b, i7-4510U laptop), seconds: centralized, hierarchical
PAPER = {100: (0.398, 0.027), 500: (57.308, 0.179), 900: (552.8419, 0.394), 1000: (1068.729, 0.525)}
SIZES = (100, 500, 900, 1000)
LARGE = (10_000, 100_000, 1_000_000)
BASELINE_BUDGET = 60.0  # seconds: the paper's procedure is extrapolated beyond this


def problem(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(n)
    a = rng.uniform(-2.0, 2.0, n)
    b = rng.uniform(0.5, 2.0, n) * rng.choice([-1.0, 1.0], n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    return a, b, f


def star_eigenstructure(f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """eq. (star eig): V = [f, e_2, …, e_n] with distinct eigenvalues (Lemma 1 needs them)."""
    n = f.size
    V = np.eye(n, dtype=np.complex128)
    V[:, 0] = f
    lam = np.r_[0.0, -1.0 - np.arange(n - 1) / n].astype(np.complex128)
    return lam, V


def _status_mib(field: str) -> float:
    """A memory line of /proc/self/status in MiB (VmHWM: this process's peak RSS)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1]) / 1024  # kB
    return float("nan")


def large_child(n: int, repeats: int) -> None:
    """Run in a fresh subprocess: peak memory of one design of n agents, then its timings.

    Every size gets an identical fresh process, so no size inherits another's heap
    (glibc reuses freed blocks below its mmap threshold, which otherwise flatters
    whichever size runs after a larger one).  The first design runs under
    tracemalloc and doubles as the warm-up; ``VmHWM`` (unlike ``ru_maxrss``, which
    survives ``exec`` and so starts at the parent's size) is read right after it.
    Prints one JSON line.
    """
    a, b, f = problem(n)
    before = _status_mib("VmRSS")
    tracemalloc.start()
    design = hierarchical(a, b, f)
    _, traced_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    peak = _status_mib("VmHWM")
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        hierarchical(a, b, f)
        samples.append(time.perf_counter() - start)
    v = design.verification
    print(
        json.dumps(
            {
                "groups": len(design.structure["groups"]),
                "times": samples,
                "rss_peak_mib": peak,
                "rss_before_mib": before,
                "traced_peak_mib": traced_peak / 2**20,
                "nnz": int(design.closed_loop.nnz),
                "converges": bool(v.converges),
                "formation_residual": float(v.formation_residual),
                "margin": float(v.margin),
            }
        )
    )


def centralized_rows() -> tuple[list[list[object]], list[str]]:
    rows: list[list[object]] = []
    notes: list[str] = []
    for n in SIZES:
        a, b, f = problem(n)
        A, B = np.diag(a), np.diag(b)
        lam, V = star_eigenstructure(f)
        t_a, estimated, F_moore = moore_time(
            A, B, lam, V, budget=BASELINE_BUDGET, sample=6 if n <= 500 else 3
        )
        design_b = assign(A, B, lam, V)
        t_b = median_time(lambda: assign(A, B, lam, V), repeats=5)  # noqa: B023
        if F_moore is not None:
            diff = float(np.abs(F_moore - design_b.gain).max() / np.abs(design_b.gain).max())
            notes.append(f"n = {n}: the paper's procedure and `assign` agree to {diff:.1e}.")
        design_c = hierarchical(a, b, f, local="dense", leaders="dense")
        t_c = median_time(
            lambda: hierarchical(a, b, f, local="dense", leaders="dense"),  # noqa: B023
            repeats=5,
        )
        design_d = hierarchical(a, b, f)
        t_d = median_time(lambda: hierarchical(a, b, f), repeats=7)  # noqa: B023
        b_ok = design_b.residual < 1e-9 and design_b.graph.kind == "star"
        converged = (
            f"{'✓' if b_ok else '✗'} "
            f"{'✓' if design_c.verification.converges else '✗'} "
            f"{'✓' if design_d.verification.converges else '✗'}"
        )
        paper_c, paper_h = PAPER[n]
        rows.append(
            [
                n,
                paper_c,
                paper_h,
                f"{t_a:.3g}{' (est.)' if estimated else ''}",
                t_b,
                f"{t_a / t_b:.0f}×",
                t_c,
                t_d,
                f"{t_a / t_d:.0f}×",
                converged,
            ]
        )
        print(f"  n = {n}: done", file=sys.stderr, flush=True)
    return rows, notes


def large_rows() -> tuple[list[list[object]], float]:
    rows: list[list[object]] = []
    times: dict[int, float] = {}
    for n in LARGE:
        repeats = 7 if n < 1_000_000 else 5
        child = subprocess.run(
            [sys.executable, __file__, "--large", str(n), str(repeats)],
            capture_output=True,
            text=True,
            check=True,
        )
        out = json.loads(child.stdout.strip().splitlines()[-1])
        times[n] = statistics.median(out["times"])
        rows.append(
            [
                n,
                out["groups"],
                times[n],
                min(out["times"]),
                out["rss_peak_mib"],
                out["rss_before_mib"],
                out["traced_peak_mib"],
                out["nnz"],
                "✓" if out["converges"] else "✗",
                f"{out['formation_residual']:.1e}",
                out["margin"],
            ]
        )
        print(f"  n = {n}: done", file=sys.stderr, flush=True)
    return rows, times[1_000_000] / times[100_000]


def main() -> None:
    load_before = os.getloadavg()[0]
    central, notes = centralized_rows()
    body = table(
        [
            "agents",
            "paper: centralized (s)",
            "paper: hierarchical (s)",
            "(a) paper's procedure here (s)",
            "(b) `assign` (s)",
            "(a)/(b)",
            "(c) hierarchical, dense groups (s)",
            "(d) hierarchical, star groups (s)",
            "(a)/(d)",
            "verified (b c d)",
        ],
        central,
    )
    body += (
        "\n\n(a) is the paper's Section II procedure (an SVD kernel of `[λI − A, B]` per "
        'eigenvalue, then `F = W V⁻¹`) on dense `A`, `B`; "(est.)" marks sizes where it '
        f"would run longer than {BASELINE_BUDGET:.0f} s: its time is then a few kernels "
        "timed and multiplied by n (all kernels are the same size), plus the final solve. "
        "(b) is one `assign` call on the same problem (star eigenstructure, distinct "
        "eigenvalues). (c) and (d) use the paper's balanced groups (about √n groups of "
        "about √n agents) and design the leader level for zero drift (docs/theory.md §8, "
        "Erratum 1); "
        "every time includes the verification and the graph. Paper columns: Matlab R2014b "
        "on an i7-4510U laptop (docs/theory.md §8)."
    )
    if notes:
        body += "\n\n" + " ".join(notes)
    large, ratio = large_rows()
    body += "\n\n" + table(
        [
            "agents",
            "groups",
            "(d) median (s)",
            "(d) best (s)",
            "peak RSS (MiB)",
            "RSS before (MiB)",
            "peak traced (MiB)",
            "nnz(M)",
            "verified",
            "‖Mf‖/(‖M‖‖f‖)",
            "margin",
        ],
        large,
    )
    body += (
        f"\n\nt(10⁶) / t(10⁵) = {ratio:.1f} (linear growth would be 10; target ≤ 12). "
        "Each size runs in its own fresh process (a first design under tracemalloc as "
        "warm-up, then the timed runs): peak RSS (`VmHWM`) covers everything (interpreter, "
        "numpy/scipy, the inputs and the design), RSS before is that process after imports "
        "and inputs, and peak traced is what tracemalloc saw allocated during the design call."
    )
    body += (
        f"\n\nShared machine: 1-minute load average {load_before:.1f} at the start and "
        f"{os.getloadavg()[0]:.1f} at the end of this run on {os.cpu_count()} cores (other "
        "engineers' test suites were running), so absolute times are inflated and noisy; "
        "the ratios are measured in the same run. BLAS threads: "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}."
    )
    title = "Hierarchical synthesis (docs/theory.md §8) next to the paper's Table"
    report("hierarchical", title, body)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--large":
        large_child(int(sys.argv[2]), int(sys.argv[3]))
    else:
        main()
