"""The spectrum comparison of ``tests/spectra.py`` does not depend on the sign of rounding noise."""

from __future__ import annotations

import numpy as np
import pytest

from tests.spectra import assert_same_spectrum, matched


def test_noise_that_reorders_a_lexicographic_sort_is_harmless():
    expected = np.array([0, 1j, -1, -2, -3, -4])
    computed = np.array([-3.8e-16 + 1j, 2e-16 + 0j, -1, -2, -3, -4])
    # np.sort_complex puts j before 0 here, the failure this helper replaces
    assert np.sort_complex(computed)[-2:].imag.tolist() == [1, 0]
    assert_same_spectrum(computed, expected, atol=1e-12)


def test_a_different_spectrum_is_caught():
    with pytest.raises(AssertionError):
        assert_same_spectrum([0, -1, -2], [0, -1, -2.1], atol=1e-6)
    with pytest.raises(AssertionError):
        assert_same_spectrum([0, -1, -1], [0, -1, -2], atol=1e-6)  # multiplicities count


def test_matched_pairs_each_expected_value_with_its_nearest_computed_one():
    got, want = matched([-2.0, 1j, 0.0], [0, -2, 1j])
    np.testing.assert_array_equal(got, want)
