"""Dense linear-algebra helpers shared by the designer (private)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .errors import IllConditionedError

__all__ = [
    "MAX_CONDITION",
    "factor_eigenvectors",
    "condition_estimate",
    "safe_norm",
    "power_of_two_scale",
    "column_scales",
    "divide_exactly",
    "solve",
    "solve_triangular",
    "SMALL_SOLVE_N",
    "input_qr",
    "csr_from_parts",
    "matmul",
]

#: cond(V) above this is an error (docs/theory.md §2).
MAX_CONDITION = 1e12

#: up to this order a solve re-factors the matrix with LAPACK ``?gesv`` (numpy) instead of
#: reusing its LU with ``?getrs``/``?trsm`` (scipy): OpenBLAS hands those two to its thread
#: pool whatever the size, and the woken thread then spins for milliseconds of CPU after a
#: solve of a few microseconds (``?gesv`` and ``?getrf`` stay on one thread below 10⁴ entries)
SMALL_SOLVE_N = 64

#: up to this many real numbers a norm is taken by ``math.hypot`` (a few microseconds)
_HYPOT_MAX = 2048

#: inside this range the sum of squares of a norm neither overflows nor loses the small entries
_PLAIN_NORM_RANGE = (1e-140, 1e140)


def safe_norm(x: Any) -> float:
    """2-norm of a vector (Frobenius of a matrix or of sparse data) without overflow or underflow.

    A plain sum of squares overflows above about 1e154 (a ``RuntimeWarning``, an
    error under ``-W error``) and below about 1e-154 the squares vanish, so a
    matrix of tiny entries would get the norm 0.  The plain norm is used when
    its value is safely inside the range; otherwise the data are scaled by
    their largest magnitude first.  O(size).

    The sum of squares is ``numpy.einsum``'s loop, not ``numpy.dot`` (what
    ``numpy.linalg.norm`` calls): ``dot`` hands a long vector to the BLAS
    thread pool, and waking it costs more than the sum — 8 ms against 1 ms for
    a million complex entries on a loaded 2-core machine — and leaves numpy's
    pool spinning beside scipy's during the LU that follows (see :func:`matmul`).
    """
    data = np.asarray(x if type(x) is np.ndarray else x.data if sp.issparse(x) else x)
    data = data.reshape(-1)
    if data.size == 0:
        return 0.0
    kind = data.dtype.kind
    if kind == "c":
        # the norm of the real and imaginary parts (a real view, interleaved): real division
        # by a subnormal peak cannot overflow, complex division (through 1/peak) does (found
        # by fuzzing the service with margin = 5e-324)
        data = np.ascontiguousarray(data).view(f"f{data.itemsize // 2}")
    if data.dtype != np.float64:
        data = data.astype(np.float64)
    if data.size <= _HYPOT_MAX:
        # math.hypot scales internally and sums with compensation (correctly rounded in all
        # but rare cases): no overflow or underflow, no error-state switching, and exact zeros
        # leave it unchanged, so a matrix and its stored nonzeros get the same norm
        try:
            value = math.hypot(*data.tolist())
        except OverflowError:  # the norm itself is beyond double precision
            return math.inf
        if math.isfinite(value):
            return value
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        plain = math.sqrt(_sum_of_squares(data))
    lo, hi = _PLAIN_NORM_RANGE
    if lo < plain < hi:
        return plain
    peak = float(np.max(np.abs(data)))
    if peak == 0.0 or not np.isfinite(peak):
        return peak
    with np.errstate(under="ignore"):
        scaled = math.sqrt(_sum_of_squares(data / peak))
    with np.errstate(over="ignore"):
        return peak * scaled


def _sum_of_squares(data: np.ndarray) -> float:
    """``Σ xᵢ²`` of a real 1-D array by ``einsum``'s loop (no BLAS thread; inf or NaN as is)."""
    return float(np.einsum("i,i->", data, data))


def _csr_layout() -> frozenset[str] | None:
    """The attributes a ``csr_array`` built from ``(data, indices, indptr)`` holds, if plain."""
    probe = sp.csr_array(
        (np.ones(1), np.zeros(1, dtype=np.int32), np.array([0, 1], dtype=np.int32)), shape=(1, 1)
    )
    keys = frozenset(vars(probe))
    return keys if keys == {"_shape", "maxprint", "indices", "indptr", "data"} else None


#: scipy's csr_array layout when it is the one :func:`csr_from_parts` fills in (else None)
_CSR_LAYOUT = _csr_layout()
_MAXPRINT = sp.csr_array((1, 1)).maxprint


def csr_from_parts(
    data: np.ndarray, indices: np.ndarray, indptr: np.ndarray, shape: tuple[int, int]
) -> sp.csr_array:
    """A ``csr_array`` of index arrays the caller built canonical (sorted, no duplicates).

    ``scipy.sparse.csr_array((data, indices, indptr))`` re-checks and may
    convert the index arrays — tens of microseconds, a tenth of a five-agent
    design.  Here they are int32 and trusted; when this scipy's ``csr_array``
    holds other attributes than the five filled in (checked once at import),
    the constructor is used instead.
    """
    if max(shape) >= 2**31 - 1 or np.size(indices) >= 2**31 - 1:  # int64 indices needed
        return sp.csr_array((data, indices, indptr), shape=shape)
    indices = np.ascontiguousarray(indices, dtype=np.int32)
    indptr = np.ascontiguousarray(indptr, dtype=np.int32)
    if _CSR_LAYOUT is None:
        return sp.csr_array((data, indices, indptr), shape=shape)
    out = sp.csr_array.__new__(sp.csr_array)
    out._shape = (int(shape[0]), int(shape[1]))
    out.maxprint = _MAXPRINT
    out.indices, out.indptr, out.data = indices, indptr, np.ascontiguousarray(data)
    return out


def power_of_two_scale(x: np.ndarray) -> float:
    """A power of two close to ``max |x|`` (1 for a zero vector), at most 2¹⁰²³.

    Dividing by it is exact (no rounding) for every entry that stays a normal
    number, so quantities that depend only on ratios of entries — the closed
    forms of docs/theory.md §4, relative residuals — are unchanged, while products and
    squares stay far from overflow and underflow.
    """
    peak = float(np.abs(x).max()) if np.size(x) else 0.0
    if peak == 0.0 or not math.isfinite(peak):
        return 1.0
    # 2^e ≥ peak with e ≤ 1023: a peak ≥ 2¹⁰²³ would need 2¹⁰²⁴, which overflows; with
    # 2¹⁰²³ the scaled entries are below 2 in magnitude, as good for products and squares
    # (math's frexp and ldexp on one float: numpy's, without the scalar round trips)
    return math.ldexp(1.0, min(math.frexp(peak)[1], 1023))


def input_qr(B: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Column-pivoted economic QR of ``B`` (``B[:, perm] = Q R``), or None when ``Ker B ≠ 0``.

    The one rank test for an input matrix (assign and optimize): with column
    pivoting ``|R[k, k]|`` decreases, and ``B`` has dependent columns when the
    last is at most ``max(n, m)·ε·|R[0, 0]|``.  Returns ``(Q, R, inv_perm)``:
    ``B⁺ X = solve_triangular(R, Qᴴ X)[inv_perm]``.  O(n m²).
    """
    n, m = B.shape
    Q, R, perm = sla.qr(B, mode="economic", pivoting=True)
    rdiag = np.abs(np.diag(R))
    if rdiag.size == 0 or rdiag[-1] <= max(n, m) * np.finfo(float).eps * rdiag[0]:
        return None
    return Q, R, np.argsort(perm)


def condition_estimate(lu: np.ndarray, norm_1: float) -> float:
    """1-norm condition number of ``V`` from its LU factors (LAPACK ``?gecon``, O(n²))."""
    gecon = sla.lapack.zgecon if np.iscomplexobj(lu) else sla.lapack.dgecon
    rcond, info = gecon(lu, norm_1, norm="1")
    if info != 0 or not np.isfinite(rcond) or rcond <= 0.0:
        return float("inf")
    return float(1.0 / rcond)


#: LAPACK ?getrf for the two dtypes of eigenvector matrices (get_lapack_funcs inspects
#: the array on every call)
_GETRF = {"d": sla.lapack.dgetrf, "D": sla.lapack.zgetrf}


def factor_eigenvectors(
    V: np.ndarray, norm_1: float | None = None
) -> tuple[tuple[np.ndarray, np.ndarray], float]:
    """LU-factor the eigenvector matrix and estimate its condition number.

    ``norm_1`` is ``‖V‖₁`` when the caller has it (the largest column sum of
    ``|V|``); otherwise it is computed here.

    Raises
    ------
    IllConditionedError
        When ``V`` is singular or its condition estimate exceeds 1e12.
    """
    # LAPACK ?getrf as scipy.linalg.lu_factor calls it, without its wrapper's checks and
    # warning (a singular V, info > 0, gets its own error below, with advice)
    getrf = _GETRF.get(V.dtype.char)
    if getrf is None:
        (getrf,) = sla.get_lapack_funcs(("getrf",), (V,))
    lu, piv, _ = getrf(V, overwrite_a=False)
    if norm_1 is None:  # ‖V‖₁ as np.linalg.norm(V, 1) computes it (the largest column sum of |V|)
        norm_1 = float(np.abs(V).sum(axis=0).max(initial=0.0))
    cond = condition_estimate(lu, norm_1)
    if not cond <= MAX_CONDITION:
        shown = "∞ (singular)" if not np.isfinite(cond) else f"{cond:.3g}"
        raise IllConditionedError(
            f"the eigenvector matrix is singular or ill-conditioned (cond ≈ {shown} > 1e12); "
            "choose eigenvectors that are further from linearly dependent.",
            condition=cond,
        )
    return (lu, piv), cond


def divide_exactly(x: np.ndarray, scale: float) -> np.ndarray:
    """``x / scale`` for a power of two ``scale``, real and imaginary parts separately.

    numpy divides a complex array by a scalar with complex division, whose
    intermediate ``1/scale`` overflows for a subnormal ``scale``; dividing the
    parts is exact and never overflows when ``scale`` comes from
    :func:`power_of_two_scale`.
    """
    if type(x) is not np.ndarray:
        x = np.asarray(x)
    if x.dtype.kind != "c":
        return np.asarray(x, dtype=np.float64) / scale
    out = np.empty(x.shape, dtype=np.complex128)
    out.real = x.real / scale
    out.imag = x.imag / scale
    return out


def column_scales(
    V: np.ndarray, block_sizes: np.ndarray | None = None, *, magnitudes: np.ndarray | None = None
) -> np.ndarray:
    """Powers of two ``d`` that bring every column of ``V`` to a largest magnitude in [½, 1).

    Eigenvectors are defined up to scale, and ``F = W V⁻¹`` does not change when
    ``V`` and ``W`` have their columns scaled alike; neither does
    ``M = V J V⁻¹`` as long as the scale is constant inside each Jordan block
    (then ``D J D⁻¹ = J``).  So cond(V) and the residuals are computed on
    ``V · diag(d)`` — a column formed by a formation vector of size 1e150 next
    to unit vectors is no reason to call ``V`` ill-conditioned (van der Sluis:
    equilibrated columns give a condition number within √n of the best
    column scaling).  Scaling by powers of two is exact.  O(n²).

    Parameters
    ----------
    V : (n, n) ndarray
    block_sizes : (r,) ndarray of int, optional
        Jordan block sizes; one scale per block (its largest column decides).
    magnitudes : (n, n) ndarray, optional
        ``|V|`` when the caller has it (not computed again).
    """
    if magnitudes is None:
        magnitudes = np.abs(V)
    peaks = magnitudes.max(axis=0) if V.size else np.zeros(0)
    if block_sizes is not None and np.any(np.asarray(block_sizes) > 1):
        sizes = np.asarray(block_sizes, dtype=np.int64)
        starts = np.concatenate(([0], np.cumsum(sizes)[:-1]))
        peaks = np.repeat(np.maximum.reduceat(peaks, starts), sizes)
    exponents = np.frexp(np.where(peaks > 0, peaks, 1.0))[1]
    # 2^±1020 stays a normal number; subnormal columns are only partly rescaled
    return np.ldexp(1.0, -np.minimum(np.maximum(exponents, -1020), 1020).astype(np.int64))


def solve(
    matrix: np.ndarray,
    rhs: np.ndarray,
    factors: tuple[np.ndarray, np.ndarray] | None = None,
    *,
    trans: bool = False,
    overwrite_rhs: bool = False,
) -> np.ndarray:
    """``matrix⁻¹ rhs`` (``matrix⁻ᵀ rhs`` with ``trans``), reusing ``factors`` for large n.

    ``factors`` is the ``(lu, piv)`` pair of ``matrix`` (from
    :func:`factor_eigenvectors`).  Up to :data:`SMALL_SOLVE_N` the system is solved
    by ``numpy.linalg.solve`` (one ``?gesv``: the same partial-pivoting LU, done
    again) — cheaper than waking OpenBLAS's threads for ``?getrs``; above, by
    ``scipy.linalg.lu_solve`` on the given factors.  The matrix must be
    non-singular (callers have checked its condition).  ``overwrite_rhs`` lets
    the large-n solve write the solution over ``rhs`` (when it is a
    Fortran-ordered array of the right type), saving a copy of it.

    Notes
    -----
    O(n³) below the threshold (a few microseconds there), O(n² k) above.
    """
    if factors is None or matrix.shape[0] <= SMALL_SOLVE_N:
        return np.linalg.solve(matrix.T if trans else matrix, rhs)
    return sla.lu_solve(
        factors, rhs, trans=1 if trans else 0, overwrite_b=overwrite_rhs, check_finite=False
    )


#: from this many multiply-adds (about a 64³ product) :func:`matmul` calls scipy's BLAS
_SCIPY_GEMM_MIN = 1 << 18


def matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` of 2-D arrays, on scipy's BLAS when large, a real ``a`` times a complex ``b`` real.

    numpy and scipy each bundle an OpenBLAS with its own thread pool, and a pool's
    threads spin for a while after each call: a numpy product next to scipy's LU
    and triangular solves makes the two pools fight for the cores (on a loaded
    2-core machine the pair ran about twice as slow as either alone).  Large
    products go to scipy's BLAS, the pool of :func:`factor_eigenvectors` and
    :func:`solve`; below about a 64³ product OpenBLAS uses one thread and numpy's
    lighter ``a @ b`` is kept (the same numbers as before this helper).  Above,
    for a real ``a`` and a complex ``b`` (numpy would cast ``a`` to complex: a
    copy and four real products per complex one) ``b`` is viewed as real (real
    and imaginary parts interleaved) and multiplied by ``a`` in one real product,
    half the work.  Large products that overflow give inf, without a warning.
    """
    if a.shape[0] * a.shape[1] * b.shape[1] < _SCIPY_GEMM_MIN:
        return a @ b
    a_complex, b_complex = np.iscomplexobj(a), np.iscomplexobj(b)
    # C-ordered operands are the transposes of Fortran-ordered ones: C = a b as Cᵀ = bᵀ aᵀ,
    # no copy of either (the result comes back Fortran-ordered, i.e. C-ordered C)
    if not a_complex and b_complex:
        bf = np.ascontiguousarray(b, dtype=np.complex128).view(np.float64)
        out = sla.blas.dgemm(1.0, bf.T, np.ascontiguousarray(a, dtype=np.float64).T).T
        return np.ascontiguousarray(out).view(np.complex128)
    complex_ = a_complex or b_complex
    gemm = sla.blas.zgemm if complex_ else sla.blas.dgemm
    dtype = np.dtype(np.complex128 if complex_ else np.float64)
    a_t = np.ascontiguousarray(a, dtype=dtype).T
    return gemm(1.0, np.ascontiguousarray(b, dtype=dtype).T, a_t).T


def solve_triangular(R: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``R⁻¹ rhs`` for an upper triangular, non-singular ``R`` (see :func:`solve` on threads).

    Up to :data:`SMALL_SOLVE_N` by ``?gesv``, whose partial pivoting keeps the
    diagonal of an exactly triangular ``R`` (the entries below it are zeros), so
    it is back substitution; above, ``scipy.linalg.solve_triangular``.
    """
    if R.shape[0] <= SMALL_SOLVE_N:
        return np.linalg.solve(R, rhs)
    return sla.solve_triangular(R, rhs, check_finite=False)
