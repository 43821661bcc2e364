"""The README's 3-D figure: 14 drones reach an octahedron at a chosen pose (docs/affine.md).

    python examples/affine_figures.py   # writes docs/figures/affine_octahedron.png
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from designer import affine_formation, plot, simulate_affine

FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"


def octahedron() -> np.ndarray:
    """The 6 vertices of an octahedron and the centres of its 8 faces (14 drones)."""
    vertices = np.vstack([np.eye(3), -np.eye(3)])
    faces = np.array([[sx, sy, sz] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]) / 3.0
    return np.vstack([vertices, faces]) * 4.0


def main() -> None:
    P = octahedron()
    c, s = np.cos(0.6), np.sin(0.6)
    tilt = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    design = affine_formation(P, pose={"scale": 1.5, "rotation": tilt, "translation": [0, 0, 12]})
    X0 = np.random.default_rng(3).uniform(-8, 8, size=P.shape) * [1, 1, 0.2]
    traj = simulate_affine(design, X0, t_end=12.0, samples=200)
    fig = Figure(figsize=(11.0, 5.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    flat = fig.add_subplot(1, 2, 2)
    plot.formation3d(traj, design=design, ax=ax3d, title="14 drones to an octahedron (3-D)")
    plot.formation3d(traj, design=design, ax=flat, projection="xz", title="xz projection")
    FIGURES.mkdir(exist_ok=True)
    plot.save(fig, FIGURES / "affine_octahedron.png", dpi=100)


if __name__ == "__main__":
    main()
