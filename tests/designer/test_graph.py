"""designer.graph: edges, roots, kinds, and Theorem 2's predictor."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import (
    IllConditionedError,
    InvalidInputError,
    assign,
    edge_coefficients,
    edge_offsets,
    graph_of,
    predict_edges,
)
from designer.jordan import jordan_matrix
from tests import paper_data as P


def _matrix_from_edges(n, edges, diag=-1.0):
    M = np.diag(np.full(n, diag)).astype(complex)
    for s, t in edges:
        M[t, s] = 1.0 + 0.5j
    return M


@pytest.mark.parametrize(
    ("n", "edges", "kind", "roots"),
    [
        (4, [(0, 1), (0, 2), (0, 3)], "star", (0,)),
        (4, [(2, 0), (2, 1), (2, 3)], "star", (2,)),
        (4, [(0, 1), (1, 2), (2, 3), (3, 0)], "cycle", (0, 1, 2, 3)),
        (4, [(0, 1), (1, 2), (2, 3)], "line", (0,)),
        (4, [(3, 2), (2, 1), (1, 0)], "line", (3,)),
        (5, [(0, 1), (0, 2), (1, 3), (1, 4)], "tree", (0,)),
        (4, [(0, 1), (1, 2), (2, 3), (0, 3)], "general", (0,)),
        (4, [(0, 1), (2, 3)], "general", ()),
        (3, [], "general", ()),
    ],
    ids=["star", "star-root2", "cycle", "line", "line-reversed", "tree", "dag", "forest", "empty"],
)
def test_kinds_and_roots(n, edges, kind, roots):
    g = graph_of(_matrix_from_edges(n, edges))
    assert g.kind == kind
    assert g.roots == roots
    assert g.has_spanning_tree == bool(roots)
    assert sorted(g.edges) == sorted(edges)


def test_roots_agree_with_networkx():
    rng = np.random.default_rng(0)
    for _ in range(30):
        n = int(rng.integers(2, 9))
        M = (rng.random((n, n)) < 0.25) * rng.normal(size=(n, n))
        g = graph_of(M)
        G = g.to_networkx()
        expected = tuple(v for v in G if len(nx.descendants(G, v)) == n - 1)
        assert g.roots == expected
        assert set(G.edges) == set(g.edges)


def test_weights_and_edge_direction():
    M = np.array([[0, 0, 0], [2 + 1j, -1, 0], [0, 3, -1]])
    g = graph_of(M)
    assert g.edges == [(0, 1), (1, 2)]  # M[1, 0] ≠ 0: agent 1 uses agent 0's state
    np.testing.assert_array_equal(g.weights, [2 + 1j, 3])
    assert g.has_edge(0, 1) and not g.has_edge(1, 0)
    assert g.to_networkx().edges[0, 1]["weight"] == 2 + 1j


def test_relative_zero_tolerance():
    M = np.array([[0, 1e-8], [1e6, -1.0]])
    g = graph_of(M)  # 1e-8 ≤ 1e-9 · 1e6: a zero
    assert g.edges == [(0, 1)]
    assert set(graph_of(M, tol=1e-16).edges) == {(0, 1), (1, 0)}
    assert g.tolerance == 1e-9


def test_sparse_and_dense_give_the_same_graph():
    rng = np.random.default_rng(1)
    M = (rng.random((12, 12)) < 0.2) * (rng.normal(size=(12, 12)) + 1j)
    dense = graph_of(M)
    sparse = graph_of(sp.csr_array(M))
    assert dense.edges == sparse.edges
    assert dense.roots == sparse.roots and dense.kind == sparse.kind
    np.testing.assert_array_equal(dense.weights, sparse.weights)


def test_two_rooted():
    M = _matrix_from_edges(5, [(0, 2), (1, 2), (0, 3), (1, 4)])
    g = graph_of(M)
    assert g.roots == () and not g.has_spanning_tree
    assert g.is_k_rooted([0, 1]) and g.rooted_count == 2
    assert not g.is_k_rooted([0])


def test_graph_of_rejects_non_square():
    with pytest.raises(InvalidInputError, match="square"):
        graph_of(np.zeros((2, 3)))


# ---------------------------------------------------------------------------
# Theorem 2


PREDICT = [
    ("square", P.SQUARE_EIG, P.SQUARE_V, P.SQUARE_CLOSED_LOOP),
    ("example2", P.EXAMPLE2_EIG, P.EXAMPLE2_V, P.EXAMPLE2_F),
    ("F2prime", P.CONSENSUS_FAST_EIG, P.CONSENSUS_FAST_V, P.CONSENSUS_FAST_F),
]


@pytest.mark.parametrize(("eig", "V", "M"), [p[1:] for p in PREDICT], ids=[p[0] for p in PREDICT])
def test_predict_edges_on_the_paper(eig, V, M):
    # with A = 0, B = I the closed loop is the printed gain
    assert predict_edges(eig, V).edges == graph_of(M).edges


def test_predictor_ignores_the_agents():
    # Theorem 2: the graph depends only on the eigenstructure, not on (A, B)
    g = predict_edges(P.PENTAGON_EIG, P.PENTAGON_V)
    assert g.edges == assign(P.SEC7_A, P.SEC7_B, P.PENTAGON_EIG, P.PENTAGON_V).graph.edges


def test_edge_coefficients_of_example2():
    # docs/theory.md §6: c for the paper's entry (2,4) — source 3, target 1 — is
    # (0, −0.5, 0, 0, 0.5)
    c = edge_coefficients(P.EXAMPLE2_V, [(3, 1)])
    np.testing.assert_allclose(c[0], [0, -0.5, 0, 0, 0.5], atol=1e-14)
    # and M[i, j] = c_ij · λ for every pair
    pairs = [(j, i) for i in range(5) for j in range(5)]
    C = edge_coefficients(P.EXAMPLE2_V, pairs)
    want = np.array([P.EXAMPLE2_F[i, j] for j, i in pairs])
    np.testing.assert_allclose(C @ P.EXAMPLE2_EIG, want, atol=1e-12)


@settings(max_examples=30)
@given(st.integers(2, 7), st.integers(0, 2**32 - 1))
def test_jordan_closed_loop_is_affine_in_the_eigenvalues(n, seed):
    rng = np.random.default_rng(seed)
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    sizes = [1, n - 1] if n > 2 else [2]
    lam0, lam1 = complex(rng.normal(), rng.normal()), complex(rng.normal(), rng.normal())
    eig = np.array([lam0] + [lam1] * (n - 1)) if n > 2 else np.array([lam0, lam0])
    M = V @ jordan_matrix(eig, np.array(sizes)) @ np.linalg.inv(V)
    pairs = [(j, i) for i in range(n) for j in range(n)]
    C = edge_coefficients(V, pairs)
    d = edge_offsets(V, pairs, sizes)
    got = C @ eig + d
    want = np.array([M[i, j] for j, i in pairs])
    np.testing.assert_allclose(got, want, atol=1e-8 * np.abs(M).max() * np.linalg.cond(V))


def test_predictor_errors():
    with pytest.raises(IllConditionedError):
        predict_edges([0, -1], np.ones((2, 2)))
    with pytest.raises(InvalidInputError, match="square"):
        predict_edges([0, -1], np.ones((2, 3)))
    with pytest.raises(InvalidInputError, match="0..1"):
        edge_coefficients(np.eye(2), [(0, 2)])


# --- review F6: the true number of source components, not the listed 64


@pytest.mark.parametrize("n", [3, 64, 65, 100])
def test_rooted_count_is_the_true_number_of_source_components(n):
    import networkx as nx

    g = graph_of(np.zeros((n, n)))  # no edges: every node is its own source component
    assert g.rooted_count == n
    assert len(g.source_components) == min(n, 64)
    # independently: strongly connected components with no edge entering them
    M = -np.eye(n)
    M[1, 0] = 1.0  # 0 → 1: node 1 is no longer a source
    h = graph_of(M)
    cond = nx.condensation(h.to_networkx())
    assert h.rooted_count == sum(1 for v in cond if cond.in_degree(v) == 0) == n - 1


def test_is_k_rooted_is_not_fooled_by_the_truncated_list():
    g = graph_of(np.zeros((65, 65)))  # 65 singleton sources, 64 of them listed
    assert not g.is_k_rooted(range(64))
    assert graph_of(np.zeros((2, 2))).is_k_rooted([0, 1])


def test_is_k_rooted_beyond_the_listed_components():
    """More roots than MAX_LISTED_COMPONENTS: decided from the edges, not the listed 64."""
    n = 100
    assert graph_of(np.zeros((n, n))).is_k_rooted(range(n))
    M = np.zeros((n, n))
    M[1, 0] = 1.0  # 0 → 1: every node but 1 is a root on its own
    g = graph_of(M)
    others = [i for i in range(n) if i != 1]
    assert g.is_k_rooted(others)
    assert not g.is_k_rooted(range(n))  # 1 is entered by an edge
    assert not g.is_k_rooted(others[:-1])  # a source component left out
    assert not g.is_k_rooted([*others[:-1], n])  # no node n


@pytest.mark.parametrize("zeros", [0, 1, 5])
@pytest.mark.parametrize("complex_", [False, True])
def test_dense_complete_pattern_equals_the_sparse_reading(zeros, complex_):
    """A dense closed loop with every off-diagonal entry nonzero (its pattern built by
    arithmetic, its components without a graph search) reads as the same graph as its
    sparse copy (the COO path and csgraph), and as one with a few entries zeroed."""
    n = 40  # above SMALL_GRAPH_N: the large-graph paths
    rng = np.random.default_rng(zeros + 10 * complex_)
    M = rng.normal(size=(n, n)) + (1j * rng.normal(size=(n, n)) if complex_ else 0)
    F = rng.normal(size=(n, n))
    for _ in range(zeros):
        i, j = rng.integers(0, n, 2)
        M[i, j] = 0.0 if i != j else M[i, j]
        F[j, i] = 0.0
    dense, sparse = graph_of(M, F), graph_of(sp.csr_array(M), sp.csr_array(F))
    assert np.array_equal(dense.sources, sparse.sources)
    assert np.array_equal(dense.targets, sparse.targets)
    assert np.array_equal(dense.weights, sparse.weights)
    assert dense.sources.dtype == dense.targets.dtype == np.int64
    assert dense.roots == sparse.roots and dense.kind == sparse.kind == "general"
    assert dense.source_components == sparse.source_components
    assert dense.communication_edges == sparse.communication_edges
    assert set(dense.edges) == {(j, i) for i in range(n) for j in range(n) if i != j and M[i, j]}
    if zeros == 0:
        assert dense.roots == tuple(range(n))
