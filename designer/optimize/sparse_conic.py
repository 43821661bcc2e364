"""The sparse disc model handed to Clarabel as a conic problem, built with sparse matrices.

:func:`solve_discs` writes the scaled-Gershgorin model of
:mod:`.sparse_gershgorin` directly in Clarabel's form ``min ½ vᵀPv + qᵀv``
subject to ``A v + s = b``, ``s ∈ K`` — one vectorised block per kind of
constraint, never a Python loop over agents or edges, and no modelling layer
in between (cvxpy's compilation of the same model took as long as the solve
at n = 10⁴).  The unknowns are ``v = [x, t, r]``: the model's independent
entries ``x`` (real and imaginary parts for a complex model), one magnitude
``tₑ ≥ |Mₑ|`` per off-diagonal entry, and the rate ``r`` for the margin
objective.

- discs (nonnegative cone): ``Re Mᵢᵢ(x) + Σₑ (dⱼ/dᵢ) tₑ ≤ −rate`` per variable row;
- magnitudes: ``tₑ ≥ ±Mₑ(x)`` (real model, nonnegative cone) or
  ``(tₑ, Re Mₑ, Im Mₑ)`` in a 3-dimensional second-order cone (complex model);
- objective ``"gain"``: ``‖F − reference‖²_F`` as a quadratic form (``P = 2 CᵀC``:
  a block per agent), ``"margin"``: ``max r`` with ``‖F‖_F ≤ max_gain`` as one
  second-order cone, ``"cost"``: ``Σₑ costₑ |Fₑ|`` (linear in ``t``).

Clarabel's status is reported in cvxpy's words (``optimal``,
``optimal_inaccurate``, ``user_limit`` for its time or iteration limit,
``infeasible``, ``solver_error``…), the same vocabulary as the dense models;
only ``optimal`` is usable, everything else is returned for the caller to
report (docs/theory.md §6: never a silent fallback).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..design import SolverStats
from .sparse_gershgorin import ScalingState, SparseEntries

__all__ = ["solve_discs", "BACKOFF", "STATUS"]

#: the model asks for the rate times (1 + this), so that the returned numbers certify
#: the rate itself despite Clarabel's relative tolerance (about 1e-8)
BACKOFF = 1e-5

#: Clarabel's status → cvxpy's (cvxpy/reductions/solvers/conic_solvers/clarabel_conif.py)
STATUS = {
    "Solved": "optimal",
    "AlmostSolved": "optimal_inaccurate",
    "PrimalInfeasible": "infeasible",
    "AlmostPrimalInfeasible": "infeasible_inaccurate",
    "DualInfeasible": "unbounded",
    "AlmostDualInfeasible": "unbounded_inaccurate",
    "MaxIterations": "user_limit",
    "MaxTime": "user_limit",
    "NumericalError": "solver_error",
    "InsufficientProgress": "solver_error",
}


def _magnitude_rows(
    R_off: sp.csr_array, I_off: sp.csr_array | None, width: int, t0: int
) -> tuple[sp.csr_array, np.ndarray, list[Any]]:
    """``A`` rows, ``b`` and cones of ``tₑ ≥ |Mₑ|`` (``v = [x, t, …]``, ``t`` from column t0)."""
    import clarabel

    m, K = R_off.shape
    eye_t = sp.csr_array((np.ones(m), (np.arange(m), t0 + np.arange(m))), shape=(m, width))
    R_wide = sp.csr_array(sp.hstack([R_off, sp.csr_array((m, width - K))]))
    if I_off is None:
        # R x − t ≤ 0 and −R x − t ≤ 0
        A = sp.csr_array(sp.vstack([R_wide - eye_t, -R_wide - eye_t]))
        return A, np.zeros(2 * m), [clarabel.NonnegativeConeT(2 * m)] if m else []
    I_wide = sp.csr_array(sp.hstack([I_off, sp.csr_array((m, width - K))]))
    # s = (tₑ, Re Mₑ, Im Mₑ) = −A v: rows interleaved cone by cone
    stacked = sp.csr_array(sp.vstack([-eye_t, -R_wide, -I_wide]))
    order = np.stack([np.arange(m), m + np.arange(m), 2 * m + np.arange(m)], axis=1).ravel()
    return stacked[order], np.zeros(3 * m), [clarabel.SecondOrderConeT(3)] * m


def solve_discs(
    entries: SparseEntries,
    a: np.ndarray,
    b: np.ndarray,
    scale: ScalingState,
    alpha: float,
    *,
    objective: str,
    reference: sp.csr_array | None,
    fixed_norm2: float,
    max_gain: float | None,
    link_cost: np.ndarray | None = None,
    time_limit: float,
    max_iter: int | None = None,
    threads: int | None = None,
) -> tuple[np.ndarray | None, SolverStats, float | None]:
    """Solve the disc model; ``(x, stats, rate)`` — ``x`` None when the solver gave no solution.

    ``objective``: ``"gain"`` (``‖F − reference‖_F``, reference 0 for a design),
    ``"margin"`` (largest certified rate with ``‖F‖_F ≤ max_gain``) or
    ``"cost"`` (``Σ cost_e |F_e|`` over the off-diagonal entries, a weighted ℓ1
    that favours cheap and few links, at rate ``alpha``; ``link_cost`` per
    off-diagonal model entry, in the order of ``entries``; with ``max_gain``
    also ``‖F‖_F ≤ max_gain``).
    ``fixed_norm2`` is ``‖F − reference‖²`` over the entries outside the model.
    Infeasible or stopped models are returned with their status (``x`` None),
    never raised: the caller reports them.  ``rate`` is the optimal ``r`` of the
    margin objective (else None).  ``threads`` caps Clarabel's factorisation threads.
    """
    import clarabel

    started = time.perf_counter()
    rows, cols = entries.rows, entries.cols
    ReM, ImM = entries.real_maps()
    K = ReM.shape[1]
    d = scale.scale
    # one magnitude per off-diagonal entry; the root's column (not in G) has no disc term but
    # is priced by the cost objective
    off = np.flatnonzero(rows != cols)
    in_disc = cols[off] != scale.root
    m = off.size
    margin = objective == "margin"
    width = K + m + (1 if margin else 0)
    node_rows = np.flatnonzero(entries.diag >= 0)
    position = np.full(entries.n, -1, dtype=np.int64)
    position[node_rows] = np.arange(node_rows.size)
    # discs: Re M_ii(x) + S t (+ r) ≤ −rate, S_ie = d_j / d_i
    disc_off = off[in_disc]
    S = sp.csr_array(
        (
            d[cols[disc_off]] / d[rows[disc_off]],
            (position[rows[disc_off]], K + np.flatnonzero(in_disc)),
        ),
        shape=(node_rows.size, width),
    )
    nodes = node_rows.size
    pad = sp.csr_array((nodes, width - K))
    disc = sp.csr_array(sp.hstack([ReM[entries.diag[node_rows]], pad]) + S)
    if margin:
        r_col = (np.arange(nodes), np.full(nodes, width - 1))
        disc = sp.csr_array(disc + sp.csr_array((np.ones(nodes), r_col), shape=(nodes, width)))
    rate_rhs = 0.0 if margin else -alpha * (1 + BACKOFF)
    blocks = [disc]
    rhs = [np.full(node_rows.size, rate_rhs)]
    cones: list[Any] = [clarabel.NonnegativeConeT(node_rows.size)] if node_rows.size else []
    mag, mag_b, mag_cones = _magnitude_rows(
        sp.csr_array(ReM[off]), None if ImM is None else sp.csr_array(ImM[off]), width, K
    )
    blocks.append(mag)
    rhs.append(mag_b)
    cones += mag_cones

    # F_e − ref_e = c M_e + offset, c = 1/b_i, offset = −a_i δ_ij / b_i − ref_e
    c = 1.0 / b[rows]
    shift = np.where(rows == cols, a[rows], 0.0)
    ref = np.zeros(rows.size, dtype=np.complex128)
    if reference is not None:
        ref = np.asarray(sp.csr_array(reference)[rows, cols]).ravel().astype(np.complex128)
    offset = -shift * c - ref
    cr, ci = np.real(c), np.imag(c)
    if ImM is None and not np.any(ci) and not np.any(np.imag(offset)):
        C = sp.csr_array(sp.diags_array(cr) @ ReM)
        o = np.real(offset)
    else:
        Im_map = ImM if ImM is not None else sp.csr_array(ReM.shape)
        C = sp.csr_array(
            sp.vstack(
                [
                    sp.diags_array(cr) @ ReM - sp.diags_array(ci) @ Im_map,
                    sp.diags_array(ci) @ ReM + sp.diags_array(cr) @ Im_map,
                ]
            )
        )
        o = np.concatenate([np.real(offset), np.imag(offset)])
    C_wide = sp.csr_array(sp.hstack([C, sp.csr_array((C.shape[0], width - K))]))
    q = np.zeros(width)
    P = sp.csc_array((width, width))
    constant = 0.0
    if objective == "gain":
        P = sp.csc_array(sp.triu(2.0 * (C_wide.T @ C_wide)))
        q = 2.0 * (C_wide.T @ o)
        constant = float(o @ o) + max(fixed_norm2, 0.0)
    elif margin:
        assert max_gain is not None
        q[width - 1] = -1.0
    elif objective == "cost":
        assert link_cost is not None
        q[K : K + m] = np.abs(c[off]) * np.asarray(link_cost, dtype=np.float64)
    else:
        raise ValueError(f"unknown objective {objective!r}")
    if objective != "gain" and max_gain is not None:
        room = max_gain**2 - max(fixed_norm2, 0.0)
        # ‖F − reference‖ ≤ max_gain: (β, C x + o) ∈ SOC, s = b − A v with A = [0; −C], b = [β; o]
        blocks.append(sp.csr_array(sp.vstack([sp.csr_array((1, width)), -C_wide])))
        rhs.append(np.concatenate([[np.sqrt(max(room, 0.0))], o]))
        cones.append(clarabel.SecondOrderConeT(1 + C.shape[0]))
    A = sp.csc_array(sp.vstack(blocks))
    b_vec = np.concatenate(rhs)

    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.time_limit = float(time_limit)
    if max_iter is not None:
        settings.max_iter = int(max_iter)
    if threads is not None:
        settings.max_threads = int(threads)  # one per process when groups share the cores
    try:
        settings.direct_solve_method = "faer"  # supernodal: faster than qdldl from n ≈ 10³
    except (AttributeError, TypeError, ValueError):  # pragma: no cover - older Clarabel
        pass
    try:
        solver = clarabel.DefaultSolver(P, q, A, b_vec, cones, settings)
        built = time.perf_counter() - started
        solution = solver.solve()
    except BaseException as err:  # Clarabel's Rust panics arrive as a BaseException
        if not isinstance(err, Exception) and type(err).__name__ != "PanicException":
            raise
        stats = SolverStats(
            status="solver_error", solve_time=0.0, compile_time=time.perf_counter() - started,
            iterations=None,
        )  # fmt: skip
        return None, stats, None
    raw = str(solution.status)
    status = STATUS.get(raw.split(".")[-1], "solver_error")
    v = np.asarray(solution.x, dtype=np.float64)
    value: float | None = None
    if np.all(np.isfinite(v)) and v.size == width:
        if objective == "gain":
            value = float(np.sqrt(max(float(solution.obj_val) + constant, 0.0)))
        else:
            value = float(-solution.obj_val) if margin else float(solution.obj_val)
    stats = SolverStats(
        status=status,
        solve_time=float(solution.solve_time),
        compile_time=float(built),
        iterations=int(solution.iterations),
        objective=value,
    )
    if status != "optimal" or value is None:
        return None, stats, None
    found = float(v[width - 1]) if margin else None
    return v[:K].copy(), stats, found
