"""designer.affine_team: affine formations of agent models, each axis a copy of the model.

The closed loop is rebuilt from the team's own matrices and the returned gain
(``A + B F``), its kernel and spectrum recomputed densely, and trajectories
integrated independently (solve_ivp) to the predicted positions.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from designer import InvalidInputError, affine_formation, affine_team_formation, simulate_affine
from designer.team import Team, agent_model, double_integrator, first_order, integrator_chain


def _team(kinds: list[int], n: int) -> Team:
    models = [double_integrator(0.5), first_order(0.3, 2.0), integrator_chain(3, 0.2)]
    return Team.of([models[kinds[i % len(kinds)]] for i in range(n)])


def _final_positions(design, X0: np.ndarray, t_end: float) -> np.ndarray:
    team = design.team
    M = (sp.csr_array(team.A) + sp.csr_array(team.B) @ design.gain).toarray()
    forcing = np.asarray(team.B @ design.offset)
    ns, d = X0.shape
    sol = solve_ivp(
        lambda _t, x: (M @ x.reshape(ns, d) + forcing).ravel(),
        (0.0, t_end),
        X0.ravel(),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    assert sol.success
    return np.asarray(team.C @ sol.y[:, -1].reshape(ns, d))


@settings(max_examples=15)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(5, 14),
    kinds=st.lists(st.integers(0, 2), min_size=1, max_size=3),
    pinned=st.booleans(),
)
def test_team_kernel_spectrum_and_limit(seed: int, n: int, kinds: list[int], pinned: bool) -> None:
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(n, 3))
    team = _team(kinds, n)
    pose = {"scale": 1.7, "translation": [0.0, -1.0, 4.0]} if pinned else None
    design = affine_team_formation(P, team, pose=pose)
    assert design.verification.converges, design.verification.notes
    M = (sp.csr_array(team.A) + sp.csr_array(team.B) @ design.gain).toarray()
    assert np.allclose(M, design.closed_loop.toarray(), atol=1e-13)
    # the kernel (ξᵢ [Pᵢ, 1])ᵢ on the followers' rows
    xi = np.asarray(team.rest_states)
    E = xi[:, None] * np.hstack([P, np.ones((n, 1))])[team.state_agent]
    rows = np.ones(M.shape[0], dtype=bool)
    if pinned:
        rows = ~np.isin(team.state_agent, design.plan.leaders)
    assert np.abs((M @ E)[rows]).max() < 1e-11 * max(1.0, np.abs(M).max())
    ev = np.linalg.eigvals(M)
    zero = np.abs(ev) < 1e-7
    assert zero.sum() == (0 if pinned else 4)
    assert ev[~zero].real.max() < -1e-3
    X0 = rng.normal(size=(M.shape[0], 3))
    final = _final_positions(design, X0, 80.0)
    predicted = design.limit(X0)
    assert np.abs(final - predicted).max() < 1e-6
    if pinned:
        assert np.abs(final - (1.7 * P + [0.0, -1.0, 4.0])).max() < 1e-6


def test_first_order_team_matches_affine_formation() -> None:
    rng = np.random.default_rng(2)
    P = rng.normal(size=(9, 3))
    a = rng.uniform(-1, 1, size=9)
    b = rng.uniform(0.5, 2, size=9)
    plain = affine_formation(P, a=a, b=b, leaders=[0, 1, 2, 3], targets=2 * P[:4])
    team = affine_team_formation(P, Team.first_order(a, b), leaders=[0, 1, 2, 3], targets=2 * P[:4])
    assert team.verification.converges
    X0 = rng.normal(size=(9, 3))
    assert np.allclose(plain.limit(X0), team.limit(X0))
    assert np.allclose(_final_positions(team, X0, 60.0), 2 * P, atol=1e-6)


def test_team_trajectory_and_refusals() -> None:
    rng = np.random.default_rng(4)
    P = rng.normal(size=(8, 3))
    design = affine_team_formation(P, double_integrator(0.2), pose={"scale": 1.0})
    X0 = rng.normal(size=(design.states, 3))
    traj = simulate_affine(design, X0, t_end=60.0, samples=31)
    assert traj.states.shape == (31, 8, 3)
    assert np.allclose(traj.states[0], np.asarray(design.team.C @ X0))
    assert traj.final_distance < 1e-6
    assert np.allclose(traj.final, _final_positions(design, X0, 60.0), atol=1e-7)
    with pytest.raises(InvalidInputError, match="real"):
        affine_team_formation(P, agent_model([[1j]], [[1.0]], [1.0]), pose={"scale": 1.0})
    with pytest.raises(InvalidInputError, match="rows"):
        simulate_affine(design, np.zeros((8, 3)))
