"""designer.topologies: the closed forms of docs/theory.md §4 against independent recomputation."""

from __future__ import annotations

from fractions import Fraction

import networkx as nx
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import (
    InfeasibleDesignError,
    InvalidInputError,
    StructuredLoop,
    cycle,
    gain_from_closed_loop,
    graph_of,
    line,
    spanning_tree,
    star,
    tree,
)
from designer.agents import Agents

# ---------------------------------------------------------------------------
# independent helpers


def _rank_exact(rows: list[list[Fraction]]) -> int:
    """Rank over the rationals (Gaussian elimination, no rounding)."""
    m = [r[:] for r in rows]
    rank = 0
    for c in range(len(m[0]) if m else 0):
        pivot = next((i for i in range(rank, len(m)) if m[i][c] != 0), None)
        if pivot is None:
            continue
        m[rank], m[pivot] = m[pivot], m[rank]
        for i in range(len(m)):
            if i != rank and m[i][c] != 0:
                factor = m[i][c] / m[rank][c]
                m[i] = [a - factor * b for a, b in zip(m[i], m[rank], strict=True)]
        rank += 1
    return rank


def _jordan_sizes_exact(M: list[list[Fraction]], mu: Fraction) -> list[int]:
    """Jordan block sizes of eigenvalue ``mu`` from exact ranks of (M − μI)ᵏ."""
    n = len(M)
    N = [[M[i][j] - (mu if i == j else 0) for j in range(n)] for i in range(n)]
    power = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    ranks = [n]
    while True:
        power = [[sum(power[i][k] * N[k][j] for k in range(n)) for j in range(n)] for i in range(n)]
        ranks.append(_rank_exact(power))
        if ranks[-1] == ranks[-2]:
            break
    at_least = [ranks[k - 1] - ranks[k] for k in range(1, len(ranks))]  # blocks of size ≥ k
    sizes: list[int] = []
    for k, count in enumerate(at_least):
        nxt = at_least[k + 1] if k + 1 < len(at_least) else 0
        sizes += [k + 1] * (count - nxt)
    return sorted(sizes, reverse=True)


def _is_lower_triangular_in(M: np.ndarray, order: np.ndarray) -> bool:
    P = M[np.ix_(order, order)]
    return bool(np.all(np.triu(P, 1) == 0))


def _check_loop(loop: StructuredLoop, kind: str):
    """Recompute everything from the dense matrix: M f = 0, graph, spectrum, left eigenvector."""
    M = loop.closed_loop.toarray()
    f = loop.formation
    n = M.shape[0]
    assert sp.issparse(loop.closed_loop) and loop.closed_loop.nnz <= 2 * n
    assert np.linalg.norm(M @ f) <= 1e-12 * np.abs(M).max() * np.linalg.norm(f)
    g = graph_of(M)
    assert g.kind == kind
    w = loop.left_eigenvector()
    np.testing.assert_allclose(w @ M, 0, atol=1e-12 * np.abs(M).max() * np.abs(w).max())
    np.testing.assert_allclose(w @ f, 1, atol=1e-12)
    assert sum(loop.block_sizes) == n
    return M, g


def _matched(got, want):
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(np.asarray(got)[:, None] - np.asarray(want)[None, :])
    rows, cols = linear_sum_assignment(cost)
    return cost[rows, cols].max()


# ---------------------------------------------------------------------------
# closed forms against the paper and docs/theory.md §4


def test_star_closed_form_and_parent():
    f = np.array([2, 1j, -1, 3])
    loop = star(f, [0, -1, -2, -3])
    M, g = _check_loop(loop, "star")
    want = np.zeros((4, 4), complex)
    for i, lam in zip(range(1, 4), [-1, -2, -3], strict=True):
        want[i, i] = lam
        want[i, 0] = -lam * f[i] / f[0]
    np.testing.assert_allclose(M, want, atol=1e-15)
    assert loop.kind == "star" and loop.root == 0
    np.testing.assert_array_equal(loop.parent, [-1, 0, 0, 0])
    np.testing.assert_array_equal(loop.eigenvalues, [0, -1, -2, -3])
    assert loop.block_sizes == (1, 1, 1, 1) and loop.margin == 1.0
    assert g.roots == (0,)


def test_star_with_another_root_and_short_eigenvalues():
    loop = star([1, 2, 4], [-5, -6], root=2)
    M = loop.closed_loop.toarray()
    np.testing.assert_allclose(np.diag(M), [-5, -6, 0])
    np.testing.assert_allclose(M[:, 2], [5 * 1 / 4, 6 * 2 / 4, 0])
    assert graph_of(M).roots == (2,)
    np.testing.assert_allclose(loop.left_eigenvector(), [0, 0, 1 / 4])


def test_star_repeated_eigenvalues_stay_diagonalizable():
    loop = star(np.ones(5))  # default −margin everywhere
    assert loop.block_sizes == (1,) * 5
    M = loop.closed_loop.toarray()
    # diagonalizable: geometric multiplicity of −1 is 4
    assert np.linalg.matrix_rank(M + np.eye(5)) == 1


def test_line_is_the_papers_closed_loop():
    # Prop. 4 / docs/theory.md §4 and §10: −1 on the diagonal, f_i / f_{i−1} below it, root row zero
    f = np.exp(2j * np.pi * np.arange(1, 6) / 5)
    loop = line(f)
    M, g = _check_loop(loop, "line")
    want = np.diag(np.r_[0, -np.ones(4)]).astype(complex)
    for i in range(1, 5):
        want[i, i - 1] = f[i] / f[i - 1]
    np.testing.assert_allclose(M, want, atol=1e-15)
    assert loop.block_sizes == (1, 4)
    np.testing.assert_array_equal(loop.eigenvalues, [0, -1, -1, -1, -1])
    # one Jordan block of size 4: rank (M + I)^k = 4, 3, 2, 1, 1
    N = M + np.eye(5)
    ranks = [np.linalg.matrix_rank(np.linalg.matrix_power(N, k)) for k in range(1, 6)]
    assert ranks == [4, 3, 2, 1, 1]
    assert g.edges == [(0, 1), (1, 2), (2, 3), (3, 4)]


def test_line_with_order_and_margin():
    f = np.array([1.0, 2.0, 3.0, 4.0])
    loop = line(f, margin=2.0, order=[3, 1, 0, 2])
    M, g = _check_loop(loop, "line")
    assert loop.root == 3
    assert g.edges == [(3, 1), (1, 0), (0, 2)] or set(g.edges) == {(3, 1), (1, 0), (0, 2)}
    np.testing.assert_allclose(M[1, 3], 2.0 * 2 / 4)
    assert loop.margin == 2.0 and loop.block_sizes == (1, 3)
    assert _is_lower_triangular_in(M, loop.order)


def test_cycle_closed_form_and_spectrum():
    f = np.array([1, 1j, -1, -1j])
    loop = cycle(f)
    M, g = _check_loop(loop, "cycle")
    # docs/theory.md §4: M[i, i] = −1, M[i, i+1] = f_i / f_{i+1}, M[n−1, 0] = f_{n−1} / f_0
    want = -np.eye(4, dtype=complex)
    for i in range(4):
        want[i, (i + 1) % 4] = f[i] / f[(i + 1) % 4]
    np.testing.assert_allclose(M, want, atol=1e-15)
    omega = np.exp(2j * np.pi / 4)
    np.testing.assert_allclose(loop.eigenvalues, omega ** np.arange(4) - 1, atol=1e-15)
    assert _matched(np.linalg.eigvals(M), loop.eigenvalues) < 1e-12
    assert loop.margin == pytest.approx(1.0)


def test_cycle_margin_sets_the_rate():
    n = 7
    loop = cycle(np.exp(1j * np.arange(n)), margin=0.5)
    got = np.linalg.eigvals(loop.closed_loop.toarray())
    rate = -np.sort(got.real)[-2]  # largest real part after the zero
    assert rate == pytest.approx(0.5, rel=1e-10)
    assert loop.margin == pytest.approx(0.5)
    assert loop.scale == pytest.approx(0.5 / (1 - np.cos(2 * np.pi / n)))


def test_tree_closed_form_and_triangularity():
    parent = [-1, 0, 0, 1, 1, 2]
    f = np.array([1, 2, -1, 1j, 3, 0.5])
    lam = [0, -1, -2, -3, -4, -5]
    loop = tree(f, parent, lam)
    M, g = _check_loop(loop, "tree")
    for i, p in enumerate(parent):
        if p >= 0:
            assert M[i, i] == lam[i]
            assert M[i, p] == pytest.approx(-lam[i] * f[i] / f[p])
    assert not M[0].any()
    assert _is_lower_triangular_in(M, loop.order)
    assert _matched(np.linalg.eigvals(M), lam) < 1e-12
    assert set(g.edges) == {(p, i) for i, p in enumerate(parent) if p >= 0}
    assert loop.margin == 1.0


def test_tree_root_argument_must_agree():
    loop = tree([1, 1, 1], [1, -1, 1], root=1)
    assert loop.root == 1
    with pytest.raises(InvalidInputError, match="root = 0 but parent marks node 1"):
        tree([1, 1, 1], [1, -1, 1], root=0)


def test_tree_zero_formation_on_a_leaf_is_allowed():
    # f_i = 0 at a leaf: the edge into it vanishes (M[i, p] = −λ f_i / f_p = 0), still M f = 0
    loop = tree([1, 2, 0], [-1, 0, 1])
    M = loop.closed_loop.toarray()
    assert M[2, 1] == 0 and M[2, 2] == -1
    np.testing.assert_allclose(M @ loop.formation, 0, atol=1e-15)


def test_single_agent():
    for loop in (star([2.0]), line([2.0]), tree([2.0], [-1])):
        assert loop.closed_loop.shape == (1, 1) and loop.closed_loop.nnz == 0
        assert loop.block_sizes == (1,) and loop.margin == np.inf
        np.testing.assert_allclose(loop.left_eigenvector(), [0.5])


# ---------------------------------------------------------------------------
# Jordan structure of trees: the rule against exact rational ranks


@settings(max_examples=60)
@given(data=st.data())
def test_tree_jordan_blocks_match_exact_ranks(data):
    n = data.draw(st.integers(2, 8))
    # a random tree on a random labelling
    raw_parent = [-1] + [data.draw(st.integers(0, i - 1)) for i in range(1, n)]
    perm = data.draw(st.permutations(range(n)))
    parent = [-1] * n
    for i, p in enumerate(raw_parent):
        parent[perm[i]] = perm[p] if p >= 0 else -1
    root = perm[0]
    f = [data.draw(st.sampled_from([1, 2, -1, 3, 0])) for _ in range(n)]
    for p in parent:
        if p >= 0 and f[p] == 0:
            f[p] = 1
    if not any(f):
        f[root] = 1
    lam = [data.draw(st.sampled_from([-1, -2, -1, 0])) for _ in range(n)]
    lam[root] = 0
    loop = tree(np.array(f, float), parent, np.array(lam, float))
    exact = [[Fraction(0)] * n for _ in range(n)]
    for i, p in enumerate(parent):
        if p >= 0:
            exact[i][i] = Fraction(lam[i])
            exact[i][p] = -Fraction(lam[i]) * Fraction(f[i]) / Fraction(f[p])
    for mu in set(lam):
        want = _jordan_sizes_exact(exact, Fraction(mu))
        got = sorted(
            (s for v, s in zip(loop.block_eigenvalues, loop.block_sizes, strict=True) if v == mu),
            reverse=True,
        )
        assert got == want
    # eigenvalues aligned with the blocks
    starts = np.cumsum((0,) + loop.block_sizes[:-1])
    np.testing.assert_array_equal(loop.eigenvalues[starts], loop.block_eigenvalues)


def test_tree_jordan_blocks_many_repeated_values_and_deep_paths(monkeypatch):
    # the plain-loop fallbacks (many repeated values, very deep forests) agree with the
    # vectorised paths
    import designer.tree_structure as T

    rng = np.random.default_rng(4)
    n = 40
    parent = np.r_[-1, [rng.integers(0, i) for i in range(1, n)]]
    lam = np.r_[0, rng.choice([-1.0, -2.0, -3.0], size=n - 1)]
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    fast = tree(f, parent, lam)  # the plain loops of a small tree (n ≤ _SMALL_TREE_N)
    monkeypatch.setattr(T, "_SMALL_TREE_N", 0)
    vectorised = tree(f, parent, lam)
    assert fast.block_sizes == vectorised.block_sizes
    np.testing.assert_array_equal(fast.block_eigenvalues, vectorised.block_eigenvalues)
    np.testing.assert_array_equal(fast.order, vectorised.order)
    monkeypatch.setattr(T, "_MAX_VECTORISED_VALUES", 0)
    monkeypatch.setattr(T, "_MAX_LEVEL_PASSES", 0)
    slow = tree(f, parent, lam)
    assert fast.block_sizes == slow.block_sizes
    np.testing.assert_array_equal(fast.block_eigenvalues, slow.block_eigenvalues)


def test_path_shaped_tree_has_one_chain():
    n = 6
    loop = tree(np.ones(n), np.r_[-1, np.arange(n - 1)])
    assert loop.block_sizes == (1, n - 1)


# ---------------------------------------------------------------------------
# property test: every structured topology, heterogeneous agents, random complex f


def _complex_f(data, n):
    mags = data.draw(st.lists(st.floats(0.5, 2.0), min_size=n, max_size=n))
    phases = data.draw(st.lists(st.floats(0, 2 * np.pi), min_size=n, max_size=n))
    return np.array(mags) * np.exp(1j * np.array(phases))


def _agents(data, n):
    a = np.array(data.draw(st.lists(st.floats(-5, 5), min_size=n, max_size=n)))
    mag = np.array(data.draw(st.lists(st.floats(0.2, 4), min_size=n, max_size=n)))
    sign = np.array(data.draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=n, max_size=n)))
    return a, mag * sign


@settings(max_examples=40)
@given(data=st.data(), kind=st.sampled_from(["star", "cycle", "line", "tree"]))
def test_structured_loops_have_the_advertised_graph_and_spectrum(data, kind):
    n = data.draw(st.integers(4, 7))
    f = _complex_f(data, n)
    a, b = _agents(data, n)
    if kind == "star":
        lam = -np.array(data.draw(st.lists(st.floats(0.5, 5), min_size=n - 1, max_size=n - 1)))
        loop = star(f, lam, root=data.draw(st.integers(0, n - 1)))
    elif kind == "cycle":
        loop = cycle(f)
    elif kind == "line":
        loop = line(f, order=data.draw(st.permutations(range(n))))
    else:
        parent = [-1] + [data.draw(st.integers(0, i - 1)) for i in range(1, n)]
        if all(p in (-1, 0) for p in parent) or all(p in (-1, i - 1) for i, p in enumerate(parent)):
            # make it neither a star nor a line: 0 → 1, 0 → 2, 1 → 3, the rest under 0
            parent = [-1, 0, 0, 1] + [0] * (n - 4)
        lam = -np.array(data.draw(st.lists(st.floats(0.5, 5), min_size=n - 1, max_size=n - 1)))
        loop = tree(f, parent, lam)
    F = gain_from_closed_loop(Agents(a=a, b=b), loop.closed_loop)
    assert sp.issparse(F)
    # the closed loop the agents actually get, recomputed densely
    M = np.diag(a) + np.diag(b) @ F.toarray()
    np.testing.assert_allclose(M, loop.closed_loop.toarray(), atol=1e-12 * (1 + np.abs(a).max()))
    g = graph_of(M)
    assert g.kind == kind
    assert np.linalg.norm(M @ f) <= 1e-11 * np.abs(M).max() * np.linalg.norm(f)
    if kind == "line":
        # defective eigenvalue: eig is unreliable; check the structure instead
        assert _is_lower_triangular_in(np.round(M, 12), loop.order)
        np.testing.assert_allclose(
            np.sort(np.diag(M).real), np.sort(loop.eigenvalues.real), atol=1e-12 * np.abs(a).max()
        )
    else:
        assert _matched(np.linalg.eigvals(M), loop.eigenvalues) < 1e-8
    got = np.linalg.eigvals(M)
    assert np.sum(np.abs(got) < 1e-6) == 1  # 0 is simple
    assert np.all(np.delete(got, np.argmin(np.abs(got))).real < 0)


# ---------------------------------------------------------------------------
# gains


def test_gain_from_closed_loop_sparse_for_diagonal_agents():
    a = np.array([1.6, 4.7, 3.0, -0.7, -4.2])
    b = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
    loop = star(np.exp(2j * np.pi * np.arange(1, 6) / 5))
    F = gain_from_closed_loop(Agents(a=a, b=b), loop.closed_loop)
    assert isinstance(F, sp.csr_array)
    assert F.nnz == 4 + 5  # the star's edges plus the diagonal
    np.testing.assert_allclose(F.diagonal(), (np.diag(loop.closed_loop.toarray()) - a) / b)


def test_gain_from_closed_loop_dense_for_full_agents():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(4, 4))
    B = rng.normal(size=(4, 4))
    loop = line(np.array([1, 2, 3, 4.0]))
    F = gain_from_closed_loop(Agents(A=A, B=B), loop.closed_loop)
    assert isinstance(F, np.ndarray)
    np.testing.assert_allclose(A + B @ F, loop.closed_loop.toarray(), atol=1e-12)


def test_gain_from_closed_loop_errors():
    loop = star(np.ones(3))
    with pytest.raises(InvalidInputError, match="b is zero at agent"):
        gain_from_closed_loop(Agents(a=np.zeros(3), b=np.array([1.0, 0.0, 1.0])), loop.closed_loop)
    with pytest.raises(InvalidInputError, match="must be 2×2 to match the agents"):
        gain_from_closed_loop(Agents(a=np.zeros(2), b=np.ones(2)), loop.closed_loop)
    with pytest.raises(InvalidInputError, match="needs one input per agent"):
        gain_from_closed_loop(Agents(A=np.eye(3), B=np.ones((3, 1))), loop.closed_loop)
    with pytest.raises(InvalidInputError, match="B is singular"):
        gain_from_closed_loop(Agents(A=np.eye(3), B=np.ones((3, 3))), loop.closed_loop)


# ---------------------------------------------------------------------------
# spanning trees of an allowed graph


def _assert_arborescence(parent, root, edges):
    allowed = set(map(tuple, edges))
    n = len(parent)
    assert parent[root] == -1
    G = nx.DiGraph([(int(parent[i]), i) for i in range(n) if i != root])
    G.add_nodes_from(range(n))
    assert all((int(parent[i]), i) in allowed for i in range(n) if i != root)
    assert nx.descendants(G, root) == set(range(n)) - {root}


def test_spanning_tree_prefers_the_given_root():
    edges = [(0, 1), (1, 2), (2, 3), (3, 0), (1, 3)]
    parent, root = spanning_tree(4, edges, root=2)
    assert root == 2
    _assert_arborescence(parent, root, edges)
    parent, root = spanning_tree(4, edges)
    assert root == 0
    _assert_arborescence(parent, root, edges)


def test_spanning_tree_falls_back_when_the_preferred_root_cannot_reach():
    edges = [(0, 1), (0, 2), (2, 3)]
    parent, root = spanning_tree(4, edges, root=2)
    assert root == 0
    _assert_arborescence(parent, root, edges)
    # and the result feeds tree()
    loop = tree(np.ones(4), parent)
    assert set(graph_of(loop.closed_loop).edges) == {(0, 1), (0, 2), (2, 3)}


@settings(max_examples=30)
@given(data=st.data())
def test_spanning_tree_of_random_graphs(data):
    n = data.draw(st.integers(1, 9))
    edges = data.draw(
        st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=3 * n)
    )
    G = nx.DiGraph(edges)
    G.add_nodes_from(range(n))
    roots = [v for v in range(n) if len(nx.descendants(G, v)) == n - 1]
    if roots:
        parent, root = spanning_tree(n, edges)
        assert root == min(roots)
        _assert_arborescence(parent, root, [e for e in edges if e[0] != e[1]])
    else:
        with pytest.raises(InfeasibleDesignError) as info:
            spanning_tree(n, edges)
        best = info.value.details["root"]
        missed = set(range(n)) - nx.descendants(G, best) - {best}
        assert set(info.value.details["nodes"]) == missed and missed


def test_spanning_tree_errors():
    with pytest.raises(
        InfeasibleDesignError, match=r"no directed spanning tree.*node\(s\) \[2, 3\]"
    ):
        spanning_tree(4, [(0, 1), (2, 3)])
    with pytest.raises(InvalidInputError, match="edge indices must lie in 0..2"):
        spanning_tree(3, [(0, 3)])
    with pytest.raises(InvalidInputError, match="n must be a positive integer"):
        spanning_tree(0, [])
    with pytest.raises(InvalidInputError, match="edges must be"):
        spanning_tree(3, [("a", "b")])
    with pytest.raises(InvalidInputError, match="root must lie in 0..2"):
        spanning_tree(3, [(0, 1)], root=5)


# ---------------------------------------------------------------------------
# every validation error


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: star([0, 1, 1]), r"f is zero at node\(s\) \[0\]"),
        (lambda: star([0, 0, 0]), "f is the zero vector"),
        (lambda: star([1, np.nan]), "non-finite"),
        (lambda: star([1, 1], root=2), "root must lie in 0..1"),
        (lambda: star([1, 1], root=1.0), "root must be an integer node index"),
        (lambda: star([1, 1, 1], [1, -1, -1]), r"eigenvalues\[0\] \(the root's\) is 1"),
        (lambda: star([1, 1, 1], [-1, -1, -1, -1]), "eigenvalues must have n = 3 entries"),
        (lambda: star([1, 1], margin=0), "margin must be a positive finite number"),
        (lambda: star([1, 1], margin="x"), "margin must be a positive number"),
        (lambda: cycle([1, 0, 1]), r"f is zero at node\(s\) \[1\]"),
        (lambda: cycle([1]), "a cycle needs at least two agents"),
        (lambda: cycle([1, 1], margin=-1), "margin must be a positive finite number"),
        (lambda: line([1, 0, 1]), r"f is zero at node\(s\) \[1\]"),
        (lambda: line([1, 1, 1], order=[0, 0, 1]), "order must be a permutation of 0..2"),
        (lambda: tree([1, 1, 1], [-1, 0]), "parent must be a 1-D array with one entry per agent"),
        (lambda: tree([1, 1, 1], [-1, 0, 5]), "parent entries must lie in 0..2"),
        (lambda: tree([1, 1, 1], [-1, 1, 0]), "are their own parent"),
        (lambda: tree([1, 1, 1], [-1, -1, 0]), "exactly one root with −1, found 2"),
        (lambda: tree([1, 1, 1, 1], [-1, 2, 3, 1]), r"node\(s\) \[1, 2, 3\] never reach the root"),
        (lambda: tree([1, 1, 1], [-1, 0.5, 0]), "parent must hold integer node indices"),
        (lambda: tree([1, 0, 1], [-1, 0, 1]), r"f is zero at node\(s\) \[1\]"),
    ],
)
def test_validation_errors(call, message):
    with pytest.raises(InvalidInputError, match=message):
        call()


def test_zero_formation_error_names_the_nodes():
    with pytest.raises(InvalidInputError) as info:
        cycle([1, 0, 2, 0])
    assert info.value.details["nodes"] == [1, 3]
    assert info.value.code == "invalid_input"
