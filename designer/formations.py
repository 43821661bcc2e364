"""The formation problems of the paper: Problems 1, 2 and 3 (docs/theory.md §3, §4).

- :func:`formation` — Problem 1, scalable formation ``x(t) → c f``: a star,
  cycle, line or any tree in closed form (O(n), sparse), or a ``custom``
  eigenstructure through :func:`designer.assign`.
- :func:`rigid_formation` — Problem 2, rigid formation
  ``x → c·1 + d f e^{jθ}``: the 2-rooted eigenstructure of eq. (2rooted) plus the
  leaders' distance law ``r(x₀, x₁)`` (Section VI.A).
- :func:`circular_motion` — Problem 3, ``x → c·1 + c' f e^{jbt}``, optionally
  encircling a static target appended as an extra agent (Section VI.B, VII).

Every design comes with a :class:`~designer.design.Verification` computed on
the returned numbers: the closed loop ``M = A + B F`` is recomputed from the
returned gain and checked — by its structure for the closed forms (pattern,
zero root row, known diagonal; a tree's loop is triangular in a topological
order so its spectrum *is* its diagonal; a cycle's ``D⁻¹ M D`` is circulant),
and by the assignment residual with an eigenvalue perturbation bound for
custom eigenstructures.  No dense eigen-solve is needed for structured designs.

The two-leader closed loops of Problems 2 and 3 are closed forms too: with
leaders ``l₀, l₁`` and ``μ`` the formation's eigenvalue (0 for Problem 2,
``jb`` for Problem 3) every follower ``i`` obeys
``ẋᵢ = λᵢ xᵢ + αᵢ x_{l₀} + βᵢ x_{l₁}`` with ``α + β + λ = 0`` (``M 1 = 0``) and
``α f_{l₀} + β f_{l₁} + λ fᵢ = μ fᵢ`` (``M f = μ f``); the leaders' 2×2 block
``K`` has eigenvalues ``0`` and ``μ`` with eigenvectors ``(1, 1)`` and
``(f_{l₀}, f_{l₁})``.  This is exactly the closed loop that eq. (2rooted) and the
paper's target-encircling eigenstructure produce (Theorem 2).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from . import topologies
from ._checks import as_block_sizes, as_matrix, as_tolerance, as_vector
from ._linalg import (
    column_scales,
    divide_exactly,
    factor_eigenvectors,
    power_of_two_scale,
    safe_norm,
    solve,
)
from .assign import assign
from .design import Agents, FormationDesign, Problem, Verification
from .errors import InvalidInputError
from .graph import DEFAULT_TOL, SMALL_GRAPH_N, Graph, graph_of, zero_threshold
from .jordan import times_jordan
from .topologies import (
    ZERO_FORMATION,
    StructuredLoop,
    _canonical_csr,
    _diagonal_parts,
    gain_from_closed_loop,
    scaled_plus_diagonal,
)

__all__ = [
    "as_agents",
    "formation",
    "rigid_formation",
    "circular_motion",
    "rigid_vector_field",
    "RigidControl",
    "TOPOLOGIES",
]

#: topologies accepted by :func:`formation`
TOPOLOGIES = ("star", "cycle", "line", "tree", "custom")

#: eigenvector matrices of two-leader designs are stored densely up to this many agents
DENSE_EIGENVECTORS_MAX = 2048


# ---------------------------------------------------------------------------
# agents


def as_agents(a_or_A: Any, b_or_B: Any = None) -> Agents:
    """Validate the agents' dynamics ``ẋ = A x + B u``.

    Parameters
    ----------
    a_or_A : (n,) or (n, n) array_like, or Agents
        1-D: the diagonal of ``A`` (heterogeneous first-order agents
        ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``); 2-D: a full state matrix (arbitrary coupling,
        Section IV.A).  An :class:`Agents` is returned as is.
    b_or_B : (n,) or (n, m) array_like
        1-D: the input gains ``bᵢ`` (all nonzero); 2-D: ``B`` with ``m ≤ n``
        (``m < n`` for non-stabilizable agents, Theorem 4).

    Returns
    -------
    Agents
        Diagonal form (never expanded to matrices) or full form.

    Raises
    ------
    InvalidInputError
        Mixed 1-D/2-D input, wrong shapes, non-finite entries, some ``bᵢ = 0``
        (named in ``details["nodes"]``).
    """
    if isinstance(a_or_A, Agents):
        if b_or_B is not None:
            raise InvalidInputError("pass either an Agents object or a and b, not both.")
        return a_or_A
    if b_or_B is None:
        raise InvalidInputError("b (or B) is missing: give the agents' input gains.")
    a_dim = np.ndim(a_or_A)
    b_dim = np.ndim(b_or_B)
    if a_dim == 1 and b_dim == 1:
        a = as_vector("a", a_or_A)
        b = as_vector("b", b_or_B, length=a.size)
        zero = np.flatnonzero(b == 0)
        if zero.size:
            raise InvalidInputError(
                f"b is zero at agent(s) {zero[:20].tolist()}: those agents have no input. "
                "Give every agent a nonzero b, or pass full matrices A, B with only the "
                "actuated columns (Theorem 4: designer.check_conditions).",
                nodes=zero.tolist(),
            )
        return Agents(a=a, b=b)
    if a_dim == 2 and b_dim == 2:
        A = as_matrix("A", a_or_A)
        n = A.shape[0]
        if A.shape[1] != n:
            raise InvalidInputError(f"A must be square (n×n), got shape {A.shape}.")
        B = as_matrix("B", b_or_B, rows=n)
        if B.shape[1] > n:
            raise InvalidInputError(
                f"B must be n×m with m ≤ n (n = {n}), got shape {B.shape}; "
                "more inputs than states leaves Ker B ≠ 0."
            )
        return Agents(A=A, B=B)
    raise InvalidInputError(
        f"give either 1-D a and b (diagonal agents) or 2-D A and B (full matrices); "
        f"got a {a_dim}-D a and a {b_dim}-D b."
    )


def _formation_vector(f: Any, n: int) -> np.ndarray:
    vec = as_vector("f", f, length=n).astype(np.complex128)
    if not np.any(vec):
        raise InvalidInputError("f is the zero vector; give a nonzero formation configuration.")
    return vec


#: the shared tolerance parser (hierarchical imports it under this name)
_tolerance = as_tolerance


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
        imag = F.imag if not sp.issparse(F) else F.data.imag  # type: ignore[union-attr]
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
        dense_F = F.toarray() if sp.issparse(F) else np.asarray(F)  # type: ignore[union-attr]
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
    if sp.issparse(M):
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
        miss = safe_norm(_times(M, fs) - mu * fs)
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
    if (sp.issparse(M) or sp.issparse(M0)) and M.shape[0] <= SMALL_GRAPH_N:
        diff = _dense(M) - _dense(M0)  # the same differences, without a sparse subtraction
    elif sp.issparse(M) or sp.issparse(M0):
        diff = sp.csr_array(M) - sp.csr_array(M0)
    else:
        diff = np.asarray(M) - np.asarray(M0)
    return _relative(safe_norm(diff), safe_norm(M0))


def _dense(M: sp.csr_array | np.ndarray) -> np.ndarray:
    return M.toarray() if sp.issparse(M) else np.asarray(M)  # type: ignore[union-attr]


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
    if tiny.any() and not sp.issparse(M):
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


# ---------------------------------------------------------------------------
# Problem 1


def _structured_loop(
    topology: str,
    f: np.ndarray,
    eigenvalues: Any,
    margin: float,
    parent: Any,
    root: int | None,
) -> StructuredLoop:
    if topology == "star":
        return topologies.star(f, eigenvalues, root=0 if root is None else root, margin=margin)
    if topology == "tree":
        if parent is None:
            raise InvalidInputError(
                "topology='tree' needs parent= (parent[i] is the agent i listens to, −1 for the "
                "root); designer.spanning_tree builds one from allowed edges."
            )
        return topologies.tree(f, parent, eigenvalues, root=root, margin=margin)
    if eigenvalues is not None:
        raise InvalidInputError(
            f"the {topology}'s eigenvalues are fixed by its structure "
            + ("(s(ωᵏ − 1))" if topology == "cycle" else "(−margin, one Jordan chain)")
            + "; set the convergence rate with margin= instead, or use topology='tree'."
        )
    if topology == "cycle":
        if root not in (None, 0):
            raise InvalidInputError("a cycle has no root; leave root unset.")
        return topologies.cycle(f, margin=margin)
    order = None
    if root is not None:
        r = topologies._node("root", root, f.size)
        order = [r, *[i for i in range(f.size) if i != r]]
    return topologies.line(f, margin=margin, order=order)


def _custom_eigenstructure(
    f: np.ndarray, eigenvalues: Any, eigenvectors: Any, block_sizes: Any, tol: float
) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """The column ``k0`` that carries ``f`` for the eigenvalue 0, and the checked data.

    ``f`` must be the eigenvector (first column of a Jordan block) of some
    column, parallel to it to ``√tol`` (both scaled by powers of two, so their
    size does not matter), and that column's eigenvalue must be 0 to ``tol``
    *absolute*: a threshold relative to ``max |λ|`` would accept ``+1e-3`` next
    to ``−1e6`` as "zero", and the loop would then diverge along ``f``.  The
    returned eigenvalues have the whole block of ``f`` set to exactly 0, so the
    assigned spectrum is the one that is verified (docs/theory.md §3, Problem 1).
    Returns ``(k0, eigenvalues, eigenvectors, block_sizes)``.  O(n²).
    """
    if eigenvalues is None or eigenvectors is None:
        raise InvalidInputError(
            "topology='custom' needs eigenvalues= and eigenvectors= (one eigenvector per "
            "column, f for the eigenvalue 0)."
        )
    n = f.size
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    V = as_matrix("eigenvectors", eigenvectors, rows=n, cols=n).astype(np.complex128)
    sizes = as_block_sizes(block_sizes, n)
    k0 = formation_column(lam, V, sizes, f, tol, "topology='custom'")
    lam = lam.copy()
    block = int(np.searchsorted(np.cumsum(sizes), k0, side="right"))
    lam[k0 : k0 + int(sizes[block])] = 0.0  # the whole block of f: exactly 0
    return k0, lam, V, sizes


def parallel_eigenvector(
    lam: np.ndarray, V: np.ndarray, sizes: np.ndarray, f: np.ndarray, tol: float
) -> int:
    """The column of ``V`` that is ``f`` up to a factor, or -1 when none is.

    Only first columns of Jordan blocks are candidates (eigenvectors, not
    generalized ones); a candidate is parallel to ``f`` when the sine of the
    angle, ``‖v̂ − (f̂ᴴv̂) f̂‖``, is at most ``√tol``.  Among several the one
    with the smallest ``|λ|`` is taken.  Columns and ``f`` are compared scaled
    by powers of two, so their size does not matter.  O(n²).
    """
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.int64)
    f_unit = divide_exactly(f, power_of_two_scale(f))
    f_unit = f_unit / safe_norm(f_unit)
    best = -1
    for k in starts.tolist():
        v = divide_exactly(V[:, k], power_of_two_scale(V[:, k]))
        norm = safe_norm(v)
        if norm == 0:
            continue
        v = v / norm
        gap = safe_norm(v - np.vdot(f_unit, v) * f_unit)
        if gap <= np.sqrt(tol) and (best < 0 or abs(lam[k]) < abs(lam[best])):
            best = k
    return best


def formation_column(
    lam: np.ndarray, V: np.ndarray, sizes: np.ndarray, f: np.ndarray, tol: float, what: str
) -> int:
    """The column of ``V`` that is ``f`` (up to a factor) with the eigenvalue 0 (to ``tol``).

    The column is :func:`parallel_eigenvector`'s; its eigenvalue must satisfy
    ``|λ| ≤ tol`` (absolute), else InvalidInputError says so.  ``what`` names
    the caller in the messages.  O(n²).
    """
    best = parallel_eigenvector(lam, V, sizes, f, tol)
    if best < 0:
        raise InvalidInputError(
            f"{what}: Problem 1 needs the formation f as the eigenvector of the eigenvalue 0, "
            "but no eigenvector column is parallel to f; put f (up to a factor) in the column "
            "of the 0 eigenvalue.",
        )
    if not abs(lam[best]) <= tol:
        raise InvalidInputError(
            f"{what}: f is column {best} of the eigenvectors, but its eigenvalue is "
            f"{complex(lam[best]):.4g}, not 0 (to the absolute tolerance {tol:.1e}); Problem 1 "
            "needs M f = 0: give that column the eigenvalue 0.",
            columns=[int(best)],
        )
    return int(best)


def _perturbation_bound(theta: float, block: int) -> float:
    """Eigenvalue shift bound for ``J + G`` with ``‖G‖₂ ≤ θ`` and Jordan blocks ≤ ``block``.

    From ``δᵖ / (1 + δ)^{p−1} ≤ θ`` (the Bauer–Fike theorem for Jordan forms).
    """
    p = max(1, int(block))
    lift = 2.0 ** (p - 1) * theta
    return max(lift ** (1.0 / p), lift)


def _custom_design(
    agents: Agents,
    f: np.ndarray,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None,
    tol: float,
) -> FormationDesign:
    k0, lam_in, V_in, sizes_in = _custom_eigenstructure(
        f, eigenvalues, eigenvectors, block_sizes, tol
    )
    A, B = agents.dense()
    result = assign(A, B, lam_in, V_in, block_sizes=sizes_in.tolist(), tol=tol)
    M, F = result.closed_loop, result.gain
    M_norm = safe_norm(M)
    V, lam = result.eigenvectors, result.eigenvalues
    sizes = np.asarray(result.block_sizes, dtype=np.int64)
    n = f.size
    notes: list[str] = []
    # eigenvalues of M are those of J + G, G = V⁻¹ (M V − V J); with V's columns scaled
    # by powers of two, constant inside each Jordan block (D J D⁻¹ = J), G is replaced by
    # the similar D⁻¹ G D, which is not inflated by how the columns happen to be scaled
    d = column_scales(V, sizes)
    Vd = V * d[np.newaxis, :]
    (lu, piv), _ = factor_eigenvectors(Vd)
    with np.errstate(over="ignore", invalid="ignore"):
        R = M @ Vd - times_jordan(Vd, lam, sizes)
        G = solve(Vd, R, (lu, piv))
    shift = _perturbation_bound(safe_norm(G), int(sizes.max()))
    block_of = np.repeat(np.arange(sizes.size), sizes)
    scale = max(1.0, float(np.abs(lam).max()))
    zero_cols = np.flatnonzero(np.abs(lam) <= tol * scale)
    simple_zero = zero_cols.size == 1 and sizes[block_of[k0]] == 1
    others = np.delete(lam, k0)
    margin = float(-others.real.max()) if others.size else float("inf")
    if not simple_zero:
        notes.append(
            f"0 is assigned {zero_cols.size} times (columns {zero_cols.tolist()}): it must be "
            "simple for Problem 1"
        )
    if not margin > 0:
        worst = int(np.delete(np.arange(n), k0)[int(np.argmax(others.real))])
        notes.append(
            f"eigenvalue {lam[worst]:.6g} (column {worst}) has Re ≥ 0: the formation is not "
            "reached; choose eigenvalues with negative real parts"
        )
    certified = margin - shift
    if margin > 0 and not (certified > 0 and shift < margin / 2):
        notes.append(
            f"the residual allows the eigenvalues to move by up to {shift:.2e}, comparable with "
            f"the margin {margin:.3g}: convergence is not certified"
        )
    # left eigenvector: row k0 of V⁻¹, scaled so that wᵀ f = 1 (computed with f·d[k0],
    # of unit size, then rescaled: wᵀ f = 1 fixes the scale whatever f's magnitude)
    e = np.zeros(n, dtype=np.complex128)
    e[k0] = 1.0
    y = solve(Vd, e, (lu, piv), trans=True)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        w = (y / (y @ (f * d[k0]))) * d[k0]
    w_checked = _finite_left(w, notes)
    if w_checked is not None:
        # reported only when it is one: wᵀ M = 0 to √tol (cond(V) limits its accuracy)
        w_scaled = divide_exactly(w_checked, power_of_two_scale(w_checked))
        with np.errstate(over="ignore", invalid="ignore"):
            w_miss = _relative(safe_norm(w_scaled @ M), M_norm * safe_norm(w_scaled))
        if not w_miss <= np.sqrt(tol):
            notes.append(
                f"the left eigenvector from V⁻¹ misses wᵀ M = 0 by a relative {w_miss:.1e} "
                f"(cond(V) ≈ {result.condition:.2e}): not reported"
            )
            w_checked = None
    formation_residual, _ = _formation_check(M, None, f, M_norm=M_norm)
    if formation_residual > tol:
        notes.append(f"‖M f‖ / (‖M‖‖f‖) = {formation_residual:.2e}")
    if result.residual > tol:
        notes.append(f"assignment residual {result.residual:.2e} exceeds the tolerance")
    converges = bool(
        simple_zero
        and margin > 0
        and certified > 0
        and shift < margin / 2
        and formation_residual <= tol
        and result.residual <= tol
    )
    verification = Verification(
        converges=converges,
        margin=margin,
        residual=result.residual,
        formation_residual=formation_residual,
        condition=result.condition,
        is_real=result.is_real,
        tolerance=tol,
        method="residual",
        left_eigenvector=w_checked,
        notes=tuple(notes),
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
        block_sizes=result.block_sizes,
        graph=result.graph,
        verification=verification,
        structure={"kind": "dense"},
        extras={"formation_column": k0, "eigenvalue_shift_bound": shift},
    )


def formation(
    a_or_A: Any,
    b_or_B: Any,
    f: Any,
    *,
    topology: str = "star",
    eigenvalues: Any = None,
    eigenvectors: Any = None,
    block_sizes: Sequence[int] | None = None,
    margin: float = 1.0,
    parent: Any = None,
    root: int | None = None,
    tol: float = DEFAULT_TOL,
) -> FormationDesign:
    """Design a gain that drives the agents to the formation ``f`` (Problem 1).

    ``x(t) → c f`` for every ``x(0)`` iff 0 is a simple eigenvalue of
    ``M = A + B F`` with eigenvector ``f`` and all other eigenvalues have
    ``Re < 0`` (Proposition 1).  Consensus is ``f = 1``.

    Parameters
    ----------
    a_or_A, b_or_B : array_like
        1-D ``a``, ``b`` (diagonal agents) or 2-D ``A``, ``B`` (see :func:`as_agents`).
        The structured topologies need every agent actuated (``bᵢ ≠ 0``, or
        ``B`` square and invertible — Theorem 3); ``custom`` accepts ``m < n``
        (Theorem 4).
    f : (n,) array_like
        Formation configuration (complex: points of the plane).
    topology : {"star", "cycle", "line", "tree", "custom"}
        Closed forms of docs/theory.md §4 (O(n), sparse gain) or a caller-given
        eigenstructure through :func:`designer.assign`.
    eigenvalues : array_like, optional
        star/tree: per node (0 at the root) or for the ``n − 1`` non-root nodes;
        default ``−margin``.  custom: one per eigenvector column.  Not accepted
        for cycle and line (fixed by the structure).
    eigenvectors : (n, n) array_like, optional
        custom only: ``f`` must be the column of the eigenvalue 0.
    block_sizes : sequence of int, optional
        custom only: Jordan block sizes (docs/theory.md §2).
    margin : float
        Convergence rate of the structured designs: ``−max Re λ`` over the
        non-formation eigenvalues (for the cycle, ``s (1 − cos 2π/n) = margin``;
        the paper's cycle ``s = 1`` is ``margin = 1 − cos 2π/n``, and a cycle's
        gains grow like ``n² margin / 2π²``).
    parent : (n,) array_like of int, optional
        tree only: ``parent[i]`` is the agent ``i`` listens to, ``−1`` at the root
        (:func:`designer.spanning_tree` builds one from allowed edges).
    root : int, optional
        star: the leader (default 0); line: the head of the line (the others
        follow in index order); tree: checked against ``parent``.
    tol : float
        Relative zero tolerance (docs/theory.md §1) and the residual accepted as exact.

    Returns
    -------
    FormationDesign
        ``gain`` (``scipy.sparse`` for diagonal agents on the structured
        topologies), ``closed_loop`` recomputed from it, ``graph``, the
        eigenstructure used and ``verification`` (``converges``, ``margin``,
        ``residual``, ``formation_residual``, ``left_eigenvector`` ``w`` with
        ``x(t) → (wᵀ x(0)) f``).

    Raises
    ------
    InvalidInputError
        Unknown topology, bad shapes, ``f`` zero where the structure divides by
        it (the agents are named), ``b = 0``, options that do not apply.
    NotAchievableError, IllConditionedError
        custom: from :func:`designer.assign`.

    Notes
    -----
    Structured topologies with diagonal agents: O(n) time and memory, no
    dense matrix, verified by structure.  Full ``A``: O(n³) (one solve with
    ``B``), dense gain.  custom: O(n³).

    Examples
    --------
    >>> import numpy as np
    >>> from designer import formation
    >>> a = np.array([1.6, 4.7, 3.0, -0.7, -4.2]); b = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
    >>> design = formation(a, b, np.exp(2j * np.pi * np.arange(1, 6) / 5), topology="line")
    >>> design.verification.converges, design.graph.kind
    (True, 'line')
    """
    if topology not in TOPOLOGIES:
        raise InvalidInputError(
            f"topology must be one of {', '.join(TOPOLOGIES)}, got {topology!r}."
        )
    tol = _tolerance(tol)
    agents = as_agents(a_or_A, b_or_B)
    f_vec = _formation_vector(f, agents.n)
    if topology == "custom":
        if parent is not None or root is not None:
            raise InvalidInputError(
                "parent= and root= apply to the structured topologies, not to custom "
                "(the eigenvectors decide the graph)."
            )
        return _custom_design(agents, f_vec, eigenvalues, eigenvectors, block_sizes, tol)
    if eigenvectors is not None or block_sizes is not None:
        raise InvalidInputError(
            f"eigenvectors= and block_sizes= apply to topology='custom' only; the {topology} "
            "fixes its own eigenvectors."
        )
    if parent is not None and topology != "tree":
        raise InvalidInputError(f"parent= applies to topology='tree', not to {topology!r}.")
    loop = _structured_loop(topology, f_vec, eigenvalues, margin, parent, root)
    F, M, real, rounding = _realize(agents, loop.closed_loop)
    if loop.kind == "cycle":
        verification = _verify_cycle(M, loop.closed_loop, loop, tol, real, rounding)
        structure: dict[str, Any] = {"kind": "cycle", "scale": loop.scale}
    else:
        verification = _verify_tree(M, loop.closed_loop, loop, tol, real, rounding)
        structure = {
            "kind": "tree",
            "parent": loop.parent,
            "root": loop.root,
            "order": loop.order,
            "shape": loop.kind,
        }
    return FormationDesign(
        problem="scalable",
        topology=loop.kind,
        agents=agents,
        formation=f_vec,
        gain=F,
        closed_loop=M,
        eigenvalues=loop.eigenvalues,
        eigenvectors=None,
        block_sizes=loop.block_sizes,
        graph=graph_of(M, F, tol=tol),
        verification=verification,
        structure=structure,
        extras={},
    )


# ---------------------------------------------------------------------------
# Problems 2 and 3: two leaders


def _follower_eigenvalues(eigenvalues: Any, N: int, mu: complex, what: str) -> np.ndarray:
    """Eigenvalues of the ``N − 2`` followers (given alone, or after ``0, μ`` in a full list)."""
    if eigenvalues is None:
        return np.full(N - 2, -1.0, dtype=np.complex128)
    vec = as_vector("eigenvalues", eigenvalues).astype(np.complex128)
    if vec.size == N:
        if vec[0] != 0 or vec[1] != mu:
            raise InvalidInputError(
                f"a full eigenvalue list for the {what} starts with 0 and {mu:.6g} (the "
                f"formation's eigenvalues), got {vec[0]:.6g} and {vec[1]:.6g}; or pass only the "
                f"{N - 2} followers' eigenvalues."
            )
        return vec[2:]
    if vec.size == N - 2:
        return vec
    raise InvalidInputError(
        f"eigenvalues must list the {N - 2} followers' eigenvalues (or all {N}, starting with "
        f"0 and {mu:.6g}), got {vec.size}."
    )


def _two_leader_loop(
    f: np.ndarray, leaders: tuple[int, int], mu: complex, lam: np.ndarray
) -> tuple[sp.csr_array, np.ndarray]:
    """The two-leader closed loop (module docstring) and its follower indices. O(n)."""
    n = f.size
    l0, l1 = leaders
    f0, f1 = f[l0], f[l1]
    is_follower = np.ones(n, dtype=bool)
    is_follower[[l0, l1]] = False
    followers = np.flatnonzero(is_follower)
    fi = f[followers]
    beta = ((mu - lam) * fi + lam * f0) / (f1 - f0)
    alpha = -lam - beta
    # leaders: K = [[1, f0], [1, f1]] diag(0, μ) [[1, f0], [1, f1]]⁻¹
    K = (mu / (f1 - f0)) * np.array([[-f0, f0], [-f1, f1]], dtype=np.complex128)
    # three entries per follower row (itself and the two leaders), two per leader row;
    # padded to three columns per row, sorted within rows, then the pads dropped
    cols = np.full((n, 3), n, dtype=np.int64)
    vals = np.zeros((n, 3), dtype=np.complex128)
    cols[followers] = np.column_stack(
        [followers, np.full_like(followers, l0), np.full_like(followers, l1)]
    )
    vals[followers] = np.column_stack([lam, alpha, beta])
    cols[[l0, l1], :2] = [[l0, l1], [l0, l1]]
    vals[[l0, l1], :2] = K
    within = np.argsort(cols, axis=1, kind="stable")
    cols = np.take_along_axis(cols, within, axis=1)
    vals = np.take_along_axis(vals, within, axis=1)
    keep = cols < n
    indptr = np.concatenate(([0], np.cumsum(keep.sum(axis=1))))
    M = sp.csr_array((vals[keep], cols[keep], indptr), shape=(n, n))
    M.eliminate_zeros()
    return M, followers


def _two_leader_eigenvectors(
    f: np.ndarray, leaders: tuple[int, int], followers: np.ndarray
) -> np.ndarray | None:
    """``V = [1, f, e_followers]`` (eq. (2rooted)), dense, for modest ``n``."""
    n = f.size
    if n > DENSE_EIGENVECTORS_MAX:
        return None
    V = np.zeros((n, n), dtype=np.complex128)
    V[:, 0] = 1.0
    V[:, 1] = f
    V[followers, 2 + np.arange(followers.size)] = 1.0
    return V


def _verify_two_leaders(
    M: sp.csr_array | np.ndarray,
    M0: sp.csr_array,
    graph: Graph,
    f: np.ndarray,
    leaders: tuple[int, int],
    mu: complex,
    tol: float,
    real: bool,
    problem: Problem,
    rounding: sp.csr_array | np.ndarray,
) -> tuple[Verification, np.ndarray | None]:
    """Problems 2/3 by structure: leader block ``K`` closed, followers read only the leaders.

    In the order (leaders, followers) ``M`` is block lower triangular with a
    2×2 leader block and a diagonal follower block, so its spectrum is
    ``eig(K) ∪ {M[i, i]}``; ``eig(K)`` is computed in closed form.
    """
    n = f.size
    l0, l1 = leaders
    rows, cols, vals = _entries(M)
    thr = zero_threshold(M, tol)
    big = np.abs(vals) > thr
    is_leader = np.zeros(n, dtype=bool)
    is_leader[[l0, l1]] = True
    allowed = np.where(is_leader[rows], is_leader[cols], (cols == rows) | is_leader[cols])
    off_pattern = big & ~allowed
    tiny = ~big & ~allowed & (vals != 0)
    dense_K = np.zeros((2, 2), dtype=np.complex128)
    in_block = np.flatnonzero(is_leader[rows] & is_leader[cols])
    np.add.at(
        dense_K,
        ((rows[in_block] == l1).astype(int), (cols[in_block] == l1).astype(int)),
        vals[in_block],
    )
    # the 2×2 block's eigenvalues in closed form, on K scaled by a power of two (no
    # overflow of tr² when a huge drift left rounding garbage in the leaders' rows)
    k_scale = power_of_two_scale(dense_K)
    K_unit = divide_exactly(dense_K, k_scale)
    tr = K_unit[0, 0] + K_unit[1, 1]
    det = K_unit[0, 0] * K_unit[1, 1] - K_unit[0, 1] * K_unit[1, 0]
    disc = np.sqrt(tr * tr - 4 * det)
    with np.errstate(over="ignore"):
        eig_K = np.array([(tr + disc) / 2, (tr - disc) / 2]) * k_scale
    want = np.array([0.0, mu])
    # the marginal eigenvalues 0 and μ are held to tol on the scale of the designed leader
    # block (not of all of M: fast followers would let a positive "0" of the leaders pass,
    # review F1's pattern); the exact K of the returned gain is within K_spread of eig_K
    K0 = (
        _dense(M0[[l0, l1]][:, [l0, l1]])
        if sp.issparse(M0)
        else np.asarray(M0)[np.ix_([l0, l1], [l0, l1])]
    )
    thr_K = tol * max(1.0, abs(mu), float(np.abs(K0).max()))
    match = min(
        max(abs(eig_K[0] - want[0]), abs(eig_K[1] - want[1])),
        max(abs(eig_K[1] - want[0]), abs(eig_K[0] - want[1])),
    )
    diag = _diagonal(M)
    follower_diag = diag[~is_leader]
    margin = float(-follower_diag.real.max()) if follower_diag.size else float("inf")
    notes: list[str] = []
    method = "structure"
    if tiny.any() and not sp.issparse(M):
        guard, note = _eigensolve_guard(np.asarray(M), [0.0, mu])
        margin = min(margin, guard)
        method = "structure+eigensolve"
        notes.append(note)
    ones = np.ones(n, dtype=np.complex128)
    M_norm = safe_norm(M)
    res_ones, spread_ones = _formation_check(M, rounding, ones, M_norm=M_norm)
    res_f, spread_f = _formation_check(M, rounding, f, mu, M_norm=M_norm)
    formation_residual = max(res_ones, res_f)
    structure_ok = not off_pattern.any() and match <= thr_K
    if off_pattern.any():
        notes.append("a follower listens to another follower, or a leader to a follower")
    if match > thr_K:
        notes.append(f"the leaders' block has eigenvalues {eig_K[0]:.6g}, {eig_K[1]:.6g}")
    if not margin > 0:
        notes.append("some follower's eigenvalue has Re ≥ 0: the formation is not reached")
    if formation_residual > tol:
        notes.append(f"residual of M 1 = 0, M f = μ f: {formation_residual:.2e}")
    if problem == "rigid":
        two_rooted = graph.is_k_rooted([l0, l1])
        if not two_rooted:
            notes.append("the graph is not 2-rooted with roots at the two leaders")
        notes.append(
            "the leaders follow r(x₀, x₁): the rigid formation is reached from every x(0) "
            "with x₀(0) ≠ x₁(0) (Proposition 5)"
        )
        structure_ok = structure_ok and two_rooted
    # the exact A + B F: followers' eigenvalues within the diagonal rounding, the leaders'
    # 2×2 block within κ(T)·‖E_K‖ (Bauer–Fike, T = [[1, f_l0], [1, f_l1]] its eigenvectors)
    diag_error = np.abs(_diagonal(rounding))
    spread = float(diag_error[~is_leader].max()) if n > 2 else 0.0
    e_rows, e_cols, e_vals = _entries(rounding)
    in_K = is_leader[e_rows] & is_leader[e_cols]
    T_K = np.array([[1.0, f[l0]], [1.0, f[l1]]], dtype=np.complex128)
    T_K = T_K / np.abs(T_K).max(axis=0)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        kappa = float(np.linalg.cond(T_K))
    K_spread = kappa * safe_norm(e_vals[in_K]) if np.isfinite(kappa) else float("inf")
    f_spread = max(spread_ones, spread_f)
    certified = (
        margin > spread and match + K_spread <= thr_K and formation_residual + f_spread <= tol
    )
    if structure_ok and margin > 0 and formation_residual <= tol and not certified:
        _rounding_note(max(spread, K_spread, f_spread), "eigenvalues, relative M f", notes)
    converges = bool(structure_ok and margin > 0 and formation_residual <= tol and certified)
    # left eigenvectors live on the leaders: rows of [[1, f_l0], [1, f_l1]]⁻¹, in closed form
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        Y = np.array([[f[l1], -f[l0]], [-1.0, 1.0]], dtype=np.complex128) / (f[l1] - f[l0])
    left: np.ndarray | None = None
    if np.all(np.isfinite(Y)):
        left = np.zeros((2, n), dtype=np.complex128)
        left[:, [l0, l1]] = Y
    else:
        _finite_left(Y[0], notes)
    mismatch = _mismatch(M, M0)
    _realization_note(mismatch, tol, notes)
    verification = Verification(
        converges=converges,
        margin=margin,
        residual=mismatch,
        formation_residual=formation_residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method=method,
        left_eigenvector=None if problem == "rigid" or left is None else left[0],
        notes=tuple(notes),
    )
    return verification, left


def _require_distinct(f: np.ndarray, i: int, j: int, why: str) -> None:
    if abs(f[i] - f[j]) <= ZERO_FORMATION * float(np.abs(f).max()):
        raise InvalidInputError(
            f"f[{i}] = f[{j}] ({f[i]:.6g}): {why}; choose a formation whose agents {i} and {j} "
            "are at different places.",
            nodes=[i, j],
        )


@dataclass(frozen=True, eq=False)
class RigidControl:
    """The nonlinear rigid-formation control of Section VI.A, eq. (rigidformation_control).

    ``u(x) = F x + B⁻¹ [r(x₀, x₁); 0]`` with the leaders' distance law
    ``r(x₀,x₁) = ((x₁−x₀)(|x₁−x₀|² − d²|f₁−f₀|²), (x₀−x₁)(|x₀−x₁|² − d²|f₀−f₁|²))``
    (docs/theory.md §3).  Calling the object evaluates ``u``; :meth:`vector_field` gives
    ``ẋ = A x + B u(x) = M x + [r; 0]`` for an ODE solver.

    Attributes
    ----------
    gain : ndarray or scipy.sparse array
    closed_loop : ndarray or scipy.sparse array
        The linear part ``M = A + B F``.
    agents : Agents
    formation : ndarray
    size : float
        ``d``.
    leaders : tuple of int
        ``(0, 1)``.
    """

    gain: np.ndarray | sp.sparray
    closed_loop: np.ndarray | sp.sparray
    agents: Agents
    formation: np.ndarray
    size: float
    leaders: tuple[int, int] = (0, 1)

    @property
    def leader_distance(self) -> float:
        """The distance the leaders converge to: ``d |f₁ − f₀|``."""
        l0, l1 = self.leaders
        return float(self.size * abs(self.formation[l1] - self.formation[l0]))

    def leader_law(self, x0: complex, x1: complex) -> tuple[complex, complex]:
        """``r(x₀, x₁)``: pulls the leaders to distance ``d |f₁ − f₀|``, keeps their direction."""
        target = self.leader_distance**2
        gap = x1 - x0
        push = abs(gap) ** 2 - target
        return gap * push, -gap * push

    def _leader_input(self, x: np.ndarray) -> np.ndarray:
        l0, l1 = self.leaders
        r0, r1 = self.leader_law(x[l0], x[l1])
        e = np.zeros(x.shape[0], dtype=np.complex128)
        e[l0], e[l1] = r0, r1
        return e

    def __call__(self, x: Any) -> np.ndarray:
        """The control ``u(x) = F x + B⁻¹ [r(x₀, x₁); 0]``."""
        state = np.asarray(x, dtype=np.complex128)
        e = self._leader_input(state)
        if self.agents.is_diagonal:
            assert self.agents.b is not None
            correction = e / self.agents.b
        else:
            assert self.agents.B is not None
            correction = np.linalg.solve(self.agents.B, e)
        return np.asarray(self.gain @ state, dtype=np.complex128) + correction

    def vector_field(self, x: Any) -> np.ndarray:
        """``ẋ = A x + B u(x) = M x + [r(x₀, x₁); 0]`` (complex state, shape (n,))."""
        state = np.asarray(x, dtype=np.complex128)
        return np.asarray(self.closed_loop @ state, dtype=np.complex128) + self._leader_input(state)


def _square_inputs(agents: Agents, what: str) -> None:
    if not agents.is_diagonal:
        assert agents.B is not None
        if agents.B.shape[0] != agents.B.shape[1]:
            raise InvalidInputError(
                f"the {what} needs one input per agent (B square and invertible), got B of "
                f"shape {agents.B.shape}."
            )


def rigid_formation(
    a: Any,
    b: Any,
    f: Any,
    d: float,
    *,
    eigenvalues: Any = None,
    tol: float = DEFAULT_TOL,
) -> FormationDesign:
    """Design a rigid formation of size ``d`` (Problem 2, Section VI.A).

    Step (i): the 2-rooted eigenstructure of eq. (2rooted) — eigenvalue 0 twice
    with eigenvectors ``1`` and ``f``, the unit vectors ``e_i`` for the
    followers ``i ≥ 2`` with ``Re λᵢ < 0`` — realised in closed form: the
    leaders 0 and 1 have zero rows, follower ``i`` has
    ``M[i, i] = λᵢ``, ``M[i, 1] = λᵢ (f₀ − fᵢ)/(f₁ − f₀)``,
    ``M[i, 0] = λᵢ (fᵢ − f₁)/(f₁ − f₀)``.  Steps (ii)–(iii): the leaders add
    ``r(x₀, x₁)`` (see :class:`RigidControl`), so ``x → c·1 + d f e^{jθ}`` for
    every ``x(0)`` with ``x₀(0) ≠ x₁(0)`` (Proposition 5).

    Parameters
    ----------
    a, b : array_like
        The agents (1-D diagonal or 2-D full with ``B`` square invertible).
    f : (n,) array_like
        The formation, ``n ≥ 2``, ``f₀ ≠ f₁``.
    d : float
        The size, ``d > 0``.
    eigenvalues : array_like, optional
        The ``n − 2`` followers' eigenvalues (or all ``n``, starting 0, 0 as in
        the paper).  Default −1.
    tol : float

    Returns
    -------
    FormationDesign
        ``problem="rigid"``; ``extras`` has ``size`` (d), ``leaders`` (0, 1),
        ``leader_distance`` (``d|f₁ − f₀|``) and ``control`` (a
        :class:`RigidControl`: ``u(x)`` and the vector field);
        ``verification.converges`` covers the linear part (two zero
        eigenvalues with eigenvectors 1 and f, followers stable, 2-rooted at
        the leaders).

    Raises
    ------
    InvalidInputError
        ``d ≤ 0``, ``f₀ = f₁``, ``n < 2``, wrong lengths, non-finite input, ``b = 0``.

    Notes
    -----
    O(n) time and memory for diagonal agents (sparse gain).
    """
    tol = _tolerance(tol)
    agents = as_agents(a, b)
    _square_inputs(agents, "rigid formation")
    n = agents.n
    f_vec = _formation_vector(f, n)
    if n < 2:
        raise InvalidInputError("a rigid formation needs at least two agents (the two leaders).")
    try:
        size = float(d)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"d must be a positive number, got {d!r}.") from err
    if not (np.isfinite(size) and size > 0):
        raise InvalidInputError(f"d must be a positive finite size (d > 0), got {d!r}.")
    _require_distinct(f_vec, 0, 1, "the leaders' distance law divides by f₁ − f₀")
    lam = _follower_eigenvalues(eigenvalues, n, 0.0, "rigid formation")
    leaders = (0, 1)
    M0, followers = _two_leader_loop(f_vec, leaders, 0.0, lam)
    F, M, real, rounding = _realize(agents, M0)
    graph = graph_of(M, F, tol=tol)
    verification, _ = _verify_two_leaders(
        M, M0, graph, f_vec, leaders, 0.0, tol, real, "rigid", rounding
    )
    control = RigidControl(
        gain=F, closed_loop=M, agents=agents, formation=f_vec, size=size, leaders=leaders
    )
    eigen = np.concatenate([[0.0, 0.0], lam]).astype(np.complex128)
    return FormationDesign(
        problem="rigid",
        topology="two-rooted",
        agents=agents,
        formation=f_vec,
        gain=F,
        closed_loop=M,
        eigenvalues=eigen,
        eigenvectors=_two_leader_eigenvectors(f_vec, leaders, followers),
        block_sizes=(1,) * n,
        graph=graph,
        verification=verification,
        structure={"kind": "leaders", "leaders": leaders, "followers": followers},
        extras={
            "size": size,
            "leaders": leaders,
            "leader_distance": control.leader_distance,
            "control": control,
        },
    )


def rigid_vector_field(design: FormationDesign) -> Callable[[np.ndarray], np.ndarray]:
    """The right-hand side ``x ↦ A x + B u(x)`` of a rigid formation, for ODE solvers.

    Parameters
    ----------
    design : FormationDesign
        A result of :func:`rigid_formation`.

    Returns
    -------
    callable
        ``(n,) complex → (n,) complex``: ``M x + [r(x₀, x₁); 0]``.

    Raises
    ------
    InvalidInputError
        The design is not a rigid formation.
    """
    control = design.extras.get("control") if design.problem == "rigid" else None
    if not isinstance(control, RigidControl):
        raise InvalidInputError(
            f"rigid_vector_field needs a design from rigid_formation (problem 'rigid'), got "
            f"problem {design.problem!r}; a linear design's vector field is x ↦ M x."
        )
    return control.vector_field


def circular_motion(
    a: Any,
    b: Any,
    f: Any,
    rate: float,
    *,
    target: bool | None = None,
    eigenvalues: Any = None,
    tol: float = DEFAULT_TOL,
) -> FormationDesign:
    """Circular motion in formation ``f`` at angular rate ``b`` (Problem 3, Section VI.B).

    ``x → c·1 + c' f e^{jbt}``: eigenvalue 0 with eigenvector ``1``, ``jb`` with
    eigenvector ``f``, the others with ``Re < 0`` (Proposition 6);
    counter-clockwise for ``b > 0``.  Two leaders carry the two marginal modes
    (module docstring) and every other agent listens to both.

    With ``target=True`` a static target is appended as agent ``n``
    (``a = 0``, ``b = 1``, formation component 0) and made the root: it is the
    first leader (its row is zero, it never moves) and agent 0 the second
    (``ẋ₀ = jb (x₀ − x_target)``), so the agents circle around the target —
    the paper's Section VII example.

    Parameters
    ----------
    a, b : array_like
        The agents (1-D diagonal or 2-D full with ``B`` square invertible).
    f : (n,) array_like
        The formation (relative to the target when there is one).
    rate : float
        ``b``, real and nonzero.
    target : bool, optional
        Append a static target to encircle.
    eigenvalues : array_like, optional
        The followers' eigenvalues (all agents but the two leaders, in index
        order), or the full list starting with ``0, j·rate`` as in the paper.
        Default −1.
    tol : float

    Returns
    -------
    FormationDesign
        ``problem="circular"``; ``extras`` has ``rate``, ``leaders``,
        ``target_index`` (``n`` or None) and ``left_eigenvectors`` (the rows
        predicting the centre ``c = w₀ᵀx(0)`` and ``c' = w₁ᵀx(0)``);
        ``eigenvectors`` is ``[1, f, e_followers]`` for modest ``n``.

    Raises
    ------
    InvalidInputError
        ``rate`` zero, complex or non-finite; ``f₀ = f₁`` (no target) or
        ``f₀ = 0`` (with a target); wrong lengths; ``b = 0``.

    Notes
    -----
    O(n) time and memory for diagonal agents (sparse gain).
    """
    tol = _tolerance(tol)
    agents = as_agents(a, b)
    _square_inputs(agents, "circular motion")
    if isinstance(rate, complex) or np.iscomplexobj(rate):
        raise InvalidInputError(f"rate must be a real angular rate, got {rate!r}.")
    try:
        b_rate = float(rate)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"rate must be a real nonzero number, got {rate!r}.") from err
    if not (np.isfinite(b_rate) and b_rate != 0):
        raise InvalidInputError(
            f"rate must be a finite nonzero angular rate (b ≠ 0), got {rate!r}; with b = 0 "
            "there is no rotation (use formation())."
        )
    if target not in (None, False, True):
        raise InvalidInputError(f"target must be True, False or None, got {target!r}.")
    n = agents.n
    f_vec = _formation_vector(f, n)
    mu = 1j * b_rate
    if target:
        if agents.is_diagonal:
            assert agents.a is not None and agents.b is not None
            agents = Agents(a=np.append(agents.a, 0.0), b=np.append(agents.b, 1.0))
        else:
            assert agents.A is not None and agents.B is not None
            A = np.zeros((n + 1, n + 1), dtype=np.result_type(agents.A, float))
            A[:n, :n] = agents.A
            B = np.zeros((n + 1, n + 1), dtype=np.result_type(agents.B, float))
            B[:n, :n] = agents.B
            B[n, n] = 1.0
            agents = Agents(A=A, B=B)
        f_vec = np.append(f_vec, 0.0)
        if abs(f_vec[0]) <= ZERO_FORMATION * float(np.abs(f_vec).max()):
            raise InvalidInputError(
                "f[0] = 0, but agent 0 circles the target at f[0] and the others follow it: "
                "give agent 0 a nonzero formation position.",
                nodes=[0],
            )
        leaders = (n, 0)
        target_index: int | None = n
    else:
        if n < 2:
            raise InvalidInputError("circular motion needs at least two agents (the two leaders).")
        _require_distinct(f_vec, 0, 1, "the two leaders carry the modes 1 and f")
        leaders = (0, 1)
        target_index = None
    N = f_vec.size
    lam = _follower_eigenvalues(eigenvalues, N, mu, "circular motion")
    M0, followers = _two_leader_loop(f_vec, leaders, mu, lam)
    F, M, real, rounding = _realize(agents, M0)
    graph = graph_of(M, F, tol=tol)
    verification, left = _verify_two_leaders(
        M, M0, graph, f_vec, leaders, mu, tol, real, "circular", rounding
    )
    eigen = np.concatenate([[0.0, mu], lam]).astype(np.complex128)
    return FormationDesign(
        problem="circular",
        topology="target" if target else "two-leader",
        agents=agents,
        formation=f_vec,
        gain=F,
        closed_loop=M,
        eigenvalues=eigen,
        eigenvectors=_two_leader_eigenvectors(f_vec, leaders, followers),
        block_sizes=(1,) * N,
        graph=graph,
        verification=verification,
        structure={"kind": "leaders", "leaders": leaders, "followers": followers},
        extras={
            "rate": b_rate,
            "leaders": leaders,
            "target_index": target_index,
            "left_eigenvectors": left,
        },
    )
