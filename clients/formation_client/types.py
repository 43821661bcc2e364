"""Typed results of the clients: the service's answers with numpy arrays in them.

Every result keeps the decoded JSON document in ``raw`` (arrays decoded), so
fields added to the service later are reachable before the client names them.
Matrices are :class:`numpy.ndarray` (dense answers) or
:class:`scipy.sparse.csr_array` (``coo`` answers of structured designs);
complex arrays whose imaginary part is exactly zero come back real.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Self, TypeAlias

import numpy as np
import scipy.sparse as sp

from ._wire import decode_array, decode_matrix, decode_tree

__all__ = [
    "Matrix",
    "Edge",
    "Graph",
    "Verification",
    "Assignment",
    "Prediction",
    "Repair",
    "FormationDesign",
    "Trajectory",
    "EigenvalueChoice",
    "TopologyDesign",
    "Simulation",
    "LinkFailureStudy",
    "SolverStats",
    "Example",
    "Health",
]

#: a decoded matrix: dense, or sparse for structured designs
Matrix: TypeAlias = np.ndarray | sp.csr_array


def _opt_array(value: Any) -> np.ndarray | None:
    return None if value is None else decode_array(value)


def _opt_matrix(value: Any) -> Matrix | None:
    return None if value is None else decode_matrix(value)


def _opt_float(value: Any) -> float | None:
    return None if value is None else float(value)


@dataclass(frozen=True)
class Edge:
    """Edge ``source → target``: agent ``target`` uses ``source``'s state, M[target, source]."""

    source: int
    target: int
    weight: complex


@dataclass(frozen=True)
class Graph:
    """The communication graph read off the closed loop (docs/theory.md §1, §4); agents 0-based."""

    n: int
    edges: tuple[Edge, ...]
    roots: tuple[int, ...]
    has_spanning_tree: bool
    rooted_count: int
    source_components: tuple[tuple[int, ...], ...]
    kind: str
    communication_edges: tuple[tuple[int, int], ...]
    tolerance: float

    @property
    def pairs(self) -> list[tuple[int, int]]:
        """The edges as ``(source, target)`` pairs, in the server's order."""
        return [(e.source, e.target) for e in self.edges]

    @property
    def weights(self) -> np.ndarray:
        """``M[target, source]`` of each edge, in the order of :attr:`edges`."""
        return np.array([e.weight for e in self.edges], dtype=complex)

    def has_edge(self, source: int, target: int) -> bool:
        return any(e.source == source and e.target == target for e in self.edges)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Graph:
        edges = tuple(
            Edge(int(e["source"]), int(e["target"]), _complex(e.get("weight", 0.0)))
            for e in data.get("edges", ())
        )
        comm = tuple(
            (int(e["source"]), int(e["target"])) for e in data.get("communication_edges", ())
        )
        return cls(
            n=int(data["n"]),
            edges=edges,
            roots=tuple(int(r) for r in data.get("roots", ())),
            has_spanning_tree=bool(data.get("has_spanning_tree", False)),
            rooted_count=int(data.get("rooted_count", len(data.get("roots", ())))),
            source_components=tuple(
                tuple(int(i) for i in c) for c in data.get("source_components", ())
            ),
            kind=str(data.get("kind", "general")),
            communication_edges=comm,
            tolerance=float(data.get("tolerance", 0.0)),
        )


def _complex(value: Any) -> complex:
    if isinstance(value, Mapping):
        return complex(float(value.get("re", 0.0)), float(value.get("im", 0.0)))
    return complex(value)


@dataclass(frozen=True)
class Verification:
    """What the server checked on the returned numbers."""

    residual: float
    condition_number: float | None
    converges: bool | None
    margin: float | None
    is_real: bool
    tolerance: float
    formation_residual: float | None = None
    method: str | None = None
    notes: tuple[str, ...] = ()
    left_eigenvector: np.ndarray | None = None

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Verification:
        return cls(
            residual=float(data["residual"]),
            condition_number=_opt_float(data.get("condition_number")),
            converges=None if data.get("converges") is None else bool(data["converges"]),
            margin=_opt_float(data.get("margin")),
            is_real=bool(data.get("is_real", False)),
            tolerance=float(data.get("tolerance", 0.0)),
            formation_residual=_opt_float(data.get("formation_residual")),
            method=data.get("method"),
            notes=tuple(str(n) for n in data.get("notes", ())),
            left_eigenvector=_opt_array(data.get("left_eigenvector")),
        )


@dataclass(frozen=True)
class SolverStats:
    """What the convex solver reported."""

    status: str
    solve_time: float
    compile_time: float
    iterations: int | None
    objective: float | None

    @classmethod
    def from_wire(cls, data: Mapping[str, Any] | None) -> SolverStats | None:
        if data is None:
            return None
        return cls(
            status=str(data["status"]),
            solve_time=float(data.get("solve_time", 0.0)),
            compile_time=float(data.get("compile_time", 0.0)),
            iterations=None if data.get("iterations") is None else int(data["iterations"]),
            objective=_opt_float(data.get("objective")),
        )


@dataclass(frozen=True, eq=False)
class Assignment:
    """``POST /v1/assign``: the gain F with (A + B F) V = V J, verified."""

    gain: Matrix
    closed_loop: Matrix
    eigenvalues: np.ndarray
    eigenvectors: Matrix
    block_sizes: tuple[int, ...]
    graph: Graph
    verification: Verification
    projected: tuple[tuple[int, float], ...]
    controllable: bool
    trajectory: Trajectory | None = None
    svg: dict[str, str | None] | None = None
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Assignment:
        return cls(
            gain=decode_matrix(data["gain"]),
            closed_loop=decode_matrix(data["closed_loop"]),
            eigenvalues=decode_array(data["eigenvalues"]),
            eigenvectors=decode_matrix(data["eigenvectors"]),
            block_sizes=tuple(int(s) for s in data.get("block_sizes", ())),
            graph=Graph.from_wire(data["graph"]),
            verification=Verification.from_wire(data["verification"]),
            projected=tuple(
                (int(p["column"]), float(p["distance"])) for p in data.get("projected", ())
            ),
            controllable=bool(data.get("controllable", True)),
            trajectory=_opt_trajectory(data.get("trajectory")),
            svg=_opt_svg(data.get("svg")),
            raw=decode_tree(dict(data)),
        )


@dataclass(frozen=True, eq=False)
class Prediction:
    """``POST /v1/topology/predict``: the graph of M = V J V⁻¹ (Theorem 2), without a gain."""

    graph: Graph
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Prediction:
        return cls(graph=Graph.from_wire(data["graph"]), raw=decode_tree(dict(data)))


@dataclass(frozen=True, eq=False)
class Repair:
    """``POST /v1/repair``: the repaired gain and whether Problem 1 still holds."""

    method: str
    gain: Matrix
    original_gain: Matrix
    closed_loop: Matrix
    eigenvalues: np.ndarray
    eigenvectors: Matrix | None
    graph: Graph
    verification: Verification
    change: float
    forbidden: tuple[tuple[int, int], ...]
    certificate: dict[str, Any] | None
    solver: SolverStats | None
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Repair:
        certificate = data.get("certificate")
        return cls(
            method=str(data["method"]),
            gain=decode_matrix(data["gain"]),
            original_gain=decode_matrix(data["original_gain"]),
            closed_loop=decode_matrix(data["closed_loop"]),
            eigenvalues=decode_array(data["eigenvalues"]),
            eigenvectors=_opt_matrix(data.get("eigenvectors")),
            graph=Graph.from_wire(data["graph"]),
            verification=Verification.from_wire(data["verification"]),
            change=float(data["change"]),
            forbidden=tuple(
                (int(e["source"]), int(e["target"])) for e in data.get("forbidden", ())
            ),
            certificate=None if certificate is None else decode_tree(certificate),
            solver=SolverStats.from_wire(data.get("solver")),
            raw=decode_tree(dict(data)),
        )


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A simulated trajectory: ``states[k]`` is x(``times[k]``), one complex point per agent.

    ``times[0] = 0``, so ``states[0]`` is the initial state.  ``target_distance``
    is the final distance to the problem's target set (relative), ``limit`` the
    final state predicted from x(0) alone (docs/theory.md §9).
    """

    times: np.ndarray
    states: np.ndarray
    method: str | None
    problem: str | None
    target: str | None
    target_distance: float | None
    limit: np.ndarray | None
    limit_distance: float | None
    metrics: dict[str, Any]
    condition: float | None = None
    notes: tuple[str, ...] = ()
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def initial_state(self) -> np.ndarray:
        """x(0): the first sample (as the library's ``Trajectory.initial_state``)."""
        return self.states[0]

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Trajectory:
        states = decode_array(data["states"])
        return cls(
            times=decode_array(data["times"]),
            states=states.astype(complex) if not np.iscomplexobj(states) else states,
            method=data.get("method"),
            problem=data.get("problem"),
            target=data.get("target"),
            target_distance=_opt_float(data.get("target_distance")),
            limit=_opt_array(data.get("limit")),
            limit_distance=_opt_float(data.get("limit_distance")),
            metrics=decode_tree(dict(data.get("metrics") or {})),
            condition=_opt_float(data.get("condition")),
            notes=tuple(str(n) for n in data.get("notes") or ()),
            raw=decode_tree(dict(data)),
        )


def _opt_trajectory(value: Any) -> Trajectory | None:
    return None if value is None else Trajectory.from_wire(value)


def _opt_svg(value: Any) -> dict[str, str | None] | None:
    return None if value is None else {str(k): v for k, v in dict(value).items()}


@dataclass(frozen=True, eq=False)
class FormationDesign:
    """A formation design (Problems 1–3, hierarchical, topology design), verified.

    Structured and hierarchical designs come back sparse
    (:class:`scipy.sparse.csr_array`); ``trajectory`` is set when the request
    asked to ``simulate``, ``svg`` (``{"graph", "trajectory"}``) when it asked
    to ``render``.
    """

    problem: str
    topology: str
    gain: Matrix
    closed_loop: Matrix
    eigenvalues: np.ndarray
    eigenvectors: Matrix | None
    block_sizes: tuple[int, ...]
    formation: np.ndarray
    graph: Graph
    verification: Verification
    structure: dict[str, Any]
    extras: dict[str, Any]
    trajectory: Trajectory | None = None
    svg: dict[str, str | None] | None = None
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Self:
        return cls(
            problem=str(data["problem"]),
            topology=str(data["topology"]),
            gain=decode_matrix(data["gain"]),
            closed_loop=decode_matrix(data["closed_loop"]),
            eigenvalues=decode_array(data["eigenvalues"]),
            eigenvectors=_opt_matrix(data.get("eigenvectors")),
            block_sizes=tuple(int(s) for s in data.get("block_sizes") or ()),
            formation=decode_array(data["formation"]),
            graph=Graph.from_wire(data["graph"]),
            verification=Verification.from_wire(data["verification"]),
            structure=decode_tree(dict(data.get("structure") or {})),
            extras=decode_tree(dict(data.get("extras") or {})),
            trajectory=_opt_trajectory(data.get("trajectory")),
            svg=_opt_svg(data.get("svg")),
            raw=decode_tree(dict(data)),
        )


@dataclass(frozen=True, eq=False)
class EigenvalueChoice:
    """``POST /v1/topology/eigenvalues``: eigenvalues meeting the requested zeros.

    See docs/theory.md §6.
    """

    eigenvalues: np.ndarray
    gain: Matrix
    closed_loop: Matrix
    graph: Graph
    verification: Verification
    objective: str
    objective_value: float | None
    zero_edges: tuple[tuple[int, int], ...]
    solver: SolverStats | None
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> EigenvalueChoice:
        return cls(
            eigenvalues=decode_array(data["eigenvalues"]),
            gain=decode_matrix(data["gain"]),
            closed_loop=decode_matrix(data["closed_loop"]),
            graph=Graph.from_wire(data["graph"]),
            verification=Verification.from_wire(data["verification"]),
            objective=str(data.get("objective", "")),
            objective_value=_opt_float(data.get("objective_value")),
            zero_edges=tuple(
                (int(e["source"]), int(e["target"])) for e in data.get("zero_edges") or ()
            ),
            solver=SolverStats.from_wire(data.get("solver")),
            raw=decode_tree(dict(data)),
        )


@dataclass(frozen=True, eq=False)
class TopologyDesign(FormationDesign):
    """``POST /v1/topology/design``: a Problem 1 design inside an allowed edge set.

    See docs/theory.md §6.
    """


@dataclass(frozen=True, eq=False)
class Simulation:
    """``POST /v1/simulate``: the trajectory, and its pictures when ``render`` was asked.

    The trajectory's attributes read through: ``simulation.states`` is
    ``simulation.trajectory.states``, as on the library's ``designer.simulate``
    result.
    """

    trajectory: Trajectory
    svg: dict[str, str | None] | None = None
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    def __getattr__(self, name: str) -> Any:
        # only for names the dataclass does not have (times, states, limit, …)
        if name.startswith("_") or name == "trajectory":  # (while unpickling)
            raise AttributeError(name)
        return getattr(self.trajectory, name)

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Simulation:
        return cls(
            trajectory=Trajectory.from_wire(data["trajectory"]),
            svg=_opt_svg(data.get("svg")),
            raw=decode_tree(dict(data)),
        )


@dataclass(frozen=True, eq=False)
class LinkFailureStudy:
    """``POST /v1/studies/link-failures``: what failed links do to a design.

    ``summary`` holds the counts per status (``converges``, ``to_origin``,
    ``zero_not_simple``, ``not_stable``), the converging fraction, distance and margin
    statistics, and the same by number of failed links; ``worst`` the worst failure sets.
    """

    agents: int
    links: int
    sets: int
    total_sets: int
    sampled: bool
    nominal: dict[str, Any]
    summary: dict[str, Any]
    worst: list[dict[str, Any]]
    notes: list[str]
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def counts(self) -> dict[str, int]:
        """How many failure sets ended in each status."""
        return dict(self.summary["counts"])

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> LinkFailureStudy:
        return cls(
            agents=int(data["agents"]),
            links=int(data["links"]),
            sets=int(data["sets"]),
            total_sets=int(data["total_sets"]),
            sampled=bool(data["sampled"]),
            nominal=dict(data["nominal"]),
            summary=dict(data["summary"]),
            worst=[dict(case) for case in data["worst"]],
            notes=[str(note) for note in data["notes"]],
            raw=dict(data),
        )


@dataclass(frozen=True)
class Example:
    """A paper example: a ready-to-send request body for ``endpoint``."""

    name: str
    description: str
    endpoint: str
    body: dict[str, Any]

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Example:
        return cls(
            name=str(data["name"]),
            description=str(data["description"]),
            endpoint=str(data["endpoint"]),
            body=dict(data["body"]),
        )


@dataclass(frozen=True)
class Health:
    """``GET /health``."""

    status: str
    version: str

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Health:
        return cls(status=str(data["status"]), version=str(data["version"]))
