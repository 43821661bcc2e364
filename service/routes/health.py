"""``GET /health``: liveness and version (answered in the event loop, never blocked)."""

from __future__ import annotations

from fastapi import APIRouter

import designer

from ..schemas.examples import HealthOut

router = APIRouter(tags=["health"])


@router.get("/health", response_model=HealthOut, summary="Liveness and version")
async def health() -> HealthOut:
    """Answers immediately, also while large requests are being decoded and solved."""
    return HealthOut(status="ok", version=designer.__version__)
