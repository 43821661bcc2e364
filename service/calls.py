"""One designer call per request type (run in a worker thread by the endpoints).

Each ``*_design`` function checks the limits for its request
(:mod:`service.limits`), makes exactly one designer call and returns the
designer's result; :func:`direct` is that function for an endpoint whose request
fields are its designer function's parameters (the endpoint table's default);
:func:`run_simulation` and :func:`render_svg` are the designer calls behind a
design request's ``simulate`` and ``render`` options.  No numerics here, and no
response encoding (:mod:`service.responses`).
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Callable
from dataclasses import dataclass
from io import StringIO
from typing import Any

import matplotlib
import numpy as np
from pydantic import RootModel

import designer
from designer import plot
from designer.design import FormationDesign
from designer.hierarchical import balanced_groups

from .errors import ServiceError
from .limits import (
    check_agents,
    check_convex_agents,
    check_convex_model,
    check_eigenvalue_agents,
    check_extras,
    check_hierarchical_groups,
    check_render_agents,
    check_simulation_limits,
)
from .schemas.affine import AffineRequest
from .schemas.assign import AssignRequest
from .schemas.common import DiagonalAgents, SimulateOptions
from .schemas.formations import CircularRequest, FormationRequest, RigidRequest
from .schemas.hierarchical import HierarchicalRequest
from .schemas.repair import RepairRequest
from .schemas.teams import TeamAgents
from .schemas.topology import EigenvaluesRequest, PredictRequest, TopologyDesignRequest
from .settings import Settings

__all__ = [
    "direct",
    "ANSWER_OPTIONS",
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
    "AffineResult",
    "affine_design",
]


def _inner(agents: Any) -> Any:
    """The agents model inside a ``RootModel`` wrapper (``AgentsInput``), or ``agents``.

    An ``isinstance`` test, not ``getattr(agents, "root", agents)``: on a model without
    the attribute, pydantic's ``__getattr__`` raises and catches an error (a few µs).
    """
    return agents.root if isinstance(agents, RootModel) else agents


def agents_arguments(agents: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(a, b)`` 1-D for diagonal agents or ``(A, B)`` matrices, as the designer takes them."""
    inner = _inner(agents)
    if isinstance(inner, DiagonalAgents) or hasattr(inner, "a"):
        return inner.a, inner.b
    return inner.A, inner.B


def _structured(agents: Any) -> bool:
    return isinstance(_inner(agents), DiagonalAgents)


def _pairs(edges: Any) -> list[tuple[int, int]] | None:
    return None if edges is None else [(e.source, e.target) for e in edges]


#: request fields that shape the answer, not the design (a direct call does not pass them)
ANSWER_OPTIONS = frozenset({"encoding", "output", "simulate", "render"})


def direct(function: str, request: type[Any]) -> Callable[[Any, Settings], Any]:
    """The designer call of an endpoint whose request fields are ``designer.<function>``'s
    parameters: the dense limit on ``request.closed_loop_size()`` (and the trajectory and
    picture limits), then the function with each field passed by name — ``agents`` as the
    pair ``(a, b)`` or ``(A, B)``, to the function's ``agents`` or else to its first two
    parameters — and the answer's options (:data:`ANSWER_OPTIONS`) not at all.

    Checked once, when the endpoint table is built: every required parameter is a field,
    every other field a parameter, and the request has ``closed_loop_size()``; a mismatch
    is a ``TypeError`` at import, not a failure at the first request.
    """
    target = getattr(designer, function, None)
    if not callable(target):
        raise TypeError(f"endpoint table: designer.{function} is not a designer function.")
    params = [
        p
        for p in inspect.signature(target).parameters.values()
        if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]
    names = [p.name for p in params]
    fields = set(request.model_fields) - ANSWER_OPTIONS
    agents = "agents" in fields
    pair = (["agents"] if "agents" in names else names[:2]) if agents else []
    passed = [n for n in names if n in fields and n not in pair]
    missing = [
        p.name
        for p in params
        if p.default is p.empty and p.name not in fields and p.name not in pair
    ]
    unused = sorted(fields - set(passed) - ({"agents"} if agents else set()))
    if missing or unused or not callable(getattr(request, "closed_loop_size", None)):
        raise TypeError(
            f"endpoint table: {request.__name__} cannot be passed to designer.{function} "
            f"directly (parameters without a field {missing}, fields without a parameter "
            f"{unused}, closed_loop_size() needed for the limits); write its call in "
            "service/calls.py."
        )

    def call(body: Any, settings: Settings) -> Any:
        check_agents(int(body.closed_loop_size()), settings, dense=True)
        check_extras(body, settings)
        kwargs = {n: getattr(body, n) for n in passed}
        if agents:
            A, B = agents_arguments(body.agents)
            kwargs.update({"agents": (A, B)} if pair == ["agents"] else {pair[0]: A, pair[1]: B})
        return target(**kwargs)

    call.__name__ = call.__qualname__ = f"direct_{function}"
    return call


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
    if isinstance(body.agents, TeamAgents):
        return team_formation_design(body, settings)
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
    if isinstance(body.agents, TeamAgents):
        return team_hierarchical_design(body, settings)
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


def _time_limit(requested: float | None, settings: Settings) -> float:
    limit = settings.convex_time_limit
    return limit if requested is None else min(float(requested), limit)


def topology_design(body: TopologyDesignRequest, settings: Settings) -> Any:
    A, B = agents_arguments(body.agents)
    check_convex_model(body.certificate, A, body.agents.n, settings, objective=body.objective)
    check_extras(body, settings)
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
        link_cost=body.link_cost,
        tol=body.tol,
        time_limit=_time_limit(body.time_limit, settings),
    )


def edge_prediction(body: PredictRequest, settings: Settings) -> designer.Graph:
    check_agents(int(body.eigenvectors.shape[0]), settings, dense=True)
    return designer.predict_edges(
        body.eigenvalues, body.eigenvectors, body.block_sizes, tol=body.tol
    )


def gain_repair(body: RepairRequest, settings: Settings, design: Any = None) -> Any:
    """``/v1/repair``: the request's gain, or ``design``'s (a kept design, ``design_id``)."""
    if design is not None:
        if not isinstance(design, FormationDesign):
            raise ServiceError(
                422,
                "invalid_input",
                "design_id names an assignment (/v1/assign), which does not keep its agents; "
                "repair its gain with agents, gain, eigenvalues and eigenvectors.",
            )
        agents = design.agents
        A, B = (agents.a, agents.b) if agents.is_diagonal else (agents.A, agents.B)
        n = int(agents.n)
        gain: Any = design
    else:
        A, B = agents_arguments(body.agents)
        n, gain = body.agents.n, body.gain
    options: dict[str, Any] = {}
    if body.method == "convex":
        check_convex_model(body.certificate, A, n, settings)
        options = {
            "time_limit": _time_limit(body.time_limit, settings),
            "certificate": body.certificate,
            "alpha": body.alpha,
            "hops": body.hops,
        }
    else:
        check_agents(n, settings, dense=True)
    return designer.repair(
        A,
        B,
        gain,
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
    if isinstance(design, designer.TeamDesign):
        if options.method not in ("auto", "expm_multiply"):
            raise designer.InvalidInputError(
                f"method={options.method!r} does not apply to a team design: its positions "
                "are computed by expm_multiply on the sparse closed loop ('auto')."
            )
        team_traj = designer.simulate_team(
            design,
            options.x0,
            times,
            max_samples=settings.max_samples,
            max_work=settings.max_simulation_work,
        )
        return team_traj.as_trajectory()  # positions y = C x, one per agent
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

    if isinstance(design, designer.TeamDesign):
        graph_figure = plot.topology(design.graph.graph, design.formation)
    else:
        graph_figure = plot.topology(design)
    return {
        "graph": svg(graph_figure),
        "trajectory": None if traj is None else svg(plot.trajectories(traj)),
    }


def design_extras(design: Any, body: Any, settings: Settings) -> tuple[Any, dict[str, Any] | None]:
    """The trajectory (``simulate``) and pictures (``render: svg``) a design request asks for."""
    options = getattr(body, "simulate", None)
    traj = None if options is None else run_simulation(design, options, settings)
    render = getattr(body, "render", None) == "svg"
    pictures = render_svg(design, traj, settings) if render else None
    return traj, pictures


# --------------------------------------------------------------------------- teams


def team_of(agents: TeamAgents) -> designer.Team:
    """The designer's :class:`~designer.Team` from the team form (translation, no maths)."""
    models = []
    for k, m in enumerate(agents.models):
        try:
            if m.kind == "first_order":
                model = designer.first_order(
                    0.0 if m.a is None else m.a, 1.0 if m.b is None else m.b
                )
            elif m.kind == "double_integrator":
                model = designer.double_integrator(
                    0.0 if m.damping is None else m.damping, 1.0 if m.gain is None else m.gain
                )
            elif m.kind == "integrator_chain":
                assert m.order is not None
                model = designer.integrator_chain(m.order, 0.0 if m.damping is None else m.damping)
            else:
                model = designer.agent_model(m.A, m.B, m.C, name=m.name or "custom")
        except designer.DesignError as err:
            raise type(err)(f"agents.models[{k}]: {err.message}", **err.details) from None
        if m.name is not None and model.name != m.name:
            model = dataclasses.replace(model, name=m.name)
        models.append(model)
    if agents.count is not None:
        return designer.Team.homogeneous(models[0], agents.count)
    return designer.Team.from_kinds(models, np.asarray(agents.kinds, dtype=np.int64))


def _team_eigenvalues(values: Any) -> Any:
    """A flat eigenvalue list is one per agent (first-order agents), as for the scalar form."""
    return None if values is None else list(np.asarray(values))


def team_formation_design(body: FormationRequest, settings: Settings) -> Any:
    assert isinstance(body.agents, TeamAgents)
    check_agents(body.agents.n, settings, dense=body.topology == "custom")
    check_extras(body, settings)
    if body.block_sizes is not None:
        raise designer.InvalidInputError(
            "block_sizes does not apply to the team form (its custom eigenstructures are "
            "diagonalizable: give distinct eigenvalues)."
        )
    team = team_of(body.agents)
    if body.topology == "custom":
        check_agents(team.states, settings, dense=True)
    return designer.team_formation(
        team,
        body.formation,
        topology=body.topology,
        eigenvalues=(
            body.eigenvalues if body.topology == "custom" else _team_eigenvalues(body.eigenvalues)
        ),
        eigenvectors=body.eigenvectors,
        margin=body.margin,
        parent=None if body.parent is None else np.asarray(body.parent, dtype=np.int64),
        root=body.root,
        tol=body.tol,
    )


def team_hierarchical_design(body: HierarchicalRequest, settings: Settings) -> Any:
    assert isinstance(body.agents, TeamAgents)
    n = body.agents.n
    check_agents(n, settings, dense=False)
    check_extras(body, settings)
    for name, value in (("local", body.local), ("leaders", body.leaders)):
        if value not in ("star", "line"):
            raise designer.InvalidInputError(
                f"{name}={value!r}: the team form of /v1/hierarchical builds one tree of trees, "
                "with 'star' or 'line' groups and leaders.",
            )
    if body.local_margin is not None:
        raise designer.InvalidInputError(
            "local_margin does not apply to the team form: every agent's own loop has rate margin.",
        )
    if body.groups is not None:
        groups = [list(g) for g in body.groups]
    else:
        groups = [g.tolist() for g in balanced_groups(n, group_size=body.group_size)]
    return designer.team_hierarchical(
        team_of(body.agents),
        body.formation,
        groups,
        group_topology=body.local,
        leader_topology=body.leaders,
        margin=body.margin,
        tol=body.tol,
    )


# --------------------------------------------------------------------------- affine formations


@dataclass(frozen=True)
class AffineResult:
    """An affine design, the predicted map for the request's start (if any) and the trajectory."""

    design: Any
    predicted: Any
    trajectory: Any


def affine_design(body: AffineRequest, settings: Settings) -> AffineResult:
    """``/v1/formations/affine``: one call of :func:`designer.affine_formation`.

    With ``initial_positions`` the limit is predicted, and with ``simulate`` the
    exact trajectories come from :func:`designer.simulate_affine`.
    """
    n, d = (int(s) for s in body.positions.shape)
    check_agents(n, settings, dense=False)
    if body.simulate is not None:
        if body.initial_positions is None:
            raise ServiceError(
                422,
                "invalid_input",
                "simulate needs initial_positions (N × d): the trajectories start there.",
            )
        check_simulation_limits(body.simulate.samples, n * d, settings)
    a = b = None
    if body.agents is not None:
        a, b = body.agents.a, body.agents.b
    pose = None
    if body.pose is not None:
        pose = {"scale": body.pose.scale}
        if body.pose.rotation is not None:
            pose["rotation"] = body.pose.rotation
        if body.pose.translation is not None:
            pose["translation"] = body.pose.translation
    allowed = None
    if body.allowed_links is not None:
        allowed = [(e.source, e.target) for e in body.allowed_links]
    design = designer.affine_formation(
        body.positions,
        a=a,
        b=b,
        leaders=body.leaders,
        anchors=body.anchors,
        allowed=allowed,
        eigenvalues=body.eigenvalues,
        margin=body.margin,
        targets=body.targets,
        pose=pose,
        leader_gain=body.leader_gain,
        tol=body.tol,
    )
    predicted = design.target_map
    if predicted is None and body.initial_positions is not None:
        predicted = design.predicted_map(body.initial_positions)
    trajectory = None
    if body.simulate is not None:
        trajectory = designer.simulate_affine(
            design,
            body.initial_positions,
            t_end=body.simulate.t_final,
            samples=body.simulate.samples,
        )
    return AffineResult(design=design, predicted=predicted, trajectory=trajectory)
