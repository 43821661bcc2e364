"""Jordan structure helpers: the columns of ``V J`` without forming ``J``.

Columns are grouped consecutively by block (docs/theory.md §2).  Inside a block the
first column is the eigenvector and the others are generalized eigenvectors in
the standard convention ``(M - λI) v_j = v_{j-1}`` (docs/theory.md §10, erratum 2), so
``J`` has the eigenvalues on its diagonal and ones on the superdiagonal inside
each block.
"""

from __future__ import annotations

import numpy as np

__all__ = ["chain_mask", "times_jordan", "jordan_matrix", "perturbation_bound"]


def chain_mask(block_sizes: np.ndarray) -> np.ndarray:
    """Boolean mask of the columns that are *not* the first of their block."""
    n = int(block_sizes.sum())
    mask = np.ones(n, dtype=bool)
    starts = np.concatenate(([0], np.cumsum(block_sizes)[:-1]))
    mask[starts] = False
    return mask


def times_jordan(V: np.ndarray, eigenvalues: np.ndarray, block_sizes: np.ndarray) -> np.ndarray:
    """Return ``V @ J`` in O(n²): ``λ_k v_k`` plus ``v_{k-1}`` inside a chain."""
    VJ = V * eigenvalues[np.newaxis, :]
    mask = chain_mask(block_sizes)
    if mask.any():
        cols = np.flatnonzero(mask)
        VJ[:, cols] += V[:, cols - 1]
    return VJ


def jordan_matrix(eigenvalues: np.ndarray, block_sizes: np.ndarray) -> np.ndarray:
    """The dense Jordan matrix ``J`` (for small problems and tests)."""
    J = np.diag(eigenvalues.astype(np.complex128))
    mask = chain_mask(block_sizes)
    cols = np.flatnonzero(mask)
    J[cols - 1, cols] = 1.0
    return J


def perturbation_bound(theta: float, block: int) -> float:
    """Eigenvalue shift bound for ``J + G`` with ``‖G‖₂ ≤ θ`` and Jordan blocks ≤ ``block``.

    From ``δᵖ / (1 + δ)^{p−1} ≤ θ`` (the Bauer–Fike theorem for Jordan forms).
    """
    p = max(1, int(block))
    lift = 2.0 ** (p - 1) * theta
    return max(lift ** (1.0 / p), lift)
