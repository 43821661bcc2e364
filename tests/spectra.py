"""Comparing spectra without depending on the sign of rounding noise.

Sorting complex eigenvalues (``np.sort_complex``, or a lexicographic sort on
rounded parts) is discontinuous: a real part of −4e−16 instead of +4e−16 puts
``j`` before ``0`` and the two sorted lists no longer line up.  Here each
expected eigenvalue is matched to a computed one by a minimum-cost assignment
(Hungarian method, ``scipy.optimize.linear_sum_assignment`` on the distances),
which is continuous in the values, and the matched pairs are compared.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment

__all__ = ["assert_same_spectrum", "matched"]


def matched(
    actual: npt.ArrayLike, expected: npt.ArrayLike
) -> tuple[npt.NDArray[np.complex128], npt.NDArray[np.complex128]]:
    """``actual`` reordered to face ``expected`` (minimum total distance), and ``expected``."""
    got = np.asarray(actual, dtype=complex).ravel()
    want = np.asarray(expected, dtype=complex).ravel()
    assert got.shape == want.shape, f"{got.size} eigenvalues, expected {want.size}"
    rows, cols = linear_sum_assignment(np.abs(got[:, None] - want[None, :]))
    order = np.empty(want.size, dtype=int)
    order[cols] = rows
    return got[order], want


def assert_same_spectrum(
    actual: npt.ArrayLike, expected: npt.ArrayLike, *, atol: float, rtol: float = 0.0
) -> None:
    """The two multisets of eigenvalues agree within ``atol + rtol·|expected|``, pair by pair."""
    got, want = matched(actual, expected)
    np.testing.assert_allclose(got, want, atol=atol, rtol=rtol)
