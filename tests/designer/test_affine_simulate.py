"""designer.affine_simulate and plot.formation3d: exact trajectories against an independent ODE."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from designer import InvalidInputError, affine_formation, plot
from designer.affine_simulate import simulate_affine


def _ode(M: np.ndarray, C: np.ndarray, X0: np.ndarray, times: np.ndarray) -> np.ndarray:
    n, d = X0.shape
    sol = solve_ivp(
        lambda _t, x: (M @ x.reshape(n, d) + C).ravel(),
        (0.0, float(times[-1])),
        X0.ravel(),
        t_eval=times,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    assert sol.success
    return sol.y.T.reshape(times.size, n, d)


@pytest.mark.parametrize("pinned", [False, True], ids=["free", "pinned"])
@pytest.mark.parametrize("dim", [2, 3])
def test_exact_trajectory_matches_the_ode_and_ends_at_the_prediction(
    pinned: bool, dim: int
) -> None:
    rng = np.random.default_rng(10 + dim)
    P = rng.normal(size=(25, dim))
    pose = {"scale": 2.0, "translation": np.arange(dim, dtype=float)} if pinned else None
    design = affine_formation(P, pose=pose, leader_gain=1.5, margin=0.8)
    X0 = rng.normal(size=P.shape) * 4
    traj = simulate_affine(design, X0, t_end=50.0, samples=26)
    ref = _ode(design.closed_loop.toarray(), design.forcing, X0, traj.times)
    assert np.abs(traj.states - ref).max() < 1e-8 * max(1.0, np.abs(ref).max())
    assert traj.leader_error < 1e-12
    assert traj.final_distance < 1e-6
    if pinned:
        assert np.abs(traj.final - (2.0 * P + np.arange(dim))).max() < 1e-6
    else:
        assert np.allclose(traj.limit, design.limit(X0))


def test_simulate_refuses_bad_input() -> None:
    design = affine_formation(np.random.default_rng(0).normal(size=(6, 3)))
    with pytest.raises(InvalidInputError, match="rows"):
        simulate_affine(design, np.zeros((5, 3)))
    with pytest.raises(InvalidInputError, match="samples"):
        simulate_affine(design, np.zeros((6, 3)), samples=1)
    with pytest.raises(InvalidInputError, match="AffineDesign"):
        simulate_affine(object(), np.zeros((6, 3)))  # type: ignore[arg-type]


def test_formation3d_draws_3d_axes_and_projections(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    P = rng.normal(size=(12, 3))
    design = affine_formation(P, pose={"scale": 1.0})
    traj = simulate_affine(design, rng.normal(size=(12, 3)), t_end=15.0, samples=40)
    fig = plot.formation3d(traj, design=design, path=tmp_path / "f.png", title="t")
    assert fig.axes[0].name == "3d"
    assert (tmp_path / "f.png").stat().st_size > 0
    # the final formation is drawn: every link of the design, at the predicted limit
    segments = [line for line in fig.axes[0].get_lines() if line.get_color() == "0.55"]
    assert len(segments) == 1
    xs = np.asarray(segments[0].get_data_3d()[0])
    assert np.count_nonzero(np.isfinite(xs)) == 2 * design.plan.followers.size * 4
    flat = plot.formation3d(traj, design=design, projection="xz")
    assert flat.axes[0].name == "rectilinear"
    assert flat.axes[0].get_ylabel() == "z"
    with pytest.raises(InvalidInputError, match="projection"):
        plot.formation3d(traj, projection="xw")
    with pytest.raises(InvalidInputError, match="AffineTrajectory"):
        plot.formation3d(design)
    two = affine_formation(rng.normal(size=(8, 2)))
    fig2 = plot.formation3d(simulate_affine(two, rng.normal(size=(8, 2))), design=two)
    assert fig2.axes[0].name == "rectilinear"
