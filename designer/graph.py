"""Communication graphs read off a closed loop, and Theorem 2's predictor.

Agent ``j`` talks to agent ``i`` (edge ``j → i``) iff ``M[i, j] ≠ 0``,
``i ≠ j`` (docs/theory.md §1).  "Zero" is ``|M[i, j]| ≤ tol · max(1, ‖M‖_max)``.

Reachability and roots use ``scipy.sparse.csgraph`` (strongly connected
components in O(n + |E|)), which keeps million-agent structured designs fast;
:meth:`Graph.to_networkx` hands the same graph to networkx for anything else.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ._checks import as_block_sizes, as_matrix, as_tolerance, as_vector, is_sparse
from ._linalg import column_scales, factor_eigenvectors, solve
from .errors import InvalidInputError
from .jordan import chain_mask, times_jordan

if TYPE_CHECKING:
    import networkx as nx

__all__ = [
    "Graph",
    "GraphKind",
    "graph_of",
    "predict_edges",
    "edge_coefficients",
    "edge_offsets",
    "zero_threshold",
]

GraphKind = Literal["star", "cycle", "line", "tree", "general"]

DEFAULT_TOL = 1e-9
#: up to this many agents a graph is analysed on dense arrays (boolean reachability by
#: repeated squaring, O(n³ log n)) instead of scipy.sparse + csgraph, whose set-up costs
#: hundreds of microseconds — far more than the analysis of a small graph
SMALL_GRAPH_N = 32
#: at most this many source components are listed (a graph with no edges has n of them)
MAX_LISTED_COMPONENTS = 64


def zero_threshold(
    matrix: np.ndarray | sp.sparray | sp.spmatrix, tol: float = DEFAULT_TOL
) -> float:
    """The absolute threshold below which an entry of ``matrix`` counts as zero."""
    if is_sparse(matrix):
        data = np.abs(matrix.data) if matrix.nnz else np.zeros(1)  # type: ignore[union-attr]
    else:
        data = np.abs(np.asarray(matrix))
    scale = float(data.max()) if data.size else 0.0
    return tol * max(1.0, scale)


@dataclass(frozen=True, eq=False)
class Graph:
    """A directed communication graph on agents ``0..n-1``.

    Attributes
    ----------
    n : int
        Number of agents.
    sources, targets : ndarray of int
        Edge ``k`` is ``sources[k] → targets[k]``: the target uses the source's state.
    weights : ndarray of complex
        ``M[target, source]`` for each edge.
    roots : tuple of int
        Nodes from which every node is reachable (empty: no spanning tree).
    source_components : tuple of tuple of int
        The strongly connected components that no edge enters from outside
        (at most 64 listed: ``rooted_count`` has the true number); together
        they reach every node.  One component:
        a spanning tree rooted at any of its members.  Two singletons
        ``(0,), (1,)``: the 2-rooted topology of Problem 2.
    kind : {"star", "cycle", "line", "tree", "general"}
        The exact shape when it is one of the named ones.
    tolerance : float
        Relative tolerance used to decide zeros.
    communication_sources, communication_targets : ndarray of int
        The gain's own pattern: input ``target`` reads state ``source``
        (``F[target, source] ≠ 0``, off-diagonal).  Differs from the closed
        loop's edges when ``A`` is not diagonal (docs/theory.md §1).
    """

    n: int
    sources: np.ndarray
    targets: np.ndarray
    weights: np.ndarray
    roots: tuple[int, ...]
    source_components: tuple[tuple[int, ...], ...]
    kind: GraphKind
    tolerance: float
    communication_sources: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    communication_targets: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    #: the true number of source components (``source_components`` lists at most 64);
    #: -1 when not given: then the listed ones are counted
    source_count: int = -1

    @cached_property
    def edges(self) -> list[tuple[int, int]]:
        """Edges as ``(source, target)`` pairs, sorted by target then source."""
        return list(zip(self.sources.tolist(), self.targets.tolist(), strict=True))

    @property
    def pairs(self) -> list[tuple[int, int]]:
        """:attr:`edges`: the name the Python client's ``Graph`` gives its ``(source, target)``
        pairs (its ``edges`` are ``Edge(source, target, weight)`` objects), so that
        ``graph.pairs`` reads the same on both sides."""
        return self.edges

    @cached_property
    def communication_edges(self) -> list[tuple[int, int]]:
        """The gain's pattern as ``(source, target)`` pairs."""
        return list(
            zip(
                self.communication_sources.tolist(),
                self.communication_targets.tolist(),
                strict=True,
            )
        )

    @property
    def edge_count(self) -> int:
        return int(self.sources.size)

    @property
    def has_spanning_tree(self) -> bool:
        """True when some node reaches every node (a directed spanning tree exists)."""
        return len(self.roots) > 0

    @property
    def rooted_count(self) -> int:
        """How many source components the graph has: 1 with a spanning tree, 2 for Problem 2.

        The true count, also when more than ``MAX_LISTED_COMPONENTS`` exist
        (only that many are listed in ``source_components``).
        """
        return self.source_count if self.source_count >= 0 else len(self.source_components)

    def is_k_rooted(self, roots: Sequence[int]) -> bool:
        """True when each of ``roots`` is a root on its own and together they reach everything.

        That is, the source components are exactly the singletons ``{r}``
        (docs/theory.md §3: Problem 2 needs a 2-rooted topology with roots 0 and 1).
        """
        wanted = {int(r) for r in roots}
        if len(wanted) != len(roots) or not all(0 <= r < self.n for r in wanted):
            return False
        # {r} is a source component iff no edge enters r; with exactly len(roots) source
        # components those are all of them (exact also beyond the listed components)
        entered = np.isin(np.fromiter(wanted, dtype=np.int64), self.targets)
        return self.rooted_count == len(wanted) and not bool(np.any(entered))

    def has_edge(self, source: int, target: int) -> bool:
        return bool(np.any((self.sources == source) & (self.targets == target)))

    def to_networkx(self) -> nx.DiGraph:
        """The graph as a :class:`networkx.DiGraph` with a complex ``weight`` per edge."""
        import networkx as nx  # imported here: a second of start-up nobody else needs

        g = nx.DiGraph()
        g.add_nodes_from(range(self.n))
        g.add_weighted_edges_from(
            zip(self.sources.tolist(), self.targets.tolist(), self.weights.tolist(), strict=True)
        )
        return g


def _off_diagonal_pattern(
    matrix: np.ndarray | sp.sparray | sp.spmatrix, tol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, values) of the off-diagonal entries above the zero threshold.

    Row-major order.  A small sparse matrix is read densely (the same entries,
    duplicates summed, without the set-up cost of a COO copy).
    """
    if is_sparse(matrix) and max(matrix.shape) <= SMALL_GRAPH_N:
        matrix = matrix.toarray()  # type: ignore[union-attr]
    if is_sparse(matrix):
        thr = zero_threshold(matrix, tol)
        coo = sp.coo_array(matrix)
        coo.sum_duplicates()
        rows, cols, vals = coo.row.astype(np.int64), coo.col.astype(np.int64), coo.data
        keep = (rows != cols) & (np.abs(vals) > thr)
        rows, cols, vals = rows[keep], cols[keep], vals[keep]
        if rows.size:  # row-major order, like the dense branch
            order = np.lexsort((cols, rows))
            rows, cols, vals = rows[order], cols[order], vals[order]
    else:
        dense = np.asarray(matrix)
        magnitude = np.abs(dense)
        thr = tol * max(1.0, float(magnitude.max()) if magnitude.size else 0.0)
        mask = magnitude > thr
        width = mask.shape[1]
        mask.flat[: width * width : width + 1] = False  # the diagonal, as np.fill_diagonal
        n_rows = mask.shape[0]
        if n_rows == width > SMALL_GRAPH_N and np.count_nonzero(mask) == n_rows * (n_rows - 1):
            # every off-diagonal entry (a dense closed loop or gain): the pattern by arithmetic,
            # cheaper than np.nonzero's scan — row i lists the columns 0 … n − 1 except i
            rows = np.repeat(np.arange(n_rows, dtype=np.int64), n_rows - 1)
            cols = np.tile(np.arange(n_rows - 1, dtype=np.int64), n_rows)
            cols += cols >= rows
        else:
            rows, cols = mask.nonzero()
        vals = dense[mask]  # row-major, as nonzero lists them
    return (
        rows.astype(np.int64, copy=False),
        cols.astype(np.int64, copy=False),
        np.asarray(vals, dtype=np.complex128),
    )


def _strong_labels(n: int, sources: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Strongly connected component of each node, labelled by its smallest member.

    Up to ``SMALL_GRAPH_N`` nodes from boolean reachability: ``R[i, j]`` (``j``
    reachable from ``i``) is ``(I + Adj)^(n−1)`` by repeated squaring, and ``i``, ``j``
    share a component iff ``R[i, j] and R[j, i]`` — O(n³ log n) on tiny arrays.
    Above, csgraph (Pearce's algorithm, O(n + |E|)), relabelled.
    """
    if n <= SMALL_GRAPH_N:
        reach = np.eye(n)  # 0/1 in floating point: BLAS products, single-threaded at this size
        reach[sources, targets] = 1.0
        for _ in range(int(n - 1).bit_length()):  # paths of up to 2^k ≥ n − 1 steps
            reach = np.minimum(reach @ reach, 1.0)
        mutual = (reach * reach.T) > 0
        return np.argmax(mutual, axis=1)  # the first True of a row: the smallest member
    adjacency = sp.csr_array(
        (np.ones(sources.size, dtype=np.int8), (sources, targets)), shape=(n, n)
    )
    count, labels = connected_components(adjacency, directed=True, connection="strong")
    smallest = np.full(count, n, dtype=np.int64)
    np.minimum.at(smallest, labels, np.arange(n, dtype=np.int64))
    return smallest[labels]


def _source_components(
    n: int, sources: np.ndarray, targets: np.ndarray
) -> tuple[tuple[tuple[int, ...], ...], int]:
    """Strongly connected components with no edge entering them from outside.

    Every node is reachable from the union of these; the graph has a directed
    spanning tree iff there is exactly one, and then its members are the roots.
    Listed in the order of their smallest members, members ascending, at most
    ``MAX_LISTED_COMPONENTS`` of them; the second value is how many there are.

    Notes
    -----
    O(n + |E|) (dense arrays up to ``SMALL_GRAPH_N`` nodes: :func:`_strong_labels`).
    """
    if n == 1:
        return ((0,),), 1
    if n <= SMALL_GRAPH_N:  # a pure function of the pattern, which small designs repeat
        s = np.ascontiguousarray(sources, dtype=np.int64)
        t = np.ascontiguousarray(targets, dtype=np.int64)
        return _small_source_components(n, s.tobytes(), t.tobytes())
    return _source_components_of(n, sources, targets)


@lru_cache(maxsize=1024)
def _small_source_components(
    n: int, sources: bytes, targets: bytes
) -> tuple[tuple[tuple[int, ...], ...], int]:
    """:func:`_source_components` of a small graph, remembered by its edge list."""
    s = np.frombuffer(sources, dtype=np.int64)
    t = np.frombuffer(targets, dtype=np.int64)
    return _source_components_of(n, s, t)


def _source_components_of(
    n: int, sources: np.ndarray, targets: np.ndarray
) -> tuple[tuple[tuple[int, ...], ...], int]:
    labels = _strong_labels(n, sources, targets)  # labels[i]: smallest member of i's component
    crossing = labels[sources] != labels[targets]
    has_incoming = np.zeros(n, dtype=bool)
    has_incoming[labels[targets[crossing]]] = True
    nodes = np.flatnonzero(~has_incoming[labels])  # members of source components, ascending
    key = labels[nodes]
    order = np.argsort(key, kind="stable")
    nodes, key = nodes[order], key[order]
    cuts = (np.flatnonzero(np.diff(key)) + 1).tolist()
    count = len(cuts) + 1 if nodes.size else 0
    members = nodes.tolist()
    bounds = [0, *cuts, len(members)][: MAX_LISTED_COMPONENTS + 1]
    groups = (members[lo:hi] for lo, hi in zip(bounds[:-1], bounds[1:], strict=True))
    return tuple(tuple(g) for g in groups), count


def _kind(n: int, sources: np.ndarray, targets: np.ndarray, roots: tuple[int, ...]) -> GraphKind:
    """Classify the exact shape from degree counts (O(n + |E|))."""
    e = sources.size
    # only n − 1 edges with one root (an arborescence) or n edges with every node a root
    # (a cycle) can have a named shape: the degrees are counted for those only
    if n < 2 or not roots or (e, len(roots)) not in ((n - 1, 1), (n, n)):
        return "general"
    out_deg = np.bincount(sources, minlength=n)
    in_deg = np.bincount(targets, minlength=n)
    if e == n - 1 and len(roots) == 1 and in_deg[roots[0]] == 0:
        # an arborescence: every non-root has exactly one parent
        root = roots[0]
        if np.count_nonzero(in_deg == 1) == n - 1:
            if out_deg[root] == n - 1:
                return "star"
            if (out_deg <= 1).all():
                return "line"
            return "tree"
    if e == n and len(roots) == n and (in_deg == 1).all() and (out_deg == 1).all():
        return "cycle"
    return "general"


def _graph_matrix(name: str, value: Any) -> Any:
    """A finite, non-empty 2-D matrix, dense or scipy.sparse (kept sparse)."""
    if not is_sparse(value):
        return as_matrix(name, value)
    if value.ndim != 2 or 0 in value.shape:
        raise InvalidInputError(f"{name} is empty (shape {value.shape}); give at least one agent.")
    data = value.data
    if data.dtype.kind not in "biufc":
        raise InvalidInputError(f"{name} must have numeric entries, got dtype {data.dtype}.")
    if data.size and not np.isfinite(data).all():
        raise InvalidInputError(
            f"{name} contains a non-finite value (NaN or inf); every entry must be a finite number."
        )
    return value


def graph_of(
    closed_loop: Any,
    gain: Any = None,
    *,
    tol: float = DEFAULT_TOL,
) -> Graph:
    """Build the communication :class:`Graph` of a closed loop ``M = A + B F``.

    Parameters
    ----------
    closed_loop : (n, n) array_like or scipy.sparse array
        The closed-loop matrix.  Edge ``j → i`` iff ``M[i, j]`` is nonzero.
    gain : (m, n) array_like or scipy.sparse array, optional
        The gain ``F``; its off-diagonal pattern is reported as
        ``communication_edges``.
    tol : float
        Relative zero tolerance (docs/theory.md §1).

    Returns
    -------
    Graph

    Notes
    -----
    O(n + nnz) for sparse input, O(n²) for dense input.
    """
    tol = as_tolerance(tol)
    closed_loop = _graph_matrix("closed_loop", closed_loop)
    if closed_loop.shape[0] != closed_loop.shape[1]:
        raise InvalidInputError(
            f"closed_loop must be a square matrix, got shape {closed_loop.shape}."
        )
    if gain is not None:
        gain = _graph_matrix("gain", gain)
        if gain.shape[1] != closed_loop.shape[0]:
            raise InvalidInputError(
                f"gain must be m×n with n = {closed_loop.shape[0]} columns (one per agent of "
                f"the closed loop), got shape {gain.shape}."
            )
    return checked_graph(closed_loop, gain, tol)


def checked_graph(
    closed_loop: np.ndarray | sp.sparray,
    gain: np.ndarray | sp.sparray | None,
    tol: float,
    *,
    loop_pattern_is_gain: bool = False,
) -> Graph:
    """:func:`graph_of` of a closed loop and gain the caller has already checked.

    For the designer's own results (finite float64/complex128 arrays of
    matching shapes, ``tol`` a valid tolerance): the same graph without
    validating the arrays again.  ``loop_pattern_is_gain``: the communication
    edges are the closed loop's (diagonal agents whose gain has the loop's
    off-diagonal pattern), and ``gain`` is not read.
    """
    n = int(closed_loop.shape[0])
    rows, cols, vals = _off_diagonal_pattern(closed_loop, tol)
    sources, targets = cols, rows
    if n > SMALL_GRAPH_N and sources.size == n * (n - 1):
        # every off-diagonal entry is an edge (the pattern has no duplicates): one strongly
        # connected component, every agent a root — a dense closed loop needs no graph search
        components: tuple[tuple[int, ...], ...] = (tuple(range(n)),)
        count = 1
    else:
        components, count = _source_components(n, sources, targets)
    roots = components[0] if len(components) == 1 else ()
    kind = _kind(n, sources, targets, roots)
    comm_s = comm_t = np.zeros(0, dtype=np.int64)
    if loop_pattern_is_gain:
        comm_s, comm_t = sources, targets
    elif gain is not None:
        g_rows, g_cols, _ = _off_diagonal_pattern(gain, tol)
        comm_s, comm_t = g_cols, g_rows
    return Graph(
        n=n,
        sources=sources,
        targets=targets,
        weights=vals,
        roots=roots,
        source_components=components,
        source_count=count,
        kind=kind,
        tolerance=float(tol),
        communication_sources=comm_s,
        communication_targets=comm_t,
    )


def _check_eigenstructure(
    eigenvalues: Any, eigenvectors: Any, block_sizes: Sequence[int] | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    V = as_matrix("eigenvectors", eigenvectors)
    n = V.shape[0]
    if V.shape[1] != n:
        raise InvalidInputError(
            f"eigenvectors must be square (n×n, one column each), got {V.shape}."
        )
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    sizes = as_block_sizes(block_sizes, n)
    return lam, V.astype(np.complex128), sizes


def predict_edges(
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None = None,
    tol: float = DEFAULT_TOL,
) -> Graph:
    """Predict the communication graph of ``M = V J V⁻¹`` without computing a gain.

    Theorem 2 of the paper: ``M[i, j] = Σ_k λ_k V[i, k] (V⁻¹)[k, j]`` (plus the
    chain terms for Jordan blocks).  Whatever the agents ``(A, B)`` are, any
    gain assigning this eigenstructure has this closed loop, so its graph is
    known before the gain is.

    Parameters
    ----------
    eigenvalues : (n,) array_like
        One eigenvalue per column of ``eigenvectors`` (equal inside a Jordan block).
    eigenvectors : (n, n) array_like
        The eigenvectors as columns, generalized ones after their eigenvector
        (``(M − λI) v_j = v_{j−1}``, docs/theory.md §2).
    block_sizes : sequence of int, optional
        Jordan block sizes summing to ``n`` (default all 1).
    tol : float
        Relative zero tolerance of the graph (docs/theory.md §1).

    Returns
    -------
    Graph
        The graph of ``M = V J V⁻¹``.

    Raises
    ------
    IllConditionedError
        When ``V`` is singular or ``cond(V) > 1e12`` (each Jordan block's columns
        scaled to unit magnitude first: the closed loop does not depend on their scale).

    Notes
    -----
    One LU of ``V`` and one solve with ``n`` right-hand sides: O(n³).
    """
    tol = as_tolerance(tol)
    lam, V, sizes = _check_eigenstructure(eigenvalues, eigenvectors, block_sizes)
    # M = V J V⁻¹ = (V D) J (V D)⁻¹ for D constant inside each block: scale the columns
    # to unit magnitude (exactly, by powers of two) so that only a truly ill-conditioned
    # V is refused, whatever scale each eigenvector was given in
    V = V * column_scales(V, sizes)[np.newaxis, :]
    (lu, piv), _ = factor_eigenvectors(V)
    VJ = times_jordan(V, lam, sizes)
    # M = VJ V⁻¹  ⇔  Vᵀ Mᵀ = (VJ)ᵀ
    M = solve(V, VJ.T, (lu, piv), trans=True).T
    return graph_of(M, tol=tol)


def _pairs(pairs: Iterable[Sequence[int]], n: int) -> np.ndarray:
    try:
        arr = np.asarray(list(pairs), dtype=np.int64)
    except (TypeError, ValueError) as err:  # ragged, strings, non-integers
        raise InvalidInputError(
            f"pairs must be a list of (source, target) pairs of agent indices: {err}"
        ) from err
    if arr.size == 0:
        return arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InvalidInputError(
            f"pairs must be a list of (source, target) pairs of agent indices, got an array "
            f"of shape {arr.shape}."
        )
    if arr.size and (arr.min() < 0 or arr.max() >= n):
        raise InvalidInputError(f"edge indices must lie in 0..{n - 1}, got {arr.tolist()}.")
    return arr


def _inverse_columns(V: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """Columns ``columns`` of ``V⁻¹`` (n × len(columns)) with one LU."""
    (lu, piv), _ = factor_eigenvectors(V)
    n = V.shape[0]
    unit = np.zeros((n, columns.size), dtype=np.complex128)
    unit[columns, np.arange(columns.size)] = 1.0
    return solve(V, unit, (lu, piv))


def edge_coefficients(eigenvectors: Any, pairs: Iterable[Sequence[int]]) -> np.ndarray:
    """The vectors ``c_ij`` of Theorem 2 for the requested edges.

    For an edge ``(source j, target i)``, ``c_ij[k] = V[i, k] (V⁻¹)[k, j]``, so
    that ``M[i, j] = c_ij · λ`` for diagonalizable ``M = V Λ V⁻¹``; the edge is
    absent iff ``c_ij · λ = 0`` (a linear constraint on the eigenvalues).

    Parameters
    ----------
    eigenvectors : (n, n) array_like
        The eigenvector matrix ``V`` (invertible).
    pairs : iterable of (int, int)
        The edges ``(source j, target i)``, 0-based.

    Returns
    -------
    ndarray, shape (len(pairs), n), complex

    Examples
    --------
    >>> import numpy as np
    >>> from designer import edge_coefficients
    >>> V = np.array([[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1],
    ...               [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]])  # the paper's Example 2
    >>> (edge_coefficients(V, [(3, 1)]).real.round(3) + 0).tolist()  # entry (2,4)
    [[0.0, -0.5, 0.0, 0.0, 0.5]]

    Notes
    -----
    One LU of ``V`` and one solve per distinct source: O(n³ + n² · #sources).
    """
    V = as_matrix("eigenvectors", eigenvectors).astype(np.complex128)
    n = V.shape[0]
    if V.shape[1] != n:
        raise InvalidInputError(f"eigenvectors must be square, got shape {V.shape}.")
    p = _pairs(pairs, n)
    if p.size == 0:
        return np.zeros((0, n), dtype=np.complex128)
    # c_ij[k] = V[i, k] (V⁻¹)[k, j] does not change when column k is scaled: equilibrate
    V = V * column_scales(V)[np.newaxis, :]
    sources, inverse = np.unique(p[:, 0], return_inverse=True)
    Vinv_cols = _inverse_columns(V, sources)  # (V⁻¹)[:, j] for each distinct source j
    return V[p[:, 1], :] * Vinv_cols[:, inverse].T


def edge_offsets(
    eigenvectors: Any, pairs: Iterable[Sequence[int]], block_sizes: Sequence[int]
) -> np.ndarray:
    """The constant part of ``M[i, j]`` that Jordan chains add (zero without chains).

    With Jordan blocks ``M = V J V⁻¹`` is affine in the eigenvalues:
    ``M[i, j] = c_ij · λ + d_ij`` with ``d_ij = Σ_k V[i, k-1] (V⁻¹)[k, j]`` over
    the columns ``k`` that continue a chain.

    Parameters
    ----------
    eigenvectors : (n, n) array_like
        The eigenvector matrix ``V`` (invertible), chains after their eigenvector.
    pairs : iterable of (int, int)
        The edges ``(source j, target i)``, 0-based.
    block_sizes : sequence of int
        Jordan block sizes summing to ``n``.

    Returns
    -------
    ndarray, shape (len(pairs),), complex
    """
    V = as_matrix("eigenvectors", eigenvectors).astype(np.complex128)
    n = V.shape[0]
    sizes = as_block_sizes(block_sizes, n)
    p = _pairs(pairs, n)
    if p.size == 0:
        return np.zeros(0, dtype=np.complex128)
    ks = np.flatnonzero(chain_mask(sizes))
    if ks.size == 0:
        return np.zeros(p.shape[0], dtype=np.complex128)
    # invariant under a scale that is constant inside each block: equilibrate
    V = V * column_scales(V, sizes)[np.newaxis, :]
    sources, inverse = np.unique(p[:, 0], return_inverse=True)
    Vinv_cols = _inverse_columns(V, sources)
    left = V[p[:, 1]][:, ks - 1]  # V[i, k-1]
    right = Vinv_cols[ks][:, inverse].T  # (V⁻¹)[k, j]
    return np.sum(left * right, axis=1)
