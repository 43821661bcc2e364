"""Trajectories of a team design: positions ``y = C x``, velocities, the predicted limit.

docs/theory.md §9, §12.  The closed loop ``ẋ = M x`` is solved by
``scipy.sparse.linalg.expm_multiply`` on the sparse ``M`` (Al-Mohy & Higham
2011; works to unit roundoff, never a dense matrix — strongly non-normal tree
loops are where ``scipy.linalg.expm`` was measured 3 % off).  The limit is
predicted from ``x(0)`` alone by the left eigenvector: ``y(t) → (wᵀ x(0)) f``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._checks import as_vector
from .errors import InvalidInputError
from .simulate import DEFAULT_MAX_SAMPLES, Trajectory, _check_times
from .team_result import TeamDesign
from .trajectory_metrics import _relative, _scale, _span_distance
from .trajectory_solutions import _expm_states, expm_work

__all__ = ["TeamTrajectory", "simulate_team"]


@dataclass(frozen=True, eq=False)
class TeamTrajectory:
    """A sampled team trajectory.

    Attributes
    ----------
    times : ndarray, shape (T,)
    states : ndarray, shape (T, Σnᵢ), complex
        The stacked states (layout: ``design.team.state_offsets``).
    positions : ndarray, shape (T, N), complex
        ``y = C x``: every agent's planar position.
    method : str
        ``"expm_multiply"``.
    coefficient : complex or None
        ``c = wᵀ x(0)``: the positions tend to ``c f``.
    target_distance : float
        Distance of ``y(T)`` to ``span{f}`` relative to ``max(‖y(T)‖, ‖y(0)‖)``.
    limit_distance : float or None
        ``‖y(T) − c f‖ / max(‖y(T)‖, ‖y(0)‖)``.
    formation : ndarray
    initial_positions : ndarray, shape (N,)
        ``y(0)``.
    """

    times: np.ndarray
    states: np.ndarray
    positions: np.ndarray
    method: str
    coefficient: complex | None
    target_distance: float
    limit_distance: float | None
    formation: np.ndarray
    initial_positions: np.ndarray
    design: TeamDesign

    def component(self, label: str) -> np.ndarray:
        """``(T, N)`` samples of the state component ``label`` (NaN where an agent has none)."""
        return self.design.team.component(self.states, label)

    @property
    def velocities(self) -> np.ndarray:
        """``(T, N)`` velocities of the agents that have one (NaN for the others)."""
        return self.component("velocity")

    def as_trajectory(self) -> Trajectory:
        """The positions as a :class:`designer.Trajectory` (for ``designer.plot.trajectories``)."""
        limit = None if self.coefficient is None else self.coefficient * self.formation
        return Trajectory(
            times=self.times,
            states=self.positions,
            method=self.method,
            problem="scalable",
            target="span{f} (positions)",
            target_distance=self.target_distance,
            limit=limit,
            limit_distance=self.limit_distance,
            initial_state=self.initial_positions,
            formation=self.formation,
            metrics={"c_predicted": self.coefficient},
        )


def simulate_team(
    design: TeamDesign,
    x0: Any,
    t: Any,
    *,
    max_samples: int = DEFAULT_MAX_SAMPLES,
    max_work: float | None = None,
) -> TeamTrajectory:
    """Simulate a team design from ``x(0)`` on a time grid.

    Parameters
    ----------
    design : TeamDesign
    x0 : (Σnᵢ,) or (N,) array_like
        The stacked initial state, or the initial positions (each agent then
        starts at rest there: ``xᵢ(0) = yᵢ(0) ξᵢ``).
    t : (T,) array_like
        Strictly increasing sample times, ``t[0] ≥ 0``.
    max_samples : int
    max_work : float, optional
        Budget in multiply–adds, checked before integrating (see
        :func:`designer.simulate.expm_work`).

    Returns
    -------
    TeamTrajectory

    Raises
    ------
    InvalidInputError
        ``x0`` of neither length, a bad time grid, a run above ``max_work``.
    """
    if not isinstance(design, TeamDesign):
        raise InvalidInputError(
            f"simulate_team needs a TeamDesign (from team_formation), got {type(design).__name__}."
        )
    team = design.team
    times = _check_times(t, max_samples)
    raw = np.asarray(x0)
    if raw.ndim == 1 and raw.size == team.states:
        x = as_vector("x0", raw).astype(np.complex128)
    elif raw.ndim == 1 and raw.size == team.size:
        x = team.at_rest(raw)
    else:
        raise InvalidInputError(
            f"x0 must be the stacked state ({team.states} components) or the positions "
            f"({team.size} agents), got shape {raw.shape}."
        )
    if max_work is not None:
        products, work = expm_work(design.closed_loop, times)
        if work > max_work:
            raise InvalidInputError(
                f"simulating up to t = {float(times[-1]):.4g} needs about {products:.3g} "
                f"matrix–vector products ({work:.3g} multiply–adds), above max_work = "
                f"{max_work:.3g}; shorten the horizon.",
                work=float(work),
            )
    states = _expm_states(design.closed_loop, x, times)
    if not np.all(np.isfinite(states)):
        raise InvalidInputError(
            "the trajectory overflows double precision: the design does not converge or the "
            "horizon is too long; shorten t."
        )
    positions = team.positions(states)
    y0 = team.positions(x)
    yT = positions[-1]
    scale = _scale(yT, y0)
    f = design.formation
    target_distance = _span_distance(yT, f[:, None], scale)
    w = design.verification.left_eigenvector
    coefficient = None if w is None else complex(w @ x)
    limit_distance = (
        None
        if coefficient is None
        else _relative(float(np.linalg.norm(yT - coefficient * f)), scale)
    )
    return TeamTrajectory(
        times=times,
        states=states,
        positions=positions,
        method="expm_multiply",
        coefficient=coefficient,
        target_distance=float(target_distance),
        limit_distance=limit_distance,
        formation=f,
        initial_positions=y0,
        design=design,
    )
