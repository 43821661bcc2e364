"""Convex models for topology design: cvxpy with the Clarabel solver (SPEC §5, §6).

Three problems the paper leaves open or solves only heuristically:

- :func:`choose_eigenvalues` — with the eigenvectors ``V`` fixed, pick the
  eigenvalues so that requested edges are absent (Theorem 2: ``M[i, j] = c_ij · λ``
  is linear in ``λ``), the formation eigenvalue is 0 and the others have
  ``Re λ ≤ −margin``.  An LP/SOCP (SPEC §6).
- :func:`convex_repair` — the smallest change of a gain that removes
  forbidden edges with ``M f = 0`` exact and a stability certificate with decay
  rate ``α``: Gershgorin discs in the nominal eigen-coordinates (SOCP) or the
  Lyapunov LMI with ``P`` from the nominal design (SDP) (SPEC §5).
- :func:`design_topology` — a formation gain whose graph uses only allowed
  edges: a spanning tree of the allowed graph in closed form (SPEC §4), then
  improved inside the allowed set with the certificate models (SPEC §6).

Every model is solved by cvxpy with ``solver=cp.CLARABEL`` named explicitly
(no silent fallback).  A solution is used only when the status is in
``cp.settings.SOLUTION_PRESENT``; inaccurate ones (and time-limited ones, which
cvxpy reports as ``user_limit``) are re-checked exactly on the returned numbers.
The returned gain is never the solver's rounded vector: for eigenvalue choice
it is recomputed by :func:`designer.assign` from the chosen eigenvalues, and
for repairs and designs the formation condition ``M̂ f = 0`` is built into the
coordinates (one eliminated entry per row), so it holds to rounding whatever
the solver returns, and entries outside the allowed pattern are exact zeros.
Convergence is then verified by an eigen-solve of the deflated closed loop,
independent of the solver (:func:`designer.repair.problem1_verification`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import cvxpy as cp
import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from ._checks import as_matrix, as_positive, as_tolerance, as_vector
from ._convex import (
    GainPattern,
    Infeasible,
    as_agents,
    as_pairs,
    check_time_limit,
    coordinate_map,
    deletion_filter,
    inaccurate,
    real_rows,
    solve,
)
from ._linalg import factor_eigenvectors, input_qr, power_of_two_scale, safe_norm
from .assign import Assignment, assign
from .design import FormationDesign, RepairResult, SolverStats, Verification
from .errors import IllConditionedError, InfeasibleDesignError, InvalidInputError, SolverError
from .graph import DEFAULT_TOL, Graph, edge_coefficients, graph_of, zero_threshold
from .repair import problem1_verification, rounding_bound

__all__ = [
    "EigenvalueChoice",
    "choose_eigenvalues",
    "convex_repair",
    "design_topology",
    "OBJECTIVES",
    "CERTIFICATES",
]

#: objectives of :func:`choose_eigenvalues`
OBJECTIVES = ("margin", "gain", "sparsity")
#: stability certificates of :func:`convex_repair` and :func:`design_topology`
CERTIFICATES = ("gershgorin", "lyapunov")

#: constraints are tightened by this relative amount so that the returned
#: numbers meet the requested margin / decay rate despite the solver's tolerance
_BACKOFF = 1e-7
#: feasibility tests allowed to name the conflicting constraints
_FILTER_BUDGET = 60


# =============================================================================
# shared helpers
# =============================================================================


#: the shared parsers (optimize's own accepted only Python int/float, not np.float32)
_positive = as_positive
_tolerance = as_tolerance


def _choice(name: str, value: Any, options: Sequence[str]) -> str:
    if value not in options:
        raise InvalidInputError(
            f"unknown {name} {value!r}; use one of {', '.join(repr(o) for o in options)}.",
            **{name: str(value)},
        )
    return str(value)


def _dense(x: Any) -> np.ndarray:
    return np.asarray(x.toarray() if sp.issparse(x) else x)


def _input_inverse(B: np.ndarray) -> tuple[Any, Any]:
    """``(solve, miss)``: ``B⁺ X`` and the part of ``X`` outside ``Im B`` (one QR)."""
    n, m = B.shape
    if m == n and not np.any(B - np.diag(np.diag(B))):
        b = np.diag(B)
        if np.any(b == 0):
            raise InvalidInputError(
                "B is diagonal with zero entries: those agents have no input. "
                "Give every agent a nonzero input gain.",
                agents=np.flatnonzero(b == 0).tolist(),
            )

        def solve_diag(X: np.ndarray) -> np.ndarray:
            with np.errstate(over="ignore", invalid="ignore"):
                return _representable(X / (b[:, None] if X.ndim == 2 else b))

        def miss_diag(X: np.ndarray) -> np.ndarray:
            return np.zeros_like(X)

        return solve_diag, miss_diag
    qr = input_qr(B)  # the same rank test as designer.assign's
    if qr is None:
        raise InvalidInputError(
            "B has dependent columns (Ker B ≠ 0); remove redundant inputs so that B has "
            "full column rank."
        )
    Q, R, inv_perm = qr

    def solve_qr(X: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore", invalid="ignore"):
            W = np.asarray(sla.solve_triangular(R, Q.conj().T @ X))
            return _representable(W[inv_perm])

    def miss_qr(X: np.ndarray) -> np.ndarray:
        return np.asarray(X - Q @ (Q.conj().T @ X))

    return solve_qr, miss_qr


def _representable(X: np.ndarray) -> np.ndarray:
    """``X`` if every entry is finite; otherwise a clear error (a gain beyond double precision)."""
    if not np.all(np.isfinite(X)):
        raise InvalidInputError(
            "the gains this model needs exceed double precision (an input gain bᵢ tiny next to "
            "the formation's or A's entries): rescale the agents' inputs or the state units.",
        )
    return X


#: the largest entry the convex models accept in A, B and the gains: their data enter
#: quadratic forms (‖F‖², Gram matrices) that must not overflow, and the solver's
#: tolerances are relative to the data's scale
MODEL_DATA_LIMIT = 1e100


def _moderate(what: str, X: np.ndarray) -> None:
    """Refuse convex-model data whose entries exceed :data:`MODEL_DATA_LIMIT`."""
    peak = float(np.max(np.abs(X))) if X.size else 0.0
    if not peak <= MODEL_DATA_LIMIT:
        raise InvalidInputError(
            f"{what} has entries up to {peak:.3g}, beyond the {MODEL_DATA_LIMIT:g} the convex "
            "models accept (their quadratic forms would overflow): rescale the state or time "
            "units, or use the exact designs (formation, repair method='pseudoinverse').",
            limit=MODEL_DATA_LIMIT,
        )


def _unreached(n: int, mask: np.ndarray) -> list[int]:
    """Nodes that the best root cannot reach in the graph ``mask[target, source]`` (empty: fine)."""
    off = mask.copy()
    np.fill_diagonal(off, False)
    targets, sources = np.nonzero(off)
    adjacency = sp.csr_array(
        (np.ones(sources.size, dtype=np.int8), (sources, targets)), shape=(n, n)
    )
    ncomp, labels = connected_components(adjacency, directed=True, connection="strong")
    crossing = labels[sources] != labels[targets]
    has_in = np.zeros(ncomp, dtype=bool)
    has_in[labels[targets[crossing]]] = True
    best: np.ndarray | None = None
    for comp in np.flatnonzero(~has_in):
        start = int(np.flatnonzero(labels == comp)[0])
        reach = breadth_first_order(adjacency, start, directed=True, return_predecessors=False)
        if best is None or reach.size > best.size:
            best = reach
    assert best is not None
    missing = np.setdiff1d(np.arange(n), best)
    return [int(i) for i in missing]


def _disconnection_error(
    what: str, n: int, mask: np.ndarray, removed: Sequence[tuple[int, int]]
) -> InfeasibleDesignError | None:
    """An error naming the unreachable nodes (and the removed edges into them), or None."""
    missing = _unreached(n, mask)
    if not missing:
        return None
    into = [list(e) for e in removed if e[1] in set(missing)]
    return InfeasibleDesignError(
        f"{what} leaves node(s) {missing[:20]} unreachable from every root: no directed "
        "spanning tree exists, so 0 cannot be a simple eigenvalue (Problem 1 is infeasible). "
        "Allow at least one edge into those nodes from the rest of the graph.",
        status="infeasible",
        nodes=missing,
        zero_edges=into,
    )


def _formation(formation: Any, n: int) -> np.ndarray:
    if formation is None:
        raise InvalidInputError(
            "the formation vector f is needed (the eigenvector of the eigenvalue 0); pass "
            "formation=f."
        )
    f = as_vector("formation", formation, length=n).astype(np.complex128)
    if not np.any(f):
        raise InvalidInputError("the formation vector is zero; give a nonzero configuration f.")
    return f


def _is_real(*arrays: np.ndarray) -> bool:
    return not any(np.iscomplexobj(a) and np.any(np.asarray(a).imag) for a in arrays)


# =============================================================================
# 1. choosing eigenvalues (SPEC §6)
# =============================================================================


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
        Problem 1 checked by a deflated eigen-solve of the returned closed
        loop; ``residual`` is the assignment residual ``‖M V − V Λ‖``-relative.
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


def _conjugate_partners(V: np.ndarray) -> np.ndarray | None:
    """``partner[k]``: ``k`` (real column) or ``l`` with ``v_l = conj(v_k)``; None if impossible."""
    n = V.shape[1]
    norms = np.linalg.norm(V, axis=0)
    scale = 1e-10 * np.maximum(norms, 1e-300)
    partner = np.full(n, -1, dtype=np.int64)
    real_col = np.linalg.norm(V.imag, axis=0) <= scale
    partner[real_col] = np.flatnonzero(real_col)
    for k in np.flatnonzero(~real_col):
        if partner[k] >= 0:
            continue
        dist = np.linalg.norm(V - np.conj(V[:, [k]]), axis=0)
        dist[partner >= 0] = np.inf
        dist[k] = np.inf
        candidate = int(np.argmin(dist))
        if not dist[candidate] <= scale[k]:
            return None
        partner[k], partner[candidate] = candidate, k
    return partner


@dataclass
class _EigenSetup:
    """Everything about the eigenvalue model that does not depend on the requested zeros."""

    n: int
    V: np.ndarray
    f_index: int
    L: np.ndarray  # λ = L z + l0, z real
    l0: np.ndarray
    fixed_columns: dict[int, complex]  # user-fixed (after conjugate completion)
    coef: np.ndarray  # c_ij rows of every requested zero (E × n)
    zeros: tuple[tuple[int, int], ...]
    real_gain: bool
    partner: np.ndarray | None  # conjugate partner of each column (real gains only)
    gram: np.ndarray  # ‖F‖² = λᴴ gram λ − 2 Re(hᴴ λ) + a0_norm2
    h: np.ndarray
    a0_norm2: float
    Bv: np.ndarray  # B⁺ V
    a0: np.ndarray  # B⁺ A
    W: np.ndarray  # V⁻¹


def _affine(setup: _EigenSetup, zero_idx: Sequence[int], fixed: Mapping[int, complex]) -> Any:
    """``λ = Lc y + lc`` on the requested zeros ``zero_idx`` with ``fixed`` columns, or None.

    None when the zeros and the fixed values are inconsistent (no λ at all).
    The zeros are *eliminated* (null space of the real constraint matrix), so
    every λ of the family satisfies them to rounding.
    """
    L = setup.L.copy()
    l0 = setup.l0.copy()
    for k, value in fixed.items():
        cols = np.flatnonzero(L[k] != 0)
        L[:, cols] = 0.0
        l0[k] = value
        if setup.partner is not None and setup.partner[k] != k:
            l0[setup.partner[k]] = np.conj(value)
    keep = np.flatnonzero(np.any(L != 0, axis=0))
    L = L[:, keep]
    C = setup.coef[list(zero_idx)]
    if C.shape[0] == 0:
        return L, l0
    CL = C @ L
    R = np.concatenate([CL.real, CL.imag])
    rhs = -np.concatenate([(C @ l0).real, (C @ l0).imag])
    if L.shape[1] == 0:
        ok = np.linalg.norm(rhs) <= 1e-10 * max(1.0, float(np.abs(l0).max()))
        return (L, l0) if ok else None
    U, s, Vt = np.linalg.svd(R, full_matrices=R.shape[0] < R.shape[1])
    thr = 1e-10 * max(1.0, float(s[0]) if s.size else 0.0)
    r = int(np.count_nonzero(s > thr))
    coeffs = U[:, :r].T @ rhs
    z0 = Vt[:r].T @ (coeffs / s[:r])
    if np.linalg.norm(R @ z0 - rhs) > 1e-9 * max(1.0, float(np.linalg.norm(rhs))):
        return None
    N = Vt[r:].T
    return L @ N, L @ z0 + l0


def _gain_quadratic(setup: _EigenSetup, Lc: np.ndarray, lc: np.ndarray) -> tuple[Any, Any, float]:
    """``‖F(y)‖_F² = ‖R y + d‖² + c`` with ``λ = Lc y + lc``: returns ``(R, d, c)``."""
    G = setup.gram
    H = (Lc.conj().T @ G @ Lc).real
    H = 0.5 * (H + H.T)
    g = (Lc.conj().T @ (G @ lc - setup.h)).real
    c = float((lc.conj() @ G @ lc).real - 2.0 * (setup.h.conj() @ lc).real + setup.a0_norm2)
    w, U = np.linalg.eigh(H)
    keep = w > 1e-12 * max(1.0, float(w.max()) if w.size else 0.0)
    sq = np.sqrt(w[keep])
    R = (U[:, keep] * sq).T
    d = (U[:, keep].T @ g) / sq
    return R, d, max(c - float(d @ d), 0.0)


def _entry_map(setup: _EigenSetup, Lc: np.ndarray, lc: np.ndarray) -> tuple[Any, Any]:
    """Every gain entry ``F[i, j](y) = K y + k`` (complex), for the entrywise bound."""
    coeffs = np.einsum("ik,kj->ijk", setup.Bv, setup.W).reshape(-1, setup.n)
    return coeffs @ Lc, coeffs @ lc - setup.a0.reshape(-1)


def _setup_eigen(
    A: np.ndarray,
    B: np.ndarray,
    V: np.ndarray,
    zeros: tuple[tuple[int, int], ...],
    f_index: int,
    real_gain: Any,
    fixed: Any,
    tol: float,
) -> _EigenSetup:
    n = V.shape[0]
    solve_b, miss_b = _input_inverse(B)
    (lu, piv), _ = factor_eigenvectors(V)
    W = sla.lu_solve((lu, piv), np.eye(n, dtype=np.complex128))

    real_data = _is_real(A, B)
    partner = _conjugate_partners(V) if real_data else None
    if real_gain is None:
        real_gain = partner is not None
    elif real_gain and partner is None:
        raise InvalidInputError(
            "real_gain=True needs real A, B and self-conjugate eigenvectors (every column real "
            "or with its conjugate among the columns); pass real_gain=False for a complex gain."
        )
    real_gain = bool(real_gain)

    # fixed eigenvalues: the formation's 0, the user's, and those forced by Im B (m < n)
    fixed_values: dict[int, complex] = {}
    if fixed is not None:
        if not isinstance(fixed, Mapping):
            raise InvalidInputError(
                "fixed must be a mapping {column index: eigenvalue}, e.g. {1: -2.0}."
            )
        for key, value in fixed.items():
            if isinstance(key, bool) or not isinstance(key, int | np.integer) or not 0 <= key < n:
                raise InvalidInputError(
                    f"fixed has key {key!r}: keys are eigenvector column indices 0..{n - 1}.",
                    columns=[repr(key)],
                )
            val = complex(value)
            if not np.isfinite(val):
                raise InvalidInputError(f"fixed eigenvalue {key} is not finite: {value!r}.")
            fixed_values[int(key)] = val
    if f_index in fixed_values and fixed_values[f_index] != 0:
        raise InvalidInputError(
            f"column {f_index} is the formation's: its eigenvalue is 0 and cannot be fixed to "
            f"{fixed_values[f_index]}.",
            columns=[f_index],
        )
    if real_gain:
        assert partner is not None
        for k, val in list(fixed_values.items()):
            p = int(partner[k])
            if p == k and val.imag != 0:
                raise InvalidInputError(
                    f"fixed eigenvalue {k} = {val} is complex but column {k} is real; a real gain "
                    "needs a real eigenvalue there (or pass real_gain=False).",
                    columns=[k],
                )
            if p != k and p in fixed_values and fixed_values[p] != np.conj(val):
                raise InvalidInputError(
                    f"fixed eigenvalues {k} and {p} belong to conjugate columns and must be "
                    "conjugate for a real gain (or pass real_gain=False).",
                    columns=[k, p],
                )

    forced: dict[int, complex] = {f_index: 0.0}
    if B.shape[1] < n:
        # column k is achievable iff (I − Π)(λ v_k − A v_k) = 0: affine in λ (Moore's Lemma 1)
        pv = miss_b(V)
        qv = miss_b(A @ V)
        bad: list[int] = []
        for k in range(n):
            scale = max(float(np.linalg.norm(V[:, k])) * (1.0 + float(np.abs(A).max())), 1e-300)
            pn = float(np.linalg.norm(pv[:, k]))
            if pn <= tol * scale:
                if np.linalg.norm(qv[:, k]) > tol * scale:
                    bad.append(k)
                continue
            lam_k = complex(pv[:, k].conj() @ qv[:, k]) / pn**2
            if np.linalg.norm(lam_k * pv[:, k] - qv[:, k]) > tol * scale * (1 + abs(lam_k)):
                bad.append(k)
            elif k == f_index and abs(lam_k) > tol * (1 + float(np.abs(A).max())):
                bad.append(k)
            elif k != f_index:
                forced[k] = lam_k
        if bad:
            from .errors import NotAchievableError

            raise NotAchievableError(
                f"eigenvector column(s) {bad[:10]} are not achievable with any eigenvalue for "
                "this B (v ∉ Im N₁(λ) for every λ, Moore's Lemma 1); choose eigenvectors in "
                "designer.achievable_basis.",
                columns=bad,
                residuals=[float(np.linalg.norm(qv[:, k])) for k in bad],
            )
        for k in forced:
            if k in fixed_values and abs(fixed_values[k] - forced[k]) > 1e-9 * (1 + abs(forced[k])):
                raise InvalidInputError(
                    f"column {k} is only achievable with eigenvalue {forced[k]:.6g} for this B, "
                    f"but fixed asks for {fixed_values[k]}.",
                    columns=[k],
                )

    # parametrise λ = L z + l0 with z real
    L_cols: list[np.ndarray] = []
    l0 = np.zeros(n, dtype=np.complex128)
    done = np.zeros(n, dtype=bool)
    for k, val in forced.items():
        l0[k] = val
        done[k] = True
    for k in range(n):
        if done[k]:
            continue
        if real_gain:
            assert partner is not None
            p = int(partner[k])
            if p == k:
                col = np.zeros(n, dtype=np.complex128)
                col[k] = 1.0
                L_cols.append(col)
            else:
                re = np.zeros(n, dtype=np.complex128)
                im = np.zeros(n, dtype=np.complex128)
                re[k] = re[p] = 1.0
                im[k], im[p] = 1j, -1j
                L_cols += [re, im]
                done[p] = True
        else:
            re = np.zeros(n, dtype=np.complex128)
            im = np.zeros(n, dtype=np.complex128)
            re[k], im[k] = 1.0, 1j
            L_cols += [re, im]
        done[k] = True
    L = np.column_stack(L_cols) if L_cols else np.zeros((n, 0), dtype=np.complex128)

    coef = edge_coefficients(V, zeros) if zeros else np.zeros((0, n), dtype=np.complex128)

    # ‖F‖² with F = B⁺(V Λ V⁻¹ − A): Gram of the columns vec(b_k w_kᵀ)
    Bv = solve_b(V)
    a0 = solve_b(A.astype(np.complex128))
    for what, X in (("B⁺ V", Bv), ("B⁺ A", a0), ("V⁻¹", W)):
        _moderate(what, X)
    gram = (Bv.conj().T @ Bv) * (W.conj() @ W.T)
    h = np.einsum("ik,ij,kj->k", Bv.conj(), a0, W.conj())
    return _EigenSetup(
        n=n,
        V=V,
        f_index=f_index,
        L=L,
        l0=l0,
        fixed_columns=fixed_values,
        coef=coef,
        zeros=zeros,
        real_gain=real_gain,
        partner=partner if real_gain else None,
        gram=gram,
        h=h,
        a0_norm2=float(np.linalg.norm(a0) ** 2),
        Bv=Bv,
        a0=a0,
        W=W,
    )


def choose_eigenvalues(
    a_or_A: Any,
    b_or_B: Any,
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
    """Choose eigenvalues for fixed eigenvectors so that requested edges are absent (SPEC §6).

    With ``V`` fixed and invertible, ``M = V Λ V⁻¹`` is diagonalizable for
    every ``λ`` and each entry ``M[i, j] = c_ij · λ`` is linear in the
    eigenvalues (Theorem 2).  A requested zero is the linear equality
    ``c_ij · λ = 0``; the formation eigenvalue is 0; the others satisfy
    ``Re λ_k ≤ −margin``; the gain ``F = B⁺ (V Λ V⁻¹ − A)`` is affine in
    ``λ``.  Distinct eigenvalues are not required.

    Parameters
    ----------
    a_or_A, b_or_B : array_like or Agents
        1-D ``a``, ``b`` (diagonal agents ``ẋᵢ = aᵢxᵢ + bᵢuᵢ``) or matrices
        ``A`` (n×n), ``B`` (n×m); or an :class:`~designer.design.Agents` and None.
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
        Relative zero tolerance (SPEC §1).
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
    One LU of ``V`` and the Theorem 2 coefficients, O(n³ + |Z| n); the
    requested zeros are eliminated through an SVD of their real constraint
    matrix (O(|Z| n²)), so the zeros hold to rounding for any solver output;
    the Frobenius gain is one cone of size ``≈ n`` built from an ``n × n`` Gram
    matrix.  ``"sparsity"`` and ``gain_norm="max"`` need dense ``n² × n``
    maps: small and medium ``n``.  The final gain is :func:`designer.assign`'s
    on the chosen eigenvalues.

    Examples
    --------
    The paper's Example 2 eigenvectors: forbidding edge 3 → 1 (paper's entry
    (2, 4)) forces ``λ₁ = λ₄`` (SPEC §6).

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
    agents = as_agents(a_or_A, b_or_B)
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
    result = assign(A, B, lam, V, tol=tol)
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
    verification, _, _ = problem1_verification(
        M,
        f,
        is_real=result.is_real,
        tol=tol,
        notes=(f"eigenvalues chosen by {objective}",),
        rounding=rounding_bound(agents, A, B, np.asarray(result.gain), M),
    )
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
        method="eigensolve",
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


# =============================================================================
# 2. certified convex repair (SPEC §5)
# =============================================================================


@dataclass
class _Certificate:
    """Coordinates of a certificate: ``G(M) = left M right`` (k×k) and how to judge it."""

    kind: str
    left: np.ndarray
    right: np.ndarray
    data: dict[str, Any]


def _gershgorin_coordinates(V: np.ndarray, f: np.ndarray) -> _Certificate:
    """Eigen-coordinates with ``f`` first: ``G' = (V⁻¹ M V)[1:, 1:]`` (SPEC §5, SOCP)."""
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
    """``T = [f, Q]``, ``G = Qᴴ M Q``; ``P`` from ``(G₀+sI)ᴴ P + P (G₀+sI) = −I`` (SPEC §5)."""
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


def convex_repair(
    a_or_A: Any,
    b_or_B: Any,
    gain: Any,
    formation: Any,
    forbidden: Any,
    *,
    certificate: str = "gershgorin",
    alpha: float = 0.5,
    allow_new_edges: bool = False,
    eigenvalues: Any = None,
    eigenvectors: Any = None,
    discs: str = "rows",
    max_recentre: int = 3,
    tol: float = DEFAULT_TOL,
    time_limit: float = 30.0,
) -> RepairResult:
    """Certified repair: the smallest gain change that removes forbidden edges (SPEC §5).

    Minimise ``‖F̂ − F‖_F`` over the free entries of ``F̂`` (the original
    pattern and the diagonal, minus the forbidden entries; every off-diagonal
    entry with ``allow_new_edges``) subject to ``M̂ f = 0`` (exact: eliminated)
    and a certificate that ``M̂ = A + B F̂`` has, besides the formation's simple
    0, only eigenvalues with ``Re λ ≤ −alpha``:

    - ``"gershgorin"`` (SOCP, fast): with the nominal eigenvectors ``V``
      (first column ``f``), ``G' = (V⁻¹ M̂ V)[1:, 1:]`` satisfies
      ``Re G'_kk + Σ_{l≠k} |G'_kl| ≤ −alpha`` (row discs; ``discs="columns"``
      uses column sums, an equally valid certificate).
    - ``"lyapunov"`` (SDP, tighter, small n): with ``T = [f, Q]``,
      ``G = Qᴴ M̂ Q`` and ``P`` from the nominal design
      (``(G₀ + αI)ᴴ P + P (G₀ + αI) = −I``), ``Gᴴ P + P G ⪯ −2 alpha P``.
      When infeasible, ``P`` is re-centred on a penalised relaxation and the
      model re-solved, at most ``max_recentre`` times.

    Parameters
    ----------
    a_or_A, b_or_B : array_like, or an Agents and None
        The agents (1-D ``a``, ``b`` or matrices ``A``, ``B``).
    gain : (m, n) array_like
        The nominal gain ``F``.
    formation : (n,) array_like
        ``f``.
    forbidden : iterable of (source, target)
        ``F̂[target, source]`` becomes an exact zero.
    certificate : {"gershgorin", "lyapunov"}
    alpha : float
        Certified decay rate (> 0).
    allow_new_edges : bool
        Let the repair use entries the nominal gain did not have.
    eigenvalues, eigenvectors : optional
        The nominal eigenstructure (Gershgorin coordinates); default the
        eigenvectors of the nominal closed loop (``numpy.linalg.eig``).  The
        disc radii depend on the scaling of the columns, so pass the
        eigenvectors the gain was designed with when you have them.
    discs : {"rows", "columns"}
    max_recentre : int
    tol : float
    time_limit : float
        Seconds, passed to Clarabel for each solve.

    Returns
    -------
    RepairResult
        ``method="convex"``; the repaired gain (real when the data are real)
        with forbidden and off-pattern entries exact zeros; ``certificate``
        holds ``kind``, ``alpha``, ``certified_rate`` (recomputed exactly on
        the returned numbers), ``holds`` and either ``P``, ``basis`` (Lyapunov)
        or ``coordinates``, ``centers``, ``radii`` (Gershgorin);
        ``verification`` is an independent eigen-solve.

    Raises
    ------
    InvalidInputError
        Shapes, a forbidden self-loop, unknown certificate, ``alpha ≤ 0``.
    InfeasibleDesignError
        No certified repair (``status``; ``zero_edges``: a small set of
        forbidden edges that conflict, by deletion filtering; ``nodes`` when
        the forbidden edges disconnect nodes).
    IllConditionedError
        Gershgorin coordinates from ill-conditioned eigenvectors.
    SolverError
        Clarabel failed or an inaccurate answer failed the exact re-check.

    Notes
    -----
    Only the free entries are unknowns; the certificate map is built as one
    outer product per unknown, O(n² p) for ``p`` unknowns.  Gershgorin has
    ``(n−1)(n−2)`` small cones; the Lyapunov LMI is ``(n−1)×(n−1)`` when
    everything is real, ``2(n−1)`` otherwise — Clarabel needs seconds beyond
    n ≈ 40.  The re-centred Lyapunov model is rebuilt rather than
    parameterised: with ``P`` (or its map) as a cvxpy Parameter the DPP
    compile of this dense map took 16× longer than a fresh build (measured,
    n = 40), and re-centring happens at most ``max_recentre`` times.

    Examples
    --------
    >>> import numpy as np
    >>> from designer import assign, convex_repair
    >>> V = np.array([[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1],
    ...               [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]], float)
    >>> nominal = assign(np.zeros((5, 5)), np.eye(5), [0, -1, -2, -3, -4], V)
    >>> fixed = convex_repair(np.zeros(5), np.ones(5), nominal.gain, np.ones(5), [(3, 1)],
    ...                       certificate="lyapunov")
    >>> round(fixed.change, 2), float(fixed.gain[1, 3]), fixed.verification.converges
    (1.68, 0.0, True)
    """
    tol = _tolerance(tol)
    time_limit = check_time_limit(time_limit)
    certificate = _choice("certificate", certificate, CERTIFICATES)
    discs = _choice("discs", discs, ("rows", "columns"))
    alpha_ = _positive("alpha", alpha)
    assert alpha_ is not None
    if isinstance(max_recentre, bool) or not isinstance(max_recentre, int) or max_recentre < 0:
        raise InvalidInputError(
            f"max_recentre must be a non-negative integer, got {max_recentre!r}."
        )
    agents = as_agents(a_or_A, b_or_B)
    A, B = (np.asarray(x) for x in agents.dense())
    n, m = B.shape
    F = as_matrix("gain", _dense(gain), rows=m, cols=n)
    for what, X in (("A", A), ("B", B), ("the gain", F)):
        _moderate(what, X)
    f = _formation(formation, n)
    pairs = as_pairs("forbidden", forbidden, n)
    out_of_rows = [p for p in pairs if p[1] >= m]
    if out_of_rows:
        raise InvalidInputError(
            f"forbidden edge(s) {out_of_rows[:10]} have a target beyond the {m} gain rows.",
            edges=[list(p) for p in out_of_rows],
        )
    real_model = _is_real(A, B, F, f)
    if real_model:
        A, B, F, f_model = A.real, B.real, F.real, f.real.astype(np.complex128)
    else:
        f_model = f
    solve_b, miss_b = _input_inverse(B)
    with np.errstate(over="ignore"):
        Af = _representable(A @ f_model)
    if safe_norm(miss_b(Af)) > 1e-9 * max(1.0, safe_norm(Af)):
        raise InfeasibleDesignError(
            "A f is not in Im B: no gain gives M f = 0 for this formation with these inputs.",
            status="infeasible",
        )
    rhs = -solve_b(Af)
    M = A + B @ F

    nominal_free = np.abs(F) > zero_threshold(F, tol)
    base_free = np.ones((m, n), dtype=bool) if allow_new_edges else nominal_free.copy()
    base_free[np.arange(min(m, n)), np.arange(min(m, n))] = True

    def free_mask(removed: Sequence[tuple[int, int]]) -> np.ndarray:
        mask = base_free.copy()
        for s, t in removed:
            mask[t, s] = False
        return mask

    def closed_loop_mask(mask: np.ndarray) -> np.ndarray:
        return (np.abs(A) > 0) | ((np.abs(B) > 0).astype(np.int64) @ mask.astype(np.int64) > 0)

    free = free_mask(pairs)
    problem_error = _disconnection_error("forbidding these edges", n, closed_loop_mask(free), pairs)
    if problem_error is not None:
        raise problem_error

    # certificate coordinates from the nominal design
    if certificate == "gershgorin":
        if eigenvectors is None:
            if eigenvalues is not None:
                raise InvalidInputError("eigenvalues were given without eigenvectors: pass both.")
            _, V = np.linalg.eig(M)
        else:
            V = as_matrix("eigenvectors", eigenvectors, rows=n, cols=n)
        cert = _gershgorin_coordinates(V.astype(np.complex128), f_model)
    else:
        cert = _lyapunov_coordinates(M.astype(np.complex128), f_model, alpha_)

    def build(removed: Sequence[tuple[int, int]]) -> GainPattern:
        return GainPattern.build(free_mask(removed), f_model, rhs, complex_model=not real_model)

    try:
        pattern = build(pairs)
        x, cert, stats, solves, recentred = _solve_certified(
            pattern, cert, A, B, F, f_model, alpha_, discs, time_limit, max_recentre,
            reference=F,
        )  # fmt: skip
    except Infeasible as err:
        raise _repair_conflict(
            pairs, build, cert, A, B, F, f_model, alpha_, discs, time_limit, max_recentre,
            err.stats.status, certificate,
        ) from None  # fmt: skip

    F_hat = pattern.gain(x)
    for s_, t_ in pairs:
        F_hat[t_, s_] = 0.0
    M_hat = A + B @ F_hat
    rate, parts = _certificate_rate(cert, M_hat, discs)
    cert_dict = _certificate_dict(cert, alpha_, rate, parts, discs, recentred)
    notes = [f"convex repair ({certificate}, alpha = {alpha_:g}) of {len(pairs)} edge(s)"]
    notes += cert.data.get("notes", [])
    if not cert_dict["holds"]:
        notes.append(
            f"certificate proves rate {rate:.6g}, below alpha = {alpha_:g} (solver tolerance)"
        )
    verification, lam, vecs = problem1_verification(
        M_hat,
        f_model,
        is_real=real_model,
        tol=tol,
        notes=tuple(notes),
        rounding=rounding_bound(agents, A, B, F_hat, M_hat),
    )
    _accept_or_raise(stats, solves, verification, rate, alpha_, "convex repair")
    if inaccurate(stats):
        verification = replace(
            verification,
            notes=verification.notes
            + (
                f"Clarabel stopped with status {stats.status!r}: certified, "
                "maybe not the smallest change",
            ),
        )
    original = F.copy()
    return RepairResult(
        method="convex",
        gain=F_hat,
        original_gain=original,
        closed_loop=M_hat,
        eigenvalues=lam,
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        change=float(np.linalg.norm(F_hat - F)),
        forbidden=pairs,
        certificate=cert_dict,
        solver=stats,
        eigenvectors=vecs,
    )


def _certificate_dict(
    cert: _Certificate,
    alpha: float,
    rate: float,
    parts: dict[str, Any],
    discs: str,
    recentred: int,
) -> dict[str, Any]:
    out: dict[str, Any] = {
        "kind": cert.kind,
        "alpha": alpha,
        "certified_rate": rate,
        "holds": bool(rate >= alpha * (1 - 1e-6)),
    }
    if cert.kind == "gershgorin":
        out.update(
            coordinates=cert.data["coordinates"],
            centers=parts["centers"],
            radii=parts["radii"],
            discs=discs,
        )
    else:
        out.update(P=cert.data["P"], basis=cert.data["basis"], recentred=recentred)
    return out


def _accept_or_raise(
    stats: SolverStats,
    solves: Sequence[SolverStats],
    verification: Verification,
    rate: float,
    alpha: float,
    what: str,
) -> None:
    """The honest gate: a certified answer must pass the independent checks on its numbers.

    Problem 1 by the eigen-solve, and the certificate recomputed exactly must
    prove the requested rate (to a relative 1e-6).  An inaccurate or
    time-limited status is accepted only through this gate.
    """
    if verification.converges and rate >= alpha * (1 - 1e-6):
        return
    reason = "; ".join(verification.notes[-2:]) or "Problem 1 does not hold"
    raise SolverError(
        f"the {what} returned by Clarabel (status {stats.status!r}) fails the exact re-check "
        f"on the returned numbers (certified rate {rate:.3g} for alpha = {alpha:g}; {reason}). "
        "Try a smaller alpha, the other certificate or a longer time_limit.",
        status=stats.status,
        statuses=[s.status for s in solves],
    )


def _repair_conflict(
    pairs: tuple[tuple[int, int], ...],
    build: Any,
    cert: _Certificate,
    A: np.ndarray,
    B: np.ndarray,
    F: np.ndarray,
    f: np.ndarray,
    alpha: float,
    discs: str,
    time_limit: float,
    max_recentre: int,
    status: str,
    certificate: str,
) -> InfeasibleDesignError:
    """Name a small set of forbidden edges that make the certified repair infeasible."""

    unknown = False

    def feasible(subset: list[tuple[int, int]]) -> bool:
        nonlocal unknown
        try:
            pattern = build(subset)
            _solve_certified(
                pattern, cert, A, B, F, f, alpha, discs, time_limit, max_recentre,
                reference=F, objective="feasibility",
            )  # fmt: skip
        except (Infeasible, InfeasibleDesignError):
            return False
        except SolverError:
            # undecided: keep the constraint (the reported set stays infeasible)
            unknown = True
            return True
        return True

    # the nominal pattern alone is always feasible (a scaled nominal design certifies any
    # rate), so the filter starts from the full infeasible set
    found, minimal = deletion_filter(list(pairs), feasible, budget=_FILTER_BUDGET // 2)
    minimal = minimal and not unknown
    advice = (
        "try certificate='lyapunov' (less conservative), a smaller alpha or allow_new_edges=True"
        if certificate == "gershgorin"
        else "try a smaller alpha or allow_new_edges=True"
    )
    if found:
        message = (
            f"no {certificate}-certified repair with decay rate {alpha:g} removes the forbidden "
            f"edge(s) {found[:10]}"
            + ("" if minimal else " (this set may not be minimal)")
            + f"; {advice}."
        )
    else:
        # every subset failed: the pattern itself cannot be certified in these coordinates
        # (a converging nominal design diagonal in them would be feasible after scaling)
        message = (
            f"no {certificate}-certified gain with decay rate {alpha:g} exists on this pattern "
            "even without the forbidden edges: the certificate's coordinates admit no gain with "
            "this pattern (do the eigenvectors belong to this gain, and does it converge?); "
            f"{advice}."
        )
    return InfeasibleDesignError(
        message, status=status, zero_edges=[list(p) for p in found], minimal=bool(minimal)
    )


# =============================================================================
# 3. design from an allowed edge set (SPEC §6, the paper's open problem)
# =============================================================================


def _tree_eigenvectors(f: np.ndarray, parent: np.ndarray, root: int, lam: np.ndarray) -> np.ndarray:
    """Eigenvectors of the tree closed form (SPEC §4), in closed form.

    Column ``root`` is ``f``; column ``i`` (eigenvalue ``λ_i``) is supported on
    the subtree of ``i``: ``v[i] = 1`` and, parents first,
    ``v[c] = λ_c f_c v[p(c)] / (f_{p(c)} (λ_c − λ_i))`` — row ``c`` of
    ``(M − λ_i I) v = 0``.  Needs ``λ_c ≠ λ_i`` for every descendant ``c``.
    """
    n = f.size
    order = breadth_first_order(
        sp.csr_array(
            (np.ones(n - 1), (parent[parent >= 0], np.flatnonzero(parent >= 0))), shape=(n, n)
        ),
        root,
        directed=True,
        return_predecessors=False,
    )
    V = np.zeros((n, n), dtype=np.complex128)
    V[:, root] = f
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(n)
    for i in order[1:]:
        V[i, i] = 1.0
        for c in order[position[i] + 1 :]:
            p = parent[c]
            if V[p, i] != 0:
                V[c, i] = lam[c] * f[c] * V[p, i] / (f[p] * (lam[c] - lam[i]))
    return V


def design_topology(
    a_or_A: Any,
    b_or_B: Any,
    f: Any,
    *,
    allowed_edges: Any = None,
    forbidden_edges: Any = None,
    alpha: float = 0.5,
    objective: str = "gain",
    certificate: str = "gershgorin",
    max_gain: float | None = None,
    root: int | None = None,
    rounds: int = 1,
    tol: float = DEFAULT_TOL,
    time_limit: float = 30.0,
) -> FormationDesign:
    """A formation gain whose graph uses only allowed edges (SPEC §6; the paper's open problem).

    1. A breadth-first spanning tree of the allowed graph from a root that
       reaches every node (:func:`designer.topologies.spanning_tree`); none
       means no design exists.
    2. The tree closed form (SPEC §4) with eigenvalue ``−alpha (1 + depth)`` at
       each node: distinct along every root path, so the start is
       diagonalizable, its eigenvectors are known in closed form, and it
       certifiably decays at twice the rate ``alpha``.
    3. The certified model of :func:`convex_repair` over every allowed entry
       (and the diagonal), with the start's coordinates: ``objective="gain"``
       minimises ``‖F‖_F`` at decay rate ``alpha``; ``objective="margin"``
       maximises the certified rate subject to ``‖F‖_F ≤ max_gain`` (default:
       the start's gain).  ``rounds > 1`` re-centres the certificate on the
       previous answer (its eigenvectors, or its Lyapunov ``P``) and re-solves,
       keeping the best.

    Parameters
    ----------
    a_or_A, b_or_B : array_like, or an Agents and None
        The agents; ``B`` square and invertible (every agent has its own input).
    f : (n,) array_like
        The formation.
    allowed_edges : iterable of (source, target), optional
        Edges the design may use (default: every pair).
    forbidden_edges : iterable of (source, target), optional
        Removed from the allowed set.
    alpha : float
        Decay rate to certify (``"gain"``), or the floor of the start's rate.
    objective : {"gain", "margin"}
    certificate : {"gershgorin", "lyapunov"}
    max_gain : float, optional
        ``"margin"`` only: bound on ``‖F‖_F``.
    root : int, optional
        Preferred root of the spanning tree.
    rounds : int
        Certificate re-centring rounds (1: none).
    tol, time_limit : float

    Returns
    -------
    FormationDesign
        ``topology="designed"``, ``structure={"kind": "dense"}``, the
        eigenvalues and eigenvectors from an eigen-solve of the returned closed
        loop; ``extras`` holds ``solver`` (the final :class:`SolverStats`),
        ``solves``, ``certificate`` (as in :func:`convex_repair`, recomputed on
        the returned numbers), ``start`` (the spanning tree: ``parent``,
        ``root``, ``eigenvalues``, ``gain_norm``), ``gain_norm`` and
        ``objective``.  When the optimised gain fails the exact checks (never
        expected), the certified tree start is returned with a note.

    Raises
    ------
    InfeasibleDesignError
        The allowed graph has no spanning tree: ``details["nodes"]`` names the
        nodes the best root cannot reach.
    InvalidInputError
        Shapes, unknown objective / certificate, ``B`` not square invertible,
        ``f`` zero on a node the tree needs as a parent.

    Notes
    -----
    The tree is O(n + |E|); the model has one unknown per allowed entry and is
    built as in :func:`convex_repair` (O(n² p)).  Gershgorin scales to
    n ≈ 100 with sparse allowed sets (the tree's eigenvectors are supported on
    subtrees, so the certificate map stays sparse); the Lyapunov LMI to n ≈ 40
    (real ``f``).  Re-centring rounds rebuild the model (see
    :func:`convex_repair`).  The allowed edges constrain the gain's pattern —
    what the agents exchange; with a coupled ``A`` the closed loop also shows
    the physical coupling (SPEC §1).

    Examples
    --------
    >>> import numpy as np
    >>> from designer import design_topology
    >>> ring = [(i, (i + 1) % 6) for i in range(6)] + [((i + 1) % 6, i) for i in range(6)]
    >>> d = design_topology(np.zeros(6), np.ones(6), np.ones(6), allowed_edges=ring)
    >>> set(d.graph.edges) <= set(ring), d.verification.converges
    (True, True)
    """
    from .topologies import gain_from_closed_loop, spanning_tree, tree

    tol = _tolerance(tol)
    time_limit = check_time_limit(time_limit)
    objective = _choice("objective", objective, ("gain", "margin"))
    certificate = _choice("certificate", certificate, CERTIFICATES)
    alpha_ = _positive("alpha", alpha)
    assert alpha_ is not None
    bound = _positive("max_gain", max_gain, allow_none=True)
    if isinstance(rounds, bool) or not isinstance(rounds, int) or rounds < 1:
        raise InvalidInputError(f"rounds must be a positive integer, got {rounds!r}.")
    agents = as_agents(a_or_A, b_or_B)
    A, B = (np.asarray(x) for x in agents.dense())
    n, m = B.shape
    if m != n:
        raise InvalidInputError(
            f"design_topology needs every agent to have its own input (B square, n×n), got B "
            f"of shape {B.shape}."
        )
    formation = _formation(f, n)
    if allowed_edges is None:
        ii, jj = np.nonzero(~np.eye(n, dtype=bool))
        allowed = tuple(zip(jj.tolist(), ii.tolist(), strict=True))
    else:
        allowed = as_pairs("allowed_edges", allowed_edges, n)
    removed = set(as_pairs("forbidden_edges", forbidden_edges, n))
    edges = [e for e in allowed if e not in removed]

    parent, tree_root = spanning_tree(n, edges, root=root)
    depth = np.zeros(n, dtype=np.int64)
    order = breadth_first_order(
        sp.csr_array(
            (np.ones(n - 1), (parent[parent >= 0], np.flatnonzero(parent >= 0))), shape=(n, n)
        ),
        tree_root,
        directed=True,
        return_predecessors=False,
    )
    for i in order[1:]:
        depth[i] = depth[parent[i]] + 1
    lam0 = (-alpha_ * (1.0 + depth)).astype(np.complex128)
    lam0[tree_root] = 0.0
    start = tree(formation, parent, lam0, root=tree_root)
    M0: np.ndarray = _dense(start.closed_loop).astype(np.complex128)
    F0 = _dense(gain_from_closed_loop(agents, start.closed_loop))
    for what, X in (("A", A), ("B", B), ("the spanning-tree start's gain", F0)):
        _moderate(what, X)

    real_model = _is_real(A, B, formation)
    # only f's direction matters (M f = 0): the model uses f scaled exactly by a power of two
    f_model = formation / power_of_two_scale(formation)
    f_model = f_model.real.astype(np.complex128) if real_model else f_model
    f_check = formation.real.astype(np.complex128) if real_model else formation
    if real_model:
        A, B, M0, F0 = A.real, B.real, M0.real, F0.real
    solve_b, _ = _input_inverse(B)
    with np.errstate(over="ignore"):
        rhs = -solve_b(_representable(A @ f_model))
    free = np.eye(n, dtype=bool)
    for s_, t_ in edges:
        free[t_, s_] = True
    free |= np.abs(F0) > 0
    pattern = GainPattern.build(free, f_model, rhs, complex_model=not real_model)
    if certificate == "gershgorin":
        V0 = _tree_eigenvectors(f_model, parent, tree_root, lam0)
        cert = _gershgorin_coordinates(V0, f_model)
    else:
        cert = _lyapunov_coordinates(M0.astype(np.complex128), f_model, alpha_)
    F0_norm = float(np.linalg.norm(F0))
    budget = bound if bound is not None else F0_norm
    start_info = {
        "parent": parent,
        "root": int(tree_root),
        "eigenvalues": lam0,
        "gain_norm": F0_norm,
    }

    solves: list[SolverStats] = []
    best: tuple[float, np.ndarray, _Certificate, SolverStats] | None = None
    for round_ in range(rounds):
        try:
            x, cert_used, stats, round_solves, _ = _solve_certified(
                pattern, cert, A, B, F0, f_model, alpha_, "rows", time_limit, 0,
                reference=None, objective="change" if objective == "gain" else "margin",
                max_gain=budget,
            )  # fmt: skip
        except Infeasible as err:
            solves.append(err.stats)
            break
        solves += round_solves
        F_x = pattern.gain(x)
        score = (
            float(np.linalg.norm(F_x))
            if objective == "gain"
            else -_certificate_rate(cert_used, A + B @ F_x, "rows")[0]
        )
        if best is None or score < best[0]:
            best = (score, x, cert_used, stats)
        if round_ + 1 < rounds:
            M_x = A + B @ F_x
            try:
                if certificate == "gershgorin":
                    _, Vx = np.linalg.eig(M_x)
                    cert = _gershgorin_coordinates(Vx, f_model)
                else:
                    Q = cert_used.data["basis"]
                    cert = _lyapunov_from(Q, Q.conj().T @ M_x @ Q, alpha_)
            except (IllConditionedError, InvalidInputError):
                break

    notes: list[str] = [
        f"designed on {len(edges)} allowed edge(s) from a spanning tree rooted at {tree_root} "
        f"({certificate}, objective {objective})"
    ]

    def verified(F_: np.ndarray) -> tuple[np.ndarray, Any]:
        """``A + B F`` of a gain that may be returned, and Problem 1 checked on it (with
        its rounding): never on a closed form the gain was designed from."""
        M_ = A + B @ F_
        return M_, problem1_verification(
            M_,
            f_check,
            is_real=real_model,
            tol=tol,
            notes=tuple(notes),
            rounding=rounding_bound(agents, A, B, F_, M_),
        )

    chosen: tuple[np.ndarray, np.ndarray, dict[str, Any], SolverStats | None, Any] | None = None
    if best is not None:
        _, x, cert_used, stats = best
        F_hat = pattern.gain(x)
        F_hat = pattern.gain(x, drop=1e-9 * max(1.0, float(np.abs(F_hat).max())))
        M_hat, checked = verified(F_hat)
        rate, parts = _certificate_rate(cert_used, M_hat, "rows")
        rate_ok = objective == "margin" or rate >= alpha_ * (1 - 1e-6)
        if checked[0].converges and rate > 0 and rate_ok:
            cert_dict = _certificate_dict(cert_used, alpha_, rate, parts, "rows", 0)
            chosen = (F_hat, M_hat, cert_dict, stats, checked)
        else:
            notes.append(
                f"the optimised gain failed the exact check (certified rate {rate:.3g}, "
                f"converges {checked[0].converges}); returning the spanning-tree start"
            )
    else:
        notes.append("the certified model was infeasible; returning the spanning-tree start")
    if chosen is None:
        # A + B F₀ of the returned gain, not the tree's closed form M₀: a drift |aᵢ| ≫ |λ|
        # cannot be cancelled in floating point
        M_start, checked = verified(F0)
        rate, parts = _certificate_rate(cert, M_start, "rows")
        cert_dict = _certificate_dict(cert, alpha_, rate, parts, "rows", 0)
        chosen = (F0, M_start, cert_dict, solves[-1] if solves else None, checked)
    F_hat, M_hat, cert_dict, stats_final, (verification, lam, vecs) = chosen
    return FormationDesign(
        problem="scalable",
        topology="designed",
        agents=agents,
        formation=formation,
        gain=F_hat,
        closed_loop=M_hat,
        eigenvalues=lam,
        eigenvectors=vecs,
        block_sizes=(1,) * n,
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        structure={"kind": "dense"},
        extras={
            "solver": stats_final,
            "solves": tuple(solves),
            "certificate": cert_dict,
            "start": start_info,
            "objective": objective,
            "gain_norm": float(np.linalg.norm(F_hat)),
            "allowed_edges": len(edges),
        },
    )
