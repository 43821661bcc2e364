"""Verification of an assembled hierarchical closed loop, by its structure (docs/theory.md §8).

The loop is block triangular by strongly connected components in a
topological order, so its spectrum is the union of the blocks' spectra; small
blocks get a dense eigen-solve, the zero eigenvalue and ``M f`` are checked on
the returned matrix.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from typing import TypeAlias

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ._checks import dense
from ._linalg import divide_exactly, safe_norm
from .agents import Agents
from .design import Verification
from .graph import DEFAULT_TOL, _strong_labels
from .hierarchical_levels import _cycle_eigenvalues

#: unit roundoff, with a margin (as structural_checks' rounding bound)
ROUNDING = 0.5 * float(np.finfo(float).eps) * 1.01

_EPS = float(np.finfo(float).eps)

#: ``x.max()`` of a non-empty array without the method's Python-level dispatch (the same
#: reduction: ndarray.max is np.maximum.reduce)
_max = np.maximum.reduce

#: strongly connected blocks up to this size get a dense eigen-solve in the verification
MAX_DENSE_BLOCK = 4000

__all__ = ["structural_verification"]


#: above this many agents the residual ‖(A + BF) − M_designed‖ is estimated by a random probe
EXACT_RESIDUAL_LIMIT = 100_000


def _left_product(M: sp.csr_array | np.ndarray, w: np.ndarray) -> np.ndarray:
    """``wᵀ M`` from the rows where ``w`` is nonzero (a leader level's few rows)."""
    support = w.nonzero()[0]  # w is 1-D: np.flatnonzero without its ravel
    return np.asarray(M[support].T @ w[support])


#: the closed loop as the verification reads it: canonical CSR, or a dense array
_Loop: TypeAlias = "sp.csr_array | np.ndarray"


def _nonzeros(M: _Loop) -> np.ndarray:
    """The stored entries of a canonical CSR loop, the nonzeros (row-major) of a dense one."""
    return M[M != 0] if isinstance(M, np.ndarray) else M.data


def _as_loop(matrix: sp.sparray | np.ndarray) -> _Loop:
    """Canonical CSR without explicit zeros (the caller's matrix never modified), or dense."""
    if not sp.issparse(matrix):
        return np.asarray(matrix, dtype=np.complex128)
    M = sp.csr_array(matrix, dtype=np.complex128)
    if not M.has_canonical_format or not np.all(M.data):
        M = sp.csr_array(M, copy=True)
        M.sum_duplicates()
        M.eliminate_zeros()
    return M


@lru_cache(maxsize=1024)
def _dense_components(n: int, rows: bytes, cols: bytes) -> tuple[int, np.ndarray, int]:
    """Strong components of a small pattern from dense reachability, remembered by its edges.

    ``(count, labels, non-trivial blocks)``: labels ``0, 1, …`` in the order of each
    component's smallest member; the labels array is read-only (shared by the callers).
    """
    targets = np.frombuffer(rows, dtype=np.intp)
    sources = np.frombuffer(cols, dtype=np.intp)
    smallest = _strong_labels(n, sources, targets)  # each node's smallest member
    roots = np.flatnonzero(smallest == np.arange(n))
    labels = np.searchsorted(roots, smallest)
    labels.flags.writeable = False
    return int(roots.size), labels, int(np.count_nonzero(np.bincount(labels) > 1))


def _strong_components(M: _Loop) -> tuple[int, np.ndarray]:
    """``connected_components(pattern of M, directed, strong)``: ``(count, labels)``.

    A dense loop with at most one non-trivial component is labelled from the
    graph's own dense reachability (:func:`designer.graph._strong_labels`; which
    label each component gets does not matter then: singletons are read in node
    order and there is one block); otherwise, and for sparse loops, by csgraph.
    """
    n = M.shape[0]
    if isinstance(M, np.ndarray):
        rows, cols = np.nonzero(M)
        off = rows != cols
        count, labels, blocks = _dense_components(n, rows[off].tobytes(), cols[off].tobytes())
        if blocks <= 1:
            return count, labels
        pattern = sp.csr_array(M != 0, dtype=np.int8)
    else:
        pattern = sp.csr_array((np.ones(M.nnz, dtype=np.int8), M.indices, M.indptr), shape=(n, n))
    count, labels = connected_components(pattern, directed=True, connection="strong")
    return int(count), labels


def structural_verification(
    closed_loop: sp.sparray | np.ndarray,
    formation: np.ndarray,
    *,
    reference: sp.sparray | np.ndarray | None = None,
    agents: Agents | None = None,
    gain: sp.sparray | np.ndarray | None = None,
    left_eigenvector: np.ndarray | None = None,
    is_real: bool = False,
    tol: float = DEFAULT_TOL,
    notes: Sequence[str] = (),
) -> Verification:
    """Problem 1 on a sparse closed loop, read off its block-triangular structure.

    The strongly connected components of ``M``'s pattern (exact nonzeros),
    in a topological order of the condensation, make ``M`` block triangular,
    so ``spec(M)`` is the union of the diagonal blocks' spectra: a single node
    contributes its diagonal entry; a weighted cycle with a constant diagonal
    its closed-form spectrum; any other block (at most ``MAX_DENSE_BLOCK``
    nodes) a dense eigen-solve of that block only.  Problem 1 holds iff
    ``M f = 0`` (relative ``tol``), exactly one eigenvalue is zero and all the
    others have ``Re < 0``.  Certified here: the eigenvalue nearest 0 is 0
    within its bound and is the only one with ``|λ| ≤ tol·scale``, and every
    other has ``Re λ < −bound`` and ``< −tol·scale``, where the bound of a
    diagonal entry or a cycle's closed form is ``tol·scale`` and that of an
    eigen-solved block of size ``k`` is Bauer–Fike's
    ``cond(X)·16·k·eps·scale`` (``X`` its computed eigenvectors; infinite
    when they are numerically dependent).  A slow stable mode (``−1e-6``) is
    not a zero; a value inside its bound is reported "not certified".

    Parameters
    ----------
    closed_loop : (n, n) sparse or dense array
        The loop to verify: pass ``A + B F`` recomputed from the returned gain,
        not the loop the gain was designed from (with ``|aᵢ| ≫ |λ|`` the two
        differ: ``F = (M − a)/b`` can cancel ``M`` in floating point).
    formation : (n,) ndarray
    reference : (n, n) sparse or dense array, optional
        The designed loop: ``residual`` is ``‖closed_loop − reference‖ /
        (‖A‖ + ‖B‖‖F‖)`` (with ``agents`` and ``gain``; ``‖reference‖``
        otherwise).
    agents, gain : optional
        Diagonal agents and the gain: they set the residual's scale and the
        rounding scale ``max(1, |M|, |A|, |B||F|)`` below which an eigenvalue
        counts as zero.
    left_eigenvector : (n,) ndarray, optional
        A candidate ``w`` (``wᵀ M = 0``, ``wᵀ f = 1``); it is checked on ``M``
        and reported only if it passes.  Without one, ``e_r / f_r`` is tried
        when the zero eigenvalue sits on a node ``r`` that listens to nobody.

    Notes
    -----
    O(n + nnz) plus ``Σ |S|³`` over the non-trivial blocks that are not
    cycles (the leader level of a dense hierarchical design, for instance).
    Norms are scaled, so entries up to the floating-point range are fine.
    """
    # a dense loop (a small design) is read as it is: the same nonzeros, in the same
    # row-major order, as the canonical CSR array of the sparse branch
    M = _as_loop(closed_loop)
    n = M.shape[0]
    f = np.asarray(formation, dtype=np.complex128)
    messages = list(notes)
    data_abs = np.abs(_nonzeros(M))
    M_max = float(_max(data_abs)) if data_abs.size else 0.0
    M_norm = safe_norm(data_abs)  # canonical CSR: no duplicates
    scale = max(1.0, M_max)
    F_norm = 0.0
    operands = 0.0  # the largest term of fl(A + B F), when the agents are known
    diagonal_agents = agents is not None and gain is not None and agents.is_diagonal
    if diagonal_agents:
        assert agents is not None and agents.a is not None and agents.b is not None
        # the gain's own stored values (dense: its nonzeros), real or complex as returned
        if isinstance(gain, np.ndarray):
            F_data = _nonzeros(gain)
        else:
            F = sp.csr_array(gain)
            F.sum_duplicates()
            F_data = F.data
        F_norm = safe_norm(F_data)
        F_max = float(_max(np.abs(F_data))) if F_data.size else 0.0
        # the magnitude of the operands of fl(A + B F): rounding lives at eps times this
        operands = max(float(_max(np.abs(agents.a))), float(_max(np.abs(agents.b))) * F_max)
        scale = max(scale, operands)
    # M f with M and f scaled to unit size, so that nothing overflows or underflows
    f_max = float(_max(np.abs(f)))
    f_unit = f / f_max if f_max > 0 else f
    safe = 1e-100 <= M_max <= 1e100  # products with a unit f can neither overflow nor vanish
    M_unit = M
    if not (safe or M_max == 0):
        # the stored entries divided part by part: scipy's M / M_max multiplies by 1/M_max,
        # which overflows for a subnormal M_max (found by fuzzing with margin = 5e-324)
        if isinstance(M, np.ndarray):
            M_unit = divide_exactly(M, M_max)
        else:
            M_unit = sp.csr_array(M, copy=True)
            M_unit.data = divide_exactly(M_unit.data, M_max)
    M_unit_norm = M_norm if safe else (M_norm / M_max if M_max > 0 else 0.0)
    if safe:
        # relative to max(1, ‖M‖) (docs/theory.md §1): when the terms of fl(A + B F) cancel
        # (one agent, M = a + b(−a/b) = 2e−16) ‖M‖ is rounding noise and M f / ‖M‖ would be 1
        M_unit_norm = max(M_unit_norm, 1.0)
    f_spread = 0.0
    if M_max > 0 and f_max > 0:
        f_unit_norm = safe_norm(f_unit)
        formation_residual = safe_norm(M_unit @ f_unit) / (M_unit_norm * f_unit_norm)
        if diagonal_agents and safe and gain is not None:
            # the claim is for A + B F of the returned gain, which is within
            # u (|b| |F| + |M|) of the computed M, entry by entry (Higham §3): M f = 0 must
            # hold with that uncertainty included (|aᵢ| ≫ |λ| leaves rounding in M's rows)
            assert agents is not None and agents.b is not None
            magnitude = np.abs(f_unit)
            with np.errstate(over="ignore", invalid="ignore"):
                bound = np.abs(agents.b) * (abs(gain) @ magnitude) + abs(M) @ magnitude
            f_spread = ROUNDING * safe_norm(bound) / (M_unit_norm * f_unit_norm)
    else:
        formation_residual = 0.0
    residual = 0.0
    if reference is not None:
        R = reference if isinstance(M, np.ndarray) else sp.csr_array(reference)
        if isinstance(M, np.ndarray):
            gap = safe_norm(M - dense(R))
        elif n <= EXACT_RESIDUAL_LIMIT:
            gap = safe_norm(sp.csr_array(M - R).data)
        else:
            # E‖D x‖² = ‖D‖_F² for x with independent ±1 entries: one probe, two matvecs,
            # and no third matrix in memory
            probe = np.where(np.random.default_rng(0).random(n) < 0.5, -1.0, 1.0)
            gap = safe_norm(M @ probe - R @ probe)
        if diagonal_agents:
            assert agents is not None and agents.a is not None and agents.b is not None
            denom = safe_norm(agents.a) + safe_norm(agents.b) * F_norm
        else:
            denom = safe_norm(_nonzeros(_as_loop(reference)))
        residual = gap / denom if denom > 0 else 0.0

    # -- the spectrum block by block; SCCs ignore self-loops, so M's own pattern will do
    count, labels = _strong_components(M)
    diag = np.asarray(M.diagonal(), dtype=np.complex128)
    component_size = np.bincount(labels, minlength=count)
    single = component_size[labels] == 1
    spectrum = [diag[single]]
    singleton_nodes = single.nonzero()[0]  # (1-D: np.flatnonzero's result)
    big = (component_size > 1).nonzero()[0]
    unverified = False
    # how far each computed eigenvalue may be from the exact one of M: a diagonal entry or a
    # cycle's closed form is exact up to rounding (tol·scale covers it); an eigen-solved
    # block by Bauer–Fike, cond(X)·‖ΔB‖ with ‖ΔB‖ ≤ 16·k·eps·scale for its computed
    # eigenvectors X (infinite for a numerically defective block: nothing certified)
    zero_tol = tol * scale
    eps = _EPS
    block_values: list[np.ndarray] = []
    block_errors: list[np.ndarray] = []
    if big.size:
        order = np.argsort(labels, kind="stable")
        bounds = np.concatenate(([0], np.cumsum(component_size)))
        for c in big.tolist():
            nodes = np.sort(order[bounds[c] : bounds[c + 1]])
            block = (
                M[np.ix_(nodes, nodes)]
                if isinstance(M, np.ndarray)
                else M[nodes][:, nodes].toarray()
            )
            values = _cycle_eigenvalues(block)
            error = zero_tol
            if values is None:
                if nodes.size > MAX_DENSE_BLOCK:
                    unverified = True
                    messages.append(
                        f"a strongly connected block of {nodes.size} agents is too large for a "
                        "dense eigen-solve; convergence not verified."
                    )
                    continue
                values, X = np.linalg.eig(block)
                with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                    cond_X = float(np.linalg.cond(X))
                if not np.isfinite(cond_X):
                    cond_X = float("inf")
                error = max(zero_tol, cond_X * 16 * nodes.size * eps * scale)
            block_values.append(values)
            block_errors.append(np.full(values.size, error))
    singles = spectrum[0]
    if block_values:
        lam = np.concatenate([singles, *block_values])
        errors = np.concatenate([np.full(singles.size, zero_tol), *block_errors])
    else:  # singletons only (a tree of groups under a tree of leaders)
        lam, errors = singles, np.full(singles.size, zero_tol)
    # the formation's zero is the eigenvalue nearest 0; it must be 0 within its bound, and
    # every other one stable beyond its own bound
    lam_abs = np.abs(lam)
    k0 = int(lam_abs.argmin()) if lam.size else -1
    zero_found = k0 >= 0 and bool(lam_abs[k0] <= errors[k0])
    rest = np.ones(lam.size, dtype=bool)
    if zero_found:
        rest[k0] = False
    others, other_errors = lam[rest], errors[rest]
    extra_zeros = int(np.count_nonzero(lam_abs[rest] <= zero_tol)) if zero_found else 0
    uncertain = (others.real >= -other_errors) & (others.real < -zero_tol)
    margin = float(-_max(others.real)) if others.size else float("inf")
    simple_zero = zero_found and extra_zeros == 0
    holds = formation_residual + f_spread <= tol
    converges = bool(
        holds and not unverified and simple_zero and not uncertain.any() and margin > zero_tol
    )
    if formation_residual <= tol < formation_residual + f_spread:
        messages.append(
            f"M f = 0 holds for the computed closed loop, but A + B F of the returned gain is "
            f"only known to ±{f_spread:.2e} (relative) in double precision — some |aᵢ| or "
            "|bᵢ Fᵢⱼ| is far above the eigenvalues — so convergence is not certified; rescale "
            "time (divide a, b and the eigenvalues by a common factor) or the states."
        )
    elif not holds:
        messages.append(
            f"‖M f‖/(‖M‖‖f‖) = {formation_residual:.3g} > {tol:.0e}: f is not an eigenvector "
            "for eigenvalue 0."
        )
    if not unverified:
        if not zero_found:
            smallest = f"{complex(lam[k0]):.3g}" if lam.size else "none"
            messages.append(
                f"no eigenvalue is zero (the nearest to 0 is {smallest}); Problem 1 needs a "
                "simple zero eigenvalue."
            )
        elif extra_zeros:
            messages.append(
                f"{extra_zeros + 1} eigenvalues are zero (|λ| ≤ {tol:.0e}·{scale:.3g}; scale = "
                "max(1, |M|, |A|, |B||F|)); Problem 1 needs a simple zero eigenvalue."
            )
        elif not margin > zero_tol:
            messages.append(
                f"an eigenvalue other than the formation's 0 has Re ≥ 0 (to {tol:.0e}·"
                f"{scale:.3g}; margin {margin:.3g})."
            )
        elif uncertain.any():
            shown = ", ".join(f"{z:.3g}" for z in others[uncertain][:5])
            bound = float(other_errors[uncertain].max())
            messages.append(
                f"eigenvalue(s) {shown} of a coupled block are within their perturbation bound "
                f"({bound:.2g}: cond of its eigenvectors × rounding) of Re λ = 0: convergence "
                "not certified."
            )

    # -- the left eigenvector: wᵀ M = 0, wᵀ f = 1
    w = left_eigenvector
    if w is None and simple_zero:
        zero_singletons = singleton_nodes[np.abs(diag[singleton_nodes]) <= zero_tol]
        if zero_singletons.size == 1:
            r = int(zero_singletons[0])
            row = (
                np.flatnonzero(M[r])
                if isinstance(M, np.ndarray)
                else M.indices[M.indptr[r] : M.indptr[r + 1]]
            )
            if (row == r).all() and f[r] != 0:  # r listens to nobody: the root
                w = np.zeros(n, dtype=np.complex128)
                w[r] = 1.0 / f[r]
    if w is not None:
        w = np.asarray(w, dtype=np.complex128)
        w_max = float(_max(np.abs(w))) if w.size else 0.0
        ok = w.shape == (n,) and w_max > 0 and np.isfinite(w_max)
        if ok:
            w_unit = w / w_max
            left_gap = safe_norm(_left_product(M_unit, w_unit))
            ok = left_gap <= math.sqrt(tol) * M_unit_norm * safe_norm(w_unit) and (
                abs(complex(w_unit @ f) * w_max - 1.0) <= math.sqrt(tol)
            )
        if not ok:
            messages.append("the left eigenvector candidate failed its check wᵀM = 0, wᵀf = 1.")
            w = None
        elif is_real and not w.imag.any():
            w = w.real.copy()
    return Verification(
        converges=converges,
        margin=margin,
        residual=residual,
        formation_residual=formation_residual,
        condition=None,
        is_real=is_real,
        tolerance=tol,
        method="structure",
        left_eigenvector=w if converges else None,
        notes=tuple(messages),
    )
