"""Verification of structured closed loops, on the returned numbers (docs/theory.md §3, §4).

The gain is realised from the closed form (``F = B⁻¹(M − A)``), the closed loop
recomputed from it, and Problem 1 read off its structure: a tree's loop
(star, line, tree) is triangular in a topological order, so its spectrum is its
diagonal; a cycle's ``D⁻¹ M D`` is circulant.  Rounding bounds say when the
verdict is certain.  No dense eigen-solve for structured designs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ._checks import dense, is_sparse
from ._linalg import (
    csr_from_parts,
    divide_exactly,
    power_of_two_scale,
    safe_norm,
)
from .agents import Agents
from .design import Verification
from .errors import InvalidInputError
from .graph import SMALL_GRAPH_N, Graph, checked_graph, graph_of, zero_threshold
from .topologies import (
    StructuredLoop,
    _canonical_csr,
    _diagonal_parts,
    gain_from_closed_loop,
    scaled_plus_diagonal,
)


def _is_real_data(agents: Agents) -> bool:
    arrays = (agents.a, agents.b) if agents.is_diagonal else (agents.A, agents.B)
    return not any(x is not None and np.iscomplexobj(x) for x in arrays)


# ---------------------------------------------------------------------------
# gains and closed loops on the returned numbers


def _realize(
    agents: Agents, M0: sp.csr_array | np.ndarray
) -> tuple[sp.csr_array | np.ndarray, sp.csr_array | np.ndarray, bool, sp.csr_array | np.ndarray]:
    """``F = B⁻¹ (M₀ − A)``, then ``M = A + B F`` recomputed from the returned ``F``.

    The gain is returned real when the data are real and its imaginary part is
    exactly zero (a real formation with real eigenvalues).  The fourth value
    bounds, entry by entry, how far the computed ``M`` may be from the exact
    ``A + B F`` of the returned gain (:func:`_rounding_bound`).
    """
    F = gain_from_closed_loop(agents, M0)
    real = False
    if _is_real_data(agents):
        imag = F.imag if not is_sparse(F) else F.data.imag  # type: ignore[union-attr]
        if not np.any(imag):
            if isinstance(F, np.ndarray):
                F = np.ascontiguousarray(F.real)
            else:  # the sparse gain made real in place, its pattern unchanged
                F.data = np.ascontiguousarray(F.data.real)
            real = True
    if agents.is_diagonal:
        assert agents.a is not None and agents.b is not None
        M = scaled_plus_diagonal(F, agents.b, agents.a)
    else:
        assert agents.A is not None and agents.B is not None
        M = agents.A + agents.B @ F
    return F, M, real, _rounding_bound(agents, F, M)


#: up to this many agents with diagonal ``a``, ``b`` a structured closed loop is realised and
#: checked on dense arrays (:func:`realize_checked`): the same entrywise formulas as the sparse
#: path, without the set-up of a dozen ``scipy.sparse`` arrays — most of a five-agent design
SMALL_DESIGN_N = 32


@dataclass(frozen=True, slots=True)
class Realization:
    """A structured closed loop realised by a gain, with what its checks read.

    ``gain`` and ``closed_loop`` are what the design returns (``scipy.sparse``
    for diagonal agents, as :func:`_realize`); ``F``, ``M``, ``M0`` and
    ``rounding`` are the same numbers as the verifiers and :func:`designer.graph_of`
    read them — dense arrays up to :data:`SMALL_DESIGN_N` agents (entry for
    entry the values of the sparse arrays: the same operations in the same
    order), the sparse arrays themselves above.
    """

    gain: sp.csr_array | np.ndarray
    closed_loop: sp.csr_array | np.ndarray
    real: bool
    F: sp.csr_array | np.ndarray
    M: sp.csr_array | np.ndarray
    M0: sp.csr_array | np.ndarray
    rounding: sp.csr_array | np.ndarray
    #: ``F`` and ``M`` checked finite here (the small path): the graph need not check them
    checked: bool = False

    def graph(self, tol: float) -> Graph:
        """The communication graph of the realised closed loop and gain."""
        if self.checked:
            return checked_graph(self.M, self.F, tol)
        return graph_of(self.M, self.F, tol=tol)


def realize_checked(agents: Agents, M0: sp.csr_array | np.ndarray) -> Realization:
    """:func:`_realize`, on dense arrays for small diagonal agents (:data:`SMALL_DESIGN_N`)."""
    n = agents.n
    if not (agents.is_diagonal and is_sparse(M0) and 0 < n <= SMALL_DESIGN_N):
        return _general(agents, M0)
    return _realize_dense(agents, M0)


def _general(agents: Agents, M0: sp.csr_array | np.ndarray) -> Realization:
    F, M, real, E = _realize(agents, M0)
    return Realization(F, M, real, F, M, M0, E)


def _realize_dense(agents: Agents, M0_sparse: sp.csr_array) -> Realization:
    """The small-n :func:`_realize` for diagonal agents, entry for entry the sparse one.

    ``F = diag(1/b) M₀ + diag(−a/b)`` on the pattern of ``M₀`` plus the diagonal
    (exact zeros dropped, as ``eliminate_zeros``), ``M = diag(b) F + diag(a)``
    on the pattern of ``F`` plus the diagonal, and the rounding bound
    ``u (|b| |F| + |M|)``: each entry by the same floating-point operations as
    :func:`~designer.topologies.scaled_plus_diagonal` and :func:`_rounding_bound`,
    so the returned sparse gain and closed loop hold the same numbers.
    """
    a, b = agents.a, agents.b
    assert a is not None and b is not None
    n = a.size
    if np.any(b == 0):
        return _general(agents, M0_sparse)  # which names the agents without input
    M0 = M0_sparse.toarray()  # duplicates summed, as the canonical form of the sparse path
    diag = np.eye(n, dtype=bool)
    # M₀'s stored entries plus the diagonal; a stored zero off the diagonal gives F = 0 there,
    # which the sparse path drops again, so the nonzeros of M₀ are the pattern that matters
    pattern = (M0 != 0) | diag
    dtype = np.result_type(M0.dtype, a.dtype, b.dtype)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        inv_b = 1.0 / b
        F = M0.astype(dtype, copy=True)
        if np.all(np.isfinite(inv_b)):
            F *= inv_b[:, None]
            F[diag] += -a / b
        else:  # a subnormal bᵢ: (M − aᵢ)/bᵢ
            F[diag] += -a
            F /= b[:, None]
    F[~pattern] = 0.0
    bad = ~np.isfinite(F)
    if bad.any():
        return _general(agents, M0_sparse)  # which names the agents whose gain overflowed
    f_pattern = pattern & (F != 0)  # eliminate_zeros
    real = False
    if not (np.iscomplexobj(a) or np.iscomplexobj(b)) and not np.any(F.imag):
        F = np.ascontiguousarray(F.real)
        real = True
    m_pattern = f_pattern | diag
    M = F.astype(np.result_type(F.dtype, b.dtype, a.dtype), copy=True)
    M *= b[:, None]
    M[diag] += a
    M[~m_pattern] = 0.0
    if not np.isfinite(M).all():
        return _general(agents, M0_sparse)  # b F overflowed: as the sparse path answers
    u = 0.5 * float(np.finfo(float).eps) * 1.01
    with np.errstate(over="ignore"):
        E = (np.abs(b)[:, None] * np.abs(F) + np.abs(M)) * u
    return Realization(
        gain=_csr_of(F, f_pattern),
        closed_loop=_csr_of(M, m_pattern),
        real=real,
        F=F,
        M=M,
        M0=M0,
        rounding=E,
        checked=True,
    )


def _csr_of(values: np.ndarray, pattern: np.ndarray) -> sp.csr_array:
    """The canonical CSR array storing ``values`` on ``pattern`` (row-major, zeros kept)."""
    n_rows, n_cols = values.shape
    indptr = np.zeros(n_rows + 1, dtype=np.int32)
    indptr[1:] = pattern.sum(axis=1).cumsum()  # nonzeros per row (a boolean sum)
    indices = pattern.nonzero()[1].astype(np.int32)  # row-major: sorted, no duplicates
    return csr_from_parts(values[pattern], indices, indptr, (n_rows, n_cols))


def _rounding_bound(
    agents: Agents, F: sp.csr_array | np.ndarray, M: sp.csr_array | np.ndarray
) -> sp.csr_array | np.ndarray:
    """Entrywise bound on ``|fl(A + B F) − (A + B F)|`` (Higham, *Accuracy and Stability*, §3).

    The verification must hold for the closed loop the returned gain really
    produces, not only for its rounded image: when ``F`` cancels a large ``A``
    (``|aᵢ| ≫ |λ|``) the rounding of ``a + b F`` can exceed the eigenvalues
    themselves.  Diagonal agents: one product and one sum per entry, so
    ``u (|bᵢ| |Fᵢⱼ| + |Mᵢⱼ|)`` with ``u = eps/2`` (the sum's rounding is
    relative to its computed value); ``m`` inputs: ``γ_{m+1} (|A| + |B| |F|)``.
    O(nnz) for diagonal agents, O(n² m) otherwise.
    """
    u = 0.5 * float(np.finfo(float).eps) * 1.01
    with np.errstate(over="ignore"):
        if agents.is_diagonal:
            assert agents.a is not None and agents.b is not None
            # |b| |F| on F's pattern plus the diagonal: the pattern of M = diag(b) F + diag(a)
            indptr, indices, data, rows = _diagonal_parts(F)
            product = np.abs(agents.b)[rows] * np.abs(data)
            M_csr = _canonical_csr(M)
            if np.array_equal(indptr, M_csr.indptr) and np.array_equal(indices, M_csr.indices):
                E = sp.csr_array(((product + np.abs(M_csr.data)) * u, indices, indptr), M.shape)
            else:  # M of another pattern: the sparse sum
                E = sp.csr_array(sp.csr_array((product, indices, indptr), M.shape) + abs(M_csr))
                E.data *= u
            E.eliminate_zeros()  # as the sparse sum, which drops zeros
            return E
        assert agents.A is not None and agents.B is not None
        m = agents.B.shape[1]
        dense_F = F.toarray() if is_sparse(F) else np.asarray(F)  # type: ignore[union-attr]
        gamma = (m + 1) * u / (1.0 - (m + 1) * u)
        return gamma * (np.abs(agents.A) + np.abs(agents.B) @ np.abs(dense_F))


def _rounding_note(uncertainty: float, what: str, notes: list[str]) -> None:
    notes.append(
        f"the closed loop A + B F of the returned gain is only known to ±{uncertainty:.2e} "
        f"({what}) in double precision — some |aᵢ| or |bᵢ Fᵢⱼ| is far above the eigenvalues — "
        "so convergence is not certified; rescale time (divide a, b and the eigenvalues by a "
        "common factor) or the states"
    )


def _entries(M: sp.csr_array | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, values) of the stored / nonzero entries of ``M``."""
    if is_sparse(M):
        csr = _canonical_csr(M)
        rows = np.repeat(np.arange(csr.shape[0], dtype=np.int64), np.diff(csr.indptr))
        return rows, csr.indices.astype(np.int64), csr.data
    rows, cols = np.nonzero(M)
    return rows.astype(np.int64), cols.astype(np.int64), M[rows, cols]


def _formation_check(
    M: sp.csr_array | np.ndarray,
    E: sp.csr_array | np.ndarray | None,
    f: np.ndarray,
    mu: complex = 0.0,
    M_norm: float | None = None,
) -> tuple[float, float]:
    """``‖M f − μ f‖ / (‖M‖ ‖f‖)`` and how much rounding of ``A + B F`` can add to it.

    Both on ``f`` scaled exactly by a power of two: the ratio does not depend on
    the scale of ``f``, so a formation of size 1e300 (or 1e-300) gets the same
    number as the same formation of size 1, with no overflow in ``M f`` or in the
    squares of the norms.  The second value is ``‖E |f|‖ / (‖M‖ ‖f‖)`` for the
    entrywise rounding bound ``E`` of :func:`_rounding_bound` (0 without ``E``).
    ``M_norm`` is ``‖M‖_F`` when the caller has it.
    """
    fs = divide_exactly(f, power_of_two_scale(f))
    norm = safe_norm(M) if M_norm is None else M_norm
    with np.errstate(over="ignore", invalid="ignore"):
        Mf = _times(M, fs)
        miss = safe_norm(Mf - mu * fs if mu else Mf)  # − 0·f changes signs of zeros only
    residual = _relative(miss, norm * safe_norm(fs))
    if E is None:
        return residual, 0.0
    magnitude = np.abs(fs)
    with np.errstate(over="ignore"):
        spread = safe_norm(np.asarray(E @ magnitude))
    return residual, _relative(spread, norm * safe_norm(magnitude))


def _structured_left(loop: StructuredLoop, notes: list[str]) -> np.ndarray | None:
    """The closed form's left eigenvector, or None with the reason when it overflows."""
    try:
        return loop.left_eigenvector()
    except InvalidInputError as err:
        notes.append(err.message)
        return None


def _finite_left(w: np.ndarray | None, notes: list[str]) -> np.ndarray | None:
    """The left eigenvector when it is representable; None (and a note) when 1/f overflowed."""
    if w is None or np.all(np.isfinite(w)):
        return w
    notes.append(
        "the left eigenvector (entries 1/f) overflows double precision for this scale of f: "
        "not reported; multiply f by a constant (the formation is defined up to scale)"
    )
    return None


def _relative(numerator: float, denominator: float) -> float:
    return numerator / denominator if denominator > 0 else numerator


def _realization_note(mismatch: float, tol: float, notes: list[str]) -> None:
    """Say so when ``A + B F`` misses the designed closed form (cancellation in ``a + b F``)."""
    if mismatch > tol:
        notes.append(
            f"the returned gain realises the designed closed loop only to a relative "
            f"{mismatch:.2e}: F = B⁻¹(M − A) cancels A in double precision, which fails when "
            "some |aᵢ| (or |bᵢ F|) is many orders of magnitude above the eigenvalues; rescale "
            "time (divide a, b and the eigenvalues by a common factor) or the states"
        )


def _mismatch(M: sp.csr_array | np.ndarray, M0: sp.csr_array | np.ndarray) -> float:
    """‖M − M₀‖_F / ‖M₀‖_F: how exactly the returned gain realises the closed form."""
    if (is_sparse(M) or is_sparse(M0)) and M.shape[0] <= SMALL_GRAPH_N:
        diff = dense(M) - dense(M0)  # the same differences, without a sparse subtraction
    elif is_sparse(M) or is_sparse(M0):
        diff = sp.csr_array(M) - sp.csr_array(M0)
    else:
        diff = np.asarray(M) - np.asarray(M0)
    return _relative(safe_norm(diff), safe_norm(M0))


def _diagonal(M: sp.csr_array | np.ndarray) -> np.ndarray:
    return np.asarray(M.diagonal(), dtype=np.complex128)


def _times(M: sp.csr_array | np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.asarray(M @ x, dtype=np.complex128)


def _eigensolve_guard(M: np.ndarray, formation_values: Sequence[complex]) -> tuple[float, str]:
    """Dense spectrum of a full-agent closed loop whose pattern holds only up to rounding.

    Returns the margin over the eigenvalues left after matching the formation's
    and a note.  Used only for full ``A`` (already O(n³)).
    """
    ev = np.linalg.eigvals(M)
    rest = list(ev)
    for mu in formation_values:
        k = int(np.argmin(np.abs(np.asarray(rest) - mu)))
        rest.pop(k)
    margin = float(-np.max(np.real(rest))) if rest else float("inf")
    return margin, (
        "full A: the closed loop matches the structure only up to rounding of "
        "F = B⁻¹(M − A), so the spectrum was also checked by a dense eigen-solve"
    )


# ---------------------------------------------------------------------------
# verification by structure


def _verify_tree(
    M: sp.csr_array | np.ndarray,
    M0: sp.csr_array,
    loop: StructuredLoop,
    tol: float,
    real: bool,
    rounding: sp.csr_array | np.ndarray,
) -> Verification:
    """Problem 1 on a tree closed loop (star, line, tree), read off its structure.

    Off-diagonal entries only at ``(i, parent[i])`` and a zero root row make
    ``M`` lower triangular in the tree's topological order, so its spectrum is
    exactly its diagonal: 0 (the root) and ``M[i, i]`` — with ``Re M[i, i] < 0``
    for every other node, 0 is simple and Problem 1 holds (Proposition 1).
    O(n + nnz).
    """
    assert loop.parent is not None and loop.root is not None
    f = loop.formation
    n = f.size
    parent, root = loop.parent, loop.root
    rows, cols, vals = _entries(M)
    thr = zero_threshold(M, tol)
    big = np.abs(vals) > thr
    allowed = (rows == cols) | (cols == parent[rows])
    notes: list[str] = []
    off_pattern = big & ~allowed
    root_row = big & (rows == root)
    tiny = ~big & ~allowed & (vals != 0)
    diag = _diagonal(M)
    others = np.delete(diag, root)
    margin = float(-others.real.max()) if n > 1 else float("inf")
    formation_residual, f_spread = _formation_check(M, rounding, f)
    method = "structure"
    mismatch = _mismatch(M, M0)
    _realization_note(mismatch, tol, notes)
    if off_pattern.any():
        bad = np.flatnonzero(off_pattern)[:5]
        notes.append(
            "entries outside the tree pattern: "
            + ", ".join(f"M[{rows[k]}, {cols[k]}]" for k in bad.tolist())
        )
    if root_row.any():
        notes.append(f"the root row (agent {root}) is not zero: the formation drifts")
    if tiny.any() and not is_sparse(M):
        guard, note = _eigensolve_guard(np.asarray(M), [0.0])
        margin = min(margin, guard)
        method = "structure+eigensolve"
        notes.append(note)
    if not margin > 0:
        worst = int(np.delete(np.arange(n), root)[int(np.argmax(others.real))])
        advice = (
            "see the note on the realised closed loop"
            if mismatch > tol
            else "choose eigenvalues with negative real parts"
        )
        notes.append(
            f"agent {worst} has closed-loop eigenvalue {diag[worst]:.6g} with Re ≥ 0: "
            f"the formation is not reached; {advice}"
        )
    if formation_residual > tol:
        notes.append(f"‖M f‖ / (‖M‖‖f‖) = {formation_residual:.2e}: f is not in the kernel of M")
    # the exact A + B F has the same pattern (F's zeros are exact), so its spectrum is its
    # diagonal, within the rounding bound of the computed one
    diag_error = np.abs(_diagonal(rounding))
    spread = float(np.delete(diag_error, root).max()) if n > 1 else 0.0
    certified = margin > spread and formation_residual + f_spread <= tol
    if margin > 0 and formation_residual <= tol and not certified:
        _rounding_note(max(spread, f_spread), "eigenvalues, relative M f", notes)
    converges = bool(
        not off_pattern.any()
        and not root_row.any()
        and margin > 0
        and formation_residual <= tol
        and certified
    )
    w = _structured_left(loop, notes)
    return Verification(
        converges=converges,
        margin=margin,
        residual=mismatch,
        formation_residual=formation_residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method=method,
        left_eigenvector=w,
        notes=tuple(notes),
    )


def _verify_cycle(
    M: sp.csr_array | np.ndarray,
    M0: sp.csr_array,
    loop: StructuredLoop,
    tol: float,
    real: bool,
    rounding: sp.csr_array | np.ndarray,
) -> Verification:
    """Problem 1 on a cycle: ``C = D⁻¹ M D`` (``D = diag(f)``) must be circulant.

    The entries of ``C`` on the diagonal and the cyclic superdiagonal are
    averaged to ``c₀, c₁``; the circulant ``c₀ I + c₁ P`` is normal with
    eigenvalues ``c₀ + c₁ ωᵏ``, and the deviation ``E`` of ``C`` from it moves
    them by at most ``‖E‖_F`` (Bauer–Fike, condition 1).  The reported margin
    is the circulant's minus that bound.  O(n + nnz).
    """
    f = loop.formation
    n = f.size
    rows, cols, vals = _entries(M)
    thr = zero_threshold(M, tol)
    nxt = (rows + 1) % n
    on_diag = rows == cols
    on_super = (cols == nxt) & ~on_diag
    allowed = on_diag | on_super
    big = np.abs(vals) > thr
    notes: list[str] = []
    fs = divide_exactly(f, power_of_two_scale(f))  # exact; keeps vals·f inside the range
    c = vals * fs[cols] / fs[rows]
    c0_vals = np.zeros(n, dtype=np.complex128)
    c1_vals = np.zeros(n, dtype=np.complex128)
    c0_vals[rows[on_diag]] = c[on_diag]
    c1_vals[rows[on_super]] = c[on_super]
    c0, c1 = complex(c0_vals.mean()), complex(c1_vals.mean())
    deviation = float(
        np.sqrt(
            np.sum(np.abs(c0_vals - c0) ** 2)
            + np.sum(np.abs(c1_vals - c1) ** 2)
            + np.sum(np.abs(c[~allowed]) ** 2)
        )
    )
    k = np.arange(1, n)
    zero = abs(complex(np.mean(c0_vals + c1_vals)))
    # c₀ + c₁ωᵏ = (c₀ + c₁) + c₁(ωᵏ − 1), with ωᵏ − 1 = −2 sin²(πk/n) + j sin(2πk/n)
    # (no cancellation when s is large)
    step = -2.0 * np.sin(np.pi * k / n) ** 2 + 1j * np.sin(2.0 * np.pi * k / n)
    spectrum = (c0 + c1) + c1 * step
    margin = float(-spectrum.real.max()) - deviation
    formation_residual, f_spread = _formation_check(M, rounding, f)
    off_pattern = big & ~allowed
    if off_pattern.any():
        notes.append("entries outside the cycle pattern")
    circulant = deviation <= tol * max(1.0, abs(c0), abs(c1)) * np.sqrt(n)
    if not circulant:
        notes.append(f"D⁻¹ M D deviates from a circulant by {deviation:.2e}")
    if not margin > 0:
        notes.append("some eigenvalue c₀ + c₁ωᵏ has Re ≥ 0: the cycle does not converge")
    if zero > thr or formation_residual > tol:
        notes.append("0 is not an eigenvalue with eigenvector f (c₀ + c₁ ≠ 0)")
    # the exact A + B F differs from M by at most the rounding bound E, i.e. D⁻¹ M D by
    # D⁻¹ E D (Bauer–Fike again, the circulant being normal); E has M's pattern
    e_rows, e_cols, e_vals = _entries(rounding)
    spread = safe_norm(e_vals * np.abs(f[e_cols] / f[e_rows]))
    certified = margin > spread and formation_residual + f_spread <= tol
    if margin > 0 and formation_residual <= tol and not certified:
        _rounding_note(max(spread, f_spread), "eigenvalues, relative M f", notes)
    converges = bool(
        not off_pattern.any()
        and circulant
        and margin > 0
        and zero <= thr
        and formation_residual <= tol
        and certified
    )
    mismatch = _mismatch(M, M0)
    _realization_note(mismatch, tol, notes)
    w = _structured_left(loop, notes)
    return Verification(
        converges=converges,
        margin=margin,
        residual=mismatch,
        formation_residual=formation_residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method="structure",
        left_eigenvector=w,
        notes=tuple(notes),
    )
