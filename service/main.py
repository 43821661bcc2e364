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

from .app import build_app, limit_blas_threads, operation_id
from .jobs.manager import close_jobs, jobs_of, run_as_job, store_exists
from .routes import designs, examples, health, jobs
from .routing import ROUTERS as DESIGN_ROUTERS
from .routing import SERVED
from .settings import Settings

__all__ = ["create_app", "app", "operation_id", "ROUTERS", "limit_blas_threads"]

#: one router per resource, in the order of the document: the endpoint table's, the jobs, then
#: kept designs, then the GETs
ROUTERS = (*DESIGN_ROUTERS, jobs.router, designs.router, examples.router, health.router)


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application with ``settings`` (default: from the environment)."""
    settings = settings or Settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        # jobs kept before: recover what a dead server left running, and run the queue
        if store_exists(app.state.settings):
            jobs_of(app)
        yield
        close_jobs(app)
        app.state.decoder.close()

    app = build_app(settings, ROUTERS, lifespan=lifespan, served=SERVED)
    # large synchronous requests go to a job worker (FORMATION_WORKER_AGENTS); a job worker's
    # own application (service.jobs.worker.job_app) has no such hook
    app.state.run_as_job = run_as_job
    return app


app = create_app()
