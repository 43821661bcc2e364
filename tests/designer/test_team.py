"""Agent models and teams: rest states, validation that names the agent, stacked matrices."""

from __future__ import annotations

import numpy as np
import pytest

from designer import InvalidInputError
from designer.team import (
    Team,
    agent_model,
    as_team,
    double_integrator,
    first_order,
    integrator_chain,
)


def test_rest_states_solve_the_rest_equations() -> None:
    for model in (first_order(1.6, 0.2), double_integrator(0.3), integrator_chain(3, 0.5)):
        xi, omega = model.rest_state, model.rest_input
        assert np.abs(model.A @ xi + model.B @ omega).max() <= 1e-14
        assert model.C @ xi == pytest.approx(1.0, abs=1e-15)
    paper = first_order(1.6, 0.2)
    assert paper.rest_input[0] == pytest.approx(-1.6 / 0.2, rel=1e-15)
    assert double_integrator(0.7).rest_state.tolist() == [1.0, 0.0]
    assert double_integrator(0.7).rest_input.tolist() == [0.0]


def test_minimum_norm_rest_state_with_two_inputs() -> None:
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.eye(2)
    model = agent_model(A, B, [1.0, 1.0])
    z = np.concatenate([model.rest_state, model.rest_input])
    # the minimum-norm solution is orthogonal to the kernel of [A B; C 0]
    S = np.block([[A, B], [np.array([[1.0, 1.0]]), np.zeros((1, 2))]])
    kernel = np.linalg.svd(S)[2][3:].conj().T
    assert np.abs(S @ z - np.array([0, 0, 1.0])).max() <= 1e-14
    assert np.abs(kernel.conj().T @ z).max() <= 1e-12


def test_velocity_output_cannot_hold_a_position() -> None:
    with pytest.raises(InvalidInputError, match="cannot hold a position"):
        agent_model([[0, 1], [0, 0]], [[0], [1]], [0, 1])


def test_not_stabilizable_is_refused() -> None:
    with pytest.raises(InvalidInputError, match="not stabilizable"):
        agent_model([[1.0, 0.0], [0.0, 0.0]], [[0.0], [1.0]], [0.0, 1.0])
    # an uncontrollable but stable mode is accepted and kept
    model = agent_model([[-2.0, 0.0], [0.0, 0.0]], [[0.0], [1.0]], [0.0, 1.0])
    assert model.uncontrollable == pytest.approx((-2.0,))


def test_team_errors_name_the_agent() -> None:
    good = double_integrator()
    A = [good.A, good.A, np.array([[0, 1], [0, 0.0]])]
    B = [good.B, good.B, np.array([[0], [1.0]])]
    C = [good.C, good.C, np.array([0, 1.0])]
    with pytest.raises(InvalidInputError, match=r"agent 2 \(rover\) cannot hold") as err:
        Team.from_matrices(A, B, C, names=["drone", "drone", "rover"])
    assert err.value.details["nodes"] == [2]
    with pytest.raises(InvalidInputError, match="agent 1") as err:
        Team.from_matrices([good.A, good.A], [good.B, np.ones((3, 1))], [good.C, good.C])
    with pytest.raises(InvalidInputError, match="agent 0 .*not stabilizable"):
        Team.from_matrices([np.diag([1.0, 0.0])], [np.array([[0], [1.0]])], [np.array([0, 1.0])])


def test_wrong_shapes() -> None:
    with pytest.raises(InvalidInputError, match="square"):
        agent_model(np.zeros((2, 3)), np.zeros((2, 1)), [1, 0])
    with pytest.raises(InvalidInputError, match="C must be the position row"):
        agent_model(np.zeros((2, 2)), [[0], [1]], [1, 0, 0])
    with pytest.raises(InvalidInputError, match="dependent input"):
        agent_model(np.zeros((2, 2)), [[1, 2], [1, 2]], [1, 0])
    with pytest.raises(InvalidInputError, match="b = 0"):
        first_order(1.0, 0.0)


def test_homogeneous_team_stores_one_model_and_stacks_blocks() -> None:
    model = double_integrator(0.5)
    team = Team.homogeneous(model, 4)
    assert team.kinds is None and len(team.models) == 1
    A = team.A.toarray()
    for i in range(4):
        assert np.array_equal(A[2 * i : 2 * i + 2, 2 * i : 2 * i + 2], model.A)
    assert np.count_nonzero(A) == 4 * np.count_nonzero(model.A)
    assert team.B.shape == (8, 4) and team.C.shape == (4, 8)
    y = np.array([1 + 2j, 3, -1j, 0.5])
    x = team.at_rest(y)
    assert np.array_equal(team.positions(x), y)
    assert np.abs(team.A @ x + team.B @ np.zeros(4)).max() == 0


def test_heterogeneous_layout_and_components() -> None:
    models = [first_order(0.2, 1.0), double_integrator(), integrator_chain(3)]
    team = Team.of([models[0], models[1], models[2], models[1]])
    assert team.orders.tolist() == [1, 2, 3, 2]
    assert team.state_offsets.tolist() == [0, 1, 3, 6, 8]
    x = np.arange(8.0)
    assert team.positions(x).tolist() == [0.0, 1.0, 3.0, 6.0]
    v = team.component(x, "velocity")
    assert np.isnan(v[0]) and v[1:].real.tolist() == [2.0, 4.0, 7.0]
    assert as_team(team) is team
    with pytest.raises(InvalidInputError, match="size="):
        as_team(models[0])


def test_first_order_team_groups_equal_agents() -> None:
    team = Team.first_order([1.0, 2.0, 1.0], [0.5, 0.5, 0.5])
    assert len(team.models) == 2
    assert team.kind_array[0] == team.kind_array[2] != team.kind_array[1]
