"""A Lyapunov certificate with diagonal ``P`` in exactly sparse coordinates (docs/theory.md §5).

For agents with their own scalar inputs and the root's row of ``M`` zero,
``spec(M) = {0} ∪ spec(G)`` with ``G = M[followers, followers]`` (as in
:mod:`.sparse_gershgorin`).  A diagonal ``P = diag(p) ≻ 0`` with

    Gᴴ P + P G + 2 t P ⪯ 0                                            (L)

proves ``Re λ ≤ −t`` for every eigenvalue of ``G`` (``V(x) = xᴴ P x`` decays at
rate ``2t``).  Unlike the row discs of scaled Gershgorin, (L) sees both directions
of a pair of links at once: ``S_ij = −(p_i G_ij + p_j conj G_ji)`` may vanish
while both entries are large (a skew coupling costs nothing).

At scale (L) is not solved as an SDP (Clarabel's PSD cone of size n is dense:
n = 200 is a 20 100-entry cone), but through its *scaled diagonally dominant*
inner approximation (Ahmadi–Majumdar's SDSOS): ``S = −(Gᴴ P + P G) − 2 t P`` is
written as a sum of 2 × 2 positive semidefinite blocks, one per allowed pair
``{i, j}`` — ``u_ij v_ij ≥ |S_ij|²``, a rotated second-order cone — plus a
nonnegative diagonal: ``Σ_{pairs ∋ i} (share of i) ≤ S_ii``.  A symmetric
matrix of that form is positive semidefinite, so the inner model proves (L).
The problem is bilinear in ``(G, p)``; it is solved by alternation:

- **gain step** (``p`` fixed): the smallest ‖F‖_F (or the largest ``t`` under a
  gain bound) with ``S`` SDD — one cone per allowed pair, one row per agent,
  variables only the allowed entries and the diagonal (``M f = 0`` eliminated
  row by row, :class:`.sparse_gershgorin.SparseEntries`);
- **P step** (``G`` fixed): the most interior ``p`` (``Σ p = n − 1``): the
  largest ``ε`` with ``S − ε I`` SDD at rate ``α`` — it re-centres the next gain
  step.

Every round's rate is certified on the returned numbers by
:func:`lyapunov_rate` (not by the model): ``t = −λ_max(H) / 2`` with
``H = P^{-1/2}(Gᴴ P + P G)P^{-1/2}`` by a dense symmetric eigen-solve
(``eigvalsh``) minus a bound on its rounding and on the rounding of ``M``, up to
:data:`DENSE_RATE_AGENTS` agents; above, the SDD property of ``S`` at the
design's rate is re-proved by a positive vector ``u`` with
``(comparison of S) u > 0`` (an M-matrix test, one sparse LU), with rounding
bounds.  O(edges + n) per solve; the certified rate costs O(n³) below
:data:`DENSE_RATE_AGENTS` agents.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..design import SolverStats
from .sparse_gershgorin import SparseEntries

__all__ = [
    "LyapunovState",
    "pair_structure",
    "lyapunov_rate",
    "solve_gain_step",
    "solve_p_step",
    "DENSE_RATE_AGENTS",
    "BACKOFF",
]

#: up to this many agents the certified rate is −λ_max(H)/2 from a dense eigvalsh
DENSE_RATE_AGENTS = 3000
#: the model asks for the rate times (1 + this): the returned numbers certify the rate itself
#: despite Clarabel's tolerance, relative to the largest ``pᵢ`` (measured: 1e-5 fell short by
#: 1.5e-6 relative at n = 1000)
BACKOFF = 1e-4
#: the P step keeps every ``pᵢ`` within this factor of the mean (``Σ p = n − 1``): a
#: well-conditioned gain step (a spanning tree's P would otherwise span κ^depth)
P_RANGE = 1e3
_U = 0.5 * float(np.finfo(float).eps) * 1.01


@dataclass(frozen=True)
class LyapunovState:
    """The certificate's coordinates: the root and the diagonal ``p`` of ``P`` (followers)."""

    root: int
    p: np.ndarray  # (n,), p[root] unused (1.0)
    how: str


@dataclass(frozen=True)
class Pairs:
    """The allowed follower pairs ``{lo, hi}`` and which model entries feed ``S_lo,hi``."""

    lo: np.ndarray
    hi: np.ndarray
    #: (pairs × entries) incidence: +1 where the entry is (lo, hi), +1 where it is (hi, lo)
    incidence: sp.csr_array
    #: per entry: 1 when its row is the pair's lo, −1 when it is hi (sign of Im in S)
    side: np.ndarray
    off: np.ndarray  # the model entries between two followers, off the diagonal


def pair_structure(entries: SparseEntries, root: int) -> Pairs:
    """The pairs of followers joined by at least one model entry (either direction)."""
    rows, cols = entries.rows, entries.cols
    off = np.flatnonzero((rows != cols) & (cols != root) & (rows != root))
    lo = np.minimum(rows[off], cols[off])
    hi = np.maximum(rows[off], cols[off])
    key = lo.astype(np.int64) * entries.n + hi
    unique, pair_of = np.unique(key, return_inverse=True)
    incidence = sp.csr_array(
        (np.ones(off.size), (pair_of, np.arange(off.size))), shape=(unique.size, off.size)
    )
    side = np.where(rows[off] == lo, 1.0, -1.0)
    return Pairs(
        lo=(unique // entries.n).astype(np.int64),
        hi=(unique % entries.n).astype(np.int64),
        incidence=incidence,
        side=side,
        off=off,
    )


def _node_sums(pairs: Pairs, n: int) -> tuple[sp.csr_array, sp.csr_array]:
    """Maps of the pair shares ``u`` (to ``lo``) and ``v`` (to ``hi``) onto the nodes."""
    k = pairs.lo.size
    U = sp.csr_array((np.ones(k), (pairs.lo, np.arange(k))), shape=(n, k))
    W = sp.csr_array((np.ones(k), (pairs.hi, np.arange(k))), shape=(n, k))
    return U, W


def _sdd_constraints(
    cp: Any,
    diag_expr: Any,
    s_re: Any,
    s_im: Any | None,
    pairs: Pairs,
    n: int,
    followers: np.ndarray,
) -> list[Any]:
    """``S`` SDD: 2×2 PSD blocks per pair (rotated cones) and their shares ≤ ``S_ii``."""
    k = pairs.lo.size
    constraints: list[Any] = []
    if k == 0:
        constraints.append(diag_expr >= 0)
        return constraints
    u = cp.Variable(k)
    v = cp.Variable(k)
    parts = [2 * s_re] + ([2 * s_im] if s_im is not None else []) + [u - v]
    constraints.append(cp.SOC(u + v, cp.vstack(parts), axis=0))
    U, W = _node_sums(pairs, n)
    shares = U @ u + W @ v
    constraints.append(diag_expr >= shares[followers])
    return constraints


def _gain_size(
    cp: Any,
    entries: SparseEntries,
    ReM: sp.csr_array,
    ImM: sp.csr_array | None,
    x: Any,
    a: np.ndarray,
    b: np.ndarray,
    fixed_norm2: float,
) -> Any:
    """``‖F‖_F`` with ``F_e = (M_e − a_i δ_ij) / b_i`` (and the fixed part outside the model)."""
    rows, cols = entries.rows, entries.cols
    c = 1.0 / b[rows]
    offset = -np.where(rows == cols, a[rows], 0.0) * c
    cr, ci = np.real(c), np.imag(c)
    if ImM is None and not np.any(ci) and not np.any(np.imag(offset)):
        parts = [sp.diags_array(cr) @ ReM @ x + np.real(offset)]
    else:
        Im_map = ImM if ImM is not None else sp.csr_array(ReM.shape)
        parts = [
            sp.csr_array(sp.diags_array(cr) @ ReM - sp.diags_array(ci) @ Im_map) @ x
            + np.real(offset),
            sp.csr_array(sp.diags_array(ci) @ ReM + sp.diags_array(cr) @ Im_map) @ x
            + np.imag(offset),
        ]
    return cp.norm(cp.hstack([*parts, np.array([np.sqrt(max(fixed_norm2, 0.0))])]), 2)


def solve_gain_step(
    entries: SparseEntries,
    pairs: Pairs,
    a: np.ndarray,
    b: np.ndarray,
    state: LyapunovState,
    alpha: float,
    *,
    objective: str,
    fixed_norm2: float,
    max_gain: float | None,
    time_limit: float,
    max_iter: int | None = None,
) -> tuple[np.ndarray | None, SolverStats]:
    """The gain step: ``x`` (None when the solver gave no usable answer) and its stats.

    ``objective="gain"``: smallest ‖F‖_F with ``S`` SDD at rate ``alpha``;
    ``"margin"``: the largest rate with ``‖F‖_F ≤ max_gain``.
    """
    import cvxpy as cp

    from .._convex import solve_status

    n = entries.n
    root = state.root
    p = state.p
    rows = entries.rows
    followers = np.flatnonzero(np.arange(n) != root)
    ReM, ImM = entries.real_maps()
    x = cp.Variable(ReM.shape[1])
    # S_lo,hi = −Σ_e p_row(e) M_e (conjugated when the entry is (hi, lo))
    weight = -p[rows[pairs.off]]
    Pw = sp.csr_array(pairs.incidence @ sp.diags_array(weight))
    s_re = sp.csr_array(Pw @ ReM[pairs.off]) @ x
    s_im = None
    if ImM is not None:
        s_im = sp.csr_array(Pw @ sp.diags_array(pairs.side) @ ImM[pairs.off]) @ x
    diag_entries = entries.diag[followers]
    rate: Any = cp.Variable() if objective == "margin" else alpha * (1 + BACKOFF)
    diag_expr = cp.multiply(-2 * p[followers], ReM[diag_entries] @ x) - 2 * cp.multiply(
        p[followers], rate
    )
    constraints = _sdd_constraints(cp, diag_expr, s_re, s_im, pairs, n, followers)
    size = _gain_size(cp, entries, ReM, ImM, x, a, b, fixed_norm2)
    if objective == "margin":
        assert max_gain is not None
        constraints.append(size <= max_gain)
        problem = cp.Problem(cp.Maximize(rate), constraints)
    else:
        problem = cp.Problem(cp.Minimize(size), constraints)
    stats, usable = solve_status(
        problem, time_limit=time_limit, context="diagonal Lyapunov (gain)", max_iter=max_iter
    )
    if not usable or x.value is None:
        return None, stats
    return np.asarray(x.value, dtype=np.float64), stats


def solve_p_step(
    M: sp.csr_array,
    pairs: Pairs,
    entries: SparseEntries,
    state: LyapunovState,
    alpha: float,
    *,
    time_limit: float,
) -> tuple[LyapunovState, SolverStats]:
    """The P step: the most interior ``p`` for the fixed closed loop ``M`` at rate ``alpha``.

    Maximises ``ε`` with ``S(p) − ε I`` SDD, ``Σ p = n − 1``, ``1/P_RANGE ≤ p ≤ P_RANGE``;
    keeps the previous ``p`` (said in ``how``) when no ``ε > 0`` is found.
    """
    import cvxpy as cp

    from .._convex import solve_status

    n = entries.n
    root = state.root
    followers = np.flatnonzero(np.arange(n) != root)
    M = sp.csr_array(M)
    rows, cols = entries.rows[pairs.off], entries.cols[pairs.off]
    values = np.asarray(M[rows, cols]).ravel()
    diag = np.asarray(M.diagonal())
    p = cp.Variable(n)
    eps = cp.Variable()
    # S_lo,hi = −Σ_e p_row(e) M_e^(conj if hi): linear in p
    Rp = sp.csr_array((np.ones(rows.size), (np.arange(rows.size), rows)), shape=(rows.size, n))
    contrib_re = sp.csr_array(sp.diags_array(-values.real) @ Rp)
    s_re = sp.csr_array(pairs.incidence @ contrib_re) @ p
    s_im = None
    if np.iscomplexobj(values) and np.any(values.imag):
        contrib_im = sp.csr_array(sp.diags_array(-pairs.side * values.imag) @ Rp)
        s_im = sp.csr_array(pairs.incidence @ contrib_im) @ p
    diag_expr = cp.multiply(-2 * (diag.real[followers] + alpha), p[followers]) - eps
    constraints = _sdd_constraints(cp, diag_expr, s_re, s_im, pairs, n, followers)
    constraints += [
        p[followers] >= 1.0 / P_RANGE,
        p[followers] <= P_RANGE,
        cp.sum(p[followers]) == followers.size,
    ]
    if root >= 0:
        constraints.append(p[root] == 1.0)
    problem = cp.Problem(cp.Maximize(eps), constraints)
    stats, usable = solve_status(problem, time_limit=time_limit, context="diagonal Lyapunov (P)")
    if not usable or p.value is None or eps.value is None or not float(eps.value) > 0:
        return LyapunovState(root, state.p, "previous (the P step found no interior P)"), stats
    new = np.maximum(np.asarray(p.value, dtype=np.float64), 0.0)
    floor = 1e-9 * float(new[followers].max())
    new[followers] = np.maximum(new[followers], floor)
    new[root] = 1.0
    return LyapunovState(root, new, "most interior diagonal P for the previous gain"), stats


def lyapunov_rate(
    M: Any, root: int, p: np.ndarray, rounding: Any, *, alpha: float | None = None
) -> float:
    """A lower bound on the rate ``P = diag(p)`` proves for the *exact* loop ``M + Δ``.

    ``|Δ| ≤ rounding`` entrywise.  The root's row must be zero off the
    diagonal (else ``−inf``: ``{0} ∪ spec(G)`` would not hold).  Up to
    :data:`DENSE_RATE_AGENTS` agents: ``t = −(λ_max(H) + e) / 2`` with
    ``H = P^{1/2} G P^{-1/2} + (…)ᴴ`` (the symmetric form of (L)), ``eigvalsh``'s
    backward error ``e₁ = (n + 4) u ‖H‖_F`` and the rounding of ``M``,
    ``e₂ = 2 ‖P^{1/2} E P^{-1/2}‖_F``.  Above, ``alpha`` (required) is tested
    instead: ``S = −H − 2α I − e I`` has a positive ``u`` with
    ``comparison(S) u > 0`` (an M-matrix, so ``S ≻ 0``), and the rate is
    ``alpha`` or ``−inf``.
    """
    M = sp.csr_array(M)
    n = M.shape[0]
    root_row = M[[root]]
    if np.any((root_row.indices != root) & (root_row.data != 0)):
        return float("-inf")
    keep = np.flatnonzero(np.arange(n) != root)
    if keep.size == 0:
        return float("inf")
    G = sp.csr_array(M[keep][:, keep])
    E = sp.csr_array(sp.csr_array(rounding)[keep][:, keep])
    sq = np.sqrt(np.asarray(p, dtype=np.float64)[keep])
    Dh, Dhi = sp.diags_array(sq), sp.diags_array(1.0 / sq)
    K = sp.csr_array(Dh @ G @ Dhi)
    H = sp.csr_array(K + K.conj().T)
    EK = sp.csr_array(Dh @ abs(E) @ Dhi)
    shift_rounding = 2.0 * float(np.sqrt((abs(EK).power(2)).sum())) * (1 + 4 * _U)
    H_fro = float(np.sqrt((abs(H).power(2)).sum()))
    m = keep.size
    if m <= DENSE_RATE_AGENTS:
        top = float(np.linalg.eigvalsh(H.toarray()).max())
        err = (m + 4) * _U * H_fro + shift_rounding
        return -(top + err) / 2.0
    if alpha is None:
        raise ValueError("lyapunov_rate above DENSE_RATE_AGENTS needs the rate to test")
    return alpha if _mmatrix_certifies(H, alpha, H_fro, shift_rounding) else float("-inf")


def _mmatrix_certifies(H: sp.csr_array, alpha: float, H_fro: float, extra: float) -> bool:
    """``−H − 2α I`` positive definite after rounding, by an M-matrix test (sparse)."""
    import scipy.sparse.linalg as spla

    m = H.shape[0]
    S = sp.csr_array(-H - 2 * alpha * sp.identity(m, format="csr"))
    C = sp.coo_array(S)
    slack = extra + 8 * _U * H_fro  # rounding of H's entries and of the test itself
    off = C.row != C.col
    data = np.where(off, -np.abs(C.data), C.data.real)
    comparison = sp.csc_array((data, (C.row, C.col)), shape=S.shape)
    comparison = sp.csc_array(comparison - slack * sp.identity(m, format="csc"))
    try:
        u = spla.splu(comparison).solve(np.ones(m))
    except RuntimeError:
        return False
    if not (np.all(np.isfinite(u)) and np.all(u > 0)):
        return False
    residual = comparison @ u
    # comparison · u > 0 with the rounding of the product (γ_{k+1} per row)
    degree = np.diff(sp.csr_array(comparison).indptr)
    bound = (degree + 1) * _U * (abs(comparison) @ u) * 1.01
    return bool(np.all(residual - bound > 0))
