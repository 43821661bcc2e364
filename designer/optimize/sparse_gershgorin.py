"""The sparse scaled-Gershgorin model of Problem 1 (docs/theory.md §5, §6).

For agents with their own scalar inputs (``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``) the closed
loop is ``M = diag(a) + diag(b) F``.  With the root's row of ``M`` zero and the
root first, ``M = [[0, 0], [m, G]]``, so ``spec(M) = {0} ∪ spec(G)`` with
``G = M[followers, followers]`` (the paper's Proposition 1 then needs only
``M f = 0`` and ``G`` Hurwitz).  For any positive scaling ``d``, Gershgorin's
theorem on ``D⁻¹ G D`` puts every eigenvalue of ``G`` in ``Re λ ≤ −rate`` when,
for every follower ``i``,

    Re Mᵢᵢ + Σ_{j ≠ i, j ≠ root} |Mᵢⱼ| dⱼ / dᵢ ≤ −rate.

The model's unknowns are the allowed entries of ``M`` and its diagonal, with
``M f = 0`` eliminated in every row (one pivot entry per row, the diagonal
when ``|fᵢ|`` is large enough): the formation condition holds to rounding for
*any* numbers the solver returns.  One cone per allowed in-edge (an absolute
value when the data are real), one linear row per agent: O(edges + n)
variables, constraints and memory; every matrix is ``scipy.sparse``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import InfeasibleDesignError

__all__ = [
    "SparseEntries",
    "ScalingState",
    "depth_scaling",
    "perron_scaling",
    "disc_rates",
    "KAPPA",
]

#: ratio of the scale factors of consecutive breadth-first depths
KAPPA = 2.0
#: the largest κ^depth of the start scaling, in powers of two (deeper trees get a smaller κ)
MAX_LOG2_SPREAD = 600.0


@dataclass(frozen=True)
class ScalingState:
    """The certificate's coordinates: the root and the positive scaling ``d``."""

    root: int
    scale: np.ndarray
    how: str


def depth_scaling(f: np.ndarray, depth: np.ndarray, root: int = -1) -> ScalingState:
    """``dᵢ = |fᵢ| κ^{depth(i)}`` (``|fᵢ|`` floored at 1e-3 max |f| so that d > 0).

    κ is :data:`KAPPA`, lowered for trees deeper than ``MAX_LOG2_SPREAD`` levels
    so that ``κ^depth`` stays at most ``2^MAX_LOG2_SPREAD`` (no overflow; the
    scale's spread is also the design's non-normality).
    """
    fabs = np.abs(np.asarray(f))
    floor = 1e-3 * float(fabs.max()) if fabs.size else 1.0
    depth = np.asarray(depth, dtype=np.float64)
    deepest = float(depth.max(initial=0.0))
    kappa = min(KAPPA, 2.0 ** (MAX_LOG2_SPREAD / deepest)) if deepest > 0 else KAPPA
    d = np.maximum(fabs, floor) * kappa**depth
    return ScalingState(root=int(root), scale=d, how=f"|f| κ^depth, κ = {kappa:.6g}")


def _follower_block(M: sp.csr_array, root: int) -> tuple[np.ndarray, sp.csr_array]:
    n = M.shape[0]
    keep = np.flatnonzero(np.arange(n) != root)
    return keep, sp.csr_array(M[keep][:, keep])


def disc_rates(M: Any, root: int, scale: np.ndarray) -> np.ndarray:
    """Per follower: ``−(Re Mᵢᵢ + Σ_{j≠i,root} |Mᵢⱼ| dⱼ/dᵢ)`` in floating point (no bound)."""
    M = sp.csr_array(M)
    keep, G = _follower_block(M, root)
    d = scale[keep]
    C = sp.coo_array(G)
    off = C.row != C.col
    radius = np.zeros(keep.size)
    np.add.at(radius, C.row[off], np.abs(C.data[off]) * d[C.col[off]])
    return np.asarray(-(G.diagonal().real + radius / d))


def comparison_matrix(M: Any, root: int) -> tuple[np.ndarray, sp.csc_array]:
    """The followers' comparison matrix: ``Cᵢᵢ = Re Mᵢᵢ``, ``Cᵢⱼ = |Mᵢⱼ|`` (Metzler)."""
    keep, G = _follower_block(sp.csr_array(M), root)
    C = sp.coo_array(G)
    data = np.where(C.row == C.col, C.data.real, np.abs(C.data))
    return keep, sp.csc_array((data, (C.row, C.col)), shape=G.shape)


def perron_scaling(M: Any, root: int, previous: np.ndarray, iterations: int = 30) -> ScalingState:
    """The best diagonal scaling for fixed ``M`` (the "LP in D" of docs/theory.md §5).

    ``Σⱼ Cᵢⱼ dⱼ ≤ −rate dᵢ`` for every row is largest at the Perron vector of
    the comparison matrix ``C`` (Perron–Frobenius: ``C`` is Metzler).  It is
    found by inverse iteration on ``−(C + sI)``, a nonsingular M-matrix for
    ``s`` below the certified rate, whose inverse is entrywise nonnegative:
    the iterates stay positive and converge to the Perron vector.  One sparse
    LU, then ``iterations`` triangular solves.  When ``C + sI`` is not
    Hurwitz-safe (``previous`` certifies nothing) the previous scaling is kept.
    """
    keep, C = comparison_matrix(M, root)
    d_prev = np.asarray(previous, dtype=np.float64)
    rate = float(disc_rates(M, root, d_prev).min(initial=np.inf))
    if not np.isfinite(rate) or rate <= 0:
        return ScalingState(root, d_prev, "previous (nothing certified to re-centre on)")
    s = 0.5 * rate
    try:
        lu = spla.splu(sp.csc_array(-(C + s * sp.identity(C.shape[0], format="csc"))))
    except RuntimeError:
        return ScalingState(root, d_prev, "previous (singular comparison matrix)")
    v = d_prev[keep] / float(np.max(d_prev[keep]))
    for _ in range(iterations):
        w = lu.solve(v)
        if not np.all(np.isfinite(w)) or not np.all(w > 0):
            return ScalingState(root, d_prev, "previous (inverse iteration left the cone)")
        v = w / float(w.max())
    d = d_prev.copy()
    d[keep] = v
    if root >= 0:
        d[root] = 1.0  # the root's column is not in G: its scale never enters a disc
    return ScalingState(root, d, "Perron vector of the previous answer's comparison matrix")


@dataclass(frozen=True)
class SparseEntries:
    """The model's entries of ``M`` (variable rows only) with ``M f = 0`` eliminated.

    ``rows, cols`` list the entries (sorted by row); ``vec M_entries = T z``
    with ``z`` the independent unknowns (complex when ``complex_model``; then
    the real unknowns are ``x = [Re z; Im z]``).  ``diag[i]`` is the entry of
    ``Mᵢᵢ`` (−1 for rows outside the model).
    """

    n: int
    rows: np.ndarray
    cols: np.ndarray
    T: sp.csr_array
    diag: np.ndarray
    complex_model: bool

    @property
    def unknowns(self) -> int:
        return int(self.T.shape[1] * (2 if self.complex_model else 1))

    @classmethod
    def build(
        cls,
        n: int,
        variable_rows: np.ndarray,
        sources: np.ndarray,
        targets: np.ndarray,
        f: np.ndarray,
        *,
        complex_model: bool,
    ) -> SparseEntries:
        """Entries: the diagonal of every variable row and its allowed in-edges.

        Raises
        ------
        InfeasibleDesignError
            A variable row whose only entry is its diagonal with ``fᵢ ≠ 0``
            (then ``Mᵢᵢ = 0``: no edge into that agent, nothing to certify).
        """
        variable = np.zeros(n, dtype=bool)
        variable[variable_rows] = True
        keep = variable[targets] & (sources != targets)
        rows = np.concatenate([targets[keep], np.flatnonzero(variable)])
        cols = np.concatenate([sources[keep], np.flatnonzero(variable)])
        order = np.lexsort((cols, rows))
        rows, cols = rows[order], cols[order]
        distinct = np.ones(rows.size, dtype=bool)
        distinct[1:] = (rows[1:] != rows[:-1]) | (cols[1:] != cols[:-1])
        rows, cols = rows[distinct].astype(np.int64), cols[distinct].astype(np.int64)
        count = rows.size
        fabs = np.abs(f)
        thr = 1e-12 * float(fabs.max())
        # the pivot of each row: the largest |f_j|, the diagonal when |f_i| is at least half of it
        weight = fabs[cols] * np.where(rows == cols, 2.0, 1.0)
        by_weight = np.lexsort((-weight, rows))
        first = np.ones(count, dtype=bool)
        first[1:] = rows[by_weight][1:] != rows[by_weight][:-1]
        pivots = by_weight[first]
        pivots = pivots[fabs[cols[pivots]] > thr]
        is_pivot = np.zeros(count, dtype=bool)
        is_pivot[pivots] = True
        row_pivot = np.full(n, -1, dtype=np.int64)
        row_pivot[rows[pivots]] = pivots
        lonely = np.flatnonzero(np.bincount(rows, minlength=n)[rows[pivots]] == 1)
        if lonely.size:
            nodes = rows[pivots[lonely]].tolist()
            raise InfeasibleDesignError(
                f"agent(s) {nodes[:20]} have no allowed in-edge: with M f = 0 their diagonal "
                "is 0, so no certificate can hold. Allow an edge into them.",
                status="infeasible",
                nodes=nodes,
            )
        independent = np.flatnonzero(~is_pivot)
        k = independent.size
        variable_of = np.full(count, -1, dtype=np.int64)
        variable_of[independent] = np.arange(k)
        with_pivot = independent[row_pivot[rows[independent]] >= 0]
        p = row_pivot[rows[with_pivot]]
        dtype = np.complex128 if complex_model else np.float64
        fm = f.astype(dtype) if complex_model else f.real.astype(np.float64)
        data = np.concatenate([np.ones(k, dtype=dtype), -fm[cols[with_pivot]] / fm[cols[p]]])
        T = sp.csr_array(
            (
                data,
                (
                    np.concatenate([independent, p]),
                    np.concatenate([np.arange(k), variable_of[with_pivot]]),
                ),
            ),
            shape=(count, k),
        )
        diag = np.full(n, -1, dtype=np.int64)
        on_diag = np.flatnonzero(rows == cols)
        diag[rows[on_diag]] = on_diag
        return cls(n=n, rows=rows, cols=cols, T=T, diag=diag, complex_model=complex_model)

    def real_maps(self) -> tuple[sp.csr_array, sp.csr_array | None]:
        """``Re M_e`` and ``Im M_e`` as sparse maps of the real unknowns ``x``."""
        if not self.complex_model:
            return sp.csr_array(self.T.real), None
        Tr, Ti = sp.csr_array(self.T.real), sp.csr_array(self.T.imag)
        return (
            sp.csr_array(sp.hstack([Tr, -Ti])),
            sp.csr_array(sp.hstack([Ti, Tr])),
        )

    def values(self, x: np.ndarray) -> np.ndarray:
        """The entries ``M_e`` for real unknowns ``x``."""
        x = np.asarray(x, dtype=np.float64)
        if self.complex_model:
            k = self.T.shape[1]
            return np.asarray(self.T @ (x[:k] + 1j * x[k:]))
        return np.asarray(self.T @ x)

    def unknowns_of(self, M: sp.csr_array) -> np.ndarray:
        """The unknowns ``x`` of a closed loop that fits the pattern (its independent entries)."""
        vals = np.asarray(sp.csr_array(M)[self.rows, self.cols]).ravel()
        # independent entries are the columns of T with a single unit coefficient in their row
        C = sp.coo_array(self.T)
        unit = C.data == 1
        z = np.zeros(self.T.shape[1], dtype=vals.dtype)
        z[C.col[unit]] = vals[C.row[unit]]
        if self.complex_model:
            return np.concatenate([z.real, z.imag])
        return np.asarray(z.real, dtype=np.float64)
