"""Eliminating linear equality constraints block by block (docs/theory.md §6).

:func:`choose_eigenvalues` keeps every requested zero exactly by restricting
the eigenvalues to the affine family ``{z : R z = rhs}`` = ``{z0 + N y}``, with
``N`` an orthonormal basis of ``Ker R`` and ``z0`` the minimum-norm solution.
One dense SVD of ``R`` does that in O(rows · cols²) — at n = 2000 with 3n zeros
(6n real rows) about 30 s.  But a requested zero ``(j → i)`` only involves
the eigenvalues ``k`` with ``V[i, k] ≠ 0`` and ``(V⁻¹)[k, j] ≠ 0`` (Theorem 2),
so for the sparse eigenvectors the paper works with ``R`` is sparse and, after
permuting rows and columns, block diagonal: the connected components of the
bipartite graph (constraint ↔ variable it touches).  For a block diagonal
matrix, the SVD is the union of the blocks' SVDs: the null space is the direct
sum of the blocks' null spaces (plus every variable no constraint touches), the
minimum-norm solution is the blocks' minimum-norm solutions side by side, and
the singular values are the blocks' — so the rank threshold (relative to the
largest singular value overall) is exactly the dense one.  The result is the
same affine family as the dense SVD's, computed in O(Σ blocks³); a dense ``R``
is one block, the dense SVD itself.

:func:`dense_elimination` is that dense SVD (the reference in the tests).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

__all__ = ["eliminate", "dense_elimination", "RANK_THRESHOLD", "CONSISTENCY"]

#: singular values at or below this times ``max(1, σ_max)`` count as zero
RANK_THRESHOLD = 1e-10
#: ``R z0 = rhs`` must hold to this relative accuracy, else the constraints are inconsistent
CONSISTENCY = 1e-9


def dense_elimination(R: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """``(N, z0)`` from one dense SVD of ``R``, or None when ``R z = rhs`` has no solution."""
    R = np.asarray(R, dtype=np.float64)
    q = R.shape[1]
    U, s, Vt = np.linalg.svd(R, full_matrices=R.shape[0] < R.shape[1])
    thr = RANK_THRESHOLD * max(1.0, float(s[0]) if s.size else 0.0)
    r = int(np.count_nonzero(s > thr))
    z0 = Vt[:r].T @ ((U[:, :r].T @ rhs) / s[:r]) if r else np.zeros(q)
    if np.linalg.norm(R @ z0 - rhs) > CONSISTENCY * max(1.0, float(np.linalg.norm(rhs))):
        return None
    return Vt[r:].T, z0


def eliminate(R: Any, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """``(N, z0)`` with ``{z : R z = rhs} = {z0 + N y}``, block by block; None if inconsistent.

    Parameters
    ----------
    R : (p, q) ndarray or scipy sparse matrix
        Real constraint matrix; its exact zeros define the blocks.
    rhs : (p,) ndarray
        Right-hand side.

    Returns
    -------
    (N, z0) or None
        ``N`` (q × (q − rank)) has orthonormal columns spanning ``Ker R`` (the
        columns of one block are contiguous; untouched variables get unit
        columns); ``z0`` is the minimum-norm solution.  The same family as
        :func:`dense_elimination` (the same rank threshold and consistency test).

    Notes
    -----
    One connected-components pass (O(nnz)) and one SVD per block.
    """
    R = sp.csr_array(R, dtype=np.float64)
    rhs = np.asarray(rhs, dtype=np.float64)
    p, q = R.shape
    if p == 0 or q == 0:
        return dense_elimination(R.toarray(), rhs)
    R.eliminate_zeros()
    # the bipartite graph rows ↔ columns: nodes 0..p−1 are rows, p..p+q−1 columns
    coo = R.tocoo()
    graph = sp.coo_array((np.ones(coo.nnz), (coo.row, coo.col + p)), shape=(p + q, p + q)).tocsr()
    count, label = connected_components(graph, directed=False)
    row_label, col_label = label[:p], label[p:]
    touched = np.bincount(row_label, minlength=count) > 0  # components with a constraint
    if touched.sum() <= 1 and np.all(touched[col_label]):
        return dense_elimination(R.toarray(), rhs)  # one block: the dense SVD itself
    row_order = np.argsort(row_label, kind="stable")
    col_order = np.argsort(col_label, kind="stable")
    row_bounds = np.searchsorted(row_label[row_order], np.arange(count + 1))
    col_bounds = np.searchsorted(col_label[col_order], np.arange(count + 1))
    Rp = R[row_order][:, col_order].tocsr()
    pieces: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    largest = 0.0
    for c in range(count):
        r0, r1 = int(row_bounds[c]), int(row_bounds[c + 1])
        c0, c1 = int(col_bounds[c]), int(col_bounds[c + 1])
        if r1 == r0 or c1 == c0:
            continue  # a free variable, or an empty constraint row (checked below)
        block = Rp[r0:r1, c0:c1].toarray()
        U, s, Vt = np.linalg.svd(block, full_matrices=block.shape[0] < block.shape[1])
        pieces.append((col_order[c0:c1], U, s, Vt, rhs[row_order[r0:r1]]))
        if s.size:
            largest = max(largest, float(s[0]))
    thr = RANK_THRESHOLD * max(1.0, largest)
    z0 = np.zeros(q)
    basis: list[tuple[np.ndarray, np.ndarray]] = []
    for cols, U, s, Vt, b in pieces:
        r = int(np.count_nonzero(s > thr))
        if r:
            z0[cols] = Vt[:r].T @ ((U[:, :r].T @ b) / s[:r])
        if r < cols.size:
            basis.append((cols, Vt[r:].T))
    if np.linalg.norm(R @ z0 - rhs) > CONSISTENCY * max(1.0, float(np.linalg.norm(rhs))):
        return None
    free = col_order[col_bounds[np.flatnonzero(~touched)]]  # one column per free component
    width = sum(v.shape[1] for _, v in basis) + len(free)
    N = np.zeros((q, width))
    at = 0
    for cols, v in basis:
        N[cols, at : at + v.shape[1]] = v
        at += v.shape[1]
    for k in free:
        N[k, at] = 1.0
        at += 1
    return N, z0
