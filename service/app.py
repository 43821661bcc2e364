"""The application factory: one ASGI application made of given routers.

:func:`service.main.create_app` builds the service with every router and the jobs; a job's
worker process (:mod:`service.jobs.worker`) builds the same application without the jobs
router, so its answer is what the synchronous endpoint gives.  This module imports neither
(no cycle between the server and its workers).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from contextlib import AbstractAsyncContextManager
from typing import Any

from fastapi import APIRouter, FastAPI
from fastapi.routing import APIRoute

import designer

from .body import BodyDecoder
from .docs import install_docs
from .errors import install_handlers
from .media import JsonBodyOnly
from .openapi import DESCRIPTION, build_openapi
from .routing import install_lane
from .security import install_security
from .settings import Settings
from .web import install_web

__all__ = ["build_app", "operation_id", "limit_blas_threads", "TAGS"]

TAGS = [
    {"name": "assign", "description": "Exact eigenstructure assignment (docs/theory.md §2)."},
    {
        "name": "formations",
        "description": "Problems 1–3: scalable, rigid, circular (docs/theory.md §3).",
    },
    {
        "name": "hierarchical",
        "description": "Hierarchical synthesis (Section V, docs/theory.md §8).",
    },
    {
        "name": "topology",
        "description": "Graphs from eigenstructures (Theorem 2), eigenvalue choice and topology "
        "design by convex optimisation (docs/theory.md §4, §6).",
    },
    {"name": "repair", "description": "Removing forbidden edges from a gain (docs/theory.md §5)."},
    {"name": "simulate", "description": "Closed-loop trajectories (docs/theory.md §9)."},
    {
        "name": "jobs",
        "description": "Any POST request answered in the background: durable, with progress "
        "and cancellation (docs/jobs.md).",
    },
    {
        "name": "designs",
        "description": "Answers kept with `?keep=true` (or a job's), referred to by "
        "`design_id` (docs/jobs.md).",
    },
    {"name": "examples", "description": "The paper's worked examples as request bodies."},
    {"name": "health", "description": "Liveness."},
]


def operation_id(route: APIRoute) -> str:
    """Deterministic operation ids ``<tag>-<function name>`` for generated clients."""
    # untagged routes (the docs pages) are not in the schema; any stable id will do
    return f"{route.tags[0]}-{route.name}" if route.tags else route.name


def limit_blas_threads(threads: int) -> None:
    """Cap the BLAS/LAPACK threads of this process (0: leave the library's default).

    Process-wide (threadpoolctl, for every OpenBLAS/MKL loaded).  Several
    workers with multithreaded OpenBLAS on a few cores make the small solves
    of an n = 5 design a hundred times slower (threads that wait for work
    compete with the workers), see docs/reliability.md.
    """
    if threads > 0:
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=threads)


def build_app(
    settings: Settings,
    routers: Iterable[APIRouter],
    *,
    lifespan: Callable[[FastAPI], AbstractAsyncContextManager[Any]] | None = None,
    pages: bool = True,
    served: dict[str, str] | None = None,
) -> FastAPI:
    """The application of ``routers`` with ``settings``.

    ``lifespan`` runs around the application's life (FastAPI's); ``pages`` adds the
    documentation pages and the page at ``/`` (a job worker has no use for them);
    ``served`` maps a library function to the path that serves it, for error messages
    that name one (:func:`service.errors.wire_words`).
    """
    limit_blas_threads(settings.blas_threads)
    app = FastAPI(
        title="formation-designer",
        version=designer.__version__,
        description=DESCRIPTION,
        openapi_tags=TAGS,
        generate_unique_id_function=operation_id,
        lifespan=lifespan,
        docs_url=None,
        redoc_url=None,
    )
    app.state.settings = settings
    app.state.decoder = BodyDecoder(settings)
    app.state.jobs = None
    app.state.served = served or {}
    install_handlers(app)
    routers = tuple(routers)
    for router in routers:
        app.include_router(router)
    install_lane(app, routers)  # fixed paths without the router's search
    if pages:
        install_docs(app)
        install_web(app)
    app.openapi = lambda: build_openapi(app)  # type: ignore[method-assign]
    app.add_middleware(JsonBodyOnly)  # 415 before a body is read (inside the key check)
    install_security(app, settings)
    return app
