"""Real 2×2 controllers per robot and the per-agent table, checked by reconstruction."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest

from designer import formation, hierarchical
from designer.realform import controller_table, real_form, real_matrix
from designer.team import Team, agent_model, double_integrator, first_order, integrator_chain
from designer.team_design import team_formation
from designer.team_simulate import simulate_team


def _interleave(z: np.ndarray) -> np.ndarray:
    out = np.empty(2 * z.size)
    out[0::2], out[1::2] = z.real, z.imag
    return out


def test_real_matrix_is_the_complex_product_on_both_axes() -> None:
    rng = np.random.default_rng(3)
    X = rng.normal(size=(3, 4)) + 1j * rng.normal(size=(3, 4))
    z = rng.normal(size=4) + 1j * rng.normal(size=4)
    R = real_matrix(X).toarray()
    assert np.abs(R @ _interleave(z) - _interleave(X @ z)).max() <= 1e-14 * 10
    g = X[1, 2]
    assert R[2:4, 4:6].tolist() == [[g.real, -g.imag], [g.imag, g.real]]


def _mixed_design():
    models = [double_integrator(0.2), first_order(0.4, 1.5), integrator_chain(3, 0.5)]
    team = Team.of([models[0], models[1], models[0], models[2], models[1]])
    f = np.array([1, 1j, -1, -1j, 0.5 + 0.5j])
    return team, team_formation(team, f, topology="tree", parent=[-1, 0, 0, 1, 3])


def test_real_closed_loop_is_the_real_form_of_the_design() -> None:
    _, design = _mixed_design()
    rf = real_form(design)
    R = (rf.state_matrix + rf.input_matrix @ rf.gain - rf.closed_loop).toarray()
    assert np.abs(R).max() <= 1e-13
    planar = formation([1.6, 4.7, 3.0], [0.2, 1.5, -0.5], [1, 1j, -1], topology="star")
    rp = real_form(planar)
    assert (
        np.abs((rp.state_matrix + rp.input_matrix @ rp.gain - rp.closed_loop).toarray()).max()
        <= 1e-13
    )


def test_table_reconstructs_the_gain() -> None:
    team, design = _mixed_design()
    table = controller_table(design)
    F = np.zeros((team.inputs, team.states), complex)
    for row in table.rows():
        i = row["agent"]
        r = team.input_offsets[i] + row["input"]
        src = i if row["source"] == "self" else row["source"]
        model = team.model_of(src)
        g = complex(*row["gain"])
        if row["signal"] == "position" and row["source"] != "self":
            F[r, team.state_offsets[src] : team.state_offsets[src + 1]] += g * model.C
        else:
            F[r, team.state_offsets[src] + model.labels.index(row["signal"])] += g
        assert row["real_block"] == [[g.real, -g.imag + 0.0], [g.imag, g.real]]
    assert np.abs(F - design.gain.toarray()).max() <= 1e-12 * np.abs(F).max()
    neighbour = [r for r in table.rows() if r["source"] != "self"]
    assert {r["signal"] for r in neighbour} == {"position"}
    assert sorted((r["source"], r["agent"]) for r in neighbour) == [(0, 1), (0, 2), (1, 3), (3, 4)]
    parsed = list(csv.DictReader(io.StringIO(table.to_csv())))
    assert len(parsed) == len(table)
    assert float(parsed[0]["k_xy"]) == -float(parsed[0]["g_im"]) + 0.0
    per_agent = json.loads(table.to_json())
    assert [a["agent"] for a in per_agent] == [0, 1, 2, 3, 4]


def test_table_of_planar_designs() -> None:
    a, b = [1.6, 4.7, 3.0, -0.7, -4.2], [0.2, 1.5, -0.5, -3.3, -3.7]
    f = np.exp(2j * np.pi * np.arange(1, 6) / 5)
    d = formation(a, b, f, topology="line")
    F = d.gain.toarray()
    for row in controller_table(d).rows():
        j = row["agent"] if row["source"] == "self" else row["source"]
        assert complex(*row["gain"]) == pytest.approx(F[row["agent"], j], abs=1e-15)
    h = hierarchical(np.ones(6), np.ones(6), np.arange(6) + 1.0, groups=[[0, 1, 2], [3, 4, 5]])
    assert len(controller_table(h)) == np.count_nonzero(np.asarray(h.gain.todense()))


def test_non_position_neighbour_terms_are_listed_by_component() -> None:
    model = agent_model([[0, 1], [0, 0]], [[0], [1]], [1, 0], name="di")
    team = Team.homogeneous(model, 2)
    design = team_formation(team, [1, 2])
    F = design.gain.toarray()
    F[1, 1] = 0.25  # agent 1 also reads agent 0's velocity
    from dataclasses import replace

    import scipy.sparse as sp

    table = controller_table(replace(design, gain=sp.csr_array(F)))
    rows = [r for r in table.rows() if r["source"] == 0 and r["agent"] == 1]
    assert {r["signal"] for r in rows} == {"position", "velocity"}


def test_simulated_positions_and_plot(tmp_path) -> None:
    from designer import plot

    team = Team.homogeneous(double_integrator(0.5), 5)
    f = np.exp(2j * np.pi * np.arange(5) / 5)
    design = team_formation(team, f)
    rng = np.random.default_rng(0)
    x0 = team.at_rest(rng.normal(size=5) + 1j * rng.normal(size=5))
    traj = simulate_team(design, x0, np.linspace(0, 30, 121))
    assert traj.positions.shape == (121, 5)
    assert np.abs(traj.velocities[-1]).max() <= 1e-8
    assert traj.target_distance <= 1e-8 and traj.limit_distance <= 1e-8
    fig = plot.trajectories(traj.as_trajectory(), path=tmp_path / "team.png")
    assert (tmp_path / "team.png").stat().st_size > 1000
    assert fig is not None
