"""Convex topology design (cvxpy + Clarabel): eigenvalue choice, certified repair, design.

Three tables, compile and solve time printed separately (cvxpy's
``compilation_time`` and Clarabel's own ``solve_time``), each against a
baseline measured in the same run:

- ``choose_eigenvalues`` at n = 50, 100, 200 with 5n requested zeros, against
  one :func:`designer.assign` with the true eigenvalues (the exact recompute
  that every choice ends with).  Instance: star eigenvectors mixed by random
  orthogonal matrices inside groups of 7 columns, one eigenvalue per group:
  every requested zero is a genuine constraint (its Theorem 2 coefficients are
  nonzero) that only group-wise equal eigenvalues satisfy.
- ``convex_repair`` (Gershgorin and Lyapunov) at n = 10, 20, 40 (and 100 for
  Gershgorin), 3 forbidden edges, against the paper's pseudo-inverse repair of
  the same gain (time and Frobenius change).  Nominal: ``assign`` on the same
  kind of eigenvectors with distinct eigenvalues (sparse closed loop, real).
- ``design_topology`` on a random allowed graph (ring plus 3 random in-edges per
  node) at n = 10, 20, 40 (and 100 for Gershgorin), against the spanning-tree
  closed form it starts from (time and ‖F‖).

Targets (issue 5): n = 200 eigenvalue choice < 2 s; n = 100 Gershgorin repair
and design < 5 s; n = 40 Lyapunov design < 10 s.  The machine is shared with
other test runs: timings are noisy.
"""

from __future__ import annotations

import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks._common import report, table  # noqa: E402
from designer import (  # noqa: E402
    assign,
    choose_eigenvalues,
    convex_repair,
    design_topology,
    edge_coefficients,
    gain_from_closed_loop,
    repair,
    spanning_tree,
    tree,
)
from designer.agents import Agents  # noqa: E402


def _timed(fn, repeats: int = 3):
    """(median wall time, last result) over ``repeats`` runs."""
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times)), out


def _mixed_star(n: int, rng: np.random.Generator, group: int = 7, distinct: bool = False):
    """Star eigenvectors mixed inside groups; one eigenvalue per group (or distinct ones)."""
    f = rng.uniform(0.5, 2.0, n)
    V = np.eye(n)
    V[:, 0] = f
    lam = np.zeros(n)
    cols = rng.permutation(np.arange(1, n))
    for start in range(0, n - 1, group):
        c = cols[start : start + group]
        Q, _ = np.linalg.qr(rng.standard_normal((c.size, c.size)))
        V[:, c] = V[:, c] @ Q
        lam[c] = -rng.uniform(1.0, 3.0, c.size) if distinct else -rng.uniform(1.0, 3.0)
    return f, V, lam


def bench_choose(sizes=(50, 100, 200)) -> str:
    rows = []
    for n in sizes:
        rng = np.random.default_rng(n)
        f, V, lam = _mixed_star(n, rng)
        M = V @ np.diag(lam) @ np.linalg.inv(V)
        zero = np.abs(M) <= 1e-12 * np.abs(M).max()
        np.fill_diagonal(zero, False)
        t, s = np.nonzero(zero)
        coeffs = edge_coefficients(V, list(zip(s.tolist(), t.tolist(), strict=True)))
        genuine = np.flatnonzero(np.abs(coeffs).max(axis=1) > 1e-12)
        pick = rng.permutation(genuine)[: 5 * n]
        zeros = [(int(s[k]), int(t[k])) for k in pick]
        a, b = np.zeros(n), np.ones(n)
        base, _ = _timed(lambda: assign(np.zeros((n, n)), np.eye(n), lam, V))  # noqa: B023
        budget = float(np.linalg.norm(M))
        for objective, kw in (("gain", {"margin": 0.5}), ("margin", {"max_gain": budget})):
            wall, out = _timed(
                lambda: choose_eigenvalues(a, b, V, zero_edges=zeros, objective=objective, **kw)  # noqa: B023
            )
            Mc = out.closed_loop
            worst = max(abs(Mc[tt, ss]) for ss, tt in zeros) / np.abs(Mc).max()
            rows.append(
                [
                    n,
                    len(zeros),
                    objective,
                    wall,
                    out.solver.compile_time,
                    out.solver.solve_time,
                    out.solver.iterations,
                    base,
                    wall / base,
                    out.verification.margin,
                    f"{worst:.1e}",
                    out.verification.converges,
                ]
            )
    return table(
        [
            "n",
            "zeros",
            "objective",
            "total s",
            "compile s",
            "solve s",
            "iters",
            "assign s",
            "× assign",
            "margin",
            "max |M_ij|/‖M‖ (zeros)",
            "converges",
        ],
        rows,
    )


def _safe_forbidden(nominal, rng: np.random.Generator, k: int) -> list[tuple[int, int]]:
    """k edges whose removal keeps a spanning tree (edges inside the mixing groups)."""
    M = nominal.closed_loop
    edges = [(s, t) for s, t in nominal.graph.edges if s != 0 and abs(M[t, s]) > 1e-6]
    pick = rng.permutation(len(edges))[:k]
    return [edges[i] for i in pick]


def bench_repair(
    cases=((10, "g"), (10, "l"), (20, "g"), (20, "l"), (40, "g"), (40, "l"), (100, "g")),
) -> str:
    rows = []
    for n, cert in cases:
        certificate = "gershgorin" if cert == "g" else "lyapunov"
        rng = np.random.default_rng(1000 + n)
        f, V, lam = _mixed_star(n, rng, distinct=True)
        a, b = np.zeros(n), np.ones(n)
        nominal = assign(np.zeros((n, n)), np.eye(n), lam, V)
        forbidden = _safe_forbidden(nominal, rng, 3)
        base, paper = _timed(partial(repair, a, b, nominal, forbidden))
        repeats = 1 if n >= 40 else 3
        run = partial(
            convex_repair, a, b, nominal.gain, f, forbidden, certificate=certificate, eigenvectors=V
        )
        wall, out = _timed(run, repeats)
        rows.append(
            [
                n,
                certificate,
                nominal.graph.edge_count,
                wall,
                out.solver.compile_time,
                out.solver.solve_time,
                out.solver.iterations,
                base,
                wall / base,
                out.change,
                paper.change,
                paper.verification.converges,
                out.verification.margin,
                out.verification.converges,
            ]
        )
    return table(
        [
            "n",
            "certificate",
            "edges",
            "total s",
            "compile s",
            "solve s",
            "iters",
            "pinv s",
            "× pinv",
            "‖ΔF‖ convex",
            "‖ΔF‖ pinv",
            "pinv converges",
            "margin",
            "converges",
        ],
        rows,
    )


def _allowed(n: int, rng: np.random.Generator) -> list[tuple[int, int]]:
    edges = set()
    for i in range(n):
        edges.add(((i + 1) % n, i))
        edges.add((i, (i + 1) % n))
        for j in rng.choice(n, 3, replace=False):
            if int(j) != i:
                edges.add((int(j), i))
    return sorted(edges)


def bench_design(
    cases=((10, "g"), (10, "l"), (20, "g"), (20, "l"), (40, "g"), (40, "l"), (100, "g")),
) -> str:
    rows = []
    for n, cert in cases:
        certificate = "gershgorin" if cert == "g" else "lyapunov"
        rng = np.random.default_rng(2000 + n)
        allowed = _allowed(n, rng)
        f = rng.uniform(0.5, 2.0, n)
        a, b = np.zeros(n), np.ones(n)

        def start_only():
            parent, root = spanning_tree(n, allowed)  # noqa: B023
            loop = tree(f, parent, root=root)  # noqa: B023
            return gain_from_closed_loop(Agents(a=a, b=b), loop.closed_loop)  # noqa: B023

        base, _ = _timed(start_only)
        repeats = 1 if n >= 40 else 3
        wall, out = _timed(
            lambda: design_topology(a, b, f, allowed_edges=allowed, certificate=certificate),  # noqa: B023
            repeats,
        )
        stats = out.extras["solver"]
        rows.append(
            [
                n,
                certificate,
                len(allowed),
                wall,
                stats.compile_time,
                stats.solve_time,
                stats.iterations,
                base,
                wall / base,
                out.extras["gain_norm"],
                out.extras["start"]["gain_norm"],
                out.graph.edge_count,
                out.verification.margin,
                out.verification.converges,
            ]
        )
    return table(
        [
            "n",
            "certificate",
            "allowed",
            "total s",
            "compile s",
            "solve s",
            "iters",
            "tree s",
            "× tree",
            "‖F‖",
            "‖F‖ tree start",
            "edges used",
            "margin",
            "converges",
        ],
        rows,
    )


def main() -> None:
    body = "\n\n".join(
        [
            "**choose_eigenvalues** (5n requested zeros; Frobenius gain)\n\n" + bench_choose(),
            "**convex_repair** (3 forbidden edges, alpha = 0.5) vs the paper's pseudo-inverse\n\n"
            + bench_repair(),
            "**design_topology** (objective gain, alpha = 0.5) vs its spanning-tree start\n\n"
            + bench_design(),
        ]
    )
    body += (
        "\n\nTimes are medians of 3 runs (1 run for n ≥ 40 repairs and designs) on a machine "
        "shared with other test runs, so they are noisy; compile is cvxpy's "
        "`compilation_time`, solve is Clarabel's."
    )
    report(
        "optimize",
        "Convex topology design (cvxpy + Clarabel)",
        body,
        runs="medians of 3 runs, 1 run for n ≥ 40 repairs and designs",
    )


if __name__ == "__main__":
    main()
