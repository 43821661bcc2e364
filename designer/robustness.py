"""Link-failure robustness of a formation design, and sweeps of it over many designs.

A link ``j → i`` carries ``x_j`` to agent ``i``; when it fails, agent ``i``'s feedback on
``x_j`` is lost: the closed-loop entry ``M[i, j]`` falls back to the physical coupling
``A[i, j]`` (0 for diagonal agents; with a diagonal ``B`` this is exactly ``F[i, j] := 0``).
Agent ``i`` keeps the rest of its row, its own state included.

For every set of up to ``k`` failed links (or a random sample of them) the Problem 1
conditions of docs/theory.md §3 (the paper's Proposition 1) are recomputed on the perturbed
closed loop ``M'``:

``converges``
    0 is a simple eigenvalue of ``M'`` and every other eigenvalue has ``Re < 0``: the team
    still converges, to ``c r`` with ``r`` the new right null vector.  The new shape's
    distance from ``f`` is the sine of the angle between ``r`` and ``f``
    (``‖f − r (rᴴf)/(rᴴr)‖ / ‖f‖``: 0 when the shape is kept up to a complex scale, 1 when
    ``r ⟂ f``), and the margin is ``−max Re λ`` over the other eigenvalues.
``to_origin``
    no zero eigenvalue and every eigenvalue has ``Re < 0``: every agent goes to 0, the
    formation is lost.
``zero_not_simple``
    0 is a repeated eigenvalue (the graph lost its spanning tree): the limit depends on
    ``x(0)``.
``not_stable``
    an eigenvalue other than a simple 0 has ``Re ≥ 0``.

The spectrum is found block by block on the strongly connected components of ``M'``
(``M'`` is block triangular in their topological order, docs/theory.md §4), so a tree
design costs O(n) per failure set and only a design's dense components pay for a dense
eigen-solve.  The null vector is solved the same way, exactly: ``r`` is the null vector of
the zero eigenvalue's component ``C`` there, zero upstream, and ``M'_OO r_O = −M'_OC r_C``
(a non-singular block triangular solve) elsewhere; its residual ``‖M' r‖ / (‖M‖_F ‖r‖)`` is returned
with every result.

The failure sets are cut into chunks and evaluated with :func:`designer.parallel.run_tasks`
(serial, a process pool or a Dask cluster); ``progress(done, total)`` counts failure sets.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components
from threadpoolctl import threadpool_limits

from ._checks import as_tolerance
from ._compat import historical
from .design import FormationDesign
from .errors import InvalidInputError
from .graph import DEFAULT_TOL
from .parallel import TaskEngine, default_workers, run_tasks

__all__ = [
    "STATUSES",
    "LinkFailureStudy",
    "SweepRow",
    "link_failures",
    "failure_sets",
    "sweep",
]

#: outcome of one failure set, in the order of :attr:`LinkFailureStudy.status` codes
STATUSES = ("converges", "to_origin", "zero_not_simple", "not_stable")
CONVERGES, TO_ORIGIN, ZERO_NOT_SIMPLE, NOT_STABLE = range(4)

#: more failure sets than this need ``sample=`` (a random sample) instead of all of them
MAX_SETS = 200_000


@dataclass(frozen=True, eq=False)
class LinkFailureStudy:
    """What every failure set does to a design (see the module docstring).

    Attributes
    ----------
    n : int
        Number of agents.
    links : ndarray of int, shape (L, 2)
        The design's links as ``(source, target)`` rows (``M[target, source]`` carries feedback).
    sets : ndarray of int, shape (S, k)
        Each row a failure set: indices into ``links``, padded with −1 for smaller sets.
    status : ndarray of int8, shape (S,)
        Index into :data:`STATUSES`.
    distance : ndarray of float, shape (S,)
        The new limit's distance from ``f`` (converging sets; NaN otherwise).
    margin : ndarray of float, shape (S,)
        ``−max Re λ`` over the eigenvalues other than the simple 0 (all of them for
        ``to_origin``); negative when not stable.
    residual : ndarray of float, shape (S,)
        ``‖M' r‖ / (‖M‖_F ‖r‖)`` of the null vector (converging sets; NaN otherwise).
    nominal : dict
        The same figures for the design without failures (a check of the design itself).
    k : int
        Largest failure-set size studied.
    sampled : bool
        Whether ``sets`` is a random sample rather than every set.
    total_sets : int
        How many failure sets of size ≤ k there are.
    tol : float
        Relative zero tolerance used for eigenvalues and links.
    """

    n: int
    links: np.ndarray
    sets: np.ndarray
    status: np.ndarray
    distance: np.ndarray
    margin: np.ndarray
    residual: np.ndarray
    nominal: dict[str, Any]
    k: int
    sampled: bool
    total_sets: int
    tol: float
    notes: list[str] = field(default_factory=list)

    @property
    def sizes(self) -> np.ndarray:
        """Number of failed links of each set."""
        return (self.sets >= 0).sum(axis=1)

    def failed_links(self, index: int) -> list[tuple[int, int]]:
        """The ``(source, target)`` links failed in set ``index``."""
        row = self.sets[index]
        return [(int(self.links[e, 0]), int(self.links[e, 1])) for e in row[row >= 0]]

    def counts(self) -> dict[str, int]:
        """How many failure sets ended in each status."""
        return {
            name: int(np.count_nonzero(self.status == code)) for code, name in enumerate(STATUSES)
        }

    def summary(self) -> dict[str, Any]:
        """Counts, the converging fraction, and distance and margin statistics, per set size."""
        return {
            "sets": int(self.status.size),
            "total_sets": self.total_sets,
            "sampled": self.sampled,
            **_statistics(self.status, self.distance, self.margin),
            "by_size": {
                int(s): _statistics(
                    self.status[self.sizes == s],
                    self.distance[self.sizes == s],
                    self.margin[self.sizes == s],
                )
                for s in np.unique(self.sizes)
            },
            "max_residual": _nan_stat(np.nanmax, self.residual),
        }

    def worst(self, count: int = 10) -> list[dict[str, Any]]:
        """The ``count`` worst failure sets: not converging first, then farthest, then slowest."""
        not_converging = self.status != CONVERGES
        distance = np.where(np.isnan(self.distance), np.inf, self.distance)
        margin = np.where(np.isnan(self.margin), -np.inf, self.margin)
        order = np.lexsort((margin, -distance, ~not_converging))
        return [self.case(int(i)) for i in order[: max(0, int(count))]]

    def case(self, index: int) -> dict[str, Any]:
        """One failure set's result as a plain dict."""
        return {
            "index": index,
            "links": self.failed_links(index),
            "status": STATUSES[int(self.status[index])],
            "distance": _finite_or_none(self.distance[index]),
            "margin": _finite_or_none(self.margin[index]),
            "residual": _finite_or_none(self.residual[index]),
        }

    def same_as(self, other: LinkFailureStudy) -> bool:
        """Whether two studies found the same thing for the same sets (engine comparisons)."""
        return (
            np.array_equal(self.sets, other.sets)
            and np.array_equal(self.status, other.status)
            and all(
                np.array_equal(getattr(self, name), getattr(other, name), equal_nan=True)
                for name in ("distance", "margin", "residual")
            )
        )


def _finite_or_none(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def _nan_stat(stat: Callable[[np.ndarray], Any], values: np.ndarray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(stat(finite)) if finite.size else None


def _statistics(status: np.ndarray, distance: np.ndarray, margin: np.ndarray) -> dict[str, Any]:
    converging = status == CONVERGES
    return {
        "counts": {name: int(np.count_nonzero(status == c)) for c, name in enumerate(STATUSES)},
        "converging_fraction": float(converging.mean()) if status.size else None,
        "distance": {
            "max": _nan_stat(np.max, distance[converging]),
            "median": _nan_stat(np.median, distance[converging]),
            "mean": _nan_stat(np.mean, distance[converging]),
        },
        "margin": {
            "min": _nan_stat(np.min, margin[converging]),
            "median": _nan_stat(np.median, margin[converging]),
        },
    }


# -- the model: a closed loop, its links and what each one falls back to ----------------


@dataclass(frozen=True, eq=False)
class _Loop:
    """The closed loop in CSR form with, per link, its position in ``M.data`` and fallback.

    ``dense`` (small loops) holds what the fast path needs: the loop permuted to the
    topological order of its strongly connected components, in which it is block lower
    triangular — and stays so whatever links fail, since a failure only removes edges.
    """

    M: sp.csr_array
    f: np.ndarray
    positions: np.ndarray  # (L,) index into M.data of each link
    fallback: np.ndarray  # (L,) value of M[i, j] when the link fails (A[i, j])
    zero: float  # absolute zero threshold for eigenvalues
    tol: float
    dense: _Blocks | None = None


@dataclass(frozen=True, eq=False)
class _Blocks:
    """The nominal loop, permuted block lower triangular, and each block's eigenvalues."""

    P: np.ndarray  # (n, n) M[perm][:, perm]
    perm: np.ndarray  # permuted position -> agent
    f: np.ndarray  # f[perm]
    starts: np.ndarray  # (c + 1,) block boundaries in permuted positions
    block_of: np.ndarray  # (n,) block of each permuted position
    values: np.ndarray  # (n,) nominal eigenvalues, block by block
    rows: np.ndarray  # (L,) permuted row of each link
    cols: np.ndarray  # (L,) permuted column of each link
    delta: np.ndarray  # (L,) fallback − M entry of each link
    norm: float  # ‖M‖_F of the nominal loop
    #: every block one agent and the nominal zero simple at position ``z``: the rows after
    #: it solve ``L r_a = c`` with ``L = P[z+1:, z+1:]`` lower triangular, whose inverse is
    #: kept so that a failure set (a rank-k change of L and c) costs O(n k) by Woodbury
    z: int | None = None
    L_inv: np.ndarray | None = None
    y0: np.ndarray | None = None
    #: _classify of the nominal eigenvalues (kept while no failure is inside a block)
    nominal_class: tuple[int, float, np.ndarray] | None = None


#: up to this many agents the failure sets are evaluated on a dense copy of the permuted
#: loop (O(n²) per set, no sparse set-up cost); above it on sparse matrices
DENSE_N = 1500


def _blocks(
    M: sp.csr_array, f: np.ndarray, positions: np.ndarray, fallback: np.ndarray, zero: float
) -> _Blocks:
    import networkx as nx  # here: `import designer` does not load networkx (issue 18)

    n = M.shape[0]
    pattern = sp.csr_array((np.ones(M.nnz), M.indices, M.indptr), shape=M.shape)
    n_comp, labels = connected_components(pattern, directed=True, connection="strong")
    # condensation: an edge j -> i (M[i, j] != 0) puts j's block before i's
    rows = _rows_of(M)
    cross = labels[rows] != labels[M.indices]
    dag = nx.DiGraph()
    dag.add_nodes_from(range(n_comp))
    dag.add_edges_from(
        zip(labels[M.indices[cross]].tolist(), labels[rows[cross]].tolist(), strict=True)
    )
    rank = np.empty(n_comp, dtype=np.intp)
    rank[list(nx.lexicographical_topological_sort(dag))] = np.arange(n_comp)
    perm = np.lexsort((np.arange(n), rank[labels]))
    where = np.empty(n, dtype=np.intp)
    where[perm] = np.arange(n)
    P = M.toarray()[np.ix_(perm, perm)]
    block_of = rank[labels][perm]
    starts = np.searchsorted(block_of, np.arange(n_comp + 1))
    values = np.empty(n, dtype=complex)
    for b in range(n_comp):
        lo, hi = starts[b], starts[b + 1]
        values[lo:hi] = P[lo, lo] if hi - lo == 1 else sla.eigvals(P[lo:hi, lo:hi])
    z = L_inv = y0 = None
    zeros = np.flatnonzero(np.abs(values) <= zero)
    if n_comp == n and zeros.size == 1:
        z = int(zeros[0])
        L = P[z + 1 :, z + 1 :]
        L_inv = sla.solve_triangular(L, np.eye(n - z - 1, dtype=complex), lower=True)
        y0 = -(L_inv @ P[z + 1 :, z])
    return _Blocks(
        nominal_class=_classify(values, zero),
        z=z,
        L_inv=L_inv,
        y0=y0,
        P=P,
        perm=perm,
        f=f[perm],
        starts=starts,
        block_of=block_of,
        values=values,
        rows=where[rows[positions]],
        cols=where[M.indices[positions]],
        delta=fallback - M.data[positions],
        norm=float(np.linalg.norm(M.data)),
    )


def _loop(given: FormationDesign | Any, tol: float) -> _Loop:
    design, f, A = given, None, None
    if isinstance(given, tuple) and 2 <= len(given) <= 3:
        design, f, A = (*given, None)[:3]
    if isinstance(design, FormationDesign):
        if design.problem != "scalable":
            raise InvalidInputError(
                f"link_failures studies Problem 1 (scalable) designs; this one is "
                f"{design.problem!r}: its limit has more than one zero eigenvalue by design"
            )
        M_in, f_in = design.closed_loop, design.formation
        A_in: Any = None if design.agents.is_diagonal else design.agents.A
    else:
        if f is None:
            raise InvalidInputError("give f (the formation) with a closed loop, or a design")
        M_in, f_in, A_in = design, f, A
    M = sp.csr_array(M_in, dtype=complex)
    M.sum_duplicates()
    n = M.shape[0]
    if M.shape != (n, n) or n < 2:
        raise InvalidInputError(f"the closed loop must be square with n ≥ 2, got {M.shape}")
    fv = np.asarray(f_in, dtype=complex).reshape(-1)
    if fv.size != n or not np.all(np.isfinite(fv)) or not np.any(fv):
        raise InvalidInputError(f"f must be a finite nonzero vector of length {n}")
    if not np.all(np.isfinite(M.data)):
        raise InvalidInputError("the closed loop has non-finite entries")
    scale = max(1.0, float(np.abs(M.data).max()) if M.nnz else 0.0)
    rows = _rows_of(M)
    cols = M.indices
    if A_in is None:
        physical = np.zeros(M.nnz, dtype=complex)
    else:
        Ad = np.asarray(A_in.toarray() if sp.issparse(A_in) else A_in, dtype=complex)
        physical = Ad[rows, cols]
    feedback = np.abs(M.data - physical) > tol * scale
    links = np.flatnonzero((rows != cols) & feedback)
    order = np.lexsort((rows[links], cols[links]))  # by source, then target
    links = links[order]
    dense = _blocks(M, fv, links, physical[links], tol * scale) if n <= DENSE_N else None
    return _Loop(M, fv, links, physical[links], tol * scale, tol, dense)


def _classify(values: np.ndarray, zero: float) -> tuple[int, float, np.ndarray]:
    """(status or −1 for "converges, find r", margin, mask of the zero eigenvalues)."""
    is_zero = np.abs(values) <= zero
    rest = values[~is_zero]
    margin = float(-rest.real.max()) if rest.size else math.inf
    zeros = int(is_zero.sum())
    stable = margin > zero
    if zeros == 0:
        return (TO_ORIGIN if stable else NOT_STABLE), margin, is_zero
    if zeros > 1:
        return ZERO_NOT_SIMPLE, margin, is_zero
    if not stable:
        return NOT_STABLE, margin, is_zero
    return -1, margin, is_zero


def _shape_distance(f: np.ndarray, r: np.ndarray) -> float:
    """Sine of the angle between ``r`` and ``f``: ``‖f − r (rᴴf)/(rᴴr)‖ / ‖f‖``."""
    projected = r * (np.vdot(r, f) / np.vdot(r, r))
    return min(float(np.linalg.norm(f - projected) / np.linalg.norm(f)), 1.0)


def _evaluate_dense(loop: _Loop, blocks: _Blocks, failed: Sequence[int]) -> tuple:
    idx = np.asarray([e for e in failed if e >= 0], dtype=np.intp)
    rows, cols, delta = blocks.rows[idx], blocks.cols[idx], blocks.delta[idx]
    starts, P = blocks.starts, blocks.P
    values = blocks.values
    inside = blocks.block_of[rows] == blocks.block_of[cols]
    changed: dict[int, np.ndarray] = {}
    if inside.any():
        values = values.copy()
        for b in np.unique(blocks.block_of[rows[inside]]):
            lo, hi = starts[b], starts[b + 1]
            block = P[lo:hi, lo:hi].copy()
            mine = inside & (blocks.block_of[rows] == b)
            np.add.at(block, (rows[mine] - lo, cols[mine] - lo), delta[mine])
            changed[int(b)] = block
            values[lo:hi] = sla.eigvals(block, check_finite=False)
    if changed or blocks.nominal_class is None:
        status, margin, is_zero = _classify(values, loop.zero)
    else:
        status, margin, is_zero = blocks.nominal_class
    if status >= 0:
        return status, math.nan, margin, math.nan
    z = int(np.flatnonzero(is_zero)[0])
    b = int(blocks.block_of[z])
    lo, hi = int(starts[b]), int(starts[b + 1])
    n = P.shape[0]
    r = np.zeros(n, dtype=complex)
    if hi - lo == 1:
        r[lo] = 1.0
    else:
        block = changed.get(b, P[lo:hi, lo:hi])
        r[lo:hi] = sla.svd(block, check_finite=False)[2][-1].conj()
    residual: float | None = None
    if hi < n and blocks.z == lo:
        r[hi:] = _woodbury(blocks, rows, cols, delta)
        residual = _residual(loop, blocks, r, rows, cols, delta)
        if not (np.all(np.isfinite(r)) and residual <= WOODBURY_RESIDUAL):
            residual = None
    if hi < n and residual is None:
        # rows after the zero's block: M'_aa r_a = −M'_a,C r_C (block lower triangular)
        sub = P[hi:, lo:].copy()
        below = (rows >= hi) & (cols >= lo)
        np.add.at(sub, (rows[below] - hi, cols[below] - lo), delta[below])
        rhs = -(sub[:, : hi - lo] @ r[lo:hi])
        lower = sub[:, hi - lo :]
        if starts.size - 1 == n:  # every block one agent: triangular
            r[hi:] = sla.solve_triangular(lower, rhs, lower=True, check_finite=False)
        else:
            r[hi:] = sla.solve(lower, rhs, check_finite=False)
    if not np.all(np.isfinite(r)):  # pragma: no cover - M'_aa is non-singular here
        return NOT_STABLE, math.nan, margin, math.nan
    if residual is None:
        residual = _residual(loop, blocks, r, rows, cols, delta)
    return CONVERGES, _shape_distance(blocks.f, r), margin, residual


#: a Woodbury update whose residual is above this is redone by a direct solve
WOODBURY_RESIDUAL = 1e-12


def _woodbury(blocks: _Blocks, rows: np.ndarray, cols: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """``r_a`` after the failures, from the nominal ``L⁻¹`` (all blocks single agents)."""
    assert blocks.z is not None and blocks.L_inv is not None and blocks.y0 is not None
    h = blocks.z + 1
    L_inv = blocks.L_inv
    y = blocks.y0.copy()
    feed = (rows >= h) & (cols == blocks.z)  # c' = c − Σ δ e_row
    if feed.any():
        y -= L_inv[:, rows[feed] - h] @ delta[feed]
    inner = (rows >= h) & (cols >= h)  # L' = L + U Vᵀ
    if inner.any():
        ri, ci, di = rows[inner] - h, cols[inner] - h, delta[inner]
        LU = L_inv[:, ri] * di
        capacitance = np.eye(ri.size, dtype=complex) + LU[ci, :]
        y -= LU @ np.linalg.solve(capacitance, y[ci])
    return y


def _residual(
    loop: _Loop,
    blocks: _Blocks,
    r: np.ndarray,
    rows: np.ndarray,
    cols: np.ndarray,
    delta: np.ndarray,
) -> float:
    """``‖M' r‖ / (‖M‖_F ‖r‖)`` for ``r`` in permuted positions."""
    n = r.size
    # M' r from the sparse nominal loop plus the failed entries (a dense P @ r costs O(n²))
    r_agents = np.empty(n, dtype=complex)
    r_agents[blocks.perm] = r
    Mr = loop.M @ r_agents
    np.add.at(Mr, blocks.perm[rows], delta * r[cols])
    return float(np.linalg.norm(Mr)) / (max(blocks.norm, 1e-300) * float(np.linalg.norm(r)))


def _perturbed(loop: _Loop, failed: Sequence[int]) -> sp.csr_array:
    """The closed loop with the links ``failed`` (indices into the link list) failed."""
    data = loop.M.data.copy()
    idx = np.asarray([e for e in failed if e >= 0], dtype=np.intp)
    data[loop.positions[idx]] = loop.fallback[idx]
    # copies: eliminate_zeros prunes the index arrays in place
    Mp = sp.csr_array((data, loop.M.indices.copy(), loop.M.indptr.copy()), shape=loop.M.shape)
    Mp.eliminate_zeros()
    return Mp


# -- one failure set ----------------------------------------------------------------------


def _spectrum(Mp: sp.csr_array) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues by strongly connected component: (values, component of each, labels)."""
    pattern = sp.csr_array((np.ones(Mp.nnz), Mp.indices, Mp.indptr), shape=Mp.shape)
    n_comp, labels = connected_components(pattern, directed=True, connection="strong")
    sizes = np.bincount(labels, minlength=n_comp)
    diag = Mp.diagonal()
    single = sizes[labels] == 1
    values = [diag[single]]
    owners = [labels[single]]
    for c in np.flatnonzero(sizes > 1):
        nodes = np.flatnonzero(labels == c)
        block = Mp[nodes][:, nodes].toarray()
        values.append(sla.eigvals(block, check_finite=False))
        owners.append(np.full(nodes.size, c))
    return np.concatenate(values), np.concatenate(owners), labels


def _null_vector(Mp: sp.csr_array, labels: np.ndarray, component: int) -> np.ndarray:
    """``r`` with ``M' r = 0`` when the zero eigenvalue (simple) lies in ``component``."""
    n = Mp.shape[0]
    inside = labels == component
    nodes = np.flatnonzero(inside)
    r = np.zeros(n, dtype=complex)
    if nodes.size == 1:
        r[nodes] = 1.0
    else:
        block = Mp[nodes][:, nodes].toarray()
        r[nodes] = sla.svd(block)[2][-1].conj()
    others = np.flatnonzero(~inside)
    if others.size:
        rhs = -(Mp[others][:, nodes] @ r[nodes])
        if np.any(rhs):
            M_oo = sp.csc_array(Mp[others][:, others])
            r[others] = spla.splu(M_oo).solve(rhs)
    return r


def _evaluate(loop: _Loop, failed: Sequence[int]) -> tuple[int, float, float, float]:
    """(status, distance, margin, residual) of one failure set."""
    if loop.dense is not None:
        return _evaluate_dense(loop, loop.dense, failed)
    Mp = _perturbed(loop, failed)
    values, owners, labels = _spectrum(Mp)
    status, margin, is_zero = _classify(values, loop.zero)
    if status >= 0:
        return status, math.nan, margin, math.nan
    r = _null_vector(Mp, labels, int(owners[np.flatnonzero(is_zero)[0]]))
    if not np.all(np.isfinite(r)):  # pragma: no cover - M'_OO is non-singular here
        return NOT_STABLE, math.nan, margin, math.nan
    residual = float(np.linalg.norm(Mp @ r)) / (
        max(float(np.linalg.norm(loop.M.data)), 1e-300) * float(np.linalg.norm(r))
    )
    return CONVERGES, _shape_distance(loop.f, r), margin, residual


def _evaluate_chunk(loop: _Loop, sets: np.ndarray) -> np.ndarray:
    """``(len(sets), 4)`` float rows of :func:`_evaluate` (picklable task for run_tasks)."""
    out = np.empty((sets.shape[0], 4))
    # one BLAS thread: the sets are small solves, and the engine already runs tasks in parallel
    with threadpool_limits(1):
        for row, failed in enumerate(sets):
            out[row] = _evaluate(loop, failed)
    return out


# -- failure sets -------------------------------------------------------------------------


def failure_sets(
    n_links: int, k: int, *, sample: int | None = None, seed: int = 0
) -> tuple[np.ndarray, int]:
    """Every set of 1..k link indices (or ``sample`` of them), padded with −1; and the total.

    A sample is uniform over all the sets of size ≤ k (so sizes come in proportion to how
    many sets of each size there are), without repetition, reproducible by ``seed``.
    """
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 1:
        raise InvalidInputError(f"k must be a positive integer, got {k!r}")
    k = min(int(k), n_links)
    per_size = [math.comb(n_links, s) for s in range(1, k + 1)]
    total = sum(per_size)
    if sample is None:
        if total > MAX_SETS:
            raise InvalidInputError(
                f"{total} failure sets of up to {k} of {n_links} links: more than {MAX_SETS}; "
                "pass sample= (a random sample) or a smaller k"
            )
        rows = [
            list(c) + [-1] * (k - s)
            for s in range(1, k + 1)
            for c in itertools.combinations(range(n_links), s)
        ]
        return np.asarray(rows, dtype=np.int64).reshape(-1, k), total
    if isinstance(sample, bool) or int(sample) < 1:
        raise InvalidInputError(f"sample must be a positive integer, got {sample!r}")
    want = min(int(sample), total)
    rng = np.random.default_rng(seed)
    weights = np.asarray(per_size, dtype=float) / total
    chosen: set[tuple[int, ...]] = set()
    while len(chosen) < want:
        s = int(rng.choice(np.arange(1, k + 1), p=weights))
        chosen.add(tuple(sorted(rng.choice(n_links, size=s, replace=False).tolist())))
    rows = [list(c) + [-1] * (k - len(c)) for c in sorted(chosen, key=lambda c: (len(c), c))]
    return np.asarray(rows, dtype=np.int64).reshape(-1, k), total


@historical("design, f, *, A", design="design, f, A")
def link_failures(
    design: FormationDesign | Any,
    *,
    k: int = 1,
    sample: int | None = None,
    seed: int = 0,
    engine: TaskEngine = "serial",
    workers: int | None = None,
    chunk_size: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    tol: float = DEFAULT_TOL,
) -> LinkFailureStudy:
    """Does the team still converge when up to ``k`` links fail?  (module docstring)

    Parameters
    ----------
    design : FormationDesign, or (M, f) / (M, f, A)
        A Problem 1 design, or a closed loop ``M`` ((n, n) array_like or sparse) with its
        formation ``f`` and optionally ``A``, the physical coupling links fall back to.  The
        historical form ``link_failures(M, f, A=A, …)`` is still accepted.
    k : int
        Largest number of links failing together.
    sample : int, optional
        Study this many random failure sets instead of all of them (needed above
        :data:`MAX_SETS`).
    seed : int
        Seed of the random choice of ``sample`` failure sets.
    engine : "serial", None, Executor, dask.distributed.Client or str
        Where the chunks run (:func:`designer.parallel.run_tasks`); default in this process.
    workers : int, optional
        Size of the process pool started for ``engine=None`` (default: one per core).
    chunk_size : int, optional
        Failure sets per task (default: about eight tasks per worker, at most 2000 sets).
    progress : callable, optional
        ``progress(done, total)`` in failure sets.
    tol : float
        Relative tolerance for the zeros of the closed loop and for the verdicts.

    Returns
    -------
    LinkFailureStudy

    Notes
    -----
    O(n + nnz) per failure set for designs whose components are small (trees, stars,
    lines); a component of size c costs a dense O(c³) eigen-solve.
    """
    tol = as_tolerance(tol)
    loop = _loop(design, tol)
    n_links = int(loop.positions.size)
    if n_links == 0:
        raise InvalidInputError("the design has no links: nothing can fail")
    sets, total = failure_sets(n_links, k, sample=sample, seed=seed)
    nominal = _evaluate(loop, [])
    if chunk_size is None:
        tasks = 8 * (workers or default_workers())
        chunk_size = max(1, min(2000, -(-len(sets) // tasks)))
    elif isinstance(chunk_size, bool) or int(chunk_size) < 1:
        raise InvalidInputError(f"chunk_size must be a positive integer, got {chunk_size!r}")
    chunks = [sets[i : i + int(chunk_size)] for i in range(0, len(sets), int(chunk_size))]
    parts = run_tasks(
        partial(_evaluate_chunk, loop),
        chunks,
        engine=engine,
        workers=workers,
        progress=progress,
        weights=[len(c) for c in chunks],
    )
    table = np.concatenate(parts) if parts else np.empty((0, 4))
    notes = []
    if nominal[0] != CONVERGES or nominal[1] > 1e-6:
        notes.append(
            f"the design itself is {STATUSES[nominal[0]]} (distance {nominal[1]:.3g}): "
            "failures are compared with a loop that does not converge to f"
        )
    return LinkFailureStudy(
        n=loop.M.shape[0],
        links=np.column_stack(
            [loop.M.indices[loop.positions], _rows_of(loop.M)[loop.positions]]
        ).astype(np.int64),
        sets=sets,
        status=table[:, 0].astype(np.int8),
        distance=table[:, 1],
        margin=table[:, 2],
        residual=table[:, 3],
        nominal={
            "status": STATUSES[nominal[0]],
            "distance": nominal[1],
            "margin": nominal[2],
            "residual": nominal[3],
        },
        k=int(sets.shape[1]),
        sampled=sample is not None,
        total_sets=total,
        tol=tol,
        notes=notes,
    )


def _rows_of(M: sp.csr_array) -> np.ndarray:
    return np.repeat(np.arange(M.shape[0]), np.diff(M.indptr))


# -- sweeps over many designs ---------------------------------------------------------------


@dataclass(frozen=True)
class SweepRow:
    """One design of a sweep: its parameters, and its link-failure summary (or the error)."""

    parameters: dict[str, Any]
    summary: dict[str, Any] | None
    worst: list[dict[str, Any]]
    error: str | None = None


def _sweep_task(
    a: Any, b: Any, f: Any, k: int, sample: int | None, seed: int, parameters: dict[str, Any]
) -> SweepRow:
    from .errors import DesignError
    from .formations import formation

    try:
        design = formation((a, b), f, **parameters)
    except DesignError as err:
        return SweepRow(parameters, None, [], f"{err.code}: {err.message}")
    study = link_failures(design, k=k, sample=sample, seed=seed, engine="serial")
    return SweepRow(parameters, study.summary(), study.worst(3))


def sweep(
    a: Any,
    b: Any,
    f: Any,
    grid: Sequence[dict[str, Any]] | dict[str, Sequence[Any]],
    *,
    k: int = 1,
    sample: int | None = None,
    seed: int = 0,
    engine: TaskEngine = "serial",
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[SweepRow]:
    """Link-failure robustness of many designs of one team: a parameter sweep.

    ``grid`` is either a list of keyword dicts for :func:`designer.formation` or a dict of
    lists whose product is taken, e.g. ``{"topology": ["star", "line", "cycle"], "margin":
    [0.5, 1, 2]}`` (eigenvalue choices go in as ``"eigenvalues"``).  Each design and its
    study is one task on ``engine``; a design that cannot be built gives a row with its
    error instead of stopping the sweep.
    """
    if isinstance(grid, dict):
        keys = list(grid)
        combos = [
            dict(zip(keys, values, strict=True))
            for values in itertools.product(*(grid[key] for key in keys))
        ]
    else:
        combos = [dict(p) for p in grid]
    if not combos:
        raise InvalidInputError("the sweep's grid is empty")
    return run_tasks(
        partial(_sweep_task, a, b, f, k, sample, seed),
        combos,
        engine=engine,
        workers=workers,
        progress=progress,
    )
