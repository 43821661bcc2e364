"""The paper's own centralized procedure (Section II, steps (i)–(iii)), for benchmarks only.

Moore's construction, as the paper runs it for its Table (Matlab R2014b):

(i)   for each eigenvalue ``λ_i`` a basis ``N(λ_i) = [N₁; N₂]`` of
      ``Ker [λ_i I − A, B]`` — here ``scipy.linalg.null_space`` (an SVD, like
      Matlab's ``null``);
(ii)  ``k_i`` with ``N₁(λ_i) k_i = v_i`` and ``w_i = −N₂(λ_i) k_i``;
(iii) ``F = [w_1 … w_n] [v_1 … v_n]⁻¹`` (eq. (dis_real)).

One ``n × (n + m)`` SVD per eigenvalue makes it O(n⁴).  It takes dense
``A``, ``B`` exactly as the paper does — no use of their diagonal structure.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.linalg as sla


def moore_column(A: np.ndarray, B: np.ndarray, lam: complex, v: np.ndarray) -> np.ndarray:
    """Steps (i)–(ii) for one eigenvalue: ``w`` with ``(A − λI) v + B w = 0``."""
    n = A.shape[0]
    K = np.hstack([lam * np.eye(n) - A, B])
    if np.isrealobj(K) or not np.any(K.imag):
        K = K.real
    N = sla.null_space(K)
    N1, N2 = N[:n], N[n:]
    k = np.linalg.lstsq(N1, v, rcond=None)[0]
    # (λI − A) N₁ + B N₂ = 0, so with v = N₁ k: (A − λI) v = B N₂ k, i.e. w = −N₂ k
    return -N2 @ k


def moore_gain(A: np.ndarray, B: np.ndarray, eigenvalues: np.ndarray, V: np.ndarray) -> np.ndarray:
    """The paper's centralized gain ``F = W V⁻¹`` with one kernel per eigenvalue."""
    W = np.column_stack(
        [moore_column(A, B, complex(lam), V[:, i]) for i, lam in enumerate(eigenvalues)]
    )
    return np.linalg.solve(V.T, W.T).T


def moore_time(
    A: np.ndarray,
    B: np.ndarray,
    eigenvalues: np.ndarray,
    V: np.ndarray,
    *,
    budget: float = 60.0,
    sample: int = 6,
) -> tuple[float, bool, np.ndarray | None]:
    """Wall time of :func:`moore_gain`, or an estimate when it would exceed ``budget``.

    The first ``sample`` kernels are timed; when ``n`` kernels at that rate
    fit in ``budget`` seconds the whole procedure is run and timed, otherwise
    the time is extrapolated (every kernel is the same size of SVD, so the
    total is ``n`` times one kernel plus the final solve).

    Returns
    -------
    seconds : float
    estimated : bool
        True when the time is an extrapolation from ``sample`` kernels.
    gain : ndarray or None
        The gain when the full procedure ran.
    """
    n = A.shape[0]
    start = time.perf_counter()
    for i in range(min(sample, n)):
        moore_column(A, B, complex(eigenvalues[i]), V[:, i])
    per_kernel = (time.perf_counter() - start) / min(sample, n)
    if per_kernel * n > budget:
        start = time.perf_counter()
        np.linalg.solve(V.T, V.T)  # the final F = W V⁻¹ solve, same size
        return per_kernel * n + (time.perf_counter() - start), True, None
    start = time.perf_counter()
    F = moore_gain(A, B, eigenvalues, V)
    return time.perf_counter() - start, False, F
