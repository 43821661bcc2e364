"""The paper's worked examples as ready-to-send request bodies (docs/theory.md §11).

Each :class:`Example` names the endpoint it is for and a body in the wire
format; ``GET /v1/examples`` lists them and the OpenAPI document shows them
on every request model.  Indices are 0-based: the paper's agent 1 is 0.
Plain Python data only (no numpy), so the bodies are exactly what a client
would send.
"""

from __future__ import annotations

import cmath
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Example", "EXAMPLES", "examples_for", "first_example"]


@dataclass(frozen=True)
class Example:
    """A named request body for one endpoint."""

    name: str
    endpoint: str
    description: str
    body: dict[str, Any] = field(default_factory=dict)


def _cplx(values: list[complex]) -> dict[str, list[float]]:
    return {"re": [float(v.real) for v in values], "im": [float(v.imag) for v in values]}


def _cmat(rows: list[list[complex]]) -> dict[str, Any]:
    return {
        "format": "dense",
        "re": [[float(v.real) for v in row] for row in rows],
        "im": [[float(v.imag) for v in row] for row in rows],
    }


def _columns(*columns: list[complex]) -> list[list[complex]]:
    """Rows of the matrix whose columns are given (the paper lists eigenvectors as columns)."""
    return [list(row) for row in zip(*columns, strict=True)]


def _eye(n: int) -> list[list[float]]:
    return [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]


def _zeros(n: int) -> list[list[float]]:
    return [[0.0] * n for _ in range(n)]


def _diag(values: list[float]) -> list[list[float]]:
    n = len(values)
    return [[values[i] if i == j else 0.0 for j in range(n)] for i in range(n)]


# w^k = e^{2πjk/5} for the paper's agent k = 1..5
W5 = [cmath.exp(2j * cmath.pi * k / 5) for k in range(1, 6)]

SQUARE_F = [1, 1j, -1, -1j]
SQUARE_V = _columns(SQUARE_F, [1, 1, 0, 0], [0, 1, 1, 0], [0, 0, 1, 0])
COUPLED_A = [[0, 0.5, 0, 0], [0, 0, 0, 0], [-0.5, 0, 0, 0], [0, 0, 2, 0]]
CONSENSUS_V = _columns([1, 1, 1, 1], [1, 1, 0, 1], [1, 0, 0, 1], [0, 0, 1, -1])
CONSENSUS_FAST_V = _columns([1, 1, 1, 1], [1, 1, 0, 1], [1, 0, 0, 1], [0, 0, 0.5, -1])
EXAMPLE2_V = [
    [1, 0, 0, 0, 0],
    [1, 1, 0, 0, 1],
    [1, 0, 1, 1, -1],
    [1, 0, 0, 1, 0],
    [1, 0, 1, 0, 1],
]
SEC7_A = [1.6, 4.7, 3.0, -0.7, -4.2]
SEC7_B = [0.2, 1.5, -0.5, -3.3, -3.7]
PENTAGON_V = _columns(W5, [-1, 1, -2, -2, -2], [0, 0, -1, 0, 0], [0, 0, 1, -1, -2], [0, 0, 0, 0, 1])

PAPER_X0 = [1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j]  # Section VII's initial positions
ENCIRCLE_X0 = [1 - 0.5j, -2 + 2j, -2 + 1j, -1 + 1j, -1j, 1 + 1j]
SEC7_AGENTS = {"kind": "diagonal", "a": SEC7_A, "b": SEC7_B}
DECAGON = [cmath.exp(2j * cmath.pi * k / 10) for k in range(10)]


# formations in 3-D (docs/theory.md §13): drones with pinned leaders
TETRAHEDRON = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]]
TETRAHEDRON_10 = TETRAHEDRON + [
    [(p[k] + q[k]) / 2 for k in range(3)]
    for i, p in enumerate(TETRAHEDRON)
    for q in TETRAHEDRON[i + 1 :]
]  # the 4 vertices and the 6 edge midpoints
OCTAHEDRON_14 = [
    [2.0, 0.0, 0.0], [-2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, -2.0, 0.0], [0.0, 0.0, 2.0],
    [0.0, 0.0, -2.0],
] + [
    [2 * sx / 3, 2 * sy / 3, 2 * sz / 3] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)
]  # the 6 vertices and the 8 face centres
QUARTER_TURN_Z = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]

EXAMPLES: list[Example] = [
    Example(
        "square",
        "/v1/assign",
        "Example 1(i): four single integrators, square formation f = (1, j, −1, −j), "
        "eigenvalues 0, −1, −2, −3; the graph has a spanning tree rooted at agent 3.",
        {
            "A": _zeros(4),
            "B": _eye(4),
            "eigenvalues": [0.0, -1.0, -2.0, -3.0],
            "eigenvectors": _cmat(SQUARE_V),
        },
    ),
    Example(
        "square_coupled",
        "/v1/assign",
        "Section IV.A: Example 1(i) with physically coupled agents; the gain cancels the "
        "coupling and the closed loop equals Example 1(i)'s.",
        {
            "A": COUPLED_A,
            "B": _eye(4),
            "eigenvalues": [0.0, -1.0, -2.0, -3.0],
            "eigenvectors": _cmat(SQUARE_V),
        },
    ),
    Example(
        "consensus",
        "/v1/assign",
        "Example 1(ii): consensus f = 1 with eigenvalues 0, −1, −3, −4; a real gain F₂ "
        "with a strongly connected graph.",
        {
            "A": _zeros(4),
            "B": _eye(4),
            "eigenvalues": [0.0, -1.0, -3.0, -4.0],
            "eigenvectors": [[float(v) for v in row] for row in CONSENSUS_V],
        },
    ),
    Example(
        "consensus_fast",
        "/v1/assign",
        "Example 1(ii), faster: λ₂ = −2 and v₄ = (0, 0, 1/2, −1) give F₂' with the same zeros.",
        {
            "A": _zeros(4),
            "B": _eye(4),
            "eigenvalues": [0.0, -2.0, -3.0, -4.0],
            "eigenvectors": [[float(v) for v in row] for row in CONSENSUS_FAST_V],
        },
    ),
    Example(
        "example2",
        "/v1/assign",
        "Example 2: five-agent consensus with eigenvalues 0, −1, −2, −3, −4 (before the "
        "repair of entry (2,4), 0-based (1,3)).",
        {
            "A": _zeros(5),
            "B": _eye(5),
            "eigenvalues": [0.0, -1.0, -2.0, -3.0, -4.0],
            "eigenvectors": [[float(v) for v in row] for row in EXAMPLE2_V],
        },
    ),
    Example(
        "pentagon",
        "/v1/assign",
        "Section VII: five heterogeneous agents A = diag(1.6, 4.7, 3.0, −0.7, −4.2), "
        "B = diag(0.2, 1.5, −0.5, −3.3, −3.7), regular pentagon, eigenvalues 0, −1, −2, −3, −4.",
        {
            "A": _diag(SEC7_A),
            "B": _diag(SEC7_B),
            "eigenvalues": [0.0, -1.0, -2.0, -3.0, -4.0],
            "eigenvectors": _cmat(PENTAGON_V),
        },
    ),
    Example(
        "pentagon_formation",
        "/v1/formations",
        "Section VII: the scalable pentagon as Problem 1 with the paper's eigenstructure "
        "(topology custom), simulated from the paper's x(0).",
        {
            "agents": SEC7_AGENTS,
            "formation": _cplx(W5),
            "topology": "custom",
            "eigenvalues": [0.0, -1.0, -2.0, -3.0, -4.0],
            "eigenvectors": _cmat(PENTAGON_V),
            "simulate": {"x0": _cplx(PAPER_X0), "t_final": 10.0, "samples": 101},
        },
    ),
    Example(
        "pentagon_star",
        "/v1/formations",
        "Section III.A: a star topology rooted at agent 0 for the pentagon on the Section VII "
        "agents: O(n), answered sparse.",
        {"agents": SEC7_AGENTS, "formation": _cplx(W5), "topology": "star", "margin": 1.0},
    ),
    Example(
        "pentagon_star_link_failures",
        "/v1/studies/link-failures",
        "Section III.A's star for the pentagon: what every single and double link failure "
        "does (an agent cut from the root goes to 0; the rest keep their places).",
        {
            "design": {
                "endpoint": "/v1/formations",
                "body": {"agents": SEC7_AGENTS, "formation": _cplx(W5), "topology": "star"},
            },
            "k": 2,
            "worst": 3,
        },
    ),
    Example(
        "rigid_pentagon",
        "/v1/formations/rigid",
        "Section VII: the rigid pentagon of size d = 5 (eigenvalues 0, 0, −1, −2, −3; "
        "2-rooted at agents 0 and 1), simulated with the leaders' nonlinear law.",
        {
            "agents": SEC7_AGENTS,
            "formation": _cplx(W5),
            "size": 5.0,
            "eigenvalues": [0.0, 0.0, -1.0, -2.0, -3.0],
            "simulate": {"x0": _cplx(PAPER_X0), "t_final": 20.0, "samples": 201},
        },
    ),
    Example(
        "target_encircling",
        "/v1/formations/circular",
        "Section VII: five agents circle a static target (appended as agent 5) at rate 1 "
        "(eigenvalues 0, j, −1, −2, −3, −4).",
        {
            "agents": SEC7_AGENTS,
            "formation": _cplx(W5),
            "rate": 1.0,
            "target": True,
            "eigenvalues": {"re": [0.0, 0.0, -1.0, -2.0, -3.0, -4.0], "im": [0.0, 1.0, 0, 0, 0, 0]},
            "simulate": {"x0": _cplx(ENCIRCLE_X0), "t_final": 20.0, "samples": 201},
        },
    ),
    Example(
        "hierarchical_decagon",
        "/v1/hierarchical",
        "Section V: ten heterogeneous agents (the Section VII agents twice) in two groups led "
        "by agents 0 and 5, local stars and a star between the leaders (Erratum 1 fixed).",
        {
            "agents": {"kind": "diagonal", "a": SEC7_A * 2, "b": SEC7_B * 2},
            "formation": _cplx(DECAGON),
            "groups": [[0, 1, 2, 3, 4], [5, 6, 7, 8, 9]],
            "local": "star",
            "leaders": "star",
        },
    ),
    Example(
        "repair_example2",
        "/v1/repair",
        "Example 2's repair: agent 1 must not use agent 3 (paper's entry (2,4)); the "
        "pseudo-inverse repair gives F̂₂ = (1.8571, −1.4286, 0.8571, 0, −1.2857) and "
        "eigenvalues 0, −1.4286, −2, −3, −4.",
        {
            "agents": {"kind": "diagonal", "a": [0.0] * 5, "b": [1.0] * 5},
            "gain": [
                [0.0, 0.0, 0.0, 0.0, 0.0],
                [2.5, -1.0, 1.5, -1.5, -1.5],
                [2.0, 0.0, -3.0, 0.0, 1.0],
                [3.0, 0.0, 0.0, -3.0, 0.0],
                [3.0, 0.0, 1.0, -1.0, -3.0],
            ],
            "eigenvalues": [0.0, -1.0, -2.0, -3.0, -4.0],
            "eigenvectors": [[float(v) for v in row] for row in EXAMPLE2_V],
            "forbidden": [{"source": 3, "target": 1}],
            "method": "pseudoinverse",
        },
    ),
    Example(
        "eigenvalues_example2",
        "/v1/topology/eigenvalues",
        "docs/theory.md §6 on Example 2's eigenvectors: asking for no edge 3 → 1 (paper's "
        "entry (2,4)) forces λ₁ = λ₄; the smallest gain with rate 1.",
        {
            "agents": {"kind": "diagonal", "a": [0.0] * 5, "b": [1.0] * 5},
            "eigenvectors": [[float(v) for v in row] for row in EXAMPLE2_V],
            "zero_edges": [{"source": 3, "target": 1}],
            "objective": "gain",
            "margin": 1.0,
        },
    ),
    Example(
        "design_consensus",
        "/v1/topology/design",
        "Consensus of Example 2's five integrators without the edge 3 → 1, designed from the "
        "allowed graph and certified (Gershgorin) at rate 0.5.",
        {
            "agents": {"kind": "diagonal", "a": [0.0] * 5, "b": [1.0] * 5},
            "formation": [1.0] * 5,
            "forbidden_edges": [{"source": 3, "target": 1}],
            "alpha": 0.5,
        },
    ),
    Example(
        "simulate_pentagon",
        "/v1/simulate",
        "The Section VII pentagon (Fig. 2) simulated from the paper's x(0).",
        {
            "design": {
                "endpoint": "/v1/formations",
                "body": {
                    "agents": SEC7_AGENTS,
                    "formation": _cplx(W5),
                    "topology": "custom",
                    "eigenvalues": [0.0, -1.0, -2.0, -3.0, -4.0],
                    "eigenvectors": _cmat(PENTAGON_V),
                },
            },
            "x0": _cplx(PAPER_X0),
            "t_final": 10.0,
            "samples": 101,
        },
    ),
    Example(
        "team_pentagon",
        "/v1/formations",
        "Five double integrators (position and velocity, drag 0.2) brought into the regular "
        "pentagon by a star: each follower uses only the leader's position (docs/teams.md).",
        {
            "agents": {
                "kind": "team",
                "models": [{"kind": "double_integrator", "damping": 0.2}],
                "count": 5,
            },
            "formation": _cplx(W5),
            "topology": "star",
        },
    ),
    Example(
        "mixed_team",
        "/v1/formations",
        "A mixed team on a tree: two of the paper's first-order agents (one unstable), three "
        "double integrators and a jerk-controlled triple integrator; followers use their "
        "parent's position only.",
        {
            "agents": {
                "kind": "team",
                "models": [
                    {"kind": "first_order", "name": "scalar", "a": 1.6, "b": 0.2},
                    {"kind": "double_integrator", "name": "drone"},
                    {"kind": "double_integrator", "name": "rover", "damping": 0.5},
                    {"kind": "integrator_chain", "name": "arm", "order": 3, "damping": 0.3},
                    {"kind": "first_order", "name": "scalar2", "a": -0.7, "b": -3.3},
                ],
                "kinds": [0, 1, 2, 3, 4, 1],
            },
            "formation": _cplx([*W5, 0.5j]),
            "topology": "tree",
            "parent": [-1, 0, 0, 1, 2, 4],
        },
    ),
    Example(
        "team_hierarchical",
        "/v1/hierarchical",
        "Nine double integrators in three groups: members follow their group's leader, leaders "
        "the first leader, one tree of trees (docs/teams.md).",
        {
            "agents": {
                "kind": "team",
                "models": [{"kind": "double_integrator", "damping": 0.2}],
                "count": 9,
            },
            "formation": _cplx([cmath.exp(2j * cmath.pi * k / 9) * (1 + k / 9) for k in range(9)]),
            "groups": [[0, 1, 2], [3, 4, 5], [6, 7, 8]],
            "local": "line",
        },
    ),
    Example(
        "predict_square",
        "/v1/topology/predict",
        "Theorem 2: the graph of Example 1(i) predicted from its eigenstructure alone, "
        "without computing a gain.",
        {"eigenvalues": [0.0, -1.0, -2.0, -3.0], "eigenvectors": _cmat(SQUARE_V)},
    ),
    Example(
        "predict_example2",
        "/v1/topology/predict",
        "Theorem 2 on Example 2: the edge 3 → 1 (paper's entry (2,4)) is present.",
        {
            "eigenvalues": [0.0, -1.0, -2.0, -3.0, -4.0],
            "eigenvectors": [[float(v) for v in row] for row in EXAMPLE2_V],
        },
    ),
    Example(
        "tetrahedron_drones",
        "/v1/formations/affine",
        "Ten drones (a tetrahedron's vertices and edge midpoints) in 3-D: four leaders pinned "
        "at the tetrahedron scaled by 3 and lifted 10 m, so the whole team reaches that copy.",
        {
            "positions": TETRAHEDRON_10,
            "leaders": [0, 1, 2, 3],
            "pose": {"scale": 3.0, "translation": [0.0, 0.0, 10.0]},
            "leader_gain": 2.0,
            "initial_positions": [[float(i % 5), float(i // 5), 0.0] for i in range(10)],
        },
    ),
    Example(
        "octahedron_drones",
        "/v1/formations/affine",
        "Fourteen drones (an octahedron's vertices and face centres) in 3-D, anchors chosen "
        "automatically, leaders pinned at the octahedron turned a quarter about z, doubled "
        "and lifted 20 m.",
        {
            "positions": OCTAHEDRON_14,
            "pose": {"scale": 2.0, "rotation": QUARTER_TURN_Z, "translation": [0.0, 0.0, 20.0]},
            "initial_positions": [[float(i % 7), float(i // 7), 0.0] for i in range(14)],
            "simulate": {"t_final": 30.0, "samples": 31},
        },
    ),
]


def examples_for(endpoint: str) -> list[Example]:
    """The examples whose body is for ``endpoint``."""
    return [e for e in EXAMPLES if e.endpoint == endpoint]


def first_example(endpoint: str) -> dict[str, Any]:
    """The first example body for ``endpoint`` (for a request model's schema)."""
    found = examples_for(endpoint)
    return found[0].body if found else {}
