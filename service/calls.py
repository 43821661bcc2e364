"""One designer call per request type (run in a worker thread by the routes).

Each ``*_design`` function checks the agent limits for its request, makes
exactly one designer call and returns the designer's result; no numerics
here.  ``DESIGNERS`` maps every design endpoint to its request model and
call, so that ``/v1/simulate`` can replay "the request that made" a design.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

import designer

from .errors import ServiceError
from .responses import agents_arguments, check_agents
from .schemas.assign import AssignRequest
from .schemas.common import DiagonalAgents, SimulateOptions
from .schemas.formations import CircularRequest, FormationRequest, RigidRequest
from .schemas.hierarchical import HierarchicalRequest
from .schemas.repair import RepairRequest
from .schemas.topology import EigenvaluesRequest, PredictRequest, TopologyDesignRequest
from .settings import Settings

__all__ = [
    "assign_design",
    "formation_design",
    "rigid_design",
    "circular_design",
    "hierarchical_design",
    "eigenvalue_choice",
    "topology_design",
    "edge_prediction",
    "gain_repair",
    "run_simulation",
    "check_convex_agents",
    "DESIGNERS",
]


def check_convex_agents(n: int, settings: Settings) -> None:
    """Refuse certified convex models over ``Settings.max_convex_agents`` (422 limit_exceeded).

    Their set-up (cvxpy compilation, the solver's first factorisation) is not
    bounded by the convex time limit and grows quickly with n.
    """
    limit = settings.max_convex_agents
    if n > limit:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents exceed the limit of {limit} for certified convex models "
            "(FORMATION_MAX_CONVEX_AGENTS): they have n² unknowns and their set-up is not "
            "bounded by the solver's time limit; use the 'pseudoinverse' repair or a structured "
            "topology for larger problems.",
            agents=n,
            limit=limit,
        )


def _structured(agents: Any) -> bool:
    return isinstance(agents.root, DiagonalAgents)


def _pairs(edges: Any) -> list[tuple[int, int]] | None:
    return None if edges is None else [(e.source, e.target) for e in edges]


def assign_design(body: AssignRequest, settings: Settings) -> designer.Assignment:
    check_agents(int(body.A.shape[0]), settings, dense=True)
    return designer.assign(
        body.A,
        body.B,
        body.eigenvalues,
        body.eigenvectors,
        block_sizes=body.block_sizes,
        project=body.project,
        tol=body.tol,
    )


def formation_design(body: FormationRequest, settings: Settings) -> Any:
    dense = body.topology == "custom" or not _structured(body.agents)
    check_agents(body.agents.n, settings, dense=dense)
    A, B = agents_arguments(body.agents)
    return designer.formation(
        A,
        B,
        body.formation,
        topology=body.topology,
        eigenvalues=body.eigenvalues,
        eigenvectors=body.eigenvectors,
        block_sizes=body.block_sizes,
        margin=body.margin,
        parent=None if body.parent is None else np.asarray(body.parent, dtype=np.int64),
        root=body.root,
        tol=body.tol,
    )


def rigid_design(body: RigidRequest, settings: Settings) -> Any:
    check_agents(body.agents.n, settings, dense=not _structured(body.agents))
    A, B = agents_arguments(body.agents)
    return designer.rigid_formation(
        A, B, body.formation, body.size, eigenvalues=body.eigenvalues, tol=body.tol
    )


def circular_design(body: CircularRequest, settings: Settings) -> Any:
    check_agents(body.agents.n + int(body.target), settings, dense=not _structured(body.agents))
    A, B = agents_arguments(body.agents)
    return designer.circular_motion(
        A,
        B,
        body.formation,
        body.rate,
        target=body.target,
        eigenvalues=body.eigenvalues,
        tol=body.tol,
    )


def hierarchical_design(body: HierarchicalRequest, settings: Settings) -> Any:
    check_agents(int(body.agents.a.size), settings, dense=False)
    if body.groups is not None and body.group_size is not None:
        raise ServiceError(
            422, "invalid_input", "give groups or group_size, not both.", fields=["groups"]
        )
    return designer.hierarchical(
        body.agents.a,
        body.agents.b,
        body.formation,
        groups=body.groups,
        group_size=body.group_size,
        local=body.local,
        leaders=body.leaders,
        margin=body.margin,
        local_margin=body.local_margin,
        tol=body.tol,
    )


def eigenvalue_choice(body: EigenvaluesRequest, settings: Settings) -> Any:
    check_agents(body.agents.n, settings, dense=True)
    A, B = agents_arguments(body.agents)
    return designer.choose_eigenvalues(
        A,
        B,
        body.eigenvectors,
        zero_edges=_pairs(body.zero_edges),
        objective=body.objective,
        margin=body.margin,
        max_gain=body.max_gain,
        gain_norm=body.gain_norm,
        real_gain=body.real_gain,
        formation_index=body.formation_index,
        fixed={f.column: f.value for f in body.fixed} or None,
        separation=body.separation,
        rounds=body.rounds,
        tol=body.tol,
        time_limit=settings.convex_time_limit,
    )


def topology_design(body: TopologyDesignRequest, settings: Settings) -> Any:
    check_agents(body.agents.n, settings, dense=True)
    check_convex_agents(body.agents.n, settings)
    A, B = agents_arguments(body.agents)
    return designer.design_topology(
        A,
        B,
        body.formation,
        allowed_edges=_pairs(body.allowed_edges),
        forbidden_edges=_pairs(body.forbidden_edges),
        alpha=body.alpha,
        objective=body.objective,
        certificate=body.certificate,
        max_gain=body.max_gain,
        root=body.root,
        rounds=body.rounds,
        tol=body.tol,
        time_limit=settings.convex_time_limit,
    )


def edge_prediction(body: PredictRequest, settings: Settings) -> designer.Graph:
    check_agents(int(body.eigenvectors.shape[0]), settings, dense=True)
    return designer.predict_edges(
        body.eigenvalues, body.eigenvectors, body.block_sizes, tol=body.tol
    )


def gain_repair(body: RepairRequest, settings: Settings) -> Any:
    check_agents(body.agents.n, settings, dense=True)
    if body.method == "convex":
        check_convex_agents(body.agents.n, settings)
    A, B = agents_arguments(body.agents)
    options = {"time_limit": settings.convex_time_limit} if body.method == "convex" else {}
    return designer.repair(
        A,
        B,
        body.gain,
        [(e.source, e.target) for e in body.forbidden],
        method=body.method,
        eigenvalues=body.eigenvalues,
        eigenvectors=body.eigenvectors,
        block_sizes=body.block_sizes,
        formation=body.formation,
        tol=body.tol,
        **options,
    )


def run_simulation(design: Any, options: SimulateOptions, settings: Settings) -> Any:
    """:func:`designer.simulate` on ``linspace(0, t_final, samples)``, within the limits."""
    n = int(design.closed_loop.shape[0])
    if options.samples > settings.max_samples:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{options.samples} samples exceed the limit of {settings.max_samples} "
            "(FORMATION_MAX_SAMPLES).",
            samples=options.samples,
            limit=settings.max_samples,
        )
    if options.samples * n > settings.max_trajectory_values:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{options.samples} samples × {n} agents exceed the trajectory limit of "
            f"{settings.max_trajectory_values} values (FORMATION_MAX_TRAJECTORY_VALUES); "
            "ask for fewer samples.",
            limit=settings.max_trajectory_values,
        )
    times = np.linspace(0.0, options.t_final, options.samples)  # the time grid, not maths
    return designer.simulate(
        design,
        options.x0,
        times,
        method=options.method,
        max_samples=settings.max_samples,
        max_work=settings.max_simulation_work,
    )


#: design endpoint → (request model, designer call)
DESIGNERS: dict[str, tuple[type, Callable[[Any, Settings], Any]]] = {
    "/v1/assign": (AssignRequest, assign_design),
    "/v1/formations": (FormationRequest, formation_design),
    "/v1/formations/rigid": (RigidRequest, rigid_design),
    "/v1/formations/circular": (CircularRequest, circular_design),
    "/v1/hierarchical": (HierarchicalRequest, hierarchical_design),
    "/v1/topology/design": (TopologyDesignRequest, topology_design),
}
