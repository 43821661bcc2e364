"""The endpoint table: every ``POST`` endpoint of the service, one row each.

A row says everything the service knows about an endpoint — its path, the
resource (tag) and name that make its operation id, the request and response
models, the one designer call (:mod:`service.calls`), the response builder
(:mod:`service.responses`) and whether ``/v1/simulate`` can replay it. The
routes (:mod:`service.routing`), the OpenAPI document, the request examples
(:func:`service.examples.examples_for` of the path) and the paths
``/v1/simulate`` accepts are all derived from this table; nothing else lists
the endpoints. docs/architecture.md says how to add one.

Serving a request is the same for every row (:meth:`Endpoint.answer`):
validate the body, make the designer call, build the answer and, for a
replayable design, add the trajectory and pictures its ``simulate`` and
``render`` options ask for.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from fastapi.exceptions import RequestValidationError
from pydantic import BaseModel

from . import calls, designs, responses, studies
from .body import ParsedBody
from .examples import Example, examples_for
from .limits import check_extras
from .schemas.affine import AffineRequest, AffineResponse
from .schemas.assign import AssignRequest, AssignResponse
from .schemas.formations import CircularRequest, DesignResponse, FormationRequest, RigidRequest
from .schemas.hierarchical import HierarchicalRequest
from .schemas.repair import RepairRequest, RepairResponse
from .schemas.simulate import SimulateResponse, simulate_models
from .schemas.studies import LinkFailureResponse, link_failure_model
from .schemas.teams import TeamAgents
from .schemas.topology import (
    EigenvaluesRequest,
    EigenvaluesResponse,
    PredictRequest,
    PredictResponse,
    TopologyDesignRequest,
)
from .settings import Settings

__all__ = ["Endpoint", "ENDPOINTS", "REPLAYABLE", "endpoint", "SimulateRequest", "DesignRequestRef"]


#: up to this many agents a ``small_inline`` design is answered on the event loop
INLINE_AGENTS = 16


def _small_shapes(document: Any, depth: int = 0) -> bool:
    """No ``shape`` in ``document`` (a parsed JSON body) has an entry above INLINE_AGENTS."""
    if depth > 32:
        return False
    if isinstance(document, dict):
        shape = document.get("shape")
        if shape is not None and not (
            isinstance(shape, list)
            and all(isinstance(k, int) and k <= INLINE_AGENTS for k in shape)
        ):
            return False
        return all(_small_shapes(v, depth + 1) for v in document.values())
    if isinstance(document, list) and document and isinstance(document[0], dict | list):
        return all(_small_shapes(v, depth + 1) for v in document)
    return True


@dataclass(frozen=True)
class Endpoint:
    """One ``POST`` endpoint: what it accepts, which designer call it makes, what it answers."""

    #: the URL path, e.g. ``/v1/formations/rigid``
    path: str
    #: the resource: the OpenAPI tag and the first half of the operation id
    tag: str
    #: the second half of the operation id (``<tag>-<name>``), the generated clients' name
    name: str
    #: one line for the OpenAPI document
    summary: str
    #: the operation's description (Markdown)
    description: str
    #: the pydantic request model (validated in the worker thread, see :mod:`service.body`)
    request: type[BaseModel]
    #: the response model, for the document and the generated clients
    response: type[BaseModel]
    #: the one designer call: ``design(request, settings) -> designer result``
    design: Callable[[Any, Settings], Any]
    #: the response builder: ``build(result, request, settings) -> dict``
    build: Callable[[Any, Any, Settings], dict[str, Any]]
    #: a design ``/v1/simulate`` can replay (its request has ``simulate`` and ``render``)
    replayable: bool = False
    #: closed-form or one-solve designs: answered on the event loop when small (runs_inline)
    small_inline: bool = False

    @property
    def examples(self) -> list[Example]:
        """The paper's worked examples posted to this endpoint."""
        return examples_for(self.path)

    def inline_candidate(self, document: Any) -> bool:
        """Whether the parsed body may be validated on the event loop (before :meth:`runs_inline`).

        Only rows marked ``small_inline``, and only when no array of the body
        declares a ``shape`` beyond :data:`INLINE_AGENTS`: validation densifies
        coo matrices, and a short body can declare a large one.
        """
        return self.small_inline and _small_shapes(document)

    def runs_inline(self, request: Any) -> bool:
        """Whether ``request`` is small enough to answer on the event loop.

        A row marked ``small_inline`` whose closed loop has at most
        :data:`INLINE_AGENTS` agents of scalar dynamics (not a team: each team
        agent is a local design of its own, milliseconds in all) and that asks
        for no trajectory or picture: a closed form or one small solve, well
        under a millisecond — less than handing it to a worker thread
        (docs/reliability.md).
        """
        if not self.small_inline or getattr(request, "simulate", None) is not None:
            return False
        if isinstance(getattr(request, "agents", None), TeamAgents):
            return False
        if getattr(request, "render", None) is not None:
            return False
        size = getattr(request, "closed_loop_size", None)
        return size is not None and size() <= INLINE_AGENTS

    def answer(self, request: Any, settings: Settings) -> dict[str, Any]:
        """The answer to a validated request (in the request's worker thread)."""
        result = self.design(request, settings)
        body = self.build(result, request, settings)
        if self.replayable:
            traj, pictures = calls.design_extras(result, request, settings)
            responses.add_extras(body, traj, pictures, request.encoding)
        return body


def repair_gain(body: Any, settings: Settings) -> Any:
    """``/v1/repair``: the gain of the request, or of the kept design ``design_id``."""
    if body.design_id is None:
        return calls.gain_repair(body, settings)
    return calls.gain_repair(body, settings, design=design_of(body, settings))


_DESIGNS = (
    Endpoint(
        path="/v1/assign",
        tag="assign",
        name="assign",
        summary="Exact eigenstructure assignment",
        description="Find F with (A + B F) V = V J (Moore 1976; Klein–Moore 1977; "
        "docs/theory.md §2).\n\nNon-achievable columns are a 422 `not_achievable` naming "
        "them, unless\n`project` is true; an ill-conditioned V is a 422 `ill_conditioned`.",
        request=AssignRequest,
        response=AssignResponse,
        design=calls.assign_design,
        build=responses.assignment_body,
        replayable=True,
        small_inline=True,
    ),
    Endpoint(
        path="/v1/formations",
        tag="formations",
        name="scalable",
        summary="Problem 1: scalable formation",
        description="x(t) → c f for every x(0): 0 simple with eigenvector f, the rest stable.",
        request=FormationRequest,
        response=DesignResponse,
        design=calls.formation_design,
        build=responses.design_body,
        replayable=True,
        small_inline=True,
    ),
    Endpoint(
        path="/v1/formations/rigid",
        tag="formations",
        name="rigid",
        summary="Problem 2: rigid formation of size d",
        description="x → c·1 + d f e^{jθ}: two leaders keep distance d|f₁ − f₀| (nonlinear law).",
        request=RigidRequest,
        response=DesignResponse,
        design=calls.rigid_design,
        build=responses.design_body,
        replayable=True,
        small_inline=True,
    ),
    Endpoint(
        path="/v1/formations/circular",
        tag="formations",
        name="circular",
        summary="Problem 3: circular motion (target encircling)",
        description="x → c·1 + c' f e^{jbt}: eigenvalue j·rate with eigenvector f.",
        request=CircularRequest,
        response=DesignResponse,
        design=calls.circular_design,
        build=responses.design_body,
        replayable=True,
        small_inline=True,
    ),
    Endpoint(
        path="/v1/formations/affine",
        tag="formations",
        name="affine",
        summary="Formations in 2-D and 3-D: barycentric anchors, pinned leaders",
        description="Real points P (N × 2 or N × 3): d + 1 leaders, each follower listening to "
        "d + 1 anchors with barycentric weights (docs/theory.md §13).\n\nPinned leaders "
        "(`targets` or `pose`) give the formation at the pose asked for, free ones an affine "
        "image of it; degenerate P (coplanar, coincident points) is a 422 `invalid_input`, "
        "allowed links that leave agents without anchors a 422 `infeasible` naming them.",
        request=AffineRequest,
        response=AffineResponse,
        design=calls.affine_design,
        build=responses.affine_body,
    ),
    Endpoint(
        path="/v1/hierarchical",
        tag="hierarchical",
        name="hierarchical",
        summary="Hierarchical synthesis (Section V)",
        description="Groups converge to their local shapes, leaders to theirs; O(n) and sparse.",
        request=HierarchicalRequest,
        response=DesignResponse,
        design=calls.hierarchical_design,
        build=responses.design_body,
        replayable=True,
    ),
    Endpoint(
        path="/v1/topology/predict",
        tag="topology",
        name="predict",
        summary="Predict the graph of an eigenstructure (Theorem 2)",
        description="The graph of M = V J V⁻¹: every gain assigning this eigenstructure has it.",
        request=PredictRequest,
        response=PredictResponse,
        design=calls.edge_prediction,
        build=responses.prediction_body,
    ),
    Endpoint(
        path="/v1/topology/eigenvalues",
        tag="topology",
        name="choose_eigenvalues",
        summary="Choose eigenvalues for requested zeros (convex)",
        description="With V fixed, zeros of M are linear in λ: an LP/SOCP (cvxpy + Clarabel, "
        "docs/theory.md §6).\n\nInfeasible requests are a 422 `infeasible` naming the "
        "conflicting constraints.",
        request=EigenvaluesRequest,
        response=EigenvaluesResponse,
        design=calls.eigenvalue_choice,
        build=responses.choice_body,
    ),
    Endpoint(
        path="/v1/topology/design",
        tag="topology",
        name="design_topology",
        summary="Design a certified gain inside an allowed edge set",
        description="A spanning tree of the allowed graph, improved by a certified convex "
        "model.\n\nSee docs/theory.md §6.\n\nNo spanning tree in the allowed graph is a 422 "
        "`infeasible`.",
        request=TopologyDesignRequest,
        response=DesignResponse,
        design=calls.topology_design,
        build=responses.design_body,
        replayable=True,
    ),
    Endpoint(
        path="/v1/repair",
        tag="repair",
        name="repair",
        summary="Remove forbidden edges from a gain",
        description="The paper's pseudo-inverse repair, or a certified convex one "
        "(docs/theory.md §5).\n\nWhether Problem 1 still holds after the repair is reported "
        "in\n`verification.converges` (with notes), not raised: the paper's method\ncarries no "
        "guarantee.",
        request=RepairRequest,
        response=RepairResponse,
        design=repair_gain,
        build=responses.repair_body,
    ),
)

#: the design endpoints ``/v1/simulate`` replays, in the table's order
REPLAYABLE: tuple[str, ...] = tuple(e.path for e in _DESIGNS if e.replayable)

DesignRequestRef, SimulateRequest = simulate_models(
    {e.path: e.request for e in _DESIGNS if e.replayable}
)
LinkFailureRequest = link_failure_model(DesignRequestRef)


def replay(body: Any, settings: Settings) -> tuple[Any, Any, dict[str, Any] | None]:
    """``/v1/simulate``: the design its request makes, its trajectory and pictures."""
    target, request = _design_request(body, settings)
    # the trajectory and render limits, from the request, before the design runs
    check_extras(request, settings, simulate=body, render=body.render)
    design = target.design(request, settings)
    traj = calls.run_simulation(design, body, settings)
    pictures = calls.render_svg(design, traj, settings) if body.render == "svg" else None
    return design, traj, pictures


def design_of(body: Any, settings: Settings) -> Any:
    """A study's design: what its ``design`` (or ``design_id``) makes (no trajectory, no
    pictures)."""
    target, request = _design_request(body, settings)
    return target.design(request, settings)


def study_link_failures(body: Any, settings: Settings) -> Any:
    """``/v1/studies/link-failures``: the design its request makes, then the study."""
    return studies.link_failure_study(body, settings, design_of(body, settings))


def _design_request(body: Any, settings: Settings) -> tuple[Endpoint, Any]:
    """The row and validated request that made the design ``body`` refers to (``design``, or
    ``design_id`` of a kept one); errors located under body.design.body or body.design_id."""
    if body.design_id is not None:
        path, inner = designs.reference(settings, body.design_id, REPLAYABLE)
        where = ["body", "design_id"]
    else:
        path, inner = body.design.endpoint, body.design.body
        where = ["body", "design", "body"]
    target = endpoint(path)
    inner = {k: v for k, v in inner.items() if k not in ("simulate", "render")}
    try:
        return target, ParsedBody(target.request, inner, settings).validate()
    except RequestValidationError as err:
        raise RequestValidationError(
            [{**e, "loc": [*where, *e["loc"][1:]]} for e in err.errors()]
        ) from None


#: every POST endpoint, in the order of the OpenAPI document
ENDPOINTS: tuple[Endpoint, ...] = (
    *_DESIGNS,
    Endpoint(
        path="/v1/simulate",
        tag="simulate",
        name="simulate",
        summary="Simulate a design",
        description="Exact trajectories for linear designs, an ODE for the rigid formation "
        "(docs/theory.md §9).",
        request=SimulateRequest,
        response=SimulateResponse,
        design=replay,
        build=responses.simulation_body,
    ),
    Endpoint(
        path="/v1/studies/link-failures",
        tag="studies",
        name="link_failures",
        summary="Link-failure robustness of a design",
        description="For every set of up to `k` failed links (or a random `sample`), does the "
        "team still converge, to which shape, with what margin (Problem 1 recomputed on the "
        "perturbed closed loop, docs/theory.md §3). Large studies belong in a job "
        "(`POST /v1/jobs`): they report progress and run on a process pool, or on the Dask "
        "cluster FORMATION_DASK_ADDRESS names.",
        request=LinkFailureRequest,
        response=LinkFailureResponse,
        design=study_link_failures,
        build=responses.link_failure_body,
    ),
)

_BY_PATH = {e.path: e for e in ENDPOINTS}


def endpoint(path: str) -> Endpoint:
    """The row for ``path`` (KeyError for a path that is not a POST endpoint)."""
    return _BY_PATH[path]
