"""General agents (Section IV): Theorem 4's conditions and the achievable formations.

With arbitrary coupling ``A`` and every agent actuated (``B`` square and
invertible, Theorem 3) every eigenstructure is assignable and
:func:`designer.formation` handles it directly (``assign``'s fast path for
diagonal ``B``).  With non-stabilizable agents (``B ∈ R^{n×m}``, ``m < n``,
Theorem 4) the formation must be chosen in the achievable set; this module
says which condition fails and what that set is (docs/theory.md §7).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla

from ._checks import as_block_sizes, as_matrix, as_tolerance, as_vector
from ._linalg import divide_exactly, power_of_two_scale, safe_norm
from .agents import as_agents
from .assign import achievable_basis, uncontrollable_modes
from .jordan import chain_mask, times_jordan

__all__ = ["ConditionCheck", "ConditionsReport", "check_conditions", "achievable_formations"]


@dataclass(frozen=True)
class ConditionCheck:
    """One hypothesis of Theorem 4, checked.

    Attributes
    ----------
    condition : {"i", "ii", "iii"}
    statement : str
        What the condition says.
    holds : bool
    failing_columns : tuple of int
        Eigenvector columns for which it fails (conditions ii and iii).
    failing_eigenvalues : tuple of complex
        The eigenvalues concerned: the assigned ``λ_k`` of the failing columns,
        or, for condition (i), the uncontrollable modes of ``A``.
    residuals : tuple of float
        For each failing column, the relative miss of the test.
    message : str
        A sentence saying what failed and what to do.
    """

    condition: str
    statement: str
    holds: bool
    failing_columns: tuple[int, ...]
    failing_eigenvalues: tuple[complex, ...]
    residuals: tuple[float, ...]
    message: str


@dataclass(frozen=True)
class ConditionsReport:
    """The three conditions of Theorem 4, one by one (docs/theory.md §7).

    ``holds`` is their conjunction: the theorem's sufficient condition for the
    eigenstructure to be assignable.  Condition (iii) alone (with ``V``
    invertible and ``Ker B = 0``) is Moore's exact criterion, so
    ``condition_iii.holds`` is what :func:`designer.assign` needs.
    """

    condition_i: ConditionCheck
    condition_ii: ConditionCheck
    condition_iii: ConditionCheck

    @property
    def conditions(self) -> tuple[ConditionCheck, ConditionCheck, ConditionCheck]:
        return (self.condition_i, self.condition_ii, self.condition_iii)

    @property
    def holds(self) -> bool:
        return all(c.holds for c in self.conditions)

    @property
    def failing(self) -> tuple[str, ...]:
        """Names of the failing conditions, e.g. ``("ii",)``."""
        return tuple(c.condition for c in self.conditions if not c.holds)


def _pair(A: Any, B: Any) -> tuple[np.ndarray, np.ndarray]:
    """Dense ``(A, B)``: matrices through :func:`designer.as_agents`; 1-D diagonals may
    have ``bᵢ = 0`` here (an agent without input is what Theorem 4 is about)."""
    if np.ndim(A) == 1 and np.ndim(B) == 1:
        a = as_vector("a", A)
        b = as_vector("b", B, length=a.size)
        return np.diag(a), np.diag(b)
    return as_agents(A, B).dense()


def _column_norms(X: np.ndarray) -> np.ndarray:
    """2-norm of each column without overflow or underflow (:func:`safe_norm`)."""
    return np.array([safe_norm(X[:, k]) for k in range(X.shape[1])], dtype=np.float64)


def _shown(values: Sequence[complex]) -> str:
    return ", ".join(f"{complex(v):.6g}" for v in list(values)[:10])


def check_conditions(
    A: Any,
    B: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    *,
    block_sizes: Sequence[int] | None = None,
    tol: float = 1e-9,
) -> ConditionsReport:
    """Check the hypotheses of Theorem 4 for an eigenstructure, one by one.

    (i) ``(A, B)`` is controllable (PBH: ``rank [μI − A, B] = n`` at every
    eigenvalue ``μ`` of ``A``); (ii) ``Im B ⊆ Im (A − λ_k I)`` for every assigned
    ``λ_k``; (iii) ``v_k ∈ Im N₁(λ_k)``, i.e. ``(A − λ_k I) v_k`` (minus the previous
    chain vector inside a Jordan block, docs/theory.md §2) lies in ``Im B``.

    Parameters
    ----------
    A : (n, n) array_like, or (n,) diagonal
    B : (n, m) array_like, or (n,) diagonal
    eigenvalues : (n,) array_like
    eigenvectors : (n, n) array_like
        One column per eigenvalue (``f`` for the eigenvalue 0 in a formation design).
    block_sizes : sequence of int, optional
        Jordan blocks (default all ones).
    tol : float
        Relative tolerance of the rank and membership tests.

    Returns
    -------
    ConditionsReport
        Each condition with the failing eigenvalues / columns and a message.

    Raises
    ------
    InvalidInputError
        Shapes, non-finite entries.

    Notes
    -----
    (i): one eigen-decomposition of ``A`` and an SVD per eigenvalue, O(n⁴) in
    the worst case; (ii): one least-squares solve per distinct ``λ_k``;
    (iii): one QR of ``B``.  Meant for the small systems of Section IV.B.

    Examples
    --------
    The paper's Example 3 with an eigenvalue equal to ``a₁`` violates (ii):

    >>> import numpy as np
    >>> A = np.array([[-1.0, 0, 0], [2, -2, 0], [0, 1, -3]]); B = np.array([[1.0], [0], [0]])
    >>> V = np.eye(3)
    >>> check_conditions(A, B, [0, -1, -4], V).condition_ii.failing_columns
    (1,)
    """
    A_, B_ = _pair(A, B)
    tol = as_tolerance(tol)
    n, m = B_.shape
    V = as_matrix("eigenvectors", eigenvectors, rows=n, cols=n).astype(np.complex128)
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    sizes = as_block_sizes(block_sizes, n)

    # (i) PBH at every eigenvalue of A (designer.is_controllable's test)
    uncontrollable = uncontrollable_modes(A_, B_, tol)

    cond_i = ConditionCheck(
        condition="i",
        statement="(A, B) is controllable",
        holds=not uncontrollable,
        failing_columns=(),
        failing_eigenvalues=tuple(uncontrollable),
        residuals=(),
        message=(
            "(A, B) is controllable"
            if not uncontrollable
            else f"(A, B) is not controllable: the mode(s) {_shown(uncontrollable)} of A "
            "cannot be moved by any input (rank [μI − A, B] < n); add an input that reaches "
            "them or a coupling in A."
        ),
    )

    # (ii) Im B ⊆ Im (A − λ I) for each distinct assigned λ: invariant under (A, B, λ) → /s,
    # so with s a power of two near the largest entry the products cannot overflow
    s = power_of_two_scale(np.array([np.abs(A_).max(), np.abs(B_).max(), np.abs(lam).max()]))
    A2, B2, lam2 = divide_exactly(A_, s), divide_exactly(B_, s), divide_exactly(lam, s)
    B_norm = safe_norm(B2) or 1.0
    fail_ii: list[int] = []
    res_ii: list[float] = []
    miss_by_value: dict[complex, float] = {}
    for k in range(n):
        value = complex(lam2[k])
        if value not in miss_by_value:
            K = A2 - value * np.eye(n)
            X = np.linalg.lstsq(K, B2.astype(np.complex128), rcond=None)[0]
            miss_by_value[value] = safe_norm(K @ X - B2) / B_norm
        if miss_by_value[value] > tol * n:
            fail_ii.append(k)
            res_ii.append(miss_by_value[value])
    cond_ii = ConditionCheck(
        condition="ii",
        statement="Im B ⊆ Im (A − λ_k I) for every assigned λ_k",
        holds=not fail_ii,
        failing_columns=tuple(fail_ii),
        failing_eigenvalues=tuple(complex(lam[k]) for k in fail_ii),
        residuals=tuple(res_ii),
        message=(
            "Im B ⊆ Im (A − λ_k I) for every assigned eigenvalue"
            if not fail_ii
            else f"Im B ⊄ Im (A − λI) for λ = {_shown([lam[k] for k in fail_ii])} (column(s) "
            f"{fail_ii[:10]}): (A − λI) N₁ = B has no solution; choose eigenvalues away "
            "from those of A (Example 3: λ ≠ a_j)."
        ),
    )

    # (iii) v_k ∈ Im N₁(λ_k): (V J − A V)_k ∈ Im B (not scaled: the chain's 1s are not
    # invariant under λ → λ/s; the norms are overflow-safe column by column)
    Q = sla.orth(B_.astype(np.complex128))
    with np.errstate(over="ignore", invalid="ignore"):
        T = times_jordan(V, lam, sizes) - A_ @ V
        miss = _column_norms(T - Q @ (Q.conj().T @ T))
    mask = chain_mask(sizes)
    A_norm = safe_norm(A_)
    col_scale = (A_norm + np.abs(lam)) * _column_norms(V)
    col_scale[mask] += _column_norms(V[:, np.flatnonzero(mask) - 1])
    rel = miss / np.where(col_scale > 0, col_scale, 1.0)
    fail_iii = np.flatnonzero(rel > tol).tolist()
    cond_iii = ConditionCheck(
        condition="iii",
        statement="v_k ∈ Im N₁(λ_k) for every column, where (A − λ_k I) N₁(λ_k) = B",
        holds=not fail_iii,
        failing_columns=tuple(fail_iii),
        failing_eigenvalues=tuple(complex(lam[k]) for k in fail_iii),
        residuals=tuple(float(rel[k]) for k in fail_iii),
        message=(
            "every eigenvector lies in its achievable subspace Im N₁(λ)"
            if not fail_iii
            else f"eigenvector column(s) {fail_iii[:10]} are not in Im N₁(λ) for λ = "
            f"{_shown([lam[k] for k in fail_iii])}: (A − λI) v ∉ Im B. Use vectors of "
            "designer.achievable_basis(A, B, λ) (for λ = 0: designer.achievable_formations)."
        ),
    )
    return ConditionsReport(cond_i, cond_ii, cond_iii)


def achievable_formations(A: Any, B: Any) -> np.ndarray:
    """Orthonormal basis of the achievable formations ``Im N₁(0)`` (docs/theory.md §7).

    ``f`` can be the eigenvector of the eigenvalue 0 of ``A + B F`` for some
    ``F`` iff ``A f ∈ Im B``, i.e. ``f ∈ Im N₁(0)`` (Moore's Lemma 1).  With
    ``B`` square and invertible it is all of ``Cⁿ`` (Theorem 3); for the
    paper's single-input directed line (Example 3) it is the one vector of
    eq. (SIMO), ``f ∝ (b₁/a₁, −â₂b₁/(a₁a₂), …)``.

    Parameters
    ----------
    A : (n, n) array_like, or (n,) diagonal
    B : (n, m) array_like, or (n,) diagonal

    Returns
    -------
    ndarray, shape (n, k)
        Orthonormal columns (``k = 0``: no formation is achievable).

    Notes
    -----
    One null space of ``[A, B]``: O((n + m)³).
    """
    A_, B_ = _pair(A, B)
    return achievable_basis(A_, B_, 0.0)
