"""Trajectories of d-dimensional affine formations (docs/theory.md §9, §13).

``Ẋ = M X + C`` on every axis, with ``C`` the constant input of pinned leaders.
The limit ``X*`` is known in closed form (:meth:`AffineDesign.limit`: the affine
image of ``P`` predicted from the left eigenvectors, or from the targets), and
``M X* + C = 0`` in both cases (free: ``C = 0`` and ``X*`` in the kernel), so

``X(t) = X* + e^{M t} (X(0) − X*)``

exactly; ``e^{M t}`` acts on the ``N × d`` block through
``scipy.sparse.linalg.expm_multiply`` (no dense matrix, O(N) per step).  The
leaders' rows are also written in closed form (constant when free,
``Tₗ + e^{−kₗ t}(xₗ(0) − Tₗ)`` when pinned) and compared with the computed ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.sparse.linalg import expm_multiply

from ._checks import as_matrix, as_positive
from .affine import AffineDesign, AffineMap
from .affine_team import AffineTeamDesign
from .errors import InvalidInputError

__all__ = ["AffineTrajectory", "simulate_affine", "MAX_SAMPLES"]

#: at most this many stored positions (samples × N × d) per trajectory
MAX_SAMPLES = 5e7


@dataclass(frozen=True, eq=False)
class AffineTrajectory:
    """Positions of an affine formation over time.

    Attributes
    ----------
    times : ndarray, shape (T,)
    states : ndarray, shape (T, N, d)
        The positions ``X(t)`` (for teams ``C X(t)``); ``states[0]`` is the start.
    limit : ndarray, shape (N, d)
        ``X* = P G + 1 tᵀ`` predicted before simulating.
    predicted_map : AffineMap
        ``(G, t)`` of the limit (from ``X(0)``'s leaders, or the targets).
    final_distance : float
        ``max_i ‖Xᵢ(T) − X*ᵢ‖`` at the final time.
    leader_error : float
        Largest difference between the computed leaders' rows and their closed form
        (first-order agents; nan for teams, whose ``metrics["state_trajectory"]``
        holds the full states).
    formation : ndarray, shape (N, d)
        ``P``.
    method : str
    notes : tuple of str
    """

    times: np.ndarray
    states: np.ndarray
    limit: np.ndarray
    predicted_map: AffineMap
    final_distance: float
    leader_error: float
    formation: np.ndarray
    method: str
    metrics: dict[str, Any] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def final(self) -> np.ndarray:
        return np.asarray(self.states[-1])

    @property
    def target_distance(self) -> float:
        """``final_distance / max(1, max_i ‖X*ᵢ‖)``: relative to the formation's size."""
        return self.final_distance / max(1.0, float(np.linalg.norm(self.limit, axis=1).max()))


def simulate_affine(
    design: Any, X0: Any, *, t_end: float = 10.0, samples: int = 101
) -> AffineTrajectory:
    """Exact ``X(t) = X* + e^{M t} (X(0) − X*)`` on ``samples`` times in ``[0, t_end]``.

    Parameters
    ----------
    design : AffineDesign or AffineTeamDesign
    X0 : array_like, shape (N, d) or (Σnᵢ, d)
        Initial positions (first-order agents) or the team's stacked states.
    t_end : float
        Final time (positive).
    samples : int
        Number of equally spaced times, at least 2.

    Returns
    -------
    AffineTrajectory
        With the predicted limit, its distance at ``t_end`` and the leaders'
        closed-form check.

    Raises
    ------
    InvalidInputError
        Wrong shapes, non-finite values, too many stored samples.

    Notes
    -----
    O(N · steps) with ``steps`` chosen by ``expm_multiply`` from ``‖M‖ t_end``.
    """
    if not isinstance(design, AffineDesign | AffineTeamDesign):
        raise InvalidInputError(
            "design must be the AffineDesign of designer.affine_formation or the "
            "AffineTeamDesign of designer.affine_team_formation."
        )
    n, d = design.formation.shape
    rows = design.states if isinstance(design, AffineTeamDesign) else n
    x0 = as_matrix("X0", X0, rows=rows, cols=d)
    if np.iscomplexobj(x0):
        raise InvalidInputError("X0 must be real (states × d).")
    stop = as_positive("t_end", t_end)
    assert stop is not None
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 2:
        raise InvalidInputError(f"samples must be an integer ≥ 2, got {samples!r}.")
    if samples * rows * d > MAX_SAMPLES:
        raise InvalidInputError(
            f"{samples} samples of {rows} × {d} states exceed {MAX_SAMPLES:.0e} stored numbers; "
            "ask for fewer samples."
        )
    predicted = design.predicted_map(x0)
    limit = predicted.apply(design.formation)
    times = np.linspace(0.0, stop, int(samples))
    if isinstance(design, AffineTeamDesign):
        limit_states = design.limit_states(x0)
        deviation = expm_multiply(
            design.closed_loop,
            x0 - limit_states,
            start=0.0,
            stop=stop,
            num=int(samples),
            endpoint=True,
        )
        full = limit_states[None] + np.asarray(deviation).reshape(int(samples), rows, d)
        C = design.team.C
        states = np.stack([np.asarray(C @ full[k]) for k in range(full.shape[0])])
        final_distance = float(np.linalg.norm(states[-1] - limit, axis=1).max())
        return AffineTrajectory(
            times=times,
            states=states,
            limit=limit,
            predicted_map=predicted,
            final_distance=final_distance,
            leader_error=float("nan"),
            formation=design.formation,
            method="expm_multiply",
            metrics={"margin": design.verification.margin, "state_trajectory": full},
        )
    deviation = expm_multiply(
        design.closed_loop, x0 - limit, start=0.0, stop=stop, num=int(samples), endpoint=True
    )
    states = limit[None] + np.asarray(deviation).reshape(int(samples), n, d)
    # the leaders in closed form
    lead = design.plan.leaders
    if design.leader_gains is not None and design.targets is not None:
        decay = np.exp(-np.outer(times, design.leader_gains))[:, :, None]
        exact = design.targets[None] + decay * (x0[lead] - design.targets)[None]
    else:
        exact = np.broadcast_to(x0[lead], (times.size, *x0[lead].shape))
    scale = max(1.0, float(np.abs(x0).max()), float(np.abs(limit).max()))
    leader_error = float(np.abs(states[:, lead] - exact).max()) / scale
    final_distance = float(np.linalg.norm(states[-1] - limit, axis=1).max())
    notes: list[str] = []
    if leader_error > 1e-9:
        notes.append(
            f"the computed leaders differ from their closed form by {leader_error:.3g} "
            "(relative): the exponential was not accurate."
        )
    return AffineTrajectory(
        times=times,
        states=states,
        limit=limit,
        predicted_map=predicted,
        final_distance=final_distance,
        leader_error=leader_error,
        formation=design.formation,
        method="expm_multiply",
        metrics={"margin": design.verification.margin},
        notes=tuple(notes),
    )
