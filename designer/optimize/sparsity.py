"""Reweighted ℓ1 rounds of :func:`choose_eigenvalues` (docs/theory.md §6)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import cvxpy as cp
import numpy as np

from .._convex import (
    Infeasible,
    solve,
)
from ..design import SolverStats
from ..errors import SolverError

if TYPE_CHECKING:
    from .eigen_setup import _EigenSetup


def _offdiagonal_rows(
    setup: _EigenSetup, Lc: np.ndarray, lc: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``M[i, j](y) = K y + k`` for every off-diagonal entry not identically zero: (pairs, K, k)."""
    n = setup.n
    V, W = setup.V, setup.W
    ii, jj = np.nonzero(~np.eye(n, dtype=bool))
    coeffs = V[ii, :] * W[:, jj].T  # c_ij rows
    K = coeffs @ Lc
    k = coeffs @ lc
    scale = max(1.0, float(np.abs(K).max()) if K.size else 0.0, float(np.abs(k).max()))
    alive = (np.abs(K).max(axis=1) if K.shape[1] else np.zeros(K.shape[0])) > 1e-12 * scale
    alive |= np.abs(k) > 1e-12 * scale
    return np.column_stack([jj[alive], ii[alive]]), K[alive], k[alive]


def _sparsity_problem(
    setup: _EigenSetup, Lc: np.ndarray, lc: np.ndarray, y: cp.Variable, cons: list[Any]
) -> tuple[cp.Problem, cp.Parameter, Any, Any]:
    pairs, K, k = _offdiagonal_rows(setup, Lc, lc)
    weights = cp.Parameter(len(pairs), nonneg=True, value=np.ones(len(pairs)))
    complex_entries = bool(np.any(K.imag) or np.any(k.imag))
    if complex_entries:
        mags = cp.norm(cp.vstack([K.real @ y + k.real, K.imag @ y + k.imag]), 2, axis=0)
    else:
        mags = cp.abs(K.real @ y + k.real)
    problem = cp.Problem(cp.Minimize(weights @ mags), cons)
    return problem, weights, K, k


def _sparsity_rounds(
    setup: _EigenSetup,
    problem: cp.Problem,
    y: cp.Variable,
    weights: cp.Parameter,
    K: np.ndarray,
    k: np.ndarray,
    y_value: np.ndarray,
    rounds: int,
    solves: list[SolverStats],
    time_limit: float,
    tol: float,
) -> np.ndarray:
    """Reweighted ℓ1 (Candès–Wakin–Boyd): ``w = 1 / (|M_ij| + ε)``, same compiled model."""
    best = y_value
    best_count = _count_edges(K, k, y_value, tol)
    for _ in range(rounds - 1):
        mags = np.abs(K @ y_value + k)
        eps = 1e-3 * max(1e-12, float(mags.max()) if mags.size else 1.0)
        weights.value = 1.0 / (mags + eps)
        try:
            stats = solve(problem, time_limit=time_limit, context="sparsity round")
        except Infeasible:  # cannot happen (same feasible set), but never trust a round blindly
            break
        solves.append(stats)
        y_value = np.asarray(y.value, dtype=np.float64)
        count = _count_edges(K, k, y_value, tol)
        if count <= best_count:
            best, best_count = y_value, count
    return best


def _count_edges(K: np.ndarray, k: np.ndarray, y: np.ndarray, tol: float) -> int:
    mags = np.abs(K @ y + k)
    scale = max(1.0, float(mags.max()) if mags.size else 0.0)
    return int(np.count_nonzero(mags > 1e-6 * scale))


def _polish_sparsity(
    setup: _EigenSetup,
    Lc: np.ndarray,
    lc: np.ndarray,
    y_value: np.ndarray,
    K: np.ndarray,
    k: np.ndarray,
    constraints_for: Any,
    margin_model: float | None,
    time_limit: float,
    tol: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, SolverStats] | None:
    """Impose the entries the ℓ1 rounds drove to rounding level as exact zeros, and re-solve."""
    pairs, K_all, k_all = _offdiagonal_rows(setup, Lc, lc)
    mags = np.abs(K_all @ y_value + k_all)
    scale = max(1.0, float(mags.max()) if mags.size else 0.0)
    small = mags <= 1e-6 * scale
    if not small.any():
        return None
    # restrict the family λ = Lc y + lc to the new zeros (exactly, by elimination)
    R = np.concatenate([K_all[small].real, K_all[small].imag])
    rhs = -np.concatenate([k_all[small].real, k_all[small].imag])
    U, s, Vt = np.linalg.svd(R, full_matrices=R.shape[0] < R.shape[1])
    thr = 1e-10 * max(1.0, float(s[0]) if s.size else 0.0)
    r = int(np.count_nonzero(s > thr))
    y0 = Vt[:r].T @ ((U[:, :r].T @ rhs) / s[:r]) if r else np.zeros(Lc.shape[1])
    if np.linalg.norm(R @ y0 - rhs) > 1e-9 * max(1.0, float(np.linalg.norm(rhs))):
        return None
    N = Vt[r:].T
    Lc2, lc2 = Lc @ N, Lc @ y0 + lc
    if Lc2.shape[1] == 0:
        return None
    y2 = cp.Variable(Lc2.shape[1])
    cons, ok = constraints_for(Lc2, lc2, y2, margin_model)
    if not ok:
        return None
    _, K2, k2 = _offdiagonal_rows(setup, Lc2, lc2)
    complex_entries = bool(np.any(K2.imag) or np.any(k2.imag))
    if complex_entries:
        mags2 = cp.norm(cp.vstack([K2.real @ y2 + k2.real, K2.imag @ y2 + k2.imag]), 2, axis=0)
    else:
        mags2 = cp.abs(K2.real @ y2 + k2.real)
    problem = cp.Problem(cp.Minimize(cp.sum(mags2)), cons)
    try:
        stats = solve(problem, time_limit=time_limit, context="sparsity polish")
    except (Infeasible, SolverError):
        return None
    return Lc2, lc2, np.asarray(y2.value, dtype=np.float64), stats
