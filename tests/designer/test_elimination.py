"""The block-by-block elimination of choose_eigenvalues' zeros, and the residual verification.

``designer.optimize.elimination.eliminate`` must describe the same affine family
``{z : R z = rhs}`` as one dense SVD (the elimination choose_eigenvalues used
before): the same null space (compared through its orthogonal projector), the
same minimum-norm point, the same verdict on inconsistent systems.  And
``choose_eigenvalues`` with it must choose the same eigenvalues as with the
dense SVD.  ``assigned_problem1_verification`` (the large-n check of a closed
loop built as ``V Λ V⁻¹``) must agree with a dense eigen-solve and refuse what
its bound cannot prove.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import assign, choose_eigenvalues
from designer.optimize import eigen_setup
from designer.optimize.elimination import dense_elimination, eliminate
from designer.verification import assigned_problem1_verification, problem1_verification


def _block_system(rng: np.random.Generator, consistent: bool):
    """A random block diagonal R (scrambled rows and columns), free columns and empty rows."""
    blocks, rhs_parts, cols = [], [], 0
    for _ in range(int(rng.integers(1, 6))):
        rows, width = int(rng.integers(1, 6)), int(rng.integers(1, 6))
        rank = int(rng.integers(1, min(rows, width) + 1))
        block = rng.standard_normal((rows, rank)) @ rng.standard_normal((rank, width))
        z = rng.standard_normal(width)
        blocks.append(block)
        rhs_parts.append(block @ z)
        cols += width
    free = int(rng.integers(0, 3))
    R = sp.block_diag([*blocks, np.zeros((1, free))] if free else blocks).toarray()
    rhs = np.concatenate([*rhs_parts, [0.0]] if free else rhs_parts)
    if not consistent:
        rhs = rhs + rng.standard_normal(rhs.size)  # generically outside the range of R
    rows, columns = rng.permutation(R.shape[0]), rng.permutation(R.shape[1])
    return R[rows][:, columns], rhs[rows]


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_block_elimination_is_the_dense_svds_family(seed, consistent):
    rng = np.random.default_rng(seed)
    R, rhs = _block_system(rng, consistent)
    ours, reference = eliminate(sp.csr_array(R), rhs), dense_elimination(R, rhs)
    assert (ours is None) == (reference is None)
    if reference is None:
        return
    (N, z0), (N_ref, z_ref) = ours, reference
    assert N.shape == N_ref.shape
    np.testing.assert_allclose(N.T @ N, np.eye(N.shape[1]), atol=1e-12)
    np.testing.assert_allclose(N @ N.T, N_ref @ N_ref.T, atol=1e-10)  # the same null space
    np.testing.assert_allclose(R @ N, 0.0, atol=1e-10 * max(1.0, np.abs(R).max()))
    np.testing.assert_allclose(z0, z_ref, atol=1e-9 * max(1.0, np.linalg.norm(z_ref)))
    np.testing.assert_allclose(R @ z0, rhs, atol=1e-9 * max(1.0, np.linalg.norm(rhs)))


def test_one_dense_block_is_the_dense_svd():
    rng = np.random.default_rng(5)
    R = rng.standard_normal((4, 7))
    rhs = rng.standard_normal(4)
    (N, z0), (N_ref, z_ref) = eliminate(R, rhs), dense_elimination(R, rhs)
    np.testing.assert_array_equal(N, N_ref)
    np.testing.assert_array_equal(z0, z_ref)


def _group_instance(n: int, rng: np.random.Generator, group: int = 4):
    """Star eigenvectors mixed inside groups (as benchmarks/bench_eigenvalues.py): sparse V."""
    f = rng.uniform(0.5, 2.0, n)
    V = np.eye(n)
    V[:, 0] = f
    members = rng.permutation(np.arange(1, n))
    zeros = []
    for start in range(0, n - 1, group):
        c = members[start : start + group]
        Q, _ = np.linalg.qr(rng.standard_normal((c.size, c.size)))
        V[:, c] = V[:, c] @ Q
        zeros += [(int(j), int(i)) for i in c for j in c if i != j and rng.random() < 0.5]
    return V, zeros


@settings(max_examples=12, deadline=None)
@given(st.integers(9, 30), st.integers(0, 2**32 - 1))
def test_choose_eigenvalues_chooses_what_the_dense_elimination_chooses(n, seed):
    rng = np.random.default_rng(seed)
    V, zeros = _group_instance(n, rng)
    a, b = rng.uniform(-1, 1, n), rng.uniform(0.5, 2, n)
    out = choose_eigenvalues(a, b, V, zero_edges=zeros, objective="gain", margin=0.5)

    def dense(R, rhs):
        return dense_elimination(sp.csr_array(R).toarray(), rhs)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(eigen_setup, "eliminate", dense)
        ref = choose_eigenvalues(a, b, V, zero_edges=zeros, objective="gain", margin=0.5)
    # the same optimum (‖F‖ to the solver's accuracy; an interior eigenvalue only to about
    # its square root: the objective is flat to second order there)
    assert out.objective_value == pytest.approx(ref.objective_value, rel=1e-6)
    np.testing.assert_allclose(out.eigenvalues, ref.eigenvalues, atol=1e-3)
    M = np.diag(a) + np.diag(b) @ out.gain
    for j, i in zeros:  # recomputed from the gain: every requested zero holds
        assert abs(M[i, j]) <= 1e-9 * max(1.0, np.abs(M).max())
    assert out.verification.converges


# -- the residual (Bauer–Fike) verification of an assigned closed loop -------------------------


def _assigned(n: int, rng: np.random.Generator, lam_others: np.ndarray):
    V = np.eye(n) + 0.3 * rng.standard_normal((n, n))
    V[:, 0] = rng.uniform(0.5, 2.0, n)
    lam = np.concatenate([[0.0], lam_others])
    result = assign(np.zeros((n, n)), np.eye(n), lam, V)
    return result.closed_loop, V, np.linalg.inv(V), lam


@settings(max_examples=25, deadline=None)
@given(st.integers(3, 25), st.integers(0, 2**32 - 1))
def test_residual_verification_agrees_with_a_dense_eigensolve(n, seed):
    rng = np.random.default_rng(seed)
    M, V, X, lam = _assigned(n, rng, -rng.uniform(0.2, 3.0, n - 1))
    ours = assigned_problem1_verification(M, V, X, lam, 0, is_real=True)
    dense, _, _ = problem1_verification(M, V[:, 0], is_real=True)
    assert ours.method == "residual" and ours.converges and dense.converges
    assert ours.margin <= dense.margin * (1 + 1e-9)  # a lower bound of the rate …
    assert ours.margin >= dense.margin * (1 - 1e-5)  # … and a tight one
    w = ours.left_eigenvector
    assert w is not None
    np.testing.assert_allclose(w @ M, 0.0, atol=1e-9 * np.abs(M).max() * np.abs(w).max())
    assert w @ V[:, 0] == pytest.approx(1.0)


def test_residual_verification_refuses_an_unstable_or_perturbed_loop():
    rng = np.random.default_rng(11)
    n = 8
    lam_others = -rng.uniform(0.5, 2.0, n - 1)
    lam_others[3] = 0.25  # a growing mode
    M, V, X, lam = _assigned(n, rng, lam_others)
    out = assigned_problem1_verification(M, V, X, lam, 0, is_real=True)
    assert not out.converges and any("Re ≥ 0" in note for note in out.notes)
    # a closed loop that is not V Λ V⁻¹: the residual bound must refuse to certify it
    M, V, X, lam = _assigned(n, rng, -rng.uniform(0.5, 2.0, n - 1))
    bad = M + 0.5 * rng.standard_normal((n, n)) * (np.abs(M) > 0)
    out = assigned_problem1_verification(bad, V, X, lam, 0, is_real=True)
    assert not out.converges
    # an inverse that is not one: ‖I − X V‖ ≥ 1/2 proves nothing
    out = assigned_problem1_verification(M, V, 2.0 * X, lam, 0, is_real=True)
    assert not out.converges and "not certified" in " ".join(out.notes)
