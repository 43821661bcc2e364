"""Exact eigenstructure assignment (Moore 1976; Klein–Moore 1977; docs/theory.md §2).

Given ``A`` (n×n), ``B`` (n×m, ``Ker B = 0``), eigenvalues ``λ_k``, the desired
eigenvector matrix ``V`` and Jordan block sizes, find ``F`` with
``(A + B F) V = V J``.  Column by column every assigned pair must satisfy
``(A − λI) v_j + B w_j = v_{j−1}`` with ``w_j = F v_j``, i.e.
``B W = V J − A V``.  Since ``Ker B = 0``, ``W`` is unique when it exists:
``W = B⁺ (V J − A V)`` from one QR of ``B``, and a column is achievable iff
``B W_j`` reproduces ``(V J − A V)_j`` (Lemma 1 / Lemma 3 in one test, no
kernel per eigenvalue).  Then ``F = W V⁻¹`` from one LU of ``V``.  O(n³).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import scipy.linalg as sla

from ._accurate import ROUNDING_UNIT, accurate_closed_loop, gamma
from ._checks import (
    all_finite,
    as_block_sizes,
    as_eigenvalue,
    as_matrix,
    as_tolerance,
    as_vector,
    is_diagonal,
)
from ._linalg import (
    column_scales,
    divide_exactly,
    factor_eigenvectors,
    input_qr,
    matmul,
    power_of_two_scale,
    safe_norm,
    solve,
    solve_triangular,
)
from .errors import InvalidInputError, NotAchievableError
from .graph import DEFAULT_TOL, Graph, checked_graph
from .jordan import chain_mask, jordan_matrix, times_jordan

__all__ = ["Assignment", "ProjectedColumn", "assign", "is_controllable", "achievable_basis"]


@dataclass(frozen=True)
class ProjectedColumn:
    """A requested eigenvector column replaced by its closest achievable vector."""

    column: int
    distance: float  # ‖v̂ − v‖ / ‖v‖


@dataclass(frozen=True, eq=False)
class Assignment:
    """The result of :func:`assign`: a gain and its verification.

    Attributes
    ----------
    gain : ndarray, shape (m, n)
        ``F``; real dtype when ``is_real``.
    closed_loop : ndarray, shape (n, n)
        ``M = A + B F`` computed from the returned gain.
    eigenvalues : ndarray, shape (n,)
        The assigned eigenvalues (certified by ``residual``).
    eigenvectors : ndarray, shape (n, n)
        The assigned eigenvectors, after projection if it was asked.
    block_sizes : tuple of int
        Jordan block sizes (all ones for a diagonalizable design).
    residual : float
        ``(‖M V − V J‖_F + ρ ‖V‖_F) / ((‖M‖_F + max|λ|) ‖V‖_F)`` on the returned
        closed loop ``M``, where ``ρ`` bounds how far the exact ``A + B F`` of the
        returned gain is from ``M`` (rounding; see docs/theory.md §2).  Each Jordan
        block's columns of ``V`` are scaled by a power of two to unit magnitude
        (eigenvectors are defined up to scale; this way a column much larger than
        the others cannot hide the residual of the others).  Measured against the
        closed loop's own scale, not ``A``'s: a gain that cancels a large ``A``
        and erases the eigenvalues shows here.  For a diagonalizable design every
        eigenvalue of ``A + B F`` lies within ``κ₂(V) · residual · (‖M‖_F + max|λ|)``
        of a claimed one (Bauer–Fike).
    residual_method : str
        ``"exact"`` (dense product, n ≤ 512) or ``"probed (8 random vectors)"``
        (an unbiased O(n²) estimate of the same norm for larger n).
    condition : float
        1-norm condition number estimate of ``V`` with its columns scaled as for
        ``residual`` (exact powers of two, constant inside a Jordan block): the
        quantity that governs the accuracy of ``F = W V⁻¹``, which column
        scaling does not change.
    is_real : bool
        True when ``A``, ``B`` are real and the eigenstructure is
        self-conjugate; the gain is then a real array.
    projected : tuple of ProjectedColumn
        Columns replaced by their Andry–Shapiro–Chung projection (``project=True``).
    controllable : bool
        PBH test ``rank [λI − A, B] = n`` at every eigenvalue of ``A``.
    graph : Graph
        Communication graph of the closed loop (and the gain's pattern), built
        on first use.
    tolerance : float
        Relative tolerance used for zeros and achievability.
    notes : tuple of str
        Anything the verification found: a residual above ``tolerance`` says the
        returned closed loop does not have the requested eigenstructure, and why.
    """

    gain: np.ndarray
    closed_loop: np.ndarray
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    block_sizes: tuple[int, ...]
    residual: float
    residual_method: str
    condition: float
    is_real: bool
    projected: tuple[ProjectedColumn, ...]
    controllable: bool
    tolerance: float
    notes: tuple[str, ...] = ()

    @cached_property
    def graph(self) -> Graph:
        """Communication graph of the closed loop (and the gain's pattern).

        Built on first use (O(n²) for a dense closed loop, for a graph that is not
        always wanted), without checking the arrays again (they are the designer's own).
        """
        return checked_graph(self.closed_loop, self.gain, self.tolerance)

    @property
    def n(self) -> int:
        return int(self.closed_loop.shape[0])

    @property
    def jordan(self) -> np.ndarray:
        """The Jordan matrix ``J`` of the assigned structure (dense)."""
        return jordan_matrix(self.eigenvalues, np.asarray(self.block_sizes))


def _square(name: str, value: Any) -> np.ndarray:
    """``value`` as a finite square matrix (InvalidInputError otherwise)."""
    M = as_matrix(name, value)
    if M.shape[0] != M.shape[1]:
        raise InvalidInputError(f"{name} must be square (n×n), got shape {M.shape}.")
    return M


def _validate_inputs(
    A: Any,
    B: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None,
    tol: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    A_ = _square("A", A)
    n = A_.shape[0]
    B_ = as_matrix("B", B, rows=n)
    if B_.shape[1] > n:
        raise InvalidInputError(
            f"B must be n×m with m ≤ n (n = {n}), got shape {B_.shape}; "
            "more inputs than states leaves Ker B ≠ 0."
        )
    V = as_matrix("eigenvectors", eigenvectors)
    if V.shape != (n, n):
        raise InvalidInputError(
            f"eigenvectors must be n×n with one eigenvector per column (n = {n}), "
            f"got shape {V.shape}."
        )
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    sizes = as_block_sizes(block_sizes, n)
    # inside a block all eigenvalues are equal
    starts = np.repeat(np.concatenate(([0], np.cumsum(sizes)[:-1])), sizes)
    lead = lam[starts]
    bad = np.flatnonzero(np.abs(lam - lead) > 1e-12 * np.maximum(1.0, np.abs(lead)))
    if bad.size:
        k = int(bad[0])
        raise InvalidInputError(
            f"eigenvalue {k} ({lam[k]:.6g}) differs from the first eigenvalue of its Jordan block "
            f"({lead[k]:.6g}); all eigenvalues inside a block must be equal.",
            columns=bad.tolist(),
        )
    return A_, B_, lam[starts], V, sizes


def _self_conjugate_eigenvalues(lam: np.ndarray) -> bool:
    """True when the multiset of eigenvalues equals its conjugate, up to rounding.

    Each ``λᵢ`` must be paired with a distinct ``λⱼ`` with ``|λᵢ − conj λⱼ| ≤ atol +
    1e-12·|λⱼ|`` (``atol = 1e-12·max(1, max|λ|)``, ``np.allclose``'s test): a perfect
    matching in the bipartite graph of such pairs.  Sorting both lists instead
    (``np.sort_complex``) is discontinuous — ``−1 + 2j`` next to ``−1.0000000000000002 − 2j``
    sorts the pair's members apart, and a self-conjugate set is declared complex.
    Exactly real values and exact conjugate pairs are removed first by hashing (so
    repeated eigenvalues do not make the candidate graph quadratic); the rest are
    matched with a k-d tree for the candidate pairs and a maximum bipartite matching
    (Hopcroft–Karp).  O(n log n) for well separated eigenvalues.
    """
    lam = np.asarray(lam, dtype=complex).ravel()
    if lam.size == 0:
        return True
    peak = float(np.abs(lam).max())
    if not np.isfinite(peak):
        return False
    atol = 1e-12 * max(1.0, peak)
    # exact conjugate pairs (and exactly real values) need no tolerance
    pending: dict[complex, int] = {}
    for value in lam[lam.imag != 0].tolist():
        partner = value.conjugate()
        if pending.get(partner, 0):
            pending[partner] -= 1
        else:
            pending[value] = pending.get(value, 0) + 1
    rest = np.array([v for v, c in pending.items() for _ in range(c)], dtype=complex)
    if rest.size == 0:
        return True
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import maximum_bipartite_matching
    from scipy.spatial import cKDTree

    radius = atol + 1e-12 * peak
    points = np.column_stack([rest.real, rest.imag])
    mirrored = np.column_stack([rest.real, -rest.imag])
    pairs = cKDTree(points).sparse_distance_matrix(cKDTree(mirrored), radius, output_type="ndarray")
    i, j, distance = pairs["i"], pairs["j"], pairs["v"]
    keep = distance <= atol + 1e-12 * np.abs(rest[j])
    if not keep.any():
        return False
    graph = coo_matrix(
        (np.ones(int(keep.sum())), (i[keep], j[keep])), shape=(rest.size, rest.size)
    ).tocsr()
    match = maximum_bipartite_matching(graph, perm_type="column")
    return bool((match >= 0).all())


def is_controllable(A: Any, B: Any, *, tol: float = 1e-10) -> bool:
    """PBH test: ``rank [λI − A, B] = n`` for every eigenvalue ``λ`` of ``A``.

    Parameters
    ----------
    A : (n, n) array_like
        The open-loop dynamics.
    B : (n, m) array_like
        The input matrix.
    tol : float
        Relative rank tolerance: a smallest singular value of ``[λI − A, B]`` at most
        ``tol·n·max(1, |A|, |B|)`` (after an exact power-of-two scaling) is rank deficient.

    Full-row-rank ``B`` is controllable without any eigen-solve; otherwise
    this costs an eigenvalue decomposition of ``A`` and one SVD per distinct
    eigenvalue, O(n⁴) in the worst case.
    """
    A_ = _square("A", A)
    B_ = as_matrix("B", B, rows=A_.shape[0])
    return not uncontrollable_modes(A_, B_, as_tolerance(tol), first_only=True)


def uncontrollable_modes(
    A: np.ndarray, B: np.ndarray, tol: float, *, first_only: bool = False
) -> list[complex]:
    """Eigenvalues ``μ`` of ``A`` with ``rank [μI − A, B] < n`` (PBH), on checked arrays.

    ``A`` and ``B`` are divided by one power of two near their largest entry
    first (exact; the rank test is invariant), so data near 1e300 neither
    overflows nor is judged against an absolute floor; a smallest singular
    value ``≤ tol·n·max(1, |A|, |B|)`` (scaled data) is rank deficient.
    ``first_only`` stops at the first one.  O(n⁴) worst case.
    """
    n = A.shape[0]
    if np.linalg.matrix_rank(B) == n:
        return []
    s = power_of_two_scale(np.array([np.abs(A).max(), np.abs(B).max()]))
    A1, B1 = divide_exactly(A, s), divide_exactly(B, s)
    scale = max(1.0, float(np.abs(A1).max()), float(np.abs(B1).max()))
    found: list[complex] = []
    for mu in np.linalg.eigvals(A1):
        sv = sla.svdvals(np.hstack([mu * np.eye(n) - A1, B1]))
        if sv[-1] <= tol * scale * n:
            found.append(complex(mu) * s)
            if first_only:
                break
    return found


def achievable_basis(A: Any, B: Any, eigenvalue: complex) -> np.ndarray:
    """Orthonormal basis of ``Im N₁(λ)``: the eigenvectors assignable for ``λ``.

    Parameters
    ----------
    A : (n, n) array_like
        The open-loop dynamics.
    B : (n, m) array_like
        The input matrix.
    eigenvalue : complex
        The closed-loop eigenvalue ``λ`` the vectors are for.

    ``N(λ) = [N₁; N₂]`` spans ``Ker [A − λI, B]``; ``v`` is assignable for ``λ``
    iff ``v ∈ Im N₁(λ)`` (Moore 1976, Lemma 1).  O((n + m)³).
    """
    A_ = _square("A", A)
    n = A_.shape[0]
    B_ = as_matrix("B", B, rows=n)
    lam = as_eigenvalue("eigenvalue", eigenvalue)
    shift = lam.real if lam.imag == 0 else lam  # a real λ keeps real data real
    N = sla.null_space(np.hstack([A_ - shift * np.eye(n), B_]))
    N1 = N[:n, :]
    if N1.size == 0:
        return np.zeros((n, 0), dtype=np.complex128)
    return sla.orth(N1)


def _project_column(
    A: np.ndarray, B: np.ndarray, lam: complex, v: np.ndarray, v_prev: np.ndarray
) -> np.ndarray:
    """Closest ``v̂`` with ``(A − λI) v̂ + B w = v_prev`` solvable (Andry–Shapiro–Chung)."""
    n = A.shape[0]
    K = np.hstack([A - lam * np.eye(n), B]).astype(np.complex128)
    # a particular solution of the affine chain condition, then the kernel part
    if np.any(v_prev):
        z0 = np.linalg.lstsq(K, v_prev, rcond=None)[0]
        v_part = z0[:n]
    else:
        v_part = np.zeros(n, dtype=np.complex128)
    N1 = sla.null_space(K)[:n, :]
    if N1.shape[1] == 0:
        return v_part
    p = np.linalg.lstsq(N1, v - v_part, rcond=None)[0]
    return v_part + N1 @ p


#: above this size the residual is estimated from random probes instead of a dense product
EXACT_RESIDUAL_MAX_N = 512
RESIDUAL_PROBES = 8


def _relative_residual(
    M: np.ndarray,
    V: np.ndarray,
    lam: np.ndarray,
    sizes: np.ndarray,
    rounding: float,
    M_norm: float | None = None,
) -> tuple[float, str]:
    """``(‖M V − V J‖_F + ρ ‖V‖_F) / ((‖M‖_F + max|λ|) ‖V‖_F)`` on the returned closed loop.

    ``M`` is the returned closed loop and ``ρ`` bounds ``‖(A + B F) − M‖_F``, how
    far the exact closed loop of the returned gain can be from it, so the claim
    holds for both.  The scale is that of ``M`` and of the eigenvalues, not of
    ``A`` and ``B F``: when the gain cancels a large ``A`` the rounding left in
    ``M`` is measured against the eigenvalues it may have erased.  This is what
    certifies the eigenvalues: ``V⁻¹ M V = J + V⁻¹ R``, so for a diagonal ``J``
    every eigenvalue of ``M`` lies within ``κ₂(V) · residual · (‖M‖_F + max|λ|)``
    of a claimed one (Bauer–Fike).  Up to ``EXACT_RESIDUAL_MAX_N`` agents the
    product is formed; above, ``‖R‖_F`` is estimated from ``RESIDUAL_PROBES``
    complex Gaussian probes ``x`` (``E‖R x‖² = ‖R‖_F²``), O(n²) instead of an
    O(n³) product.  With 8 probes the estimate is below a tenth of the true
    value with probability < 1e-15 (a χ² variable with 16 degrees of freedom).
    ``M_norm`` is ``‖M‖_F`` when the caller has it.
    """
    n = V.shape[0]
    if M_norm is None:
        M_norm = safe_norm(M)
    lam_peak = _peak(lam)
    # M and V J scaled by one power of two inside the products (restored exactly
    # afterwards) when they are near the ends of the floating-point range; the largest
    # |Mᵢⱼ| lies in [‖M‖_F / n, ‖M‖_F], so M's entries are read only near those ends
    inside = 1e-100 < max(M_norm / n, lam_peak) and max(M_norm, lam_peak) < 1e100
    peak = 1.0 if inside else max(_peak(M), lam_peak)
    s = 1.0 if 1e-100 < peak < 1e100 else power_of_two_scale(np.array([peak]))
    Ms = M if s == 1.0 else divide_exactly(M, s)
    # by parts: numpy's complex division by a subnormal s overflows (through 1/s)
    lam_s = lam if s == 1.0 else divide_exactly(lam, s)
    with np.errstate(over="ignore", invalid="ignore"):
        if n <= EXACT_RESIDUAL_MAX_N:
            VJ = times_jordan(V, lam_s, sizes)
            if s != 1.0:  # the chain's ones scale too
                mask = chain_mask(sizes)
                VJ[:, mask] -= V[:, np.flatnonzero(mask) - 1] * (1.0 - 1.0 / s)
            norm, method = safe_norm(matmul(Ms, V) - VJ) * s, "exact"
        else:
            rng = np.random.default_rng(0x5EED)
            k = RESIDUAL_PROBES
            X = (rng.standard_normal((n, k)) + 1j * rng.standard_normal((n, k))) / np.sqrt(2)
            # (V J) X = V (J X): J X in O(n k), no n × n copy of V
            JX = lam_s[:, None] * X
            chain = np.flatnonzero(chain_mask(sizes))
            JX[chain - 1] += X[chain] / s
            VX = matmul(V, np.concatenate([X, JX], axis=1))  # V X and V (J X): one pass over V
            norm = safe_norm(matmul(Ms, VX[:, :k]) - VX[:, k:]) * s / float(np.sqrt(k))
            method = f"probed ({k} random vectors)"
    if not np.isfinite(norm):
        raise InvalidInputError(
            "the residual of the assignment overflows double precision: the data are too "
            "badly scaled to verify the gain; rescale the inputs or the states.",
            quantity="overflow",
        )
    # Python floats: a product beyond 1e308 becomes inf (residual 0 against it), no warning
    V_norm = safe_norm(V)
    denom = (M_norm + lam_peak) * V_norm
    numerator = norm + rounding * V_norm
    return (numerator / denom if denom > 0 else numerator), method


#: the plain closed loop is kept when its rounding bound is at most this many ε of its scale
CANCELLATION_SHARE = 64.0


def _closed_loop(
    A: np.ndarray,
    B: np.ndarray,
    F: np.ndarray,
    diag_A: bool,
    diag_B: bool,
    lam: np.ndarray,
    norms: tuple[float, float],
) -> tuple[np.ndarray, float, float]:
    """``M = A + B F``, a bound on ``‖(A + B F) − M‖_F`` (exact arithmetic on the left), ``‖M‖_F``.

    ``norms`` are ``(‖A‖_F, ‖B‖_F)``.

    ``fl(A + B F)`` is within ``γₘ₊₁ (‖A‖_F + ‖B‖_F ‖F‖_F)`` (Higham §3.5).  When
    that is not negligible next to ``‖M‖_F + max|λ|`` — the gain cancels a large
    ``A`` — the closed loop is recomputed by compensated arithmetic
    (:mod:`designer._accurate`), to ``u ‖M‖_F + γ²ₘ₊₁ (‖A‖_F + ‖B‖_F ‖F‖_F)``.
    """
    n, m = B.shape
    with np.errstate(over="ignore", invalid="ignore"):
        if diag_A and diag_B:
            M = np.diag(B)[:, None] * F
            M[np.diag_indices(n)] += np.diag(A)
        else:
            M = A + (np.diag(B)[:, None] * F if diag_B else matmul(B, F))
    _require_finite(
        M,
        lambda: (
            "the closed loop A + B F overflows double precision; rescale the inputs or the states."
        ),
    )
    terms = 1 if diag_B else m
    A_norm, B_norm = norms
    size = A_norm + B_norm * safe_norm(F)  # ≥ ‖ |A| + |B| |F| ‖_F
    # complex entries: each real part is a sum of twice as many products
    g = gamma(2 * terms + 1 if np.iscomplexobj(M) else terms + 1)
    bound = g * size
    M_norm = safe_norm(M)
    if bound <= CANCELLATION_SHARE * np.finfo(float).eps * (M_norm + _peak(lam)):
        return M, bound, M_norm
    accurate = accurate_closed_loop(A, B, F, diag_A=diag_A, diag_B=diag_B)
    if accurate is None or not np.isfinite(accurate).all():
        return M, bound, M_norm
    accurate_norm = safe_norm(accurate)
    return accurate, ROUNDING_UNIT * accurate_norm + g * g * size, accurate_norm


def _missed_note(residual: float, rounding: float, M: np.ndarray, lam: np.ndarray) -> str:
    """Why the returned closed loop misses the requested eigenstructure."""
    scale = safe_norm(M) + _peak(lam)
    if rounding > 1e-3 * residual * scale:
        why = (
            "the gain cancels A in double precision (A + B F is only known to "
            f"±{rounding:.2e} next to ‖M‖ + max|λ| = {scale:.3g}): some |Aᵢⱼ| or |B F| is many "
            "orders of magnitude above the eigenvalues; rescale time (divide A, B and the "
            "eigenvalues by a common factor) or the states"
        )
    else:
        why = (
            "V J − A V cancels in double precision (some |Aᵢⱼ| is many orders of magnitude "
            "above the eigenvalues), or V is ill-conditioned; rescale time (divide A, B and the "
            "eigenvalues by a common factor) or the states, or choose better conditioned "
            "eigenvectors"
        )
    return (
        f"the returned closed loop misses (A + B F) V = V J by a relative {residual:.2e} "
        f"(above the tolerance): its eigenvalues are not certified to be the requested ones; {why}"
    )


def assign(
    A: Any,
    B: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    *,
    block_sizes: Sequence[int] | None = None,
    project: bool = False,
    tol: float = DEFAULT_TOL,
) -> Assignment:
    """Compute a state-feedback gain ``F`` that assigns a full eigenstructure.

    Finds ``F`` with ``(A + B F) V = V J``, where ``J`` is the Jordan matrix of
    ``eigenvalues`` and ``block_sizes`` (Moore 1976; Klein & Moore 1977;
    docs/theory.md §2).  Inside a block the columns are a chain in the standard
    convention ``(M − λI) v_j = v_{j−1}`` (docs/theory.md §10).

    Parameters
    ----------
    A : (n, n) array_like
        State matrix, real or complex.
    B : (n, m) array_like
        Input matrix with ``m ≤ n`` and independent columns (``Ker B = 0``).
    eigenvalues : (n,) array_like
        One eigenvalue per column of ``eigenvectors``; repeated inside a block.
    eigenvectors : (n, n) array_like
        Desired eigenvectors (and generalized eigenvectors) as columns.
    block_sizes : sequence of int, optional
        Jordan block sizes, summing to ``n``; default all ones.  Repeated
        eigenvalues with independent eigenvectors are blocks of size one.
    project : bool
        Replace each non-achievable column by the closest achievable vector
        (Andry, Shapiro & Chung 1983) instead of raising.
    tol : float
        Relative tolerance for achievability and for the zero pattern of the graph.

    Returns
    -------
    Assignment
        The gain, the closed loop and their verification (residual, cond(V), …).

    Raises
    ------
    InvalidInputError
        Wrong shapes, non-finite entries, ``Ker B ≠ 0``, inconsistent blocks.
    NotAchievableError
        Some columns are not achievable (``.columns`` names them) and
        ``project`` is False.
    IllConditionedError
        ``V`` is singular or ``cond(V) > 1e12`` (columns scaled to unit magnitude).
    InvalidInputError
        Also when the data are so badly scaled that ``V J − A V``, the gain or the
        closed loop would overflow double precision (the message says which).

    Notes
    -----
    One QR of ``B``, one LU of ``V`` and a few matrix products: O(n³) with no
    kernel computed per eigenvalue.  Diagonal ``A`` and square diagonal ``B``
    (every agent with its own input) take a fast path with no QR and no dense
    product by ``A`` or ``B``.

    Examples
    --------
    The paper's square formation (Example 1(i)):

    >>> import numpy as np
    >>> from designer import assign
    >>> f = np.array([1, 1j, -1, -1j])
    >>> V = np.column_stack([f, [1, 1, 0, 0], [0, 1, 1, 0], [0, 0, 1, 0]])
    >>> result = assign(np.zeros((4, 4)), np.eye(4), [0, -1, -2, -3], V)
    >>> result.graph.roots
    (3,)
    """
    tol = as_tolerance(tol)
    A_, B_, lam, V_user, sizes = _validate_inputs(A, B, eigenvalues, eigenvectors, block_sizes, tol)
    n, m = B_.shape
    diag_A = is_diagonal(A_)
    diag_B = m == n and is_diagonal(B_)
    # the Frobenius norms, once (from the diagonals when A or B is diagonal)
    A_norm = safe_norm(np.diagonal(A_) if diag_A else A_)
    B_norm = safe_norm(np.diagonal(B_) if diag_B else B_)

    def a_times(X: np.ndarray) -> np.ndarray:
        return np.diag(A_)[:, None] * X if diag_A else matmul(A_, X)

    # Eigenvectors are defined up to scale: work with each Jordan block's columns scaled
    # by a power of two to unit magnitude (exact), so that cond(V), the achievability
    # test and the residual do not depend on how the caller scaled them (a formation
    # vector of size 1e150 next to unit vectors is not an ill-conditioned V), and the
    # products below stay inside the floating-point range.  F = W V⁻¹ is unchanged.
    # V is a private complex copy (projection edits its columns); |V| gives the scales
    # and ‖V‖₁ (for the condition estimate: scaling by powers of two commutes with the sums)
    magnitudes = np.abs(V_user)
    d = column_scales(V_user, sizes, magnitudes=magnitudes)
    column_sums = magnitudes.sum(axis=0)
    del magnitudes
    V = np.multiply(V_user, d[np.newaxis, :], dtype=np.complex128)

    mask = chain_mask(sizes)

    def target() -> np.ndarray:
        """The target of ``B W``: ``T = V J − A V``."""
        with np.errstate(over="ignore", invalid="ignore"):
            T = times_jordan(V, lam, sizes)
            T -= a_times(V)  # in place: one n × n temporary fewer
        return T

    T = target()
    _require_finite(
        T,
        lambda: (
            "V J − A V overflows double precision: A or the eigenvalues are too large "
            f"(‖A‖_max ≈ {_peak(A_):.3g}, max |λ| ≈ {_peak(lam):.3g}). Rescale time: dividing A, B "
            "and the eigenvalues by a common factor leaves the gain unchanged."
        ),
    )

    if diag_B:
        b = np.diag(B_)
        if np.any(b == 0):
            zero = np.flatnonzero(b == 0).tolist()
            raise InvalidInputError(
                f"B is diagonal with zero entries at {zero}: Ker B ≠ 0 "
                "(those agents have no input). "
                "Give every agent a nonzero input gain, or pass only the actuated columns of B.",
                columns=zero,
            )

        def solve_b(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            with np.errstate(over="ignore", invalid="ignore"):
                return X / b[:, None], np.zeros(X.shape[1])
    else:
        qr = input_qr(B_)
        if qr is None:
            raise InvalidInputError(
                "B has dependent columns (Ker B ≠ 0), so the gain would not be unique; "
                "remove redundant inputs so that B has full column rank."
            )
        Q, R, inv_perm = qr

        def solve_b(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            # columns scaled to unit magnitude first: the norms below cannot overflow
            s = column_scales(X)
            Xs = X * s[np.newaxis, :]
            coeffs = matmul(Q.conj().T, Xs)
            miss = np.linalg.norm(Xs - matmul(Q, coeffs), axis=0) / s
            with np.errstate(over="ignore", invalid="ignore"):
                W = solve_triangular(R, coeffs / s[np.newaxis, :])
            return W[inv_perm], miss

    def column_scale(j: int) -> float:
        prev = safe_norm(V[:, j - 1]) if mask[j] else 0.0
        return float((A_norm + abs(lam[j])) * safe_norm(V[:, j]) + prev) or 1.0

    def relative_miss(miss: np.ndarray, columns: Sequence[int]) -> np.ndarray:
        # Python floats: an overflowing scale gives inf (and a zero ratio), never a warning
        return np.array(
            [float(miss[k]) / column_scale(j) if miss[k] else 0.0 for k, j in enumerate(columns)]
        )

    if diag_B:  # B is invertible: nothing to project, T is not needed again (W over it)
        with np.errstate(over="ignore", invalid="ignore"):
            W, miss = np.divide(T, b[:, None], out=T), np.zeros(n)
    else:
        W, miss = solve_b(T)
    rel_miss = relative_miss(miss, range(n)) if np.any(miss) else np.zeros(n)
    failing = np.flatnonzero(rel_miss > tol)
    projected: list[ProjectedColumn] = []
    if failing.size and not project:
        cols = failing.tolist()
        shown = ", ".join(f"{c} (miss {rel_miss[c]:.2e})" for c in cols[:10])
        raise NotAchievableError(
            f"eigenvector column(s) {shown} are not achievable: (V J − A V) has a component "
            "outside Im B there (v ∉ Im N₁(λ), Moore's Lemma 1). Choose eigenvectors in the "
            "achievable subspace (designer.achievable_basis) or pass project=True for the "
            "closest achievable ones.",
            columns=cols,
            residuals=rel_miss[failing].tolist(),
        )
    if failing.size:
        # walk columns in order: a projected column changes the next target of its chain
        changed = np.zeros(n, dtype=bool)
        for j in range(int(failing[0]), n):
            if not (rel_miss[j] > tol or (mask[j] and changed[j - 1])):
                continue
            v_prev = V[:, j - 1] if mask[j] else np.zeros(n, dtype=np.complex128)
            T[:, j] = lam[j] * V[:, j] + v_prev - a_times(V[:, [j]])[:, 0]
            _, miss_j = solve_b(T[:, [j]])
            if relative_miss(miss_j, [j])[0] <= tol:
                continue
            v_old = V[:, j].copy()
            V[:, j] = _project_column(A_, B_, lam[j], v_old, v_prev)
            T[:, j] = lam[j] * V[:, j] + v_prev - a_times(V[:, [j]])[:, 0]
            changed[j] = True
            projected.append(
                ProjectedColumn(j, safe_norm(V[:, j] - v_old) / max(safe_norm(v_old), 1e-300))
            )
        W, _ = solve_b(T)
    _require_finite(
        W,
        lambda: (
            "the gain overflows double precision: B is too small for the requested "
            f"eigenstructure (smallest |B| entry ≈ {_smallest(B_):.3g}, the inputs would need "
            "gains beyond 1e308). Rescale the inputs (u' = s·u) or the states."
        ),
    )

    norm_1 = None if projected else float(np.max(column_sums * d))  # ‖V‖₁ of the scaled V
    (lu, piv), condition = factor_eigenvectors(V, norm_1)
    # F = W V⁻¹  ⇔  Vᵀ Fᵀ = Wᵀ (solved over W, a temporary: its peak is recomputed for a message)
    with np.errstate(over="ignore", invalid="ignore"):
        F = solve(V, W.T, (lu, piv), trans=True, overwrite_rhs=True).T
    _require_finite(
        F,
        lambda: (
            "the gain F = W V⁻¹ overflows double precision (‖W‖_max ≈ "
            f"{_peak(solve_b(target())[0]):.3g}, cond(V) ≈ {condition:.3g}); rescale the inputs "
            "or the states, or choose better conditioned eigenvectors."
        ),
    )

    M, rounding, M_norm = _closed_loop(A_, B_, F, diag_A, diag_B, lam, (A_norm, B_norm))

    # a real gain when the data are real, the eigenstructure self-conjugate, and dropping
    # Im F moves the closed loop by rounding only: |B Im F| (bounded row by row, O(nm + n²))
    # against M's scale — not Im F against F's largest entry, which a row with a tiny bᵢ
    # (and so a huge gain) would make hide a needed imaginary part in every other row
    real_data = not (np.iscomplexobj(A_) or np.iscomplexobj(B_))
    is_real = False
    if real_data and _self_conjugate_eigenvalues(lam):
        if not np.iscomplexobj(F):
            is_real = True
        else:
            row_imag = np.abs(F.imag).max(axis=1) if F.size else np.zeros(m)
            with np.errstate(over="ignore", invalid="ignore"):
                moved = np.abs(np.diag(B_)) * row_imag if diag_B else np.abs(B_) @ row_imag
            largest = float(moved.max(initial=0.0))
            limit = np.sqrt(np.finfo(float).eps)
            # max |Mᵢⱼ| ≤ ‖M‖_F: when even that bound says no, M's entries are not read
            if largest <= limit * max(1.0, M_norm) and largest <= limit * max(1.0, _peak(M)):
                F = np.ascontiguousarray(F.real)
                M = np.ascontiguousarray(M.real)  # A, B real: the real part is A + B Re F
                M_norm = safe_norm(M)
                is_real = True

    residual, residual_method = _relative_residual(M, V, lam, sizes, rounding, M_norm)
    notes = [_missed_note(residual, rounding, M, lam)] if residual > tol else []

    # the caller's eigenvectors, with the projected columns replaced (back in their scale)
    eigenvectors = np.array(V_user, dtype=np.complex128)
    for column in projected:
        eigenvectors[:, column.column] = V[:, column.column] / d[column.column]

    controllable = True if (m == n) else is_controllable(A_, B_)
    return Assignment(
        gain=F,
        closed_loop=M,
        eigenvalues=lam,
        eigenvectors=eigenvectors,
        block_sizes=tuple(sizes.tolist()),
        residual=residual,
        residual_method=residual_method,
        condition=condition,
        is_real=is_real,
        projected=tuple(projected),
        controllable=controllable,
        tolerance=float(tol),
        notes=tuple(notes),
    )


def _peak(X: np.ndarray) -> float:
    return float(np.max(np.abs(X))) if X.size else 0.0


def _smallest(B: np.ndarray) -> float:
    magnitudes = np.abs(B[B != 0])
    return float(magnitudes.min()) if magnitudes.size else 0.0


def _require_finite(X: np.ndarray, message: Callable[[], str]) -> None:
    """Raise when floating-point overflow left inf or NaN in an intermediate result.

    ``message`` is called only then (it may compute the magnitudes it quotes).
    """
    if not all_finite(X):
        raise InvalidInputError(message(), quantity="overflow")
