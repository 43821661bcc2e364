"""One API: the library's own names, and every historical call form giving the same answer.

The public functions take the client's and the wire's names (``agents``, ``formation``,
``size``, ``gain``, ``t_final``/``samples``, ``positions``, ``allowed_links``;
tests/clients/test_one_api.py pins them to the client).  The forms they took before —
``formation(a, b, f)``, ``rigid_formation(a, b, f, d)``, ``repair(A, B, design, forbidden)``,
``simulate(design, x0, t)``, ``affine_formation(P, a=, b=, allowed=)``, ``link_failures(M,
f, A=)`` — are translated by designer/_compat.py; here each old form is called next to the
new one and the answers compared number for number.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import designer
from designer import Agents, as_agents
from designer._compat import historical
from designer.errors import InvalidInputError

A5 = np.array([1.6, 4.7, 3.0, -0.7, -4.2])
B5 = np.array([0.2, 1.5, -0.5, -3.3, -3.7])
F5 = np.exp(2j * np.pi * np.arange(1, 6) / 5)
EXAMPLE2_V = np.array(
    [[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1], [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]],
    float,
)


def _dense(x):
    return x.toarray() if hasattr(x, "toarray") else np.asarray(x)


def _same(one, other):
    """The same design: the same gain (bit for bit), graph and verdict."""
    np.testing.assert_array_equal(_dense(one.gain), _dense(other.gain))
    assert one.graph.edges == other.graph.edges
    assert one.verification.converges == other.verification.converges


#: the agents, in every form the library (and the client) accepts
AGENT_FORMS = {
    "pair": lambda: (A5, B5),
    "list pair": lambda: [A5.tolist(), B5.tolist()],
    "mapping": lambda: {"a": A5, "b": B5},
    "wire mapping": lambda: {"kind": "diagonal", "a": A5, "b": B5},
    "Agents": lambda: as_agents(A5, B5),
}


@pytest.mark.parametrize("form", sorted(AGENT_FORMS))
def test_every_form_of_the_agents_gives_the_same_design(form):
    reference = designer.formation(A5, B5, F5, topology="star", margin=2.0)
    _same(designer.formation(AGENT_FORMS[form](), F5, topology="star", margin=2.0), reference)


def test_full_matrices_come_as_a_pair_too():
    A, B = np.diag(A5), np.diag(B5)
    old = designer.formation(A, B, F5, topology="custom", eigenvalues=[0, -1, -2, -3, -4],
                             eigenvectors=np.column_stack([F5, np.eye(5)[:, 1:]]))  # fmt: skip
    new = designer.formation({"A": A, "B": B}, F5, topology="custom",
                             eigenvalues=[0, -1, -2, -3, -4],
                             eigenvectors=np.column_stack([F5, np.eye(5)[:, 1:]]))  # fmt: skip
    _same(new, old)
    assert not as_agents((A, B)).is_diagonal


FORMATION_FORMS = [
    lambda: designer.formation(A5, B5, F5, topology="line"),
    lambda: designer.formation(A5, B5, f=F5, topology="line"),
    lambda: designer.formation(a_or_A=A5, b_or_B=B5, f=F5, topology="line"),
    lambda: designer.formation(as_agents(A5, B5), None, F5, topology="line"),
    lambda: designer.formation(agents=(A5, B5), formation=F5, topology="line"),
]


@pytest.mark.parametrize("call", range(len(FORMATION_FORMS)))
def test_historical_formation_forms(call):
    _same(FORMATION_FORMS[call](), designer.formation((A5, B5), F5, topology="line"))


def test_rigid_and_circular_forms():
    new = designer.rigid_formation((A5, B5), F5, 2.5)
    for old in (
        designer.rigid_formation(A5, B5, F5, 2.5),
        designer.rigid_formation(A5, B5, F5, d=2.5),
        designer.rigid_formation(a=A5, b=B5, f=F5, d=2.5),
        designer.rigid_formation((A5, B5), F5, size=2.5),
    ):
        _same(old, new)
        assert old.extras["size"] == new.extras["size"] == 2.5
    circling = designer.circular_motion((A5, B5), F5, 0.5, target=True)
    _same(designer.circular_motion(A5, B5, F5, 0.5, target=True), circling)


def test_hierarchical_forms():
    rng = np.random.default_rng(0)
    a, b = rng.uniform(-1, 2, 12), rng.uniform(0.5, 2, 12)
    f = np.exp(2j * np.pi * np.arange(12) / 12)
    groups = [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11]]
    _same(designer.hierarchical(a, b, f, groups=groups),
          designer.hierarchical((a, b), f, groups=groups))  # fmt: skip


def test_repair_forms():
    design = designer.assign(np.zeros((5, 5)), np.eye(5), [0, -1, -2, -3, -4], EXAMPLE2_V)
    agents = (np.zeros(5), np.ones(5))
    new = designer.repair(agents, design, [(3, 1)])
    for old in (
        designer.repair(np.zeros(5), np.ones(5), design, [(3, 1)]),
        designer.repair(A=np.zeros(5), B=np.ones(5), design_or_gain=design, forbidden=[(3, 1)]),
        designer.repair(np.zeros(5), np.ones(5), design_or_gain=design, forbidden=[(3, 1)]),
    ):
        np.testing.assert_array_equal(old.gain, new.gain)
        assert old.verification.converges and new.verification.converges
    assert new.gain[1, 3] == 0.0
    # a design carries its agents: None (or the historical None, None) takes them
    star = designer.formation((A5, B5), F5)
    own = designer.repair(None, star, [(0, 1)])
    np.testing.assert_array_equal(own.gain, designer.repair(None, None, star, [(0, 1)]).gain)


def test_simulate_forms_and_the_wire_grid():
    design = designer.formation((A5, B5), F5, topology="star")
    x0 = np.arange(5) + 1j
    grid = np.linspace(0.0, 8.0, 33)
    new = designer.simulate(design, x0, 8.0, samples=33)
    np.testing.assert_array_equal(new.times, grid)  # the wire's linspace(0, t_final, samples)
    for old in (designer.simulate(design, x0, grid), designer.simulate(design, x0, t=grid)):
        np.testing.assert_array_equal(old.states, new.states)
    assert designer.simulate(design, x0, 8.0).times.size == 201  # the wire's default
    with pytest.raises(InvalidInputError, match="samples= goes with a final time"):
        designer.simulate(design, x0, grid, samples=33)
    for bad in (0.0, -1.0, float("inf"), True):
        with pytest.raises(InvalidInputError, match="t_final must be"):
            designer.simulate(design, x0, bad)
    for count in (1, 2.5, True):
        with pytest.raises(InvalidInputError, match="samples must be an integer"):
            designer.simulate(design, x0, 8.0, samples=count)


def test_affine_forms():
    P = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.0], [2, 1, 0]])
    a, b = np.full(6, -0.5), np.full(6, 2.0)
    links = [(s, t) for s in range(6) for t in range(6) if s != t]
    new = designer.affine_formation(P, agents=(a, b), allowed_links=links, leaders=[0, 1, 2, 3])
    for old in (
        designer.affine_formation(P, a=a, b=b, allowed=links, leaders=[0, 1, 2, 3]),
        designer.affine_formation(P=P, a=a, b=b, allowed=links, leaders=[0, 1, 2, 3]),
        designer.affine_formation(P, agents={"a": a, "b": b}, allowed_links=links,
                                  leaders=[0, 1, 2, 3]),  # fmt: skip
        designer.affine_formation(P, agents=as_agents(a, b), allowed_links=links,
                                  leaders=[0, 1, 2, 3]),  # fmt: skip
    ):
        np.testing.assert_array_equal(_dense(old.gain), _dense(new.gain))
    # one of the pair alone: the other keeps its default (a = 0 or b = 1)
    only_a = designer.affine_formation(P, a=a, leaders=[0, 1, 2, 3])
    np.testing.assert_array_equal(
        _dense(only_a.gain),
        _dense(designer.affine_formation(P, agents=(a, None), leaders=[0, 1, 2, 3]).gain),
    )


def _same_study(one, other):
    for field in ("links", "sets", "status", "distance", "margin"):
        np.testing.assert_array_equal(getattr(one, field), getattr(other, field))


def test_link_failure_forms():
    design = designer.formation((A5, B5), F5, topology="line")
    M, A = design.closed_loop, np.diag(A5)
    new = designer.link_failures(design, k=2)
    for old in (
        designer.link_failures(M, F5, k=2),
        designer.link_failures(M, f=F5, k=2),
        designer.link_failures((M, F5), k=2),
    ):
        _same_study(old, new)
    with_a = designer.link_failures((M, F5, A), k=1)
    _same_study(designer.link_failures(M, F5, A=A, k=1), with_a)
    with pytest.raises(InvalidInputError, match="give f"):
        designer.link_failures(M, k=1)


def test_graph_pairs_are_its_edges():
    graph = designer.formation((A5, B5), F5, topology="star").graph
    assert graph.pairs == graph.edges == [(0, 1), (0, 2), (0, 3), (0, 4)]


def test_signatures_show_the_new_names():
    names = {
        "formation": ["agents", "formation"],
        "rigid_formation": ["agents", "formation", "size"],
        "circular_motion": ["agents", "formation", "rate"],
        "hierarchical": ["agents", "formation"],
        "design_topology": ["agents", "formation"],
        "choose_eigenvalues": ["agents", "eigenvectors"],
        "convex_repair": ["agents", "gain", "formation", "forbidden"],
        "repair": ["agents", "gain", "forbidden"],
        "simulate": ["design", "x0", "t_final"],
        "affine_formation": ["positions"],
        "link_failures": ["design"],
    }
    for name, head in names.items():
        params = inspect.signature(getattr(designer, name)).parameters.values()
        positional = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
        assert positional == head, name


def test_the_translation_refuses_what_python_would():
    @historical("a, b, f", agents="a, b", formation="f")
    def design(agents, formation, *, margin=1.0):
        """Echo."""
        return agents, formation, margin

    assert design(1, 2, 3) == ((1, 2), 3, 1.0)
    assert design(1, 2, f=3, margin=2.0) == ((1, 2), 3, 2.0)
    assert design((1, 2), 3) == ((1, 2), 3, 1.0)
    with pytest.raises(TypeError, match="at most 3 positional"):
        design(1, 2, 3, 4)
    with pytest.raises(TypeError, match="multiple values for argument 'f'"):
        design(1, 2, 3, f=3)
    with pytest.raises(TypeError, match="multiple values for argument 'agents'"):
        design(1, 2, 3, agents=(1, 2))
    assert list(inspect.signature(design).parameters) == ["agents", "formation", "margin"]
    assert design.__doc__ == "Echo." and design.__name__ == "design"
    with pytest.raises(ValueError, match="not in"):
        historical("a, b", agents="a, c")


def test_agents_that_are_not_a_pair_are_refused():
    with pytest.raises(InvalidInputError, match=r"b \(or B\) is missing"):
        as_agents([1.0, 2.0])  # the two numbers of one vector, not a pair
    with pytest.raises(InvalidInputError, match="got keys"):
        as_agents({"a": A5})
    assert isinstance(as_agents(Agents(a=A5, b=B5)), Agents)


def test_team_forms():
    team = designer.Team.homogeneous(designer.double_integrator(damping=0.2), 5)
    new = designer.team_formation(team, F5, topology="line")
    old = designer.team_formation(team, f=F5, topology="line")
    np.testing.assert_array_equal(_dense(old.gain), _dense(new.gain))
    groups = [[0, 1, 2], [3, 4]]
    np.testing.assert_array_equal(
        _dense(designer.team_hierarchical(team, f=F5, groups=groups).gain),
        _dense(designer.team_hierarchical(team, F5, groups).gain),
    )
    first = designer.Team.homogeneous(designer.first_order(), 5)
    _same(designer.team_rigid_formation(first, f=F5, d=2.0),
          designer.team_rigid_formation(first, F5, size=2.0))  # fmt: skip
    _same(designer.team_circular_motion(first, f=F5, rate=0.5),
          designer.team_circular_motion(first, F5, 0.5))  # fmt: skip
    P = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.0]])
    model = designer.double_integrator(damping=0.3)
    np.testing.assert_array_equal(
        _dense(designer.affine_team_formation(P=P, team=model).gain),
        _dense(designer.affine_team_formation(P, model).gain),
    )
