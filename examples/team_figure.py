"""A team of double integrators and a mixed team, drawn as positions over time (issue 14).

- five double integrators (damping 0.2) brought into a regular pentagon by a star:
  every follower uses only the leader's *position*;
- a mixed team on a tree: two first-order agents (the paper's kind, one unstable),
  three double integrators, a triple integrator (jerk-controlled) with drift.

Each agent starts at rest at the paper's Section VII initial positions (and one
more for the sixth agent), with a velocity kick.  Run ``python
examples/team_figure.py [output folder]`` (default ``docs/figures``); it writes
``team_pentagon.png`` and ``team_mixed.png`` and prints what each run reached.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from designer import (
    Team,
    double_integrator,
    first_order,
    integrator_chain,
    plot,
    simulate_team,
    team_formation,
)

W5 = np.exp(2j * np.pi * np.arange(1, 6) / 5)
X0 = np.array([1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j, -1.5 - 0.5j])


def _kicked(team: Team, positions: np.ndarray) -> np.ndarray:
    """At rest at ``positions``, plus a velocity of 1 towards +x for those that have one."""
    x0 = team.at_rest(positions)
    for i in range(team.size):
        model = team.model_of(i)
        if "velocity" in model.labels:
            x0[team.state_offsets[i] + model.labels.index("velocity")] = 1.0
    return x0


def pentagon(folder: Path) -> None:
    team = Team.homogeneous(double_integrator(damping=0.2), 5)
    design = team_formation(team, W5, topology="star")
    traj = simulate_team(design, _kicked(team, X0[:5]), np.linspace(0, 12, 601))
    plot.trajectories(
        traj.as_trajectory(),
        title="Five double integrators, star (positions only)",
        path=folder / "team_pentagon.png",
    )
    print(
        f"pentagon: converges={design.verification.converges}, "
        f"distance to c·f at t = 12: {traj.limit_distance:.1e}"
    )


def mixed(folder: Path) -> None:
    models = [
        first_order(1.6, 0.2),
        double_integrator(0.0),
        double_integrator(0.5),
        integrator_chain(3, damping=0.3),
        first_order(-0.7, -3.3),
    ]
    team = Team.of([models[0], models[1], models[2], models[3], models[4], models[1]])
    f = np.r_[W5, 0.0]
    design = team_formation(team, f, topology="tree", parent=[-1, 0, 0, 1, 2, 4])
    traj = simulate_team(design, _kicked(team, X0), np.linspace(0, 15, 751))
    labels = [f"{i}: {team.model_of(i).name}" for i in range(team.size)]
    plot.trajectories(
        traj.as_trajectory(),
        labels=labels,
        title="A mixed team on a tree",
        path=folder / "team_mixed.png",
    )
    print(
        f"mixed: converges={design.verification.converges}, "
        f"distance to c·f at t = 15: {traj.limit_distance:.1e}"
    )


def main(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    pentagon(folder)
    mixed(folder)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("docs/figures"))
