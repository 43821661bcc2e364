"""Repairing a gain so that forbidden edges disappear (paper Section III.B; docs/theory.md §5).

The paper's method ("topology constrained eigenstructure assignment", inspired
by the constrained feedback of Andry, Shapiro & Chung 1983): the assigned
eigenstructure satisfies ``F V = ψ`` with ``ψ = B⁻¹ (V J − A V)``, i.e. row by
row ``Vᵀ F_iᵀ = ψ_iᵀ``.  To force ``F[i, j] = 0`` for every ``j`` in a set
``S_i``, delete those unknowns and the matching columns of ``Vᵀ`` and solve the
over-determined system in the least-squares sense,
``F̂_iᵀ = (V̂ᵀ)† ψ_iᵀ`` (eq. (Fi_hat)).  The other rows are untouched.

The repaired closed loop ``A + B F̂`` generally has a different
eigenstructure; whether Problem 1 still holds is *checked and reported*
(never raised): the paper's Example 2 succeeds, other cases fail.  The
certified alternative (an LMI / SOCP with a certificate) is
``method="convex"``, in :mod:`designer.optimize`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_block_sizes, as_matrix, as_vector
from ._compat import historical
from ._linalg import (
    column_scales,
    divide_exactly,
    factor_eigenvectors,
    power_of_two_scale,
    safe_norm,
)
from .agents import as_agents
from .assign import Assignment
from .design import Agents, FormationDesign, RepairResult
from .errors import IllConditionedError, InvalidInputError
from .graph import DEFAULT_TOL, graph_of
from .jordan import times_jordan
from .verification import problem1_verification, rounding_bound

__all__ = ["repair", "repair_rows", "problem1_verification", "rounding_bound"]

METHODS = ("pseudoinverse", "convex")


# -- inputs ---------------------------------------------------------------------------------


def _agents_matrices(agents: Agents) -> tuple[np.ndarray, np.ndarray]:
    A, B = agents.dense()
    return np.asarray(A), np.asarray(B)


def _dense(x: Any) -> np.ndarray:
    return np.asarray(x.toarray() if sp.issparse(x) else x)


def _require_finite(x: np.ndarray, what: str) -> None:
    """Refuse (rather than return) a step that overflowed double precision."""
    bad = ~np.isfinite(x)
    if not np.any(bad):
        return
    rows = np.flatnonzero(np.any(bad, axis=1) if bad.ndim == 2 else bad).tolist()
    raise InvalidInputError(
        f"{what} overflows double precision in row(s) {rows[:20]}: some |aᵢ| is too large or "
        "some |bᵢ| too small next to the eigenvalues and eigenvectors (the gain would hold "
        "inf/NaN); rescale the states or time, e.g. divide A and the eigenvalues by a common "
        "factor, or scale B up.",
        rows=rows[:100],
    )


def _change(F_hat: np.ndarray, F: np.ndarray) -> float:
    """``‖F̂ − F‖_F`` without overflow: both scaled exactly by one power of two first."""
    s = max(power_of_two_scale(F_hat), power_of_two_scale(F))
    unit = safe_norm(divide_exactly(F_hat, s) - divide_exactly(F, s))
    with np.errstate(over="ignore"):
        change = s * unit
    if not np.isfinite(change):
        raise InvalidInputError(
            f"the change ‖F̂ − F‖ of the repair ({unit:.3g} × {s:.3g}) overflows double "
            "precision: the gains are near the largest float; scale B up (or the states) so "
            "that the gains are smaller."
        )
    return change


def _forbidden_pairs(forbidden: Any, m: int, n: int) -> tuple[tuple[int, int], ...]:
    """Validate ``(source, target)`` pairs: ``F[target, source]`` must become zero."""
    try:
        items = list(forbidden)
    except TypeError as err:
        raise InvalidInputError(
            "forbidden must be a list of (source, target) pairs, e.g. [(3, 1)] to stop "
            f"agent 1 from using agent 3's state; got {forbidden!r}."
        ) from err
    pairs: list[tuple[int, int]] = []
    bad_shape: list[Any] = []
    for item in items:
        try:
            src, tgt = item
            if isinstance(src, bool) or isinstance(tgt, bool) or src != int(src) or tgt != int(tgt):
                raise ValueError
            pairs.append((int(src), int(tgt)))
        except (TypeError, ValueError):
            bad_shape.append(item)
    if bad_shape:
        raise InvalidInputError(
            f"forbidden edges must be (source, target) pairs of integers, got {bad_shape[:5]!r}.",
            edges=[repr(b) for b in bad_shape[:20]],
        )
    out_of_range = [(s, t) for s, t in pairs if not (0 <= s < n and 0 <= t < m)]
    if out_of_range:
        raise InvalidInputError(
            f"forbidden edge(s) {out_of_range[:10]} out of range: a source must be a state "
            f"index in 0..{n - 1} and a target an input (gain row) index in 0..{m - 1}.",
            edges=[list(p) for p in out_of_range],
        )
    diagonal = [(s, t) for s, t in pairs if s == t]
    if diagonal:
        raise InvalidInputError(
            f"forbidden edge(s) {diagonal[:10]} are on the diagonal: an agent always uses its "
            "own state, only edges between two different agents can be forbidden.",
            edges=[list(p) for p in diagonal],
        )
    return tuple(sorted(set(pairs), key=lambda p: (p[1], p[0])))


def _eigenstructure_of(
    design: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None,
    n: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(λ, V, block sizes)``: given explicitly, carried by the design, or recomputed."""
    is_design = isinstance(design, Assignment | FormationDesign)
    if eigenvectors is None and is_design and design.eigenvectors is not None:
        eigenvectors = design.eigenvectors
        eigenvalues = design.eigenvalues if eigenvalues is None else eigenvalues
        block_sizes = design.block_sizes if block_sizes is None else block_sizes
    if eigenvectors is None:
        if eigenvalues is not None:
            raise InvalidInputError(
                "eigenvalues were given without eigenvectors: pass both (the eigenstructure "
                "V, J that the gain assigns)."
            )
        if not is_design:
            raise InvalidInputError(
                "a raw gain needs its eigenstructure: pass eigenvalues= and eigenvectors= "
                "(and block_sizes= for Jordan chains), or pass the Assignment / FormationDesign."
            )
        # a structured design carries no V: use its closed loop's own eigenvectors
        lam, V = np.linalg.eig(_dense(design.closed_loop))
        try:
            factor_eigenvectors(V)
        except IllConditionedError as err:
            raise IllConditionedError(
                "the design carries no eigenvector matrix and its closed loop is not "
                f"(numerically) diagonalizable (cond ≈ {err.condition:.3g}), e.g. the Jordan "
                "block of a line topology; pass eigenvalues=, eigenvectors= and block_sizes=.",
                condition=err.condition,
            ) from err
        return lam.astype(np.complex128), V.astype(np.complex128), np.ones(n, np.int64)
    V = as_matrix("eigenvectors", eigenvectors).astype(np.complex128)
    if V.shape != (n, n):
        raise InvalidInputError(
            f"eigenvectors must be n×n with n = {n} (the gain's columns), got shape {V.shape}."
        )
    if eigenvalues is None:
        raise InvalidInputError("eigenvectors were given without eigenvalues: pass both.")
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    sizes = as_block_sizes(block_sizes, n)
    # ψ and the repair mean nothing for a singular V; its columns are scaled first (one
    # power of two per Jordan block), as in assign: a formation column of size 1e-300
    # next to unit vectors does not make V singular
    factor_eigenvectors(V * column_scales(V, sizes)[np.newaxis, :])
    return lam, V, sizes


def _formation_of(design: Any, formation: Any, lam: np.ndarray, V: np.ndarray) -> np.ndarray | None:
    """The formation ``f``: given, carried by the design, or the eigenvector of λ = 0."""
    n = V.shape[0]
    if formation is not None:
        return as_vector("formation", formation, length=n).astype(np.complex128)
    if isinstance(design, FormationDesign):
        return np.asarray(design.formation, dtype=np.complex128)
    zero = np.flatnonzero(np.abs(lam) <= 1e-12)
    if zero.size == 1:
        return V[:, int(zero[0])].copy()
    return None


# -- the paper's least-squares rows ---------------------------------------------------------


def repair_rows(
    gain: np.ndarray,
    eigenvectors: np.ndarray,
    psi: np.ndarray,
    forbidden: Iterable[tuple[int, int]],
) -> np.ndarray:
    """The paper's row-wise repair: ``F̂_iᵀ = (V̂ᵀ)† ψ_iᵀ`` with the forbidden unknowns deleted.

    Parameters
    ----------
    gain : (m, n) ndarray
        The original gain ``F`` (rows without forbidden entries are copied).
    eigenvectors : (n, n) ndarray
        ``V``, the eigenstructure the gain assigns.
    psi : (m, n) ndarray
        ``ψ = B⁻¹ (V J − A V)`` (equal to ``F V`` when ``F`` assigns ``V``).
    forbidden : iterable of (source, target)
        ``F[target, source]`` is set to an exact zero.

    Returns
    -------
    (m, n) ndarray
        ``F̂``: complex unless the caller casts it.

    Notes
    -----
    One least-squares solve of size ``n × (n − |S_i|)`` per repaired row:
    O(r n³) for ``r`` repaired rows (paper eq. (Fi_hat), footnote: several
    constraints per row).
    """
    F = np.array(gain, dtype=np.complex128)
    n = F.shape[1]
    by_row: dict[int, list[int]] = {}
    for source, target in forbidden:
        by_row.setdefault(int(target), []).append(int(source))
    for row, columns in sorted(by_row.items()):
        keep = np.setdiff1d(np.arange(n), np.asarray(columns))
        # Vᵀ F_iᵀ = ψ_iᵀ with the unknowns F[i, S_i] deleted: columns S_i of Vᵀ are rows of V
        reduced = eigenvectors[keep, :].T
        solution = np.linalg.lstsq(reduced, psi[row], rcond=None)[0]
        F[row] = 0.0
        F[row, keep] = solution
    return F


# -- the public function --------------------------------------------------------------------


@historical(
    "A, B, design_or_gain, forbidden",
    agents="A, B",
    gain="design_or_gain",
    forbidden="forbidden",
)
def repair(
    agents: Any,
    gain: Any,
    forbidden: Iterable[Sequence[int]],
    *,
    method: str = "pseudoinverse",
    eigenvalues: Any = None,
    eigenvectors: Any = None,
    block_sizes: Sequence[int] | None = None,
    formation: Any = None,
    tol: float = DEFAULT_TOL,
    **options: Any,
) -> RepairResult:
    """Remove forbidden edges from a formation gain (paper Section III.B; docs/theory.md §5).

    Parameters
    ----------
    agents : Agents, (a, b), (A, B) or None
        The agents: 1-D ``a``, ``b`` (``ẋᵢ = aᵢxᵢ + bᵢuᵢ``) or matrices
        ``A`` (n×n), ``B`` (n×m), as a pair, a mapping or an :class:`Agents`.
        ``None``: take them from a :class:`FormationDesign`.  The historical
        form ``repair(A, B, design_or_gain, forbidden, …)`` (``A = B = None``
        for a design's own agents) is still accepted.
    gain : FormationDesign, Assignment or (m, n) array_like
        The gain to repair.  A design or an assignment carries the
        eigenstructure ``V, J`` it assigned; a raw gain needs
        ``eigenvalues=`` and ``eigenvectors=``.  A structured design without
        ``V`` (star, tree, …) uses its closed loop's eigenvectors (dense ``eig``).
    forbidden : iterable of (source, target)
        Edges ``source → target`` that must disappear: ``F[target, source]``
        becomes an exact zero.  Any number, several per row.
    method : {"pseudoinverse", "convex"}
        ``"pseudoinverse"`` is the paper's least-squares repair;
        ``"convex"`` the certified repair of :func:`designer.optimize.convex_repair`
        (``options`` are passed to it; a design made with the sparse certificate
        is repaired with it unless ``certificate=`` says otherwise).
    eigenvalues, eigenvectors, block_sizes : optional
        The assigned eigenstructure, overriding the one the design carries.
    formation : (n,) array_like, optional
        ``f`` for the Problem 1 check; default the design's, else the
        eigenvector of the eigenvalue 0.
    tol : float
        Relative tolerance for zeros and for the Problem 1 check.

    Returns
    -------
    RepairResult
        The repaired gain (forbidden entries exact zeros), its closed loop,
        the recomputed eigenvalues and eigenvectors, the graph, the change
        ``‖F̂ − F‖_F`` and ``verification.converges`` — whether Problem 1
        still holds.  When it does not, ``verification.notes`` says why; the
        paper's method carries no guarantee and this function does not raise
        for it.

    Raises
    ------
    InvalidInputError
        A rigid (Problem 2) or circular (Problem 3) design: only Problem 1
        designs are repaired (both methods); unknown ``method``; a forbidden
        edge out of range or on the diagonal;
        a raw gain without its eigenstructure; shapes that do not match;
        ``V J − A V``, ``ψ``, ``F̂``, ``A + B F̂`` or ``‖F̂ − F‖`` beyond double
        precision (a huge ``a`` or a tiny ``b``; the rows are named).

    Notes
    -----
    ``ψ = B⁻¹(V J − A V)`` (``B⁺`` for ``m < n``), then one least-squares
    solve per repaired row and a dense eigen-decomposition of the repaired
    closed loop: O(n³ + r n³) for ``r`` repaired rows — small and medium
    ``n`` only.  ``converges`` is judged for the exact ``A + B F̂`` of the
    returned gain: the rounding of the computed loop (:func:`rounding_bound`)
    must leave ``M f = 0`` within ``tol`` and move no eigenvalue by half the
    margin (Bauer–Fike), else a note says so.  With a non-diagonal ``A`` the
    forbidden entries are those of the gain (what agent ``target`` must
    receive, docs/theory.md §1); physical coupling in ``A`` stays in the closed loop.

    Examples
    --------
    The paper's Example 2: consensus of five integrators, entry (2, 4) forbidden
    (0-based: agent 1 must not use agent 3).

    >>> import numpy as np
    >>> from designer import assign, repair
    >>> V = np.array([[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1],
    ...               [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]], float)
    >>> design = assign(np.zeros((5, 5)), np.eye(5), [0, -1, -2, -3, -4], V)
    >>> fixed = repair((np.zeros(5), np.ones(5)), design, [(3, 1)])
    >>> np.round(fixed.gain[1], 4).tolist()
    [1.8571, -1.4286, 0.8571, 0.0, -1.2857]
    >>> fixed.verification.converges
    True
    """
    design_or_gain = gain
    if isinstance(agents, tuple) and all(x is None for x in agents):
        agents = None  # repair(None, None, design, forbidden): the design's own agents
    if method not in METHODS:
        raise InvalidInputError(
            f"unknown repair method {method!r}; use one of {', '.join(METHODS)}.",
            method=str(method),
        )
    if isinstance(design_or_gain, FormationDesign) and design_or_gain.problem != "scalable":
        which = {"rigid": "Problem 2, rigid", "circular": "Problem 3, circular"}.get(
            design_or_gain.problem, str(design_or_gain.problem)
        )
        raise InvalidInputError(
            f"repair supports Problem 1 (scalable) designs only; this is a {which} formation, "
            "whose convergence conditions are different (rigid: M 1 = 0, M f = 0 and two "
            "roots; circular: M 1 = 0, M f = jb f), so neither the pseudo-inverse repair's "
            "check nor the convex certificate applies. To avoid an edge, design the formation "
            "again with eigenvectors whose coefficient for that edge is zero (docs/theory.md §6, "
            "designer.edge_coefficients), and check the new design's verification.",
            problem=str(design_or_gain.problem),
        )
    if agents is None:
        if not isinstance(design_or_gain, FormationDesign):
            raise InvalidInputError(
                "A and B are needed (agents=(a, b) or (A, B)) unless the gain comes as a "
                "FormationDesign (which carries its agents)."
            )
        agents = design_or_gain.agents
    else:
        agents = as_agents(agents)
    raw = design_or_gain.gain if isinstance(design_or_gain, Assignment | FormationDesign) else None
    if method == "convex" and sp.issparse(raw if raw is not None else design_or_gain):
        # a large sparse design: the convex repair reads it sparse (no dense copy)
        gain = sp.csr_array(raw if raw is not None else design_or_gain)
    elif raw is not None:
        gain = _dense(raw)
    else:
        gain = as_matrix("gain", _dense(design_or_gain))
    n = agents.n
    m = n if agents.is_diagonal else int(np.asarray(agents.B).shape[1])
    if gain.shape != (m, n):
        raise InvalidInputError(
            f"the gain must be m×n = {m}×{n} for these agents, got shape {gain.shape}."
        )
    pairs = _forbidden_pairs(forbidden, m, n)

    if method == "convex":
        from .optimize import convex_repair

        # a design made with the sparse certificate is repaired with it (its optimum's
        # clustered spectrum has nearly dependent eigenvectors: no eigen-coordinates)
        made_with = (getattr(design_or_gain, "extras", None) or {}).get("certificate") or {}
        if isinstance(made_with, dict) and made_with.get("kind") == "sparse_gershgorin":
            options.setdefault("certificate", "sparse_gershgorin")
        # the nominal eigenstructure when one is known (Gershgorin coordinates), else
        # convex_repair's own default (the nominal closed loop's eigenvectors)
        carried = isinstance(design_or_gain, Assignment | FormationDesign) and (
            design_or_gain.eigenvectors is not None
        )
        structure = None
        if eigenvectors is not None or carried:
            try:
                structure = _eigenstructure_of(
                    design_or_gain, eigenvalues, eigenvectors, block_sizes, n
                )
            except IllConditionedError:
                if eigenvectors is not None:
                    raise
                # a carried V that is numerically dependent (a clustered optimum): only the
                # dense eigen-coordinate certificate would use it, and it reports its own
        if structure is not None:
            lam_c, V_c, _ = structure
            options.setdefault("eigenvalues", lam_c)
            options.setdefault("eigenvectors", V_c)
            f_c = _formation_of(design_or_gain, formation, lam_c, V_c)
        else:
            f_c = (
                _formation_of(design_or_gain, formation, np.zeros(0), np.zeros((n, 0)))
                if formation is not None or isinstance(design_or_gain, FormationDesign)
                else None
            )
        options.setdefault("tol", tol)
        return convex_repair(agents, gain, f_c, list(pairs), **options)  # type: ignore[no-any-return]

    A_, B_ = _agents_matrices(agents)
    lam, V, sizes = _eigenstructure_of(design_or_gain, eigenvalues, eigenvectors, block_sizes, n)
    f = _formation_of(design_or_gain, formation, lam, V)
    if options:
        raise InvalidInputError(
            f"unexpected option(s) {sorted(options)} for method='pseudoinverse' "
            "(options are for method='convex')."
        )

    # ψ = B⁻¹ (V J − A V): what F V must equal (paper Section III.B); every step is
    # checked for overflow (a huge a or a tiny b), which would leave inf/NaN in the gain
    with np.errstate(over="ignore", invalid="ignore"):
        target = times_jordan(V, lam, sizes) - A_ @ V
    _require_finite(target, "V J − A V (A times the eigenvectors)")
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if agents.is_diagonal:
            psi = target / np.asarray(agents.b)[:, None]
        elif m == n:
            psi = np.linalg.solve(B_, target)
        else:
            psi = np.linalg.lstsq(B_, target, rcond=None)[0]
    _require_finite(psi, "ψ = B⁻¹ (V J − A V)")
    with np.errstate(over="ignore", invalid="ignore"):
        F_hat = repair_rows(gain, V, psi, pairs)
    _require_finite(F_hat, "the repaired gain F̂")

    real_data = not (np.iscomplexobj(A_) or np.iscomplexobj(B_) or np.iscomplexobj(gain))
    is_real = False
    if real_data:
        imag = float(np.abs(F_hat.imag).max()) if F_hat.size else 0.0
        if imag <= np.sqrt(np.finfo(float).eps) * max(1.0, float(np.abs(F_hat).max())):
            F_hat = np.ascontiguousarray(F_hat.real)
            is_real = True
    for source, target in pairs:
        F_hat[target, source] = 0.0  # exact zeros (already, by construction)

    change = _change(F_hat, gain)
    with np.errstate(over="ignore", invalid="ignore"):
        M_hat = A_ + B_ @ F_hat
    _require_finite(M_hat, "the repaired closed loop A + B F̂")
    notes = (
        f"paper's pseudo-inverse repair of {len(pairs)} entr{'y' if len(pairs) == 1 else 'ies'}",
    )
    # the verdict must hold for the exact A + B F̂ of the returned gain, not only for its
    # rounded image M̂ (a large |a| cancelled by b F̂ leaves rounding above the eigenvalues)
    verification, new_lam, new_vecs = problem1_verification(
        M_hat,
        f,
        is_real=is_real,
        tol=tol,
        notes=notes,
        rounding=rounding_bound(agents, A_, B_, F_hat, M_hat),
    )
    original = gain.real.copy() if not np.iscomplexobj(gain) else gain.copy()
    return RepairResult(
        method="pseudoinverse",
        gain=F_hat,
        original_gain=original,
        closed_loop=M_hat,
        eigenvalues=new_lam,
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        change=change,
        forbidden=pairs,
        eigenvectors=new_vecs,
    )
