""":func:`design_topology` with the diagonal-Lyapunov certificate (docs/theory.md §5, §6).

The spanning-tree start (docs/theory.md §4), then rounds of the bilinear
alternation of :mod:`.lyapunov_diagonal` (P step, gain step), each round's rate
certified on its returned numbers; the best certified round is returned, or the
start (``improved: False``, the reason in the notes) when none is.  The
verification is recomputed on the returned gain: ``M f = 0`` with its rounding,
the root's row, ``P`` re-checked by :func:`.lyapunov_diagonal.lyapunov_rate`
(``eigvalsh`` with rounding margins), and an independent eigen-check (dense
up to ``DENSE_EIGVALS_AGENTS`` agents, shift-invert Arnoldi above).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._linalg import divide_exactly, power_of_two_scale, safe_norm
from ..design import Agents, FormationDesign, SolverStats, Verification
from ..graph import graph_of
from ..verification import (
    DENSE_CHECK_AGENTS,
    SPARSE_EIGS_AGENTS,
    arnoldi_contradicts,
    diagonal_closed_loop,
    problem1_verification,
    rightmost_eigenvalues,
    sparse_rounding_bound,
)
from .lyapunov_diagonal import (
    LyapunovState,
    lyapunov_rate,
    pair_structure,
    solve_gain_step,
    solve_p_step,
)
from .sparse_design import gain_of_entries, sparse_start

__all__ = ["design_lyapunov_diagonal", "lyapunov_verification", "DENSE_EIGVALS_AGENTS"]

#: up to this many agents the independent eigen-check is a dense eigvals of the followers' block
DENSE_EIGVALS_AGENTS = 2000


def _fro(F: sp.csr_array) -> float:
    return float(spla.norm(F)) if F.nnz else 0.0


def _links(F: sp.csr_array) -> int:
    n = F.shape[0]
    return int(np.count_nonzero(F.indices != np.repeat(np.arange(n), np.diff(F.indptr))))


def lyapunov_verification(
    a: np.ndarray,
    b: np.ndarray,
    F: sp.csr_array,
    formation: np.ndarray,
    state: LyapunovState,
    alpha: float,
    *,
    is_real: bool,
    tol: float,
    notes: tuple[str, ...] = (),
) -> tuple[Verification, sp.csr_array, float, np.ndarray | None]:
    """Problem 1 on ``M = diag(a) + diag(b) F`` proved by ``P = diag(p)`` on the returned numbers.

    ``converges``: ``M f = 0`` to ``tol`` (with the spread of ``M``'s rounding),
    the root's row without off-diagonal entries, and a positive rate from
    :func:`lyapunov_rate`; the eigenvalues found independently — a dense
    ``eigvals`` of the followers' block up to :data:`DENSE_EIGVALS_AGENTS` agents,
    shift-invert Arnoldi up to ``SPARSE_EIGS_AGENTS`` — must lie left of ``−rate``.  Returns
    ``(verification, M, certified rate, eigenvalues found or None)``;
    ``method="certificate"``.
    """
    F = sp.csr_array(F)
    M = diagonal_closed_loop(a, b, F)
    n = M.shape[0]
    E = sparse_rounding_bound(b, F, M)
    f = np.asarray(formation, dtype=np.complex128)
    s_M = power_of_two_scale(M.data) if M.nnz else 1.0
    f_unit = divide_exactly(f, power_of_two_scale(f))
    M_unit = sp.csr_array(M / s_M)
    denominator = max(safe_norm(M_unit.data) * safe_norm(f_unit), 1e-300)
    formation_residual = safe_norm(M_unit @ f_unit) / denominator
    spread = safe_norm(sp.csr_array(E / s_M) @ np.abs(f_unit)) / denominator
    rate = lyapunov_rate(M, state.root, state.p, E, alpha=alpha)
    messages = list(notes)
    holds_formation = formation_residual + spread <= tol
    if not holds_formation:
        messages.append(
            f"‖M f‖/(‖M‖‖f‖) = {formation_residual:.3g} (+{spread:.1e} rounding) > {tol:.0e}: "
            "f is not an eigenvector for eigenvalue 0."
        )
    if not rate > 0:
        messages.append(
            f"the diagonal Lyapunov P proves no decay on the returned numbers (rate {rate:.3g} "
            "after rounding bounds): convergence is not certified."
        )
    lam: np.ndarray | None = None
    contradicted = False
    if DENSE_CHECK_AGENTS < n <= DENSE_EIGVALS_AGENTS:
        # the optimum puts many eigenvalues on Re λ = −alpha: shift-invert Arnoldi at 0
        # converges slowly there (measured: 30 s without convergence at n = 1000), a dense
        # eigvals of the followers' block takes about a second
        keep = np.flatnonzero(np.arange(n) != state.root)
        lam = np.linalg.eigvals(M[keep][:, keep].toarray())
        lam = lam[np.argsort(-lam.real)]
    elif DENSE_EIGVALS_AGENTS < n <= SPARSE_EIGS_AGENTS:
        lam = rightmost_eigenvalues(M, state.root)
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


def design_lyapunov_diagonal(
    agents: Agents,
    formation: np.ndarray,
    f_model: np.ndarray,
    sources: np.ndarray,
    targets: np.ndarray,
    parent: np.ndarray,
    root: int,
    start_eigenvalues: np.ndarray,
    start_loop: Any,
    *,
    alpha: float,
    objective: str,
    max_gain: float | None,
    rounds: int,
    tol: float,
    time_limit: float,
) -> FormationDesign:
    """The diagonal-Lyapunov design (see :func:`designer.optimize.design_topology`)."""
    n = formation.size
    start = sparse_start(agents, formation, f_model, sources, targets, root, start_loop)
    real, a, b, f_check, F0 = start.real, start.a, start.b, start.f_check, start.F0
    entries = start.entries
    pairs = pair_structure(entries, root)
    start_norm = _fro(F0)
    budget = max_gain if max_gain is not None else start_norm
    M0 = diagonal_closed_loop(a, b, F0)
    uniform = LyapunovState(root, np.ones(n), "uniform")
    state, p_stats = solve_p_step(M0, pairs, entries, uniform, alpha, time_limit=time_limit)
    start_rate = lyapunov_rate(M0, root, state.p, sparse_rounding_bound(b, F0, M0), alpha=alpha)
    notes: list[str] = [
        f"designed on {sources.size} allowed edge(s) from a spanning tree rooted at {root} "
        f"(lyapunov_diagonal, objective {objective})"
    ]
    solves: list[SolverStats] = [p_stats]
    history: list[dict[str, Any]] = []
    best: tuple[float, sp.csr_array, LyapunovState, float, SolverStats] | None = None
    stopped: SolverStats | None = None
    fixed = abs(a[root] / b[root]) ** 2
    for round_ in range(rounds):
        x, stats = solve_gain_step(
            entries, pairs, a, b, state, alpha, objective=objective, fixed_norm2=fixed,
            max_gain=budget, time_limit=time_limit,
        )  # fmt: skip
        solves.append(stats)
        if x is None:
            stopped = stats
            history.append({"round": round_ + 1, "status": stats.status, "P": state.how})
            break
        F_x = gain_of_entries(entries, x, a, b, root, real)
        M_x = diagonal_closed_loop(a, b, F_x)
        rate = lyapunov_rate(M_x, root, state.p, sparse_rounding_bound(b, F_x, M_x), alpha=alpha)
        gain_norm = _fro(F_x)
        history.append(
            {
                "round": round_ + 1,
                "status": stats.status,
                "P": state.how,
                "certified_rate": rate,
                "gain_norm": gain_norm,
                "links": _links(F_x),
            }
        )
        ok = rate >= alpha * (1 - 1e-6) if objective != "margin" else rate > 0
        score = gain_norm if objective != "margin" else -rate
        if ok and (best is None or score < best[0]):
            best = (score, F_x, state, rate, stats)
        if round_ + 1 < rounds:
            state, p_stats = solve_p_step(M_x, pairs, entries, state, alpha, time_limit=time_limit)
            solves.append(p_stats)

    improved = False
    verification = None
    chosen = state
    if best is not None:
        _, F_hat, chosen, rate, stats_final = best
        verification, M_hat, rate, lam = lyapunov_verification(
            a, b, F_hat, f_check, chosen, alpha, is_real=real, tol=tol, notes=tuple(notes)
        )
        improved = verification.converges
        if not improved:
            notes.append(
                "the optimised gain failed the check on its returned numbers; returning the "
                "spanning-tree start (improved: False)"
            )
    else:
        why = (
            f"Clarabel stopped with status {stopped.status!r}"
            if stopped is not None
            else "no round certified the rate"
        )
        notes.append(
            f"{why}: the model gave no usable answer, so the certified spanning-tree start is "
            "returned (improved: False)"
        )
    if not improved:
        F_hat = F0
        chosen, _ = solve_p_step(M0, pairs, entries, uniform, alpha, time_limit=time_limit)
        stats_final = solves[-1]
        verification, M_hat, rate, lam = lyapunov_verification(
            a, b, F0, f_check, chosen, alpha, is_real=real, tol=tol, notes=tuple(notes)
        )
    assert verification is not None
    eigenvalues: np.ndarray = lam if lam is not None else np.zeros(0, np.complex128)
    eigenvectors = None
    structure: dict[str, Any] = {"kind": "sparse", "root": int(root)}
    found: float | None = None if lam is None or lam.size == 0 else float(-lam.real.max())
    if n <= DENSE_CHECK_AGENTS:
        # an independent dense eigen-solve: the certificate is the proof, the eigenvalues
        # must agree with it
        dense_check, eigenvalues, eigenvectors = problem1_verification(
            M_hat.toarray(), f_check, is_real=real, tol=tol
        )
        found = dense_check.margin
        agree = dense_check.margin >= rate * (1 - 1e-4) or not verification.converges
        note = f"dense eigen-solve: margin {dense_check.margin:.6g}" + (
            "" if agree else f", right of the certified {rate:.6g}: not certified"
        )
        verification = replace(
            verification,
            converges=bool(verification.converges and dense_check.converges and agree),
            left_eigenvector=dense_check.left_eigenvector if verification.converges else None,
            notes=verification.notes + (note,),
        )
        structure = {"kind": "dense"}
    certificate = {
        "kind": "lyapunov_diagonal",
        "alpha": alpha,
        "certified_rate": rate,
        "holds": bool(rate >= alpha * (1 - 1e-6)),
        "root": int(root),
        "P": chosen.p,
        "P_from": chosen.how,
        "rounds": history,
        "eigen_check": found,
    }
    small = n <= DENSE_CHECK_AGENTS
    return FormationDesign(
        problem="scalable",
        topology="designed",
        agents=agents,
        formation=formation,
        gain=F_hat.toarray() if small else F_hat,
        closed_loop=M_hat.toarray() if small else M_hat,
        eigenvalues=eigenvalues,
        eigenvectors=eigenvectors,
        block_sizes=(1,) * (eigenvalues.size if eigenvectors is not None else 0),
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        structure=structure,
        extras={
            "solver": stats_final,
            "solves": tuple(solves),
            "certificate": certificate,
            "start": {
                "parent": parent,
                "root": int(root),
                "eigenvalues": start_eigenvalues,
                "gain_norm": start_norm,
                "certified_rate": start_rate,
            },
            "objective": objective,
            "gain_norm": _fro(F_hat),
            "allowed_edges": int(sources.size),
            "links": _links(F_hat),
            "improved": bool(improved),
            "time_limit": time_limit,
        },
    )
