"""ASGI application: ``uvicorn service.main:app``."""

from __future__ import annotations

from fastapi import FastAPI

import designer


def create_app() -> FastAPI:
    app = FastAPI(title="formation-designer", version=designer.__version__)

    @app.get("/health", tags=["health"])
    def health() -> dict[str, str]:
        return {"status": "ok", "version": designer.__version__}

    return app


app = create_app()
