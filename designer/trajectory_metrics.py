"""Target sets and metrics of a trajectory (docs/theory.md §9).

The distance of the final state to the target set of the design's problem
(``span{f}`` for Problem 1, and so on), the limit predicted by the left
eigenvectors, and the problem-specific metrics (rotation rate, leaders' distance).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ._linalg import (
    column_scales,
    divide_exactly,
    power_of_two_scale,
    safe_norm,
)
from .simulation_plan import _ROUNDING, _Plan
from .trajectory_solutions import _jordan_weights, _leaders


def _scale(xT: np.ndarray, x0: np.ndarray) -> float:
    """What distances are relative to: the larger of ``‖x(T)‖`` and ``‖x(0)‖``.

    ``‖x(T)‖`` alone (the issue's wording) makes a formation that shrinks to
    the origin (``c = wᵀx(0) = 0``, a legitimate point of the target set) look
    unconverged forever; with the initial size in the scale it converges.
    """
    return max(safe_norm(xT), safe_norm(x0))


def _relative(numerator: float, scale: float) -> float:
    if numerator == 0.0:
        return 0.0
    return float(numerator / scale) if scale > 0 else float("inf")


def _span_distance(x: np.ndarray, basis: np.ndarray, scale: float) -> float:
    """``‖x − Π x‖ / scale`` with ``Π`` the orthogonal projector on the columns of ``basis``.

    The columns are scaled exactly by powers of two to a largest magnitude in [½, 1)
    before the QR, and a column is dropped only when it is (numerically) in the span
    of the ones before it, ``|R_kk| ≤ 1e-14 ‖column k‖`` — the span does not depend on
    the columns' scales (a formation of size 1e-20, or ``1`` next to ``f ≈ 1e15``).
    ``x`` is scaled alike, so neither it nor the residual over- or underflows.  O(n k²).
    """
    B = np.asarray(basis, dtype=np.complex128)
    B = B[:, np.any(B != 0, axis=0)]
    residual_scale = power_of_two_scale(x)
    xs = divide_exactly(x, residual_scale)
    if B.shape[1]:
        B = B * column_scales(B)[np.newaxis, :]
        Q, R = np.linalg.qr(B)
        norms = np.linalg.norm(B, axis=0)  # in [½, √n]: no over- or underflow
        keep = np.abs(np.diag(R)) > 1e-14 * norms
        Q = Q[:, keep]
        xs = xs - Q @ (Q.conj().T @ xs)
    return _relative(safe_norm(xs), scale / residual_scale)


def _marginal_columns(lam: np.ndarray, sizes: np.ndarray, tol: float) -> np.ndarray:
    """Columns of the Jordan blocks whose eigenvalue has ``Re λ = 0`` (to ``tol``)."""
    scale = max(1.0, float(np.abs(lam).max()))
    block_of = np.repeat(np.arange(sizes.size), sizes)
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    marginal_blocks = np.abs(lam[starts].real) <= tol * scale
    return np.flatnonzero(marginal_blocks[block_of])


def _left_eigenvector(plan: _Plan) -> tuple[np.ndarray | None, str]:
    """``w`` with ``wᵀ M = 0`` and ``wᵀ f = 1`` (Proposition 1), and where it came from."""
    f = plan.formation
    assert f is not None
    if plan.left_eigenvector is not None:
        return np.asarray(plan.left_eigenvector, complex), "verification"
    M = plan.closed_loop
    n = plan.n
    # bordered system [[Mᵀ, conj f], [fᵀ, 0]] [w; μ] = [0; 1]: nonsingular when 0 is a
    # simple eigenvalue with eigenvector f, and then μ = 0 (sparse LU: O(n) for trees)
    Ms = sp.csc_array(M, dtype=np.complex128) if sp.issparse(M) else sp.csc_array(np.asarray(M))
    fcol = sp.csc_array(np.conj(f).reshape(-1, 1))
    frow = sp.csc_array(f.reshape(1, -1))
    K = sp.block_array([[Ms.T, fcol], [frow, None]], format="csc").astype(np.complex128)
    rhs = np.zeros(n + 1, dtype=np.complex128)
    rhs[-1] = 1.0
    try:
        sol = splu(K).solve(rhs)
    except RuntimeError:
        return None, "none"
    if not np.all(np.isfinite(sol)) or abs(sol[-1]) > 1e-8 * max(1.0, float(np.abs(sol).max())):
        return None, "none"
    return sol[:n], "bordered solve"


def _scalable_metrics(
    plan: _Plan, xT: np.ndarray, x0: np.ndarray, notes: list[str]
) -> tuple[float, np.ndarray | None, dict[str, Any]]:
    f = plan.formation
    assert f is not None
    distance = _span_distance(xT, f[:, None], _scale(xT, x0))
    c_fit = _coefficient(f, xT)
    w, source = _left_eigenvector(plan)
    metrics: dict[str, Any] = {"c_fitted": c_fit, "left_eigenvector_source": source}
    limit = None
    if w is None:
        notes.append("no left eigenvector of 0 available: the limit c f is not predicted")
    else:
        with np.errstate(over="ignore", invalid="ignore"):
            c_pred = complex(w @ x0)
            limit = c_pred * f
        if np.all(np.isfinite(limit)):
            _coefficient_metrics(metrics, c_fit, c_pred, notes)
        else:
            limit = None
            notes.append("c = wᵀ x(0) or the limit c f overflows double precision: not predicted")
    return distance, limit, metrics


def _timespower_of_two_scale(z: complex, d: float) -> complex | None:
    """``z·d`` for a power of two ``d``, None when it is not representable."""
    with np.errstate(over="ignore", invalid="ignore"):
        out = complex(z.real * d, z.imag * d)
    return out if np.isfinite(out.real) and np.isfinite(out.imag) else None


def _coefficient(v: np.ndarray, x: np.ndarray) -> complex | None:
    """``c`` minimising ``‖x − c v‖`` (``vᴴx / vᴴv``), None when it is not representable.

    Computed from ``v`` and ``x`` scaled exactly by powers of two (``vᴴv`` of a
    formation of size 1e200 overflows, and BLAS does so silently).  O(n).
    """
    sv, sx = power_of_two_scale(v), power_of_two_scale(x)
    vs, xs = divide_exactly(v, sv), divide_exactly(x, sx)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        unit = complex(np.vdot(vs, xs) / np.vdot(vs, vs))
        exponent = int(np.frexp(sx)[1]) - int(np.frexp(sv)[1])
        out = complex(np.ldexp(unit.real, exponent), np.ldexp(unit.imag, exponent))
    return out if np.isfinite(out.real) and np.isfinite(out.imag) else None


def _coefficient_metrics(
    metrics: dict[str, Any], c_fit: complex | None, c_pred: complex | None, notes: list[str]
) -> None:
    """``c_fitted``, ``c_predicted`` and ``c_error`` (each None when not representable)."""
    with np.errstate(over="ignore", invalid="ignore"):
        error = None if c_fit is None or c_pred is None else abs(c_fit - c_pred)
    if error is not None and not np.isfinite(error):
        error = None
    metrics.update(c_fitted=c_fit, c_predicted=c_pred, c_error=error)
    if c_fit is None or c_pred is None:
        notes.append("the coefficient c of the limit c·v is not representable in double precision")


def _rotation_rate(
    times: np.ndarray, states: np.ndarray, f: np.ndarray, notes: list[str]
) -> float | None:
    """Rate of ``arg c'(t)`` over the last quarter of the samples (``x ≈ c·1 + c'(t) f``)."""
    tail = max(2, times.size // 4)
    if times.size < 2:
        notes.append("one sample only: the achieved rotation rate is not measured")
        return None
    # f scaled by a power of two: lstsq's cut-off would drop 1 next to a huge f, and
    # only the phase of the coefficient is used
    basis = np.column_stack([np.ones_like(f), divide_exactly(f, power_of_two_scale(f))])
    coeffs = np.linalg.lstsq(basis, states[-tail:].T, rcond=None)[0][1]
    if np.any(coeffs == 0):
        notes.append("the formation component vanished: no rotation rate")
        return None
    phase = np.unwrap(np.angle(coeffs))
    t_tail = times[-tail:]
    # on a time axis scaled to [0, 1]: the squares of a span like 1e-300 underflow
    span = float(t_tail[-1] - t_tail[0])
    turn = float(np.polyfit((t_tail - t_tail[0]) / span, phase, 1)[0])  # phase change
    if abs(turn) <= 1e3 * _ROUNDING * max(1.0, float(np.abs(phase).max())):
        notes.append(
            "the phase of the formation changes by less than its rounding over the samples' "
            "time span: the rotation rate is not measured; sample a longer span"
        )
        return None
    with np.errstate(over="ignore"):
        slope = turn / span
    return slope if np.isfinite(slope) else None


def _circular_metrics(
    plan: _Plan,
    times: np.ndarray,
    states: np.ndarray,
    x0: np.ndarray,
    modal: tuple[np.ndarray, np.ndarray] | None,
    notes: list[str],
) -> tuple[float, np.ndarray | None, dict[str, Any]]:
    f = plan.formation
    assert f is not None
    xT = states[-1]
    ones = np.ones_like(f)
    distance = _span_distance(xT, np.column_stack([ones, f]), _scale(xT, x0))
    rate = plan.extras.get("rate")
    metrics: dict[str, Any] = {"rate": None if rate is None else float(rate)}
    achieved = _rotation_rate(times, states, f, notes)
    metrics["achieved_rate"] = achieved
    if rate is not None and achieved is not None:
        metrics["rate_error"] = abs(achieved - float(rate))
        step = float(np.min(np.diff(times))) if times.size > 1 else 0.0
        if step * abs(float(rate)) >= np.pi:
            notes.append("the time grid is too coarse to resolve the rotation (|b|·Δt ≥ π)")
    target = plan.extras.get("target_index")
    if target is not None:
        target = int(target)
        metrics["target_index"] = target
        metrics["target_drift"] = float(abs(xT[target] - x0[target]))
    limit = None
    left = plan.extras.get("left_eigenvectors")
    if left is not None and np.shape(left) == (2, plan.n) and rate is not None:
        # rows w₀, w₁ with x(t) → (w₀ᵀx(0))·1 + (w₁ᵀx(0)) f e^{jbt} (Proposition 6)
        with np.errstate(over="ignore", invalid="ignore"):
            c, c_prime = np.asarray(left, dtype=np.complex128) @ x0
            limit = c * ones + c_prime * f * np.exp(1j * float(rate) * float(times[-1]))
        metrics["left_eigenvector_source"] = "extras"
        if np.all(np.isfinite(limit)) and np.isfinite(c) and np.isfinite(c_prime):
            metrics.update(center_predicted=complex(c), scale_predicted=complex(c_prime))
        else:
            limit = None
            notes.append(
                "c = w₀ᵀx(0), c' = w₁ᵀx(0) or the limit c·1 + c' f e^{jbT} overflows double "
                "precision (w₁ is about 1/f): not predicted"
            )
    elif modal is not None:
        limit = modal[0]
        metrics["left_eigenvector_source"] = "modes of V"
    else:
        notes.append("no left eigenvectors: the limit c·1 + c' f e^{jbt} is not predicted")
    return distance, limit, metrics


def _rigid_metrics(
    plan: _Plan, xT: np.ndarray, x0: np.ndarray, notes: list[str]
) -> tuple[float, np.ndarray | None, dict[str, Any]]:
    f = plan.formation
    assert f is not None
    d = float(plan.extras["size"])
    i0, i1 = _leaders(plan)
    # distance to {c·1 + d f e^{jθ}}: remove means, best θ aligns d·f with x
    xc = xT - xT.mean()
    fc = f - f.mean()
    inner = np.vdot(
        divide_exactly(fc, power_of_two_scale(fc)), divide_exactly(xc, power_of_two_scale(xc))
    )
    rotation = np.exp(1j * np.angle(inner)) if inner != 0 else 1.0
    residual = xc - d * rotation * fc
    distance = _relative(safe_norm(residual), _scale(xT, x0))
    center = complex((xT - d * rotation * f).mean())
    metrics: dict[str, Any] = {
        "size": d,
        "leaders": (i0, i1),
        "leader_distance": float(abs(xT[i1] - xT[i0])),
        "target_leader_distance": d * float(abs(f[i1] - f[i0])),
        "rotation": float(np.angle(rotation)),
        "center": center,
    }
    metrics["leader_distance_error"] = abs(
        metrics["leader_distance"] - metrics["target_leader_distance"]
    )
    # prediction: with the leaders' linear rows zero, ẋ₀ + ẋ₁ = 0 and the leader
    # difference keeps its direction, so c and θ follow from x(0) alone
    M = plan.closed_loop
    rows = sp.csr_array(M)[[i0, i1], :].toarray() if sp.issparse(M) else np.asarray(M)[[i0, i1]]
    scale = max(
        1.0, float(np.abs(sp.csr_array(M).data).max() if sp.issparse(M) else np.abs(M).max())
    )
    limit = None
    if np.abs(rows).max() <= 1e3 * _ROUNDING * scale and f[i1] != f[i0]:
        direction = (x0[i1] - x0[i0]) / abs(x0[i1] - x0[i0])
        e_theta = direction / ((f[i1] - f[i0]) / abs(f[i1] - f[i0]))
        c = (x0[i0] + x0[i1] - d * (f[i0] + f[i1]) * e_theta) / 2
        limit = c + d * f * e_theta
        metrics["rotation_predicted"] = float(np.angle(e_theta))
        metrics["center_predicted"] = complex(c)
    else:
        notes.append("the leaders' linear rows are not zero: the rigid limit is not predicted")
    return distance, limit, metrics


def _assignment_metrics(
    plan: _Plan,
    xT: np.ndarray,
    x0: np.ndarray,
    modal: tuple[np.ndarray, np.ndarray] | None,
    marginal: np.ndarray,
) -> tuple[float, np.ndarray | None, dict[str, Any]]:
    V = plan.eigenvectors
    assert V is not None
    metrics: dict[str, Any] = {"marginal_modes": marginal.tolist()}
    if marginal.size == 0:  # every mode decays: the target set is the origin
        distance = _relative(safe_norm(xT), _scale(xT, x0))
    else:
        distance = _span_distance(xT, V[:, marginal], _scale(xT, x0))
    return distance, (None if modal is None else modal[0]), metrics


def _marginal_limit(plan: _Plan, z0: np.ndarray, T: float, marginal: np.ndarray) -> np.ndarray:
    """The part of ``V D e^{JT} z(0)`` carried by the modes with ``Re λ = 0``.

    ``z(0) = (V D)⁻¹ x(0)``, the modal coordinates of the scaled columns
    (:meth:`_Plan.scaled_eigenvectors`).
    """
    V, lam, sizes = plan.scaled_eigenvectors(), plan.eigenvalues, plan.block_sizes
    assert lam is not None and sizes is not None
    limit = np.zeros(plan.n, dtype=np.complex128)
    if marginal.size == 0:
        return limit
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    keep = np.zeros(plan.n, dtype=bool)
    keep[marginal] = True
    for s, d in zip(starts.tolist(), sizes.tolist(), strict=True):
        if not keep[s]:
            continue
        W = _jordan_weights(complex(lam[s]), np.array([T]), d)[0]
        H = sla.hankel(z0[s : s + d], np.zeros(d, dtype=np.complex128))
        limit += V[:, s : s + d] @ (W @ H)
    return limit


def _assignment_formation(plan: _Plan, marginal: np.ndarray) -> np.ndarray | None:
    """The formation of a bare assignment: its one marginal mode not proportional to 1."""
    V = plan.eigenvectors
    assert V is not None
    cols = [
        V[:, k]
        for k in marginal.tolist()
        if not np.allclose(V[:, k], V[0, k], rtol=1e-12, atol=1e-12 * np.abs(V[:, k]).max())
    ]
    return cols[0] if len(cols) == 1 else None
