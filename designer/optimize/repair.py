"""Certified convex repair: :func:`convex_repair` (docs/theory.md §5)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import scipy.sparse as sp

from .._checks import as_matrix
from .._compat import historical
from .._convex import (
    GainPattern,
    Infeasible,
    as_agents,
    as_pairs,
    check_time_limit,
    deletion_filter,
    inaccurate,
)
from .._linalg import safe_norm
from ..design import RepairResult, SolverStats, Verification
from ..errors import IllConditionedError, InfeasibleDesignError, InvalidInputError, SolverError
from ..graph import DEFAULT_TOL, graph_of, zero_threshold
from ..verification import problem1_verification, rounding_bound
from ._common import (
    _FILTER_BUDGET,
    _choice,
    _dense,
    _diagonal_if_possible,
    _disconnection_error,
    _formation,
    _input_inverse,
    _is_real,
    _moderate,
    _positive,
    _representable,
    _tolerance,
)
from .certificates import CERTIFICATE_NAMES, choose
from .dense import (
    _Certificate,
    _certificate_rate,
    _gershgorin_coordinates,
    _lyapunov_coordinates,
    _solve_certified,
)


@historical(
    "a_or_A, b_or_B, gain, formation, forbidden",
    agents="a_or_A, b_or_B",
    gain="gain",
    formation="formation",
    forbidden="forbidden",
)
def convex_repair(
    agents: Any,
    gain: Any,
    formation: Any,
    forbidden: Any,
    *,
    certificate: str = "auto",
    alpha: float = 0.5,
    allow_new_edges: bool = False,
    eigenvalues: Any = None,
    eigenvectors: Any = None,
    discs: str = "rows",
    max_recentre: int = 3,
    hops: int = 1,
    tol: float = DEFAULT_TOL,
    time_limit: float = 30.0,
) -> RepairResult:
    """Certified repair: the smallest gain change that removes forbidden edges (docs/theory.md §5).

    Minimise ``‖F̂ − F‖_F`` over the free entries of ``F̂`` (the original
    pattern and the diagonal, minus the forbidden entries; every off-diagonal
    entry with ``allow_new_edges``) subject to ``M̂ f = 0`` (exact: eliminated)
    and a certificate that ``M̂ = A + B F̂`` has, besides the formation's simple
    0, only eigenvalues with ``Re λ ≤ −alpha``:

    - ``"gershgorin"`` (SOCP, fast): with the nominal eigenvectors ``V``
      (first column ``f``), ``G' = (V⁻¹ M̂ V)[1:, 1:]`` satisfies
      ``Re G'_kk + Σ_{l≠k} |G'_kl| ≤ −alpha`` (row discs; ``discs="columns"``
      uses column sums, an equally valid certificate).
    - ``"lyapunov"`` (SDP, tighter, small n): with ``T = [f, Q]``,
      ``G = Qᴴ M̂ Q`` and ``P`` from the nominal design
      (``(G₀ + αI)ᴴ P + P (G₀ + αI) = −I``), ``Gᴴ P + P G ⪯ −2 alpha P``.
      When infeasible, ``P`` is re-centred on a penalised relaxation and the
      model re-solved, at most ``max_recentre`` times.

    Parameters
    ----------
    agents : Agents, (a, b) or (A, B)
        The agents (1-D ``a``, ``b`` or matrices ``A``, ``B``: a pair, a mapping
        or an :class:`Agents`).  The historical form ``convex_repair(a, b, gain,
        f, forbidden)`` is still accepted.
    gain : (m, n) array_like
        The nominal gain ``F``.
    formation : (n,) array_like
        ``f``.
    forbidden : iterable of (source, target)
        ``F̂[target, source]`` becomes an exact zero.
    certificate : {"auto", "sparse_gershgorin", "gershgorin", "lyapunov"}
        The certificate (``designer.optimize.certificates``); ``"auto"`` is
        the sparse scaled Gershgorin model above 30 scalar agents with a
        rooted nominal gain, ``"gershgorin"`` below.
    alpha : float
        Certified decay rate (> 0).
    allow_new_edges : bool
        Let the repair use entries the nominal gain did not have.
    eigenvalues, eigenvectors : optional
        The nominal eigenstructure (Gershgorin coordinates); default the
        eigenvectors of the nominal closed loop (``numpy.linalg.eig``).  The
        disc radii depend on the scaling of the columns, so pass the
        eigenvectors the gain was designed with when you have them.
    discs : {"rows", "columns"}
    max_recentre : int
    hops : int
        Sparse model only: how many hops around the rows that lose an edge
        become variables too (0: only the affected rows and their listeners).
    tol : float
    time_limit : float
        Seconds, passed to Clarabel for each solve.

    Returns
    -------
    RepairResult
        ``method="convex"``; the repaired gain (real when the data are real)
        with forbidden and off-pattern entries exact zeros; ``certificate``
        holds ``kind``, ``alpha``, ``certified_rate`` (recomputed exactly on
        the returned numbers), ``holds`` and either ``P``, ``basis`` (Lyapunov)
        or ``coordinates``, ``centers``, ``radii`` (Gershgorin);
        ``verification`` is an independent eigen-solve.

    Raises
    ------
    InvalidInputError
        Shapes, a forbidden self-loop, unknown certificate, ``alpha ≤ 0``.
    InfeasibleDesignError
        No certified repair (``status``; ``zero_edges``: a small set of
        forbidden edges that conflict, by deletion filtering; ``nodes`` when
        the forbidden edges disconnect nodes).
    IllConditionedError
        Gershgorin coordinates from ill-conditioned eigenvectors.
    SolverError
        Clarabel failed or an inaccurate answer failed the exact re-check.

    Notes
    -----
    Only the free entries are unknowns; the certificate map is built as one
    outer product per unknown, O(n² p) for ``p`` unknowns.  Gershgorin has
    ``(n−1)(n−2)`` small cones; the Lyapunov LMI is ``(n−1)×(n−1)`` when
    everything is real, ``2(n−1)`` otherwise — Clarabel needs seconds beyond
    n ≈ 40.  The re-centred Lyapunov model is rebuilt rather than
    parameterised: with ``P`` (or its map) as a cvxpy Parameter the DPP
    compile of this dense map took 16× longer than a fresh build (measured,
    n = 40), and re-centring happens at most ``max_recentre`` times.

    Examples
    --------
    >>> import numpy as np
    >>> from designer import assign, convex_repair
    >>> V = np.array([[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1],
    ...               [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]], float)
    >>> nominal = assign(np.zeros((5, 5)), np.eye(5), [0, -1, -2, -3, -4], V)
    >>> agents = (np.zeros(5), np.ones(5))
    >>> fixed = convex_repair(agents, nominal.gain, np.ones(5), [(3, 1)], certificate="lyapunov")
    >>> round(fixed.change, 2), float(fixed.gain[1, 3]), fixed.verification.converges
    (1.68, 0.0, True)
    """
    tol = _tolerance(tol)
    time_limit = check_time_limit(time_limit)
    certificate = _choice("certificate", certificate, CERTIFICATE_NAMES)
    discs = _choice("discs", discs, ("rows", "columns"))
    alpha_ = _positive("alpha", alpha)
    assert alpha_ is not None
    if isinstance(max_recentre, bool) or not isinstance(max_recentre, int) or max_recentre < 0:
        raise InvalidInputError(
            f"max_recentre must be a non-negative integer, got {max_recentre!r}."
        )
    if isinstance(hops, bool) or not isinstance(hops, int) or hops < 0:
        raise InvalidInputError(f"hops must be a non-negative integer, got {hops!r}.")
    agents = as_agents(agents)
    sparse_answer = _sparse_if_chosen(
        certificate, agents, gain, formation, forbidden, alpha_, hops, allow_new_edges, tol,
        time_limit,
    )  # fmt: skip
    if sparse_answer is not None:
        return sparse_answer
    if certificate == "auto":
        options: dict[str, Any] = {
            "alpha": alpha_, "allow_new_edges": allow_new_edges, "eigenvalues": eigenvalues,
            "eigenvectors": eigenvectors, "discs": discs, "max_recentre": max_recentre,
            "hops": hops, "tol": tol, "time_limit": time_limit,
        }  # fmt: skip
        try:
            return convex_repair(
                agents, gain, formation, forbidden, certificate="gershgorin", **options
            )
        except (IllConditionedError, SolverError) as err:
            if isinstance(err, SolverError) and err.details.get("status") != "solver_error":
                raise  # a limit the caller set stopped it: reported as it is
            if eigenvectors is not None:
                raise  # the caller's own coordinates: their error to see
            # a rooted sparse design's clustered spectrum has nearly dependent eigenvectors, on
            # which the eigen-coordinate model is ill-posed or Clarabel fails: the scaled discs
            # need no eigenvectors (said in the notes)
            try:
                result = convex_repair(
                    agents, gain, formation, forbidden, certificate="sparse_gershgorin",
                    **options,
                )  # fmt: skip
            except InvalidInputError:
                raise err from None
            note = (
                f"certificate auto: the eigen-coordinate model failed ({err}); the "
                "scaled-Gershgorin model certifies the repair instead (no eigenvectors needed)."
            )
            verification = replace(result.verification, notes=(*result.verification.notes, note))
            return replace(result, verification=verification)
    A, B = (np.asarray(x) for x in agents.dense())
    n, m = B.shape
    F = as_matrix("gain", _dense(gain), rows=m, cols=n)
    for what, X in (("A", A), ("B", B), ("the gain", F)):
        _moderate(what, X)
    f = _formation(formation, n)
    pairs = as_pairs("forbidden", forbidden, n)
    out_of_rows = [p for p in pairs if p[1] >= m]
    if out_of_rows:
        raise InvalidInputError(
            f"forbidden edge(s) {out_of_rows[:10]} have a target beyond the {m} gain rows.",
            edges=[list(p) for p in out_of_rows],
        )
    real_model = _is_real(A, B, F, f)
    if real_model:
        A, B, F, f_model = A.real, B.real, F.real, f.real.astype(np.complex128)
    else:
        f_model = f
    solve_b, miss_b = _input_inverse(B)
    with np.errstate(over="ignore"):
        Af = _representable(A @ f_model)
    if safe_norm(miss_b(Af)) > 1e-9 * max(1.0, safe_norm(Af)):
        raise InfeasibleDesignError(
            "A f is not in Im B: no gain gives M f = 0 for this formation with these inputs.",
            status="infeasible",
        )
    rhs = -solve_b(Af)
    M = A + B @ F

    nominal_free = np.abs(F) > zero_threshold(F, tol)
    base_free = np.ones((m, n), dtype=bool) if allow_new_edges else nominal_free.copy()
    base_free[np.arange(min(m, n)), np.arange(min(m, n))] = True

    def free_mask(removed: Sequence[tuple[int, int]]) -> np.ndarray:
        mask = base_free.copy()
        for s, t in removed:
            mask[t, s] = False
        return mask

    def closed_loop_mask(mask: np.ndarray) -> np.ndarray:
        return (np.abs(A) > 0) | ((np.abs(B) > 0).astype(np.int64) @ mask.astype(np.int64) > 0)

    free = free_mask(pairs)
    problem_error = _disconnection_error("forbidding these edges", n, closed_loop_mask(free), pairs)
    if problem_error is not None:
        raise problem_error

    # certificate coordinates from the nominal design
    if certificate == "gershgorin":
        if eigenvectors is None:
            if eigenvalues is not None:
                raise InvalidInputError("eigenvalues were given without eigenvectors: pass both.")
            _, V = np.linalg.eig(M)
        else:
            V = as_matrix("eigenvectors", eigenvectors, rows=n, cols=n)
        cert = _gershgorin_coordinates(V.astype(np.complex128), f_model)
    else:
        cert = _lyapunov_coordinates(M.astype(np.complex128), f_model, alpha_)

    def build(removed: Sequence[tuple[int, int]]) -> GainPattern:
        return GainPattern.build(free_mask(removed), f_model, rhs, complex_model=not real_model)

    try:
        pattern = build(pairs)
        x, cert, stats, solves, recentred = _solve_certified(
            pattern, cert, A, B, F, f_model, alpha_, discs, time_limit, max_recentre,
            reference=F,
        )  # fmt: skip
    except Infeasible as err:
        raise _repair_conflict(
            pairs, build, cert, A, B, F, f_model, alpha_, discs, time_limit, max_recentre,
            err.stats.status, certificate,
        ) from None  # fmt: skip

    F_hat = pattern.gain(x)
    for s_, t_ in pairs:
        F_hat[t_, s_] = 0.0
    M_hat = A + B @ F_hat
    rate, parts = _certificate_rate(cert, M_hat, discs)
    cert_dict = _certificate_dict(cert, alpha_, rate, parts, discs, recentred)
    notes = [f"convex repair ({certificate}, alpha = {alpha_:g}) of {len(pairs)} edge(s)"]
    notes += cert.data.get("notes", [])
    if not cert_dict["holds"]:
        notes.append(
            f"certificate proves rate {rate:.6g}, below alpha = {alpha_:g} (solver tolerance)"
        )
    verification, lam, vecs = problem1_verification(
        M_hat,
        f_model,
        is_real=real_model,
        tol=tol,
        notes=tuple(notes),
        rounding=rounding_bound(agents, A, B, F_hat, M_hat),
    )
    _accept_or_raise(stats, solves, verification, rate, alpha_, "convex repair")
    if inaccurate(stats):
        verification = replace(
            verification,
            notes=verification.notes
            + (
                f"Clarabel stopped with status {stats.status!r}: certified, "
                "maybe not the smallest change",
            ),
        )
    original = F.copy()
    return RepairResult(
        method="convex",
        gain=F_hat,
        original_gain=original,
        closed_loop=M_hat,
        eigenvalues=lam,
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        change=float(np.linalg.norm(F_hat - F)),
        forbidden=pairs,
        certificate=cert_dict,
        solver=stats,
        eigenvectors=vecs,
    )


def _sparse_if_chosen(
    certificate: str,
    agents: Any,
    gain: Any,
    formation: Any,
    forbidden: Any,
    alpha: float,
    hops: int,
    allow_new_edges: bool,
    tol: float,
    time_limit: float,
) -> RepairResult | None:
    """The sparse repair when the certificate (or ``"auto"``) picks it, else None.

    ``"auto"`` takes it for scalar agents above ``DENSE_MODEL_AGENTS`` whose
    nominal closed loop has a root (a zero row); otherwise the dense
    eigen-coordinate certificate.
    """
    n = agents.n
    diagonal = _diagonal_if_possible(agents)
    kind = choose(certificate, n, diagonal.is_diagonal)
    if not kind.sparse:
        return None
    if not diagonal.is_diagonal:
        raise InvalidInputError(
            "certificate 'sparse_gershgorin' needs agents with their own scalar inputs (a, b "
            "vectors, or diagonal A and B); use certificate='gershgorin' or 'lyapunov'."
        )
    from .sparse_repair import repair_sparse, zero_row_root

    F = sp.csr_array(gain) if sp.issparse(gain) else sp.csr_array(as_matrix("gain", gain))
    if F.shape != (n, n):
        raise InvalidInputError(f"the gain must be n×n = {n}×{n}, got shape {F.shape}.")
    if not np.all(np.isfinite(F.data)):
        raise InvalidInputError("the gain has non-finite entries.")
    f = _formation(formation, n)
    pairs = as_pairs("forbidden", forbidden, n)
    from ..verification import diagonal_closed_loop

    assert diagonal.a is not None and diagonal.b is not None
    M0 = diagonal_closed_loop(np.asarray(diagonal.a), np.asarray(diagonal.b), F)
    if certificate == "auto" and zero_row_root(M0) is None:
        return None  # no root: the dense certificate (small n) decides
    return repair_sparse(
        diagonal, F, f, pairs, alpha=alpha, hops=hops, allow_new_edges=allow_new_edges,
        tol=tol, time_limit=time_limit,
    )  # fmt: skip


def _certificate_dict(
    cert: _Certificate,
    alpha: float,
    rate: float,
    parts: dict[str, Any],
    discs: str,
    recentred: int,
) -> dict[str, Any]:
    out: dict[str, Any] = {
        "kind": cert.kind,
        "alpha": alpha,
        "certified_rate": rate,
        "holds": bool(rate >= alpha * (1 - 1e-6)),
    }
    if cert.kind == "gershgorin":
        out.update(
            coordinates=cert.data["coordinates"],
            centers=parts["centers"],
            radii=parts["radii"],
            discs=discs,
        )
    else:
        out.update(P=cert.data["P"], basis=cert.data["basis"], recentred=recentred)
    return out


def _accept_or_raise(
    stats: SolverStats,
    solves: Sequence[SolverStats],
    verification: Verification,
    rate: float,
    alpha: float,
    what: str,
) -> None:
    """The honest gate: a certified answer must pass the independent checks on its numbers.

    Problem 1 by the eigen-solve, and the certificate recomputed exactly must
    prove the requested rate (to a relative 1e-6).  An inaccurate or
    time-limited status is accepted only through this gate.
    """
    if verification.converges and rate >= alpha * (1 - 1e-6):
        return
    reason = "; ".join(verification.notes[-2:]) or "Problem 1 does not hold"
    raise SolverError(
        f"the {what} returned by Clarabel (status {stats.status!r}) fails the exact re-check "
        f"on the returned numbers (certified rate {rate:.3g} for alpha = {alpha:g}; {reason}). "
        "Try a smaller alpha, the other certificate or a longer time_limit.",
        status=stats.status,
        statuses=[s.status for s in solves],
    )


def _repair_conflict(
    pairs: tuple[tuple[int, int], ...],
    build: Any,
    cert: _Certificate,
    A: np.ndarray,
    B: np.ndarray,
    F: np.ndarray,
    f: np.ndarray,
    alpha: float,
    discs: str,
    time_limit: float,
    max_recentre: int,
    status: str,
    certificate: str,
) -> InfeasibleDesignError:
    """Name a small set of forbidden edges that make the certified repair infeasible."""

    unknown = False

    def feasible(subset: list[tuple[int, int]]) -> bool:
        nonlocal unknown
        try:
            pattern = build(subset)
            _solve_certified(
                pattern, cert, A, B, F, f, alpha, discs, time_limit, max_recentre,
                reference=F, objective="feasibility",
            )  # fmt: skip
        except (Infeasible, InfeasibleDesignError):
            return False
        except SolverError:
            # undecided: keep the constraint (the reported set stays infeasible)
            unknown = True
            return True
        return True

    # the nominal pattern alone is always feasible (a scaled nominal design certifies any
    # rate), so the filter starts from the full infeasible set
    found, minimal = deletion_filter(list(pairs), feasible, budget=_FILTER_BUDGET // 2)
    minimal = minimal and not unknown
    advice = (
        "try certificate='lyapunov' (less conservative), a smaller alpha or allow_new_edges=True"
        if certificate == "gershgorin"
        else "try a smaller alpha or allow_new_edges=True"
    )
    if found:
        message = (
            f"no {certificate}-certified repair with decay rate {alpha:g} removes the forbidden "
            f"edge(s) {found[:10]}"
            + ("" if minimal else " (this set may not be minimal)")
            + f"; {advice}."
        )
    else:
        # every subset failed: the pattern itself cannot be certified in these coordinates
        # (a converging nominal design diagonal in them would be feasible after scaling)
        message = (
            f"no {certificate}-certified gain with decay rate {alpha:g} exists on this pattern "
            "even without the forbidden edges: the certificate's coordinates admit no gain with "
            "this pattern (do the eigenvectors belong to this gain, and does it converge?); "
            f"{advice}."
        )
    return InfeasibleDesignError(
        message, status=status, zero_edges=[list(p) for p in found], minimal=bool(minimal)
    )
