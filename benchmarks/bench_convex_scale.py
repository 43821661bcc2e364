"""Convex design at the size of real teams: the sparse scaled-Gershgorin certificate.

Instances (issue 12): random geometric communication graphs (n points uniform in
the unit square, radius for a mean degree of 6, both directions allowed; the few
components the radius leaves apart, about n e⁻⁶ isolated points, are joined by
the edges of a Euclidean minimum spanning tree), heterogeneous agents ``a ~ U(−1, 1)``,
``b ~ U(0.5, 2)``, ``f`` = the positions (complex), ``α = 0.5``.

Each row runs in its own process (peak resident memory is the largest
``ru_maxrss`` of that process and its worker processes; cvxpy and Clarabel are
imported before the clock starts).  Columns:

- seconds: median wall time of :func:`designer.design_topology` over the runs
  (the machine is shared: medians, and the growth ratio ``t(10⁴)/t(10³)``
  measured in the same run);
- certified: the rate the certificate proves on the returned numbers (with
  rounding bounds); eigen-check: ``−max Re λ`` of the non-formation
  eigenvalues found independently (dense ``eig`` for n ≤ 300, shift-invert
  Arnoldi on the balanced loop above);
- ‖F‖ against the spanning-tree start's; links used of the allowed edges.

n = 10⁵ runs by groups (``group_size=2000``, the default process pool of two
workers).  The previous dense model (``certificate="gershgorin"``, the
eigen-coordinate map) runs beside it at n = 100 only, with a 60 s time limit:
what it returns and how long it takes (at n = 1000 its map alone would be
dense 10⁶ × 6000).  Two more tables: the objectives at n = 1000, and the sparse
repair of 3 forbidden edges on the 1000-agent design (``hops=1``).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks._common import report, table  # noqa: E402

SIZES = (100, 1000, 10_000)
RUNS = {100: 3, 1000: 3, 10_000: 1}
GROUPED = 100_000
GROUP_SIZE = 2000

CHILD = r"""
import json, resource, statistics, sys, time

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree


def instance(n):
    rng = np.random.default_rng(n)
    pos = rng.uniform(0, 1, (n, 2))
    tree_ = cKDTree(pos)
    pairs = tree_.query_pairs(np.sqrt(6.0 / (np.pi * n)), output_type="ndarray")
    # at mean degree 6 about n e^-6 points are isolated: join the components by the edges of a
    # Euclidean minimum spanning tree (of the 8-nearest-neighbour graph) that the radius misses
    dist, nbr = tree_.query(pos, k=9)
    knn = sp.csr_array((dist[:, 1:].ravel() + 1e-12,
                        (np.repeat(np.arange(n), 8), nbr[:, 1:].ravel())), shape=(n, n))
    mst = sp.coo_array(sp.csgraph.minimum_spanning_tree(knn))
    pairs = np.unique(np.sort(np.concatenate([pairs, np.column_stack([mst.row, mst.col])]),
                              axis=1), axis=0)
    edges = np.concatenate([pairs, pairs[:, ::-1]])
    adj = sp.csr_array((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    assert sp.csgraph.connected_components(adj, directed=False)[0] == 1
    a, b = rng.uniform(-1, 1, n), rng.uniform(0.5, 2, n)
    f = pos[:, 0] + 1j * pos[:, 1]
    return a, b, f, edges  # a (k, 2) array of (source, target)


def summary(d, allowed, times):
    return {
        "n": d.formation.size, "edges": len(allowed), "seconds": statistics.median(times),
        "improved": bool(d.extras.get("improved")), "converges": bool(d.verification.converges),
        "certified": d.extras["certificate"].get("certified_rate"),
        "eigen_check": d.extras["certificate"].get("eigen_check", d.verification.margin),
        "gain": d.extras["gain_norm"], "start": d.extras["start"]["gain_norm"],
        "links": int(d.extras.get("links", len(d.graph.edges))),
        "status": d.extras["solver"].status if d.extras["solver"] is not None else None,
        "groups": len(d.extras.get("groups", ())),
    }


def main():
    import cvxpy  # noqa: F401  (imported before the clock, as the library does lazily)
    import clarabel  # noqa: F401
    import designer

    n, runs, certificate, mode = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4]
    a, b, f, allowed = instance(n)
    extra = {"group_size": int(sys.argv[5])} if mode == "groups" else {}
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        d = designer.design_topology(a, b, f, allowed_edges=allowed, certificate=certificate,
                                     time_limit=120.0, **extra)
        times.append(time.perf_counter() - t)
    out = summary(d, allowed, times)
    if mode == "objectives":
        gain = d.extras["gain_norm"]
        out["objectives"] = []
        for objective, kw in (("margin", {"max_gain": gain}), ("margin", {"max_gain": 2 * gain}),
                              ("links", {}), ("cost", {})):
            t = time.perf_counter()
            o = designer.design_topology(a, b, f, allowed_edges=allowed, objective=objective,
                                         time_limit=120.0, **kw)
            out["objectives"].append({
                "objective": objective, "bound": kw.get("max_gain"),
                "seconds": time.perf_counter() - t,
                "certified": o.extras["certificate"]["certified_rate"],
                "gain": o.extras["gain_norm"], "links": int(o.extras["links"]),
                "link_cost": o.extras.get("link_cost"),
                "converges": bool(o.verification.converges),
                "improved": bool(o.extras["improved"]),
            })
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
    out["rss_mb"] = max(resource.getrusage(who).ru_maxrss
                        for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)) / 1024
    print(json.dumps(out))


if __name__ == "__main__":  # the grouped run's pool workers start by spawn and import this file
    main()
"""


def run(n: int, runs: int, certificate: str, mode: str = "design", *extra: str) -> dict:
    # a file, not -c: the process pool of the grouped run starts its workers by spawn,
    # which re-imports the main module
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder) / "convex_scale_child.py"
        script.write_text(CHILD, encoding="utf-8")
        done = subprocess.run(
            [sys.executable, str(script), str(n), str(runs), certificate, mode, *extra],
            capture_output=True,
            text=True,
            check=False,
            cwd=Path(__file__).resolve().parent.parent,
        )
    if done.returncode:
        raise RuntimeError(f"n = {n} ({certificate}, {mode}) failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _row(r: dict, certificate: str) -> list:
    return [
        r["n"], r["edges"], certificate, r["seconds"], r["rss_mb"], r["certified"],
        r["eigen_check"], r["gain"], r["start"], r["links"],
        "yes" if r["improved"] else f"no ({r['status']})",
    ]  # fmt: skip


def main() -> None:
    results = {}
    rows = []
    for n in SIZES:
        r = run(n, RUNS[n], "sparse_gershgorin", "repair" if n == 1000 else "design")
        results[n] = r
        print(json.dumps(r), flush=True)
        rows.append(_row(r, "sparse_gershgorin"))
    grouped = run(GROUPED, 1, "auto", "groups", str(GROUP_SIZE))
    print(json.dumps(grouped), flush=True)
    rows.append(_row(grouped, f"sparse_gershgorin by {grouped['groups']} groups (2 workers)"))
    try:
        dense = run(100, 1, "gershgorin")
        dense_row = _row(dense, "gershgorin (dense, previous)")
    except RuntimeError as err:  # the previous model may fail outright: say how
        last = str(err).strip().splitlines()[-1].removeprefix("designer.errors.")
        last = last.split(": Solver ")[0].split(". Try")[0][:100].replace("|", "/")
        dense_row = [100, results[100]["edges"], "gershgorin (dense, previous)"]
        dense_row += [float("nan")] * 7 + [f"failed: {last}"]
    rows.insert(1, dense_row)
    objectives = run(1000, 1, "sparse_gershgorin", "objectives")
    print(json.dumps(objectives), flush=True)
    growth = results[10_000]["seconds"] / results[1000]["seconds"]
    memory = results[10_000]["rss_mb"] / results[1000]["rss_mb"]
    edges = results[10_000]["edges"] / results[1000]["edges"]
    body = table(
        [
            "n", "allowed edges", "certificate", "seconds", "peak RSS (MB)", "certified rate",
            "eigen-check rate", "‖F‖", "‖F‖ tree start", "links used", "improved",
        ],
        rows,
    )  # fmt: skip
    body += (
        f"\n\nGrowth t(10⁴)/t(10³) = {growth:.1f}× (target ≤ 12×); peak RSS "
        f"×{memory:.1f} for ×{edges:.1f} allowed edges (the RSS includes the interpreter, "
        "numpy, scipy, cvxpy and Clarabel, about 150 MB).\n\n"
    )
    obj_rows = [
        ["gain (smallest ‖F‖ at α)", "", objectives["seconds"], objectives["certified"],
         objectives["gain"], objectives["links"], "", objectives["converges"]],
    ]  # fmt: skip
    for o in objectives["objectives"]:
        name = {
            "margin": "margin (largest rate, ‖F‖ ≤ bound)",
            "links": "links (fewest: reweighted ℓ1, then smallest ‖F‖ on them)",
            "cost": "cost (cheapest: min Σ distance × abs F)",
        }[o["objective"]]
        bound = "" if o["bound"] is None else o["bound"]
        cost = "" if o["link_cost"] is None else o["link_cost"]
        obj_rows.append([name, bound, o["seconds"], o["certified"], o["gain"], o["links"], cost,
                         o["converges"]])  # fmt: skip
    body += table(
        ["objective (n = 1000)", "‖F‖ bound", "seconds", "certified rate", "‖F‖", "links used",
         "Σ distance of links", "verified"],
        obj_rows,
    )  # fmt: skip
    rep = results[1000]["repair"]
    body += "\n\n" + table(
        ["repair (n = 1000, 3 forbidden edges)", "seconds", "variable rows", "‖F̂ − F‖",
         "certified rate", "converges"],
        [["sparse_gershgorin, hops = 1", rep["seconds"], rep["variable_rows"], rep["change"],
          rep["certified"], rep["converges"]]],
    )  # fmt: skip
    counts = ", ".join(f"{k} at n = {n}" for n, k in RUNS.items())
    report(
        "convex_scale",
        "Convex design at scale (random geometric graphs, α = 0.5)",
        body,
        runs=f"runs per design: {counts} (the median), 1 for the other rows",
    )


if __name__ == "__main__":
    main()
