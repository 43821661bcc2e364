"""Closed-form structured closed loops: star, cycle, line and any spanning tree (docs/theory.md §4).

Whatever the agents are, a gain that assigns the eigenstructures of the paper's
Section III.C (eqs. (star eig), (cyclic eig), (line eig)) produces a closed loop
``M = A + B F`` that depends only on the formation ``f`` and the eigenvalues
(Theorem 2).  These closed loops are written down here directly, in O(n) time
and memory, as ``scipy.sparse`` matrices; the gain then follows from
``F = B⁻¹ (M − A)`` (:func:`gain_from_closed_loop`) with no dense matrix and no
eigen-solve.

- tree rooted at ``r`` with parent ``p(i)``: ``M[i, i] = λ_i``,
  ``M[i, p(i)] = −λ_i f_i / f_{p(i)}``, root row zero.  ``M f = 0`` row by row,
  and in a topological order (parents first) ``M`` is lower triangular, so its
  spectrum is its diagonal ``{0} ∪ {λ_i}``.  Star and line are special trees.
- cycle: ``M = s D (P − I) D⁻¹`` with ``D = diag(f)`` and ``P`` the cyclic shift
  (``P[i, i+1] = 1``): ``M[i, i] = −s``, ``M[i, i+1] = s f_i / f_{i+1}``; ``D⁻¹ M D``
  is circulant with eigenvalues ``s (ωᵏ − 1)``, ``ω = e^{2πj/n}``.

All indices are 0-based.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from ._checks import as_count, as_vector, is_integer
from ._linalg import csr_from_parts, divide_exactly, power_of_two_scale
from .agents import Agents
from .errors import InfeasibleDesignError, InvalidInputError
from .tree_structure import _jordan_blocks, _parent_array, _topological_order

__all__ = [
    "StructuredLoop",
    "star",
    "cycle",
    "line",
    "tree",
    "spanning_tree",
    "gain_from_closed_loop",
]

#: |f_i| at or below this fraction of max |f| counts as zero where the structure divides by it
ZERO_FORMATION = 1e-12


@dataclass(frozen=True, eq=False)
class StructuredLoop:
    """A closed loop ``M`` written in closed form, with its spectrum known by structure.

    Attributes
    ----------
    closed_loop : scipy.sparse.csr_array, shape (n, n), complex
        ``M``, with O(n) stored entries.
    eigenvalues : ndarray, shape (n,), complex
        The spectrum of ``M``, aligned with ``block_sizes`` (consecutive runs
        form the Jordan blocks).  When every block has size one (star, cycle,
        tree with distinct eigenvalues) it is in node order: for trees the
        diagonal of ``M`` (see :attr:`diagonal`), for the cycle ``s (ωᵏ − 1)``,
        ``k = 0..n-1``.  For a line in the default order it is
        ``(0, −margin, …, −margin)``, again the diagonal in node order.
    kind : {"star", "cycle", "line", "tree"}
    parent : ndarray of int64 or None
        ``parent[i]`` is the node that ``i`` listens to; ``parent[root] == -1``.
        None for the cycle.
    root : int or None
        The root of the tree (None for the cycle).
    block_sizes : tuple of int
        Jordan block sizes of ``M`` (line: ``(1, n − 1)``; star, cycle and trees
        with distinct eigenvalues: all ones).
    formation : ndarray, shape (n,), complex
        The formation vector ``f`` (``M f = 0``).
    order : ndarray of int64 or None
        A topological order of the tree (every parent before its children;
        breadth-first from the root).  ``M`` permuted by it is lower triangular.
    block_eigenvalues : ndarray, complex
        The eigenvalue of each Jordan block (same length as ``block_sizes``).
    scale : float or None
        The cycle's ``s`` (its convergence rate is ``s (1 − cos 2π/n)``).
    """

    closed_loop: sp.csr_array
    eigenvalues: np.ndarray
    kind: str
    parent: np.ndarray | None
    root: int | None
    block_sizes: tuple[int, ...]
    formation: np.ndarray
    order: np.ndarray | None = None
    block_eigenvalues: np.ndarray | None = None
    scale: float | None = None

    @property
    def n(self) -> int:
        return int(self.closed_loop.shape[0])

    @property
    def diagonal(self) -> np.ndarray:
        """The diagonal of ``M`` in node order (for trees: each node's eigenvalue)."""
        return np.asarray(self.closed_loop.diagonal(), dtype=np.complex128)

    @property
    def margin(self) -> float:
        """Convergence rate ``−max Re λ`` over the eigenvalues other than the formation's 0."""
        if self.n == 1:
            return float("inf")
        if self.kind == "cycle":
            assert self.scale is not None
            return float(self.scale * (1.0 - np.cos(2.0 * np.pi / self.n)))
        d = self.diagonal.real.copy()
        assert self.root is not None
        d = np.delete(d, self.root)
        return float(-d.max())

    def left_eigenvector(self) -> np.ndarray:
        """``w`` with ``wᵀ M = 0`` and ``wᵀ f = 1``, so that ``x(t) → (wᵀ x(0)) f``.

        Tree rooted at ``r``: ``w = e_r / f_r`` (the root row of ``M`` is zero).
        Cycle: ``w_i = 1 / (n f_i)`` (``1ᵀ (P − I) = 0``).  O(n).

        Raises
        ------
        InvalidInputError
            When ``1/f`` overflows (``f`` scaled down to the edge of the
            floating-point range): ``w`` is then not representable.
        """
        n = self.n
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            if self.kind == "cycle":
                w = 1.0 / (n * self.formation)
            else:
                assert self.root is not None
                w = np.zeros(n, dtype=np.complex128)
                w[self.root] = 1.0 / self.formation[self.root]
        if not np.all(np.isfinite(w)):
            raise InvalidInputError(
                "the left eigenvector w (entries 1/f) overflows double precision: f is scaled "
                f"down to max |f| ≈ {float(np.abs(self.formation).max()):.3g}; multiply f by a "
                "constant (a formation is defined up to scale)."
            )
        return w


# ---------------------------------------------------------------------------
# validation helpers


def _formation(f: Any) -> np.ndarray:
    vec = as_vector("f", f).astype(np.complex128)
    if not np.any(vec):
        raise InvalidInputError("f is the zero vector; give a nonzero formation configuration.")
    return vec


def _zero_entries(f: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Those of ``nodes`` where ``f`` is zero (relative to max |f|)."""
    threshold = ZERO_FORMATION * float(np.abs(f).max())
    return nodes[np.abs(f[nodes]) <= threshold]


def _require_nonzero(f: np.ndarray, nodes: np.ndarray, why: str) -> None:
    zero = _zero_entries(f, nodes)
    if zero.size:
        shown = zero[:20].tolist()
        more = f" (and {zero.size - 20} more)" if zero.size > 20 else ""
        raise InvalidInputError(
            f"f is zero at node(s) {shown}{more}, but {why} divides by f there; "
            "choose a formation that is nonzero at those agents, or another topology/root.",
            nodes=zero.tolist(),
        )


def _margin(margin: Any) -> float:
    try:
        value = float(margin)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"margin must be a positive number, got {margin!r}.") from err
    if not (np.isfinite(value) and value > 0):
        raise InvalidInputError(
            f"margin must be a positive finite number (the convergence rate), got {margin!r}."
        )
    return value


def _node(name: str, value: Any, n: int) -> int:
    if not is_integer(value):
        raise InvalidInputError(f"{name} must be an integer node index, got {value!r}.")
    if not 0 <= int(value) < n:
        raise InvalidInputError(f"{name} must lie in 0..{n - 1}, got {int(value)}.", nodes=[value])
    return int(value)


def _node_eigenvalues(eigenvalues: Any, n: int, root: int, margin: float) -> np.ndarray:
    """Eigenvalue per node (root's is 0): from ``(n,)`` (root entry 0) or ``(n−1,)`` input."""
    lam = np.full(n, -margin, dtype=np.complex128)
    if eigenvalues is None:
        lam[root] = 0.0
        return lam
    vec = as_vector("eigenvalues", eigenvalues).astype(np.complex128)
    if vec.size == n:
        if vec[root] != 0:
            raise InvalidInputError(
                f"eigenvalues[{root}] (the root's) is {vec[root]:.6g}, but the root row of M is "
                "zero, so its eigenvalue is 0; give 0 there or pass only the n − 1 eigenvalues "
                "of the other nodes.",
                nodes=[root],
            )
        return vec
    if vec.size == n - 1:
        lam[np.arange(n) != root] = vec
        lam[root] = 0.0
        return lam
    raise InvalidInputError(
        f"eigenvalues must have n = {n} entries (one per node, 0 at the root) or n − 1 = {n - 1} "
        f"(the non-root nodes in index order), got {vec.size}."
    )


# ---------------------------------------------------------------------------
# the closed forms


def _tree_matrix(
    n: int, nonroot: np.ndarray, p: np.ndarray, diag: np.ndarray, off: np.ndarray
) -> sp.csr_array:
    """CSR matrix with ``diag`` at ``(i, i)`` and ``off`` at ``(i, p(i))`` for non-root rows."""
    counts = np.zeros(n, dtype=np.int64)
    counts[nonroot] = 2
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    first = p < nonroot  # the parent's column comes first in the row
    indices = np.empty(2 * nonroot.size, dtype=np.int64)
    data = np.empty(2 * nonroot.size, dtype=np.complex128)
    indices[0::2] = np.where(first, p, nonroot)
    indices[1::2] = np.where(first, nonroot, p)
    data[0::2] = np.where(first, off, diag)
    data[1::2] = np.where(first, diag, off)
    M = csr_from_parts(data, indices, indptr, (n, n))  # canonical by construction
    if not data.all():  # a zero eigenvalue or weight: not stored
        M.eliminate_zeros()
    return M


def _tree_loop(
    f: np.ndarray,
    parent: np.ndarray,
    root: int,
    lam: np.ndarray,
    kind: str,
    order: np.ndarray | None = None,
) -> StructuredLoop:
    n = f.size
    if order is None:
        order = _topological_order(parent, root)
    nonroot = np.flatnonzero(parent >= 0)
    p = parent[nonroot]
    internal = np.zeros(n, dtype=bool)
    internal[p] = True
    _require_nonzero(
        f, np.flatnonzero(internal), f"the {kind} closed form (M[i, p(i)] = −λ_i f_i / f_p(i))"
    )
    # ratios from f scaled exactly by a power of two: no overflow for f near the
    # floating-point limits (the closed form only depends on ratios of f)
    fs = divide_exactly(f, power_of_two_scale(f))
    off = -lam[nonroot] * fs[nonroot] / fs[p]
    M = _tree_matrix(n, nonroot, p, lam[nonroot], off)
    weights = np.zeros(n, dtype=np.complex128)
    weights[nonroot] = off
    sizes: tuple[int, ...]
    if kind == "star":
        # every path has one edge: no two nodes of a Jordan chain (always diagonalizable)
        block_values, sizes = lam.copy(), (1,) * n
    elif kind == "line" and n > 1 and np.all(off != 0):
        # −margin on every non-root node, each listening to the previous one: one chain
        block_values, sizes = np.array([0.0, lam[nonroot[0]]], dtype=np.complex128), (1, n - 1)
    else:
        block_values, sizes = _jordan_blocks(parent, order, lam, weights)
    if len(sizes) < n:
        eigenvalues = np.repeat(block_values, sizes)
    else:  # diagonalizable: node order
        eigenvalues, block_values = lam.copy(), lam.copy()
    return StructuredLoop(
        closed_loop=M,
        eigenvalues=eigenvalues,
        kind=kind,
        parent=parent,
        root=root,
        block_sizes=sizes,
        formation=f,
        order=order,
        block_eigenvalues=block_values,
    )


def star(f: Any, eigenvalues: Any = None, *, root: int = 0, margin: float = 1.0) -> StructuredLoop:
    """Star closed loop: every agent listens to the root only (eq. (star eig), Prop. 2).

    Parameters
    ----------
    f : (n,) array_like
        Formation configuration; ``f[root]`` must be nonzero.
    eigenvalues : array_like, optional
        ``(n,)`` with 0 at the root, or ``(n − 1,)`` for the other nodes in
        index order.  Default ``−margin`` for every non-root node (repeated
        eigenvalues are fine: a star is always diagonalizable).
    root : int
        The leader (0-based).
    margin : float
        Default convergence rate.

    Returns
    -------
    StructuredLoop
        ``M[i, i] = λ_i``, ``M[i, root] = −λ_i f_i / f_root``, root row zero.

    Raises
    ------
    InvalidInputError
        ``f[root] = 0`` (``details["nodes"]`` names it), wrong lengths,
        non-finite input, ``margin ≤ 0``.

    Notes
    -----
    O(n) time and memory.

    Examples
    --------
    >>> loop = star([1, 2, 3])
    >>> loop.closed_loop.toarray().real
    array([[ 0.,  0.,  0.],
           [ 2., -1.,  0.],
           [ 3.,  0., -1.]])
    """
    vec = _formation(f)
    n = vec.size
    r = _node("root", root, n)
    lam = _node_eigenvalues(eigenvalues, n, r, _margin(margin))
    parent = np.full(n, r, dtype=np.int64)
    parent[r] = -1
    order = np.concatenate([[r], np.delete(np.arange(n), r)])
    return _tree_loop(vec, parent, r, lam, "star", order)


def line(f: Any, *, margin: float = 1.0, order: Sequence[int] | None = None) -> StructuredLoop:
    """Directed line closed loop ``order[0] → order[1] → …`` (eq. (line eig), Prop. 4).

    ``M[i, i] = −margin``, ``M[i, prev(i)] = margin · f_i / f_prev(i)``, root row
    zero (docs/theory.md §4 with ``margin = 1``; docs/theory.md §10 for the Jordan-chain sign).
    The eigenvalue ``−margin`` is repeated with a single Jordan block of size
    ``n − 1``: the loop is strongly non-normal, so do not trust a dense
    eigen-solve of it.

    Parameters
    ----------
    f : (n,) array_like
        Formation; nonzero on every node except the last of the line.
    margin : float
        The repeated eigenvalue is ``−margin``.
    order : sequence of int, optional
        A permutation of ``0..n-1``: the line's nodes from the root down.
        Default ``0, 1, …, n − 1``.

    Raises
    ------
    InvalidInputError
        ``f`` zero on an inner node (named), ``order`` not a permutation, …

    Notes
    -----
    O(n) time and memory.
    """
    vec = _formation(f)
    n = vec.size
    s = _margin(margin)
    if order is None:
        seq = np.arange(n, dtype=np.int64)
    else:
        try:
            seq = np.asarray(order)
        except (TypeError, ValueError) as err:
            raise InvalidInputError(f"order must be a permutation of 0..{n - 1}: {err}") from err
        if (
            seq.ndim != 1
            or seq.size != n
            or not np.issubdtype(seq.dtype, np.integer)
            or not np.array_equal(np.sort(seq), np.arange(n))
        ):
            raise InvalidInputError(
                f"order must be a permutation of 0..{n - 1} (each agent once, root first), "
                f"got {np.asarray(order).tolist()[:20]}."
            )
        seq = seq.astype(np.int64)
    parent = np.empty(n, dtype=np.int64)
    parent[seq[0]] = -1
    parent[seq[1:]] = seq[:-1]
    lam = np.full(n, -s, dtype=np.complex128)
    lam[seq[0]] = 0.0
    return _tree_loop(vec, parent, int(seq[0]), lam, "line", seq)


def tree(
    f: Any,
    parent: Any,
    eigenvalues: Any = None,
    *,
    root: int | None = None,
    margin: float = 1.0,
) -> StructuredLoop:
    """Closed loop on any directed spanning tree (docs/theory.md §4).

    ``M[i, i] = λ_i``, ``M[i, parent[i]] = −λ_i f_i / f_parent[i]``, root row
    zero.  ``M f = 0``, and in a topological order ``M`` is lower triangular,
    so its eigenvalues are ``{0} ∪ {λ_i}``: with ``Re λ_i < 0`` Problem 1 holds
    whatever the tree.

    Parameters
    ----------
    f : (n,) array_like
        Formation; nonzero on every node that is someone's parent.
    parent : (n,) array_like of int
        ``parent[i]`` is the node agent ``i`` listens to; ``−1`` for the root.
    eigenvalues : array_like, optional
        ``(n,)`` with 0 at the root, or ``(n − 1,)`` for the non-root nodes in
        index order; default ``−margin`` everywhere.  Equal eigenvalues on a
        parent and a descendant give Jordan blocks (reported in
        ``block_sizes``); the loop still converges.
    root : int, optional
        Must be the node with ``parent == −1`` (checked).
    margin : float
        Default convergence rate.

    Raises
    ------
    InvalidInputError
        ``parent`` not a tree (several or no roots, a cycle — the nodes are
        named), ``f`` zero on an internal node, wrong lengths.

    Notes
    -----
    O(n) time and memory (a breadth-first order from the root).
    """
    vec = _formation(f)
    n = vec.size
    par = _parent_array(parent, n)
    roots = np.flatnonzero(par == -1)
    if roots.size != 1:
        raise InvalidInputError(
            f"parent must mark exactly one root with −1, found {roots.size} "
            f"({roots[:20].tolist()}).",
            nodes=roots.tolist(),
        )
    r = int(roots[0])
    if root is not None and _node("root", root, n) != r:
        raise InvalidInputError(
            f"root = {root} but parent marks node {r} as the root (parent[{r}] = −1); "
            "they must agree.",
            nodes=[int(root), r],
        )
    lam = _node_eigenvalues(eigenvalues, n, r, _margin(margin))
    kind = "tree"
    return _tree_loop(vec, par, r, lam, kind)


def cycle(f: Any, *, margin: float | None = None) -> StructuredLoop:
    """Cyclic closed loop ``0 ← 1 ← 2 ← … ← n−1 ← 0`` (eq. (cyclic eig), Prop. 3).

    ``M[i, i] = −s``, ``M[i, (i+1) mod n] = s f_i / f_{i+1}``, so that
    ``D⁻¹ M D = s (P − I)`` with ``D = diag(f)``: circulant, eigenvalues
    ``s (ωᵏ − 1)``, ``ω = e^{2πj/n}``, all simple.

    Parameters
    ----------
    f : (n,) array_like
        Formation; every entry nonzero; ``n ≥ 2``.
    margin : float, optional
        Desired convergence rate ``s (1 − cos 2π/n)``; default ``s = 1`` (the
        paper's).  A cycle converges slowly for large ``n`` (rate ≈ 2π²s/n²).

    Raises
    ------
    InvalidInputError
        ``f`` has a zero (named), ``n < 2``, ``margin ≤ 0``.

    Notes
    -----
    O(n) time and memory.
    """
    vec = _formation(f)
    n = vec.size
    if n < 2:
        raise InvalidInputError("a cycle needs at least two agents; use star or line for one.")
    _require_nonzero(f=vec, nodes=np.arange(n), why="the cycle (M[i, i+1] = s f_i / f_i+1)")
    gap = 1.0 - np.cos(2.0 * np.pi / n)
    s = 1.0 if margin is None else _margin(margin) / gap
    nodes = np.arange(n)
    nxt = (nodes + 1) % n
    fs = divide_exactly(vec, power_of_two_scale(vec))  # exact: only ratios of f matter
    # row i stores (i, i) = −s and (i, i+1 mod n) = s fᵢ/f_{i+1}, columns ascending
    diag_first = nodes < nxt
    indices = np.empty(2 * n, dtype=np.int64)
    indices[0::2] = np.where(diag_first, nodes, nxt)
    indices[1::2] = np.where(diag_first, nxt, nodes)
    off = (s * fs / fs[nxt]).astype(np.complex128)
    diag = np.full(n, -s, dtype=np.complex128)
    data = np.empty(2 * n, dtype=np.complex128)
    data[0::2] = np.where(diag_first, diag, off)
    data[1::2] = np.where(diag_first, off, diag)
    M = csr_from_parts(data, indices, np.arange(0, 2 * n + 1, 2), (n, n))
    eigenvalues = s * (np.exp(2j * np.pi * np.arange(n) / n) - 1.0)
    eigenvalues[0] = 0.0
    return StructuredLoop(
        closed_loop=M,
        eigenvalues=eigenvalues,
        kind="cycle",
        parent=None,
        root=None,
        block_sizes=(1,) * n,
        formation=vec,
        order=None,
        block_eigenvalues=eigenvalues.copy(),
        scale=float(s),
    )


# ---------------------------------------------------------------------------
# spanning trees of an allowed graph


def spanning_tree(
    n: int, edges: Iterable[Sequence[int]], *, root: int | None = None
) -> tuple[np.ndarray, int]:
    """A breadth-first spanning arborescence of an allowed communication graph.

    Parameters
    ----------
    n : int
        Number of agents.
    edges : iterable of (source, target)
        Allowed edges: ``target`` may listen to ``source``.
    root : int, optional
        Preferred root.  Used when it reaches every node; otherwise the
        smallest-index node that does.

    Returns
    -------
    parent : ndarray of int64
        ``parent[root] == −1``; feed it to :func:`tree`.
    root : int

    Raises
    ------
    InfeasibleDesignError
        No node reaches every node, so no formation design with these edges
        exists (docs/theory.md §6).  ``details["nodes"]`` names the nodes that the
        best candidate root (reported as ``details["root"]``) does not reach.
    InvalidInputError
        Edge indices outside ``0..n-1``.

    Notes
    -----
    O(n + |E|): strongly connected components to find the roots, one BFS.
    """
    n = as_count("n", n)
    try:
        pairs = np.asarray(
            edges if isinstance(edges, np.ndarray) else list(edges), dtype=np.int64
        ).reshape(-1, 2)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"edges must be (source, target) pairs of integers: {err}") from err
    if pairs.size and (pairs.min() < 0 or pairs.max() >= n):
        bad = pairs[(pairs.min(axis=1) < 0) | (pairs.max(axis=1) >= n)]
        raise InvalidInputError(
            f"edge indices must lie in 0..{n - 1}, got {bad[:10].tolist()}.",
            edges=bad.tolist(),
        )
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    if root is not None:
        root = _node("root", root, n)
    adjacency = sp.csr_array(
        (np.ones(pairs.shape[0], dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(n, n)
    )
    # roots are the members of the unique source component of the condensation
    _, labels = connected_components(adjacency, directed=True, connection="strong")
    crossing = labels[pairs[:, 0]] != labels[pairs[:, 1]]
    entered = np.zeros(int(labels.max()) + 1, dtype=bool)
    entered[labels[pairs[crossing, 1]]] = True
    sources = np.flatnonzero(~entered)
    if sources.size == 1:
        members = np.flatnonzero(labels == sources[0])
        chosen = root if root is not None and labels[root] == sources[0] else int(members[0])
        _, pred = breadth_first_order(adjacency, chosen, directed=True)
        parent = np.asarray(pred, dtype=np.int64)
        parent[parent < 0] = -1
        parent[chosen] = -1
        return parent, chosen
    # no spanning tree: report what the best candidate misses
    candidates = [root] if root is not None else []
    for c in sources.tolist():
        candidates.append(int(np.flatnonzero(labels == c)[0]))
    best, best_reached = candidates[0], np.zeros(0, dtype=np.int64)
    for c in candidates:
        reached = breadth_first_order(adjacency, c, directed=True, return_predecessors=False)
        if reached.size > best_reached.size:
            best, best_reached = c, reached
    missed = np.setdiff1d(np.arange(n), best_reached)
    raise InfeasibleDesignError(
        f"the allowed edges contain no directed spanning tree: no agent reaches every other "
        f"({sources.size} groups receive nothing from outside). From agent {best}, node(s) "
        f"{missed[:20].tolist()} cannot be reached; allow an edge into each such group.",
        nodes=missed.tolist(),
        root=int(best),
    )


# ---------------------------------------------------------------------------
# the gain


def _canonical_csr(M: Any) -> sp.csr_array:
    """``M`` as a canonical CSR array (sorted indices, no duplicates), not copied when it is one."""
    csr = M if isinstance(M, sp.csr_array) else sp.csr_array(M)
    if not csr.has_canonical_format:
        csr = csr.copy()
        csr.sum_duplicates()
    return csr


def _diagonal_parts(M: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(indptr, indices, data, rows)`` of ``M`` in canonical CSR with every diagonal entry
    stored (zeros inserted); fresh arrays, ``rows`` the row of each stored entry."""
    csr = _canonical_csr(M)
    n = csr.shape[0]
    indptr = csr.indptr.astype(np.int64)
    indices = csr.indices.astype(np.int64)
    data = csr.data.copy()
    rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr))
    have = np.zeros(n, dtype=bool)
    have[rows[indices == rows]] = True
    missing = np.flatnonzero(~have)
    if missing.size:
        keys = rows * n + indices  # sorted: canonical CSR
        pos = np.searchsorted(keys, missing * n + missing)
        indices = np.insert(indices, pos, missing)
        data = np.insert(data, pos, 0)
        rows = np.insert(rows, pos, missing)
        added = np.zeros(n + 1, dtype=np.int64)
        added[missing + 1] = 1
        indptr = indptr + np.cumsum(added)
    return indptr, indices, data, rows


def scaled_plus_diagonal(
    M: Any, scale: np.ndarray, add: np.ndarray, *, dtype: Any = None
) -> sp.csr_array:
    """``diag(scale) · M + diag(add)`` for a sparse ``M`` in O(n + nnz), no sparse product.

    Used for ``F = B⁻¹ (M − A)`` and ``M = A + B F`` with diagonal agents.  The
    result has the stored pattern of ``M`` plus the diagonal, in canonical order
    (so two calls on the same ``M`` give the same pattern).
    """
    indptr, indices, data, rows = _diagonal_parts(M)
    if dtype is None:
        dtype = np.result_type(data.dtype, scale.dtype, add.dtype)
    data = data.astype(dtype, copy=False)
    data *= scale[rows]
    diag = indices == rows
    data[diag] += add[rows[diag]]
    return sp.csr_array((data, indices, indptr), shape=M.shape)


def gain_from_closed_loop(agents: Agents, closed_loop: Any) -> sp.csr_array | np.ndarray:
    """The gain ``F = B⁻¹ (M − A)`` that realises a closed loop ``M``.

    Parameters
    ----------
    agents : Agents
        Diagonal (``a``, ``b``) or full (``A``, ``B`` with ``B`` square and
        invertible: every agent has its own input, Theorem 3).
    closed_loop : (n, n) array_like or scipy.sparse array

    Returns
    -------
    scipy.sparse.csr_array or ndarray
        Sparse for diagonal agents — ``F[i, j] = (M[i, j] − a_i δ_ij) / b_i``,
        the pattern of ``M`` plus the diagonal — never densified; dense for
        full ``A``, ``B``.

    Raises
    ------
    InvalidInputError
        Shapes disagree, some ``b_i = 0`` (named), ``B`` not square or singular.

    Notes
    -----
    O(n + nnz) for diagonal agents; one LU of ``B`` (O(n³)) for full agents.
    """
    n = agents.n
    if closed_loop.shape != (n, n):
        raise InvalidInputError(
            f"closed_loop must be {n}×{n} to match the agents, got shape {closed_loop.shape}."
        )
    if agents.is_diagonal:
        assert agents.a is not None and agents.b is not None
        a, b = agents.a, agents.b
        zero = np.flatnonzero(b == 0)
        if zero.size:
            raise InvalidInputError(
                f"b is zero at agent(s) {zero[:20].tolist()}: those agents have no input, so "
                "no gain can place their closed-loop row; give every agent a nonzero b "
                "(or use full A, B with topology='custom').",
                nodes=zero.tolist(),
            )
        dtype = np.result_type(closed_loop.dtype, a.dtype, b.dtype)
        # F = diag(1/b) (M − diag(a)), row scaling on the stored entries
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            inv_b = 1.0 / b
            if np.all(np.isfinite(inv_b)):
                F = scaled_plus_diagonal(closed_loop, inv_b, -a / b, dtype=dtype)
            else:
                # a subnormal bᵢ: 1/bᵢ overflows, but (M − aᵢ)/bᵢ may not
                F = scaled_plus_diagonal(closed_loop, np.ones_like(b), -a, dtype=dtype)
                F.data /= np.repeat(b, np.diff(F.indptr))
        _require_finite_gain(F.data, np.repeat(np.arange(n), np.diff(F.indptr)), b)
        F.eliminate_zeros()
        return F
    assert agents.A is not None and agents.B is not None
    A, B = agents.A, agents.B
    if B.shape != (n, n):
        raise InvalidInputError(
            f"a structured closed loop needs one input per agent (B square, n×n), got B of "
            f"shape {B.shape}; with fewer inputs use topology='custom' with eigenvectors in "
            "the achievable set (designer.check_conditions, designer.achievable_formations)."
        )
    dense = closed_loop.toarray() if sp.issparse(closed_loop) else np.asarray(closed_loop)
    singular = sla.svdvals(B)
    if not singular[-1] > 1e-13 * singular[0]:
        raise InvalidInputError(
            "B is singular (or numerically so, cond(B) > 1e13): some agent has no independent "
            "input, so F = B⁻¹(M − A) does not exist; use topology='custom' with achievable "
            "eigenvectors instead."
        )
    with np.errstate(over="ignore", invalid="ignore"):
        F_dense = np.linalg.solve(B, dense - A)
    bad = ~np.isfinite(F_dense)
    if bad.any():
        raise InvalidInputError(
            "the gain F = B⁻¹(M − A) overflows double precision: B is too small (smallest "
            f"singular value ≈ {singular[-1]:.3g}) for this closed loop; rescale the inputs "
            "(u' = s·u) or the states.",
            nodes=np.flatnonzero(bad.any(axis=1)).tolist(),
        )
    return F_dense


def _require_finite_gain(data: np.ndarray, rows: np.ndarray, b: np.ndarray) -> None:
    """Name the agents whose gain row overflowed (|bᵢ| too small for ``M − A``)."""
    bad = ~np.isfinite(data)
    if not bad.any():
        return
    agents = np.unique(rows[bad])
    shown = ", ".join(f"{int(i)} (b = {b[i]:.3g})" for i in agents[:10].tolist())
    raise InvalidInputError(
        f"b is too close to zero at agent(s) {shown}: the gain F = (M − A)/b overflows double "
        "precision there. Rescale those agents' inputs (u' = s·u), or the time and states.",
        nodes=agents.tolist(),
    )
