"""The closed loop ``A + B F`` of a gain, accurate to its own scale (private).

``fl(A + B F)`` is accurate to ``γ (|A| + |B| |F|)`` entrywise (Higham, *Accuracy
and Stability of Numerical Algorithms*, §3.5).  When the gain cancels a large
``A`` (``|aᵢⱼ| ≫ |Mᵢⱼ|``) that rounding exceeds the closed loop itself: the
``A = diag(0, 1e16)`` assignment of eigenvalues ``0, −1`` rounds to a zero
closed loop.  Verification must therefore know the closed loop the returned
gain really produces.  This module computes it with error-free
transformations (Knuth's TwoSum, Dekker's TwoProduct) accumulated as in
Ogita, Rump & Oishi's ``Dot2`` (*Accurate sum and dot product*, SIAM J. Sci.
Comput. 26, 2005, Algorithm 5.3): the result is within
``u |A + B F| + γ²ₘ₊₁ (|A| + |B| |F|)`` of the exact sum, so relative to the
closed loop's own entries.  Cost: about twenty passes over ``n × n`` per input
column (one for a diagonal ``B``), so it is used only when the plain bound
says cancellation matters.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ROUNDING_UNIT", "accurate_closed_loop", "gamma", "ACCURATE_MAX_WORK"]

#: unit roundoff u = eps / 2 of double precision
ROUNDING_UNIT = 0.5 * float(np.finfo(float).eps)

#: the accurate closed loop is formed when n²·(inputs per entry) is at most this
#: (a few tenths of a second); above, the verification uses the rounding bound
ACCURATE_MAX_WORK = 1 << 22

_SPLITTER = float(2**27 + 1)
#: Dekker's split overflows above about 2^996: beyond this magnitude the accurate
#: sum is not attempted
_SPLIT_MAX = 2.0**990


def gamma(k: int) -> float:
    """Higham's ``γₖ = k u / (1 − k u)``."""
    ku = k * ROUNDING_UNIT
    return ku / (1.0 - ku)


def _two_sum(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s = a + b
    z = s - a
    return s, (a - (s - z)) + (b - z)


def _split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = _SPLITTER * a
    hi = c - (c - a)
    return hi, a - hi


def _two_product(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p = a * b
    a_hi, a_lo = _split(a)
    b_hi, b_lo = _split(b)
    return p, a_lo * b_lo - (((p - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)


def _accurate_sum(
    base: np.ndarray, products: list[tuple[np.ndarray, np.ndarray, float]]
) -> np.ndarray:
    """``base + Σ sign·x·y`` (broadcast, real) by Dot2: compensated sum and products."""
    s = np.array(base, dtype=np.float64)
    c = np.zeros_like(s)
    for x, y, sign in products:
        p, e = _two_product(x if sign > 0 else -x, y)
        s, q = _two_sum(s, p)
        c += q + e
    return s + c


def accurate_closed_loop(
    A: np.ndarray, B: np.ndarray, F: np.ndarray, *, diag_A: bool, diag_B: bool
) -> np.ndarray | None:
    """``A + B F`` to ``u |A + B F| + γ²ₘ₊₁ (|A| + |B| |F|)``; None when not attempted.

    ``diag_A`` / ``diag_B`` say that ``A`` / ``B`` (square) are diagonal: their
    diagonals are used directly.  None when the work would exceed
    ``ACCURATE_MAX_WORK`` or the magnitudes are too large for Dekker's split.
    """
    n = A.shape[0]
    m = B.shape[1]
    complex_ = np.iscomplexobj(A) or np.iscomplexobj(B) or np.iscomplexobj(F)
    per_entry = (1 if diag_B else m) * (2 if complex_ else 1)
    if n * n * per_entry > ACCURATE_MAX_WORK:
        return None
    peaks = [float(np.abs(X).max(initial=0.0)) for X in (A, B, F)]
    if max(peaks) > _SPLIT_MAX or peaks[1] * peaks[2] > _SPLIT_MAX:
        return None
    base = np.zeros((n, n), dtype=np.complex128 if complex_ else np.float64)
    if diag_A:
        base[np.diag_indices(n)] = np.diag(A)
    else:
        base += A
    if diag_B:
        columns = [(np.diag(B)[:, None], F)]
    else:
        columns = [(B[:, k : k + 1], F[k : k + 1, :]) for k in range(m)]
    if not complex_:
        return _accurate_sum(base, [(x, y, 1.0) for x, y in columns])
    real_terms: list[tuple[np.ndarray, np.ndarray, float]] = []
    imag_terms: list[tuple[np.ndarray, np.ndarray, float]] = []
    for x, y in columns:
        xr, xi = np.real(x), np.imag(x)
        yr, yi = np.real(y), np.imag(y)
        real_terms += [(xr, yr, 1.0), (xi, yi, -1.0)]
        imag_terms += [(xr, yi, 1.0), (xi, yr, 1.0)]
    return _accurate_sum(base.real, real_terms) + 1j * _accurate_sum(base.imag, imag_terms)
