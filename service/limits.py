"""Every limit of the service in one place: agent counts, convex models, samples, pictures.

Each ``check_*`` refuses a request over one of the ``Settings.max_*`` limits
with a 422 ``limit_exceeded`` problem that names the setting; they read the
request (never design anything), so that a refused request costs nothing.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from designer.groups import balanced_group_sizes

from .errors import ServiceError
from .schemas.hierarchical import HierarchicalRequest
from .settings import Settings

__all__ = [
    "check_agents",
    "check_convex_agents",
    "check_convex_model",
    "check_eigenvalue_agents",
    "check_simulation_limits",
    "check_render_agents",
    "check_hierarchical_groups",
    "check_extras",
]


def check_agents(n: int, settings: Settings, *, dense: bool) -> None:
    """Refuse problems over the agent limits (422 ``limit_exceeded``)."""
    limit = settings.max_dense_agents if dense else settings.max_structured_agents
    if n > limit:
        kind = "dense" if dense else "structured"
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents exceed the {kind} limit of {limit} "
            f"(FORMATION_MAX_{kind.upper()}_AGENTS)"
            + (
                "; structured topologies (star, line, tree, cycle) scale further." if dense else "."
            ),
            agents=n,
            limit=limit,
        )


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
    n = int(body.closed_loop_size())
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


def _sparse_convex(certificate: str, A: Any, n: int, objective: str) -> bool:
    """Whether the convex model is the sparse one (designer.optimize.certificates.choose;
    objectives links and cost choose it under auto)."""
    from designer.optimize.certificates import AUTO, choose
    from designer.optimize.design import SPARSE_OBJECTIVES

    scalar = np.ndim(A) == 1
    if objective in SPARSE_OBJECTIVES and certificate == AUTO and scalar:
        return True
    return choose(certificate, n, scalar).sparse


def check_convex_model(
    certificate: str, A: Any, n: int, settings: Settings, *, objective: str = "gain"
) -> None:
    """The limits of a certified convex model: the sparse one is O(edges + n) and has its own
    (FORMATION_MAX_SPARSE_CONVEX_AGENTS); the dense ones keep the dense agent limit and
    FORMATION_MAX_CONVEX_AGENTS."""
    if not _sparse_convex(certificate, A, n, objective):
        check_agents(n, settings, dense=True)
        check_convex_agents(n, settings)
        return
    limit = settings.max_sparse_convex_agents
    if n > limit:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents exceed the limit of {limit} for the sparse convex model "
            "(FORMATION_MAX_SPARSE_CONVEX_AGENTS).",
            agents=n,
            limit=limit,
        )
