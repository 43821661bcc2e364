"""Problem 1 for teams: the tree closed form, recomputed independently from the returned gain."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from designer import InvalidInputError, formation
from designer.team import AgentModel, Team, agent_model, double_integrator, first_order
from designer.team_custom import (
    predict_agent_graph,
    team_circular_motion,
    team_rigid_formation,
)
from designer.team_design import team_formation, team_hierarchical, verify_tree
from designer.team_simulate import simulate_team

SECTION_VII_A = np.array([1.6, 4.7, 3.0, -0.7, -4.2])
SECTION_VII_B = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
PENTAGON = np.exp(2j * np.pi * np.arange(1, 6) / 5)


# ---------------------------------------------------------------------------
# the paper's agents are a special case, not a second code path


@pytest.mark.parametrize(
    ("topology", "options"),
    [
        ("star", {"eigenvalues": [0, -1, -2, -3, -4]}),
        ("star", {"root": 2}),
        ("line", {}),
        ("tree", {"parent": [-1, 0, 1, 1, 0], "eigenvalues": [0, -1, -2, -3, -0.5]}),
    ],
    ids=["star-eig", "star-root2", "line", "tree"],
)
def test_first_order_team_reproduces_formation(topology: str, options: dict) -> None:
    ref = formation(SECTION_VII_A, SECTION_VII_B, PENTAGON, topology=topology, **options)
    team = Team.first_order(SECTION_VII_A, SECTION_VII_B)
    got = team_formation(team, PENTAGON, topology=topology, **options)
    F_ref, F = ref.gain.toarray(), got.gain.toarray()
    assert np.array_equal(F_ref != 0, F != 0)
    scale = np.abs(F_ref).max()
    assert np.abs(F - F_ref).max() <= 8 * np.finfo(float).eps * scale
    assert np.abs(got.closed_loop.toarray() - ref.closed_loop.toarray()).max() <= 1e-13
    assert got.graph.graph.kind == ref.graph.kind
    assert got.graph.graph.edges == ref.graph.edges
    assert got.verification.converges and ref.verification.converges
    assert got.verification.margin == pytest.approx(ref.verification.margin)


# ---------------------------------------------------------------------------
# independent checks


def _independent_check(design, team: Team, f: np.ndarray, parent: np.ndarray) -> None:
    """Recompute from the returned gain: M x* = 0 with C x* = f, positions only, spectrum."""
    F = design.gain.toarray()
    A = np.zeros((team.states, team.states), complex)
    B = np.zeros((team.states, team.inputs), complex)
    C = np.zeros((team.size, team.states), complex)
    xs = np.zeros(team.states, complex)
    so, io = team.state_offsets, team.input_offsets
    for i in range(team.size):
        m = team.model_of(i)
        s = slice(so[i], so[i + 1])
        A[s, s] = m.A
        B[s, io[i] : io[i + 1]] = m.B
        C[i, s] = m.C
        xs[s] = f[i] * m.rest_state
    M = A + B @ F
    assert np.abs(C @ xs - f).max() <= 1e-12 * np.abs(f).max()
    assert np.linalg.norm(M @ xs) <= 1e-10 * np.linalg.norm(M) * np.linalg.norm(xs)
    # followers use only their parent's position: F[i, j] = 0 off {i, p(i)}, F[i, p] ∝ C_p
    for i in range(team.size):
        rows = slice(io[i], io[i + 1])
        for j in range(team.size):
            block = F[rows, so[j] : so[j + 1]]
            if j == i:
                continue
            if j != parent[i]:
                assert not np.any(block)
                continue
            Cp = team.model_of(j).C
            g = block @ Cp.conj() / np.vdot(Cp, Cp)
            assert np.abs(block - np.outer(g, Cp)).max() <= 1e-12 * max(np.abs(block).max(), 1)
    ev = np.linalg.eigvals(M)
    near_zero = np.abs(ev) < 1e-6
    assert near_zero.sum() == 1
    # the repeated local eigenvalues of a chain split like eps^(1/k): a generous clearance
    assert np.all(ev[~near_zero].real < -0.5)
    assert design.verification.converges
    assert bool(design.graph.position_only.all())


def _random_model(draw) -> AgentModel:
    order = draw(st.integers(1, 3))
    drift = draw(st.lists(st.floats(-2, 2), min_size=order, max_size=order))
    if order == 1:
        b = draw(st.floats(0.3, 3).map(lambda v: v * draw(st.sampled_from([-1, 1]))))
        return first_order(drift[0], b)
    A = np.diag(np.ones(order - 1), 1)
    A[-1, :] = drift  # drift and damping on the last row
    B = np.zeros((order, 1))
    B[-1, 0] = draw(st.floats(0.5, 2))
    C = np.zeros(order)
    C[0] = 1.0
    C[1] = draw(st.sampled_from([0.0, 0.5]))  # a position output that mixes in velocity
    return agent_model(A, B, C, name=f"order{order}")


@st.composite
def teams(draw, max_agents: int = 6):
    N = draw(st.integers(1, max_agents))
    distinct = [_random_model(draw) for _ in range(draw(st.integers(1, 3)))]
    models = [distinct[draw(st.integers(0, len(distinct) - 1))] for _ in range(N)]
    team = Team.of(models)
    parent = np.full(N, -1, dtype=np.int64)
    for i in range(1, N):
        parent[i] = draw(st.integers(0, i - 1))
    re = draw(st.lists(st.floats(-3, 3), min_size=N, max_size=N))
    im = draw(st.lists(st.floats(-3, 3), min_size=N, max_size=N))
    f = np.array(re) + 1j * np.array(im)
    f[np.abs(f) < 0.2] += 1.0
    return team, f, parent


@settings(max_examples=30)
@given(teams())
def test_random_heterogeneous_teams(data) -> None:
    team, f, parent = data
    design = team_formation(team, f, topology="tree", parent=parent)
    _independent_check(design, team, f, parent)


@settings(max_examples=12)
@given(teams(max_agents=4), st.integers(0, 2**31 - 1))
def test_trajectories_reach_c_f_against_an_ode_solve(data, seed: int) -> None:
    team, f, parent = data
    design = team_formation(team, f, topology="tree", parent=parent)
    rng = np.random.default_rng(seed)
    x0 = rng.normal(size=team.states) + 1j * rng.normal(size=team.states)
    t = np.linspace(0, 40, 21)
    traj = simulate_team(design, x0, t)
    M = design.closed_loop.toarray()
    ref = solve_ivp(
        lambda _t, x: M @ x, (0, 40), x0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t
    )
    assert np.abs(ref.y.T - traj.states).max() <= 1e-8 * max(1.0, np.abs(ref.y).max())
    c = traj.coefficient
    assert c is not None
    y_end = ref.y[:, -1]
    C = team.C.toarray()
    assert np.abs(C @ y_end - c * f).max() <= 1e-6 * max(1.0, np.abs(x0).max())


def test_large_team_verified_by_structure() -> None:
    N = 3000
    team = Team.homogeneous(double_integrator(0.1), N)
    rng = np.random.default_rng(1)
    f = rng.normal(size=N) + 1j * rng.normal(size=N)
    parent = np.r_[-1, rng.integers(0, np.arange(1, N))]
    design = team_formation(team, f, topology="tree", parent=parent)
    v = design.verification
    assert v.converges and v.method == "structure"
    assert v.formation_residual <= 1e-14
    assert len(design.local_gains) == 2  # one assign for the followers, one for the root
    assert design.graph.edge_count == N - 1 and bool(design.graph.position_only.all())
    # M x* recomputed here, from the returned sparse gain
    M = team.A + team.B @ design.gain
    xs = team.at_rest(f)
    assert np.linalg.norm(M @ xs) <= 1e-12 * np.linalg.norm(xs)


def _verify(design, M):
    return verify_tree(
        design.team,
        design.gain,
        sp.csr_array(M),
        design.formation,
        design.parent,
        design.root,
        design.local_gains,
        design.gain_of,
        design.verification.tolerance,
    )[0]


def test_the_verifier_refuses_broken_loops() -> None:
    team = Team.homogeneous(double_integrator(), 4)
    f = np.array([1, 2j, -1, 1 + 1j])
    design = team_formation(team, f)
    M = design.closed_loop.toarray()
    assert _verify(design, M).converges
    off = M.copy()
    off[3, 4] = 0.1  # agent 1 listens to agent 2: not block triangular
    assert not _verify(design, off).converges
    unstable = M.copy()
    unstable[3, 3] += 3.5  # agent 1's own loop made unstable
    bad = _verify(design, unstable)
    assert not bad.converges and "not certified stable" in " ".join(bad.notes)
    drift = M.copy()
    drift[5, 0] *= 1.01  # agent 2 aims at the wrong place: M x* ≠ 0
    assert not _verify(design, drift).converges


def test_eigenvalue_options_and_errors() -> None:
    team = Team.of([double_integrator(), first_order(1.0, 2.0), double_integrator()])
    f = np.array([1.0, 2.0, 3.0])
    d = team_formation(team, f, eigenvalues=[[0, -3], -2, [-1, -4]])
    assert sorted(d.eigenvalues().real.tolist()) == [-4, -3, -2, -1, 0]
    d2 = team_formation(team, f, eigenvalues={"double_integrator": [-2, -5]})
    assert sorted(d2.eigenvalues().real.tolist()) == [-5, -2, -2, -1, 0]
    with pytest.raises(InvalidInputError, match="exactly one of its eigenvalues is 0"):
        team_formation(team, f, eigenvalues=[[-1, -3], -2, [-1, -4]])
    with pytest.raises(InvalidInputError, match="needs 2 eigenvalue"):
        team_formation(team, f, eigenvalues=[[0, -3], -2, [-1]])
    with pytest.raises(InvalidInputError, match=r"f is zero at node\(s\) \[0\]"):
        team_formation(team, [0, 1, 2])
    with pytest.raises(InvalidInputError, match="topology"):
        team_formation(team, f, topology="cycle")


def test_hierarchical_is_a_tree_of_trees() -> None:
    team = Team.homogeneous(double_integrator(0.2), 9)
    f = np.exp(2j * np.pi * np.arange(9) / 9) * (1 + np.arange(9) / 9)
    groups = [[0, 1, 2], [3, 4, 5], [6, 7, 8]]
    d = team_hierarchical(team, f, groups, group_topology="line")
    assert d.verification.converges
    assert d.parent.tolist() == [-1, 0, 1, 0, 3, 4, 0, 6, 7]
    _independent_check(d, team, f, d.parent)
    with pytest.raises(InvalidInputError, match="partition"):
        team_hierarchical(team, f, [[0, 1], [2, 3]])


def test_custom_eigenstructure_and_theorem_2_block_by_block() -> None:
    team = Team.of([double_integrator(), first_order(0.5, 1.0), double_integrator(0.3)])
    f = np.array([1.0, 1j, -1.0])
    tree = team_formation(team, f, eigenvalues=[[0, -1], -2, [-3, -4]])
    lam, V = np.linalg.eig(tree.closed_loop.toarray())
    predicted = predict_agent_graph(team, lam, V)
    custom = team_formation(team, f, topology="custom", eigenvalues=lam, eigenvectors=V)
    assert custom.verification.converges
    # the same eigenstructure gives the same closed loop whatever computed it (Theorem 2)
    assert np.abs(custom.closed_loop.toarray() - tree.closed_loop.toarray()).max() <= 1e-9
    assert predicted.graph.edges == tree.graph.graph.edges == custom.graph.graph.edges
    assert predicted.position_only.tolist() == tree.graph.position_only.tolist()


def test_graph_reports_state_components_when_not_position_only() -> None:
    team = Team.homogeneous(double_integrator(), 2)
    M = team.A.toarray().astype(complex)
    M[3, 1] = -1.0  # agent 1 reads agent 0's velocity
    from designer.team_graph import agent_graph

    g = agent_graph(team, M)
    assert g.edge_count == 1 and not g.position_only[0]
    assert g.components(0) == ("velocity",)


def test_problems_2_and_3() -> None:
    team = Team.first_order(SECTION_VII_A, SECTION_VII_B)
    rigid = team_rigid_formation(team, PENTAGON, 5.0)
    assert rigid.problem == "rigid" and rigid.verification.converges
    circ = team_circular_motion(team, PENTAGON, 1.0)
    assert circ.problem == "circular" and circ.verification.converges
    mixed = Team.of([first_order(), double_integrator(), first_order()])
    with pytest.raises(InvalidInputError, match=r"Agent\(s\) \[1\] are not first order"):
        team_rigid_formation(mixed, [1, 2, 3], 1.0)


@pytest.mark.parametrize(
    "agents",
    [
        Team.homogeneous(double_integrator(damping=0.2), 5),
        double_integrator(),
        [double_integrator(), first_order(-1.0, 1.0)] * 2 + [double_integrator()],
    ],
    ids=["team", "model", "list of models"],
)
def test_a_team_given_to_a_first_order_function_names_the_team_function(agents) -> None:
    """``formation(team, f)`` says which function designs a team, instead of 'b is missing'."""
    f = np.exp(2j * np.pi * np.arange(5) / 5)
    with pytest.raises(InvalidInputError, match="team_formation"):
        formation(agents, f)
