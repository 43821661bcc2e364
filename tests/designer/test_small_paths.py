"""The small-n fast paths pinned against the general paths (issue 8, item 3: load).

Below a size threshold the designer takes cheaper routes that must give the same
results as the general ones: graphs from dense reachability instead of csgraph
(``graph.SMALL_GRAPH_N``), solves through ``?gesv`` instead of a reused LU
(``_linalg.SMALL_SOLVE_N``), small sparse matrices read densely.  Each test
runs a design both ways — the general way by setting the thresholds to 0 — and
compares graphs (edge sets, roots, source components, kind) exactly and
numbers to rounding; graph facts are also checked against networkx.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from contextlib import contextmanager
from unittest import mock

import networkx as nx
import numpy as np
import scipy.sparse as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from designer import (
    assign,
    circular_motion,
    formation,
    graph_of,
    predict_edges,
    rigid_formation,
)
from designer.agents import Agents
from designer.topologies import gain_from_closed_loop, scaled_plus_diagonal

graph_module = importlib.import_module("designer.graph")
linalg_module = importlib.import_module("designer._linalg")
formations_module = importlib.import_module("designer.structural_checks")
checks_module = importlib.import_module("designer._checks")


@contextmanager
def general_paths() -> Iterator[None]:
    """Every size threshold at 0: the designer takes its general (large-n) paths."""
    with (
        mock.patch.object(graph_module, "SMALL_GRAPH_N", 0),
        mock.patch.object(formations_module, "SMALL_GRAPH_N", 0),
        mock.patch.object(formations_module, "SMALL_DESIGN_N", 0),
        mock.patch.object(linalg_module, "SMALL_SOLVE_N", 0),
    ):
        yield


def same_graph(g, h, weights_atol: float = 0.0) -> None:
    """Equal graphs; the weights exactly (the same closed loop) or to ``weights_atol``."""
    assert g.n == h.n
    assert g.edges == h.edges
    assert g.communication_edges == h.communication_edges
    np.testing.assert_allclose(g.weights, h.weights, rtol=0, atol=weights_atol)
    assert g.roots == h.roots
    assert g.source_components == h.source_components
    assert g.kind == h.kind


def same_graph_unless_at_threshold(g, h, closed_loop: np.ndarray) -> None:
    """Equal graphs, unless an entry of the closed loop sits at the zero threshold."""
    if g.edges == h.edges:  # two solves of the same system: weights to rounding
        same_graph(g, h, weights_atol=1e-10 * max(1.0, float(np.abs(closed_loop).max())))
        return
    thr = graph_module.zero_threshold(closed_loop)
    assert np.any(np.abs(np.abs(closed_loop) - thr) <= 1e-6 * thr)


def networkx_source_components(n: int, edges: list[tuple[int, int]]) -> list[tuple[int, ...]]:
    """Source components from networkx's condensation, ordered by smallest member."""
    g = nx.DiGraph()
    g.add_nodes_from(range(n))
    g.add_edges_from(edges)
    c = nx.condensation(g)
    sources = [c.nodes[k]["members"] for k in c.nodes if c.in_degree(k) == 0]
    return sorted(tuple(sorted(m)) for m in sources)


@st.composite
def sparse_patterns(draw, max_n: int = 40):
    """A random n×n complex matrix with a random pattern (diagonal included or not)."""
    n = draw(st.integers(1, max_n))
    density = draw(st.sampled_from([0.0, 0.05, 0.15, 0.4, 1.0]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    mask = rng.random((n, n)) < density
    values = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    # a few entries just above and below the relative zero threshold
    values[rng.random((n, n)) < 0.05] *= 1e-12
    return np.where(mask, values, 0.0)


@settings(max_examples=150)
@given(sparse_patterns())
def test_graph_of_small_path_equals_general_path(M):
    fast = graph_of(M, M)
    fast_sparse = graph_of(sp.csr_array(M), sp.coo_array(M))
    with general_paths():
        general = graph_of(M, M)
        general_sparse = graph_of(sp.csr_array(M), sp.coo_array(M))
    same_graph(fast, general)
    same_graph(fast_sparse, general_sparse)
    same_graph(fast, fast_sparse)
    # and both agree with networkx
    n = M.shape[0]
    expected = networkx_source_components(n, fast.edges)
    assert list(fast.source_components) == expected[: graph_module.MAX_LISTED_COMPONENTS]
    if n > 1:
        reach_all = [r for r in range(n) if len(nx.descendants(fast.to_networkx(), r)) == n - 1]
        assert list(fast.roots) == reach_all


def test_graph_thresholds_cover_the_boundary():
    # a directed line: its reachability needs n − 1 steps, the longest path there is
    for n in (graph_module.SMALL_GRAPH_N, graph_module.SMALL_GRAPH_N + 1):
        M = np.diag(np.ones(n - 1), -1)  # edge i → i + 1
        g = graph_of(M)
        assert g.roots == (0,)
        assert g.kind == "line"
        reverse = graph_of(M.T)
        assert reverse.roots == (n - 1,)


def test_duplicate_entries_of_small_sparse_input_are_summed():
    # COO input with a duplicate that cancels: no edge
    M = sp.coo_array(([1.0, -1.0, 2.0], ([1, 1, 2], [0, 0, 0])), shape=(3, 3))
    g = graph_of(M)
    with general_paths():
        h = graph_of(M)
    same_graph(g, h)
    assert g.edges == [(0, 2)]


@st.composite
def eigenstructures(draw, max_n: int = 8):
    n = draw(st.integers(2, max_n))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    if draw(st.booleans()):  # a sparse V: zeros in the closed loop, so a real graph
        V = V * (rng.random((n, n)) < 0.5) + np.eye(n)
    lam = -rng.uniform(0.5, 3.0, size=n) + 1j * rng.normal(size=n)
    a = rng.normal(size=n)
    b = rng.uniform(0.5, 2.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    full_B = draw(st.booleans())
    B = rng.normal(size=(n, n)) if full_B else np.diag(b)
    return np.diag(a), B, lam, V


@settings(max_examples=60)
@given(eigenstructures())
def test_assign_and_predict_small_solves_equal_general_solves(data):
    A, B, lam, V = data
    assume(np.linalg.cond(V) < 1e8)
    fast = assign(A, B, lam, V)
    predicted = predict_edges(lam, V)
    with general_paths():
        general = assign(A, B, lam, V)
        predicted_general = predict_edges(lam, V)
    scale = max(1.0, float(np.abs(general.gain).max()))
    np.testing.assert_allclose(fast.gain, general.gain, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(fast.closed_loop, general.closed_loop, rtol=0, atol=1e-10 * scale)
    assert abs(fast.residual - general.residual) <= 1e-12
    assert fast.condition == general.condition  # the same LU and ?gecon
    assert fast.is_real == general.is_real
    # each graph from its own closed loop: the same unless an entry sits at the threshold
    same_graph_unless_at_threshold(fast.graph, general.graph, general.closed_loop)
    same_graph_unless_at_threshold(predicted, predicted_general, general.closed_loop)
    assert predicted.edges == general.graph.edges or predicted.edges == fast.graph.edges


@st.composite
def diagonal_agents(draw, max_n: int = 12):
    n = draw(st.integers(2, max_n))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n) * draw(st.sampled_from([1.0, 1e6]))
    b = rng.uniform(0.2, 3.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    return a, b, f, seed


@settings(max_examples=60)
@given(diagonal_agents(), st.sampled_from(["star", "line", "cycle", "tree"]))
def test_structured_designs_small_path_equals_general_path(agents, topology):
    a, b, f, seed = agents
    n = a.size
    options: dict = {"topology": topology}
    if topology == "tree":
        rng = np.random.default_rng(seed)
        parent = np.array([-1] + [int(rng.integers(0, i)) for i in range(1, n)])
        options["parent"] = parent
    fast = formation(a, b, f, **options)
    with general_paths():
        general = formation(a, b, f, **options)
    same_graph(fast.graph, general.graph)
    for x, y in ((fast.gain, general.gain), (fast.closed_loop, general.closed_loop)):
        np.testing.assert_array_equal(x.toarray(), y.toarray())
    v, w = fast.verification, general.verification
    assert v.converges == w.converges
    assert v.method == w.method
    assert v.notes == w.notes
    assert v.margin == w.margin
    # M f is summed in another order on the dense array (BLAS): equal to a few roundings
    eps = float(np.finfo(float).eps)
    assert abs(v.formation_residual - w.formation_residual) <= 4 * n * eps
    assert abs(v.residual - w.residual) <= 1e-15 * max(1.0, w.residual)
    assert (v.left_eigenvector is None) == (w.left_eigenvector is None)
    if v.left_eigenvector is not None:
        np.testing.assert_array_equal(v.left_eigenvector, w.left_eigenvector)
    # the returned sparse arrays: the same stored pattern and dtype as the general path's
    for x, y in ((fast.gain, general.gain), (fast.closed_loop, general.closed_loop)):
        assert sp.issparse(x) and sp.issparse(y) and x.dtype == y.dtype
        xs, ys = sp.csr_array(x), sp.csr_array(y)
        xs.sort_indices()
        ys.sort_indices()
        np.testing.assert_array_equal(xs.indptr, ys.indptr)
        np.testing.assert_array_equal(xs.indices, ys.indices)
        np.testing.assert_array_equal(xs.data, ys.data)


@settings(max_examples=30)
@given(diagonal_agents(max_n=10))
def test_rigid_small_path_equals_general_path(agents):
    a, b, f, _ = agents
    if abs(f[0] - f[1]) < 1e-3:
        f[1] += 1.0
    designs = {
        "rigid": lambda: rigid_formation(a, b, f, 2.0),
        "circular": lambda: circular_motion(a, b, f, 0.7),
    }
    for problem, design in designs.items():
        fast = design()
        with general_paths():
            general = design()
        same_graph(fast.graph, general.graph)
        if problem == "rigid":
            assert fast.graph.is_k_rooted([0, 1])
        for x, y in ((fast.gain, general.gain), (fast.closed_loop, general.closed_loop)):
            assert sp.issparse(x) and sp.issparse(y) and x.dtype == y.dtype
            np.testing.assert_array_equal(x.toarray(), y.toarray())
            np.testing.assert_array_equal(sp.csr_array(x).indices, sp.csr_array(y).indices)
        v, w = fast.verification, general.verification
        assert v.converges == w.converges
        assert v.notes == w.notes
        assert v.margin == w.margin
        eps = float(np.finfo(float).eps)
        assert abs(v.formation_residual - w.formation_residual) <= 4 * a.size * eps


@st.composite
def csr_inputs(draw):
    """Sparse matrices in any state: missing diagonals, duplicates, unsorted, explicit zeros."""
    n = draw(st.integers(1, 12))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    k = int(rng.integers(0, 3 * n + 1))
    rows, cols = rng.integers(0, n, size=k), rng.integers(0, n, size=k)
    vals = rng.normal(size=k) + 1j * rng.normal(size=k)
    vals[rng.random(k) < 0.1] = 0.0
    coo = sp.coo_array((vals, (rows, cols)), shape=(n, n))
    form = draw(st.sampled_from(["coo", "csr", "csr_unsorted"]))
    if form == "coo":
        return coo
    csr = sp.csr_array(coo)
    if form == "csr_unsorted" and csr.nnz:
        csr = sp.csr_array((csr.data[::-1], csr.indices[::-1], csr.indptr), shape=(n, n))
        csr.has_sorted_indices = False  # entries shuffled across rows: not canonical
    return csr


@settings(max_examples=100)
@given(csr_inputs())
def test_scaled_plus_diagonal_is_the_dense_formula(M):
    n = M.shape[0]
    rng = np.random.default_rng(n)
    scale, add = rng.normal(size=n), rng.normal(size=n)
    dense = M.toarray()
    out = scaled_plus_diagonal(M, scale, add)
    np.testing.assert_allclose(out.toarray(), scale[:, None] * dense + np.diag(add), atol=1e-14)
    assert out.has_canonical_format
    # the pattern: M's stored entries (duplicates merged) plus every diagonal entry
    stored = sp.csr_array(M.copy())
    stored.sum_duplicates()
    pattern = set(zip(*stored.nonzero(), strict=True)) | {(i, i) for i in range(n)}
    coo = out.tocoo()
    assert set(zip(coo.row.tolist(), coo.col.tolist(), strict=True)) >= pattern
    assert out.nnz == len(
        {(int(r), int(c)) for r, c in zip(*sp.coo_array(M).coords, strict=True)}
        | {(i, i) for i in range(n)}
    )
    # the input is left alone
    np.testing.assert_array_equal(M.toarray(), dense)


@settings(max_examples=60)
@given(diagonal_agents(max_n=12))
def test_rounding_bound_is_the_entrywise_formula(agents):
    a, b, f, _ = agents
    design = formation(a, b, f, topology="star")
    ag = Agents(a=a, b=b)
    F = gain_from_closed_loop(ag, design.closed_loop)
    M = scaled_plus_diagonal(F, b, a)
    E = formations_module._rounding_bound(ag, F, M)
    u = 0.5 * float(np.finfo(float).eps) * 1.01
    expected = u * (np.abs(b)[:, None] * np.abs(F.toarray()) + np.abs(M.toarray()))
    np.testing.assert_array_equal(E.toarray(), expected)
    assert not np.any(E.data == 0)  # as the sparse sum it replaces: no stored zeros
    # a matrix M of another pattern takes the general sparse sum, with the same formula
    M_other = sp.csr_array(M.toarray() + np.diag(np.ones(a.size - 1), 1))
    E_other = formations_module._rounding_bound(ag, F, M_other)
    expected_other = u * (np.abs(b)[:, None] * np.abs(F.toarray()) + np.abs(M_other.toarray()))
    np.testing.assert_allclose(E_other.toarray(), expected_other, rtol=1e-15, atol=0)


def test_small_solves_agree_with_lu_solves_to_rounding():
    rng = np.random.default_rng(3)
    for n in (1, 4, linalg_module.SMALL_SOLVE_N, linalg_module.SMALL_SOLVE_N + 1):
        V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
        X = rng.normal(size=(n, 3)) + 1j * rng.normal(size=(n, 3))
        factors, _ = linalg_module.factor_eigenvectors(V)
        for trans in (False, True):
            got = linalg_module.solve(V, X, factors, trans=trans)
            mat = V.T if trans else V
            np.testing.assert_allclose(mat @ got, X, atol=1e-10 * np.abs(X).max())
        R = np.triu(rng.normal(size=(n, n))) + 3 * np.eye(n)
        got = linalg_module.solve_triangular(R, X)
        np.testing.assert_allclose(R @ got, X, atol=1e-10 * np.abs(X).max())


@settings(max_examples=100)
@given(st.integers(1, 6), st.integers(0, 2**32 - 1), st.sampled_from([0.0, 0.3, 1.0]))
def test_is_diagonal_is_the_copy_and_clear_definition(n, seed, density):
    rng = np.random.default_rng(seed)
    M = np.diag(rng.normal(size=n)) * (rng.random(n) < 0.7)
    M = M + (rng.random((n, n)) < density * 0.2) * rng.normal(size=(n, n)) * 1e-300
    off = M.copy()
    np.fill_diagonal(off, 0)
    assert checks_module.is_diagonal(M) == (not np.any(off))


def test_numeric_kinds_are_numpys_numbers_and_booleans():
    for t in (bool, np.int8, np.uint64, np.float16, np.float64, np.complex64, np.longdouble,
              np.timedelta64, np.datetime64, np.str_, np.bytes_, object):  # fmt: skip
        dtype = np.dtype(t)
        numeric = np.issubdtype(dtype, np.number) or np.issubdtype(dtype, np.bool_)
        assert (dtype.kind in checks_module._NUMERIC_KINDS) == numeric, dtype


@settings(max_examples=60)
@given(csr_inputs())
def test_csr_from_parts_is_scipys_csr_array(M):
    # canonical index arrays (as the closed forms build them): the same array as scipy's
    # constructor gives, usable by every scipy operation
    canonical = sp.csr_array(M)
    canonical.sum_duplicates()
    fast = linalg_module.csr_from_parts(
        canonical.data, canonical.indices, canonical.indptr, canonical.shape
    )
    reference = sp.csr_array((canonical.data, canonical.indices, canonical.indptr), canonical.shape)
    assert isinstance(fast, sp.csr_array) and fast.shape == reference.shape
    assert fast.dtype == reference.dtype and fast.nnz == reference.nnz
    assert fast.has_canonical_format
    np.testing.assert_array_equal(fast.toarray(), reference.toarray())
    x = np.arange(1, M.shape[0] + 1, dtype=float)
    np.testing.assert_array_equal(fast @ x, reference @ x)
    np.testing.assert_array_equal((fast + fast).toarray(), (reference + reference).toarray())
    np.testing.assert_array_equal(fast.T.toarray(), reference.T.toarray())
    copy = fast.copy()
    copy.eliminate_zeros()
    expected = reference.copy()
    expected.eliminate_zeros()
    np.testing.assert_array_equal(copy.toarray(), expected.toarray())
    assert copy.nnz == expected.nnz
