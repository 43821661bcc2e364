"""Choosing eigenvalues by convex optimisation: :func:`choose_eigenvalues` (docs/theory.md §6).

With ``V`` fixed, ``M[i, j] = c_ij · λ`` (Theorem 2) is linear in ``λ``; requested zeros are
linear equalities, ``Re λ ≤ −margin`` linear inequalities: an LP/SOCP solved by Clarabel.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np

from .._checks import as_matrix
from .._compat import historical
from .._convex import (
    Infeasible,
    as_agents,
    as_pairs,
    check_time_limit,
    deletion_filter,
    inaccurate,
    solve,
)
from ..assign import Assignment, assign
from ..design import SolverStats, Verification
from ..errors import InfeasibleDesignError, InvalidInputError, SolverError
from ..graph import DEFAULT_TOL, Graph, zero_threshold
from ..verification import (
    DENSE_CHECK_AGENTS,
    assigned_problem1_verification,
    problem1_verification,
    rounding_bound,
)
from ._common import (
    _BACKOFF,
    _FILTER_BUDGET,
    OBJECTIVES,
    _choice,
    _moderate,
    _positive,
    _tolerance,
)
from .eigen_setup import _affine, _entry_map, _gain_quadratic, _real_if_real, _setup_eigen
from .sparsity import (
    _polish_sparsity,
    _sparsity_problem,
    _sparsity_rounds,
)


@dataclass(frozen=True, eq=False)
class EigenvalueChoice:
    """The result of :func:`choose_eigenvalues`.

    Attributes
    ----------
    eigenvalues : ndarray, shape (n,)
        The chosen eigenvalues, one per column of ``eigenvectors`` (the
        formation column's is exactly 0; conjugate columns have exactly
        conjugate values when the gain is real).
    eigenvectors : ndarray, shape (n, n)
        ``V`` as given.
    gain : ndarray, shape (m, n)
        Recomputed by :func:`designer.assign` from the eigenvalues (not the
        solver's numbers); real when ``verification.is_real``.
    closed_loop : ndarray, shape (n, n)
    graph : Graph
        The closed loop's graph; every requested zero is below the tolerance.
    verification : Verification
        Problem 1 checked on the returned closed loop: by a deflated
        eigen-solve up to :data:`designer.verification.DENSE_CHECK_AGENTS` agents
        (``method="eigensolve"``), above by the Bauer–Fike bound on the
        residual of ``M = V Λ V⁻¹`` with the inverse's accuracy measured
        (``method="residual"``, :func:`designer.verification.assigned_problem1_verification`);
        ``residual`` is the assignment residual ``‖M V − V Λ‖``-relative.
    solver : SolverStats
        Of the final solve (``status="not_needed"`` when the constraints fix
        every eigenvalue).
    objective : {"margin", "gain", "sparsity"}
    objective_value : float
        Recomputed on the returned numbers: the margin, ``‖F‖`` (in
        ``gain_norm``), or the number of edges.
    zero_edges : tuple of (source, target)
        The requested zeros.
    formation_index : int
    assignment : Assignment
        The :func:`designer.assign` result the gain comes from.
    solves : tuple of SolverStats
        Every solve (sparsity rounds and polish included), in order.
    """

    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    gain: np.ndarray
    closed_loop: np.ndarray
    graph: Graph
    verification: Verification
    solver: SolverStats
    objective: str
    objective_value: float
    zero_edges: tuple[tuple[int, int], ...]
    formation_index: int
    assignment: Assignment
    solves: tuple[SolverStats, ...] = ()


@historical("a_or_A, b_or_B, eigenvectors", agents="a_or_A, b_or_B", eigenvectors="eigenvectors")
def choose_eigenvalues(
    agents: Any,
    eigenvectors: Any,
    *,
    zero_edges: Any = (),
    objective: str = "margin",
    margin: float | None = None,
    max_gain: float | None = None,
    gain_norm: str = "fro",
    real_gain: bool | None = None,
    formation_index: int = 0,
    fixed: Mapping[int, complex] | None = None,
    separation: float | None = None,
    rounds: int = 3,
    tol: float = DEFAULT_TOL,
    time_limit: float = 30.0,
) -> EigenvalueChoice:
    """Choose eigenvalues for fixed eigenvectors so that requested edges are absent (theory §6).

    With ``V`` fixed and invertible, ``M = V Λ V⁻¹`` is diagonalizable for
    every ``λ`` and each entry ``M[i, j] = c_ij · λ`` is linear in the
    eigenvalues (Theorem 2).  A requested zero is the linear equality
    ``c_ij · λ = 0``; the formation eigenvalue is 0; the others satisfy
    ``Re λ_k ≤ −margin``; the gain ``F = B⁺ (V Λ V⁻¹ − A)`` is affine in
    ``λ``.  Distinct eigenvalues are not required.

    Parameters
    ----------
    agents : Agents, (a, b) or (A, B)
        1-D ``a``, ``b`` (diagonal agents ``ẋᵢ = aᵢxᵢ + bᵢuᵢ``) or matrices
        ``A`` (n×n), ``B`` (n×m): a pair, a mapping or an :class:`Agents`
        (:func:`designer.as_agents`).  The historical form
        ``choose_eigenvalues(a, b, V, …)`` is still accepted.
    eigenvectors : (n, n) array_like
        ``V``; column ``formation_index`` is the formation ``f``.
    zero_edges : iterable of (source, target)
        Edges that must be absent: ``M[target, source] = 0``.
    objective : {"margin", "gain", "sparsity"}
        ``"margin"``: maximise the convergence rate ``min −Re λ_k`` subject
        to ``‖F‖ ≤ max_gain`` (required).  ``"gain"``: the smallest ``‖F‖``
        with ``Re λ_k ≤ −margin``.  ``"sparsity"``: fewest edges — reweighted
        ℓ1 on the off-diagonal entries of ``M`` for ``rounds`` rounds, then the
        entries that came out at rounding level are imposed as exact zeros and
        the model is re-solved (kept only when feasible).
    margin : float, optional
        Required rate (default 1.0 for ``"gain"`` and ``"sparsity"``; a lower
        bound for ``"margin"`` when given).
    max_gain : float, optional
        Bound on ``‖F‖`` (see ``gain_norm``); required for ``"margin"``.
    gain_norm : {"fro", "max"}
        Frobenius norm (one second-order cone, fast) or the largest entry
        modulus (one cone per entry, ``m n`` of them).
    real_gain : bool, optional
        Default: real whenever ``A``, ``B`` are real and ``V`` is
        self-conjugate; then real columns get real eigenvalues and conjugate
        columns conjugate ones.
    formation_index : int
        Which column of ``V`` is ``f`` (its eigenvalue is exactly 0).
    fixed : mapping {column: eigenvalue}, optional
        Eigenvalues to keep as given.
    separation : float, optional
        Forces distinct eigenvalues in the column order:
        ``Re λ_k − Re λ_l ≥ separation`` for consecutive non-formation columns
        ``k < l`` (conjugate partners excepted).
    rounds : int
        Reweighting rounds for ``"sparsity"``.
    tol : float
        Relative zero tolerance (docs/theory.md §1).
    time_limit : float
        Seconds, passed to Clarabel for each solve.

    Returns
    -------
    EigenvalueChoice

    Raises
    ------
    InvalidInputError
        Shapes, unknown objective, ``"margin"`` without ``max_gain``, bad ``fixed``.
    IllConditionedError
        ``V`` singular or ``cond(V) > 1e12``.
    NotAchievableError
        With ``m < n``, a column achievable for no eigenvalue.
    InfeasibleDesignError
        No eigenvalues meet the requirements.  ``details`` has the solver
        ``status``, ``zero_edges`` (a small conflicting subset of the
        requested zeros, found by deletion filtering), ``eigenvalues`` (fixed
        columns in the conflict) and ``minimal``.
    SolverError
        Clarabel failed, or an inaccurate answer failed the exact re-check.

    Notes
    -----
    One LU of ``V`` (sparse for a sparse ``V``) and the Theorem 2 coefficients,
    O(n³ + |Z| n); the requested zeros are eliminated exactly (null space of
    their real constraint matrix, block by block over the connected components
    of the constraint–eigenvalue incidence: :mod:`designer.optimize.elimination`,
    the same family as one dense SVD), so the zeros hold to rounding for any
    solver output;
    the Frobenius gain is one cone of size ``≈ n`` built from an ``n × n`` Gram
    matrix.  ``"sparsity"`` and ``gain_norm="max"`` need dense ``n² × n``
    maps: small and medium ``n``.  The final gain is :func:`designer.assign`'s
    on the chosen eigenvalues.

    Examples
    --------
    The paper's Example 2 eigenvectors: forbidding edge 3 → 1 (paper's entry
    (2, 4)) forces ``λ₁ = λ₄`` (docs/theory.md §6).

    >>> import numpy as np
    >>> from designer import choose_eigenvalues
    >>> V = np.array([[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1],
    ...               [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]], float)
    >>> out = choose_eigenvalues(np.zeros(5), np.ones(5), V, zero_edges=[(3, 1)],
    ...                          objective="gain", margin=1.0)
    >>> np.round(out.eigenvalues.real, 4).tolist()
    [0.0, -1.0, -1.0, -1.0, -1.0]
    >>> out.graph.has_edge(3, 1)
    False
    """
    tol = _tolerance(tol)
    time_limit = check_time_limit(time_limit)
    objective = _choice("objective", objective, OBJECTIVES)
    gain_norm = _choice("gain_norm", gain_norm, ("fro", "max"))
    agents = as_agents(agents)
    A, B = (np.asarray(x) for x in agents.dense())
    for what, X in (("A", A), ("B", B)):
        _moderate(what, X)
    n = A.shape[0]
    V = as_matrix("eigenvectors", eigenvectors).astype(np.complex128)
    if V.shape != (n, n):
        raise InvalidInputError(
            f"eigenvectors must be n×n with n = {n} (one column per agent), got shape {V.shape}."
        )
    if isinstance(formation_index, bool) or not isinstance(formation_index, int | np.integer):
        raise InvalidInputError(f"formation_index must be an integer, got {formation_index!r}.")
    if not 0 <= formation_index < n:
        raise InvalidInputError(f"formation_index must lie in 0..{n - 1}, got {formation_index}.")
    f_index = int(formation_index)
    zeros = as_pairs("zero_edges", zero_edges, n)
    margin_req = _positive("margin", margin, allow_none=True)
    if objective in ("gain", "sparsity") and margin_req is None:
        margin_req = 1.0
    bound = _positive("max_gain", max_gain, allow_none=True)
    if objective == "margin" and bound is None:
        raise InvalidInputError(
            "objective='margin' maximises the convergence rate, which is unbounded without a "
            "bound on the gain: pass max_gain=…, or use objective='gain' with margin=…."
        )
    sep = _positive("separation", separation, allow_none=True)
    if isinstance(rounds, bool) or not isinstance(rounds, int) or rounds < 1:
        raise InvalidInputError(f"rounds must be a positive integer, got {rounds!r}.")

    setup = _setup_eigen(A, B, V, zeros, f_index, real_gain, fixed, tol)
    partner = setup.partner
    others = np.delete(np.arange(n), f_index)

    def constraints_for(
        Lc: np.ndarray, lc: np.ndarray, y: cp.Variable | None, rate: Any
    ) -> tuple[list[Any], bool]:
        """cvxpy constraints on ``y``; False when a constant one already fails."""
        cons: list[Any] = []
        a = Lc[others].real
        b = lc[others].real
        variable = np.any(np.abs(a) > 0, axis=1)
        # eigenvalues fixed by the constraints are held to the requested margin itself
        if margin_req is not None and np.any(b[~variable] > -margin_req * (1 - 1e-12)):
            return cons, False
        if y is not None and variable.any():
            cons.append(a[variable] @ y + b[variable] <= -rate)
        if sep is not None:
            order = [int(k) for k in others]
            pairs: list[tuple[int, int]] = []
            for k, l in zip(order[:-1], order[1:], strict=True):
                if partner is not None and int(partner[k]) == l:
                    continue
                pairs.append((k, l))
            if pairs:
                D = np.array([Lc[k].real - Lc[l].real for k, l in pairs])
                d = np.array([lc[k].real - lc[l].real for k, l in pairs])
                var_rows = np.any(np.abs(D) > 0, axis=1)
                if np.any(d[~var_rows] < sep * (1 + 1e-12)):
                    return cons, False
                if y is not None and var_rows.any():
                    cons.append(D[var_rows] @ y + d[var_rows] >= sep * (1 + _BACKOFF))
        if bound is not None and y is not None:
            cons.append(gain_expr(Lc, lc, y) <= bound)
        return cons, True

    def gain_expr(Lc: np.ndarray, lc: np.ndarray, y: cp.Variable) -> Any:
        if gain_norm == "fro":
            R, d, c = _gain_quadratic(setup, Lc, lc)
            return cp.norm(cp.hstack([R @ y + d, np.array([np.sqrt(c)])]), 2)
        K, k = _entry_map(setup, Lc, lc)
        complex_entries = bool(np.any(K.imag) or np.any(k.imag))
        if complex_entries:
            return cp.max(cp.norm(cp.vstack([K.real @ y + k.real, K.imag @ y + k.imag]), 2, axis=0))
        return cp.max(cp.abs(K.real @ y + k.real))

    def gain_value(Lc: np.ndarray, lc: np.ndarray, yv: np.ndarray) -> float:
        lam = Lc @ yv + lc
        F = setup.Bv @ (lam[:, None] * setup.W) - setup.a0
        return float(np.linalg.norm(F) if gain_norm == "fro" else np.abs(F).max())

    margin_model = None if margin_req is None else margin_req * (1 + _BACKOFF)

    def feasible(zero_subset: list[int], fixed_subset: list[int]) -> bool:
        fixed_sub = {k: setup.fixed_columns[k] for k in fixed_subset}
        aff = _affine(setup, zero_subset, fixed_sub)
        if aff is None:
            return False
        Lc, lc = aff
        q = Lc.shape[1]
        y = cp.Variable(q) if q else None
        if objective == "margin":
            rate: Any = cp.Variable() if margin_model is None else margin_model
        else:
            rate = margin_model
        cons, ok = constraints_for(Lc, lc, y, rate)
        if not ok:
            return False
        if y is None:
            return bound is None or gain_value(Lc, lc, np.zeros(0)) <= bound
        if isinstance(rate, cp.Variable):
            cons.append(rate >= 0)
        problem = cp.Problem(cp.Minimize(0), cons)
        try:
            solve(problem, time_limit=time_limit, context="eigenvalue feasibility")
        except Infeasible:
            return False
        return True

    def conflict(stats_status: str) -> InfeasibleDesignError:
        items: list[tuple[str, Any]] = [("zero", i) for i in range(len(zeros))]
        items += [("fixed", k) for k in sorted(setup.fixed_columns)]

        def test(subset: list[tuple[str, Any]]) -> bool:
            return feasible(
                [int(i) for kind, i in subset if kind == "zero"],
                [int(k) for kind, k in subset if kind == "fixed"],
            )

        if test([]):
            found, minimal = deletion_filter(items, test, budget=_FILTER_BUDGET)
        else:
            found, minimal = [], True
        bad_zeros = [list(zeros[int(i)]) for kind, i in found if kind == "zero"]
        bad_fixed = [int(k) for kind, k in found if kind == "fixed"]
        what = []
        if bad_zeros:
            what.append(f"requested zero(s) {[tuple(z) for z in bad_zeros[:10]]}")
        if bad_fixed:
            what.append(f"fixed eigenvalue(s) of column(s) {bad_fixed[:10]}")
        requirement = []
        if margin_req is not None:
            requirement.append(f"Re λ ≤ −{margin_req:g}")
        if bound is not None:
            requirement.append(f"‖F‖ ≤ {bound:g}")
        if sep is not None:
            requirement.append(f"separation {sep:g}")
        req = ", ".join(requirement) or "the formation's simple eigenvalue 0"
        if what:
            message = (
                f"no eigenvalues satisfy {' and '.join(what)} together with {req}"
                + ("" if minimal else " (this subset may not be minimal)")
                + ". Drop one of them, or relax the margin or the gain bound."
            )
        else:
            message = (
                f"no eigenvalues satisfy {req} even without the requested zeros; relax the "
                "margin, the gain bound or the separation."
            )
        return InfeasibleDesignError(
            message,
            status=stats_status,
            zero_edges=bad_zeros,
            eigenvalues=bad_fixed,
            minimal=bool(minimal),
        )

    all_zero = list(range(len(zeros)))
    aff = _affine(setup, all_zero, setup.fixed_columns)
    if aff is None:
        raise conflict("infeasible")
    Lc, lc = aff
    q = Lc.shape[1]
    solves: list[SolverStats] = []

    if q == 0:
        if not feasible(all_zero, list(setup.fixed_columns)):
            raise conflict("infeasible")
        y_value = np.zeros(0)
        solves.append(SolverStats("not_needed", 0.0, 0.0, 0, None))
    else:
        y = cp.Variable(q)
        if objective == "margin":
            t = cp.Variable()
            cons, ok = constraints_for(Lc, lc, y, t)
            if margin_model is not None:
                cons.append(t >= margin_model)
            else:
                cons.append(t >= 0)
            problem = cp.Problem(cp.Maximize(t), cons)
        else:
            cons, ok = constraints_for(Lc, lc, y, margin_model)
            if objective == "gain":
                problem = cp.Problem(cp.Minimize(gain_expr(Lc, lc, y)), cons)
            else:
                problem, weights, rows_lin, rows_const = _sparsity_problem(setup, Lc, lc, y, cons)
        if not ok:
            raise conflict("infeasible")
        try:
            stats = solve(problem, time_limit=time_limit, context="eigenvalue choice")
        except Infeasible as err:
            raise conflict(err.stats.status) from None
        solves.append(stats)
        y_value = np.asarray(y.value, dtype=np.float64)
        if objective == "sparsity":
            y_value = _sparsity_rounds(
                setup,
                problem,
                y,
                weights,
                rows_lin,
                rows_const,
                y_value,
                rounds,
                solves,
                time_limit,
                tol,
            )
            polished = _polish_sparsity(
                setup, Lc, lc, y_value, rows_lin, rows_const, constraints_for,
                margin_model, time_limit, tol,
            )  # fmt: skip
            if polished is not None:
                Lc, lc, y_value, polish_stats = polished
                solves.append(polish_stats)

    lam = Lc @ y_value + lc
    lam[f_index] = 0.0
    if setup.real_gain:
        assert partner is not None
        real_cols = partner == np.arange(n)
        lam[real_cols] = lam[real_cols].real
    result = assign(A, B, _real_if_real(lam), _real_if_real(V), tol=tol)
    M = result.closed_loop
    thr = zero_threshold(M, tol)
    violated = [z for z in zeros if abs(M[z[1], z[0]]) > thr]
    notes: list[str] = []
    last = solves[-1]
    if violated:
        raise SolverError(
            f"the chosen eigenvalues leave requested zero(s) {violated[:10]} above the tolerance "
            f"after exact recomputation (status {last.status!r}); V may be too ill-conditioned.",
            status=last.status,
            zero_edges=[list(z) for z in violated],
        )
    f = V[:, f_index]
    rounding = rounding_bound(agents, A, B, np.asarray(result.gain), M)
    chosen = (f"eigenvalues chosen by {objective}",)
    if n <= DENSE_CHECK_AGENTS:
        verification, _, _ = problem1_verification(
            M, f, is_real=result.is_real, tol=tol, notes=chosen, rounding=rounding
        )
    else:  # M = V Λ V⁻¹ by construction: Bauer–Fike on the residual, no dense eigen-solve
        verification = assigned_problem1_verification(
            M, V, setup.W, result.eigenvalues, f_index,
            is_real=result.is_real, tol=tol, notes=chosen, rounding=rounding,
        )  # fmt: skip
    if margin_req is not None and verification.margin < margin_req * (1 - 1e-6):
        notes.append(
            f"achieved margin {verification.margin:.6g} is below the requested {margin_req:g}"
        )
    if bound is not None:
        value = gain_value(Lc, lc, y_value)
        if value > bound * (1 + 1e-6):
            notes.append(f"‖F‖ = {value:.6g} exceeds max_gain = {bound:g}")
    if any(inaccurate(s) for s in solves) and (notes or not verification.converges):
        raise SolverError(
            f"Clarabel's answer was inaccurate (status {last.status!r}) and fails the exact "
            f"re-check: {'; '.join(notes) or 'Problem 1 does not hold'}. Increase time_limit "
            "or relax the requirements.",
            status=last.status,
        )
    statuses = sorted({s.status for s in solves if inaccurate(s)})
    if statuses:
        notes.append(
            f"Clarabel stopped with status {', '.join(statuses)}: the requirements hold on the "
            "returned numbers, the objective may not be optimal"
        )
    verification = Verification(
        converges=verification.converges,
        margin=verification.margin,
        residual=result.residual,
        formation_residual=verification.formation_residual,
        condition=result.condition,
        is_real=result.is_real,
        tolerance=tol,
        method=verification.method,
        left_eigenvector=verification.left_eigenvector,
        notes=verification.notes + tuple(notes),
    )
    if objective == "margin":
        objective_value = verification.margin
    elif objective == "gain":
        F = result.gain
        objective_value = float(np.linalg.norm(F) if gain_norm == "fro" else np.abs(F).max())
    else:
        objective_value = float(result.graph.edge_count)
    return EigenvalueChoice(
        eigenvalues=result.eigenvalues,
        eigenvectors=V,
        gain=result.gain,
        closed_loop=M,
        graph=result.graph,
        verification=verification,
        solver=last,
        objective=objective,
        objective_value=objective_value,
        zero_edges=zeros,
        formation_index=f_index,
        assignment=result,
        solves=tuple(solves),
    )
