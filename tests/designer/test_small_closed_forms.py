"""The closed forms of a few diagonal agents on O(n) vectors, against the general path (issue 18).

``designer.small_closed_forms`` answers ``formation`` for star, line, tree and
cycle with ``n ≤ SMALL_DESIGN_N`` diagonal agents when the design is clean, and
hands everything else to the general path.  Here: it is taken when it should be,
it gives the general path's gain, closed loop, verification and graph (with the
options — root, eigenvalues, agents with ``a = 0``, real formations), it never
answers a design that does not converge or that carries a note, and the small
trees' plain-loop walk and Jordan blocks equal the vectorised ones.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import breadth_first_order, connected_components

from designer import circular_motion, formation, hierarchical, rigid_formation
from designer._linalg import divide_exactly, power_of_two_scale, safe_norm
from designer.agents import as_agents
from designer.errors import DesignError
from designer.formations import parallel_eigenvector
from designer.small_closed_forms import small_closed_form, small_two_leaders
from tests.designer.test_small_paths import general_paths, same_graph

tree_structure = importlib.import_module("designer.tree_structure")
structural_checks = importlib.import_module("designer.structural_checks")


def _random_parent(rng: np.random.Generator, n: int) -> np.ndarray:
    perm = rng.permutation(n)
    raw = [-1] + [int(rng.integers(0, i)) for i in range(1, n)]
    parent = np.full(n, -1, dtype=np.int64)
    for i, p in enumerate(raw):
        parent[perm[i]] = perm[p] if p >= 0 else -1
    return parent


@st.composite
def designs(draw):
    """Diagonal agents, a formation and the options of one closed form."""
    n = draw(st.integers(2, 16))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n) * draw(st.sampled_from([0.0, 1.0, 1e3]))
    b = rng.uniform(0.2, 3.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    kind = draw(st.sampled_from(["complex", "real", "ones"]))
    f = {
        "complex": rng.normal(size=n) + 1j * rng.normal(size=n),
        "real": rng.normal(size=n),
        "ones": np.ones(n),
    }[kind]
    topology = draw(st.sampled_from(["star", "line", "cycle", "tree"]))
    options: dict = {"topology": topology}
    if topology in ("star", "line") and draw(st.booleans()):
        options["root"] = int(rng.integers(0, n))
    if topology == "tree":
        options["parent"] = _random_parent(rng, n)
    if topology in ("star", "tree") and draw(st.booleans()):
        lam = -rng.uniform(0.5, 3.0, size=n - 1) + 1j * rng.normal(size=n - 1)
        options["eigenvalues"] = np.round(lam, 1)  # repeated values now and then
    if topology != "tree" and draw(st.booleans()):
        options["margin"] = float(rng.uniform(0.1, 5.0))
    return a, b, f, options


def _assert_same_design(fast, general, formation_slack: float, residual_slack: float) -> None:
    """The small path's design is the general path's: graph, canonical sparse gain and closed
    loop, eigenstructure and verification (the residuals to the given slack)."""
    same_graph(fast.graph, general.graph)
    for x, y in ((fast.gain, general.gain), (fast.closed_loop, general.closed_loop)):
        assert sp.issparse(x) and x.dtype == y.dtype and x.has_canonical_format
        np.testing.assert_array_equal(x.indptr, y.indptr)
        np.testing.assert_array_equal(x.indices, y.indices)
        np.testing.assert_array_equal(x.data, y.data)
    np.testing.assert_array_equal(fast.eigenvalues, general.eigenvalues)
    assert fast.block_sizes == general.block_sizes
    v, w = fast.verification, general.verification
    assert (v.converges, v.method, v.notes, v.margin, v.is_real) == (
        w.converges,
        w.method,
        w.notes,
        w.margin,
        w.is_real,
    )
    assert abs(v.formation_residual - w.formation_residual) <= formation_slack
    assert abs(v.residual - w.residual) <= residual_slack
    if w.left_eigenvector is None:
        assert v.left_eigenvector is None
    else:
        np.testing.assert_array_equal(v.left_eigenvector, w.left_eigenvector)


@settings(max_examples=150, deadline=None)
@given(designs())
def test_small_closed_forms_equal_the_general_path(data):
    a, b, f, options = data
    fast = formation(a, b, f, **options)
    with general_paths():
        general = formation(a, b, f, **options)
    assert fast.topology == general.topology
    assert fast.structure.keys() == general.structure.keys()
    for key, value in fast.structure.items():
        np.testing.assert_array_equal(value, general.structure[key])
    eps = float(np.finfo(float).eps)
    w_residual = max(1.0, general.verification.residual)
    _assert_same_design(fast, general, 4 * a.size * eps, 1e-15 * w_residual)


@settings(max_examples=150, deadline=None)
@given(designs())
def test_small_closed_forms_answer_only_clean_designs(data):
    # an answer from the vectors converges, carries no note and is what the recomputed
    # closed loop of its own gain says: M f = 0, the graph's edges are M's nonzeros
    a, b, f, options = data
    topology = options.pop("topology")
    agents = as_agents(a, b)
    small = small_closed_form(
        topology,
        agents,
        f.astype(np.complex128),
        options.get("eigenvalues"),
        options.get("margin", 1.0),
        options.get("parent"),
        options.get("root"),
        1e-9,
    )
    if small is None:
        return
    assert small.verification.converges and small.verification.notes == ()
    F = small.gain.toarray()
    M = np.diag(a) + np.diag(b) @ F
    np.testing.assert_allclose(M, small.closed_loop.toarray(), rtol=0, atol=1e-12 * abs(M).max())
    assert np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)
    off = M - np.diag(np.diag(M))
    assert set(small.graph.edges) == {
        (int(j), int(i)) for i, j in zip(*np.nonzero(off), strict=True)
    }


def test_the_vectors_are_taken_for_clean_designs_and_left_otherwise():
    a = np.array([1.6, 4.7, 3.0, -0.7, -4.2])
    b = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
    f = np.exp(2j * np.pi * np.arange(1, 6) / 5)
    agents = as_agents(a, b)
    for topology, parent in (
        ("star", None),
        ("line", None),
        ("cycle", None),
        ("tree", [-1, 0, 0, 1, 1]),
    ):
        small = small_closed_form(topology, agents, f, None, 1.0, parent, None, 1e-9)
        assert small is not None and small.verification.converges
    # a huge drift cancelled in A + B F: not certified, so the general path answers, with a note
    drift = as_agents(a * 1e14, b)
    assert small_closed_form("star", drift, f, None, 1.0, None, None, 1e-9) is None
    general = formation(a * 1e14, b, f)
    assert not general.verification.converges and general.verification.notes
    # f zero at the root, a bad root, one agent: the general path and its errors
    assert small_closed_form("star", agents, np.r_[0, f[1:]], None, 1.0, None, None, 1e-9) is None
    assert small_closed_form("star", agents, f, None, 1.0, None, 7, 1e-9) is None
    one = as_agents([1.0], [1.0])
    assert small_closed_form("star", one, np.ones(1, complex), None, 1.0, None, None, 1e-9) is None


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 30), st.integers(0, 2**32 - 1), st.booleans())
def test_small_tree_walk_and_jordan_blocks_equal_the_vectorised_ones(n, seed, broken):
    rng = np.random.default_rng(seed)
    parent = _random_parent(rng, n)
    root = int(np.flatnonzero(parent == -1)[0])
    if broken and n > 2:  # a cycle hanging off the tree: both walks miss the same nodes
        i, j = rng.choice(np.flatnonzero(parent >= 0), size=2, replace=False)
        parent[i], parent[j] = j, i
    child = np.flatnonzero(parent >= 0)
    adjacency = sp.csr_array((np.ones(child.size), (parent[child], child)), shape=(n, n))
    expected = breadth_first_order(adjacency, root, directed=True, return_predecessors=False)
    np.testing.assert_array_equal(tree_structure._small_breadth_first(parent, root), expected)
    if expected.size < n:
        return
    lam = rng.choice([-1.0, -2.0, -1.0 + 1j, -3.0], size=n).astype(np.complex128)
    lam[root] = 0.0
    weights = rng.choice([0.0, 1.0, 2.0], size=n, p=[0.2, 0.4, 0.4]).astype(np.complex128)
    order = np.asarray(expected, dtype=np.int64)
    small = tree_structure._small_jordan_blocks(parent, order, lam, weights)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(tree_structure, "_SMALL_TREE_N", 0)
        vectorised = tree_structure._jordan_blocks(parent, order, lam, weights)
    np.testing.assert_array_equal(small[0], vectorised[0])
    assert small[1] == vectorised[1]


@st.composite
def two_leader_designs(draw):
    n = draw(st.integers(3, 16))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n) * draw(st.sampled_from([0.0, 1.0, 1e3]))
    b = rng.uniform(0.2, 3.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n) * draw(st.sampled_from([0.0, 1.0]))
    problem = draw(st.sampled_from(["rigid", "circular", "target"]))
    m = n + 1 if problem == "target" else n
    eigenvalues = None
    if draw(st.booleans()):
        eigenvalues = -rng.uniform(0.5, 3.0, size=m - 2) + 1j * rng.normal(size=m - 2)
    return a, b, f, problem, eigenvalues


def _two_leader(a, b, f, problem, eigenvalues):
    if problem == "rigid":
        return rigid_formation(a, b, f, 1.5, eigenvalues=eigenvalues)
    return circular_motion(a, b, f, 0.7, target=problem == "target", eigenvalues=eigenvalues)


@settings(max_examples=100, deadline=None)
@given(two_leader_designs())
def test_small_two_leaders_equal_the_general_path(data):
    fast = _two_leader(*data)
    with general_paths():
        general = _two_leader(*data)
    same_graph(fast.graph, general.graph)
    assert fast.graph.rooted_count == general.graph.rooted_count
    np.testing.assert_array_equal(fast.structure["followers"], general.structure["followers"])
    for x, y in ((fast.gain, general.gain), (fast.closed_loop, general.closed_loop)):
        assert sp.issparse(x) and x.dtype == y.dtype and x.has_canonical_format
        np.testing.assert_array_equal(x.indptr, y.indptr)
        np.testing.assert_array_equal(x.indices, y.indices)
        np.testing.assert_array_equal(x.data, y.data)
    v, w = fast.verification, general.verification
    assert (v.converges, v.method, v.notes, v.margin, v.is_real) == (
        w.converges,
        w.method,
        w.notes,
        w.margin,
        w.is_real,
    )
    n = fast.n
    eps = float(np.finfo(float).eps)
    assert abs(v.formation_residual - w.formation_residual) <= 4 * n * eps
    assert abs(v.residual - w.residual) <= 1e-15 * max(1.0, w.residual)
    if w.left_eigenvector is None:
        assert v.left_eigenvector is None
    else:
        np.testing.assert_array_equal(v.left_eigenvector, w.left_eigenvector)
    if fast.problem == "circular":
        np.testing.assert_array_equal(
            fast.extras["left_eigenvectors"], general.extras["left_eigenvectors"]
        )


def test_small_two_leaders_are_taken_for_clean_designs():
    a = np.array([1.6, 4.7, 3.0, -0.7, -4.2])
    b = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
    f = np.exp(2j * np.pi * np.arange(1, 6) / 5)
    agents = as_agents(a, b)
    lam = np.full(3, -1.0, dtype=np.complex128)
    for mu, problem in ((0.0, "rigid"), (0.7j, "circular")):
        small = small_two_leaders(agents, f, (0, 1), mu, lam, 1e-9, problem)
        assert small is not None and small[3].converges
    drift = as_agents(a * 1e14, b)
    assert small_two_leaders(drift, f, (0, 1), 0.0, lam, 1e-9, "rigid") is None
    assert not rigid_formation(a * 1e14, b, f, 1.0).verification.converges


@st.composite
def hierarchical_designs(draw):
    n = draw(st.integers(2, 20))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n) * draw(st.sampled_from([0.0, 1.0, 1e6]))
    b = rng.uniform(0.2, 3.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n) * draw(st.sampled_from([0.0, 1.0]))
    options = {
        "local": draw(st.sampled_from(["star", "line", "tree", "dense"])),
        "leaders": draw(st.sampled_from(["star", "line", "tree", "cycle", "dense"])),
        "group_size": draw(st.sampled_from([None, 2, 3, 5])),
    }
    if draw(st.booleans()):
        options["local_margin"] = draw(st.sampled_from([1.0, 2.0, 3.5]))  # 1.0: levels coincide
    return a, b, f, options


@settings(max_examples=120, deadline=None)
@given(hierarchical_designs())
def test_small_hierarchical_equals_the_general_path(data):
    a, b, f, options = data
    # only the dense assembly switched off: the dense levels' solves stay the same
    sparse_assembly = pytest.MonkeyPatch.context()
    try:
        fast = hierarchical(a, b, f, **options)
    except DesignError as err:
        with sparse_assembly as patch, pytest.raises(type(err)):
            patch.setattr(structural_checks, "SMALL_DESIGN_N", 0)
            hierarchical(a, b, f, **options)
        return
    with sparse_assembly as patch:
        patch.setattr(structural_checks, "SMALL_DESIGN_N", 0)
        general = hierarchical(a, b, f, **options)
    # M f and ‖M − M₀‖ summed in another order on the dense arrays: equal to a few roundings
    eps = float(np.finfo(float).eps)
    w_residual = max(1.0, general.verification.residual)
    _assert_same_design(fast, general, 8 * fast.n * eps, 8 * fast.n * eps * w_residual)


def _parallel_eigenvector_by_columns(lam, V, sizes, f, tol):
    """The column-by-column definition (before it was vectorised)."""
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.int64)
    f_unit = divide_exactly(f, power_of_two_scale(f))
    f_unit = f_unit / safe_norm(f_unit)
    best = -1
    for k in starts.tolist():
        v = divide_exactly(V[:, k], power_of_two_scale(V[:, k]))
        norm = safe_norm(v)
        if norm == 0:
            continue
        v = v / norm
        gap = safe_norm(v - np.vdot(f_unit, v) * f_unit)
        if gap <= np.sqrt(tol) and (best < 0 or abs(lam[k]) < abs(lam[best])):
            best = k
    return best


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 12), st.integers(0, 2**32 - 1), st.sampled_from([1e-300, 1.0, 1e300]))
def test_parallel_eigenvector_is_the_column_by_column_search(n, seed, scale):
    rng = np.random.default_rng(seed)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    for k in rng.choice(n, size=int(rng.integers(0, n + 1)), replace=True):
        V[:, k] = f * complex(rng.normal(), rng.normal()) * scale  # parallel copies, any size
    V[:, rng.integers(0, n)] *= rng.random() < 0.2  # now and then a zero column
    lam = rng.choice([0.0, -1.0, -2.0, 1e-12], size=n).astype(np.complex128)
    sizes = np.ones(n, dtype=np.int64)
    if n > 2 and rng.random() < 0.3:
        sizes = np.array([2] + [1] * (n - 2), dtype=np.int64)
    got = parallel_eigenvector(lam, V.astype(np.complex128), sizes, f, 1e-9)
    assert got == _parallel_eigenvector_by_columns(lam, V, sizes, f, 1e-9)


def test_star_leaders_are_the_star_builder():
    # the leader level's direct star: the builder's closed loop, spectrum and left vector
    hierarchical_levels = importlib.import_module("designer.hierarchical_levels")
    closed_forms = importlib.import_module("designer.closed_forms")
    rng = np.random.default_rng(7)
    for l in range(2, 10):
        for scale in (1e-300, 1.0, 1e300):
            g0 = (rng.normal(size=l) + 1j * rng.normal(size=l)) * scale
            margin = float(rng.uniform(0.1, 5.0))
            M, lam, blocks, left = hierarchical_levels._star_leaders(g0, margin)
            loop = closed_forms.CLOSED_FORMS["star"].build(g0, None, margin, None, None)
            reference = loop.closed_loop
            np.testing.assert_array_equal(M.indptr, reference.indptr)
            np.testing.assert_array_equal(M.indices, reference.indices)
            np.testing.assert_array_equal(M.data, reference.data)
            np.testing.assert_array_equal(lam, loop.eigenvalues)
            assert blocks == loop.block_sizes
            np.testing.assert_array_equal(left, loop.left_eigenvector())
    # a zero at the root is the builder's to report
    assert hierarchical_levels._star_leaders(np.array([0.0, 1.0 + 0j]), 1.0) is None


@settings(max_examples=100, deadline=None)
@given(st.integers(2, 12), st.integers(0, 2**32 - 1))
def test_remembered_small_components_are_recomputed_ones(n, seed):
    # the small-graph caches answer what a fresh computation gives, for every pattern
    rng = np.random.default_rng(seed)
    M = (rng.random((n, n)) < 0.3) * rng.normal(size=(n, n))
    graph_module = importlib.import_module("designer.graph")
    rows, cols = np.nonzero(M - np.diag(np.diag(M)))
    remembered = graph_module._source_components(n, cols, rows)
    fresh = graph_module._source_components_of(n, cols, rows)
    assert remembered == fresh
    checks = importlib.import_module("designer.hierarchical_checks")
    count, labels = checks._strong_components(M.astype(np.complex128))
    scipy_count, scipy_labels = connected_components(
        sp.csr_array(M != 0), directed=True, connection="strong"
    )
    assert count == scipy_count
    # the same partition (labels may be numbered differently)
    assert len(set(zip(labels.tolist(), scipy_labels.tolist(), strict=True))) == count
