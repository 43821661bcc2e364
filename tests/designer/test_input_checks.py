"""Input checks of the designer's public functions (review F4, F9): every bad input is an
InvalidInputError whose message says what was wrong, and the shared parsers agree."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import designer
from designer import InvalidInputError, _checks
from designer._checks import as_eigenvalue, as_positive, as_tolerance
from designer._linalg import divide_exactly, power_of_two_scale

EYE2 = np.eye(2)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: designer.assign(np.zeros((2, 2)), EYE2, [-1, -2], EYE2, tol="x"),
            r"tol must be a number in \(0, 1\), got 'x'; e\.g\. 1e-9",
        ),
        (
            lambda: designer.assign(np.zeros((2, 2)), EYE2, [-1, -2], EYE2, tol=None),
            r"tol must be a number in \(0, 1\).*got None",
        ),
        (
            lambda: designer.achievable_basis(np.zeros((2, 3)), np.zeros((2, 1)), 0),
            r"A must be square \(n×n\), got shape \(2, 3\)",
        ),
        (
            lambda: designer.achievable_basis(EYE2, EYE2[:, :1], float("nan")),
            r"eigenvalue must be a finite \(complex\) number, got nan",
        ),
        (
            lambda: designer.achievable_basis(EYE2, EYE2[:, :1], "x"),
            r"eigenvalue must be a finite \(complex\) number, got 'x'",
        ),
        (
            lambda: designer.is_controllable(np.zeros((2, 3)), np.zeros((2, 1))),
            r"A must be square \(n×n\), got shape \(2, 3\)",
        ),
        (
            lambda: designer.is_controllable(EYE2, EYE2, tol="big"),
            r"tol must be a number in \(0, 1\)",
        ),
        (
            lambda: designer.assign(sp.csr_array(np.zeros((2, 2))), EYE2, [-1, -2], EYE2),
            r"A is a scipy\.sparse matrix, but this function takes a dense array; pass A\.toarray",
        ),
        (lambda: designer.graph_of(np.zeros((0, 0))), r"closed_loop is empty \(shape \(0, 0\)\)"),
        (lambda: designer.graph_of(sp.csr_array((0, 0))), r"closed_loop is empty"),
        (
            lambda: designer.edge_coefficients(EYE2, [(1,)]),
            r"pairs must be a list of \(source, target\) pairs.*shape \(1, 1\)",
        ),
        (
            lambda: designer.edge_coefficients(EYE2, [(1, "a")]),
            r"pairs must be a list of \(source, target\) pairs",
        ),
        (
            lambda: designer.graph_of(np.array([[0, np.nan], [1, 0]])),
            r"closed_loop contains a non-finite value \(NaN or inf\) at index \(0, 1\)",
        ),
        (
            lambda: designer.graph_of(sp.csr_array(np.array([[0, np.nan], [1, 0]]))),
            r"closed_loop contains a non-finite value",
        ),
        (
            lambda: designer.graph_of(EYE2, np.ones((2, 3))),
            r"gain must be m×n with n = 2 columns.*got shape \(2, 3\)",
        ),
        (lambda: designer.graph_of(EYE2, tol=0), r"tol must be a number in \(0, 1\).*got 0"),
        (lambda: designer.graph_of(EYE2, tol=-1), r"tol must be a number in \(0, 1\).*got -1"),
        (lambda: designer.predict_edges([0, -1], EYE2, tol=0), r"tol must be a number in \(0, 1\)"),
        (
            lambda: designer.check_conditions(EYE2, EYE2[:, :1], [0, -1], EYE2, tol=2),
            r"tol must be a number in \(0, 1\)",
        ),
    ],
)
def test_bad_inputs_are_invalid_input_errors(call, message):
    with pytest.raises(InvalidInputError, match=message):
        call()


def test_graph_of_nan_entry_is_not_dropped_silently():
    """max(1, nan) is 1 and nan > thr is False: NaN entries once vanished from the graph."""
    M = np.array([[-1.0, 0, 0], [np.nan, -1, 0], [0, 1, -1]])
    with pytest.raises(InvalidInputError, match=r"index \(1, 0\)"):
        designer.graph_of(M)


@pytest.mark.parametrize("tol", [1e-9, np.float32(1e-6), np.float64(1e-9), 1e-300])
def test_tolerance_parsers_accept_numpy_scalars(tol):
    assert as_tolerance(tol) == float(tol)
    # optimize used to refuse np.float32 (its test was isinstance(int | float))
    from designer import optimize

    assert optimize._tolerance(tol) == float(tol)


@pytest.mark.parametrize(
    "bad",
    [
        "x",
        None,
        True,
        np.bool_(False),
        0,
        1,
        -1e-9,
        float("nan"),
        float("inf"),
        1j,
        np.array([1e-9, 1e-9]),
        b"1e-9",
    ],
)
def test_tolerance_parser_refuses(bad):
    message = r"tol must be a number in \(0, 1\), got .*; e\.g\. 1e-9\."
    with pytest.raises(InvalidInputError, match=message):
        as_tolerance(bad)


@pytest.mark.parametrize("bad", ["x", None, True, 0, -2.0, float("nan"), float("inf"), 1 + 1j])
def test_positive_parser_refuses(bad):
    with pytest.raises(InvalidInputError, match="margin must be a positive"):
        as_positive("margin", bad)
    assert as_positive("margin", None, allow_none=True) is None
    assert as_positive("margin", np.float32(0.5)) == 0.5


def test_eigenvalue_parser():
    assert as_eigenvalue("eigenvalue", np.complex64(1 + 2j)) == 1 + 2j
    assert as_eigenvalue("eigenvalue", -3) == -3
    for bad in (complex("nan+1j"), "1", None, True, [1.0]):
        with pytest.raises(InvalidInputError, match="eigenvalue must be a finite"):
            as_eigenvalue("eigenvalue", bad)


def test_achievable_basis_real_eigenvalue_is_the_kernel():
    """achievable_basis after validation: (A − λI) v ∈ Im B for every basis column."""
    A = np.array([[-1.0, 0, 0], [2, -2, 0], [0, 1, -3]])
    B = np.array([[1.0], [0], [0]])
    for lam in (0, -4.0, np.float32(-0.5), 1 + 2j):
        N = designer.achievable_basis(A, B, lam)
        assert N.shape[1] >= 1
        R = (A - complex(lam) * np.eye(3)) @ N
        Q = B / np.linalg.norm(B)
        np.testing.assert_allclose(R - Q @ (Q.T @ R), 0, atol=1e-12)


@pytest.mark.parametrize("peak", [2.0**1023, np.finfo(float).max, 1.5 * 2.0**1023])
def test_power_of_two_scale_does_not_overflow_at_the_top(peak):
    """ldexp(1, 1024) overflowed (a RuntimeWarning, an error under -W error) for peaks ≥ 2¹⁰²³."""
    x = np.array([peak, -1.0, 3.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = power_of_two_scale(x)
        y = divide_exactly(x, s)
    assert np.isfinite(s) and s == 2.0**1023
    assert np.all(np.abs(y) < 2.0)
    np.testing.assert_array_equal(y * s, x)  # exact: a power of two


def test_check_conditions_near_1e200_does_not_overflow():
    """np.linalg.norm squared entries of 1e200; the conditions are scale invariant."""
    A = np.array([[-1.0, 0, 0], [2, -2, 0], [0, 1, -3]])
    B = np.array([[1.0], [0], [0]])
    ref = designer.check_conditions(A, B, [0, -1, -4], np.eye(3))
    for s in (1e200, 1e-200):
        got = designer.check_conditions(A * s, B * s, np.array([0, -1, -4]) * s, np.eye(3))
        assert got.failing == ref.failing == ("ii", "iii")
        assert got.condition_ii.failing_columns == ref.condition_ii.failing_columns == (1,)
        assert got.condition_iii.failing_columns == ref.condition_iii.failing_columns
    got = designer.check_conditions(EYE2 * 1e200, [[1e200], [0]], [0, -1], EYE2)
    assert got.condition_i.failing_eigenvalues[0] == 1e200  # the unreachable state's mode


def test_optimize_and_assign_agree_on_dependent_inputs():
    """optimize's unpivoted QR (min/max of |diag R|) judged the second column's residual
    against the first column's tiny norm and accepted this B, numerically of rank 1
    (σ₂/σ₁ < 3ε); assign's pivoted test (relative to the largest column) refuses it."""
    from designer import optimize

    B = np.array(
        [
            [3.45584192064786e-07, 0.20082523053295329],
            [3.304370761833871e-07, 0.19202296726790524],
            [9.053558666731177e-07, 0.5261186848641314],
        ]
    )
    s = np.linalg.svd(B, compute_uv=False)
    assert s[-1] <= 3 * np.finfo(float).eps * s[0]  # numerically dependent columns
    with pytest.raises(InvalidInputError, match=r"B has dependent columns \(Ker B ≠ 0\)"):
        designer.assign(np.zeros((3, 3)), B, [-1, -2, -3], np.eye(3))
    with pytest.raises(InvalidInputError, match=r"B has dependent columns \(Ker B ≠ 0\)"):
        optimize._input_inverse(B)
    # an independent, badly scaled B: both solve it, and B⁺(B X) = X
    C = np.array([[1.0, 0.0], [0.0, 1e-8], [1.0, 1.0]])
    solve, miss = optimize._input_inverse(C)
    X = np.array([[1.0, -2.0], [3.0, 0.5]])
    np.testing.assert_allclose(solve(C @ X), X, rtol=1e-7)
    np.testing.assert_allclose(miss(C @ X), 0, atol=1e-12)


def _parsed(fn):
    try:
        arr = fn()
        return ("ok", arr.dtype.str, arr.shape, arr.tobytes())
    except InvalidInputError as err:
        return ("error", str(err))


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from([np.float64, np.complex128, np.float32, np.int64, ">f8"]),
    st.lists(
        st.floats(allow_nan=True, allow_infinity=True, width=32) | st.integers(-5, 5),
        min_size=0,
        max_size=6,
    ),
    st.sampled_from([(-1,), (1, -1)]),
)
def test_parsed_arrays_skip_the_conversion_only_when_it_would_change_nothing(dtype, values, shape):
    """A float64 or complex128 ndarray is taken as it is after its finiteness check
    (``_checks._as_array``): the same array (the very object) or the same error as the
    general conversion, for every dtype, shape and non-finite entry."""
    with np.errstate(invalid="ignore", over="ignore"):
        arr = np.array(values, dtype=np.float64).astype(dtype).reshape(shape)
    fast = _parsed(lambda: _checks._as_array("x", arr))
    assert fast == _parsed(lambda: _checks._checked_array("x", arr))
    if fast[0] == "ok" and arr.dtype in (np.dtype(np.float64), np.dtype(np.complex128)):
        assert _checks._as_array("x", arr) is arr


def test_agents_with_a_zero_input_gain_are_named_from_arrays_and_lists():
    for b in ([1.0, 0.0, 2.0, 0.0], np.array([1.0, 0.0, 2.0, 0.0]), np.array([1, 0, 2j, 0])):
        with pytest.raises(InvalidInputError, match=r"b is zero at agent\(s\) \[1, 3\]") as err:
            designer.as_agents(np.ones(4), b)
        assert err.value.details["nodes"] == [1, 3]


@pytest.mark.parametrize("tol", [1e-9, np.float64(1e-9), np.float32(1e-3), 0.5])
def test_tolerances_of_every_real_type_parse_to_the_same_float(tol):
    assert _checks.as_tolerance(tol) == float(tol)
    for bad in (0.0, 1.0, float("nan"), float("inf"), -1e-9, True, "1e-9", [1e-9]):
        with pytest.raises(InvalidInputError, match="tol must be a number in"):
            _checks.as_tolerance(bad)


@pytest.mark.parametrize("dtype", [np.float64, np.complex128])
@pytest.mark.parametrize("bad", [None, np.nan, np.inf, 1e308])
def test_large_parsed_arrays_are_checked_by_one_sum_with_the_same_verdict(dtype, bad):
    """From _checks' sum threshold on, the finiteness of a float64/complex128 array taken as it
    is comes from all_finite (a sum; finite entries whose sum overflows are still accepted)."""
    arr = np.ones((80, 80), dtype=dtype)
    if bad is not None:
        arr[-1, -1] = bad
        arr[-1, -2] = bad
    fast = _parsed(lambda: _checks.as_matrix("A", arr))
    assert fast == _parsed(lambda: _checks._checked_array("A", arr))
    assert (fast[0] == "ok") == bool(np.isfinite(arr).all())
