"""designer.assign: its residual and eigenvalue claims hold on the closed loop it returns.

The claims are recomputed independently in 300-bit arithmetic (mpmath) on the
exact ``A + B F`` of the returned gain, for problems whose rows and columns are
scaled by powers of ten — the family where a gain cancels a large ``A`` and
rounding erases the eigenvalues (``A = diag(0, 1e16)``, ``B = I``, eigenvalues
``0, −1``: the closed loop rounds to zero).  The meaning of the claim is the
documented one (``Assignment.residual``): every eigenvalue of ``A + B F`` lies
within ``‖V⁻¹‖₂ ‖V‖_F · residual · (‖M‖_F + max|λ|)`` of a claimed one.
"""

from __future__ import annotations

import mpmath
import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from designer import DesignError, assign

PREC = 300
EPS = float(np.finfo(float).eps)


def _mp(X: np.ndarray) -> mpmath.matrix:
    X = np.atleast_2d(np.asarray(X, dtype=np.complex128))
    return mpmath.matrix([[mpmath.mpc(complex(x).real, complex(x).imag) for x in row] for row in X])


def _fro(X: mpmath.matrix) -> mpmath.mpf:
    return mpmath.sqrt(sum(abs(X[i, j]) ** 2 for i in range(X.rows) for j in range(X.cols)))


def _true_claims(result, A, B):
    """(residual, eigenvalues) of the exact A + B F, V with unit-2-norm columns."""
    with mpmath.workprec(PREC):
        M = _mp(A) + _mp(B) * _mp(result.gain)  # exact: products of doubles fit in 300 bits
        V = np.asarray(result.eigenvectors, dtype=np.complex128)
        V = V / np.linalg.norm(V, axis=0)
        Vm = _mp(V)
        lam = [complex(x) for x in result.eigenvalues]
        VJ = _mp(V * np.asarray(lam)[None, :])
        R = M * Vm - VJ
        scale = _fro(M) + max(abs(x) for x in lam)
        residual = _fro(R) / (scale * _fro(Vm)) if scale > 0 else _fro(R)
        mu = mpmath.eig(M, left=False, right=False)
        return float(residual), [complex(x) for x in mu], float(scale), V


@st.composite
def scaled_problems(draw):
    """Small integer problems, rows and columns of A (rows of B) scaled by powers of ten."""
    n = draw(st.integers(2, 4))
    ints = st.integers(-3, 3)
    A = np.array(draw(st.lists(ints, min_size=n * n, max_size=n * n)), float).reshape(n, n)
    square_B = draw(st.booleans())
    if square_B:
        B = np.array(draw(st.lists(ints, min_size=n * n, max_size=n * n)), float).reshape(n, n)
    else:
        B = np.diag(draw(st.lists(st.sampled_from([1.0, -1.0, 2.0, 0.5]), min_size=n, max_size=n)))
    V = np.array(draw(st.lists(st.integers(-2, 2), min_size=n * n, max_size=n * n)), float).reshape(
        n, n
    )
    lam = draw(st.lists(st.integers(-6, 0), min_size=n, max_size=n, unique=True))
    powers = st.integers(-17, 17)
    rows = 10.0 ** np.array(draw(st.lists(powers, min_size=n, max_size=n)), float)
    cols = 10.0 ** np.array(draw(st.lists(powers, min_size=n, max_size=n)), float)
    A = rows[:, None] * A * cols[None, :]
    B = rows[:, None] * B
    return A, B, np.array(lam, float), V


def _check_claims(A, B, lam, V):
    try:
        result = assign(A, B, lam, V)
    except DesignError:
        return  # refusing (singular B or V, overflow) is an honest answer
    true_residual, mu, scale, Vn = _true_claims(result, A, B)
    n = A.shape[0]
    # the computed R = M V − V J carries about n ε of rounding of its own
    slack = 16 * n * EPS
    assert true_residual <= 4 * result.residual + slack, (
        f"claimed residual {result.residual:.3e}, true {true_residual:.3e}"
    )
    if result.residual > result.tolerance:
        return  # not certified: the eigenvalues are not claimed
    sv = np.linalg.svd(Vn, compute_uv=False)
    reach = (np.linalg.norm(Vn) / sv[-1]) * (4 * result.residual + slack) * scale
    claimed = np.asarray(result.eigenvalues, dtype=np.complex128)
    for m in mu:
        assert np.min(np.abs(claimed - m)) <= reach, (
            f"eigenvalue {m} of A + B F is {np.min(np.abs(claimed - m)):.3e} from the claimed "
            f"{claimed}, beyond the certified {reach:.3e}"
        )
    for c in claimed:
        assert min(abs(c - m) for m in mu) <= reach, f"claimed {c} is not an eigenvalue of A + B F"


@settings(max_examples=150)
@given(scaled_problems())
@example((np.diag([0.0, 1e16]), np.eye(2), np.array([0.0, -1.0]), np.array([[1.0, 0], [1, 1]])))
def test_claims_hold_on_the_returned_closed_loop(problem):
    _check_claims(*problem)


def test_cancellation_is_reported_not_certified():
    """The 1e16 case: the closed loop rounds to zero, and the answer says so."""
    A = np.diag([0.0, 1e16])
    V = np.array([[1.0, 0], [1, 1]])
    result = assign(A, np.eye(2), [0, -1], V)
    assert result.residual > result.tolerance
    assert result.notes and "not certified" in result.notes[0]
    # at 1e15 the gain is exact and the claim is certified
    ok = assign(np.diag([0.0, 1e15]), np.eye(2), [0, -1], V)
    assert ok.residual < 1e-14 and not ok.notes
    assert sorted(np.linalg.eigvals(ok.closed_loop).real) == [-1.0, 0.0]


def test_compensated_closed_loop_is_the_exact_sum():
    """With cancellation, M is A + B F correctly rounded (not fl(A + B F))."""
    rng = np.random.default_rng(3)
    n = 4
    A = np.diag(10.0 ** rng.integers(10, 15, n)) + rng.integers(-2, 3, (n, n))
    B = rng.integers(-2, 3, (n, n)) + 5 * np.eye(n)
    V = rng.integers(-2, 3, (n, n)) + 4 * np.eye(n)
    result = assign(A, B, [-1.0, -2.0, -3.0, -4.0], V)
    with mpmath.workprec(PREC):
        exact = _mp(A) + _mp(B) * _mp(result.gain)
        for i in range(n):
            for j in range(n):
                e = complex(exact[i, j])
                assert abs(result.closed_loop[i, j] - e) <= 4 * EPS * abs(e) + 1e-300


def test_subnormal_eigenvalues_are_verified_without_overflow():
    """The residual scales M and λ by a power of two near their peak; complex eigenvalues
    near 1e-310 divided by it with numpy's complex division overflowed (a RuntimeWarning,
    an error here), found by the random heterogeneous teams of test_team_design."""
    lam = np.array([-3e-310 + 2e-310j, -3e-310 - 2e-310j])
    V = np.array([[1, 1], [1j, -1j]])
    result = assign(np.zeros((2, 2)), np.eye(2), lam, V)
    M = np.asarray(result.closed_loop)
    # recomputed here: M V = V Λ, relative to the (subnormal) scale of the data
    assert np.abs(M @ V - V * lam).max() <= 1e-12 * np.abs(lam).max()
    assert result.residual < 1e-12
