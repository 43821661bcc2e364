"""One designer call per request type (run in a worker thread by the routes).

Each ``*_design`` function checks the agent limits for its request, makes
exactly one designer call and returns the designer's result; no numerics
here.  ``DESIGNERS`` maps every design endpoint to its request model and
call, so that ``/v1/simulate`` can replay "the request that made" a design.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np

import designer
from designer.hierarchical import balanced_group_sizes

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
    "check_eigenvalue_agents",
    "check_simulation_limits",
    "check_render_agents",
    "check_hierarchical_groups",
    "check_extras",
    "design_size",
    "DESIGNERS",
]


def check_convex_agents(
    n: int,
    settings: Settings,
    *,
    hint: str = "use the 'pseudoinverse' repair or a structured topology for larger problems",
) -> None:
    """Refuse certified convex models over ``Settings.max_convex_agents`` (422 limit_exceeded).

    Their set-up (cvxpy compilation, the solver's first factorisation) is not
    bounded by the convex time limit and grows quickly with n.
    """
    limit = settings.max_convex_agents
    if n > limit:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents exceed the limit of {limit} for convex models with n² unknowns or "
            "dense n²×n maps (FORMATION_MAX_CONVEX_AGENTS): their set-up is not bounded by the "
            f"solver's time limit; {hint}.",
            agents=n,
            limit=limit,
        )


def check_eigenvalue_agents(n: int, settings: Settings) -> None:
    """Refuse an eigenvalue choice over ``Settings.max_eigenvalue_agents`` (422 limit_exceeded).

    The LP/SOCP of ``objective`` margin or gain with the Frobenius bound has n
    unknowns, but its set-up (Theorem 2 coefficients, the zero-edge
    elimination, O(n³ + |Z| n²)) is not bounded by the solver's time limit.
    """
    limit = settings.max_eigenvalue_agents
    if n > limit:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents exceed the limit of {limit} for the eigenvalue choice "
            "(FORMATION_MAX_EIGENVALUE_AGENTS): its set-up, O(n³ + |zero_edges|·n²), is not "
            "bounded by the solver's time limit; choose the eigenvalues yourself and post them "
            "to /v1/assign or /v1/formations (topology custom) for larger problems.",
            agents=n,
            limit=limit,
        )


def check_simulation_limits(samples: int, n: int, settings: Settings) -> None:
    """Refuse trajectories over ``max_samples`` or ``max_trajectory_values`` (422).

    ``n`` is the closed loop's size; it is known from the request, so the
    check runs before the design (:func:`check_extras`) as well as in
    :func:`run_simulation`.
    """
    if samples > settings.max_samples:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{samples} samples exceed the limit of {settings.max_samples} "
            "(FORMATION_MAX_SAMPLES).",
            samples=samples,
            limit=settings.max_samples,
        )
    if samples * n > settings.max_trajectory_values:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{samples} samples × {n} agents exceed the trajectory limit of "
            f"{settings.max_trajectory_values} values (FORMATION_MAX_TRAJECTORY_VALUES); "
            "ask for fewer samples.",
            limit=settings.max_trajectory_values,
        )


def check_render_agents(n: int, settings: Settings) -> None:
    """Refuse ``render: svg`` over ``Settings.max_render_agents`` agents (422)."""
    if n > settings.max_render_agents:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents are too many to draw (limit {settings.max_render_agents}, "
            "FORMATION_MAX_RENDER_AGENTS); leave out render.",
            agents=n,
            limit=settings.max_render_agents,
        )


def design_size(body: Any) -> int:
    """Agents of the closed loop a design request makes, read off the request (O(1))."""
    if isinstance(body, AssignRequest):
        return int(body.A.shape[0])
    if isinstance(body, HierarchicalRequest):
        return int(body.agents.a.size)
    if isinstance(body, CircularRequest):
        return body.agents.n + int(body.target)
    return int(body.agents.n)


def check_extras(
    body: Any, settings: Settings, *, simulate: Any = None, render: str | None = None
) -> None:
    """The simulation and render limits of a design request, checked before the design.

    ``simulate``/``render`` default to the request's own options; ``/v1/simulate``
    passes its outer ones (the inner design request has none).
    """
    simulate = simulate if simulate is not None else getattr(body, "simulate", None)
    render = render if render is not None else getattr(body, "render", None)
    if simulate is None and render is None:
        return
    n = design_size(body)
    if simulate is not None:
        check_simulation_limits(int(simulate.samples), n, settings)
    if render == "svg":
        check_render_agents(n, settings)


def check_hierarchical_groups(body: HierarchicalRequest, settings: Settings) -> None:
    """Dense groups and a dense leader level within the dense limits, before the design.

    ``local: dense`` runs one dense assignment per group, ``leaders: dense``
    one on the leader level (``O(n_k³)`` and ``O(l³)``, n_k×n_k matrices): the
    largest group, the number of leaders and the total work ``Σ n_k³ + l³``
    (no more than one dense design at the dense limit) are checked from
    ``groups``/``group_size`` without designing anything.
    """
    dense_local = body.local == "dense"
    dense_leaders = body.leaders == "dense"
    if not (dense_local or dense_leaders):
        return
    if body.groups is not None:
        counts: dict[int, int] = {}
        for g in body.groups:
            counts[len(g)] = counts.get(len(g), 0) + 1
    else:
        counts = dict(
            Counter(
                balanced_group_sizes(int(body.agents.a.size), group_size=body.group_size).tolist()
            )
        )
    limit = settings.max_dense_agents
    work = 0
    parts: list[tuple[str, int]] = []
    if dense_local:
        parts.append(("the largest group", max(counts, default=0)))
        work += sum(count * size**3 for size, count in counts.items() if size > 1)
    if dense_leaders:
        leaders = sum(counts.values())
        parts.append(("the leader level", leaders))
        work += leaders**3 if leaders > 1 else 0
    for what, size in parts:
        if size > limit:
            raise ServiceError(
                422,
                "limit_exceeded",
                f"{what} has {size} agents, over the dense limit of {limit} "
                "(FORMATION_MAX_DENSE_AGENTS) for a dense level; use star, line or tree "
                "groups and leaders, or smaller groups.",
                agents=size,
                limit=limit,
            )
    if work > limit**3:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"the dense levels together cost Σ n_k³ = {work:.3g}, more than one dense design at "
            f"the dense limit ({limit}³ = {limit**3:.3g}, FORMATION_MAX_DENSE_AGENTS); use star, "
            "line or tree groups, or fewer agents.",
            work=work,
            limit=limit,
        )


def _structured(agents: Any) -> bool:
    return isinstance(agents.root, DiagonalAgents)


def _pairs(edges: Any) -> list[tuple[int, int]] | None:
    return None if edges is None else [(e.source, e.target) for e in edges]


def assign_design(body: AssignRequest, settings: Settings) -> designer.Assignment:
    check_agents(int(body.A.shape[0]), settings, dense=True)
    check_extras(body, settings)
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
    check_extras(body, settings)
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
    check_extras(body, settings)
    A, B = agents_arguments(body.agents)
    return designer.rigid_formation(
        A, B, body.formation, body.size, eigenvalues=body.eigenvalues, tol=body.tol
    )


def circular_design(body: CircularRequest, settings: Settings) -> Any:
    check_agents(body.agents.n + int(body.target), settings, dense=not _structured(body.agents))
    check_extras(body, settings)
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
    check_hierarchical_groups(body, settings)
    check_extras(body, settings)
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
    if body.objective == "sparsity" or body.gain_norm == "max":
        # dense n²×n coefficient maps (designer.choose_eigenvalues, Notes)
        check_convex_agents(
            body.agents.n,
            settings,
            hint="objective 'margin' or 'gain' with gain_norm 'fro' go further "
            "(FORMATION_MAX_EIGENVALUE_AGENTS)",
        )
    else:
        check_eigenvalue_agents(body.agents.n, settings)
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
    check_extras(body, settings)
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
    check_simulation_limits(options.samples, n, settings)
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
