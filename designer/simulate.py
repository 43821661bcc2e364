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
  :func:`designer.two_leaders.rigid_vector_field`, complex state packed in
  real, with the stated ``rtol`` and ``atol``.

Every :class:`Trajectory` reports its distance to the design's target set
at the final time and the limit predicted from ``x(0)`` (Proposition 1:
``c = wᵀ x(0)`` with ``w`` the left eigenvector of 0).  The solutions are in
:mod:`designer.trajectory_solutions`, the target sets and metrics in
:mod:`designer.trajectory_metrics`; which closed-form paths exist is a column of
the topology registry (:mod:`designer.closed_forms`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla

from ._checks import as_count, as_positive, as_vector
from ._compat import historical
from ._linalg import (
    safe_norm,
)
from .closed_forms import CLOSED_FORMS
from .errors import IllConditionedError, InvalidInputError
from .simulation_plan import _Plan, _plan
from .trajectory_metrics import (
    _assignment_formation,
    _assignment_metrics,
    _circular_metrics,
    _coefficient,
    _coefficient_metrics,
    _marginal_columns,
    _marginal_limit,
    _relative,
    _rigid_metrics,
    _scalable_metrics,
    _scale,
    _timespower_of_two_scale,
)
from .trajectory_solutions import (
    _ODE_METHODS,
    _check_work,
    _cycle_parameters,
    _cycle_states,
    _expm_states,
    _leaders,
    _modal_states,
    _ode_states,
    _refuse_overflow,
    _star_root,
    _star_states,
)

__all__ = [
    "Trajectory",
    "simulate",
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
# input checks


#: sample times of a final time given without ``samples`` (the wire's default)
DEFAULT_SAMPLES = 201


def _time_grid(t_final: Any, samples: int | None) -> Any:
    """``linspace(0, t_final, samples)`` for a final time; a time grid as it is."""
    if np.ndim(t_final) != 0:
        if samples is not None:
            raise InvalidInputError(
                "samples= goes with a final time; t_final is a time grid here (its own "
                "samples): give t_final as a number, or drop samples."
            )
        return t_final
    end = as_positive("t_final", t_final)
    assert end is not None
    count = as_count("samples", DEFAULT_SAMPLES if samples is None else samples, minimum=2)
    return np.linspace(0.0, end, count)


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


@historical("design, x0, t", design="design", x0="x0", t_final="t")
def simulate(
    design: Any,
    x0: Any,
    t_final: Any,
    *,
    samples: int | None = None,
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
    t_final : float or (T,) array_like
        The final time ``> 0``: the samples are ``linspace(0, t_final,
        samples)``, as on the wire and in the client.  Or the sample times
        themselves, strictly increasing with ``t[0] ≥ 0`` (any grid; the
        historical ``simulate(design, x0, t)``, also ``t=``, is this form).
    samples : int, optional
        With a final time: the number of sample times, end points included
        (default 201).  Not accepted with a time grid.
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
    >>> traj = simulate(design, [1, 2, 3, 4j], 20.0, samples=201)
    >>> traj.method, traj.converged(), len(traj.times), float(traj.times[-1])
    ('modal', True, 201, 20.0)
    """
    plan = _plan(design)
    n = plan.n
    x = as_vector("x0", x0)
    if x.size != n:
        raise InvalidInputError(
            f"x0 must have one entry per agent ({n}), got {x.size}.", expected=n, got=int(x.size)
        )
    x0_ = x.astype(np.complex128)
    times = _check_times(_time_grid(t_final, samples), max_samples)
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
