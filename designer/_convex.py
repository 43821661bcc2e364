"""Private building blocks of the convex models in :mod:`designer.optimize` (docs/theory.md §5, §6).

- :func:`solve` runs cvxpy with Clarabel named explicitly, passes the time
  limit, and turns the status into :class:`SolverStats` or an error
  (cvxpy's ``SOLUTION_PRESENT`` / ``INF_OR_UNB`` sets, as in ``cvxpy/settings.py``).
- :class:`GainPattern` writes the free entries of a gain ``F̂`` (an allowed
  sparsity pattern) in real coordinates ``x`` with ``M̂ f = 0`` built in: in
  every row one "pivot" entry is eliminated, so the formation condition holds
  to rounding for *any* ``x`` the solver returns, never only to the solver's
  tolerance.
- :func:`coordinate_map` is the linear map ``x ↦ Lm (A + B F̂(x)) Rm`` into
  the certificate's coordinates (``V⁻¹ M V`` for Gershgorin, ``Lᴴ Qᴴ M Q L⁻ᴴ``
  for Lyapunov), built column by column as outer products so that only the
  free entries are columns.
- :func:`deletion_filter` finds a small infeasible subset of constraints.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import cvxpy as cp
import numpy as np
import scipy.sparse as sp

from .agents import as_agents
from .design import SolverStats
from .errors import InfeasibleDesignError, InvalidInputError, SolverError

__all__ = [
    "Infeasible",
    "solve",
    "as_agents",
    "as_pairs",
    "as_pair_array",
    "GainPattern",
    "coordinate_map",
    "real_rows",
    "deletion_filter",
    "inaccurate",
    "solve_status",
]

T = TypeVar("T")


class Infeasible(Exception):
    """Internal: the model is infeasible or unbounded (callers add the conflicting constraints)."""

    def __init__(self, stats: SolverStats) -> None:
        super().__init__(stats.status)
        self.stats = stats


def _stats(problem: cp.Problem) -> SolverStats:
    info = problem.solver_stats
    value = problem.value
    objective = float(value) if value is not None and np.isfinite(value) else None
    return SolverStats(
        status=str(problem.status),
        solve_time=float(info.solve_time) if info is not None and info.solve_time else 0.0,
        compile_time=float(problem.compilation_time or 0.0),
        iterations=int(info.num_iters) if info is not None and info.num_iters is not None else None,
        objective=objective,
    )


def solve(problem: cp.Problem, *, time_limit: float, context: str) -> SolverStats:
    """Solve with Clarabel; return the stats when a solution is present.

    Raises
    ------
    Infeasible
        Status infeasible / unbounded (also the inaccurate variants): the caller
        turns it into :class:`InfeasibleDesignError` with the conflicting constraints.
    SolverError
        Clarabel failed (numerical trouble, insufficient progress) or cvxpy
        could not hand the problem over.
    """
    try:
        with warnings.catch_warnings():
            # cvxpy warns about inaccurate solutions; the status says it and callers re-check.
            # Only user and runtime warnings are silenced: a deprecation (DeprecationWarning,
            # FutureWarning) of cvxpy, Clarabel or scipy reaches the caller and the tests.
            warnings.simplefilter("ignore", UserWarning)
            warnings.simplefilter("ignore", RuntimeWarning)
            problem.solve(solver=cp.CLARABEL, time_limit=float(time_limit))
    except cp.error.SolverError as err:
        raise SolverError(
            f"Clarabel failed on the {context} model: {err}. Try a smaller problem, a looser "
            "requirement or a longer time_limit.",
            status="solver_error",
        ) from err
    stats = _stats(problem)
    if problem.status in cp.settings.INF_OR_UNB:
        raise Infeasible(stats)
    if problem.status not in cp.settings.SOLUTION_PRESENT:
        raise SolverError(
            f"Clarabel stopped without a solution of the {context} model (status "
            f"{problem.status!r}). Try a smaller problem or a looser requirement.",
            status=str(problem.status),
        )
    return stats


def solve_status(
    problem: cp.Problem, *, time_limit: float, context: str, max_iter: int | None = None
) -> tuple[SolverStats, bool]:
    """Solve with Clarabel and never raise for the solver's outcome: ``(stats, usable)``.

    ``usable`` is True only for status ``"optimal"`` (cvxpy's
    ``SOLUTION_PRESENT`` without the inaccurate variants): an inaccurate,
    time-limited or iteration-limited answer, an infeasible model and a
    numerical failure (status ``"solver_error"``) come back as ``False`` with
    the status, for the caller to report (docs/theory.md §6: never a silent
    fallback).
    """
    options: dict[str, Any] = {"time_limit": float(time_limit)}
    if max_iter is not None:
        options["max_iter"] = int(max_iter)
    try:
        with warnings.catch_warnings():
            # as in solve(): cvxpy's user and runtime warnings only, deprecations pass
            warnings.simplefilter("ignore", UserWarning)
            warnings.simplefilter("ignore", RuntimeWarning)
            problem.solve(solver=cp.CLARABEL, **options)
    except cp.error.SolverError:
        return (
            SolverStats(status="solver_error", solve_time=0.0, compile_time=0.0, iterations=None),
            False,
        )
    stats = _stats(problem)
    usable = problem.status in cp.settings.SOLUTION_PRESENT and not inaccurate(stats)
    return stats, bool(usable)


def inaccurate(stats: SolverStats) -> bool:
    """True when the status asks for an exact re-check (inaccurate, time or iteration limit)."""
    return stats.status in cp.settings.INACCURATE


def check_time_limit(time_limit: float) -> float:
    try:
        value = float(time_limit)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(
            f"time_limit must be a positive number of seconds, got {time_limit!r}."
        ) from err
    if not value > 0:
        raise InvalidInputError(f"time_limit must be a positive number of seconds, got {value}.")
    return value


def as_pairs(name: str, pairs: Any, n: int) -> tuple[tuple[int, int], ...]:
    """Validate a list of ``(source, target)`` edges on ``n`` agents (no self-loops)."""
    arr = as_pair_array(name, pairs, n)
    return tuple(zip(arr[:, 0].tolist(), arr[:, 1].tolist(), strict=True))


def as_pair_array(name: str, pairs: Any, n: int) -> np.ndarray:
    """:func:`as_pairs` as a (k, 2) int64 array: distinct, sorted by (target, source)."""
    if pairs is None:
        return np.zeros((0, 2), dtype=np.int64)
    try:
        items = list(pairs)
    except TypeError as err:
        raise InvalidInputError(
            f"{name} must be a list of (source, target) pairs, got {pairs!r}."
        ) from err
    fast = _integer_pairs(items)
    if fast is not None:
        return _checked_pairs(name, fast, n)
    out: list[tuple[int, int]] = []
    bad: list[Any] = []
    for item in items:
        try:
            s, t = item
            if isinstance(s, bool) or isinstance(t, bool) or s != int(s) or t != int(t):
                raise ValueError
            out.append((int(s), int(t)))
        except (TypeError, ValueError):
            bad.append(item)
    if bad:
        raise InvalidInputError(
            f"{name} must be (source, target) pairs of integers, got {bad[:5]!r}.",
            edges=[repr(b) for b in bad[:20]],
        )
    return _checked_pairs(name, np.asarray(out, dtype=np.int64).reshape(-1, 2), n)


def _integer_pairs(items: list[Any]) -> np.ndarray | None:
    """``items`` as a (k, 2) int64 array when they are plainly integer pairs, else None."""
    if not items:
        return None
    try:
        arr = np.asarray(items)
    except (TypeError, ValueError):
        return None
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.dtype.kind not in "iu":
        return None  # booleans, floats, objects: the per-item checks say what is wrong
    if arr.dtype.kind == "u" and arr.size and int(arr.max()) > np.iinfo(np.int64).max:
        return None
    return arr.astype(np.int64, copy=False)


def _checked_pairs(name: str, arr: np.ndarray, n: int) -> np.ndarray:
    """Range and self-loop checks; the distinct pairs sorted by (target, source)."""
    outside = ~((arr >= 0) & (arr < n)).all(axis=1)
    if outside.any():
        first = [(int(s), int(t)) for s, t in arr[outside][:20]]
        raise InvalidInputError(
            f"{name} {first[:10]} out of range: agent indices are 0..{n - 1}.",
            edges=[list(p) for p in first],
        )
    loops = arr[:, 0] == arr[:, 1]
    if loops.any():
        first = [(int(s), int(t)) for s, t in arr[loops][:20]]
        raise InvalidInputError(
            f"{name} {first[:10]} are self-loops: an edge joins two different agents "
            "(every agent always uses its own state).",
            edges=[list(p) for p in first],
        )
    keys = np.sort(arr[:, 1] * n + arr[:, 0])  # by target, then source
    keys = keys[np.r_[True, keys[1:] != keys[:-1]]] if keys.size else keys
    return np.stack([keys % n, keys // n], axis=1)


def real_rows(X: np.ndarray | sp.sparray, complex_model: bool) -> Any:
    """``[Re X; Im X]`` (or ``Re X`` when everything is real) for a complex linear map."""
    if sp.issparse(X):
        re = sp.csr_array(X.real)  # type: ignore[union-attr]
        if not complex_model:
            return re
        return sp.vstack([re, sp.csr_array(X.imag)], format="csr")  # type: ignore[union-attr]
    X = np.asarray(X)
    if not complex_model:
        return np.ascontiguousarray(X.real)
    return np.concatenate([X.real, X.imag], axis=0)


@dataclass(frozen=True, eq=False)
class GainPattern:
    """The free entries of ``F̂`` with ``F̂ f = −B⁺ A f`` (i.e. ``M̂ f = 0``) eliminated.

    Row ``i`` has free columns ``S_i``; one of them (``pivot[i]``, the largest
    ``|f_j|``, the diagonal when it is as large) is the dependent one:
    ``F̂[i, p] = (r_i − Σ_{j ∈ S_i, j ≠ p} F̂[i, j] f_j) / f_p`` with
    ``r = −B⁺ A f``.  The remaining free entries are the unknowns ``z``
    (complex in general); in real coordinates ``x = z`` (real model) or
    ``x = [Re z; Im z]``.  ``vec F̂ = E z + e0`` (row-major).

    Attributes
    ----------
    m, n : int
    rows, cols : ndarray of int
        The independent free entries ``(rows[e], cols[e])``.
    pivot : ndarray of int
        Pivot column of each row (−1: no entry of the row multiplies a nonzero ``f_j``).
    E : scipy.sparse.csr_array, shape (m n, len(rows))
    e0 : ndarray, shape (m n,)
    complex_model : bool
    free : ndarray of bool, shape (m, n)
        All free entries, pivots included.
    """

    m: int
    n: int
    rows: np.ndarray
    cols: np.ndarray
    pivot: np.ndarray
    E: sp.csr_array
    e0: np.ndarray
    complex_model: bool
    free: np.ndarray

    @property
    def size(self) -> int:
        """Number of real unknowns ``x``."""
        return int(self.rows.size * (2 if self.complex_model else 1))

    @property
    def map(self) -> sp.csr_array:
        """``vec F̂ = map @ x + e0`` as a complex sparse map of the real unknowns."""
        if not self.complex_model:
            return self.E
        return sp.hstack([self.E, 1j * self.E], format="csr")  # type: ignore[return-value]

    def z_of(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=np.float64)
        k = self.rows.size
        return x[:k] + 1j * x[k:] if self.complex_model else x.astype(np.complex128)

    def x_of(self, gain: np.ndarray) -> np.ndarray:
        """The coordinates of a gain that fits the pattern (its independent entries)."""
        z = np.asarray(gain)[self.rows, self.cols]
        if self.complex_model:
            return np.concatenate([z.real, z.imag])
        return np.asarray(z.real, dtype=np.float64)

    def gain(self, x: np.ndarray, *, drop: float = 0.0) -> np.ndarray:
        """``F̂`` from ``x``: exact zeros off the pattern, pivots from the row condition.

        ``drop`` > 0 first sets independent entries with ``|z| ≤ drop`` to exact zeros.
        """
        z = self.z_of(x)
        if drop > 0:
            z = np.where(np.abs(z) <= drop, 0.0, z)
        vec = self.E @ z + self.e0
        F = np.asarray(vec).reshape(self.m, self.n)
        return F if self.complex_model else np.ascontiguousarray(F.real)

    @classmethod
    def build(
        cls,
        free: np.ndarray,
        f: np.ndarray,
        rhs: np.ndarray,
        *,
        complex_model: bool,
    ) -> GainPattern:
        """``free`` (m×n bool) allowed entries, ``rhs`` = ``−B⁺ A f``; row condition ``F̂ f = rhs``.

        Raises
        ------
        InfeasibleDesignError
            A row whose free entries all meet ``f_j = 0`` while ``rhs_i ≠ 0``:
            ``M̂ f = 0`` cannot hold there.
        """
        m, n = free.shape
        fabs = np.abs(f)
        fscale = float(fabs.max())
        pivot = np.full(m, -1, dtype=np.int64)
        bad_rows: list[int] = []
        for i in range(m):
            cols = np.flatnonzero(free[i])
            if cols.size == 0 or fabs[cols].max() <= 1e-12 * fscale:
                if abs(rhs[i]) > 1e-12 * max(1.0, float(np.abs(rhs).max())):
                    bad_rows.append(i)
                continue
            best = cols[np.argmax(fabs[cols])]
            if i < n and free[i, i] and fabs[i] >= 0.5 * fabs[best]:
                best = i
            pivot[i] = best
        if bad_rows:
            raise InfeasibleDesignError(
                f"rows {bad_rows[:10]} of the gain cannot satisfy M f = 0: none of their allowed "
                "entries multiplies a nonzero f_j. Allow an edge from an agent with f_j ≠ 0.",
                nodes=bad_rows,
            )
        indep = free.copy()
        has = pivot >= 0
        indep[np.flatnonzero(has), pivot[has]] = False
        rows, cols = np.nonzero(indep)
        k = rows.size
        # E: each unknown sets its own entry and moves the row's pivot by −f_j / f_p
        data = [np.ones(k, dtype=np.complex128)]
        r_idx = [rows * n + cols]
        c_idx = [np.arange(k)]
        with_pivot = pivot[rows] >= 0
        e_p = np.flatnonzero(with_pivot)
        p = pivot[rows[e_p]]
        data.append(-f[cols[e_p]] / f[p])
        r_idx.append(rows[e_p] * n + p)
        c_idx.append(e_p)
        E = sp.csr_array(
            (np.concatenate(data), (np.concatenate(r_idx), np.concatenate(c_idx))),
            shape=(m * n, k),
        )
        e0 = np.zeros(m * n, dtype=np.complex128)
        rp = np.flatnonzero(has)
        e0[rp * n + pivot[rp]] = rhs[rp] / f[pivot[rp]]
        E.sum_duplicates()
        if not complex_model:
            E = sp.csr_array(E.real)
            e0 = e0.real.astype(np.complex128)
        return cls(
            m=m,
            n=n,
            rows=rows.astype(np.int64),
            cols=cols.astype(np.int64),
            pivot=pivot,
            E=E,
            e0=e0,
            complex_model=complex_model,
            free=free.copy(),
        )


def coordinate_map(
    pattern: GainPattern,
    left: np.ndarray,
    right: np.ndarray,
    A: np.ndarray,
    B: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """``x ↦ vec(left (A + B F̂(x)) right)`` as ``(Tmat, t0)``: complex ``(k², p)`` and ``(k²,)``.

    ``left`` is k×n, ``right`` n×k; row-major ``vec``.  Column ``e`` of the
    map is the outer product ``(left B)[:, i_e] ⊗ (right[j_e] − (f_j/f_p) right[p])``,
    so only the free entries appear: O(k² p) memory and time.
    """
    LB = left @ B  # k × m
    E = pattern.E  # (m n) × nz, complex (or real)
    k = left.shape[0]
    rows = pattern.rows
    # U[e, :] = Σ_j E[(i_e, j), e] right[j, :]; every column of E lives in one row i_e
    coo = sp.coo_array(E)
    S = sp.csr_array((coo.data, (coo.col, coo.row % pattern.n)), shape=(E.shape[1], pattern.n))
    U = np.asarray(S @ right)  # nz × k
    Lc = LB[:, rows]  # k × nz
    Tz = (Lc[:, None, :] * U.T[None, :, :]).reshape(k * k, rows.size)
    if pattern.complex_model:
        Tmat = np.concatenate([Tz, 1j * Tz], axis=1)
    else:
        Tmat = Tz
    F0 = pattern.e0.reshape(pattern.m, pattern.n)
    t0 = (left @ (A + B @ F0) @ right).reshape(-1)
    return Tmat, t0


def deletion_filter(
    items: Sequence[T],
    feasible: Callable[[list[T]], bool],
    *,
    budget: int = 60,
) -> tuple[list[T], bool]:
    """A small subset of ``items`` that is still infeasible (Chinneck's deletion filter).

    ``feasible(subset)`` must be monotone (fewer constraints never hurt).  Items
    are dropped in halving chunks, then one by one, so a conflict of ``k`` out of
    ``N`` constraints costs about ``2k log₂ N`` feasibility tests.

    Returns
    -------
    conflict : list
        Irreducible (every member needed) when ``minimal``.
    minimal : bool
        False when ``budget`` feasibility tests ran out first.
    """
    conflict = list(items)
    tests = 0
    chunk = max(1, len(conflict) // 2)
    while True:
        i = 0
        while i < len(conflict):
            if tests >= budget:
                return conflict, False
            trial = conflict[:i] + conflict[i + chunk :]
            tests += 1
            if feasible(trial):
                i += chunk
            else:
                conflict = trial
        if chunk == 1:
            return conflict, True
        chunk = max(1, chunk // 2)
