""":func:`design_topology` with the sparse scaled-Gershgorin certificate (docs/theory.md §5, §6).

Everything here is O(allowed edges + n): the spanning-tree start in closed form
(docs/theory.md §4), the disc model of :mod:`.sparse_gershgorin`, and the
verification of :func:`designer.verification.sparse_problem1_verification`
(certificate recomputed on the returned numbers with rounding bounds, plus the
rightmost eigenvalues by shift-invert Arnoldi).  Small teams (n ≤
``DENSE_CHECK_AGENTS``) also get the dense deflated eigen-solve, whose verdict
is then the one returned.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..design import Agents, FormationDesign, SolverStats
from ..errors import InfeasibleDesignError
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
    ScalingState,
    SparseEntries,
    depth_scaling,
    perron_scaling,
)

__all__ = ["design_sparse", "gain_of_entries"]

#: independent entries below this fraction of the largest are set to exact zeros
DROP = 1e-9
#: objective "links": reweighted-ℓ1 solves at the start scaling (before any re-centring round)
REWEIGHT_ROUNDS = 3
#: reweighting's ε, relative to the largest link: wₑ = 1 / (|Fₑ| + ε)
REWEIGHT_EPS = 1e-3
#: objective "links": links below this fraction of the largest are left out of the polish
LINK_DROP = 1e-6


def gain_of_entries(
    entries: SparseEntries, x: np.ndarray, a: np.ndarray, b: np.ndarray, root: int, real: bool
) -> sp.csr_array:
    """``F = (M − diag(a)) / b`` on the model's entries, the root's row ``F_rr = −a_r / b_r``.

    Independent unknowns below ``DROP`` times the largest become exact zeros
    first (the pivots are recomputed from them, so ``M f = 0`` still holds to
    rounding): an interior-point answer leaves 1e-10 on edges it does not use.
    """
    x = np.asarray(x, dtype=np.float64).copy()
    k = entries.T.shape[1]
    z = x[:k] + 1j * x[k:] if entries.complex_model else x
    small = np.abs(z) <= DROP * max(1e-300, float(np.abs(z).max(initial=0.0)))
    x[:k][small] = 0.0
    if entries.complex_model:
        x[k:][small] = 0.0
    M = entries.values(x)
    rows, cols = entries.rows, entries.cols
    F = (M - np.where(rows == cols, a[rows], 0.0)) / b[rows]
    keep = (F != 0) | (rows == cols)
    data = np.concatenate([F[keep], [-a[root] / b[root]]])
    r = np.concatenate([rows[keep], [root]])
    c = np.concatenate([cols[keep], [root]])
    n = entries.n
    dtype = np.float64 if real else np.complex128
    if real:
        data = np.real(data)
    return sp.csr_array((data.astype(dtype), (r, c)), shape=(n, n))


def _found_rate(lam: np.ndarray | None, dense: np.ndarray, root: int, n: int) -> float | None:
    """``−max Re λ`` of the non-formation eigenvalues the independent check found."""
    if n <= DENSE_CHECK_AGENTS and dense.size == n:
        others = np.delete(dense, int(np.argmin(np.abs(dense))))
        return float(-others.real.max()) if others.size else None
    return None if lam is None or lam.size == 0 else float(-lam.real.max())


def _links(F: sp.csr_array) -> int:
    """Off-diagonal stored nonzeros of a CSR gain (the links the design uses)."""
    F = sp.csr_array(F)
    rows = np.repeat(np.arange(F.shape[0]), np.diff(F.indptr))
    return int(np.count_nonzero((F.indices != rows) & (F.data != 0)))


def _edge_lookup(sources: np.ndarray, targets: np.ndarray, n: int):
    keys = targets.astype(np.int64) * n + sources
    order = np.argsort(keys, kind="stable")
    return keys[order], order


def _entry_costs(
    entries: SparseEntries,
    off_model: np.ndarray,
    sources: np.ndarray,
    targets: np.ndarray,
    link_cost: np.ndarray | None,
) -> np.ndarray | None:
    """The cost of each off-diagonal model entry (target row, source column)."""
    if link_cost is None:
        return None
    keys, order = _edge_lookup(sources, targets, entries.n)
    wanted = entries.rows[off_model] * entries.n + entries.cols[off_model]
    return np.asarray(link_cost, dtype=np.float64)[order][np.searchsorted(keys, wanted)]


def _used_cost(
    F: sp.csr_array,
    sources: np.ndarray,
    targets: np.ndarray,
    link_cost: np.ndarray | None,
    *,
    weighted: bool,
) -> float:
    """``Σ costₑ |Fₑ|`` (weighted) or ``Σ costₑ`` over the links ``F`` uses."""
    if link_cost is None:
        return 0.0
    C = sp.coo_array(F)
    off = (C.row != C.col) & (C.data != 0)
    n = F.shape[0]
    keys, order = _edge_lookup(sources, targets, n)
    where = np.searchsorted(keys, C.row[off].astype(np.int64) * n + C.col[off])
    where = np.minimum(where, keys.size - 1)
    found = keys[where] == C.row[off].astype(np.int64) * n + C.col[off]
    cost = np.asarray(link_cost, dtype=np.float64)[order][where[found]]
    if weighted:
        return float(np.sum(cost * np.abs(C.data[off][found])))
    return float(np.sum(cost))


def _fro(F: sp.csr_array) -> float:
    return float(spla.norm(F)) if F.nnz else 0.0


@dataclass(frozen=True)
class SparseStart:
    """What both sparse designs start from: the data in real arithmetic when it is real, the
    spanning-tree start's gain, and the allowed entries of the model."""

    real: bool
    a: np.ndarray
    b: np.ndarray
    f_check: np.ndarray
    F0: sp.csr_array
    followers: np.ndarray
    entries: SparseEntries


def sparse_start(
    agents: Agents,
    formation: np.ndarray,
    f_model: np.ndarray,
    sources: np.ndarray,
    targets: np.ndarray,
    root: int,
    start_loop: Any,
) -> SparseStart:
    """The common set-up of :func:`design_sparse` and the diagonal-Lyapunov design."""
    from ..topologies import gain_from_closed_loop

    assert agents.a is not None and agents.b is not None
    n = formation.size
    real = not (
        np.iscomplexobj(agents.a)
        and np.any(np.imag(agents.a))
        or np.iscomplexobj(agents.b)
        and np.any(np.imag(agents.b))
        or np.any(formation.imag)
    )
    a = np.real(agents.a).astype(np.float64) if real else np.asarray(agents.a, np.complex128)
    b = np.real(agents.b).astype(np.float64) if real else np.asarray(agents.b, np.complex128)
    f_check = formation.real.astype(np.complex128) if real else formation
    F0 = sp.csr_array(gain_from_closed_loop(agents, start_loop))
    F0 = sp.csr_array(F0.real) if real else sp.csr_array(F0.astype(np.complex128))
    followers = np.flatnonzero(np.arange(n) != root)
    entries = SparseEntries.build(n, followers, sources, targets, f_model, complex_model=not real)
    return SparseStart(real, a, b, f_check, F0, followers, entries)


def design_sparse(
    agents: Agents,
    formation: np.ndarray,
    f_model: np.ndarray,
    sources: np.ndarray,
    targets: np.ndarray,
    parent: np.ndarray,
    root: int,
    depth: np.ndarray,
    start_eigenvalues: np.ndarray,
    start_loop: Any,
    *,
    alpha: float,
    objective: str,
    max_gain: float | None,
    rounds: int,
    tol: float,
    time_limit: float,
    link_cost: np.ndarray | None = None,
    max_iter: int | None = None,
) -> FormationDesign:
    """The sparse design (see :func:`designer.optimize.design_topology`)."""
    n = formation.size
    start = sparse_start(agents, formation, f_model, sources, targets, root, start_loop)
    real, a, b, f_check, F0 = start.real, start.a, start.b, start.f_check, start.F0
    followers, entries = start.followers, start.entries
    scale: ScalingState = depth_scaling(f_model, depth, root)
    start_norm = _fro(F0)
    budget = max_gain if max_gain is not None else start_norm
    M0 = diagonal_closed_loop(a, b, F0)
    start_rate, _ = certified_disc_rate(M0, sparse_rounding_bound(b, F0, M0), root, scale.scale)
    notes: list[str] = [
        f"designed on {sources.size} allowed edge(s) from a spanning tree rooted at {root} "
        f"(sparse_gershgorin, objective {objective})"
    ]
    solves: list[SolverStats] = []
    history: list[dict[str, Any]] = []
    best: tuple[tuple[float, float], sp.csr_array, ScalingState, float, SolverStats] | None = None
    stopped: SolverStats | None = None
    off_model = entries.rows != entries.cols
    entry_cost = _entry_costs(entries, off_model, sources, targets, link_cost)
    reweight = objective == "links"
    total = rounds + (REWEIGHT_ROUNDS - 1 if reweight else 0)
    weights = np.ones(int(off_model.sum())) if reweight else entry_cost
    model_objective = "cost" if objective in ("links", "cost") else objective
    bound = budget if objective == "margin" else max_gain
    fixed = abs(a[root] / b[root]) ** 2

    def evaluate(ents: SparseEntries, x: np.ndarray, sc: ScalingState, stats: SolverStats,
                 label: dict[str, Any]) -> None:  # fmt: skip
        nonlocal best
        F_x = gain_of_entries(ents, x, a, b, root, real)
        M_x = diagonal_closed_loop(a, b, F_x)
        rate, _ = certified_disc_rate(M_x, sparse_rounding_bound(b, F_x, M_x), root, sc.scale)
        gain_norm = _fro(F_x)
        links = _links(F_x)
        entry = {**label, "status": stats.status, "scaling": sc.how, "certified_rate": rate,
                 "gain_norm": gain_norm, "links": links}  # fmt: skip
        cost = _used_cost(F_x, sources, targets, link_cost, weighted=True)
        if objective == "cost":
            entry["weighted_cost"] = cost
        history.append(entry)
        ok = rate >= alpha * (1 - 1e-6) if objective != "margin" else rate > 0
        score = {
            "gain": (gain_norm, 0.0),
            "margin": (-rate, gain_norm),
            "links": (float(links), gain_norm),
            "cost": (cost, gain_norm),
        }[objective]
        if ok and (best is None or score < best[0]):
            best = (score, F_x, sc, rate, stats)

    for round_ in range(total):
        x, stats, _ = solve_discs(
            entries, a, b, scale, alpha,
            objective=model_objective, reference=None, fixed_norm2=fixed,
            max_gain=bound, link_cost=weights, time_limit=time_limit, max_iter=max_iter,
        )  # fmt: skip
        solves.append(stats)
        if x is None:
            stopped = stats
            history.append({"round": round_ + 1, "status": stats.status, "scaling": scale.how})
            break
        evaluate(entries, x, scale, stats, {"round": round_ + 1})
        if reweight:
            # reweighted ℓ1 (Candès, Wakin, Boyd 2008): wₑ = 1 / (|Fₑ| + ε)
            F_off = np.abs(entries.values(x)[off_model] / b[entries.rows[off_model]])
            weights = 1.0 / (F_off + REWEIGHT_EPS * max(float(F_off.max(initial=0.0)), 1e-300))
        if round_ + 1 < total and (not reweight or round_ + 1 >= REWEIGHT_ROUNDS):
            M_x = diagonal_closed_loop(a, b, gain_of_entries(entries, x, a, b, root, real))
            scale = perron_scaling(M_x, root, scale.scale)
    if reweight and best is not None and stopped is None:
        # polish: the smallest gain on the links the ℓ1 rounds kept (feasible: their answer is)
        F_b, sc_b = best[1], best[2]
        C = sp.coo_array(F_b)
        keep = (C.row != C.col) & (np.abs(C.data) > LINK_DROP * np.abs(C.data).max(initial=0.0))
        try:
            support = SparseEntries.build(n, followers, C.col[keep], C.row[keep], f_model,
                                          complex_model=not real)  # fmt: skip
        except InfeasibleDesignError:
            support = None
        if support is not None:
            x, stats, _ = solve_discs(
                support, a, b, sc_b, alpha, objective="gain", reference=None,
                fixed_norm2=fixed, max_gain=None, time_limit=time_limit, max_iter=max_iter,
            )  # fmt: skip
            solves.append(stats)
            if x is not None:
                evaluate(support, x, sc_b, stats, {"round": total + 1, "polish": True})
            else:
                history.append({"round": total + 1, "polish": True, "status": stats.status})

    improved = False
    verification = None
    chosen_scale = scale
    if best is not None:
        _, F_hat, chosen_scale, rate, stats_final = best
        verification, M_hat, rate, lam = sparse_problem1_verification(
            a, b, F_hat, f_check, root, chosen_scale.scale, is_real=real, tol=tol,
            notes=tuple(notes), arnoldi=n > DENSE_CHECK_AGENTS,
        )  # fmt: skip
        improved = verification.converges
        if not improved:
            notes.append(
                "the optimised gain failed the check on its returned numbers; returning the "
                "spanning-tree start (improved: False)"
            )
    else:
        why = (
            f"Clarabel stopped with status {stopped.status!r}"
            if stopped is not None
            else "no round certified the rate"
        )
        notes.append(
            f"{why}: the model gave no usable answer, so the certified spanning-tree start is "
            "returned (improved: False)"
        )
    if not improved:
        F_hat, chosen_scale = F0, depth_scaling(f_model, depth, root)
        stats_final = solves[-1] if solves else None  # type: ignore[assignment]
        verification, M_hat, rate, lam = sparse_problem1_verification(
            a, b, F0, f_check, root, chosen_scale.scale, is_real=real, tol=tol,
            notes=tuple(notes), arnoldi=n > DENSE_CHECK_AGENTS,
        )  # fmt: skip
    assert verification is not None
    eigenvalues: np.ndarray = lam if lam is not None else np.zeros(0, np.complex128)
    eigenvectors = None
    structure: dict[str, Any] = {"kind": "sparse", "root": int(root)}
    if n <= DENSE_CHECK_AGENTS:
        # an independent dense eigen-solve (small n): the certificate is the proof, the
        # eigenvalues must agree with it (no Bauer–Fike: the optimum's clustered, non-normal
        # spectrum has nearly dependent eigenvectors, which says nothing about stability)
        dense_check, eigenvalues, eigenvectors = problem1_verification(
            M_hat.toarray(), f_check, is_real=real, tol=tol
        )
        agree = dense_check.margin >= rate * (1 - 1e-4) or not verification.converges
        note = f"dense eigen-solve: margin {dense_check.margin:.6g}" + (
            "" if agree else f", right of the certified {rate:.6g}: not certified"
        )
        verification = replace(
            verification,
            converges=bool(verification.converges and dense_check.converges and agree),
            left_eigenvector=dense_check.left_eigenvector if verification.converges else None,
            notes=verification.notes + (note,),
        )
        structure = {"kind": "dense"}
    certificate = {
        "kind": "sparse_gershgorin",
        "alpha": alpha,
        "certified_rate": rate,
        "holds": bool(rate >= alpha * (1 - 1e-6)),
        "root": int(root),
        "scale": chosen_scale.scale,
        "scaling": chosen_scale.how,
        "rounds": history,
        "eigen_check": _found_rate(lam, eigenvalues, root, n),
    }
    links = _links(F_hat)
    return FormationDesign(
        problem="scalable",
        topology="designed",
        agents=agents,
        formation=formation,
        gain=F_hat if n > DENSE_CHECK_AGENTS else F_hat.toarray(),
        closed_loop=M_hat if n > DENSE_CHECK_AGENTS else M_hat.toarray(),
        eigenvalues=eigenvalues,
        eigenvectors=eigenvectors,
        block_sizes=(1,) * (eigenvalues.size if eigenvectors is not None else 0),
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        structure=structure,
        extras={
            "solver": stats_final,
            "solves": tuple(solves),
            "certificate": certificate,
            "start": {
                "parent": parent,
                "root": int(root),
                "eigenvalues": start_eigenvalues,
                "gain_norm": start_norm,
                "certified_rate": start_rate,
            },
            "objective": objective,
            "gain_norm": _fro(F_hat),
            "allowed_edges": int(sources.size),
            "links": links,
            **(
                {"link_cost": _used_cost(F_hat, sources, targets, link_cost, weighted=False)}
                if link_cost is not None
                else {}
            ),
            "improved": bool(improved),
            "time_limit": time_limit,
        },
    )
