"""Hierarchical synthesis (paper Section V) with Erratum 1 fixed (docs/theory.md §8)."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import IllConditionedError, InvalidInputError, assign, hierarchical, topologies
from designer.groups import balanced_groups
from designer.hierarchical_checks import structural_verification
from tests.spectra import assert_same_spectrum

GROUPS_3x4 = [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11]]


def _agents(n: int, seed: int):
    """Random heterogeneous agents, unstable ones included, and a complex formation."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-2.0, 2.0, n)
    b = rng.uniform(0.5, 2.0, n) * rng.choice([-1.0, 1.0], n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    return a, b, f


def _star_eigenstructure(g: np.ndarray, rate: float):
    """The paper's eq. (star eig): V = [g, e_2, …, e_n], eigenvalues (0, −rate, …)."""
    V = np.eye(g.size, dtype=complex)
    V[:, 0] = g
    lam = np.full(g.size, -rate, dtype=complex)
    lam[0] = 0
    return lam, V


def _paper_assembly(a, b, f, groups, leader_drift: bool, margin=1.0, local_margin=2.0):
    """Section V steps (i)–(iii) done literally with dense `assign` (test reference)."""
    n = a.size
    F = np.zeros((n, n), dtype=complex)
    for g in groups:
        g = np.asarray(g)
        lam, V = _star_eigenstructure(f[g], local_margin)
        F[np.ix_(g, g)] = assign(np.diag(a[g]), np.diag(b[g]), lam, V).gain
    leaders = np.array([g[0] for g in groups])
    lam0, V0 = _star_eigenstructure(f[leaders], margin)
    A0 = np.diag(a[leaders]) if leader_drift else np.zeros((leaders.size, leaders.size))
    F0 = assign(A0, np.diag(b[leaders]), lam0, V0).gain
    F[np.ix_(leaders, leaders)] += F0
    return F, np.diag(a) + np.diag(b) @ F


def _problem1(M: np.ndarray, f: np.ndarray, zero_tol: float = 1e-8, operands: float = 0.0):
    """Independent check: (M f = 0, one eigenvalue at 0, max Re of the others).

    ``operands`` is the size of the terms of A + B F: when they cancel (one agent,
    M = a + b(−a/b) ≈ 2e−16), ‖M‖ is rounding noise and cannot be the scale of M f.
    """
    lam = np.linalg.eigvals(M)
    near = np.abs(lam) < zero_tol
    others = lam[~near]
    Mf = np.linalg.norm(M @ f)
    rel = Mf / (max(np.linalg.norm(M), operands) * np.linalg.norm(f)) if Mf else 0.0
    return rel, int(near.sum()), float(others.real.max()) if others.size else -np.inf


# -- the erratum case -----------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_unstable_heterogeneous_leaders_converge_where_the_paper_fails(seed):
    a, b, f = _agents(12, seed)
    a[[0, 4, 8]] = [1.5, 0.8, -1.2]  # leaders with drift, two of them unstable
    design = hierarchical(a, b, f, groups=GROUPS_3x4)
    M = design.closed_loop.toarray()
    rel, zeros, max_re = _problem1(M, f)
    assert rel < 1e-13 and zeros == 1 and max_re == pytest.approx(-1.0)
    # the kernel of M is spanned by f: the right singular vector of the smallest σ
    null = sla.svd(M)[2][-1].conj()
    assert abs(abs(np.vdot(null, f)) / np.linalg.norm(f) - 1) < 1e-12
    assert design.verification.converges
    assert design.verification.margin == pytest.approx(1.0)
    # the paper's literal step (ii) on (A₀, B₀) loses the zero eigenvalue (docs/theory.md §8)
    _, M_paper = _paper_assembly(a, b, f, GROUPS_3x4, leader_drift=True)
    rel_p, zeros_p, _ = _problem1(M_paper, f)
    assert rel_p > 1e-2 and zeros_p == 0
    assert not structural_verification(sp.csr_array(M_paper), f).converges
    # … and ours is exactly F_low + F_high with F₀ designed for zero drift (0, B₀)
    F_fixed, M_fixed = _paper_assembly(a, b, f, GROUPS_3x4, leader_drift=False)
    np.testing.assert_allclose(design.gain.toarray(), F_fixed, atol=1e-10)
    np.testing.assert_allclose(M, M_fixed, atol=1e-10)


def test_default_design_is_a_tree_with_the_expected_edges():
    a, b, f = _agents(12, 5)
    design = hierarchical(a, b, f, groups=GROUPS_3x4)
    expected = {(0, 1), (0, 2), (0, 3), (4, 5), (4, 6), (4, 7), (8, 9), (8, 10), (8, 11)}
    expected |= {(0, 4), (0, 8)}  # the leader level: a star out of the first leader
    assert set(design.graph.edges) == expected
    assert design.graph.kind == "tree"
    assert design.graph.roots == (0,)
    assert design.topology == "hierarchical" and design.problem == "scalable"
    s = design.structure
    assert s["kind"] == "hierarchical"
    assert [g.tolist() for g in s["groups"]] == GROUPS_3x4
    assert s["leaders"].tolist() == [0, 4, 8]
    assert s["root"] == 0
    assert s["parent"].tolist() == [-1, 0, 0, 0, 0, 4, 4, 4, 0, 8, 8, 8]
    assert s["group_of"].tolist() == [0] * 4 + [1] * 4 + [2] * 4
    # gain F = B⁻¹ (M − A), sparse, and the limit predicted by the left eigenvector
    assert sp.issparse(design.gain) and sp.issparse(design.closed_loop)
    M = design.closed_loop.toarray()
    F = design.gain.toarray()
    np.testing.assert_allclose(F, (M - np.diag(a)) / b[:, None], atol=1e-13)
    rows, cols = np.nonzero(F - np.diag(np.diag(F)))
    assert set(design.graph.communication_edges) == set(
        zip(cols.tolist(), rows.tolist(), strict=True)
    )
    w = design.verification.left_eigenvector
    np.testing.assert_allclose(w @ M, 0, atol=1e-13)
    assert w @ f == pytest.approx(1.0)
    assert design.verification.method == "structure"
    assert design.verification.residual < 1e-15
    assert design.verification.formation_residual < 1e-15


def test_dense_group_designs_equal_the_closed_forms():
    a, b, f = _agents(30, 11)
    groups = [list(range(0, 9)), list(range(9, 20)), list(range(20, 30))]
    dense = hierarchical(a, b, f, groups=groups, local="dense", leaders="dense")
    structured = hierarchical(a, b, f, groups=groups)
    np.testing.assert_allclose(
        dense.closed_loop.toarray(), structured.closed_loop.toarray(), atol=1e-10
    )
    assert dense.graph.kind == "tree"
    assert dense.verification.converges and dense.structure["local"] == "dense"
    custom = hierarchical(a, b, f, groups=groups, local="custom", leaders="custom")
    np.testing.assert_allclose(custom.closed_loop.toarray(), dense.closed_loop.toarray())


def test_custom_eigenstructures_per_level():
    a, b, f = _agents(15, 3)

    def distinct_star(g):  # the paper's star with distinct eigenvalues
        V = np.eye(g.size, dtype=complex)
        V[:, 0] = g
        return np.r_[0, -1.5 - np.arange(g.size - 1)], V

    def leader_cycle(g):  # the cyclic eigenstructure (eq. (cyclic eig)) for the leaders
        k = np.arange(g.size)
        omega = np.exp(2j * np.pi / g.size)
        V = g[:, None] * omega ** np.outer(k, k)
        return omega**k - 1, V

    design = hierarchical(a, b, f, group_size=5, local=distinct_star, leaders=leader_cycle)
    M = design.closed_loop.toarray()
    rel, zeros, max_re = _problem1(M, f)
    assert rel < 1e-12 and zeros == 1 and max_re < 0
    assert design.verification.converges
    assert design.verification.margin == pytest.approx(-max_re, rel=1e-9)
    assert design.structure["local"] == "custom"
    assert_same_spectrum(np.linalg.eigvals(M), design.eigenvalues, atol=1e-9)
    assert design.block_sizes == (1,) * 15


@settings(max_examples=40)
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(1, 24),
    local=st.sampled_from(["star", "line", "tree", "dense"]),
    leaders=st.sampled_from(["star", "line", "tree", "cycle", "dense"]),
    group_count=st.integers(1, 6),
)
def test_random_hierarchies_converge(seed, n, local, leaders, group_count):
    a, b, f = _agents(n, seed)
    rng = np.random.default_rng(seed + 1)
    order = rng.permutation(n)
    cuts = np.sort(rng.choice(np.arange(1, n), size=min(group_count, n) - 1, replace=False))
    groups = [g.tolist() for g in np.split(order, cuts)]
    design = hierarchical(a, b, f, groups=groups, local=local, leaders=leaders)
    M = design.closed_loop.toarray()
    operands = max(np.abs(a).max(), np.abs(b).max() * np.abs(design.gain.toarray()).max())
    rel, zeros, max_re = _problem1(M, f, zero_tol=1e-6, operands=operands)
    assert rel < 1e-12
    assert zeros == 1 and max_re < -0.5
    assert design.verification.converges
    assert design.eigenvalues.size == n
    if design.block_sizes:
        assert sum(design.block_sizes) == n
    # the leader-first structure: the closed loop's diagonal is the spectrum for trees
    if local != "dense" and leaders in ("star", "line", "tree"):
        parent = design.structure["parent"]
        rows, cols = np.nonzero(M - np.diag(np.diag(M)))
        assert all(parent[r] == c for r, c in zip(rows, cols, strict=True))
        assert_same_spectrum(np.diag(M), design.eigenvalues, atol=1e-14)
    # F = B⁻¹ (M − A)
    np.testing.assert_allclose(design.gain.toarray(), (M - np.diag(a)) / b[:, None], atol=1e-12)
    w = design.verification.left_eigenvector
    assert np.linalg.norm(w @ M) < 1e-9 * max(1, np.abs(M).max()) * np.linalg.norm(w)
    assert w @ f == pytest.approx(1.0)


def test_large_structured_design_is_sparse_and_verified_by_structure():
    n = 120_000  # above the exact-residual limit: the probed residual is used
    a, b, f = _agents(n, 9)
    design = hierarchical(a, b, f)
    M = design.closed_loop
    assert M.nnz <= 2 * n
    assert np.linalg.norm(M @ f) <= 1e-13 * np.linalg.norm(f) * np.abs(M.data).max()
    assert design.verification.converges and design.verification.method == "structure"
    assert design.verification.residual < 1e-14
    assert design.verification.margin == pytest.approx(1.0)
    assert len(design.structure["groups"]) == round(np.sqrt(n))
    # the gain realises the closed loop: (A + B F) x = M x for a random x
    x = np.random.default_rng(0).normal(size=n)
    np.testing.assert_allclose(a * x + b * (design.gain @ x), M @ x, atol=1e-10)


# -- groups ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("n", "expected"),
    [(100, {10: 10}), (500, {23: 16, 22: 6}), (900, {30: 30}), (1000, {32: 8, 31: 24})],
)
def test_balanced_groups_as_in_the_paper(n, expected):
    groups = balanced_groups(n)
    sizes, counts = np.unique([g.size for g in groups], return_counts=True)
    assert dict(zip(sizes.tolist(), counts.tolist(), strict=True)) == expected
    np.testing.assert_array_equal(np.concatenate(groups), np.arange(n))


def test_group_size_and_automatic_leaders():
    a, b, f = _agents(20, 4)
    f[0] = 0.0  # the first agent cannot lead: the next one does
    design = hierarchical(a, b, f, group_size=7)
    assert [g.size for g in design.structure["groups"]] == [7, 7, 6]
    assert design.structure["leaders"].tolist() == [1, 7, 14]
    assert design.verification.converges
    assert not design.graph.has_edge(1, 0)  # f₀ = 0: agent 0 just decays to 0 = c·f₀


def test_single_agent_and_singleton_groups():
    design = hierarchical([1.0], [2.0], [1 + 1j])
    assert design.closed_loop.toarray().tolist() == [[0]]
    assert design.gain.toarray().tolist() == [[-0.5]]
    assert design.verification.converges
    a, b, f = _agents(5, 2)
    design = hierarchical(a, b, f, groups=[[0], [1], [2, 3], [4]], leaders="cycle")
    assert design.verification.converges
    rel, zeros, max_re = _problem1(design.closed_loop.toarray(), f)
    assert rel < 1e-13 and zeros == 1 and max_re < 0


def test_jordan_blocks_of_line_groups():
    a, b, f = _agents(9, 8)
    design = hierarchical(a, b, f, groups=[[0, 1, 2, 3, 4], [5, 6, 7, 8]], local="line")
    # leader level (0, −1); the groups' followers each one block at −2
    assert sorted(design.block_sizes) == [1, 1, 3, 4]
    M = design.closed_loop.toarray()
    # rank test: (M + 2I) has nullity 2 (two chains) and (M + 2I)^4 has nullity 7
    K = M + 2 * np.eye(9)
    assert np.linalg.matrix_rank(K) == 7
    assert np.linalg.matrix_rank(np.linalg.matrix_power(K, 4)) == 2
    overlap = hierarchical(a, b, f, groups=[[0, 1, 2, 3, 4], [5, 6, 7, 8]], local_margin=1.0)
    assert overlap.block_sizes == ()
    assert any("block_sizes not reported" in note for note in overlap.verification.notes)


# -- the verification by structure ----------------------------------------------------------


def test_structural_verification_rejects_unstable_and_double_zero_loops():
    f = np.array([1.0, 2.0, -1.0, 0.5j])
    unstable = topologies.star(f, eigenvalues=[0, 1.0, -1.0, -2.0]).closed_loop  # M f = 0
    v = structural_verification(unstable, f)
    assert np.linalg.norm(unstable @ f) < 1e-15
    assert not v.converges and v.margin == pytest.approx(-1.0)
    assert any("Re ≥ 0" in note for note in v.notes)
    two_roots = sp.csr_array(np.diag([0.0, 0.0, -1.0, -1.0]).astype(complex))
    v = structural_verification(two_roots, np.array([1.0, 1.0, 0.0, 0.0]))
    assert not v.converges and any("2 eigenvalues are zero" in note for note in v.notes)


def test_structural_verification_spectra_of_cycles_and_dense_blocks():
    f = np.exp(2j * np.pi * np.arange(7) / 7) * np.arange(1, 8)
    loop = topologies.cycle(f, margin=0.3)
    v = structural_verification(loop.closed_loop, f)
    lam = np.linalg.eigvals(loop.closed_loop.toarray())
    others = lam[np.argsort(np.abs(lam))[1:]]
    assert v.converges and v.margin == pytest.approx(-others.real.max(), rel=1e-9)
    w = v.left_eigenvector
    assert w is None  # no candidate given and no root: not guessed
    # a strongly connected block that is not a cycle: Example 2's repaired loop is not
    # one block, so build one — consensus with a dense Laplacian-like loop
    rng = np.random.default_rng(1)
    L = -rng.uniform(0.1, 1.0, (5, 5))
    np.fill_diagonal(L, 0)
    np.fill_diagonal(L, -L.sum(axis=1))
    v = structural_verification(sp.csr_array(-L), np.ones(5))
    lam = np.linalg.eigvals(-L)
    others = lam[np.argsort(np.abs(lam))[1:]]
    assert v.converges and v.margin == pytest.approx(-others.real.max(), rel=1e-9)


# -- every input error ----------------------------------------------------------------------

A12, B12, F12 = _agents(12, 0)


@pytest.mark.parametrize(
    ("kwargs", "message", "detail"),
    [
        (
            {"groups": [[0, 1, 2, 3], [3, 4, 5, 6, 7], [8, 9, 10, 11]]},
            r"groups overlap: agent\(s\) \[3\] appear in more than one group",
            ("agents", [3]),
        ),
        (
            {"groups": [[0, 1, 2, 3], [4, 5, 6], [8, 9, 10, 11]]},
            r"agent\(s\) \[7\] belong to no group",
            ("agents", [7]),
        ),
        (
            {"groups": [[0, 1, 2, 3], [], [4, 5, 6, 7, 8, 9, 10, 11]]},
            r"group\(s\) \[1\] are empty",
            ("groups", [1]),
        ),
        (
            {"groups": [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 12]]},
            r"agent index\(es\) \[12\] in groups are out of range 0..11",
            ("agents", [12]),
        ),
        (
            {"groups": [[0, 1], [2, 3.5]]},
            "group 1 must be a flat list of integer agent indices",
            ("groups", [1]),
        ),
        ({"groups": []}, "groups is empty", None),
        ({"groups": 5}, "groups must be a list of lists", None),
        (
            {"groups": GROUPS_3x4, "group_size": 4},
            "give groups or group_size, not both",
            None,
        ),
        ({"group_size": 0}, "group_size must be a positive integer, got 0", None),
        ({"local": "cycle"}, "a cycle has no unique root", ("local", "'cycle'")),
        ({"leaders": "ring"}, "leaders must be one of star, line, tree, cycle", None),
        ({"margin": -1.0}, "margin must be a positive finite number", None),
        ({"local_margin": float("nan")}, "local_margin must be a positive finite number", None),
        ({"tol": 2.0}, r"tol must be a number in \(0, 1\)", None),
    ],
    ids=[
        "overlap",
        "missing",
        "empty",
        "range",
        "non-integer",
        "no-groups",
        "not-a-list",
        "both",
        "group-size",
        "local-cycle",
        "leaders-name",
        "margin",
        "local-margin",
        "tol",
    ],
)
def test_invalid_inputs(kwargs, message, detail):
    with pytest.raises(InvalidInputError, match=message) as info:
        hierarchical(A12, B12, F12, **kwargs)
    if detail is not None:
        assert info.value.details[detail[0]] == detail[1]


def test_zero_configuration_group_is_named():
    f = F12.copy()
    f[4:8] = 0
    with pytest.raises(InvalidInputError, match=r"group\(s\) \[1\] have a zero configuration") as e:
        hierarchical(A12, B12, f, groups=GROUPS_3x4)
    assert e.value.details["groups"] == [1]
    with pytest.raises(InvalidInputError, match="zero configuration"):
        hierarchical(A12, B12, f, group_size=4)  # automatic groups too


def test_zero_on_a_leader_is_named():
    f = F12.copy()
    f[8] = 0
    with pytest.raises(InvalidInputError, match=r"f is zero on the leader\(s\) \[8\]") as info:
        hierarchical(A12, B12, f, groups=GROUPS_3x4)
    assert info.value.details == {"groups": [2], "agents": [8]}
    assert "reorder those groups" in str(info.value)


def test_zero_on_an_inner_node_of_a_line_group_is_named():
    f = F12.copy()
    f[5] = 0  # agent 5 is the second of group 1's line: agents 6 listen to it
    with pytest.raises(InvalidInputError, match=r"f is zero at node\(s\) \[5\]") as info:
        hierarchical(A12, B12, f, groups=GROUPS_3x4, local="line")
    assert info.value.details["nodes"] == [5]
    assert hierarchical(A12, B12, f, groups=GROUPS_3x4, local="star").verification.converges


def test_zero_input_gain_is_refused():
    b = B12.copy()
    b[6] = 0
    with pytest.raises(InvalidInputError, match=r"b is zero") as info:
        hierarchical(A12, b, F12, groups=GROUPS_3x4)
    assert 6 in (info.value.details.get("nodes") or info.value.details.get("agents"))


def test_coupled_agents_are_refused():
    A = np.diag(A12)
    A[0, 1] = 0.5
    with pytest.raises(InvalidInputError, match="hierarchical synthesis needs decoupled agents"):
        hierarchical(A, np.diag(B12), F12)
    # diagonal matrices are fine
    assert hierarchical(np.diag(A12), np.diag(B12), F12).verification.converges


def test_custom_local_design_must_make_the_leader_the_root():
    def consensus_like(g):  # a dense eigenstructure: the leader listens to its group
        rng = np.random.default_rng(0)
        V = rng.normal(size=(g.size, g.size)) + 0j
        V[:, 0] = g
        return np.r_[0, -1 - np.arange(g.size - 1)], V

    with pytest.raises(InvalidInputError, match="group 0: the eigenstructure does not make the"):
        hierarchical(A12, B12, F12, groups=GROUPS_3x4, local=consensus_like)

    def wrong_first_column(g):
        return np.r_[0, -np.ones(g.size - 1)], np.eye(g.size)

    with pytest.raises(InvalidInputError, match="no eigenvector column is the configuration g"):
        hierarchical(A12, B12, F12, groups=GROUPS_3x4, local=wrong_first_column)

    with pytest.raises(InvalidInputError, match="must return \\(eigenvalues, eigenvectors\\)"):
        hierarchical(A12, B12, F12, groups=GROUPS_3x4, local=lambda g: (g,))


def test_zero_formation_is_refused():
    with pytest.raises(InvalidInputError, match="f is the zero vector"):
        hierarchical(A12, B12, np.zeros(12))


def test_assign_errors_inside_a_level_name_the_level():
    def singular(g):
        V = np.ones((g.size, g.size), dtype=complex)
        V[:, 0] = g
        return np.r_[0, -np.ones(g.size - 1)], V

    with pytest.raises(IllConditionedError, match="^group 0: the eigenvector matrix is singular"):
        hierarchical(A12, B12, F12, groups=GROUPS_3x4, local=singular)
    with pytest.raises(IllConditionedError, match="^leader level: the eigenvector matrix"):
        hierarchical(A12, B12, F12, groups=GROUPS_3x4, leaders=singular)


def test_balanced_groups_input_errors():
    with pytest.raises(InvalidInputError, match="give group_count or group_size, not both"):
        balanced_groups(10, group_count=2, group_size=5)
    with pytest.raises(InvalidInputError, match="group_size must be a positive integer"):
        balanced_groups(10, group_size=2.5)
    assert [g.size for g in balanced_groups(10, group_count=3)] == [4, 3, 3]
    assert [g.size for g in balanced_groups(3, group_count=10)] == [1, 1, 1]


# -- honest at extreme scales ---------------------------------------------------------------


def test_huge_drift_is_verified_on_the_returned_gain():
    # |a| ≫ |λ|: F = (M − a)/b loses M in floating point, so A + B F is not the designed loop
    n = 5
    f = np.exp(2j * np.pi * np.arange(n) / n) + 0.3
    a = np.array([1e150, 1.0, -1e150, 1.0, 1.0])
    design = hierarchical(a, np.ones(n), f, groups=[[0, 1, 2], [3, 4]])
    F = design.gain.toarray()
    realised = np.diag(a) + F
    np.testing.assert_array_equal(design.closed_loop.toarray(), realised)
    assert realised[2, 2] == 0  # agent 2's own eigenvalue −2 was cancelled away
    assert not design.verification.converges
    assert any("eigenvalues are zero" in note for note in design.verification.notes)
    assert design.verification.residual > 0


@pytest.mark.parametrize("exponent", [-155, 150])
def test_extreme_formation_scales_do_not_overflow(exponent):
    a, b, f = _agents(6, 1)
    f = f * 10.0**exponent
    design = hierarchical(a, b, f, groups=[[0, 1, 2], [3, 4, 5]])  # no RuntimeWarning
    v = design.verification
    assert v.converges and np.isfinite(v.formation_residual) and v.formation_residual < 1e-15
    w = v.left_eigenvector
    assert abs(w @ f - 1) < 1e-12
    M = design.closed_loop.toarray()
    assert np.linalg.norm((w / np.abs(w).max()) @ M) < 1e-12 * np.abs(M).max()
    tiny_b = hierarchical(a, b * 1e-160, f, groups=[[0, 1, 2], [3, 4, 5]])  # gains ~1e160
    assert tiny_b.verification.converges and np.isfinite(tiny_b.verification.residual)


# -- review findings F3, F10, F4 (second session) -------------------------------------------

N9 = 9
F9 = np.exp(2j * np.pi * np.arange(N9) / N9)
GROUPS_3x3 = [[0, 1, 2], [3, 4, 5], [6, 7, 8]]


def _spectrum(M):
    return np.linalg.eigvals(M.toarray() if sp.issparse(M) else np.asarray(M))


def test_custom_local_eigenstructure_with_g_in_any_column():
    """Review F3: g in column 1 (eigenvalue 0 there) gave eigenvalues with four zeros; the
    reported spectrum is now the closed loop's (numpy eigvals)."""

    def g_second(g):
        V = np.eye(g.size, dtype=complex)
        V[:, 0] = g
        return [-3, 0, -3], V[:, [1, 0, 2]]

    design = hierarchical(np.zeros(N9), np.ones(N9), F9, groups=GROUPS_3x3, local=g_second)
    assert design.verification.converges
    reported = np.asarray(design.eigenvalues)
    assert_same_spectrum(reported, _spectrum(design.closed_loop), atol=1e-9)
    assert int(np.sum(np.abs(reported) < 1e-9)) == 1  # one zero, the leader level's
    # and the same gain as with g first
    first = hierarchical(
        np.zeros(N9),
        np.ones(N9),
        F9,
        groups=GROUPS_3x3,
        local=lambda g: ([0, -3, -3], g_second(g)[1][:, [1, 0, 2]]),
    )
    np.testing.assert_allclose(design.gain.toarray(), first.gain.toarray(), atol=1e-12)


def test_custom_eigenstructure_whose_g_eigenvalue_is_not_zero_is_refused():
    """A "zero" of 1e-3 next to −1e6 passed the relative check ‖M g‖ ≤ √tol‖M‖‖g‖."""

    def positive_zero(g):
        V = np.eye(g.size, dtype=complex)
        V[:, 0] = g
        return [1e-3, -1e6, -2e6], V

    with pytest.raises(
        InvalidInputError, match=r"^leader level: the configuration g is column 0 .* not 0"
    ) as err:
        hierarchical(np.zeros(N9), np.ones(N9), F9, groups=GROUPS_3x3, leaders=positive_zero)
    assert err.value.details["columns"] == [0]


def test_entries_below_the_zero_threshold_but_above_rounding_are_refused():
    """Review F3 (_clean): eigenvalues [0, −1e-3, −2e6] give an entry 1e-3 below
    tol·max|M| = 2e-3; dropping it changed the spectrum (the loop had a double 0)."""

    def wide(g):
        V = np.eye(g.size, dtype=complex)
        V[:, 0] = g
        return [0, -1e-3, -2e6], V

    with pytest.raises(InvalidInputError, match=r"^leader level: .* as small as 0\.001") as err:
        hierarchical(np.zeros(N9), np.ones(N9), F9, groups=GROUPS_3x3, leaders=wide)
    assert "Choose eigenvalues closer in magnitude, or a smaller tol" in str(err.value)
    # with a smaller tol the entry is kept and the spectrum is as reported
    design = hierarchical(np.zeros(N9), np.ones(N9), F9, groups=GROUPS_3x3, leaders=wide, tol=1e-12)
    lam = _spectrum(design.closed_loop)
    assert np.sum(np.abs(lam) < 1e-9) == 1
    assert np.min(np.abs(lam + 1e-3)) < 1e-9


@pytest.mark.parametrize("leaders", ["cycle", "star", "dense"])
def test_slow_stable_leader_modes_are_not_zeros(leaders):
    """Review F10: a cycle of leaders with margin 1e-6 was '3 eigenvalues are zero',
    converges=False, although numpy's eigenvalues have real parts −1e-6, −1e-6, 0."""
    f = np.arange(1, 7.0)
    design = hierarchical(
        np.zeros(6), np.ones(6), f, groups=[[0, 1], [2, 3], [4, 5]], leaders=leaders, margin=1e-6
    )
    lam = _spectrum(design.closed_loop)
    others = lam[np.argsort(np.abs(lam))[1:]]
    v = design.verification
    assert v.converges, v.notes
    assert v.margin == pytest.approx(-others.real.max(), rel=1e-6)
    assert v.margin == pytest.approx(1e-6, rel=1e-6)


def test_an_eigen_solved_block_inside_its_perturbation_bound_is_not_certified():
    """A strongly connected block that is nearly a Jordan block (not a cycle, so it is
    eigen-solved): its eigenvalues −1e-6 + O(1e-9) are within cond(X)·rounding of Re λ = 0,
    so convergence is not claimed; well conditioned, the same kind of block is certified."""
    M = np.zeros((4, 4), dtype=complex)
    M[1:, 1:] = [[-1e-6, 1.0, 0.0], [0.0, -1e-6, 1.0], [1e-27, 1e-27, -1e-6]]
    v = structural_verification(sp.csr_array(M), np.array([1.0, 0.0, 0.0, 0.0]))
    with mpmath.workdps(40):
        exact = mpmath.eig(mpmath.matrix(M[1:, 1:].real.tolist()), left=False, right=False)
    assert all(-1.01e-6 < float(mpmath.re(z)) < -0.99e-6 for z in exact)  # stable, slowly
    assert not v.converges
    assert any("not certified" in note for note in v.notes), v.notes
    # a well-conditioned non-cycle block: eigenvalues −1, −2 ± 1j·…; certified, margin by numpy
    M[1:, 1:] = [[-2.0, 1.0, 0.0], [0.0, -2.0, 1.0], [1.0, 1.0, -2.0]]
    v = structural_verification(sp.csr_array(M), np.array([1.0, 0.0, 0.0, 0.0]))
    lam = np.linalg.eigvals(M[1:, 1:])
    assert v.converges and v.margin == pytest.approx(-lam.real.max(), rel=1e-12)


@pytest.mark.parametrize("tol", ["x", None, [1e-9]])
def test_tol_that_is_not_a_number_is_refused(tol):
    with pytest.raises(InvalidInputError, match=r"tol must be a number in \(0, 1\), got"):
        hierarchical(A12, B12, F12, groups=GROUPS_3x4, tol=tol)


@pytest.mark.parametrize(
    ("count", "message"),
    [
        (0, "group_count must be a positive integer, got 0"),
        (-2, "group_count must be a positive integer, got -2"),
        ("a", "group_count must be a positive integer, got 'a'"),
        (2.5, "group_count must be a positive integer, got 2.5"),
        (True, "group_count must be a positive integer, got True"),
    ],
)
def test_group_count_must_be_a_positive_integer(count, message):
    with pytest.raises(InvalidInputError, match=message):
        balanced_groups(10, group_count=count)


def test_one_agent_with_drift_converges():
    """The drift cancels to rounding (M = a + b(−a/b) ≈ 2e−16): M f measured against ‖M‖
    alone was 1 and the design was reported not to converge."""
    a, b, f = np.array([1.77222442]), np.array([1.26699133]), np.array([0.65914775 - 1.64139729j])
    design = hierarchical(a, b, f, groups=[[0]])
    assert abs(design.closed_loop.toarray()[0, 0]) < 1e-15
    assert design.verification.converges, design.verification.notes
    assert design.verification.formation_residual < 1e-15
