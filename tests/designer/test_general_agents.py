"""General agents (Section IV): Theorem 3's fast path, Theorem 4's conditions, eq. (SIMO)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import (
    InvalidInputError,
    NotAchievableError,
    achievable_formations,
    check_conditions,
    formation,
)
from tests.spectra import assert_same_spectrum

# ---------------------------------------------------------------------------
# Example 3: a directed line driven through its root only (Section IV.B)


def _example3(a, a_hat, b1):
    n = a.size
    A = np.diag(a) + np.diag(a_hat[1:], -1)
    B = np.zeros((n, 1))
    B[0, 0] = b1
    return A, B


def _simo(a, a_hat, b1):
    """Eq. (SIMO): (b₁/a₁, −â₂b₁/(a₁a₂), …, (−1)^{n−1} â₂⋯âₙ b₁/(a₁⋯aₙ))."""
    n = a.size
    return np.array(
        [(-1) ** i * np.prod(a_hat[1 : i + 1]) * b1 / np.prod(a[: i + 1]) for i in range(n)]
    )


def _n1(a, a_hat, b1, lam):
    """The paper's explicit N₁(λ) of Example 3."""
    n = a.size
    return np.array(
        [(-1) ** i * np.prod(a_hat[1 : i + 1]) * b1 / np.prod(a[: i + 1] - lam) for i in range(n)]
    )


def _parameters(data, n):
    nonzero = st.floats(0.3, 3.0).flatmap(lambda x: st.sampled_from([x, -x]))
    a = np.array(data.draw(st.lists(nonzero, min_size=n, max_size=n)))
    a_hat = np.r_[0.0, data.draw(st.lists(nonzero, min_size=n - 1, max_size=n - 1))]
    b1 = data.draw(nonzero)
    return a, a_hat, b1


@settings(max_examples=25)
@given(data=st.data())
def test_simo_achievable_set_is_eq_simo(data):
    n = data.draw(st.integers(2, 6))
    a, a_hat, b1 = _parameters(data, n)
    A, B = _example3(a, a_hat, b1)
    basis = achievable_formations(A, B)
    assert basis.shape == (n, 1)
    np.testing.assert_allclose(basis.conj().T @ basis, np.eye(1), atol=1e-12)
    f = _simo(a, a_hat, b1)
    # the one achievable direction is eq. (SIMO)
    cosine = abs(np.vdot(basis[:, 0], f)) / np.linalg.norm(f)
    assert cosine == pytest.approx(1.0, abs=1e-9)


def test_simo_formation_is_designed_and_converges():
    a = np.array([-1.0, 2.0, -3.0, 0.5])
    a_hat = np.array([0.0, 1.5, -2.0, 0.7])
    b1 = 2.0
    A, B = _example3(a, a_hat, b1)
    lam = np.array([0.0, -1.5, -2.5, -4.0])  # distinct from every a_j (condition ii)
    V = np.column_stack([_n1(a, a_hat, b1, x) for x in lam])  # condition iii by construction
    report = check_conditions(A, B, lam, V)
    assert report.holds and report.failing == ()
    assert all(c.holds for c in report.conditions)
    f = _simo(a, a_hat, b1)
    np.testing.assert_allclose(V[:, 0], f)  # N₁(0) is eq. (SIMO) itself
    design = formation(A, B, f, topology="custom", eigenvalues=lam, eigenvectors=V)
    assert design.verification.converges
    M = A + B @ design.gain
    assert_same_spectrum(np.linalg.eigvals(M), lam, atol=1e-8)
    np.testing.assert_allclose(M @ f, 0, atol=1e-10)
    assert design.gain.shape == (1, 4)  # one input: only the root is controlled


def test_arbitrary_formation_is_not_achievable_with_one_input():
    a = np.array([-1.0, 2.0, -3.0])
    a_hat = np.array([0.0, 1.5, -2.0])
    A, B = _example3(a, a_hat, 1.0)
    lam = np.array([0.0, -1.5, -2.5])
    V = np.column_stack([_n1(a, a_hat, 1.0, x) for x in lam])
    f = np.array([1.0, 1.0, 1.0])  # consensus is not in Im N₁(0) here
    V_bad = V.copy()
    V_bad[:, 0] = f
    report = check_conditions(A, B, lam, V_bad)
    assert report.failing == ("iii",)
    assert report.condition_iii.failing_columns == (0,)
    assert report.condition_iii.failing_eigenvalues == (0j,)
    assert "column(s) [0] are not in Im N₁(λ)" in report.condition_iii.message
    with pytest.raises(NotAchievableError) as info:
        formation(A, B, f, topology="custom", eigenvalues=lam, eigenvectors=V_bad)
    assert info.value.columns == [0]


def test_condition_ii_fails_on_an_eigenvalue_of_A():
    a = np.array([-1.0, -2.0, -3.0])
    A, B = _example3(a, np.array([0.0, 2.0, 1.0]), 1.0)
    report = check_conditions(A, B, [0, -1, -4], np.eye(3))
    assert not report.condition_ii.holds
    assert report.condition_ii.failing_columns == (1,)
    assert report.condition_ii.failing_eigenvalues == (-1 + 0j,)
    assert report.condition_ii.residuals[0] > 0.1
    assert "Im B ⊄ Im (A − λI) for λ = -1" in report.condition_ii.message
    assert report.condition_i.holds


def test_condition_i_names_the_uncontrollable_modes():
    A = np.diag([-1.0, 2.0, -3.0])  # no coupling: agents 1, 2 cannot be reached
    B = np.array([[1.0], [0.0], [0.0]])
    report = check_conditions(A, B, [0, -1.5, -2.5], np.eye(3))
    assert not report.condition_i.holds and "i" in report.failing
    assert sorted(np.real(report.condition_i.failing_eigenvalues)) == [-3.0, 2.0]
    assert "not controllable: the mode(s)" in report.condition_i.message


def test_jordan_chains_in_condition_iii():
    # the line of docs/theory.md §4 with B = I: every chain is achievable (Theorem 3), so (iii)
    # holds;
    # (ii) fails at λ = 0 because A = 0 is singular — the theorem's hypotheses are only
    # sufficient, and assign still succeeds
    n = 4
    f = np.array([1.0, 2.0, 3.0, 4.0])
    V = np.zeros((n, n))
    V[:, 0] = f
    for j in range(1, n):
        V[n - j :, j] = -f[n - j :]
    lam = np.r_[0, -np.ones(n - 1)]
    report = check_conditions(np.zeros((n, n)), np.eye(n), lam, V, block_sizes=[1, n - 1])
    assert report.condition_i.holds and report.condition_iii.holds
    assert report.failing == ("ii",) and report.condition_ii.failing_columns == (0,)
    design = formation(
        np.zeros((n, n)),
        np.eye(n),
        f,
        topology="custom",
        eigenvalues=lam,
        eigenvectors=V,
        block_sizes=[1, n - 1],
    )
    assert design.verification.converges and design.graph.kind == "line"
    # with a single input the chain's columns are not achievable
    B = np.zeros((n, 1))
    B[0, 0] = 1
    report = check_conditions(
        np.zeros((n, n)), B, np.r_[0, -np.ones(n - 1)], V, block_sizes=[1, n - 1]
    )
    assert not report.condition_iii.holds and 3 in report.condition_iii.failing_columns


# ---------------------------------------------------------------------------
# Theorem 3: any A, every agent actuated


def test_theorem3_everything_is_achievable():
    rng = np.random.default_rng(2)
    n = 5
    A = rng.normal(size=(n, n))
    B = np.diag(rng.uniform(0.5, 2, size=n))
    assert achievable_formations(A, B).shape == (n, n)
    assert achievable_formations(np.ones(3), np.ones(3)).shape == (3, 3)  # 1-D diagonal agents


def test_theorem3_custom_star_equals_the_closed_form():
    # Theorem 2: the star eigenstructure (eq. (star eig)) through assign gives the closed-form star
    rng = np.random.default_rng(4)
    n = 5
    A = rng.normal(size=(n, n))
    B = np.diag(rng.uniform(0.5, 2, size=n) * rng.choice([-1, 1], size=n))
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    lam = np.r_[0, -np.arange(1.0, n)]
    V = np.eye(n, dtype=complex)
    V[:, 0] = f
    custom = formation(A, B, f, topology="custom", eigenvalues=lam, eigenvectors=V)
    star = formation(A, B, f, topology="star", eigenvalues=lam)
    assert custom.verification.converges and star.verification.converges
    np.testing.assert_allclose(custom.closed_loop, star.closed_loop, atol=1e-10)
    np.testing.assert_allclose(custom.gain, star.gain, atol=1e-10)
    diag = formation(np.diag(A), np.diag(B), f, topology="star", eigenvalues=lam)
    assert sp.issparse(diag.gain)


# ---------------------------------------------------------------------------
# input errors


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: check_conditions(np.ones((2, 3)), np.eye(2), [0, 1], np.eye(2)),
            "A must be square",
        ),
        (
            lambda: check_conditions(np.eye(2), np.ones((2, 3)), [0, 1], np.eye(2)),
            "B must be n×m with m ≤ n",
        ),
        (
            lambda: check_conditions(np.eye(2), np.eye(2), [0, 1, 2], np.eye(2)),
            "eigenvalues must have 2 entries",
        ),
        (
            lambda: check_conditions(np.eye(2), np.eye(2), [0, 1], np.eye(3)),
            "eigenvectors must have 2 rows",
        ),
        (
            lambda: check_conditions(np.eye(2), np.eye(2), [0, 1], np.eye(2), block_sizes=[3]),
            "block_sizes sum to 3",
        ),
        (lambda: achievable_formations(np.eye(2), np.ones((3, 1))), "B must have 2 rows"),
        (lambda: achievable_formations([1, 2], [1]), "b must have 2 entries"),
    ],
)
def test_input_errors(call, message):
    with pytest.raises(InvalidInputError, match=message):
        call()
