"""ASGI application: ``uvicorn service.main:app`` (built by :func:`create_app`).

The service is thin: each route validates its body (off the event loop),
translates it to numpy (:mod:`service.wire`), makes one designer call in a
worker thread and translates the result back.  Domain errors become RFC 9457
problem+json through one ``DesignError`` handler (:mod:`service.errors`).
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.routing import APIRoute

import designer

from .body import BodyDecoder
from .docs import install_docs
from .errors import install_handlers
from .jobs.manager import close_jobs, jobs_of, store_exists
from .media import JsonBodyOnly
from .openapi import DESCRIPTION, build_openapi
from .routes import examples, health, jobs
from .routing import ROUTERS as DESIGN_ROUTERS
from .security import install_security
from .settings import Settings
from .web import install_web

__all__ = ["create_app", "app", "operation_id", "ROUTERS", "limit_blas_threads"]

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
    {"name": "examples", "description": "The paper's worked examples as request bodies."},
    {"name": "health", "description": "Liveness."},
]

#: one router per resource, in the order of the document: the endpoint table's, the jobs, then
#: the GETs
ROUTERS = (*DESIGN_ROUTERS, jobs.router, examples.router, health.router)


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


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application with ``settings`` (default: from the environment)."""
    settings = settings or Settings()
    limit_blas_threads(settings.blas_threads)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        # jobs kept before: recover what a dead server left running, and run the queue
        if store_exists(app.state.settings):
            jobs_of(app)
        yield
        close_jobs(app)
        app.state.decoder.close()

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
    install_handlers(app)
    for router in ROUTERS:
        app.include_router(router)
    install_docs(app)
    install_web(app)
    app.openapi = lambda: build_openapi(app)  # type: ignore[method-assign]
    app.add_middleware(JsonBodyOnly)  # 415 before a body is read (inside the key check)
    install_security(app, settings)
    return app


app = create_app()
