"""The dense certificates of small problems: Gershgorin in the nominal eigen-coordinates
(SOCP) and the Lyapunov LMI (SDP) (docs/theory.md §5; the paper's Section III.B setting).

Both build the ``n² × |free|`` map ``x ↦ left M(x) right``: O(n² p) memory, small n only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .._convex import (
    GainPattern,
    Infeasible,
    coordinate_map,
    real_rows,
    solve,
)
from .._linalg import factor_eigenvectors
from ..design import SolverStats
from ..errors import IllConditionedError, InvalidInputError
from ._common import (
    _BACKOFF,
    _is_real,
)


@dataclass
class _Certificate:
    """Coordinates of a certificate: ``G(M) = left M right`` (k×k) and how to judge it."""

    kind: str
    left: np.ndarray
    right: np.ndarray
    data: dict[str, Any]


def _gershgorin_coordinates(V: np.ndarray, f: np.ndarray) -> _Certificate:
    """Eigen-coordinates with ``f`` first: ``G' = (V⁻¹ M V)[1:, 1:]`` (docs/theory.md §5, SOCP)."""
    n = V.shape[0]
    fn = f / np.linalg.norm(f)
    norms = np.maximum(np.linalg.norm(V, axis=0), 1e-300)
    alignment = np.abs(fn.conj() @ V) / norms
    k0 = int(np.argmax(alignment))
    if alignment[k0] < 1 - 1e-8:
        raise InvalidInputError(
            "none of the nominal eigenvectors is the formation f (the best column is "
            f"{k0} with |cos| = {alignment[k0]:.6f}); pass the eigenvectors the gain assigns.",
            columns=[k0],
        )
    order = [k0] + [k for k in range(n) if k != k0]
    Vc = V[:, order].astype(np.complex128)
    Vc[:, 0] = f
    try:
        (lu, piv), cond = factor_eigenvectors(Vc)
    except IllConditionedError as err:
        raise IllConditionedError(
            f"the nominal eigenvectors are too ill-conditioned for Gershgorin coordinates "
            f"(cond ≈ {err.condition:.3g}); use certificate='lyapunov', which needs no "
            "eigenvectors.",
            condition=err.condition,
        ) from err
    W = sla.lu_solve((lu, piv), np.eye(n, dtype=np.complex128))
    return _Certificate(
        "gershgorin", W[1:, :], Vc[:, 1:], {"coordinates": Vc, "condition": float(cond)}
    )


def _lyapunov_coordinates(M: np.ndarray, f: np.ndarray, alpha: float) -> _Certificate:
    """``T = [f, Q]``, ``G = Qᴴ M Q``; ``P`` from ``(G₀+sI)ᴴ P + P (G₀+sI) = −I`` (theory §5)."""
    if _is_real(M, f):
        # real data: real coordinates, a real LMI of size n − 1 (not 2(n − 1))
        Q = sla.null_space(np.real(f)[None, :])
        return _lyapunov_from(Q, Q.T @ np.real(M) @ Q, alpha)
    Q = sla.null_space(f.conj()[None, :])
    return _lyapunov_from(Q, Q.conj().T @ M @ Q, alpha)


def _lyapunov_from(Q: np.ndarray, G0: np.ndarray, alpha: float) -> _Certificate:
    k = G0.shape[0]
    margin0 = float(-np.linalg.eigvals(G0).real.max()) if k else np.inf
    notes = []
    if margin0 > alpha:
        shift = alpha
    elif margin0 > 0:
        shift = 0.5 * margin0
        notes.append(f"nominal rate {margin0:.4g} ≤ alpha: P centred with shift {shift:.4g}")
    else:
        shift = None
        notes.append("nominal design is not stable: P = I")
    if _is_real(G0, Q):
        G0, Q = np.real(G0), np.real(Q)
    if shift is None:
        P = np.eye(k, dtype=G0.dtype)
    else:
        Gs = G0 + shift * np.eye(k)
        P = sla.solve_continuous_lyapunov(Gs.conj().T, -np.eye(k))
        P = 0.5 * (P + P.conj().T)
    try:
        L = np.linalg.cholesky(P)
    except np.linalg.LinAlgError:
        P = np.eye(k, dtype=G0.dtype)
        L = P.copy()
        notes.append("Lyapunov solution not positive definite: P = I")
    Linv_h = sla.solve_triangular(L, np.eye(k), lower=True).conj().T  # L⁻ᴴ
    left = L.conj().T @ Q.conj().T
    right = Q @ Linv_h
    return _Certificate("lyapunov", left, right, {"P": P, "basis": Q, "notes": notes})


def _certificate_rate(
    cert: _Certificate, M: np.ndarray, discs: str
) -> tuple[float, dict[str, Any]]:
    """The decay rate the certificate proves for ``M`` (exact, on the given numbers)."""
    G = cert.left @ M @ cert.right
    if cert.kind == "gershgorin":
        k = G.shape[0]
        off = np.abs(G)
        off[np.arange(k), np.arange(k)] = 0.0
        radii = off.sum(axis=1 if discs == "rows" else 0)
        centers = G.diagonal().real
        rate = float(-(centers + radii).max()) if k else np.inf
        return rate, {"centers": centers, "radii": radii}
    H = G + G.conj().T
    rate = float(-0.5 * np.linalg.eigvalsh(H).max()) if G.size else np.inf
    return rate, {}


def _repair_model(
    pattern: GainPattern,
    cert: _Certificate,
    A: np.ndarray,
    B: np.ndarray,
    F: np.ndarray,
    alpha: float,
    discs: str,
    *,
    relaxed: bool = False,
    reference: np.ndarray | None = None,
    objective: str = "change",
    max_gain: float | None = None,
) -> tuple[cp.Problem, cp.Variable, Any]:
    """The certified model: ``min ‖F̂ − F‖`` (or a design objective) s.t. the certificate.

    ``objective``: ``"change"`` (``‖F̂ − reference‖_F``), ``"gain"``
    (``‖F̂‖_F``) or ``"margin"`` (maximise the certified rate with
    ``‖F̂‖_F ≤ max_gain``).  ``relaxed``: the LMI gets a penalised slack
    ``s ≥ 0`` (``… ⪯ s I``) — always feasible, used to re-centre ``P``.
    """
    complex_model = pattern.complex_model
    x = cp.Variable(pattern.size)
    Tmat, t0 = coordinate_map(pattern, cert.left, cert.right, A, B)
    k = cert.left.shape[0]
    emap = pattern.map
    base = np.asarray(reference if reference is not None else np.zeros_like(F)).reshape(-1)
    Robj = sp.csr_array(real_rows(emap, complex_model))
    cobj = real_rows((pattern.e0 - base)[:, None], complex_model)[:, 0]
    # rows no unknown touches are constants: fold them into one entry of the cone
    used = np.flatnonzero(np.diff(Robj.indptr) > 0)
    rest = float(np.linalg.norm(np.delete(cobj, used)))
    size_expr = cp.norm(cp.hstack([Robj[used] @ x + cobj[used], np.array([rest])]), 2)
    rate: Any = alpha
    cons: list[Any] = []
    if objective == "margin":
        rate = cp.Variable()
        assert max_gain is not None
        cons.append(size_expr <= max_gain)
    # rounding-level imaginary parts (real data in complex storage) do not make a complex model
    tiny = 1e-13 * max(1.0, float(np.abs(Tmat).max()) if Tmat.size else 0.0)
    map_complex = bool(
        np.abs(Tmat.imag).max(initial=0.0) > tiny or np.abs(t0.imag).max(initial=0.0) > tiny
    )
    Tr, tr = np.ascontiguousarray(Tmat.real), t0.real
    if cert.kind == "gershgorin":
        diag_idx = np.arange(k) * (k + 1)
        grid_r, grid_c = np.nonzero(~np.eye(k, dtype=bool))
        off_idx = grid_r * k + grid_c
        group = grid_r if discs == "rows" else grid_c
        S = sp.csr_array(
            (np.ones(off_idx.size), (group, np.arange(off_idx.size))), shape=(k, off_idx.size)
        )
        if map_complex:
            Ti, ti = np.ascontiguousarray(Tmat.imag), t0.imag
            radii = cp.norm(
                cp.vstack([Tr[off_idx] @ x + tr[off_idx], Ti[off_idx] @ x + ti[off_idx]]),
                2,
                axis=0,
            )
        else:
            radii = cp.abs(Tr[off_idx] @ x + tr[off_idx])
        cons.append(Tr[diag_idx] @ x + tr[diag_idx] + S @ radii <= -rate)
    else:
        Gr = cp.reshape(Tr @ x + tr, (k, k), order="C")
        if map_complex:
            Ti, ti = np.ascontiguousarray(Tmat.imag), t0.imag
            Gi = cp.reshape(Ti @ x + ti, (k, k), order="C")
            Hr = Gr + Gr.T
            Hi = Gi - Gi.T
            H = cp.bmat([[Hr, -Hi], [Hi, Hr]])
            size = 2 * k
        else:
            H = Gr + Gr.T
            size = k
        shift = 2 * rate * np.eye(size)
        if relaxed:
            s = cp.Variable(nonneg=True)
            cons.append(H + shift << s * np.eye(size))
        else:
            cons.append(H + shift << 0)
    if objective == "margin":
        problem = cp.Problem(cp.Maximize(rate), cons)
    elif objective == "feasibility":
        problem = cp.Problem(cp.Minimize(0), cons)
    elif relaxed:
        penalty = 10.0 * max(1.0, float(np.linalg.norm(F)))
        problem = cp.Problem(cp.Minimize(size_expr + penalty * s), cons)
    else:
        problem = cp.Problem(cp.Minimize(size_expr), cons)
    return problem, x, rate


def _solve_certified(
    pattern: GainPattern,
    cert: _Certificate,
    A: np.ndarray,
    B: np.ndarray,
    F: np.ndarray,
    f: np.ndarray,
    alpha: float,
    discs: str,
    time_limit: float,
    max_recentre: int,
    *,
    reference: np.ndarray | None,
    objective: str = "change",
    max_gain: float | None = None,
) -> tuple[np.ndarray, _Certificate, SolverStats, list[SolverStats], int]:
    """Solve, re-centring ``P`` (Lyapunov) when infeasible.

    Returns ``(x, certificate used, final stats, every solve, re-centrings)``.
    """
    alpha_model = alpha * (1 + _BACKOFF)
    solves: list[SolverStats] = []
    recentred = 0
    while True:
        problem, x, _ = _repair_model(
            pattern, cert, A, B, F, alpha_model, discs,
            reference=reference, objective=objective, max_gain=max_gain,
        )  # fmt: skip
        try:
            stats = solve(problem, time_limit=time_limit, context=f"{cert.kind} certificate")
            solves.append(stats)
            return np.asarray(x.value, dtype=np.float64), cert, stats, solves, recentred
        except Infeasible as err:
            solves.append(err.stats)
            if cert.kind != "lyapunov" or recentred >= max_recentre or objective == "margin":
                raise
        # re-centre: the penalised relaxation is always feasible; its answer gives a new P
        relaxed, xr, _ = _repair_model(
            pattern, cert, A, B, F, alpha_model, discs, relaxed=True, reference=reference
        )
        stats = solve(relaxed, time_limit=time_limit, context="Lyapunov re-centring")
        solves.append(stats)
        F_r = pattern.gain(np.asarray(xr.value, dtype=np.float64))
        M_r = A + B @ F_r
        Q = cert.data["basis"]
        cert = _lyapunov_from(Q, Q.conj().T @ M_r @ Q, alpha)
        recentred += 1
