""":func:`convex_repair` with the sparse scaled-Gershgorin certificate (docs/theory.md §5).

Only the rows that lose an edge and their ``hops``-hop neighbourhood in the
nominal graph become variables; every other row is a constant.  With the
scaling ``d`` fixed, the disc of row ``i`` involves row ``i`` only, so the model
is O(entries of the variable rows): a repair of a few forbidden edges on a
1000-agent design is a model of a few dozen unknowns.  The scaling is the best
one for the nominal design (the Perron vector of its comparison matrix,
:func:`.sparse_gershgorin.perron_scaling`), which certifies the nominal's fixed
rows at a rate reported as ``nominal_rate``; the repaired design is certified
at the smaller of that and ``alpha``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import breadth_first_order

from ..design import Agents, RepairResult
from ..errors import InfeasibleDesignError, InvalidInputError, SolverError
from ..graph import graph_of
from ..verification import (
    DENSE_CHECK_AGENTS,
    certified_disc_rate,
    diagonal_closed_loop,
    problem1_verification,
    sparse_problem1_verification,
    sparse_rounding_bound,
)
from .sparse_conic import solve_discs
from .sparse_gershgorin import (
    KAPPA,
    ScalingState,
    SparseEntries,
    depth_scaling,
    disc_rates,
    perron_scaling,
)

__all__ = ["repair_sparse", "zero_row_root", "neighbourhood"]


def zero_row_root(M: sp.csr_array) -> int | None:
    """An agent whose row of ``M`` has no off-diagonal entry and a zero diagonal, or None."""
    n = M.shape[0]
    C = sp.coo_array(M)
    off = (C.row != C.col) & (C.data != 0)
    busy = np.zeros(n, dtype=bool)
    busy[C.row[off]] = True
    diag = np.abs(M.diagonal())
    scale = max(1e-300, float(np.abs(M.data).max(initial=0.0)))
    candidates = np.flatnonzero(~busy & (diag <= 1e-12 * scale))
    return int(candidates[0]) if candidates.size == 1 else None


def neighbourhood(M: sp.csr_array, rows: np.ndarray, hops: int) -> np.ndarray:
    """``rows`` and every agent within ``hops`` edges of them (either direction)."""
    n = M.shape[0]
    A = sp.csr_array((M != 0).astype(np.int8))
    A = sp.csr_array(A + A.T)
    reached = np.zeros(n, dtype=bool)
    reached[rows] = True
    frontier = reached.copy()
    for _ in range(hops):
        nxt = (A @ frontier.astype(np.int8)) > 0
        frontier = nxt & ~reached
        reached |= nxt
        if not frontier.any():
            break
    return np.flatnonzero(reached)


def _depth(
    M: sp.csr_array, root: int, removed: frozenset[tuple[int, int]] = frozenset()
) -> np.ndarray:
    """Breadth-first depth from ``root`` in the graph of ``M`` without the ``removed`` edges."""
    n = M.shape[0]
    C = sp.coo_array(M)
    off = (C.row != C.col) & (C.data != 0)
    if removed:
        gone = np.array([(int(s), int(t)) in removed for s, t in zip(C.col, C.row, strict=True)])
        off &= ~gone
    adjacency = sp.csr_array(
        (np.ones(int(off.sum()), dtype=np.int8), (C.col[off], C.row[off])), shape=(n, n)
    )
    order, pred = breadth_first_order(adjacency, root, directed=True, return_predecessors=True)
    depth = np.full(n, n, dtype=np.int64)
    depth[root] = 0
    for i in order[1:]:
        depth[i] = depth[pred[i]] + 1
    return depth


def repair_sparse(
    agents: Agents,
    F: sp.csr_array,
    f: np.ndarray,
    pairs: tuple[tuple[int, int], ...],
    *,
    alpha: float,
    hops: int,
    allow_new_edges: bool,
    tol: float,
    time_limit: float,
    max_iter: int | None = None,
) -> RepairResult:
    """The sparse certified repair (see :func:`designer.optimize.convex_repair`)."""
    assert agents.a is not None and agents.b is not None
    n = F.shape[0]
    real = not (
        (np.iscomplexobj(agents.a) and np.any(np.imag(agents.a)))
        or (np.iscomplexobj(agents.b) and np.any(np.imag(agents.b)))
        or np.any(np.imag(f))
        or (np.iscomplexobj(F.data) and np.any(F.data.imag))
    )
    a = np.real(agents.a).astype(np.float64) if real else np.asarray(agents.a, np.complex128)
    b = np.real(agents.b).astype(np.float64) if real else np.asarray(agents.b, np.complex128)
    F = sp.csr_array(F.real if real else F.astype(np.complex128))
    f_model = f.real.astype(np.complex128) if real else f.astype(np.complex128)
    M0 = diagonal_closed_loop(a, b, F)
    root = zero_row_root(M0)
    if root is None:
        raise InvalidInputError(
            "certificate 'sparse_gershgorin' needs a nominal design with exactly one agent "
            "that listens to nobody (a zero row of M = A + B F: the root); this gain has none "
            "or several. Use certificate='gershgorin' or 'lyapunov' (small n)."
        )
    depth = _depth(M0, root)
    if np.any(depth >= n):
        raise InvalidInputError("the nominal design does not reach every agent from its root.")
    start = depth_scaling(f_model, depth, root)
    scale = perron_scaling(M0, root, start.scale)
    nominal_rate, _ = certified_disc_rate(M0, sparse_rounding_bound(b, F, M0), root, scale.scale)
    # agents whose depth grows without the forbidden edges get their scale times κ per level
    # (an agent that loses its edge from the root cannot be certified at its old scale); the
    # rows that listen to them see new ratios, so they become variables too
    after = _depth(M0, root, frozenset(pairs))
    if np.any(after >= n):
        lost = np.flatnonzero(after >= n)
        raise InfeasibleDesignError(
            f"forbidding these edges leaves agent(s) {lost[:20].tolist()} unreachable from the "
            "root in the nominal pattern: allow_new_edges=True lets the repair use other agents.",
            status="infeasible",
            nodes=lost.tolist(),
            zero_edges=[list(p) for p in pairs],
        )
    moved = np.flatnonzero(after != depth)
    d = scale.scale.copy()
    d[moved] = d[moved] * KAPPA ** (after[moved] - depth[moved]).astype(np.float64)
    scale = ScalingState(
        root, d, scale.how + (f"; {moved.size} agent(s) one level deeper" if moved.size else "")
    )
    targets = np.unique(np.array([t for _, t in pairs], dtype=np.int64))
    targets = targets[targets != root]
    listeners = np.unique(sp.coo_array(M0).row[np.isin(sp.coo_array(M0).col, moved)])
    seeds = np.unique(np.concatenate([targets, moved, listeners]))
    variable = neighbourhood(M0, seeds, hops)
    variable = variable[variable != root]
    is_variable = np.zeros(n, dtype=bool)
    is_variable[variable] = True
    # the entries of the variable rows: nominal pattern (or every pair), minus the forbidden
    C = sp.coo_array(F)
    keep = is_variable[C.row] & (C.row != C.col) & (C.data != 0)
    src, tgt = C.col[keep], C.row[keep]
    if allow_new_edges:
        rr = np.repeat(variable, n)
        cc = np.tile(np.arange(n), variable.size)
        src, tgt = np.concatenate([src, cc]), np.concatenate([tgt, rr])
    forbidden = {(int(s), int(t)) for s, t in pairs}
    mask = np.array([(int(s), int(t)) not in forbidden for s, t in zip(src, tgt, strict=True)])
    src, tgt = src[mask] if src.size else src, tgt[mask] if tgt.size else tgt
    try:
        entries = SparseEntries.build(n, variable, src, tgt, f_model, complex_model=not real)
    except InfeasibleDesignError as err:
        nodes = list(err.details.get("nodes", []))
        raise InfeasibleDesignError(
            f"forbidding these edges leaves agent(s) {nodes[:20]} without an in-edge in the "
            "nominal pattern: allow_new_edges=True lets the repair use other agents.",
            status="infeasible",
            nodes=nodes,
            zero_edges=[list(p) for p in pairs if p[1] in set(nodes)],
        ) from None
    fixed = ~is_variable
    target_rate = min(alpha, nominal_rate) if nominal_rate > 0 else alpha
    F_fixed_rows = sp.csr_array(sp.diags_array(fixed.astype(np.float64)) @ F)
    x, stats, _ = solve_discs(
        entries, a, b, scale, target_rate,
        objective="gain", reference=F, fixed_norm2=0.0, max_gain=None,
        time_limit=time_limit, max_iter=max_iter,
    )  # fmt: skip
    if x is None:
        if stats.status in ("infeasible", "infeasible_inaccurate"):
            rates = disc_rates(M0, root, scale.scale)
            raise InfeasibleDesignError(
                f"no sparse_gershgorin-certified repair with decay rate {target_rate:.4g} "
                f"changes only rows {variable[:20].tolist()} (hops = {hops}): try a larger "
                "hops, allow_new_edges=True, a smaller alpha, or the dense certificates "
                "(small n).",
                status=stats.status,
                zero_edges=[list(p) for p in pairs],
                minimal=False,
                nominal_rate=float(rates.min(initial=np.inf)),
            )
        raise SolverError(
            f"Clarabel stopped without a usable answer of the sparse repair model (status "
            f"{stats.status!r}, time limit {time_limit:g} s): the repair was not done. Give a "
            "longer time_limit or fewer variable rows (hops).",
            status=stats.status,
        )
    z_vals = entries.values(x)
    rows, cols = entries.rows, entries.cols
    Fe = (z_vals - np.where(rows == cols, a[rows], 0.0)) / b[rows]
    Fe = np.where(np.abs(Fe) <= 1e-12 * max(1e-300, float(np.abs(Fe).max())), 0.0, Fe)
    dtype = np.float64 if real else np.complex128
    new_rows = sp.csr_array(
        ((np.real(Fe) if real else Fe).astype(dtype), (rows, cols)), shape=(n, n)
    )
    F_hat = sp.csr_array(F_fixed_rows + new_rows)
    F_hat.eliminate_zeros()
    for s, t in pairs:
        assert F_hat[t, s] == 0
    notes = (
        f"sparse convex repair (sparse_gershgorin, alpha = {target_rate:.6g}) of {len(pairs)} "
        f"edge(s): {variable.size} variable row(s) (hops = {hops}), scaling certified the "
        f"nominal at rate {nominal_rate:.6g}",
    )
    verification, M_hat, rate, lam = sparse_problem1_verification(
        a, b, F_hat, f, root, scale.scale, is_real=real, tol=tol, notes=notes,
        arnoldi=n > DENSE_CHECK_AGENTS,
    )  # fmt: skip
    eigenvalues = lam if lam is not None else np.zeros(0, np.complex128)
    eigenvectors = None
    small = n <= DENSE_CHECK_AGENTS
    if small:
        check, eigenvalues, eigenvectors = problem1_verification(
            M_hat.toarray(), f, is_real=real, tol=tol
        )
        agree = check.margin >= rate * (1 - 1e-4) or not verification.converges
        verification = replace(
            verification,
            converges=bool(verification.converges and check.converges and agree),
            left_eigenvector=check.left_eigenvector,
            notes=verification.notes + (f"dense eigen-solve: margin {check.margin:.6g}",),
        )
    if not verification.converges:
        raise SolverError(
            "the sparse repair's answer fails the check on its returned numbers "
            f"({'; '.join(verification.notes[-2:])}); nothing is returned as certified.",
            status=stats.status,
        )
    delta = sp.csr_array(F_hat - F)
    certificate = {
        "kind": "sparse_gershgorin",
        "alpha": alpha,
        "target_rate": target_rate,
        "certified_rate": rate,
        "nominal_rate": nominal_rate,
        "holds": bool(rate >= target_rate * (1 - 1e-6)),
        "root": int(root),
        "scale": scale.scale,
        "scaling": scale.how,
        "variable_rows": variable,
        "hops": hops,
    }
    return RepairResult(
        method="convex",
        gain=F_hat.toarray() if small else F_hat,  # type: ignore[arg-type]
        original_gain=F.toarray() if small else F,  # type: ignore[arg-type]
        closed_loop=M_hat.toarray() if small else M_hat,  # type: ignore[arg-type]
        eigenvalues=eigenvalues,
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        change=float(spla.norm(delta)) if delta.nnz else 0.0,
        forbidden=pairs,
        certificate=certificate,
        solver=stats,
        eigenvectors=eigenvectors,
    )
