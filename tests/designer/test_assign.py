"""designer.assign: the paper's examples, random property tests, every error."""

from __future__ import annotations

import importlib

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import (
    DesignError,
    IllConditionedError,
    InvalidInputError,
    NotAchievableError,
    achievable_basis,
    assign,
    is_controllable,
    predict_edges,
)
from designer._linalg import column_scales
from designer.jordan import jordan_matrix
from tests import paper_data as P

# ---------------------------------------------------------------------------
# independent checks


def _check(result, A, B, eigenvalues, V, block_sizes=None, rtol=1e-9):
    """Recompute M = A + B F and its structure from scratch (as scipy's place_poles tests do)."""
    n = A.shape[0]
    sizes = np.ones(n, int) if block_sizes is None else np.asarray(block_sizes)
    J = jordan_matrix(np.asarray(eigenvalues, complex), sizes)
    M = A + B @ result.gain
    np.testing.assert_allclose(result.closed_loop, M, atol=1e-12 * max(1, np.abs(M).max()))
    scale = (np.linalg.norm(A) + np.linalg.norm(B) * np.linalg.norm(result.gain)) * np.linalg.norm(
        V
    )
    assert np.linalg.norm(M @ V - V @ J) / scale < rtol
    assert result.residual < rtol
    return M


def _matched_spectrum(M, eigenvalues, cond):
    """Sorted-matching of the computed spectrum against the requested one."""
    got = np.linalg.eigvals(M)
    want = np.asarray(eigenvalues, complex)
    cost = np.abs(got[:, None] - want[None, :])
    from scipy.optimize import linear_sum_assignment

    rows, cols = linear_sum_assignment(cost)
    return cost[rows, cols].max()


# ---------------------------------------------------------------------------
# the paper's worked examples (docs/theory.md §11), to the printed four digits

PAPER = [
    (
        "example1-square",
        np.zeros((4, 4)),
        np.eye(4),
        P.SQUARE_EIG,
        P.SQUARE_V,
        P.SQUARE_CLOSED_LOOP,
    ),
    ("section4a-coupled-A", P.COUPLED_A, np.eye(4), P.SQUARE_EIG, P.SQUARE_V, P.COUPLED_F),
    (
        "example1-consensus-F2prime",
        np.zeros((4, 4)),
        np.eye(4),
        P.CONSENSUS_FAST_EIG,
        P.CONSENSUS_FAST_V,
        P.CONSENSUS_FAST_F,
    ),
    ("example2-consensus", np.zeros((5, 5)), np.eye(5), P.EXAMPLE2_EIG, P.EXAMPLE2_V, P.EXAMPLE2_F),
    ("section7-pentagon", P.SEC7_A, P.SEC7_B, P.PENTAGON_EIG, P.PENTAGON_V, P.PENTAGON_F),
    ("section7-rigid", P.SEC7_A, P.SEC7_B, P.RIGID_EIG, P.RIGID_V, P.RIGID_F),
    ("section7-encircling", P.ENCIRCLE_A, P.ENCIRCLE_B, P.ENCIRCLE_EIG, P.ENCIRCLE_V, P.ENCIRCLE_F),
]


@pytest.mark.parametrize(
    ("A", "B", "eig", "V", "printed"), [p[1:] for p in PAPER], ids=[p[0] for p in PAPER]
)
def test_paper_gains_to_printed_digits(A, B, eig, V, printed):
    result = assign(A, B, eig, V)
    # four printed digits: real and imaginary parts each within half a unit of the last digit
    np.testing.assert_allclose(result.gain.real, printed.real, atol=5.0001e-5, rtol=0)
    np.testing.assert_allclose(result.gain.imag, printed.imag, atol=5.0001e-5, rtol=0)
    _check(result, A, B, eig, V)
    assert result.condition >= 1.0
    assert result.controllable


def test_square_formation_graph_is_rooted_at_agent_4():
    result = assign(np.zeros((4, 4)), np.eye(4), P.SQUARE_EIG, P.SQUARE_V)
    # the paper: "G₁ has a spanning tree with node 4 the root" (0-based 3)
    assert result.graph.roots == (3,)
    assert result.graph.has_spanning_tree
    assert not result.is_real  # f is complex, the gain is complex
    assert np.iscomplexobj(result.gain)


def test_consensus_gain_is_real_and_strongly_connected():
    result = assign(np.zeros((4, 4)), np.eye(4), P.CONSENSUS_EIG, P.CONSENSUS_V)
    assert result.is_real and result.gain.dtype == np.float64
    assert result.graph.roots == (0, 1, 2, 3)  # strongly connected (Example 1(ii))
    # −F₂ is not a Laplacian: its entries (2,1) and (3,1) (paper's 1-based) are positive
    assert -result.gain[1, 0] > 0 and -result.gain[2, 0] > 0


def test_coupled_A_cancels_physical_links():
    # Section IV.A: same closed loop as Example 1(i); the gain's pattern has extra entries
    result = assign(P.COUPLED_A, np.eye(4), P.SQUARE_EIG, P.SQUARE_V)
    np.testing.assert_allclose(result.closed_loop, P.SQUARE_CLOSED_LOOP, atol=1e-12)
    closed = set(result.graph.edges)
    comm = set(result.graph.communication_edges)
    assert closed < comm
    assert comm - closed == {(1, 0), (2, 3)}  # F[0,1] = −0.5 and F[3,2] = −2 cancel A


def test_rigid_example_is_two_rooted_at_the_leaders():
    result = assign(P.SEC7_A, P.SEC7_B, P.RIGID_EIG, P.RIGID_V)
    assert result.graph.is_k_rooted([0, 1])
    assert result.graph.roots == ()
    assert result.graph.rooted_count == 2


def test_encircling_target_is_the_root():
    result = assign(P.ENCIRCLE_A, P.ENCIRCLE_B, P.ENCIRCLE_EIG, P.ENCIRCLE_V)
    assert result.graph.roots == (5,)
    np.testing.assert_allclose(result.closed_loop[5], 0, atol=1e-14)


# ---------------------------------------------------------------------------
# Jordan blocks (standard chain convention, docs/theory.md §2 and §10)


def test_line_topology_through_a_jordan_block():
    # docs/theory.md §4: line closed loop, −1 diagonal, f_i/f_{i−1} on the subdiagonal, root row
    # zero;
    # eigenvalue −1 in one Jordan block of size n−1 (erratum 2: standard convention)
    rng = np.random.default_rng(7)
    n = 6
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    M = np.diag(np.r_[0, -np.ones(n - 1)]).astype(complex)
    M[np.arange(1, n), np.arange(n - 1)] = f[1:] / f[:-1]
    # a chain for M: v1 = e_{n−1} scaled, v_{j} from (M + I) v_j = v_{j−1}
    chain = [np.eye(n)[:, n - 1].astype(complex)]
    for _ in range(n - 2):
        # pick the solution with zero first entry
        Z = (M + np.eye(n))[:, 1:]
        chain.append(np.r_[0, np.linalg.lstsq(Z, chain[-1], rcond=None)[0]])
    V = np.column_stack([f, *chain])
    result = assign(
        np.zeros((n, n)), np.eye(n), np.r_[0, -np.ones(n - 1)], V, block_sizes=[1, n - 1]
    )
    np.testing.assert_allclose(result.closed_loop, M, atol=1e-9)
    assert result.graph.kind == "line"
    assert result.block_sizes == (1, n - 1)


def test_repeated_eigenvalue_with_independent_eigenvectors():
    # Blocks of size one with the same value: M is diagonalizable with a repeated eigenvalue
    V = P.EXAMPLE2_V
    eig = [0, -2, -2, -2, -2]
    result = assign(np.zeros((5, 5)), np.eye(5), eig, V)
    M = _check(result, np.zeros((5, 5)), np.eye(5), eig, V)
    np.testing.assert_allclose(
        M, -2 * (np.eye(5) - np.outer(np.ones(5), [1, 0, 0, 0, 0])), atol=1e-12
    )


# ---------------------------------------------------------------------------
# random systems (hypothesis)


def _random_system(seed, n, m, complex_data):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, m))
    if complex_data:
        A = A + 1j * rng.normal(size=(n, n))
        B = B + 1j * rng.normal(size=(n, m))
    return rng, A, B


@st.composite
def achievable_problems(draw, jordan=False):
    n = draw(st.integers(2, 7))
    m = draw(st.integers(1, n))
    complex_data = draw(st.booleans())
    seed = draw(st.integers(0, 2**32 - 1))
    rng, A, B = _random_system(seed, n, m, complex_data)
    if jordan:
        # random block sizes summing to n
        sizes = []
        left = n
        while left:
            s = int(rng.integers(1, left + 1))
            sizes.append(s)
            left -= s
    else:
        sizes = [1] * n
    eigenvalues, columns = [], []
    for s in sizes:
        lam = complex(rng.normal(-1.0, 1.0), rng.normal(0, 1.0))
        N1 = achievable_basis(A, B, lam)
        v = N1 @ (rng.normal(size=N1.shape[1]) + 1j * rng.normal(size=N1.shape[1]))
        chain = [v]
        K = np.hstack([A - lam * np.eye(n), B])
        for _ in range(s - 1):
            z = np.linalg.lstsq(K, chain[-1], rcond=None)[0]
            assert np.linalg.norm(K @ z - chain[-1]) < 1e-8 * np.linalg.norm(chain[-1])
            kernel = sla.null_space(K)[:n]
            chain.append(z[:n] + kernel @ rng.normal(size=kernel.shape[1]))
        eigenvalues += [lam] * s
        columns += chain
    V = np.column_stack(columns)
    return A, B, np.array(eigenvalues), V, sizes


@settings(max_examples=60)
@given(achievable_problems())
def test_random_achievable_structures_are_assigned(problem):
    A, B, eig, V, sizes = problem
    try:
        result = assign(A, B, eig, V)
    except IllConditionedError:
        return  # random V can be nearly dependent; that is the documented error
    M = _check(result, A, B, eig, V)
    assert _matched_spectrum(M, eig, result.condition) < 1e-6 * max(1, np.abs(eig).max())


@settings(max_examples=40)
@given(achievable_problems(jordan=True))
def test_random_jordan_chains_are_assigned(problem):
    A, B, eig, V, sizes = problem
    try:
        result = assign(A, B, eig, V, block_sizes=sizes)
    except IllConditionedError:
        return
    _check(result, A, B, eig, V, block_sizes=sizes, rtol=1e-8)
    assert result.block_sizes == tuple(sizes)


@settings(max_examples=40)
@given(st.integers(2, 8), st.integers(0, 2**32 - 1))
def test_self_conjugate_sets_give_real_gains(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, n))
    eig, V = _conjugate_structure(rng, n, pairs=0.6)
    result = assign(A, B, eig, V)
    assert result.is_real
    assert result.gain.dtype == np.float64
    _check(result, A, B, eig, V)


@settings(max_examples=40)
@given(st.integers(3, 8), st.integers(0, 2**32 - 1))
def test_predicted_edges_match_the_computed_closed_loop(n, seed):
    # sparse lower-triangular eigenvectors give structured zero patterns (Theorem 2)
    rng = np.random.default_rng(seed)
    V = np.tril(rng.normal(size=(n, n)) * (rng.random((n, n)) < 0.4))
    V[np.diag_indices(n)] = 1 + rng.random(n)
    eig = -rng.integers(1, 4, size=n).astype(float)
    eig[0] = 0
    a = rng.normal(size=n)
    b = rng.normal(size=n) + 2 * np.sign(rng.normal(size=n))
    result = assign(np.diag(a), np.diag(b), eig, V)
    predicted = predict_edges(eig, V)
    assert predicted.edges == result.graph.edges


def test_non_achievable_column_is_named():
    # single input: only vectors in Im N₁(λ) are achievable
    rng, A, B = _random_system(3, 4, 1, False)
    eig = [-1.0, -2.0, -3.0, -4.0]
    cols = [achievable_basis(A, B, lam)[:, 0] for lam in eig]
    cols[2] = rng.normal(size=4)  # not in the achievable line
    V = np.column_stack(cols)
    with pytest.raises(NotAchievableError) as info:
        assign(A, B, eig, V)
    assert info.value.columns == [2]
    assert len(info.value.residuals) == 1 and info.value.residuals[0] > 1e-3
    assert "column(s) 2" in str(info.value) and "project=True" in str(info.value)
    assert info.value.to_dict()["code"] == "not_achievable"


def test_projection_replaces_the_column_by_the_closest_achievable_one():
    rng, A, B = _random_system(3, 4, 1, False)
    eig = [-1.0, -2.0, -3.0, -4.0]
    cols = [achievable_basis(A, B, lam)[:, 0] for lam in eig]
    target = rng.normal(size=4)
    cols[2] = target
    result = assign(A, B, eig, np.column_stack(cols), project=True)
    assert [p.column for p in result.projected] == [2]
    basis = achievable_basis(A, B, -3.0)
    closest = basis @ (basis.conj().T @ target)
    np.testing.assert_allclose(result.eigenvectors[:, 2], closest, atol=1e-10)
    dist = np.linalg.norm(closest - target) / np.linalg.norm(target)
    assert result.projected[0].distance == pytest.approx(dist, rel=1e-8)
    _check(result, A, B, eig, result.eigenvectors)


def test_uncontrollable_pair_is_reported():
    A = np.diag([1.0, 2.0, 3.0])
    B = np.array([[1.0], [1.0], [0.0]])  # mode 3 cannot be moved
    assert not is_controllable(A, B)
    assert is_controllable(A, np.array([[1.0], [1.0], [1.0]]))


# ---------------------------------------------------------------------------
# input errors: each says what was wrong


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"A": np.zeros((3, 2))}, "A must be square"),
        ({"B": np.zeros((4, 3))}, "B must have 3 rows"),
        ({"B": np.ones((3, 4))}, "m ≤ n"),
        ({"eigenvalues": [0, -1]}, "eigenvalues must have 3 entries"),
        ({"eigenvectors": np.eye(2)}, "eigenvectors must be n×n"),
        ({"A": np.array([[np.nan, 0, 0], [0, 0, 0], [0, 0, 0]])}, "non-finite value"),
        ({"eigenvalues": [0, -1, np.inf]}, "non-finite value"),
        ({"A": [[0, 0], [0]]}, "not a numeric array"),
        ({"A": np.array([["a", "b"], ["c", "d"]])}, "numeric array"),
        ({"B": np.diag([1.0, 0.0, 1.0])}, "Ker B ≠ 0"),
        ({"B": np.array([[1.0, 2.0], [1.0, 2.0], [0.0, 0.0]])}, "dependent columns"),
        ({"block_sizes": [1, 1]}, "sum to 2"),
        ({"block_sizes": [0, 3]}, "at least 1"),
        ({"block_sizes": [1.5, 1.5]}, "positive integers"),
        ({"block_sizes": [1, 2]}, "inside a block must be equal"),
        ({"tol": -1.0}, "tol must be"),
        ({"A": np.zeros((0, 0))}, "empty"),
    ],
    ids=lambda x: x if isinstance(x, str) else None,
)
def test_invalid_input_is_explained(kwargs, message):
    args = {
        "A": np.zeros((3, 3)),
        "B": np.eye(3),
        "eigenvalues": [0.0, -1.0, -2.0],
        "eigenvectors": np.eye(3),
    }
    args.update(kwargs)
    tol = args.pop("tol", 1e-9)
    bs = args.pop("block_sizes", None)
    with pytest.raises(InvalidInputError, match=message):
        assign(
            args["A"], args["B"], args["eigenvalues"], args["eigenvectors"], block_sizes=bs, tol=tol
        )


def test_singular_and_ill_conditioned_eigenvectors():
    V = np.array([[1.0, 1.0], [1.0, 1.0]])
    with pytest.raises(IllConditionedError, match="singular") as info:
        assign(np.zeros((2, 2)), np.eye(2), [0, -1], V)
    assert info.value.condition == np.inf
    V = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-14]])
    with pytest.raises(IllConditionedError, match="1e12") as info:
        assign(np.zeros((2, 2)), np.eye(2), [0, -1], V)
    assert info.value.condition > 1e12
    assert isinstance(info.value, DesignError) and isinstance(info.value, ValueError)


def test_probed_residual_estimates_the_exact_one(monkeypatch):
    module = importlib.import_module("designer.assign")  # the name `assign` is the function

    rng = np.random.default_rng(11)
    n = 40
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    eig = -rng.random(n)
    A, B = np.diag(rng.normal(size=n)), np.diag(1 + rng.random(n))
    exact = assign(A, B, eig, V)
    assert exact.residual_method == "exact"
    # a wrong gain: the probed estimate must see the error, within a small factor
    F_bad = exact.gain + 1e-6 * rng.normal(size=(n, n))
    args = (A + B @ F_bad, V, eig.astype(complex), np.ones(n, int), 0.0)
    r_exact, _ = module._relative_residual(*args)
    monkeypatch.setattr(module, "EXACT_RESIDUAL_MAX_N", 0)
    r_probed, method = module._relative_residual(*args)
    assert method.startswith("probed")
    assert r_exact / 3 < r_probed < 3 * r_exact
    assert assign(A, B, eig, V).residual < 1e-14


def test_graph_is_built_only_when_asked():
    """A dense assignment does not pay for its graph unless it is read (issue 18)."""
    result = assign(np.zeros((3, 3)), np.eye(3), [0, -1, -2], np.eye(3) + np.triu(np.ones((3, 3))))
    assert "graph" not in vars(result)
    graph = result.graph
    assert "graph" in vars(result) and result.graph is graph
    M = result.closed_loop
    expected = {(j, i) for i in range(3) for j in range(3) if i != j and M[i, j] != 0}
    assert set(graph.edges) == expected


def _conjugate_structure(rng, n, pairs=1.0):
    """A self-conjugate eigenstructure: pairs λ, λ̄ with v, v̄, and real eigenvalues
    (a pair wherever two places are left, with probability ``pairs``)."""
    eig, cols = [], []
    while len(eig) < n:
        if n - len(eig) >= 2 and (pairs >= 1.0 or rng.random() < pairs):
            lam = complex(-rng.random() - 0.1, rng.random() + 0.1)
            v = rng.normal(size=n) + 1j * rng.normal(size=n)
            eig += [lam, lam.conjugate()]
            cols += [v, v.conj()]
        else:
            eig.append(-rng.random())
            cols.append(rng.normal(size=n))
    return np.array(eig), np.column_stack(cols)


@pytest.mark.parametrize("probed", [False, True])
@pytest.mark.parametrize("kind", ["dense", "diagonal", "complex"])
def test_large_products_verify_independently(kind, probed, monkeypatch):
    """n = 96: the products of assign and of its residual are large enough for scipy's BLAS
    (designer._linalg.matmul), a real closed loop times complex eigenvectors among them;
    the gain, the closed loop and the residual are recomputed here with numpy."""
    module = importlib.import_module("designer.assign")
    if probed:
        monkeypatch.setattr(module, "EXACT_RESIDUAL_MAX_N", 0)
    n = 96
    rng = np.random.default_rng(96)
    if kind == "dense":
        A, B = rng.normal(size=(n, n)), rng.normal(size=(n, n))
    else:
        A, B = np.diag(rng.normal(size=n)), np.diag(rng.uniform(0.5, 2.0, n))
    if kind == "complex":
        eig = -np.linspace(1, 3, n)
        V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    else:
        eig, V = _conjugate_structure(rng, n)
    result = assign(A, B, eig, V)
    assert result.is_real == (kind != "complex")
    assert result.residual_method == ("probed (8 random vectors)" if probed else "exact")
    M = _check(result, A, B, eig, V)
    # the claimed residual against numpy's, on the returned closed loop and unit-peak columns
    Vs = V / np.abs(V).max(axis=0)
    true = np.linalg.norm(result.closed_loop @ Vs - Vs * eig) / (
        (np.linalg.norm(result.closed_loop) + np.abs(eig).max()) * np.linalg.norm(Vs)
    )
    assert true <= 4 * result.residual + 64 * n * np.finfo(float).eps
    # cond(V) of the power-of-two column scaling: LAPACK's estimate is a lower bound, close
    Vd = V * column_scales(V)[None, :]
    exact_condition = np.linalg.cond(Vd, 1)
    assert exact_condition / 10 <= result.condition <= exact_condition * (1 + 1e-9)
    assert np.abs(result.closed_loop - M).max() <= 1e-12 * np.abs(M).max()


def test_real_gain_when_a_conjugate_pair_differs_by_rounding_in_its_real_part():
    # −1 + 2j beside −1.0000000000000002 − 2j (one ulp apart, as an eigen-solver returns them):
    # sorting (np.sort_complex) puts the pair's members in the wrong order and used to declare
    # the set not self-conjugate, hence a complex gain; matching pairs them whatever the noise
    lam = np.array([-1 + 2j, np.nextafter(-1.0, -2.0) - 2j, -3.0])
    a, b = np.sort_complex(lam), np.sort_complex(lam.conj())
    assert not np.allclose(a, b)  # the old test's failure mode is present in this instance
    rng = np.random.default_rng(7)
    v = rng.normal(size=3) + 1j * rng.normal(size=3)
    V = np.column_stack([v, v.conj(), rng.normal(size=3)])
    A, B = rng.normal(size=(3, 3)), np.eye(3)
    result = assign(A, B, lam, V)
    assert result.is_real and result.gain.dtype == np.float64
    _check(result, A, B, lam, V)


@pytest.mark.parametrize(
    ("values", "expected"),
    [
        ([], True),
        ([-1.0, -2.0], True),
        ([-1 + 2j, -1 - 2j], True),
        ([-1 + 2j, -1 + 2j, -1 - 2j], False),  # multiplicities must agree
        ([-1 + 2j, -1 - 2j, -1 + 2j, -1 - 2j], True),
        ([1 + 1e-14j], True),  # real up to rounding
        ([1 + 1e-3j], False),
        ([-1 + 2j, -1 - 2.000001j], False),
        ([np.nan + 0j], False),
    ],
)
def test_self_conjugate_test_is_a_matching(values, expected):
    from designer.assign import _self_conjugate_eigenvalues

    assert _self_conjugate_eigenvalues(np.array(values, dtype=complex)) is expected


@settings(max_examples=30)
@given(st.integers(1, 40), st.integers(0, 2**32 - 1))
def test_self_conjugate_test_ignores_rounding_noise_and_order(pairs, seed):
    from designer.assign import _self_conjugate_eigenvalues

    rng = np.random.default_rng(seed)
    z = rng.normal(size=pairs) + 1j * rng.normal(size=pairs)
    z[: pairs // 3] = z[0]  # repeated eigenvalues
    noisy = z.conj() * (1 + 4e-16 * rng.standard_normal(pairs))  # a few ulps on each part
    values = rng.permutation(np.concatenate([z, noisy, rng.normal(size=3)]))
    assert _self_conjugate_eigenvalues(values)
    values[0] += 1e-6j if values[0].imag >= 0 else -1e-6j  # one member moved off its partner
    assert not _self_conjugate_eigenvalues(values)
