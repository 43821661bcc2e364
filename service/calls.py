"""One designer call per request type (run in a worker thread by the endpoints).

Each ``*_design`` function checks the limits for its request
(:mod:`service.limits`), makes exactly one designer call and returns the
designer's result; :func:`run_simulation` and :func:`render_svg` are the
designer calls behind a design request's ``simulate`` and ``render`` options.
No numerics here, and no response encoding (:mod:`service.responses`).
"""

from __future__ import annotations

from io import StringIO
from typing import Any

import matplotlib
import numpy as np

import designer
from designer import plot

from .limits import (
    check_agents,
    check_convex_agents,
    check_eigenvalue_agents,
    check_extras,
    check_hierarchical_groups,
    check_render_agents,
    check_simulation_limits,
)
from .schemas.assign import AssignRequest
from .schemas.common import DiagonalAgents, SimulateOptions
from .schemas.formations import CircularRequest, FormationRequest, RigidRequest
from .schemas.hierarchical import HierarchicalRequest
from .schemas.repair import RepairRequest
from .schemas.topology import EigenvaluesRequest, PredictRequest, TopologyDesignRequest
from .settings import Settings

__all__ = [
    "agents_arguments",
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
    "render_svg",
    "design_extras",
]


def agents_arguments(agents: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(a, b)`` 1-D for diagonal agents or ``(A, B)`` matrices, as the designer takes them."""
    inner = agents.root
    if hasattr(inner, "a"):
        return inner.a, inner.b
    return inner.A, inner.B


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


def render_svg(design: Any, traj: Any, settings: Settings) -> dict[str, Any]:
    """``render: svg``: the graph (and the trajectory) drawn by :mod:`designer.plot`."""
    # checked from the request before the design too (limits.check_extras)
    check_render_agents(int(design.closed_loop.shape[0]), settings)

    def svg(figure: Any) -> str:
        out = StringIO()
        # no creation date and a fixed id salt: the same design gives the same picture
        with matplotlib.rc_context({"svg.hashsalt": "formation-designer"}):
            figure.savefig(out, format="svg", metadata={"Date": None})
        return out.getvalue()

    return {
        "graph": svg(plot.topology(design)),
        "trajectory": None if traj is None else svg(plot.trajectories(traj)),
    }


def design_extras(design: Any, body: Any, settings: Settings) -> tuple[Any, dict[str, Any] | None]:
    """The trajectory (``simulate``) and pictures (``render: svg``) a design request asks for."""
    options = getattr(body, "simulate", None)
    traj = None if options is None else run_simulation(design, options, settings)
    render = getattr(body, "render", None) == "svg"
    pictures = render_svg(design, traj, settings) if render else None
    return traj, pictures
