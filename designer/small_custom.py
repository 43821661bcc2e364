"""A caller-given eigenstructure for a few diagonal agents, in one pass (docs/theory.md §2, §3).

:func:`designer.formation` with ``topology="custom"`` is :func:`designer.assign`
followed by Problem 1's checks: the eigenvalue-shift bound from
``G = V⁻¹ (M V − V J)``, the left eigenvector (row of ``V⁻¹``), ``M f = 0`` and
the graph.  For ``2 ≤ n ≤`` :data:`~designer.structural_checks.SMALL_DESIGN_N`
diagonal agents ``ẋᵢ = aᵢxᵢ + bᵢuᵢ`` and simple eigenvalues that is a few
microseconds of arithmetic on ``n × n`` arrays inside a millisecond of set-up:
validating the same arrays twice, scaling the columns of ``V`` twice, forming
``M V − V J`` twice, one LU for the gain and two more ``?gesv`` for ``G`` and
the left eigenvector.  :func:`small_custom` computes the same numbers once,
with the same floating-point operations in the same order (the gain
``F = W V⁻¹`` with ``W = B⁻¹ (V J − A V)``, the closed loop ``M = A + B F``
recomputed from it, its rounding bound, the real-gain test, the residual,
``G``, the left eigenvector and ``M f``), and the same LU of ``V`` for every
solve (reused above :data:`~designer._linalg.SMALL_SOLVE_N`, as the general
path's ``solve`` does).

It answers only *clean* designs: a gain that :func:`designer.assign` would
return without projecting or refusing, a closed loop whose plain rounding bound
is negligible (no compensated recomputation needed), a residual within the
tolerance, 0 simple, the other eigenvalues certified in the open left
half-plane, a representable and accurate left eigenvector, ``M f = 0`` — no
note to write.  Anything else returns None and the caller runs the general
path, which raises its errors and writes its notes.  So a design from here is
never labelled "converges" unless the general verifier would say so on the
same numbers (pinned array for array by tests/designer/test_small_custom.py).
"""

from __future__ import annotations

import numpy as np

from . import structural_checks
from ._accurate import gamma
from ._linalg import (
    column_scales,
    divide_exactly,
    factor_eigenvectors,
    power_of_two_scale,
    safe_norm,
    solve,
)
from .agents import Agents
from .assign import CANCELLATION_SHARE, _self_conjugate_eigenvalues
from .design import FormationDesign, Verification
from .errors import IllConditionedError
from .graph import checked_graph
from .jordan import perturbation_bound
from .structural_checks import _formation_check, _relative

__all__ = ["small_custom"]

_EPS = float(np.finfo(float).eps)
_SQRT_EPS = float(np.sqrt(_EPS))


def small_custom(
    agents: Agents,
    f: np.ndarray,
    k0: int,
    lam: np.ndarray,
    V: np.ndarray,
    sizes: np.ndarray,
    tol: float,
) -> FormationDesign | None:
    """The custom design of checked data, or None for the general path.

    ``k0``, ``lam`` (the block of ``f`` set to 0), ``V`` (complex128, a private
    copy) and ``sizes`` are ``formations._custom_eigenstructure``'s.  None
    when the agents are not diagonal, ``n`` is outside ``2..SMALL_DESIGN_N``,
    a Jordan block is longer than 1, or the design is not clean (module
    docstring).  O(n³) on ``n × n`` arrays.
    """
    n = f.size
    if not (agents.is_diagonal and 2 <= n <= structural_checks.SMALL_DESIGN_N):
        return None
    if sizes.size != n:  # a Jordan block longer than 1 (the sizes sum to n)
        return None
    a, b = agents.a, agents.b
    assert a is not None and b is not None
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # assign: columns of V scaled by powers of two (exact), W = B⁻¹ (V J − A V)
        d = column_scales(V)  # one scale per column: every block has size 1
        Vs = V * d[np.newaxis, :]
        W = (Vs * lam[np.newaxis, :] - a[:, None] * Vs) / b[:, None]
        if not np.isfinite(W).all():
            return None
        try:
            lu_piv, condition = factor_eigenvectors(Vs)
        except IllConditionedError:
            return None
        F = solve(Vs, W.T, lu_piv, trans=True).T
        # M = A + B F and the bound γ (‖A‖ + ‖B‖ ‖F‖) on its rounding (‖diag(a)‖ = ‖a‖);
        # a non-finite F (refused by assign) makes M non-finite: one test for both
        M = b[:, None] * F
        M.flat[:: n + 1] += a  # the diagonal
        if not np.isfinite(M).all():
            return None
        size = safe_norm(a) + safe_norm(b) * safe_norm(F)
        rounding = gamma(3 if np.iscomplexobj(M) else 2) * size
        lam_peak = float(np.abs(lam).max())
        if not rounding <= CANCELLATION_SHARE * _EPS * (safe_norm(M) + lam_peak):
            return None  # the general path recomputes M by compensated arithmetic
        is_real = False
        real_data = not (np.iscomplexobj(a) or np.iscomplexobj(b))
        # real eigenvalues are self-conjugate (the test's answer for them, without its set-up)
        if real_data and (not lam.imag.any() or _self_conjugate_eigenvalues(lam)):
            row_imag = np.abs(F.imag).max(axis=1)
            moved = np.abs(b) * row_imag
            peak = float(np.abs(M).max())
            if float(moved.max(initial=0.0)) <= _SQRT_EPS * max(1.0, peak):
                F = np.ascontiguousarray(F.real)
                M = np.ascontiguousarray(M.real)
                is_real = True
        # the residual (‖M V − V J‖ + ρ ‖V‖) / ((‖M‖ + max|λ|) ‖V‖), unscaled in this range
        if not 1e-100 < max(float(np.abs(M).max()), lam_peak) < 1e100:
            return None
        R = M @ Vs - Vs * lam[np.newaxis, :]
        miss = safe_norm(R)
        if not np.isfinite(miss):
            return None
        M_norm = safe_norm(M)
        V_norm = safe_norm(Vs)
        denom = (M_norm + lam_peak) * V_norm
        numerator = miss + rounding * V_norm
        residual = numerator / denom if denom > 0 else numerator
        if not residual <= tol:
            return None
        # Problem 1: the eigenvalues of M are those of Λ + G, G = V⁻¹ R (the same R)
        shift = perturbation_bound(safe_norm(solve(Vs, R, lu_piv)), 1)
        zero_count = int(np.count_nonzero(np.abs(lam) <= tol * max(1.0, lam_peak)))
        others = lam.real.copy()  # Re λ of the other columns: column k0 left out
        others[k0] = -np.inf
        margin = float(-others.max())
        if not (zero_count == 1 and margin > 0 and margin - shift > 0 and shift < margin / 2):
            return None
        # left eigenvector: row k0 of V⁻¹ with wᵀ f = 1
        e = np.zeros(n, dtype=np.complex128)
        e[k0] = 1.0
        y = solve(Vs, e, lu_piv, trans=True)
        w = (y / (y @ (f * d[k0]))) * d[k0]
        if not np.isfinite(w).all():
            return None
        w_scaled = divide_exactly(w, power_of_two_scale(w))
        w_miss = _relative(safe_norm(w_scaled @ M), M_norm * safe_norm(w_scaled))
        if not w_miss <= np.sqrt(tol):
            return None
    formation_residual, _ = _formation_check(M, None, f, M_norm=M_norm)
    if not formation_residual <= tol:
        return None
    verification = Verification(
        converges=True,
        margin=margin,
        residual=residual,
        formation_residual=formation_residual,
        condition=condition,
        is_real=is_real,
        tolerance=tol,
        method="residual",
        left_eigenvector=w,
        notes=(),
    )
    return FormationDesign(
        problem="scalable",
        topology="custom",
        agents=agents,
        formation=f,
        gain=F,
        closed_loop=M,
        eigenvalues=lam,
        eigenvectors=V,
        block_sizes=(1,) * n,
        graph=checked_graph(M, F, float(tol)),
        verification=verification,
        structure={"kind": "dense"},
        extras={"formation_column": k0, "eigenvalue_shift_bound": shift},
    )
