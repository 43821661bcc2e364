"""The studies' designer calls: a design from its request, then one study over it.

Where the study's tasks run: on the Dask scheduler ``FORMATION_DASK_ADDRESS`` names; else,
in a job's worker process, on a process pool (:func:`designer.parallel.run_tasks`); else,
in a synchronous request, in the request's thread.  Progress reaches the job's store
(:mod:`service.jobs.progress`).  The answer does not depend on where it ran.
"""

from __future__ import annotations

import math
from typing import Any

from designer.design import FormationDesign
from designer.robustness import LinkFailureStudy, link_failures

from .errors import ServiceError
from .jobs import progress
from .settings import Settings

__all__ = ["link_failure_study", "study_engine"]


#: studies of fewer failure sets than this run in the job's worker itself: a process pool's
#: start-up (seconds) would cost more than it saves
PARALLEL_SETS = 5000


def study_engine(settings: Settings, sets: int) -> Any:
    """The engine of :func:`designer.parallel.run_tasks` for a study (module docstring)."""
    if settings.dask_address:
        return settings.dask_address
    return None if progress.in_job() and sets >= PARALLEL_SETS else "serial"


def link_failure_study(request: Any, settings: Settings, design: Any) -> LinkFailureStudy:
    """Study the link failures of ``design``, what ``request.design`` made.

    The endpoint table makes the design (:func:`service.endpoints.design_of`) and passes it
    in, so this module does not look endpoints up.
    """
    if not isinstance(design, FormationDesign) or design.problem != "scalable":
        raise ServiceError(
            422,
            "invalid_input",
            f"{request.design.endpoint} did not make a Problem 1 (scalable) formation design; "
            "link failures are studied on /v1/formations, /v1/hierarchical or "
            "/v1/topology/design designs.",
        )
    # the graph's edges bound the links that can fail (links carry feedback: with a full A
    # some edges are physical coupling only)
    n_links = int(design.graph.edge_count)
    limit = settings.max_study_sets
    total = sum(math.comb(n_links, s) for s in range(1, min(request.k, n_links) + 1))
    if request.sample is None and total > limit:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{total} failure sets of up to {request.k} of {n_links} links exceed the limit "
            f"of {limit} (FORMATION_MAX_STUDY_SETS); give sample (a random sample) or a "
            "smaller k.",
            sets=total,
            limit=limit,
        )
    if request.sample is not None and request.sample > limit:
        raise ServiceError(
            422,
            "limit_exceeded",
            f"a sample of {request.sample} sets exceeds the limit of {limit} "
            "(FORMATION_MAX_STUDY_SETS).",
            sets=request.sample,
            limit=limit,
        )
    progress.report(0.0, "link failures", f"{n_links} links")
    return link_failures(
        design,
        k=request.k,
        sample=request.sample,
        seed=request.seed,
        engine=study_engine(settings, min(total, request.sample or total)),
        progress=progress.task_progress("link failures"),
    )
