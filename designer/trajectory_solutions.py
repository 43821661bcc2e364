"""The solutions behind :func:`designer.simulate` (docs/theory.md §9).

Modal (``x(t) = V e^{Jt} V⁻¹ x(0)``, Jordan blocks included), the closed-form
star and cycle trajectories, ``expm_multiply`` with its work estimate, and the
adaptive ODE of the nonlinear rigid formation.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import aslinearoperator, expm_multiply, onenormest

from ._linalg import (
    divide_exactly,
    power_of_two_scale,
)
from .errors import InvalidInputError, SolverError
from .simulation_plan import _ROUNDING, _chunks, _Plan
from .two_leaders import rigid_vector_field

__all__ = ["expm_work"]


def _jordan_weights(lam: complex, times: np.ndarray, size: int) -> np.ndarray:
    """``W[k, m] = e^{λ t_k} t_k^m / m!`` for ``m < size`` (the rows of ``e^{J t}``).

    Computed as one exponential of ``λt + m log t − log m!`` so that neither
    ``t^m`` nor ``m!`` overflows on their own.
    """
    from scipy.special import gammaln  # here: `import designer` stays light (issue 18)

    m = np.arange(size)
    W = np.zeros((times.size, size), dtype=np.complex128)
    positive = times > 0
    tp = times[positive]
    W[positive] = np.exp(
        lam * tp[:, None] + m[None, :] * np.log(tp)[:, None] - gammaln(m + 1.0)[None, :]
    )
    W[~positive, 0] = 1.0
    return W


def _modal_states(
    V: np.ndarray,
    lam: np.ndarray,
    sizes: np.ndarray,
    lu_piv: tuple[np.ndarray, np.ndarray],
    x0: np.ndarray,
    times: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """``x(t) = V e^{J t} V⁻¹ x(0)`` for every sample, from one LU of ``V``.

    Returns the states and the modal coordinates ``z(0) = V⁻¹ x(0)``.
    """
    z0 = sla.lu_solve(lu_piv, x0, check_finite=False)
    n = V.shape[0]
    Z = np.empty((times.size, n), dtype=np.complex128)
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.int64)
    simple = starts[sizes == 1]
    if simple.size:
        Z[:, simple] = np.exp(np.outer(times, lam[simple])) * z0[simple]
    for s, d in zip(starts[sizes > 1].tolist(), sizes[sizes > 1].tolist(), strict=True):
        # inside a block: z_{s+i}(t) = e^{λt} Σ_m t^m/m! z_{s+i+m}(0)
        W = _jordan_weights(complex(lam[s]), times, d)
        H = sla.hankel(z0[s : s + d], np.zeros(d, dtype=np.complex128))  # H[m, i] = z0[s+m+i]
        Z[:, s : s + d] = W @ H
    return Z @ V.T, z0


def _star_root(M: np.ndarray | sp.sparray) -> int | None:
    """The root ``r`` when every off-diagonal entry of ``M`` is in column ``r``.

    Entries at rounding level (``64·eps·max(1, ‖M‖_max)``) do not count; the
    root's own row may keep only its diagonal.  O(nnz).
    """
    n = int(M.shape[0])
    if n < 2:
        return None
    if sp.issparse(M):
        coo = sp.coo_array(M)
        rows, cols, vals = coo.row, coo.col, np.abs(coo.data)
    else:
        A = np.asarray(M)
        rows, cols = np.nonzero(A)
        vals = np.abs(A[rows, cols])
    scale = max(1.0, float(vals.max()) if vals.size else 0.0)
    big = (vals > _ROUNDING * scale) & (rows != cols)
    rows, cols = rows[big], cols[big]
    if rows.size == 0:
        return None
    root = int(cols[0])
    if np.any(cols != root) or np.any(rows == root):
        return None
    return root


def _phi1(z: np.ndarray) -> np.ndarray:
    """``(e^z − 1)/z`` with its limit 1 at ``z = 0``, accurate for small ``|z|``."""
    out = np.ones_like(z, dtype=np.complex128)
    nz = z != 0
    out[nz] = np.expm1(z[nz]) / z[nz]
    return out


def _star_states(
    M: np.ndarray | sp.sparray, root: int, x0: np.ndarray, times: np.ndarray
) -> np.ndarray:
    """Exact star trajectories: the root is autonomous, every other agent follows it.

    ``ẋ_r = μ x_r`` and ``ẋᵢ = λᵢ xᵢ + κᵢ x_r`` give
    ``xᵢ(t) = e^{λᵢt} xᵢ(0) + κᵢ x_r(0) e^{λᵢt} t φ₁((μ − λᵢ)t)`` with
    ``φ₁(z) = (e^z − 1)/z`` (for the designed star ``μ = 0``).  O(n) per sample.
    """
    if sp.issparse(M):
        csc = sp.csc_array(M)
        diag = np.asarray(csc.diagonal(), dtype=np.complex128)
        kappa = np.asarray(csc[:, [root]].toarray()[:, 0], dtype=np.complex128)
    else:
        A = np.asarray(M, dtype=np.complex128)
        diag = np.diag(A).copy()
        kappa = A[:, root].copy()
    kappa[root] = 0.0
    mu = diag[root]
    forced = kappa * x0[root]
    X = np.empty((times.size, x0.size), dtype=np.complex128)
    for rows in _chunks(times.size, x0.size):
        tk = times[rows]
        decay = np.exp(np.outer(tk, diag))
        X[rows] = decay * x0[None, :] + forced[None, :] * _star_forcing(diag, mu, tk, decay)
        X[rows, root] = np.exp(mu * tk) * x0[root]
    return X


def _star_forcing(lam: np.ndarray, mu: complex, t: np.ndarray, decay: np.ndarray) -> np.ndarray:
    """``e^{λt} t φ₁((μ − λ)t) = (e^{μt} − e^{λt})/(μ − λ)`` for every sample and agent.

    The φ₁ form is used where ``|(μ − λ)t| ≤ 1`` (no cancellation, ``e^z`` bounded);
    elsewhere the difference of exponentials, which stays finite at large ``t``
    where ``e^{λt} · φ₁`` would be ``0 · ∞`` (found by fuzzing the service with
    ``t_final = 10⁶``).  ``decay`` is ``e^{λt}``.
    """
    gap = mu - lam
    z = np.outer(t, gap)
    near = np.abs(z) <= 1.0
    out = decay * t[:, None] * _phi1(np.where(near, z, 0.0))
    far = ~near
    if far.any():
        safe_gap = np.where(gap == 0, 1.0, gap)
        apart = (np.exp(mu * t)[:, None] - decay) / safe_gap[None, :]
        out[far] = apart[far]
    return out


def _cycle_parameters(M: np.ndarray | sp.sparray, f: np.ndarray) -> float | None:
    """``s`` when ``M = s·diag(f)(P − I)diag(f)⁻¹`` to rounding (docs/theory.md §4), else None.

    O(nnz): every stored entry is either on the diagonal (``−s``), at
    ``(i, i+1 mod n)`` (``s fᵢ/f_{i+1}``) or at rounding level.
    """
    n = int(M.shape[0])
    if n < 2 or np.any(f == 0):
        return None
    coo = sp.coo_array(M) if sp.issparse(M) else sp.coo_array(np.asarray(M))
    rows, cols = coo.row.astype(np.int64), coo.col.astype(np.int64)
    vals = np.asarray(coo.data, dtype=np.complex128)
    scale = max(1.0, float(np.abs(vals).max()) if vals.size else 0.0)
    tol = 1e3 * _ROUNDING * scale
    on_diag = rows == cols
    on_next = cols == (rows + 1) % n
    diag = np.zeros(n, dtype=np.complex128)
    diag[rows[on_diag]] = vals[on_diag]
    s = -complex(diag[0])
    if abs(s.imag) > tol or s.real <= 0:
        return None
    sup = np.zeros(n, dtype=np.complex128)
    sup[rows[on_next]] = vals[on_next]
    nxt = (np.arange(n) + 1) % n
    if np.abs(diag + s.real).max() > tol or np.abs(sup - s.real * f / f[nxt]).max() > tol:
        return None
    others = ~(on_diag | on_next)
    if np.any(np.abs(vals[others]) > tol):
        return None
    return float(s.real)


def _cycle_states(s: float, f: np.ndarray, x0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Exact cycle trajectories by FFT: ``ẏᵢ = s(y_{i+1} − yᵢ)`` in ``y = x / f``.

    The shift has Fourier multipliers ``e^{2πjk/n}``, so mode ``k`` evolves by
    ``exp(s(e^{2πjk/n} − 1)t)``.  O(n log n) per sample.  ``x`` and ``f`` are
    scaled by powers of two first (``x / f`` of a tiny ``f`` overflows): with
    ``x = σₓ x̂`` and ``f = σ_f f̂``, ``x(t) = σₓ (f̂ ⊙ ŷ(t))`` where ``ŷ(0) = x̂ / f̂``.
    Entries of ``x / f`` beyond double precision (``f`` spread over more than
    ~300 orders of magnitude) leave inf/NaN, which the caller checks.
    """
    n = f.size
    sx = power_of_two_scale(x0)
    fs, xs = divide_exactly(f, power_of_two_scale(f)), divide_exactly(x0, sx)
    X = np.empty((times.size, n), dtype=np.complex128)
    with np.errstate(over="ignore", invalid="ignore"):
        Y0 = np.fft.fft(xs / fs)
        rate = s * (np.exp(2j * np.pi * np.arange(n) / n) - 1.0)
        for rows in _chunks(times.size, n):
            Y = np.exp(np.outer(times[rows], rate))
            Y *= Y0[None, :]
            X[rows] = np.fft.ifft(Y, axis=1) * fs[None, :] * sx
    return X


def _expm_states(M: np.ndarray | sp.sparray, x0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """``e^{M t} x(0)`` on the grid by ``expm_multiply`` (Al-Mohy & Higham 2011).

    A uniform grid is one call; otherwise one call per interval, each starting
    from the previous sample (rounding only: the algorithm works to unit roundoff).
    """
    A = sp.csr_array(M, dtype=np.complex128) if sp.issparse(M) else np.asarray(M, complex)
    steps = np.diff(times)
    if times.size >= 2 and np.allclose(steps, steps[0], rtol=1e-12, atol=0.0):
        X = expm_multiply(
            A, x0, start=float(times[0]), stop=float(times[-1]), num=times.size, endpoint=True
        )
        return np.asarray(X, dtype=np.complex128)
    X = np.empty((times.size, x0.size), dtype=np.complex128)
    x, previous = x0, 0.0
    for k, tk in enumerate(times.tolist()):
        if tk > previous:
            x = np.asarray(expm_multiply(A * (tk - previous), x), dtype=np.complex128)
        X[k] = x
        previous = tk
    return X


#: θ_m of Al-Mohy & Higham (2011), Table A.3 (double precision, as scipy's expm_multiply):
#: a Taylor polynomial of degree m is accurate to unit roundoff on ‖t A‖ ≤ θ_m
_EXPM_THETA = {
    1: 2.29e-16, 2: 2.58e-08, 3: 1.39e-05, 4: 3.40e-04, 5: 2.40e-03, 6: 9.07e-03,
    7: 2.38e-02, 8: 5.00e-02, 9: 8.96e-02, 10: 1.44e-01, 11: 2.14e-01, 12: 3.00e-01,
    13: 4.00e-01, 14: 5.14e-01, 15: 6.41e-01, 16: 7.81e-01, 17: 9.31e-01, 18: 1.09,
    19: 1.26, 20: 1.44, 21: 1.62, 22: 1.82, 23: 2.01, 24: 2.22, 25: 2.43, 26: 2.64,
    27: 2.86, 28: 3.08, 29: 3.31, 30: 3.54, 35: 4.70, 40: 6.00, 45: 7.20, 50: 8.50,
    55: 9.90,
}  # fmt: skip


_EXPM_M_MAX = 55


#: the largest p with p(p − 1) ≤ m_max + 1 (code fragment 3.1)
_EXPM_P_MAX = 8


#: condition (3.13) of Al-Mohy & Higham with one right-hand side and ell = 2: up to this
#: ‖tA‖₁ the number of Taylor steps follows from ‖tA‖₁ alone
_EXPM_CHEAP = 2 * 2 * _EXPM_P_MAX * (_EXPM_P_MAX + 3) * _EXPM_THETA[_EXPM_M_MAX] / _EXPM_M_MAX


#: the fixed cost of one product in expm_multiply's loop, in multiply–adds (≈ 1 µs)
_EXPM_STEP_COST = 1000


def _taylor_steps(norm: float, alphas: dict[int, float] | None) -> tuple[int, int]:
    """``(m, s)`` minimising ``m·s``: Al-Mohy & Higham's code fragment 3.1.

    ``s`` Taylor steps of degree ``m`` (``m·s`` matrix–vector products);
    ``norm = ‖tA‖₁``; ``alphas[p] = max(d_p, d_{p+1})`` with
    ``d_p ≈ ‖(tA)^p‖₁^{1/p}`` when the cheap bound (3.13) does not hold, else
    None (``s = ⌈‖tA‖₁/θ_m⌉``).
    """
    if norm == 0:
        return 0, 1
    candidates: list[tuple[int, int]] = []
    if alphas is None:
        candidates = [(m, int(np.ceil(norm / theta))) for m, theta in _EXPM_THETA.items()]
    else:
        for p in range(2, _EXPM_P_MAX + 1):
            for m, theta in _EXPM_THETA.items():
                if m >= p * (p - 1) - 1:
                    candidates.append((m, max(1, int(np.ceil(alphas[p] / theta)))))
    return min(candidates, key=lambda ms: ms[0] * ms[1])


def expm_work(closed_loop: np.ndarray | sp.sparray, times: np.ndarray) -> tuple[int, float]:
    """Estimated cost of ``method="expm_multiply"`` on ``times``: (products, work).

    The matrix–vector products are bounded by expm_multiply's own choice
    (Al-Mohy & Higham 2011, code fragment 3.1 on ``t_last (M − μI)`` with
    ``μ = trace M / n``; ``‖(tA)^p‖₁`` by :func:`scipy.sparse.linalg.onenormest`):
    ``m·s`` products for ``s`` Taylor steps of degree ``m``, plus ``m`` per
    sample when the grid has more samples than steps (algorithm 5.2 expands
    every sample inside a step), else ``m_h·s_h`` per interval ``h``.  The
    Taylor series usually stops early, so the run takes fewer (1 to 4 times
    fewer in our measurements).  The work is
    products × (nnz(M) + n + 1000): one sparse product plus the fixed cost of
    one step of expm_multiply's Python loop (about 1 µs, the cost of ~1000
    multiply–adds), so that a budget bounds the time at every size.  It grows
    like ‖M‖·t: a stiff loop simulated over a long horizon costs far more than
    its size suggests.

    Notes
    -----
    O(nnz) for ``‖M − μI‖₁``; when bound (3.13) fails, about 2·p·(p + 1)
    products more for the power estimates, p ≤ 9.  Cheap next to the run it
    bounds.
    """
    A = sp.csr_array(closed_loop, dtype=np.complex128)
    n = int(A.shape[0])
    samples = int(np.size(times))
    t_last = float(times[-1]) if samples else 0.0
    mu = complex(A.diagonal().sum()) / max(n, 1)
    shifted = sp.csr_array(A - mu * sp.eye_array(n, dtype=np.complex128, format="csr"))
    with np.errstate(over="ignore", invalid="ignore"):
        norm = float(np.abs(shifted).sum(axis=0).max()) * t_last if n else 0.0
    if not np.isfinite(norm):
        return _EXPM_M_MAX * max(samples, 1), float("inf")
    alphas: dict[int, float] | None = None
    if norm > _EXPM_CHEAP:
        op = aslinearoperator(shifted * t_last)
        d: dict[int, float] = {}
        for p in range(2, _EXPM_P_MAX + 2):
            with np.errstate(over="ignore", invalid="ignore"):
                d[p] = float(onenormest(op**p)) ** (1.0 / p) if n > 1 else norm
        alphas = {p: max(d[p], d[p + 1]) for p in range(2, _EXPM_P_MAX + 1)}
    m, steps = _taylor_steps(norm, alphas)
    intervals = max(samples - 1, 0)
    if 0 < intervals <= steps:
        # algorithm 5.2 with q ≤ s: each interval h = t/q gets its own (m, s) for h A
        h_norm = norm / intervals
        h_alphas = (
            None
            if alphas is None or h_norm <= _EXPM_CHEAP
            else {p: a / intervals for p, a in alphas.items()}
        )
        m_h, s_h = _taylor_steps(h_norm, h_alphas)
        products = intervals * m_h * s_h
    else:
        products = m * steps + m * intervals
    return products, float(products) * float(A.nnz + n + _EXPM_STEP_COST)


def _check_work(plan: _Plan, times: np.ndarray, max_work: float | None) -> None:
    """Refuse, before integrating, an expm_multiply run estimated above ``max_work``."""
    if max_work is None:
        return
    products, work = expm_work(plan.closed_loop, times)
    if work <= max_work:
        return
    raise InvalidInputError(
        f"simulating this design up to t = {float(times[-1]):.4g} by expm_multiply needs about "
        f"{products:.3g} matrix–vector products ({work:.3g} multiply–adds), more than the "
        f"budget max_work = {max_work:.3g}: the cost grows like ‖M‖₁·t (a fast, stiff closed "
        "loop over a long horizon). Shorten the horizon (t_final) — a loop with margin m "
        "has settled by t ≈ 40/m — or use a smaller margin, or raise max_work.",
        products=int(products),
        work=float(work),
        max_work=float(max_work),
    )


def _refuse_overflow(plan: _Plan, states: np.ndarray, times: np.ndarray, x0: np.ndarray) -> None:
    """Raise when the computed states hold inf/NaN: the trajectory left double precision."""
    finite = np.all(np.isfinite(states), axis=1)
    if finite.all():
        return
    k = int(np.flatnonzero(~finite)[0])
    last = f"{float(times[k - 1]):.4g}" if k > 0 else "0"
    verification = getattr(plan.design, "verification", None)
    lam = plan.eigenvalues
    growth = float(np.max(lam.real)) if lam is not None and lam.size else None
    if verification is not None and not verification.converges:
        why = "the design does not converge (verification.converges is False)"
    elif growth is not None and growth > 0:
        why = f"the closed loop has an eigenvalue with Re λ = {growth:.4g} > 0"
    else:
        why = "the transient from this x(0) grows beyond the largest float"
    if growth is not None and growth > 0:
        size = float(np.max(np.abs(x0))) if x0.size else 0.0
        ln_size = float(np.log(size)) if size > 0 else 0.0
        when = (709.78 - ln_size) / growth  # ln(1.8e308) = 709.78
        why += f" (e^{{{growth:.3g} t}}·|x(0)| reaches 1.8e308 near t ≈ {when:.4g})"
    raise InvalidInputError(
        f"the trajectory overflows double precision at about t = {float(times[k]):.4g} (last "
        f"finite sample t = {last}): {why}. Shorten t (t_final) to before the overflow, or "
        "simulate a design that converges.",
        overflow_time=float(times[k]),
        sample=k,
    )


def _leaders(plan: _Plan) -> tuple[int, int]:
    leaders = plan.extras.get("leaders", (0, 1))
    return int(leaders[0]), int(leaders[1])


class _BudgetExceeded(Exception):
    pass


_ODE_METHODS = ("LSODA", "DOP853", "RK45", "RK23", "Radau", "BDF")


def _ode_states(
    plan: _Plan,
    x0: np.ndarray,
    times: np.ndarray,
    rtol: float,
    atol: float,
    ode_method: str,
    max_evaluations: int,
) -> tuple[np.ndarray, dict[str, Any]]:
    from scipy.integrate import solve_ivp  # here: `import designer` stays light (issue 18)

    n = plan.n
    vector_field = rigid_vector_field(plan.design)
    calls = [0]

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        calls[0] += 1
        if calls[0] > max_evaluations:
            raise _BudgetExceeded
        dx = np.asarray(vector_field(y[:n] + 1j * y[n:]), dtype=np.complex128)
        return np.concatenate([dx.real, dx.imag])

    y0 = np.concatenate([x0.real, x0.imag])
    info: dict[str, Any] = {"ode_method": ode_method, "rtol": rtol, "atol": atol}
    if times[-1] == 0:
        info["nfev"] = 0
        return np.tile(x0, (times.size, 1)), info
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            # a blow-up shows as a failed solve (reported below), not as a numpy warning
            sol = solve_ivp(
                rhs,
                (0.0, float(times[-1])),
                y0,
                method=ode_method,
                t_eval=times,
                rtol=rtol,
                atol=atol,
            )
    except _BudgetExceeded:
        raise SolverError(
            f"solve_ivp ({ode_method}, rtol={rtol:g}, atol={atol:g}) needed more than "
            f"{max_evaluations} evaluations of the vector field before t = {times[-1]:g}; "
            "the leaders' loop is very stiff for this x0 and d — try a stiff ode_method "
            "('LSODA', 'Radau', 'BDF'), a shorter horizon, or raise ode_max_evaluations.",
            ode_method=ode_method,
            evaluations=max_evaluations,
        ) from None
    solved_t = np.asarray(sol.t, dtype=float)
    solved_y = np.asarray(sol.y, dtype=float)
    if (
        not sol.success
        or solved_y.ndim != 2
        or solved_y.shape[1] != times.size
        or not np.all(np.isfinite(solved_y))
    ):
        reached = float(solved_t[-1]) if solved_t.size else 0.0
        raise SolverError(
            f"solve_ivp ({ode_method}, rtol={rtol:g}, atol={atol:g}) stopped at "
            f"t = {reached:g}: {sol.message}; try a shorter horizon, "
            "looser tolerances or ode_method='Radau'.",
            ode_method=ode_method,
        )
    info["nfev"] = int(sol.nfev)
    Y = solved_y.T
    return Y[:, :n] + 1j * Y[:, n:], info
