"""Custom eigenstructures on a team's stacked system, Theorem 2 block by block, Problems 2–3.

docs/theory.md §2, §4, §12.  A caller-given eigenstructure ``(λ, V)`` of the
stacked ``M`` goes through :func:`designer.assign` on ``A = blkdiag(Aᵢ)``,
``B = blkdiag(Bᵢ)``; Problem 1 needs the eigenvalue 0 with an eigenvector
``x*`` whose positions ``C x*`` are parallel to ``f`` (scaled here so that
``C x* = f``).  Theorem 2 predicts the agent graph before any gain: ``M = V J
V⁻¹`` whatever the agents are, and the block ``M[i, j]`` is absent iff all of
its entries ``Σ_k λ_k V[I_i, k] (V⁻¹)[k, J_j]`` vanish.

Problems 2 and 3 inject a leaders' signal through ``B⁻¹`` (the distance law
``r(x₀, x₁)``; the rotating mode ``jb``), which the paper's construction
allows when every agent is first order with its own input; for such teams
they are delegated to :func:`designer.rigid_formation` and
:func:`designer.circular_motion`, otherwise a clear error names the agents
whose order is above one.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_block_sizes, as_matrix, as_vector
from ._compat import historical
from ._linalg import column_scales, factor_eigenvectors, safe_norm, solve
from .assign import assign
from .design import FormationDesign, Verification
from .errors import InvalidInputError
from .formations import _perturbation_bound
from .graph import DEFAULT_TOL
from .jordan import times_jordan
from .team import Team, as_team
from .team_graph import AgentGraph, agent_graph
from .team_result import TeamDesign
from .two_leaders import circular_motion, rigid_formation

__all__ = [
    "custom_team_design",
    "predict_agent_graph",
    "team_rigid_formation",
    "team_circular_motion",
    "DENSE_TEAM_MAX",
]

#: the stacked custom design is dense: at most this many states
DENSE_TEAM_MAX = 2048


def _dense_team(team: Team, what: str) -> tuple[np.ndarray, np.ndarray]:
    if team.states > DENSE_TEAM_MAX:
        raise InvalidInputError(
            f"{what} works on the dense stacked system, at most {DENSE_TEAM_MAX} states; this "
            f"team has {team.states}. Use a tree topology (star, line, tree, hierarchical)."
        )
    return team.A.toarray(), team.B.toarray()


def predict_agent_graph(
    team: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Any = None,
    *,
    tol: float = DEFAULT_TOL,
) -> AgentGraph:
    """Theorem 2 block by block: the agent graph of ``M = V J V⁻¹`` before any gain.

    Parameters
    ----------
    team : Team, AgentModel or sequence of AgentModel
        The agents (see :func:`as_team`).
    eigenvalues : (n,) array_like
        The closed loop's eigenvalues, one per state (``n`` = the team's states).
    eigenvectors : (n, n) array_like
        Their (generalised) eigenvectors, one column each.
    block_sizes : sequence of int, optional
        Jordan block sizes in column order (default: all 1, diagonalisable).
    tol : float
        Relative tolerance for an entry of ``V J V⁻¹`` to count as an edge.

    Any gain that assigns this eigenstructure has this closed loop, so the
    edges between agents, and whether each uses positions only, are known in
    advance.  O(n³) for ``n = Σ nᵢ`` states.
    """
    team_ = as_team(team)
    n = team_.states
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    V = as_matrix("eigenvectors", eigenvectors, rows=n, cols=n).astype(np.complex128)
    sizes = as_block_sizes(block_sizes, n)
    V = V * column_scales(V, sizes)[np.newaxis, :]
    (lu, piv), _ = factor_eigenvectors(V)
    VJ = times_jordan(V, lam, sizes)
    M = solve(V, VJ.T, (lu, piv), trans=True).T
    return agent_graph(team_, sp.csr_array(M), tol=tol)


def custom_team_design(
    team: Team, f: np.ndarray, eigenvalues: Any, eigenvectors: Any, tol: float
) -> TeamDesign:
    """Problem 1 for a team with a caller-given eigenstructure (module docstring)."""
    if eigenvalues is None or eigenvectors is None:
        raise InvalidInputError(
            "topology='custom' needs eigenvalues= and eigenvectors= of the stacked system "
            f"({team.states} states), an eigenvector with positions C v ∝ f for the eigenvalue 0."
        )
    A, B = _dense_team(team, "topology='custom'")
    n = team.states
    lam = as_vector("eigenvalues", eigenvalues, length=n).astype(np.complex128)
    V_in = as_matrix("eigenvectors", eigenvectors, rows=n, cols=n).astype(np.complex128)
    C = team.C.toarray()
    zero = np.flatnonzero(np.abs(lam) <= tol)
    candidates = []
    for k in zero.tolist():
        y = C @ V_in[:, k]
        ny, nf = np.linalg.norm(y), np.linalg.norm(f)
        if ny > 0 and np.linalg.norm(y / ny - np.vdot(f / nf, y / ny) * f / nf) <= np.sqrt(tol):
            candidates.append(k)
    if len(zero) != 1 or len(candidates) != 1:
        raise InvalidInputError(
            "topology='custom' for a team needs exactly one eigenvalue 0 (simple), whose "
            f"eigenvector's positions C v are parallel to f; got {len(zero)} zero eigenvalue(s), "
            f"{len(candidates)} of them with C v ∥ f.",
            columns=zero.tolist(),
        )
    k0 = candidates[0]
    lam = lam.copy()
    lam[k0] = 0.0
    result = assign(A, B, lam, V_in, tol=tol)
    F, M = result.gain, result.closed_loop
    V = result.eigenvectors
    y = C @ V[:, k0]
    x_star = V[:, k0] * (np.vdot(y, f) / np.vdot(y, y))
    d = column_scales(V)
    Vd = V * d[np.newaxis, :]
    (lu, piv), _ = factor_eigenvectors(Vd)
    R = M @ Vd - Vd * result.eigenvalues[np.newaxis, :]
    G = solve(Vd, R, (lu, piv))
    shift = _perturbation_bound(safe_norm(G), 1)
    others = np.delete(result.eigenvalues, k0)
    margin = float((-others.real).min()) if others.size else float("inf")
    separated = bool(others.size == 0 or float(np.abs(others).min()) > 2 * shift)
    norm = safe_norm(M)
    formation_residual = safe_norm(M @ x_star) / max(norm * safe_norm(x_star), 1e-300)
    notes: list[str] = []
    if not margin - shift > 0 or not separated:
        notes.append(
            f"the assigned spectrum is certified only to ±{shift:.2e}, which does not keep the "
            "other eigenvalues apart from 0 and in the left half-plane"
        )
    if formation_residual > tol:
        notes.append(f"‖M x*‖ / (‖M‖‖x*‖) = {formation_residual:.2e}")
    row = solve(Vd, np.eye(n)[:, [k0]].astype(complex), (lu, piv), trans=True)[:, 0]
    # wᵀ = e_k0ᵀ (V d)⁻¹, normalised so that wᵀ x* = 1
    scale = complex(row @ x_star)
    w = row / scale if scale != 0 else None
    verification = Verification(
        converges=bool(margin - shift > 0 and separated and formation_residual <= tol),
        margin=margin,
        residual=float(result.residual),
        formation_residual=float(formation_residual),
        condition=float(result.condition),
        is_real=bool(result.is_real),
        tolerance=tol,
        method="residual",
        left_eigenvector=w,
        notes=tuple(notes),
    )
    F_s, M_s = sp.csr_array(F), sp.csr_array(M)
    return TeamDesign(
        team=team,
        formation=f,
        gain=F_s,
        closed_loop=M_s,
        target_state=x_star,
        topology="custom",
        parent=None,
        root=None,
        local_gains=(),
        gain_of=None,
        graph=agent_graph(team, M_s, tol=tol),
        verification=verification,
        structure={
            "eigenvalues": result.eigenvalues,
            "eigenvectors": V,
            "predicted_graph": predict_agent_graph(team, result.eigenvalues, V, tol=tol),
        },
    )


def _first_order_data(team: Team, problem: str) -> tuple[np.ndarray, np.ndarray]:
    if not team.is_first_order:
        higher = [i for i in range(min(team.size, 10_000)) if not team.model_of(i).is_first_order]
        raise InvalidInputError(
            f"{problem} for a team needs every agent to be the paper's first-order agent "
            "(one state that is its position, its own input): the leaders' signal is injected "
            f"through B⁻¹, which agents of higher order do not have. Agent(s) {higher[:20]} are "
            "not first order. Use team_formation (Problem 1) for such teams.",
            nodes=higher,
        )
    kinds = team.kind_array
    a = np.array([complex(m.A[0, 0]) for m in team.models])[kinds]
    b = np.array([complex(m.B[0, 0]) for m in team.models])[kinds]
    if team.is_real:
        a, b = a.real, b.real
    return a, b


@historical("team, f, d", team="team", formation="f", size="d")
def team_rigid_formation(team: Any, formation: Any, size: float, **options: Any) -> FormationDesign:
    """Problem 2 for a team: :func:`designer.rigid_formation` when the model allows it.

    Parameters
    ----------
    team : Team, or AgentModel list
        First-order agents (one state, its position, and its own input).
    formation : (N,) array_like
        The formation ``f``, ``f₀ ≠ f₁``.
    size : float
        The size ``d > 0`` (the historical ``f=``, ``d=`` are still accepted).
    **options
        Passed to :func:`designer.rigid_formation` (``eigenvalues``, ``tol``).

    Returns
    -------
    FormationDesign
        As :func:`designer.rigid_formation`.
    """
    a, b = _first_order_data(as_team(team), "Problem 2 (rigid formation)")
    return rigid_formation((a, b), formation, size, **options)


@historical("team, f, rate", team="team", formation="f", rate="rate")
def team_circular_motion(team: Any, formation: Any, rate: float, **options: Any) -> FormationDesign:
    """Problem 3 for a team: :func:`designer.circular_motion` when the model allows it.

    Parameters
    ----------
    team : Team, or AgentModel list
        First-order agents (one state, its position, and its own input).
    formation : (N,) array_like
        The formation ``f`` (the historical ``f=`` is still accepted).
    rate : float
        The angular rate ``b``, real and nonzero.
    **options
        Passed to :func:`designer.circular_motion` (``target``, ``eigenvalues``, ``tol``).

    Returns
    -------
    FormationDesign
        As :func:`designer.circular_motion`.
    """
    a, b = _first_order_data(as_team(team), "Problem 3 (circular motion)")
    return circular_motion((a, b), formation, rate, **options)
