"""Closed-loop trajectories of a design, and how close they end to the target set.

docs/theory.md §9.  The designer knows the eigenstructure it assigned, so a linear
closed loop has an exact solution and needs no ODE integrator:

- ``"modal"``: ``x(t) = V e^{J t} V⁻¹ x(0)`` with Jordan blocks included, one
  LU of ``V`` reused for every sample (dense designs with a well-conditioned
  ``V``);
- ``"star"``: the closed form of a star out of a root ``r`` (docs/theory.md §4),
  ``xᵢ(t) = e^{λᵢ t} xᵢ(0) + κᵢ x_r(0) (e^{λᵢ t} − 1)/λᵢ`` with
  ``κᵢ = M[i, r]`` — for the designed star ``κᵢ = −λᵢ fᵢ/f_r`` and this is
  the issue's ``e^{λᵢt}(xᵢ(0) − fᵢx_r(0)/f_r) + fᵢx_r(0)/f_r``; O(n) per sample;
- ``"cycle"``: the designed cycle is ``diag(f) · s(P − I) · diag(f)⁻¹`` with
  ``P`` the cyclic shift, a circulant in ``y = x / f``: one FFT per sample;
- ``"expm_multiply"``: ``scipy.sparse.linalg.expm_multiply`` on the time
  grid, never a dense matrix (sparse and hierarchical designs, trees deeper
  than a star, or a dense design whose ``V`` is poorly conditioned);
- ``"ode"``: the rigid formation (Problem 2) is nonlinear;
  ``scipy.integrate.solve_ivp`` on the vector field of
  :func:`designer.formations.rigid_vector_field`, complex state packed in
  real, with the stated ``rtol`` and ``atol``.

Every :class:`Trajectory` reports its distance to the design's target set
at the final time and the limit predicted from ``x(0)`` (Proposition 1:
``c = wᵀ x(0)`` with ``w`` the left eigenvector of 0).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.integrate import solve_ivp
from scipy.sparse.linalg import aslinearoperator, expm_multiply, onenormest, splu
from scipy.special import gammaln

from ._checks import as_count, as_vector
from ._linalg import (
    column_scales,
    divide_exactly,
    factor_eigenvectors,
    power_of_two_scale,
    safe_norm,
)
from .assign import Assignment
from .closed_forms import CLOSED_FORMS
from .design import FormationDesign
from .errors import IllConditionedError, InvalidInputError, SolverError
from .topologies import StructuredLoop
from .two_leaders import rigid_vector_field

__all__ = [
    "Trajectory",
    "simulate",
    "expm_work",
    "METHODS",
    "MODAL_MAX_CONDITION",
    "DEFAULT_MAX_SAMPLES",
]

#: the closed-form trajectory methods, from the topology registry (star, cycle)
FAST_PATHS: tuple[str, ...] = tuple(
    c.trajectory for c in CLOSED_FORMS.values() if c.trajectory is not None
)

#: Values accepted by ``simulate(..., method=...)``.
METHODS = ("auto", "modal", *FAST_PATHS, "expm_multiply", "ode")

#: ``method="auto"`` uses the modal solution only up to this cond(V): its
#: rounding error grows like cond(V)·eps, so 1e6 keeps about 1e-10.
MODAL_MAX_CONDITION = 1e6

DEFAULT_MAX_SAMPLES = 10_000

#: entries of the closed loop this far below its scale are rounding, not edges
_ROUNDING = 64 * np.finfo(float).eps

#: samples are processed in blocks of about this many complex numbers, so that the
#: temporaries of the closed forms stay a small fraction of the returned states
_CHUNK = 1 << 21


def _chunks(samples: int, n: int) -> list[slice]:
    rows = max(1, _CHUNK // max(n, 1))
    return [slice(k, min(k + rows, samples)) for k in range(0, samples, rows)]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A sampled closed-loop trajectory and its convergence metrics.

    Attributes
    ----------
    times : ndarray, shape (T,)
        Sample times (``x(0)`` is the state at time 0, before ``times[0]``
        when ``times[0] > 0``).
    states : ndarray, shape (T, n), complex
        ``states[k] = x(times[k])``: agent ``i``'s position in the complex plane.
    method : str
        How the states were computed: ``"modal"``, ``"star"``, ``"cycle"``,
        ``"expm_multiply"`` or ``"ode"``.
    problem : str or None
        ``"scalable"``, ``"rigid"``, ``"circular"`` (Problems 1–3), or None for a
        bare :class:`~designer.Assignment`.
    target : str
        The target set the distance is measured to, in words.
    target_distance : float
        Distance of ``x(T)`` (the last sample) to the target set, relative to
        ``max(‖x(T)‖, ‖x(0)‖)`` (so that a formation shrinking to the origin,
        ``c = 0``, still converges): Problem 1, ``span{f}``; Problem 2, ``{c·1 + d f e^{jθ}}``
        (best ``c`` and ``θ``); Problem 3, ``span{1, f}`` (the set
        ``{c·1 + c' f e^{jbT}}``); an assignment, the span of its modes with
        ``Re λ = 0`` (the origin when there is none).
    limit : ndarray or None
        The state at time ``T`` predicted from ``x(0)`` alone (Problem 1:
        ``(wᵀ x(0)) f``; Problem 3: ``c·1 + c' f e^{jbT}``; Problem 2 with the
        paper's leaders: ``c·1 + d f e^{jθ}`` from the conserved leader
        centre and direction), or None when it cannot be predicted.
    limit_distance : float or None
        ``‖x(T) − limit‖ / max(‖x(T)‖, ‖x(0)‖)``.
    initial_state : ndarray, shape (n,)
        ``x(0)``.
    formation : ndarray or None
        The formation vector ``f`` (used by the plots for the outline).
    metrics : dict
        Problem-specific numbers, e.g. ``c_fitted``, ``c_predicted``,
        ``c_error`` (Problem 1); ``leader_distance`` next to
        ``target_leader_distance`` ``= d|f₁ − f₀|`` (Problem 2); ``rate`` and
        ``achieved_rate``, ``target_drift`` (Problem 3); the ODE's ``rtol``,
        ``atol``, ``nfev``.
    condition : float or None
        cond(V) when the modal solution factored ``V`` (with its columns scaled by
        powers of two, one scale per Jordan block, as :func:`designer.assign` does).
    notes : tuple of str
        Why a method was chosen, what could not be predicted.
    """

    times: np.ndarray
    states: np.ndarray
    method: str
    problem: str | None
    target: str
    target_distance: float
    limit: np.ndarray | None
    limit_distance: float | None
    initial_state: np.ndarray
    formation: np.ndarray | None = None
    metrics: dict[str, Any] = field(default_factory=dict)
    condition: float | None = None
    notes: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        return int(self.states.shape[1])

    @property
    def final_state(self) -> np.ndarray:
        """``x(T)``, the last sample."""
        return self.states[-1]

    def converged(self, tol: float = 1e-6) -> bool:
        """True when the final state is within ``tol`` (relative) of the target set."""
        return bool(self.target_distance <= tol)


# ---------------------------------------------------------------------------
# what a design offers the simulator


@dataclass
class _Plan:
    n: int
    closed_loop: np.ndarray | sp.sparray
    problem: str | None
    formation: np.ndarray | None
    eigenvectors: np.ndarray | None
    eigenvalues: np.ndarray | None
    block_sizes: np.ndarray | None
    structure: dict[str, Any]
    extras: dict[str, Any]
    left_eigenvector: np.ndarray | None
    tolerance: float
    design: Any
    factors: tuple[tuple[np.ndarray, np.ndarray], float] | None = None
    scaled: np.ndarray | None = None
    column_scale: np.ndarray | None = None

    def scaled_eigenvectors(self) -> np.ndarray:
        """``V D``: the columns scaled by powers of two, one scale per Jordan block.

        ``D`` is constant inside each block, so ``D e^{Jt} D⁻¹ = e^{Jt}`` and
        ``x(t) = (V D) e^{Jt} (V D)⁻¹ x(0)``: the modal solution is the same, but its
        conditioning is that of the equilibrated columns (a formation column of
        size 1e150 next to unit vectors is no reason for a poor cond(V)).
        """
        if self.scaled is None:
            assert self.eigenvectors is not None
            self.column_scale = column_scales(self.eigenvectors, self.block_sizes)
            self.scaled = self.eigenvectors * self.column_scale[np.newaxis, :]
        return self.scaled

    def factor(self) -> tuple[tuple[np.ndarray, np.ndarray], float]:
        """One LU of ``V D`` and its condition estimate, computed once."""
        if self.factors is None:
            self.factors = factor_eigenvectors(self.scaled_eigenvectors())
        return self.factors


def _plan(design: Any) -> _Plan:
    if isinstance(design, FormationDesign):
        V = None if design.eigenvectors is None else np.asarray(design.eigenvectors, complex)
        lam = None if design.eigenvalues is None else np.asarray(design.eigenvalues, complex)
        sizes = np.asarray(design.block_sizes, dtype=np.int64) if design.block_sizes else None
        if V is not None and (
            lam is None or V.shape != (design.n, design.n) or lam.size != design.n
        ):
            V = None  # an eigenstructure that does not describe the whole loop is not usable
        if V is not None and (sizes is None or int(sizes.sum()) != design.n):
            sizes = np.ones(design.n, dtype=np.int64)
        return _Plan(
            n=design.n,
            closed_loop=design.closed_loop,
            problem=design.problem,
            formation=np.asarray(design.formation, complex),
            eigenvectors=V,
            eigenvalues=lam,
            block_sizes=sizes,
            structure=dict(design.structure),
            extras=dict(design.extras),
            left_eigenvector=design.verification.left_eigenvector,
            tolerance=float(design.verification.tolerance),
            design=design,
        )
    if isinstance(design, Assignment):
        return _Plan(
            n=design.n,
            closed_loop=design.closed_loop,
            problem=None,
            formation=None,
            eigenvectors=np.asarray(design.eigenvectors, complex),
            eigenvalues=np.asarray(design.eigenvalues, complex),
            block_sizes=np.asarray(design.block_sizes, dtype=np.int64),
            structure={"kind": "dense"},
            extras={},
            left_eigenvector=None,
            tolerance=float(design.tolerance),
            design=design,
        )
    if isinstance(design, StructuredLoop):
        return _Plan(
            n=design.n,
            closed_loop=design.closed_loop,
            problem="scalable",
            formation=np.asarray(design.formation, complex),
            eigenvectors=None,
            eigenvalues=None,
            block_sizes=None,
            structure={"kind": design.kind, "parent": design.parent, "root": design.root},
            extras={},
            left_eigenvector=design.left_eigenvector(),
            tolerance=1e-9,
            design=design,
        )
    raise InvalidInputError(
        f"simulate needs a designer.FormationDesign, Assignment or StructuredLoop, got "
        f"{type(design).__name__}; build one with designer.assign or a formation function."
    )


# ---------------------------------------------------------------------------
# input checks


def _check_times(t: Any, max_samples: int) -> np.ndarray:
    as_count("max_samples", max_samples)
    times = as_vector("t", t)
    if np.iscomplexobj(times):
        raise InvalidInputError("t must be real sample times, got complex numbers.")
    if times.size > max_samples:
        raise InvalidInputError(
            f"t asks for {times.size} samples, more than max_samples = {max_samples}; "
            "use a coarser time grid or raise max_samples.",
            samples=int(times.size),
            max_samples=int(max_samples),
        )
    if times[0] < 0:
        raise InvalidInputError(
            f"t must start at a time ≥ 0 (x0 is the state at time 0), got t[0] = {times[0]:g}."
        )
    steps = np.diff(times)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise InvalidInputError(
            f"t must be strictly increasing, but t[{k + 1}] = {times[k + 1]:g} follows "
            f"t[{k}] = {times[k]:g}; sort the sample times and drop duplicates.",
            index=k + 1,
        )
    return times


# ---------------------------------------------------------------------------
# the linear solutions


def _jordan_weights(lam: complex, times: np.ndarray, size: int) -> np.ndarray:
    """``W[k, m] = e^{λ t_k} t_k^m / m!`` for ``m < size`` (the rows of ``e^{J t}``).

    Computed as one exponential of ``λt + m log t − log m!`` so that neither
    ``t^m`` nor ``m!`` overflows on their own.
    """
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


# ---------------------------------------------------------------------------
# the rigid formation (Problem 2)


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


# ---------------------------------------------------------------------------
# target sets and metrics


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


# ---------------------------------------------------------------------------
# the entry point


def _detect_star(plan: _Plan) -> tuple[int, None] | None:
    """``(root, None)`` when the closed loop is a star out of a root (O(nnz))."""
    root = _star_root(plan.closed_loop)
    return None if root is None else (root, None)


def _detect_cycle(plan: _Plan) -> tuple[None, float] | None:
    """``(None, s)`` for the designed cycle ``s·diag(f)(P − I)diag(f)⁻¹`` (O(nnz))."""
    if plan.formation is None or plan.structure.get("kind") not in ("cycle", "dense", None):
        return None
    s = _cycle_parameters(plan.closed_loop, plan.formation)
    return None if s is None else (None, s)


#: each fast path of the registry: its detector, and the refusal when it was asked for
_FAST_DETECTORS = {"star": _detect_star, "cycle": _detect_cycle}
_FAST_REFUSALS = {
    "star": "method='star' needs a closed loop whose only off-diagonal entries are in one "
    "column (a star out of a root); this one is not: use 'auto'.",
    "cycle": "method='cycle' needs the designed cycle s·diag(f)(P − I)diag(f)⁻¹ "
    "(docs/theory.md §4) with every f_i ≠ 0; this closed loop is not one: use 'auto'.",
}


def _choose(
    plan: _Plan, method: str, notes: list[str]
) -> tuple[str, int | None, float | None, float | None]:
    """Pick the solution method; returns (method, star root, cycle scale, cond(V))."""
    if method not in METHODS:
        raise InvalidInputError(
            f"method must be one of {', '.join(METHODS)}, got {method!r}.", method=str(method)
        )
    if plan.problem == "rigid":
        if method not in ("auto", "ode"):
            raise InvalidInputError(
                f"a rigid formation (Problem 2) is nonlinear and is integrated with "
                f"method='ode', not {method!r}.",
                method=method,
            )
        return "ode", None, None, None
    if method == "ode":
        raise InvalidInputError(
            "method='ode' is for the nonlinear rigid formation (Problem 2); this design is "
            "linear and has an exact solution: use 'auto'.",
            method=method,
        )
    for fast in FAST_PATHS:
        if method in ("auto", fast):
            found = _FAST_DETECTORS[fast](plan)
            if found is not None:
                return fast, *found, None  # type: ignore[return-value]
            if method == fast:
                raise InvalidInputError(_FAST_REFUSALS[fast], method=method)
    if method in ("auto", "modal"):
        if plan.eigenvectors is None:
            if method == "modal":
                raise InvalidInputError(
                    "method='modal' needs the design's eigenvector matrix V, and this design "
                    "has none (structured or hierarchical): use 'auto' or 'expm_multiply'.",
                    method=method,
                )
        else:
            if method == "modal":
                return "modal", None, None, plan.factor()[1]
            try:
                cond = plan.factor()[1]
            except IllConditionedError as err:
                cond = err.condition
            if cond <= MODAL_MAX_CONDITION:
                return "modal", None, None, cond
            notes.append(
                f"cond(V) ≈ {cond:.3g} > {MODAL_MAX_CONDITION:.0e}: the modal solution could "
                "lose that many digits, so expm_multiply ran on the closed loop"
            )
    return "expm_multiply", None, None, None


def simulate(
    design: Any,
    x0: Any,
    t: Any,
    *,
    method: str = "auto",
    max_samples: int = DEFAULT_MAX_SAMPLES,
    rtol: float = 1e-10,
    atol: float | None = None,
    ode_method: str = "LSODA",
    ode_max_evaluations: int = 200_000,
    max_work: float | None = None,
) -> Trajectory:
    """Simulate the closed loop of a design from ``x(0)`` on a time grid (docs/theory.md §9).

    Parameters
    ----------
    design : FormationDesign, Assignment or StructuredLoop
        What to simulate.  A rigid formation (``problem == "rigid"``) is
        integrated with its nonlinear control law; everything else is linear,
        ``ẋ = M x``, and solved exactly.  A bare
        :class:`~designer.topologies.StructuredLoop` (star, cycle, line, tree)
        is simulated as Problem 1 with its own formation.
    x0 : (n,) array_like
        Initial positions at time 0 (complex: one point of the plane per agent).
    t : (T,) array_like
        Strictly increasing sample times, ``t[0] ≥ 0``.
    method : {"auto", "modal", "star", "cycle", "expm_multiply", "ode"}
        ``"auto"`` picks, in this order: ``"ode"`` for a rigid formation, the
        ``"star"`` closed form when the closed loop is a star, the ``"cycle"``
        closed form for the designed cycle, the ``"modal"`` solution when the
        design has ``V`` with cond(V) ≤ 1e6, and ``"expm_multiply"`` otherwise.
        Which one ran is reported in ``Trajectory.method`` (and why in
        ``notes``).
    max_samples : int
        Largest number of samples accepted (default 10 000).
    rtol, atol : float
        Tolerances of ``solve_ivp`` (rigid formation only).  ``atol`` defaults
        to ``1e-12 · max(1, d‖f‖∞)``, the scale of the final formation.
    ode_method : str
        ``solve_ivp`` method for the rigid formation.  The default ``"LSODA"``
        switches to a stiff method once the leaders' distance loop (rate
        ``≈ 4 d²|f₁ − f₀|²``) dominates: about 1 500 evaluations for the paper's
        d = 15 over t ∈ [0, 20], where ``"DOP853"`` needs some 50 000.
    ode_max_evaluations : int
        Budget of vector-field evaluations; beyond it the solve stops with a
        :class:`~designer.SolverError` instead of running on.
    max_work : float, optional
        Budget of the ``"expm_multiply"`` path in multiply–adds, checked
        *before* integrating: :func:`expm_work` estimates the matrix–vector
        products expm_multiply will take (its own cost model, growing like
        ``‖M − μI‖₁ · t[-1]``) times ``nnz(M) + n + 1000``; above the budget an
        :class:`~designer.InvalidInputError` says so.  None (default): no
        bound.  The closed forms (modal, star, cycle) cost O(T n²) at most and
        are not bounded by it; the ODE has ``ode_max_evaluations``.

    Returns
    -------
    Trajectory
        The samples, the method that ran, the final distance to the target
        set, the predicted limit and the problem's metrics.

    Raises
    ------
    InvalidInputError
        ``x0`` of the wrong length or non-finite; ``t`` not 1-D, not finite,
        not strictly increasing, starting before 0 or with more than
        ``max_samples`` samples; a rigid formation started with its two
        leaders at the same point (``x₀(0) = x₁(0)``, the paper's excluded
        case); a ``method`` that does not apply to the design; an
        ``"expm_multiply"`` run estimated above ``max_work``; a trajectory
        that overflows double precision (a design that does not converge,
        simulated long enough for ``e^{Re λ t}`` to pass 1.8e308 — the error
        gives the time of the overflow; shorten ``t``).
    IllConditionedError
        ``method="modal"`` with a singular or very ill-conditioned ``V``.
    SolverError
        ``solve_ivp`` did not reach the final time.

    Notes
    -----
    Cost for ``T`` samples: modal O(n³) for one LU of ``V`` plus O(T n²) for the
    samples (O(T d²) more per Jordan block of size ``d``); star O(T n); cycle
    O(T n log n); expm_multiply O(T · nnz · s) with ``s`` the number of
    Taylor terms for ``‖M‖ Δt``; the ODE depends on the stiffness of the
    leaders' distance loop (rate ``≈ 4 d² |f₁ − f₀|²``).  The returned states
    take ``16 T n`` bytes.

    Examples
    --------
    >>> import numpy as np
    >>> from designer import assign, simulate
    >>> f = np.array([1, 1j, -1, -1j])
    >>> V = np.column_stack([f, [1, 1, 0, 0], [0, 1, 1, 0], [0, 0, 1, 0]])
    >>> design = assign(np.zeros((4, 4)), np.eye(4), [0, -1, -2, -3], V)
    >>> traj = simulate(design, [1, 2, 3, 4j], np.linspace(0, 20, 201))
    >>> traj.method, traj.converged()
    ('modal', True)
    """
    plan = _plan(design)
    n = plan.n
    x = as_vector("x0", x0)
    if x.size != n:
        raise InvalidInputError(
            f"x0 must have one entry per agent ({n}), got {x.size}.", expected=n, got=int(x.size)
        )
    x0_ = x.astype(np.complex128)
    times = _check_times(t, max_samples)
    if max_work is not None:
        try:
            max_work_ = float(max_work)
        except (TypeError, ValueError) as err:
            raise InvalidInputError(
                f"max_work must be a positive number or None, got {max_work!r}."
            ) from err
        if isinstance(max_work, bool) or not (max_work_ > 0):
            raise InvalidInputError(
                f"max_work must be a positive number or None, got {max_work!r}."
            )
        max_work = max_work_
    notes: list[str] = []
    chosen, root, cycle_scale, condition = _choose(plan, method, notes)

    modal_z0: np.ndarray | None = None
    info: dict[str, Any] = {}
    if chosen == "ode":
        i0, i1 = _leaders(plan)
        if abs(x0_[i1] - x0_[i0]) <= 1e-12 * max(1.0, float(np.abs(x0_).max())):
            raise InvalidInputError(
                f"the rigid formation needs its leaders apart at time 0, but x0[{i0}] = "
                f"x0[{i1}] = {x0_[i0]:.6g} (the paper's excluded case x₁(0) = x₂(0): the "
                "leaders would never separate); move one of them.",
                leaders=[i0, i1],
            )
        if not (np.isfinite(rtol) and 0 < rtol < 1):
            raise InvalidInputError(f"rtol must be a number in (0, 1), got {rtol!r}.")
        assert plan.formation is not None
        # the final formation's size sets the scale the leaders' distance is resolved on
        scale = max(1.0, float(plan.extras.get("size", 1.0)) * float(np.abs(plan.formation).max()))
        atol_ = 1e-12 * scale if atol is None else float(atol)
        if not (np.isfinite(atol_) and atol_ > 0):
            raise InvalidInputError(f"atol must be a positive number, got {atol!r}.")
        if ode_method not in _ODE_METHODS:
            raise InvalidInputError(
                f"ode_method must be one of {', '.join(_ODE_METHODS)}, got {ode_method!r}."
            )
        as_count("ode_max_evaluations", ode_max_evaluations)
        states, info = _ode_states(
            plan, x0_, times, float(rtol), atol_, ode_method, int(ode_max_evaluations)
        )
    elif chosen == "star":
        assert root is not None
        with np.errstate(over="ignore", invalid="ignore"):  # an unstable star: refused below
            states = _star_states(plan.closed_loop, root, x0_, times)
        _refuse_overflow(plan, states, times, x0_)
        info = {"root": root}
    elif chosen == "cycle":
        assert cycle_scale is not None and plan.formation is not None
        states = _cycle_states(cycle_scale, plan.formation, x0_, times)
        info = {"cycle_scale": cycle_scale}
        if not np.all(np.isfinite(states)):
            # no fallback to expm_multiply: its cost grows with ‖M‖ t, and this M has
            # entries s·fᵢ/fᵢ₊₁ as far apart as the entries of f
            raise InvalidInputError(
                "the cycle solution in y = x / f overflows double precision: the entries of "
                "f span too many orders of magnitude for x / f (or x(0) is huge next to the "
                "smallest |fᵢ|); rescale the states or use a formation whose entries are "
                "closer in magnitude.",
                method=method,
            )
    elif chosen == "modal":
        assert plan.eigenvectors is not None and plan.eigenvalues is not None
        assert plan.block_sizes is not None
        (lu_piv, condition) = plan.factor()
        with np.errstate(over="ignore", invalid="ignore"):  # an unstable mode: refused below
            states, modal_z0 = _modal_states(
                plan.scaled_eigenvectors(), plan.eigenvalues, plan.block_sizes, lu_piv, x0_, times
            )
        _refuse_overflow(plan, states, times, x0_)
        if condition > MODAL_MAX_CONDITION:
            notes.append(
                f"cond(V) ≈ {condition:.3g}: the modal solution may be off by about "
                f"{condition * np.finfo(float).eps:.1e} (relative)"
            )
    else:
        _check_work(plan, times, max_work)
        with np.errstate(over="ignore", invalid="ignore"):
            states = _expm_states(plan.closed_loop, x0_, times)
        _refuse_overflow(plan, states, times, x0_)

    xT = states[-1]
    T = float(times[-1])
    modal_limit: tuple[np.ndarray, np.ndarray] | None = None
    marginal = np.zeros(0, dtype=np.int64)
    if plan.eigenvectors is not None and plan.eigenvalues is not None:
        assert plan.block_sizes is not None
        marginal = _marginal_columns(plan.eigenvalues, plan.block_sizes, plan.tolerance)
        if modal_z0 is None and plan.problem in (None, "circular"):
            try:
                lu_piv, condition = plan.factor()
            except IllConditionedError:
                notes.append("V is too ill-conditioned to predict the limit from its modes")
            else:
                modal_z0 = sla.lu_solve(lu_piv, x0_, check_finite=False)
        if modal_z0 is not None:
            modal_limit = (_marginal_limit(plan, modal_z0, T, marginal), modal_z0)

    formation = plan.formation
    if plan.problem == "scalable":
        target = "span{f}"
        distance, limit, metrics = _scalable_metrics(plan, xT, x0_, notes)
    elif plan.problem == "rigid":
        target = "{c·1 + d f e^{jθ}}"
        distance, limit, metrics = _rigid_metrics(plan, xT, x0_, notes)
    elif plan.problem == "circular":
        target = "span{1, f} (c·1 + c' f e^{jbT})"
        distance, limit, metrics = _circular_metrics(plan, times, states, x0_, modal_limit, notes)
    else:
        target = "span of the modes with Re λ = 0"
        distance, limit, metrics = _assignment_metrics(plan, xT, x0_, modal_limit, marginal)
        formation = _assignment_formation(plan, marginal)
        if marginal.size == 1 and modal_z0 is not None and plan.eigenvectors is not None:
            # one marginal mode v: x(t) → c v with c its modal coordinate (= wᵀ x(0)); the
            # coordinate of the scaled column v·d is c/d (d a power of two)
            k = int(marginal[0])
            assert plan.column_scale is not None
            d_k = float(plan.column_scale[k])
            c_fit = _coefficient(plan.eigenvectors[:, k], xT)
            c_pred = _timespower_of_two_scale(complex(modal_z0[k]), d_k)
            _coefficient_metrics(metrics, c_fit, c_pred, notes)
    metrics.update(info)
    metrics["final_time"] = T
    limit_distance = None
    if limit is not None:
        with np.errstate(over="ignore", invalid="ignore"):
            gap = xT - limit
        limit_distance = (
            _relative(safe_norm(gap), _scale(xT, x0_)) if np.all(np.isfinite(gap)) else None
        )
    return Trajectory(
        times=times,
        states=states,
        method=chosen,
        problem=plan.problem,
        target=target,
        target_distance=float(distance),
        limit=limit,
        limit_distance=limit_distance,
        initial_state=x0_,
        formation=formation,
        metrics=metrics,
        condition=condition,
        notes=tuple(notes),
    )
