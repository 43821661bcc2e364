"""Checks recomputed on the returned numbers, shared by every design family (docs/theory.md §3, §5).

- :func:`rounding_bound` — how far the exact ``A + B F`` of a returned gain may
  be from its computed image (Higham, *Accuracy and Stability*, §3).
- :func:`problem1_verification` — Problem 1 (Proposition 1) on a dense closed
  loop by a deflated eigen-solve (small n).

Used by :mod:`designer.repair` and :mod:`designer.optimize` (neither imports
the other for these checks).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ._linalg import divide_exactly, power_of_two_scale, safe_norm
from .design import Agents, Verification
from .graph import DEFAULT_TOL

#: unit roundoff (with 1 % to spare for the bounds' own rounding)
_U = 0.5 * float(np.finfo(float).eps) * 1.01

__all__ = [
    "problem1_verification",
    "assigned_problem1_verification",
    "rounding_bound",
    "sparse_problem1_verification",
    "certified_disc_rate",
    "rightmost_eigenvalues",
    "arnoldi_contradicts",
    "diagonal_closed_loop",
    "sparse_rounding_bound",
]


def rounding_bound(
    agents: Agents, A: np.ndarray, B: np.ndarray, F: np.ndarray, M: np.ndarray
) -> np.ndarray:
    """Entrywise bound on ``|fl(A + B F) − (A + B F)|`` (Higham, *Accuracy and Stability*, §3).

    ``M`` is the computed ``A + B F``.  Diagonal agents: one product and one sum
    per entry (the other terms of ``B @ F`` are exact zeros), so
    ``u (|bᵢ| |Fᵢⱼ| + |Mᵢⱼ|)`` with ``u = eps/2``; ``m`` inputs:
    ``γ_{m+1} (|A| + |B| |F|)``.  O(n² m).
    """
    u = 0.5 * float(np.finfo(float).eps) * 1.01
    with np.errstate(over="ignore"):
        if agents.is_diagonal:
            b = np.abs(np.asarray(agents.b))
            return u * (b[:, None] * np.abs(F) + np.abs(M))  # type: ignore[no-any-return]
        m = B.shape[1]
        gamma = (m + 1) * u / (1.0 - (m + 1) * u)
        return gamma * (np.abs(A) + np.abs(B) @ np.abs(F))  # type: ignore[no-any-return]


# -- Problem 1 on a dense closed loop -------------------------------------------------------


def problem1_verification(
    closed_loop: np.ndarray,
    formation: np.ndarray | None,
    *,
    is_real: bool,
    tol: float = DEFAULT_TOL,
    notes: Sequence[str] = (),
    rounding: np.ndarray | None = None,
) -> tuple[Verification, np.ndarray, np.ndarray]:
    """Check Problem 1 on a dense closed loop by eigen-solves (small n).

    Problem 1 holds iff ``M f = 0``, 0 is a simple eigenvalue and every other
    eigenvalue has ``Re < 0`` (Proposition 1).  With ``U = [f/‖f‖, Q]``
    unitary, ``M f = 0`` makes ``Uᴴ M U`` block upper triangular, so the
    spectrum is ``{0} ∪ spec(G)`` with ``G = (Uᴴ M U)[1:, 1:]``: the verdict
    uses the eigenvalues of the deflated ``G``, never a guess of which computed
    eigenvalue of ``M`` "is" the zero one.

    Parameters
    ----------
    closed_loop : (n, n) ndarray
        ``M``, as computed.
    formation : (n,) ndarray or None
        ``f``.
    is_real : bool
        Whether the gain is real (a real left eigenvector is then returned real).
    tol : float
        Relative tolerance of ``‖M f‖ / (‖M‖ ‖f‖)`` and of the eigenvalue 0.
    notes : sequence of str
        Notes to carry into the verification.
    rounding : (n, n) ndarray, optional
        Entrywise bound ``E`` on how far the exact closed loop (``A + B F`` of the
        returned gain) may be from ``closed_loop`` (:func:`rounding_bound`).
        Convergence is then certified only if it survives ``E``: the formation
        residual plus ``‖E |f|‖ / (‖M‖ ‖f‖)`` within ``tol``, and the eigenvalue
        shift allowed by Bauer–Fike, ``cond(V̂) ‖E‖_F``, below half the margin.

    Returns
    -------
    verification : Verification
        ``method="eigensolve"``; ``residual`` is that of the eigen-decomposition
        ``‖M V̂ − V̂ Λ̂‖ / (‖M‖ ‖V̂‖)``; ``condition`` is cond(V̂) of the computed
        eigenvectors, or None when they are numerically dependent (a defective
        loop: cond(V̂) = ∞, said in the notes).
    eigenvalues : (n,) ndarray
        Eigenvalues of ``M`` sorted by decreasing real part.
    eigenvectors : (n, n) ndarray
        The matching eigenvectors (columns).

    Notes
    -----
    Two dense eigen-solves and one SVD: O(n³).  Norms and residuals are taken
    on ``M`` and ``f`` scaled exactly by powers of two, so entries from
    1e-300 to 1e300 neither overflow nor underflow.
    """
    M = np.asarray(closed_loop, dtype=np.complex128)
    n = M.shape[0]
    scale = max(1.0, float(np.abs(M).max()) if M.size else 0.0)
    lam, vecs = np.linalg.eig(M)
    order = np.lexsort((lam.imag, -lam.real))
    lam, vecs = lam[order], vecs[:, order]
    # residuals on M scaled exactly by a power of two (‖M‖ of entries above 1e154 overflows)
    s_M = power_of_two_scale(M)
    M_unit = divide_exactly(M, s_M)
    M_norm = safe_norm(M_unit)
    eig_residual = safe_norm(M_unit @ vecs - vecs * divide_exactly(lam, s_M)) / max(
        M_norm * safe_norm(vecs), 1e-300
    )
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        condition = float(np.linalg.cond(vecs)) if n else 1.0
    messages = list(notes)
    reported_condition: float | None = condition
    if not np.isfinite(condition):
        # a defective loop: the computed eigenvectors are numerically dependent, no finite
        # cond(V̂) exists to report (and Bauer–Fike certifies nothing below)
        reported_condition = None
        condition = float("inf")
        messages.append(
            "the computed eigenvectors of the closed loop are numerically dependent (a "
            "defective or nearly defective M): cond(V̂) is not reported"
        )
    if formation is None:
        messages.append(
            "no formation vector was given and no eigenvalue is exactly 0: Problem 1 not checked."
        )
        verification = Verification(
            converges=False,
            margin=float(-lam.real.max()),
            residual=eig_residual,
            formation_residual=float("nan"),
            condition=reported_condition,
            is_real=is_real,
            tolerance=tol,
            method="eigensolve",
            notes=tuple(messages),
        )
        return verification, lam, vecs
    f = np.asarray(formation, dtype=np.complex128)
    s_f = power_of_two_scale(f)
    f_unit = divide_exactly(f, s_f)
    f_norm = safe_norm(f_unit)
    formation_residual = safe_norm(M_unit @ f_unit) / max(M_norm * f_norm, 1e-300)
    U = sla.qr(f_unit[:, None] / f_norm)[0]
    G = (U.conj().T @ M @ U)[1:, 1:]
    others = np.linalg.eigvals(G) if n > 1 else np.zeros(0, dtype=np.complex128)
    margin = float(-others.real.max()) if others.size else float("inf")
    holds_formation = formation_residual <= tol
    stable = margin > tol * scale
    certified = True
    if rounding is not None:
        # the exact loop is M + Δ with |Δ| ≤ E entrywise: ‖Δ f‖ ≤ ‖E |f|‖, and its
        # eigenvalues are within cond(V̂) ‖Δ‖₂ ≤ cond(V̂) ‖E‖_F of M's (Bauer–Fike)
        with np.errstate(over="ignore", invalid="ignore"):
            E_unit = divide_exactly(np.asarray(rounding, dtype=np.float64), s_M)
            f_spread = safe_norm(E_unit @ np.abs(f_unit)) / max(M_norm * f_norm, 1e-300)
            shift = condition * safe_norm(E_unit) * s_M
        certified = bool(formation_residual + f_spread <= tol and shift < margin / 2)
        if not certified and holds_formation and stable:  # noted when it changes the verdict
            messages.append(
                f"the closed loop A + B F of the returned gain is only known to "
                f"±{shift:.2e} in its eigenvalues and ±{f_spread:.2e} in the relative "
                "‖M f‖ in double precision (margin "
                f"{margin:.3g}) — some |aᵢ| or |bᵢ Fᵢⱼ| is far above the eigenvalues, or "
                "the eigenvectors are nearly dependent — so convergence is not "
                "certified; rescale time (divide A, B and the eigenvalues by a common "
                "factor) or the states"
            )
    converges = bool(holds_formation and stable and certified)
    left: np.ndarray | None = None
    if not holds_formation:
        messages.append(
            f"‖M f‖/(‖M‖‖f‖) = {formation_residual:.3g} > {tol:.0e}: f is no longer an "
            "eigenvector for eigenvalue 0, so the agents do not converge to the formation."
        )
    if holds_formation and not stable:
        bad = others[others.real >= -tol * scale]
        shown = ", ".join(f"{z:.4g}" for z in bad[:5])
        messages.append(
            f"besides the formation's 0, eigenvalue(s) {shown} have Re ≥ 0: 0 is not simple "
            "or some mode does not decay, so Problem 1 fails."
        )
    if converges:
        # wᵀ M = 0, wᵀ f = 1: the left singular vector of the smallest singular value,
        # normalised against f of unit size, then divided by f's scale (may overflow)
        u = sla.svd(M_unit)[0][:, -1]
        w_unit = np.conj(u)
        w_unit = w_unit / (w_unit @ f_unit)
        with np.errstate(over="ignore", invalid="ignore"):
            w = divide_exactly(w_unit, s_f)
        if np.all(np.isfinite(w)):
            real = is_real and bool(np.all(np.abs(w.imag) <= 1e-12 * float(np.abs(w).max())))
            left = w.real.copy() if real else w
        else:
            messages.append(
                "the left eigenvector (wᵀ f = 1, entries about 1/|f|) overflows double "
                "precision for this scale of f: not reported; multiply f by a constant."
            )
    verification = Verification(
        converges=converges,
        margin=margin,
        residual=eig_residual,
        formation_residual=formation_residual,
        condition=reported_condition,
        is_real=is_real,
        tolerance=tol,
        method="eigensolve",
        left_eigenvector=left,
        notes=tuple(messages),
    )
    return verification, lam, vecs


# -- Problem 1 on a closed loop with a known eigen-decomposition (large dense n) -------------


def _real_part_if_real(X: np.ndarray) -> np.ndarray:
    return X.real if np.iscomplexobj(X) and not np.any(X.imag) else X


#: below this share of nonzero entries, products with the eigenvectors are sparse products
SPARSE_PRODUCT_DENSITY = 0.05


def _times(X: np.ndarray, V: np.ndarray) -> np.ndarray:
    """``X @ V``; a sparse product when ``V`` is mostly zeros (the same sums, fewer terms)."""
    if V.size and np.count_nonzero(V) <= SPARSE_PRODUCT_DENSITY * V.size:
        return np.asarray(X @ sp.csc_array(V))
    return np.asarray(X @ V)


def assigned_problem1_verification(
    closed_loop: np.ndarray,
    eigenvectors: np.ndarray,
    inverse: np.ndarray,
    eigenvalues: np.ndarray,
    formation_index: int,
    *,
    is_real: bool,
    tol: float = DEFAULT_TOL,
    notes: Sequence[str] = (),
    rounding: np.ndarray | None = None,
) -> Verification:
    """Problem 1 for ``M`` built as ``V Λ V⁻¹``, proved by Bauer–Fike without an eigen-solve.

    ``V⁻¹ M̃ V = Λ + K`` for the exact closed loop ``M̃ = M + Δ`` (``|Δ| ≤ rounding``)
    with ``K = V⁻¹ (M V − V Λ + Δ V)``, so every eigenvalue of ``M̃`` lies within
    ``s = ‖K‖₂`` of a claimed ``λ_k`` (``Λ`` diagonal, Bauer–Fike), and — by continuity
    in ``Λ + tK`` — a disc disjoint from the others holds exactly one eigenvalue.
    ``s`` is bounded on the returned numbers: ``‖V⁻¹‖₂ ≤ ‖X‖_F / (1 − δ)`` for the
    computed inverse ``X`` with ``δ = ‖I − X V‖_F`` (plus the rounding of that
    product) below 1/2, and ``‖M V − V Λ‖_F`` plus its own rounding
    (``γ_{n+1}``, Higham §3.5).  Problem 1 holds when ``‖M f‖`` (with the spread of
    ``Δ``) is within ``tol``, 0 is assigned once (column ``formation_index``) and
    every other ``Re λ_k ≤ −margin`` with ``s < margin / 2``: then the disc around 0
    holds one eigenvalue and all others have ``Re ≤ −(margin − s)``.

    Parameters
    ----------
    closed_loop : (n, n) ndarray
        ``M``, as computed.
    eigenvectors : (n, n) ndarray
        ``V``.
    inverse : (n, n) ndarray
        The computed ``X ≈ V⁻¹`` (its accuracy is measured here, not assumed).
    eigenvalues : (n,) ndarray
        ``λ``, one per column of ``V``; the formation's is 0.
    formation_index : int
        The column of ``V`` that is the formation ``f`` (eigenvalue 0).
    is_real : bool
        Whether the gain is real (the left eigenvector is then returned real).
    tol : float
        Relative tolerance of ``‖M f‖ / (‖M‖ ‖f‖)``.
    notes : sequence of str
        Notes to carry into the verification.
    rounding : (n, n) ndarray, optional
        Entrywise bound on ``|Δ|`` (:func:`rounding_bound`).

    Returns
    -------
    Verification
        ``method="residual"``; ``margin`` is the certified ``margin − s`` (a lower
        bound on the true rate); ``residual`` is ``‖K‖₂``'s bound ``s`` relative to
        ``‖M‖_F + max|λ|``; ``condition`` is ``‖V‖_F ‖X‖_F``; the left eigenvector
        is row ``formation_index`` of ``X`` scaled to ``wᵀ f = 1``, reported when
        ``wᵀ M = 0`` holds to ``√tol``.

    Notes
    -----
    Two matrix products (``M V`` and ``X V``; real arithmetic for real data, sparse
    products for a sparse ``V``): at most O(n³) with the constant of a product,
    against the dense eigen-solves of :func:`problem1_verification` — about 20
    times cheaper at n = 2000 for a dense ``V``.
    """
    n = closed_loop.shape[0]
    k0 = int(formation_index)
    lam = np.asarray(eigenvalues, dtype=np.complex128)
    s_M = power_of_two_scale(np.array([np.abs(closed_loop).max(), np.abs(lam).max()]))
    M = _real_part_if_real(divide_exactly(np.asarray(closed_loop), s_M))
    lam_s = divide_exactly(lam, s_M)
    s_V = power_of_two_scale(eigenvectors)
    V = _real_part_if_real(divide_exactly(np.asarray(eigenvectors), s_V))
    X = _real_part_if_real(np.asarray(inverse) * s_V)  # (V / s)⁻¹ = s V⁻¹
    u = _U * (4.0 if np.iscomplexobj(M) or np.iscomplexobj(V) else 1.0)
    g = (n + 2) * u / (1.0 - (n + 2) * u)
    M_norm, V_norm, X_norm = safe_norm(M), safe_norm(V), safe_norm(X)
    lam_peak = float(np.abs(lam_s).max()) if n else 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        R = _times(M, V) - V * lam_s[np.newaxis, :]
        R_norm = safe_norm(R) + g * (M_norm * V_norm + V_norm * lam_peak)
        D = _times(X, V)
        D[np.diag_indices(n)] -= 1.0
        delta = safe_norm(D) + g * X_norm * V_norm
        E_norm = 0.0
        if rounding is not None:
            E_norm = safe_norm(divide_exactly(np.asarray(rounding, dtype=np.float64), s_M))
        inverse_norm = X_norm / (1.0 - delta) if delta < 0.5 else float("inf")
        shift = inverse_norm * (R_norm + E_norm * V_norm) * (1 + 4 * u)
    messages = list(notes)
    others = np.delete(lam_s, k0)
    margin_s = float(-others.real.max()) if others.size else float("inf")
    scale = max(M_norm + lam_peak, 1e-300)
    zero_assigned = lam_s[k0] == 0
    if not zero_assigned:
        messages.append(f"column {k0} is assigned {lam[k0]:.3g}, not 0: Problem 1 not checked.")
    if not margin_s > 0:
        worst = int(np.delete(np.arange(n), k0)[int(np.argmax(others.real))])
        messages.append(
            f"eigenvalue {lam[worst]:.6g} (column {worst}) has Re ≥ 0: 0 is not simple or "
            "some mode does not decay, so Problem 1 fails."
        )
    certified = bool(np.isfinite(shift) and shift < margin_s / 2)
    if margin_s > 0 and not certified:
        messages.append(
            f"the residual allows the eigenvalues to move by up to {shift * s_M:.2e} "
            f"(‖I − V⁻¹V‖ ≈ {delta:.1e}), comparable with the margin {margin_s * s_M:.3g}: "
            "convergence is not certified"
        )
    f_unit = V[:, k0]
    f_norm = safe_norm(f_unit)
    denominator = max(M_norm * f_norm, 1e-300)
    formation_residual = safe_norm(M @ f_unit) / denominator
    spread = 0.0
    if rounding is not None:
        E = divide_exactly(np.asarray(rounding, dtype=np.float64), s_M)
        spread = safe_norm(E @ np.abs(f_unit)) / denominator
    holds_formation = formation_residual + spread <= tol
    if not holds_formation:
        messages.append(
            f"‖M f‖/(‖M‖‖f‖) = {formation_residual:.3g} (+{spread:.1e} rounding) > {tol:.0e}: "
            "f is no longer an eigenvector for eigenvalue 0."
        )
    converges = bool(zero_assigned and margin_s > 0 and certified and holds_formation)
    left: np.ndarray | None = None
    if converges:
        w = np.asarray(X[k0], dtype=np.complex128)
        w = w / (w @ f_unit)  # wᵀ f_unit = 1, f_unit = f / s_V
        miss = safe_norm(w @ M) / max(M_norm * safe_norm(w), 1e-300)
        if miss <= np.sqrt(tol):
            with np.errstate(over="ignore", invalid="ignore"):
                w = w / s_V  # wᵀ f = 1 for the caller's f
            if np.all(np.isfinite(w)):
                real = is_real and bool(np.all(np.abs(w.imag) <= 1e-12 * float(np.abs(w).max())))
                left = w.real.copy() if real else w
        else:
            messages.append(
                f"the left eigenvector from V⁻¹ misses wᵀ M = 0 by a relative {miss:.1e}: "
                "not reported"
            )
    return Verification(
        converges=converges,
        margin=float((margin_s - shift) * s_M) if certified else float(margin_s * s_M),
        residual=float(shift / scale) if np.isfinite(shift) else float("inf"),
        formation_residual=formation_residual,
        condition=float(V_norm * X_norm),
        is_real=is_real,
        tolerance=tol,
        method="residual",
        left_eigenvector=left,
        notes=tuple(messages),
    )


# -- Problem 1 on a sparse closed loop with a zero root row (large n) -----------------------

#: the largest n whose sparse designs also get the dense eigen-solve check
DENSE_CHECK_AGENTS = 300
#: the largest n for which the rightmost eigenvalues are checked by shift-invert Arnoldi
SPARSE_EIGS_AGENTS = 100_000

#: relative slack of the Arnoldi eigen-check: the optimum's spectrum is clustered at the
#: certified rate, and Ritz values at ARPACK's tolerance (``ARNOLDI_TOL``) of the balanced
#: G are accurate to about 1e-7 relative (measured at n = 10⁴: −0.500005 for the certified
#: −0.500005; unbalanced, −0.30 and, at n = 1000, −0.49986), so a found eigenvalue
#: contradicts the certificate only beyond this
EIGEN_CHECK_SLACK = 1e-3
#: ARPACK's relative tolerance: 1e-10 took 2000 restarts (12 s) on the clustered spectrum of
#: the n = 10⁴ optimum, 1e-5 took 0.4 s and agreed to 1e-8 (1e-4: 1e-5 off, still inside
#: the slack)
ARNOLDI_TOL = 1e-5
#: the largest spread (in powers of two) of an exact balancing: entries of size 1 stay far
#: from overflow and from the subnormal range
BALANCE_SPREAD = 900


def diagonal_closed_loop(a: np.ndarray, b: np.ndarray, F: sp.csr_array) -> sp.csr_array:
    """``M = diag(a) + diag(b) F`` computed entrywise on ``F``'s pattern plus the diagonal."""
    F = sp.csr_array(F)
    n = F.shape[0]
    M = sp.csr_array(sp.diags_array(b) @ F + sp.diags_array(a.astype(np.result_type(a, F.dtype))))
    M.sum_duplicates()
    assert M.shape == (n, n)
    return M


def sparse_rounding_bound(b: np.ndarray, F: sp.csr_array, M: sp.csr_array) -> sp.csr_array:
    """Entrywise bound ``u (|bᵢ| |Fᵢⱼ| + |Mᵢⱼ|)`` on ``|fl(aᵢδᵢⱼ + bᵢFᵢⱼ) − (aᵢδᵢⱼ + bᵢFᵢⱼ)|``.

    The sparse form of :func:`rounding_bound` for diagonal agents (one product
    and one sum per entry; Higham, §3).  Complex products get ``√2 γ₂``.
    """
    u = _U * (4.0 if np.iscomplexobj(F) or np.iscomplexobj(b) else 1.0)
    bF = sp.csr_array(sp.diags_array(np.abs(b)) @ abs(sp.csr_array(F)))
    return sp.csr_array(u * (bF + abs(sp.csr_array(M))))


def certified_disc_rate(
    M: sp.csr_array, rounding: sp.csr_array, root: int, scale: np.ndarray
) -> tuple[float, np.ndarray]:
    """A lower bound on the rate the scaled Gershgorin discs prove for the *exact* loop.

    The exact loop is ``M + Δ`` with ``|Δ| ≤ rounding``; each disc sum of ``k``
    terms is bounded above with the floating-point error of the sum itself
    (``γ_{k+2}`` relative).  Returns ``(rate, per-row bound)``; the rate is
    ``−max`` over the followers, ``−inf`` when the root's row has a nonzero
    off-diagonal entry (the block structure ``{0} ∪ spec(G)`` would not hold).
    """
    M = sp.csr_array(M)
    n = M.shape[0]
    E = sp.csr_array(rounding)
    root_row = M[[root]]
    if np.any((root_row.indices != root) & (root_row.data != 0)):
        return float("-inf"), np.full(n - 1, np.inf)
    keep = np.flatnonzero(np.arange(n) != root)
    G = sp.coo_array(M[keep][:, keep])
    EG = sp.csr_array(E[keep][:, keep])
    d = np.asarray(scale, dtype=np.float64)[keep]
    off = G.row != G.col
    radius = np.zeros(keep.size)
    # |M_ij| + E_ij, times d_j / d_i (each factor rounded: (1 + u) per operation)
    err = np.asarray(EG[G.row[off], G.col[off]]).ravel()
    term = (np.abs(G.data[off]) * (1 + 2 * _U) + err) * (d[G.col[off]] / d[G.row[off]])
    np.add.at(radius, G.row[off], term * (1 + 2 * _U))
    degree = np.bincount(G.row[off], minlength=keep.size)
    gamma = (degree + 2) * _U / (1 - (degree + 2) * _U)
    centre = np.asarray(M[keep, keep]).ravel().real
    centre_err = np.asarray(EG.diagonal()).ravel()
    upper = centre + centre_err + radius
    upper = upper + gamma * (np.abs(centre) + centre_err + radius)
    rate = float(-upper.max()) if upper.size else float("inf")
    return rate, upper


def power_of_two_balance(scale: np.ndarray) -> np.ndarray | None:
    """``2^round(log₂ d)``: a diagonal similarity ``D⁻¹ G D`` that is exact in floating point.

    None when the spread would leave the exponent range (then no balancing).
    """
    d = np.asarray(scale, dtype=np.float64)
    if d.size == 0 or not np.all(np.isfinite(d)) or not np.all(d > 0):
        return None
    e = np.round(np.log2(d))
    e -= np.round(0.5 * (e.max() + e.min()))
    if e.max() - e.min() > BALANCE_SPREAD:
        return None
    return np.asarray(np.ldexp(1.0, e.astype(np.int64)))


def rightmost_eigenvalues(
    M: sp.csr_array, root: int, k: int = 6, scale: np.ndarray | None = None
) -> np.ndarray | None:
    """The ``k`` eigenvalues of ``G = M[followers, followers]`` nearest 0 (shift-invert Arnoldi).

    For a Hurwitz ``G`` these include the rightmost ones in practice (an
    independent check of the certificate, not a proof); None when ARPACK does
    not converge.  Dense ``eigvals`` below 50 followers.

    With ``scale`` (positive, one per agent) Arnoldi runs on ``D⁻¹ G D``, ``D``
    the scale rounded to powers of two (:func:`power_of_two_balance`): the
    same eigenvalues, exactly, since scaling by powers of two rounds nothing.
    This matters: the designs are non-normal to the scale's spread (κ^depth,
    10²⁸ at n = 10⁴), so Arnoldi on ``G`` itself returns pseudo-eigenvalues
    (measured −0.30 for a loop whose eigenvalues the balanced run and the
    certificate both put at −0.500005), as LAPACK's dense solver would without
    its own balancing.
    """
    M = sp.csr_array(M)
    n = M.shape[0]
    keep = np.flatnonzero(np.arange(n) != root)
    G = sp.csc_array(M[keep][:, keep]).astype(np.complex128)
    D = None if scale is None else power_of_two_balance(np.asarray(scale)[keep])
    if D is not None:
        G = sp.csc_array(sp.diags_array(1.0 / D) @ G @ sp.diags_array(D))
    if keep.size <= 50:
        lam = np.linalg.eigvals(G.toarray())
        return np.asarray(lam[np.argsort(-lam.real)])
    import scipy.sparse.linalg as spla
    from threadpoolctl import threadpool_limits

    try:
        # ARPACK's small dense steps only lose to BLAS threads (measured 27 ms per step with
        # threads on a loaded machine, under 1 ms with one)
        with threadpool_limits(1):
            lam = spla.eigs(
                G,
                k=min(k, keep.size - 2),
                sigma=0.0,
                which="LM",
                ncv=min(keep.size - 1, 60),
                tol=ARNOLDI_TOL,
                maxiter=1000,
                return_eigenvectors=False,
            )
    except (spla.ArpackNoConvergence, RuntimeError):
        return None
    return np.asarray(lam[np.argsort(-lam.real)])


def arnoldi_contradicts(lam: np.ndarray | None, rate: float, messages: list[str]) -> bool:
    """Whether the Arnoldi eigen-check ``lam`` (None: it did not converge) contradicts the
    certified ``rate``; what it found goes into ``messages``."""
    if lam is None:
        messages.append("shift-invert Arnoldi did not converge: no independent eigen-check")
        return False
    if lam.size and rate > 0 and lam.real.max() > -rate * (1 - EIGEN_CHECK_SLACK):
        messages.append(
            f"an eigenvalue {lam[0]:.6g} lies right of the certified −{rate:.6g}: the "
            "certificate is contradicted, convergence not certified"
        )
        return True
    return False


def sparse_problem1_verification(
    a: np.ndarray,
    b: np.ndarray,
    F: sp.csr_array,
    formation: np.ndarray,
    root: int,
    scale: np.ndarray,
    *,
    is_real: bool,
    tol: float = DEFAULT_TOL,
    notes: Sequence[str] = (),
    arnoldi: bool = True,
) -> tuple[Verification, sp.csr_array, float, np.ndarray | None]:
    """Problem 1 on ``M = diag(a) + diag(b) F`` without a dense object (docs/theory.md §3, §5).

    ``converges`` is proved, not estimated: ``M f = 0`` to ``tol`` (relative,
    with the rounding of ``M``), the root's row without off-diagonal entries
    (so ``spec(M) = {0} ∪ spec(G)``), and the scaled Gershgorin discs of ``G``
    in ``Re λ < 0`` after the rounding bounds (:func:`certified_disc_rate`).
    The rightmost eigenvalues found by shift-invert Arnoldi
    (:func:`rightmost_eigenvalues`, n ≤ :data:`SPARSE_EIGS_AGENTS`) are an
    independent check: they must lie left of ``−rate``.

    Returns ``(verification, M, certified rate, eigenvalues found or None)``;
    ``verification.margin`` is the certified rate (a lower bound of the true
    margin), ``method="certificate"``.
    """
    F = sp.csr_array(F)
    M = diagonal_closed_loop(a, b, F)
    n = M.shape[0]
    E = sparse_rounding_bound(b, F, M)
    f = np.asarray(formation, dtype=np.complex128)
    s_M = power_of_two_scale(M.data) if M.nnz else 1.0
    s_f = power_of_two_scale(f)
    f_unit = divide_exactly(f, s_f)
    M_unit = sp.csr_array(M / s_M)
    M_norm = safe_norm(M_unit.data)
    denominator = max(M_norm * safe_norm(f_unit), 1e-300)
    formation_residual = safe_norm(M_unit @ f_unit) / denominator
    spread = safe_norm(sp.csr_array(E / s_M) @ np.abs(f_unit)) / denominator
    rate, _ = certified_disc_rate(M, E, root, scale)
    messages = list(notes)
    holds_formation = formation_residual + spread <= tol
    if not holds_formation:
        messages.append(
            f"‖M f‖/(‖M‖‖f‖) = {formation_residual:.3g} (+{spread:.1e} rounding) > {tol:.0e}: "
            "f is not an eigenvector for eigenvalue 0."
        )
    if not rate > 0:
        messages.append(
            f"the scaled Gershgorin discs prove no decay (rate {rate:.3g} after rounding "
            "bounds): convergence is not certified."
        )
    lam: np.ndarray | None = None
    contradicted = False
    if arnoldi and n <= SPARSE_EIGS_AGENTS:
        lam = rightmost_eigenvalues(M, root, scale=scale)
        contradicted = arnoldi_contradicts(lam, rate, messages)
    converges = bool(holds_formation and rate > 0 and not contradicted)
    verification = Verification(
        converges=converges,
        margin=rate,
        residual=formation_residual,
        formation_residual=formation_residual,
        condition=None,
        is_real=is_real,
        tolerance=tol,
        method="certificate",
        notes=tuple(messages),
    )
    return verification, M, rate, lam
