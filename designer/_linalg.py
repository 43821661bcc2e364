"""Dense linear-algebra helpers shared by the designer (private)."""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla

from .errors import IllConditionedError

__all__ = ["MAX_CONDITION", "factor_eigenvectors", "condition_estimate"]

#: cond(V) above this is an error (SPEC §2).
MAX_CONDITION = 1e12


def condition_estimate(lu: np.ndarray, norm_1: float) -> float:
    """1-norm condition number of ``V`` from its LU factors (LAPACK ``?gecon``, O(n²))."""
    gecon = sla.lapack.zgecon if np.iscomplexobj(lu) else sla.lapack.dgecon
    rcond, info = gecon(lu, norm_1, norm="1")
    if info != 0 or not np.isfinite(rcond) or rcond <= 0.0:
        return float("inf")
    return float(1.0 / rcond)


def factor_eigenvectors(V: np.ndarray) -> tuple[tuple[np.ndarray, np.ndarray], float]:
    """LU-factor the eigenvector matrix and estimate its condition number.

    Raises
    ------
    IllConditionedError
        When ``V`` is singular or its condition estimate exceeds 1e12.
    """
    with warnings.catch_warnings():
        # a singular V gets its own error below, with advice
        warnings.simplefilter("ignore", sla.LinAlgWarning)
        lu, piv = sla.lu_factor(V, check_finite=False)
    cond = condition_estimate(lu, float(np.linalg.norm(V, 1)))
    if not cond <= MAX_CONDITION:
        shown = "∞ (singular)" if not np.isfinite(cond) else f"{cond:.3g}"
        raise IllConditionedError(
            f"the eigenvector matrix is singular or ill-conditioned (cond ≈ {shown} > 1e12); "
            "choose eigenvectors that are further from linearly dependent.",
            condition=cond,
        )
    return (lu, piv), cond
