"""The data of :func:`choose_eigenvalues`'s model (docs/theory.md §6).

With ``V`` fixed, ``λ = L z + l0`` (``z`` real: one variable per real column, two per
conjugate pair or complex column), Theorem 2's coefficients ``c_ij`` of the requested
zeros, and ``‖F‖_F²`` as a quadratic in ``λ``.  Everything here is computed once per
call: one LU of ``V`` (real arithmetic for a real ``V``), two Gram products, and the
elimination of the requested zeros (:mod:`.elimination`, block by block).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from .._linalg import MAX_CONDITION, column_scales, factor_eigenvectors
from ..errors import InvalidInputError
from ._common import _input_inverse, _is_real, _moderate
from .elimination import eliminate


def _conjugate_partners(V: np.ndarray) -> np.ndarray | None:
    """``partner[k]``: ``k`` (real column) or ``l`` with ``v_l = conj(v_k)``; None if impossible."""
    n = V.shape[1]
    # columns scaled by powers of two first (conjugate columns get the same factor): no
    # overflow in the norms of columns near 1e300
    V = V * column_scales(V)[np.newaxis, :]
    norms = np.linalg.norm(V, axis=0)
    scale = 1e-10 * np.maximum(norms, 1e-300)
    partner = np.full(n, -1, dtype=np.int64)
    real_col = np.linalg.norm(V.imag, axis=0) <= scale
    partner[real_col] = np.flatnonzero(real_col)
    for k in np.flatnonzero(~real_col):
        if partner[k] >= 0:
            continue
        dist = np.linalg.norm(V - np.conj(V[:, [k]]), axis=0)
        dist[partner >= 0] = np.inf
        dist[k] = np.inf
        candidate = int(np.argmin(dist))
        if not dist[candidate] <= scale[k]:
            return None
        partner[k], partner[candidate] = candidate, k
    return partner


@dataclass
class _EigenSetup:
    """Everything about the eigenvalue model that does not depend on the requested zeros."""

    n: int
    V: np.ndarray
    f_index: int
    L: np.ndarray  # λ = L z + l0, z real
    l0: np.ndarray
    fixed_columns: dict[int, complex]  # user-fixed (after conjugate completion)
    coef: sp.csr_array  # c_ij rows of every requested zero (E × n, sparse)
    zeros: tuple[tuple[int, int], ...]
    real_gain: bool
    partner: np.ndarray | None  # conjugate partner of each column (real gains only)
    gram: np.ndarray  # ‖F‖² = λᴴ gram λ − 2 Re(hᴴ λ) + a0_norm2
    h: np.ndarray
    a0_norm2: float
    Bv: np.ndarray  # B⁺ V
    a0: np.ndarray  # B⁺ A
    W: np.ndarray  # V⁻¹


def _affine(setup: _EigenSetup, zero_idx: Sequence[int], fixed: Mapping[int, complex]) -> Any:
    """``λ = Lc y + lc`` on the requested zeros ``zero_idx`` with ``fixed`` columns, or None.

    None when the zeros and the fixed values are inconsistent (no λ at all).
    The zeros are *eliminated* (null space of the real constraint matrix), so
    every λ of the family satisfies them to rounding.
    """
    L = setup.L.copy()
    l0 = setup.l0.copy()
    for k, value in fixed.items():
        cols = np.flatnonzero(L[k] != 0)
        L[:, cols] = 0.0
        l0[k] = value
        if setup.partner is not None and setup.partner[k] != k:
            l0[setup.partner[k]] = np.conj(value)
    keep = np.flatnonzero(np.any(L != 0, axis=0))
    L = L[:, keep]
    C = setup.coef[np.asarray(zero_idx, dtype=np.int64)]
    if C.shape[0] == 0:
        return L, l0
    # L has one or two entries per column: C L and L N as sparse products (O(|Z| n), not
    # O(|Z| n²)); the elimination goes block by block (see .elimination)
    L_sparse = sp.csc_array(L)
    CL = sp.csr_array(C @ L_sparse)
    R = sp.vstack([CL.real, CL.imag], format="csr")
    rhs = -np.concatenate([(C @ l0).real, (C @ l0).imag])
    if L.shape[1] == 0:
        ok = np.linalg.norm(rhs) <= 1e-10 * max(1.0, float(np.abs(l0).max()))
        return (L, l0) if ok else None
    family = eliminate(R, rhs)
    if family is None:
        return None
    N, z0 = family
    return np.asarray(L_sparse @ N), L_sparse @ z0 + l0


def _gain_quadratic(setup: _EigenSetup, Lc: np.ndarray, lc: np.ndarray) -> tuple[Any, Any, float]:
    """``‖F(y)‖_F² = ‖R y + d‖² + c`` with ``λ = Lc y + lc``: returns ``(R, d, c)``."""
    G = setup.gram
    Gr = _real_if_real(G)
    # G Lc once (n² q), in real arithmetic when G is real (a real V and B)
    GL = Gr @ Lc if np.iscomplexobj(Gr) else Gr @ Lc.real + 1j * (Gr @ Lc.imag)
    H = (Lc.conj().T @ GL).real
    H = 0.5 * (H + H.T)
    g = (Lc.conj().T @ (G @ lc - setup.h)).real
    c = float((lc.conj() @ G @ lc).real - 2.0 * (setup.h.conj() @ lc).real + setup.a0_norm2)
    w, U = np.linalg.eigh(H)
    keep = w > 1e-12 * max(1.0, float(w.max()) if w.size else 0.0)
    sq = np.sqrt(w[keep])
    R = (U[:, keep] * sq).T
    d = (U[:, keep].T @ g) / sq
    return R, d, max(c - float(d @ d), 0.0)


def _entry_map(setup: _EigenSetup, Lc: np.ndarray, lc: np.ndarray) -> tuple[Any, Any]:
    """Every gain entry ``F[i, j](y) = K y + k`` (complex), for the entrywise bound."""
    coeffs = np.einsum("ik,kj->ijk", setup.Bv, setup.W).reshape(-1, setup.n)
    return coeffs @ Lc, coeffs @ lc - setup.a0.reshape(-1)


def _real_if_real(X: np.ndarray) -> np.ndarray:
    """``X.real`` when the imaginary part is exactly zero (real LAPACK/BLAS: 3–4× faster)."""
    return X.real if np.iscomplexobj(X) and not np.any(X.imag) else X


#: below this share of nonzero entries products and the inverse of ``V`` are sparse
SPARSE_DENSITY = 0.05
#: … from this size on (below, dense LAPACK is as fast)
SPARSE_MIN_N = 100


def _is_sparse(X: Any) -> bool:
    return bool(X.shape[0] >= SPARSE_MIN_N and np.count_nonzero(X) <= SPARSE_DENSITY * X.size)


def _product(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """``X @ Y`` (sparse for a mostly-zero ``X``, e.g. ``B⁺ A`` of diagonal agents; real
    arithmetic when both are real), as complex128.  Exact zeros only: the same sums."""
    Xr, Yr = _real_if_real(X), _real_if_real(Y)
    product = sp.csr_array(Xr) @ Yr if _is_sparse(Xr) else Xr @ Yr
    return np.asarray(product, dtype=np.complex128)


def _gram(X: np.ndarray) -> np.ndarray:
    """``Xᴴ X``: a sparse product for a mostly-zero ``X`` (the paper's eigenvectors are
    sparse, and so is their inverse), else BLAS (a real ``X``: ``Xᵀ X`` on one buffer,
    a rank-k update).  Exact zeros only: the same sums, in another order."""
    Xr = _real_if_real(X)
    if _is_sparse(Xr):
        S = sp.csr_array(Xr)
        return np.asarray((S.conj().T @ S).toarray(), dtype=np.complex128)
    product = Xr.T @ Xr if not np.iscomplexobj(Xr) else Xr.conj().T @ Xr
    return np.asarray(product, dtype=np.complex128)


def _sparse_inverse(Vd: np.ndarray) -> np.ndarray | None:
    """``Vd⁻¹`` by a sparse LU (SuperLU, partial pivoting), or None to use the dense LU.

    None when SuperLU finds ``Vd`` singular or the inverse is not finite or its
    1-norm condition ``‖Vd‖₁ ‖Vd⁻¹‖₁`` exceeds :data:`MAX_CONDITION`: the dense
    :func:`factor_eigenvectors` then decides, with its error and advice.  The
    verification of the result measures how good an inverse it is.
    """
    import scipy.sparse.linalg as spla

    n = Vd.shape[0]
    try:
        lu = spla.splu(sp.csc_array(Vd))
    except RuntimeError:  # exactly singular
        return None
    with np.errstate(over="ignore", invalid="ignore"):
        Wd = np.asarray(lu.solve(np.eye(n, dtype=Vd.dtype)))
        condition = float(np.abs(Vd).sum(axis=0).max()) * float(np.abs(Wd).sum(axis=0).max())
    if not (np.all(np.isfinite(Wd)) and condition <= MAX_CONDITION):
        return None
    return Wd


def _inverse(V: np.ndarray) -> np.ndarray:
    """``V⁻¹`` from one LU of ``V`` with its columns equilibrated by powers of two (exact).

    As :func:`designer.edge_coefficients` computes it: ``V D`` is factored,
    ``V⁻¹ = D (V D)⁻¹``; real arithmetic for a real ``V``, a sparse LU for a
    sparse one (:func:`_sparse_inverse`; O(n · nnz(LU)) instead of O(n³)).
    """
    n = V.shape[0]
    d = column_scales(V)
    Vd = _real_if_real(V * d[np.newaxis, :])
    Wd = _sparse_inverse(Vd) if _is_sparse(Vd) else None
    if Wd is None:
        lu_piv, _ = factor_eigenvectors(Vd)
        Wd = sla.lu_solve(lu_piv, np.eye(n, dtype=Vd.dtype), check_finite=False)
    return np.asarray(d[:, np.newaxis] * Wd, dtype=np.complex128)


def _setup_eigen(
    A: np.ndarray,
    B: np.ndarray,
    V: np.ndarray,
    zeros: tuple[tuple[int, int], ...],
    f_index: int,
    real_gain: Any,
    fixed: Any,
    tol: float,
) -> _EigenSetup:
    n = V.shape[0]
    solve_b, miss_b = _input_inverse(B)
    W = _inverse(V)

    real_data = _is_real(A, B)
    partner = _conjugate_partners(V) if real_data else None
    if real_gain is None:
        real_gain = partner is not None
    elif real_gain and partner is None:
        raise InvalidInputError(
            "real_gain=True needs real A, B and self-conjugate eigenvectors (every column real "
            "or with its conjugate among the columns); pass real_gain=False for a complex gain."
        )
    real_gain = bool(real_gain)

    # fixed eigenvalues: the formation's 0, the user's, and those forced by Im B (m < n)
    fixed_values: dict[int, complex] = {}
    if fixed is not None:
        if not isinstance(fixed, Mapping):
            raise InvalidInputError(
                "fixed must be a mapping {column index: eigenvalue}, e.g. {1: -2.0}."
            )
        for key, value in fixed.items():
            if isinstance(key, bool) or not isinstance(key, int | np.integer) or not 0 <= key < n:
                raise InvalidInputError(
                    f"fixed has key {key!r}: keys are eigenvector column indices 0..{n - 1}.",
                    columns=[repr(key)],
                )
            val = complex(value)
            if not np.isfinite(val):
                raise InvalidInputError(f"fixed eigenvalue {key} is not finite: {value!r}.")
            fixed_values[int(key)] = val
    if f_index in fixed_values and fixed_values[f_index] != 0:
        raise InvalidInputError(
            f"column {f_index} is the formation's: its eigenvalue is 0 and cannot be fixed to "
            f"{fixed_values[f_index]}.",
            columns=[f_index],
        )
    if real_gain:
        assert partner is not None
        for k, val in list(fixed_values.items()):
            p = int(partner[k])
            if p == k and val.imag != 0:
                raise InvalidInputError(
                    f"fixed eigenvalue {k} = {val} is complex but column {k} is real; a real gain "
                    "needs a real eigenvalue there (or pass real_gain=False).",
                    columns=[k],
                )
            if p != k and p in fixed_values and fixed_values[p] != np.conj(val):
                raise InvalidInputError(
                    f"fixed eigenvalues {k} and {p} belong to conjugate columns and must be "
                    "conjugate for a real gain (or pass real_gain=False).",
                    columns=[k, p],
                )

    forced: dict[int, complex] = {f_index: 0.0}
    if B.shape[1] < n:
        # column k is achievable iff (I − Π)(λ v_k − A v_k) = 0: affine in λ (Moore's Lemma 1)
        pv = miss_b(V)
        qv = miss_b(A @ V)
        bad: list[int] = []
        for k in range(n):
            scale = max(float(np.linalg.norm(V[:, k])) * (1.0 + float(np.abs(A).max())), 1e-300)
            pn = float(np.linalg.norm(pv[:, k]))
            if pn <= tol * scale:
                if np.linalg.norm(qv[:, k]) > tol * scale:
                    bad.append(k)
                continue
            lam_k = complex(pv[:, k].conj() @ qv[:, k]) / pn**2
            if np.linalg.norm(lam_k * pv[:, k] - qv[:, k]) > tol * scale * (1 + abs(lam_k)):
                bad.append(k)
            elif k == f_index and abs(lam_k) > tol * (1 + float(np.abs(A).max())):
                bad.append(k)
            elif k != f_index:
                forced[k] = lam_k
        if bad:
            from ..errors import NotAchievableError

            raise NotAchievableError(
                f"eigenvector column(s) {bad[:10]} are not achievable with any eigenvalue for "
                "this B (v ∉ Im N₁(λ) for every λ, Moore's Lemma 1); choose eigenvectors in "
                "designer.achievable_basis.",
                columns=bad,
                residuals=[float(np.linalg.norm(qv[:, k])) for k in bad],
            )
        for k in forced:
            if k in fixed_values and abs(fixed_values[k] - forced[k]) > 1e-9 * (1 + abs(forced[k])):
                raise InvalidInputError(
                    f"column {k} is only achievable with eigenvalue {forced[k]:.6g} for this B, "
                    f"but fixed asks for {fixed_values[k]}.",
                    columns=[k],
                )

    # parametrise λ = L z + l0 with z real
    L_cols: list[np.ndarray] = []
    l0 = np.zeros(n, dtype=np.complex128)
    done = np.zeros(n, dtype=bool)
    for k, val in forced.items():
        l0[k] = val
        done[k] = True
    for k in range(n):
        if done[k]:
            continue
        if real_gain:
            assert partner is not None
            p = int(partner[k])
            if p == k:
                col = np.zeros(n, dtype=np.complex128)
                col[k] = 1.0
                L_cols.append(col)
            else:
                re = np.zeros(n, dtype=np.complex128)
                im = np.zeros(n, dtype=np.complex128)
                re[k] = re[p] = 1.0
                im[k], im[p] = 1j, -1j
                L_cols += [re, im]
                done[p] = True
        else:
            re = np.zeros(n, dtype=np.complex128)
            im = np.zeros(n, dtype=np.complex128)
            re[k], im[k] = 1.0, 1j
            L_cols += [re, im]
        done[k] = True
    L = np.column_stack(L_cols) if L_cols else np.zeros((n, 0), dtype=np.complex128)

    # Theorem 2's c_ij[k] = V[i, k] (V⁻¹)[k, j] (graph.edge_coefficients, from this V⁻¹)
    # (a sparse E × n matrix: the nonzeros of row i of V that meet column j of V⁻¹)
    coef = sp.csr_array((0, n), dtype=np.complex128)
    if zeros:
        edges = np.asarray(zeros, dtype=np.int64)
        Vs, Wt = sp.csr_array(V), sp.csr_array(W.T)
        coef = sp.csr_array(Vs[edges[:, 1]].multiply(Wt[edges[:, 0]]))

    # ‖F‖² with F = B⁺(V Λ V⁻¹ − A): Gram of the columns vec(b_k w_kᵀ)
    Bv = solve_b(V)
    a0 = solve_b(A.astype(np.complex128))
    for what, X in (("B⁺ V", Bv), ("B⁺ A", a0), ("V⁻¹", W)):
        _moderate(what, X)
    gram = _gram(Bv) * _gram(W.T)
    # h_k = Σᵢⱼ conj(Bv[i, k]) a0[i, j] conj(W[k, j]): one product, not a three-index einsum
    h = np.zeros(n, dtype=np.complex128)
    if np.any(a0):
        h = np.sum(Bv.conj() * _product(a0, W.conj().T), axis=0)
    return _EigenSetup(
        n=n,
        V=V,
        f_index=f_index,
        L=L,
        l0=l0,
        fixed_columns=fixed_values,
        coef=coef,
        zeros=zeros,
        real_gain=real_gain,
        partner=partner if real_gain else None,
        gram=gram,
        h=h,
        a0_norm2=float(np.linalg.norm(a0) ** 2),
        Bv=Bv,
        a0=a0,
        W=W,
    )
