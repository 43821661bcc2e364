"""designer._linalg and _checks: the overflow-safe norm, the product, the finiteness test."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer._checks import all_finite
from designer._linalg import matmul, safe_norm


def _reference(x: np.ndarray) -> float:
    """The 2-norm by math.hypot (scales internally): independent of safe_norm's paths."""
    data = np.asarray(x).reshape(-1)
    parts = np.concatenate([data.real, data.imag]) if np.iscomplexobj(data) else data
    return math.hypot(*parts.astype(np.float64).tolist())


# sizes on both sides of the math.hypot path (2048 real numbers) and of the plain sum
SIZES = (5, 3000, 100_000)


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("scale", [1e300, 1e200, 1e155, 1.0, 1e-155, 1e-200, 1e-300, 1e-310])
@pytest.mark.parametrize("kind", ["real", "complex"])
def test_safe_norm_at_the_ends_of_the_range(size, scale, kind):
    """No overflow, no underflow to 0, no warning (warnings are errors here)."""
    rng = np.random.default_rng(size)
    x = rng.uniform(0.5, 1.0, size) * rng.choice([-1.0, 1.0], size)
    if kind == "complex":
        x = x + 1j * rng.uniform(0.5, 1.0, size)
    x = x * scale
    got = safe_norm(x)
    want = _reference(x)
    assert math.isfinite(got) and got > 0
    # subnormal data carry fewer digits; the norm is as good as the data
    rel = 1e-12 if scale >= 1e-300 else 1e-6
    assert got == pytest.approx(want, rel=rel)


@pytest.mark.parametrize("size", SIZES)
def test_safe_norm_of_mixed_magnitudes(size):
    """One entry near 1e300 beside entries near 1e-300: the large one decides, finitely."""
    x = np.full(size, 1e-300)
    x[size // 2] = 3e300
    assert safe_norm(x) == pytest.approx(3e300, rel=1e-12)
    x[size // 2] = 1e-290  # all tiny: not flushed to zero by squaring
    assert safe_norm(x) == pytest.approx(_reference(x), rel=1e-12)


def test_safe_norm_beyond_double_precision_and_non_finite_data():
    assert safe_norm(np.full(10_000, 1e308)) == math.inf
    x = np.ones(10_000)
    x[7] = np.nan
    assert math.isnan(safe_norm(x))
    x[7] = np.inf
    assert safe_norm(x) == math.inf
    assert safe_norm(np.zeros(10_000)) == 0.0
    assert safe_norm(np.zeros((0, 3))) == 0.0


def test_safe_norm_of_other_types():
    rng = np.random.default_rng(2)
    dense = rng.normal(size=(80, 80)) * 1e-250
    dense[dense < 0] = 0.0
    sparse = sp.csr_array(dense)
    assert safe_norm(sparse) == pytest.approx(_reference(dense), rel=1e-12)
    assert safe_norm(dense.astype(np.float32) * 0 + 1) == pytest.approx(80.0, rel=1e-12)
    z = (rng.normal(size=5000) + 1j * rng.normal(size=5000)).astype(np.complex64)
    assert safe_norm(z) == pytest.approx(_reference(z.astype(np.complex128)), rel=1e-6)
    assert safe_norm(np.arange(3000)) == pytest.approx(_reference(np.arange(3000.0)), rel=1e-12)


@settings(max_examples=60)
@given(st.integers(-1070, 1000), st.integers(1, 6000), st.booleans(), st.integers(0, 2**32 - 1))
def test_safe_norm_scales_with_the_data(exponent, size, complex_, seed):
    """‖2ᵏ x‖ = 2ᵏ ‖x‖ over the whole exponent range (powers of two scale exactly)."""
    rng = np.random.default_rng(seed)
    x = rng.normal(size=size) + (1j * rng.normal(size=size) if complex_ else 0)
    base = safe_norm(x)
    scaled = safe_norm(np.ldexp(x.real, exponent) + (1j * np.ldexp(x.imag, exponent)))
    if exponent >= -1000:  # the data stay normal numbers: the same digits
        assert scaled == pytest.approx(math.ldexp(base, exponent), rel=1e-12)
    else:  # partly subnormal: the digits lost are the data's
        assert scaled == pytest.approx(math.ldexp(base, exponent), rel=1e-3, abs=1e-320)


SHAPES = [(3, 4, 5), (70, 70, 70), (300, 200, 16), (1, 400, 900), (500, 500, 1)]


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("kinds", ["rr", "rc", "cr", "cc"])
def test_matmul_is_the_product(shape, kinds):
    n, k, p = shape
    rng = np.random.default_rng(n * k * p)

    def make(rows, cols, kind):
        x = rng.normal(size=(rows, cols))
        return x + 1j * rng.normal(size=(rows, cols)) if kind == "c" else x

    a, b = make(n, k, kinds[0]), make(k, p, kinds[1])
    want = a @ b
    for left, right in [(a, b), (np.asfortranarray(a), b[:, :]), (a[:, ::-1][:, ::-1], b.T.T)]:
        got = matmul(left, right)
        assert got.shape == want.shape and got.dtype == want.dtype
        assert got.flags.c_contiguous
        scale = np.abs(a).max() * np.abs(b).max() * k
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * scale)


def test_matmul_overflow_gives_inf_without_a_warning():
    a = np.full((100, 100), 1e300)
    b = np.full((100, 100), 1e300) * (1 + 1j)
    assert not np.isfinite(matmul(a, b)).any()
    assert not np.isfinite(matmul(a, a)).any()


@pytest.mark.parametrize("size", [10, 5000, 200_000])
@pytest.mark.parametrize("order", ["C", "F", "strided"])
@pytest.mark.parametrize("kind", ["real", "complex", "complex64"])
def test_all_finite_is_the_entrywise_test(size, order, kind):
    """The sum shortcut never says finite for inf or NaN, and never refuses finite data
    whose sum overflows (1e308 entries)."""
    rng = np.random.default_rng(size)
    x = rng.normal(size=(2, size))
    if kind != "real":
        x = x + 1j * rng.normal(size=(2, size))
    if kind == "complex64":
        x = x.astype(np.complex64)
    x = np.asfortranarray(x) if order == "F" else x[:, ::2] if order == "strided" else x
    assert all_finite(x)
    huge = np.full_like(x, 1e308 if kind != "complex64" else 3e38)
    assert all_finite(huge)  # the sum overflows, the entries are finite
    for bad in (np.inf, -np.inf, np.nan, complex(0, np.inf), complex(np.nan, 0)):
        if kind == "real" and isinstance(bad, complex):
            continue
        y = x.copy(order="K")
        y[1, y.shape[1] // 2] = bad
        assert not all_finite(y)
        h = huge.copy(order="K")
        h[0, 0] = bad  # beside entries whose sum overflows
        assert not all_finite(h)
    # +inf and −inf that would cancel in a careless check
    z = x.copy(order="K")
    z[0, 0], z[1, -1] = np.inf, -np.inf
    assert not all_finite(z)
