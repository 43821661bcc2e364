"""Reproduce the paper's figures from its own data (Motoyama & Cai, Sections III and VII).

- Fig. 1 (Example 1): the graphs G₁ of the square formation and G₂ of consensus;
- Fig. 2: the scalable regular pentagon;
- Fig. 3: the rigid regular pentagon with d = 5, 10, 15;
- Fig. 4: target encircling by circular motion.

The agents, eigenvalues, eigenvectors and initial conditions are the ones printed
in the paper (Section VII: ``A = diag(1.6, 4.7, 3.0, −0.7, −4.2)``,
``B = diag(0.2, 1.5, −0.5, −3.3, −3.7)``, ``x(0) = (1+j, 1−0.5j, 1, j, −1+j)``).
Agents are numbered from 0 as everywhere in the library: the paper's agent k is
agent k − 1 here.

Run ``python examples/paper_figures.py [output folder]`` (default
``docs/figures``); it writes one PNG per figure and prints what each run reached.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from designer import Trajectory, assign, circular_motion, formation, plot, rigid_formation, simulate

W5 = np.exp(2j * np.pi * np.arange(1, 6) / 5)  # agent k at e^{2πjk/5}, k = 1..5
A = np.array([1.6, 4.7, 3.0, -0.7, -4.2])
B = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
X0 = np.array([1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j])
X0_ENCIRCLE = np.array([1 - 0.5j, -2 + 2j, -2 + 1j, -1 + 1j, -1j, 1 + 1j])

PENTAGON_V = np.column_stack(
    [
        W5,
        [-1, 1, -2, -2, -2],
        [0, 0, -1, 0, 0],
        [0, 0, 1, -1, -2],
        [0, 0, 0, 0, 1],
    ]
)


def _times(T: float, samples: int = 600) -> np.ndarray:
    """Dense near t = 0, where the stiff leaders of the rigid formation move fast."""
    return np.unique(np.r_[np.geomspace(1e-4, T / 20, samples // 4), np.linspace(0, T, samples)])


def pentagon() -> tuple[Figure, Trajectory]:
    """Fig. 2: eigenvalues 0, −1, −2, −3, −4 and the paper's eigenvectors."""
    design = formation(
        (A, B), W5, topology="custom", eigenvalues=[0, -1, -2, -3, -4], eigenvectors=PENTAGON_V
    )
    traj = simulate(design, X0, np.linspace(0, 10, 501))
    fig = plot.trajectories(traj, title="Scalable regular pentagon (Fig. 2)")
    return fig, traj


def rigid() -> tuple[Figure, list[Trajectory]]:
    """Fig. 3: eq. (2rooted) with eigenvalues 0, 0, −1, −2, −3 and d = 5, 10, 15."""
    trajs = []
    for d in (5, 10, 15):
        design = rigid_formation((A, B), W5, d, eigenvalues=[0, 0, -1, -2, -3])
        trajs.append(simulate(design, X0, _times(10.0)))
    fig = plot.trajectories(
        trajs,
        names=[f"d = {d}" for d in (5, 10, 15)],
        title="Rigid regular pentagon, d = 5, 10, 15 (Fig. 3)",
    )
    return fig, trajs


def encircling() -> tuple[Figure, Trajectory]:
    """Fig. 4: the target is agent 5 (a = 0, b = 1, f₅ = 0), eigenvalues 0, j, −1, …, −4."""
    design = circular_motion((A, B), W5, 1.0, target=True, eigenvalues=[0, 1j, -1, -2, -3, -4])
    traj = simulate(design, X0_ENCIRCLE, np.linspace(0, 12, 1201))
    fig = plot.trajectories(traj, title="Target encircling by circular motion (Fig. 4)")
    return fig, traj


def example1() -> Figure:
    """Fig. 1: G₁ (square, Example 1(i)) and G₂ (consensus, Example 1(ii))."""
    f = np.array([1, 1j, -1, -1j])
    square = assign(
        np.zeros((4, 4)),
        np.eye(4),
        [0, -1, -2, -3],
        np.column_stack([f, [1, 1, 0, 0], [0, 1, 1, 0], [0, 0, 1, 0]]),
    )
    consensus = assign(
        np.zeros((4, 4)),
        np.eye(4),
        [0, -1, -3, -4],
        np.column_stack([np.ones(4), [1, 1, 0, 1], [1, 0, 0, 1], [0, 0, 1, -1]]),
    )
    fig, axes = plot.subplots(1, 2, figsize=(9.0, 4.4))
    plot.topology(
        square, ax=axes[0, 0], weights=True, title="G₁: square formation, f = (1, j, −1, −j)"
    )
    plot.topology(consensus, ax=axes[0, 1], weights=True, title="G₂: consensus, f = 1")
    return fig


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    fig, traj = pentagon()
    plot.save(fig, out / "pentagon.png")
    print(f"pentagon: distance to span{{f}} at t = 10: {traj.target_distance:.1e} ({traj.method})")
    fig, trajs = rigid()
    plot.save(fig, out / "rigid_pentagon.png")
    for tr in trajs:
        m = tr.metrics
        print(
            f"rigid d = {m['size']:g}: leaders {m['leader_distance']:.6f} apart "
            f"(d|f₁ − f₀| = {m['target_leader_distance']:.6f}), distance to the set "
            f"{tr.target_distance:.1e} at t = 10 ({tr.method}, nfev {m['nfev']})"
        )
    fig, traj = encircling()
    plot.save(fig, out / "target_encircling.png")
    m = traj.metrics
    print(
        f"encircling: target moved {m['target_drift']:.1e}, rate {m['achieved_rate']:.6f} "
        f"(asked {m['rate']:g}), distance to span{{1, f}} {traj.target_distance:.1e} at t = 12"
    )
    plot.save(example1(), out / "example1_graphs.png")
    print(f"wrote {', '.join(sorted(p.name for p in out.glob('*.png')))} to {out}")


if __name__ == "__main__":
    main(
        Path(sys.argv[1])
        if len(sys.argv) > 1
        else Path(__file__).resolve().parents[1] / "docs" / "figures"
    )
