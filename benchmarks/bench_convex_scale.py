"""Convex design at the size of real teams: the sparse scaled-Gershgorin certificate.

Instances (issue 12): random geometric communication graphs (n points uniform in
the unit square, radius for a mean degree of 6, both directions allowed; the few
components the radius leaves apart, about n e⁻⁶ isolated points, are joined by
the edges of a Euclidean minimum spanning tree), heterogeneous agents ``a ~ U(−1, 1)``,
``b ~ U(0.5, 2)``, ``f`` = the positions (complex), ``α = 0.5``.

Each size runs in its own process (peak resident memory is that process's
``ru_maxrss``; cvxpy is imported before the clock starts).  Columns:

- seconds: median wall time of :func:`designer.design_topology` over the runs
  (the machine is shared: medians, and the growth ratio ``t(10n)/t(n)``
  measured in the same run);
- certified: the rate the certificate proves on the returned numbers (with
  rounding bounds); eigen-check: ``−max Re λ`` of the non-formation
  eigenvalues found independently (dense ``eig`` for n ≤ 300, shift-invert
  Arnoldi above);
- ‖F‖ against the spanning-tree start's; links used of the allowed edges.

The previous dense model (``certificate="gershgorin"``, the eigen-coordinate
map) runs beside it at n = 100 only, with a 60 s time limit: what it returns and
how long it takes.  A second table: the sparse repair of 3 forbidden edges on the
1000-agent design (``hops=1``).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks._common import report, table  # noqa: E402

SIZES = (100, 1000, 10_000)
RUNS = {100: 3, 1000: 3, 10_000: 1}

CHILD = r"""
import json, resource, statistics, sys, time
import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree
import cvxpy  # imported before the clock
import designer

n, runs, certificate, mode = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
rng = np.random.default_rng(n)
pos = rng.uniform(0, 1, (n, 2))
tree_ = cKDTree(pos)
pairs = tree_.query_pairs(np.sqrt(6.0 / (np.pi * n)), output_type="ndarray")
# at mean degree 6 about n e^-6 points are isolated: join the components by the edges of a
# Euclidean minimum spanning tree (of the 8-nearest-neighbour graph) that the radius misses
dist, nbr = tree_.query(pos, k=9)
knn = sp.csr_array((dist[:, 1:].ravel() + 1e-12, (np.repeat(np.arange(n), 8), nbr[:, 1:].ravel())),
                   shape=(n, n))
mst = sp.coo_array(sp.csgraph.minimum_spanning_tree(knn))
pairs = np.unique(np.sort(np.concatenate([pairs, np.column_stack([mst.row, mst.col])]), axis=1),
                  axis=0)
edges = np.concatenate([pairs, pairs[:, ::-1]])
adj = sp.csr_array((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
assert sp.csgraph.connected_components(adj, directed=False)[0] == 1
a, b = rng.uniform(-1, 1, n), rng.uniform(0.5, 2, n)
f = pos[:, 0] + 1j * pos[:, 1]
allowed = [tuple(e) for e in edges.tolist()]
times = []
for _ in range(runs):
    t = time.perf_counter()
    d = designer.design_topology(a, b, f, allowed_edges=allowed, certificate=certificate,
                                 time_limit=60.0)
    times.append(time.perf_counter() - t)
out = {
    "n": n, "edges": len(allowed), "seconds": statistics.median(times),
    "improved": bool(d.extras.get("improved")), "converges": bool(d.verification.converges),
    "certified": d.extras["certificate"].get("certified_rate"),
    "eigen_check": d.extras["certificate"].get("eigen_check", d.verification.margin),
    "gain": d.extras["gain_norm"], "start": d.extras["start"]["gain_norm"],
    "links": int(d.extras.get("links", len(d.graph.edges))),
    "status": d.extras["solver"].status if d.extras["solver"] is not None else None,
}
if mode == "repair":
    F = sp.csr_array(d.gain)
    C = sp.coo_array(F)
    off = C.row != C.col
    indeg = np.bincount(C.row[off], minlength=n)
    root = d.extras["certificate"]["root"]
    def reaches_all(removed):
        keep = off & ~np.isin(C.row * n + C.col, [t * n + s for s, t in removed])
        g = sp.csr_array((np.ones(int(keep.sum())), (C.col[keep], C.row[keep])), shape=(n, n))
        return sp.csgraph.breadth_first_order(g, root, return_predecessors=False).size == n

    forbidden = []
    for i in np.argsort(-indeg, kind="stable"):
        if i == root or len(forbidden) == 3:
            continue
        here = off & (C.row == i)
        edge = (int(C.col[here][np.argmax(np.abs(C.data[here]))]), int(i))
        if reaches_all(forbidden + [edge]):  # the heaviest in-edge that keeps a spanning tree
            forbidden.append(edge)
    times = []
    for _ in range(3):
        t = time.perf_counter()
        r = designer.repair(a, b, d, forbidden, method="convex", hops=1)
        times.append(time.perf_counter() - t)
    out["repair"] = {
        "seconds": statistics.median(times), "change": r.change,
        "certified": r.certificate["certified_rate"], "target": r.certificate["target_rate"],
        "variable_rows": int(len(r.certificate["variable_rows"])),
        "converges": bool(r.verification.converges),
    }
out["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps(out))
"""


def run(n: int, runs: int, certificate: str, mode: str = "design") -> dict:
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(n), str(runs), certificate, mode],
        capture_output=True,
        text=True,
        check=False,
        cwd=Path(__file__).resolve().parent.parent,
    )
    if done.returncode:
        raise RuntimeError(f"n = {n} ({certificate}, {mode}) failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    results = {}
    rows = []
    for n in SIZES:
        r = run(n, RUNS[n], "sparse_gershgorin", "repair" if n == 1000 else "design")
        results[n] = r
        print(json.dumps(r), flush=True)
        rows.append(
            [
                n, r["edges"], "sparse_gershgorin", r["seconds"], r["rss_mb"], r["certified"],
                r["eigen_check"], r["gain"], r["start"], r["links"],
                "yes" if r["improved"] else f"no ({r['status']})",
            ]
        )  # fmt: skip
    try:
        dense = run(100, 1, "gershgorin")
        dense_row = [
            100, dense["edges"], "gershgorin (dense, previous)", dense["seconds"],
            dense["rss_mb"], dense["certified"], dense["eigen_check"], dense["gain"],
            dense["start"], dense["links"],
            "yes" if dense["improved"] else f"no ({dense['status']})",
        ]  # fmt: skip
    except RuntimeError as err:  # the previous model may fail outright: say how
        last = str(err).strip().splitlines()[-1][:90]
        dense_row = [100, results[100]["edges"], "gershgorin (dense, previous)"]
        dense_row += [float("nan")] * 7 + [f"failed: {last}"]
    rows.insert(1, dense_row)
    growth = results[10_000]["seconds"] / results[1000]["seconds"]
    body = table(
        [
            "n", "allowed edges", "certificate", "seconds", "peak RSS (MB)", "certified rate",
            "eigen-check rate", "‖F‖", "‖F‖ tree start", "links used", "improved",
        ],
        rows,
    )  # fmt: skip
    rep = results[1000]["repair"]
    body += (
        f"\n\nGrowth t(10⁴)/t(10³) = {growth:.1f}× (target ≤ 12×).\n\n"
        + table(
            [
                "repair (n = 1000, 3 forbidden edges)",
                "seconds",
                "variable rows",
                "‖F̂ − F‖",
                "certified rate",
                "converges",
            ],
            [
                [
                    "sparse_gershgorin, hops = 1",
                    rep["seconds"],
                    rep["variable_rows"],
                    rep["change"],
                    rep["certified"],
                    rep["converges"],
                ]
            ],
        )  # fmt: skip
    )
    report("convex_scale", "Convex design at scale (random geometric graphs, α = 0.5)", body)


if __name__ == "__main__":
    main()
