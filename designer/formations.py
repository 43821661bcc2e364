"""Problem 1 of the paper, the scalable formation ``x(t) → c f`` (docs/theory.md §3, §4).

:func:`formation` builds one of the closed-form topologies of
:mod:`designer.closed_forms` (star, cycle, line or any tree: O(n), sparse) or a
``custom`` eigenstructure through :func:`designer.assign`.  Problems 2 and 3
(two leaders) are in :mod:`designer.two_leaders`.

Every design comes with a :class:`~designer.design.Verification` computed on
the returned numbers: the closed loop ``M = A + B F`` is recomputed from the
returned gain and checked — by its structure for the closed forms (pattern,
zero root row, known diagonal; a tree's loop is triangular in a topological
order so its spectrum *is* its diagonal; a cycle's ``D⁻¹ M D`` is circulant),
and by the assignment residual with an eigenvalue perturbation bound for
custom eigenstructures.  No dense eigen-solve is needed for structured designs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _linalg
from ._checks import as_block_sizes, as_matrix, as_tolerance, as_vector
from ._compat import historical
from ._linalg import (
    column_scales,
    divide_exactly,
    factor_eigenvectors,
    power_of_two_scale,
    safe_norm,
    solve,
)
from .agents import Agents, as_agents
from .assign import assign
from .closed_forms import TOPOLOGIES, closed_form
from .design import FormationDesign, Verification
from .errors import InvalidInputError
from .graph import DEFAULT_TOL, checked_graph
from .jordan import perturbation_bound as _perturbation_bound
from .jordan import times_jordan
from .small_closed_forms import small_closed_form
from .small_custom import small_custom
from .structural_checks import _finite_left, _formation_check, _relative, realize_checked

__all__ = ["formation", "TOPOLOGIES"]


def _formation_vector(f: Any, n: int) -> np.ndarray:
    vec = as_vector("f", f, length=n).astype(np.complex128)
    if not np.any(vec):
        raise InvalidInputError("f is the zero vector; give a nonzero formation configuration.")
    return vec


#: the shared tolerance parser (hierarchical imports it under this name)


# ---------------------------------------------------------------------------
# Problem 1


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
    # (lam is a private copy: astype copies)
    if sizes.size == n:
        lam[k0] = 0.0
    else:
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
    if sizes.size == V.shape[1]:  # blocks of size 1: every column is a candidate
        starts, C = np.arange(sizes.size), V
    else:
        starts = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.int64)
        C = V[:, starts]
    f_unit = divide_exactly(f, power_of_two_scale(f))
    f_unit = f_unit / safe_norm(f_unit)
    # every candidate column scaled by its own power of two (power_of_two_scale, column by
    # column: the largest magnitude brought into [1/2, 1), 2^1023 at most), then unit length;
    # the norms of columns of that size can neither overflow nor lose their largest entry
    peaks = np.abs(C).max(axis=0)
    usable = (peaks > 0) & np.isfinite(peaks)
    exponents = np.minimum(np.frexp(np.where(usable, peaks, 1.0))[1], 1023)
    scales = np.where(usable, np.ldexp(1.0, exponents), 1.0)
    Cs = np.empty(C.shape, dtype=np.complex128)
    Cs.real = C.real / scales
    Cs.imag = C.imag / scales
    norms = _column_norms(Cs)
    keep = norms > 0
    if keep.all():
        Cs, ks = Cs / norms, starts
    elif keep.any():
        Cs, ks = Cs[:, keep] / norms[keep], starts[keep]
    else:
        return -1
    gaps = _column_norms(Cs - f_unit[:, None] * (f_unit.conj() @ Cs)[None, :])
    parallel = np.flatnonzero(gaps <= math.sqrt(tol))
    if parallel.size == 0:
        return -1
    if parallel.size == 1:
        return int(ks[parallel[0]])
    # the smallest |λ| among them, the first on ties
    return int(ks[parallel[np.argmin(np.abs(lam[ks[parallel]]))]])


def _column_norms(X: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(X, axis=0)`` of a complex matrix, by numpy's own formula."""
    return np.sqrt(np.add.reduce((X.conj() * X).real, axis=0))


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
    small = small_custom(agents, f, k0, lam_in, V_in, sizes_in, tol)
    if small is not None:  # a clean design of a few diagonal agents, in one pass
        return small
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
    # assign has factored this very matrix (its columns scaled alike) and refused it when
    # ill-conditioned; small systems are solved by ?gesv anyway (_linalg.solve)
    factors = (
        None if n <= _linalg.SMALL_SOLVE_N and not result.projected else factor_eigenvectors(Vd)[0]
    )
    with np.errstate(over="ignore", invalid="ignore"):
        R = M @ Vd - times_jordan(Vd, lam, sizes)
        G = solve(Vd, R, factors)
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
    y = solve(Vd, e, factors, trans=True)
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
        graph=checked_graph(M, F, result.tolerance),  # result.graph without re-validation
        verification=verification,
        structure={"kind": "dense"},
        extras={"formation_column": k0, "eigenvalue_shift_bound": shift},
    )


@historical("a_or_A, b_or_B, f", agents="a_or_A, b_or_B", formation="f")
def formation(
    agents: Any,
    formation: Any,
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
    agents : Agents, (a, b) or (A, B)
        The agents: a pair of 1-D ``a``, ``b`` (diagonal agents) or 2-D ``A``,
        ``B``, a mapping with those keys, or an :class:`Agents` (see
        :func:`as_agents`).  The structured topologies need every agent
        actuated (``bᵢ ≠ 0``, or ``B`` square and invertible — Theorem 3);
        ``custom`` accepts ``m < n`` (Theorem 4).  The historical form
        ``formation(a, b, f, …)`` (also ``a_or_A=``, ``b_or_B=``, ``f=``) is
        still accepted.
    formation : (n,) array_like
        The formation ``f`` (complex: points of the plane).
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
    >>> agents = ([1.6, 4.7, 3.0, -0.7, -4.2], [0.2, 1.5, -0.5, -3.3, -3.7])
    >>> design = formation(agents, np.exp(2j * np.pi * np.arange(1, 6) / 5), topology="line")
    >>> design.verification.converges, design.graph.kind
    (True, 'line')
    """
    kind = None if topology == "custom" else closed_form(topology)
    tol = as_tolerance(tol)
    agents = as_agents(agents)
    f_vec = _formation_vector(formation, agents.n)
    if kind is None:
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
    small = small_closed_form(kind.name, agents, f_vec, eigenvalues, margin, parent, root, tol)
    if small is not None:  # a clean design of a few diagonal agents, on O(n) vectors
        return small
    loop = kind.build(f_vec, eigenvalues, margin, parent, root)
    # dense arrays for the checks of a small design, the sparse ones above (the same numbers)
    r = realize_checked(agents, loop.closed_loop)
    verification = kind.verify(r.M, r.M0, loop, tol, r.real, r.rounding)
    structure = kind.structure(loop)
    return FormationDesign(
        problem="scalable",
        topology=loop.kind,
        agents=agents,
        formation=f_vec,
        gain=r.gain,
        closed_loop=r.closed_loop,
        eigenvalues=loop.eigenvalues,
        eigenvectors=None,
        block_sizes=loop.block_sizes,
        graph=r.graph(tol),
        verification=verification,
        structure=structure,
        extras={},
    )
