"""``GET /v1/designs/{id}``: a kept answer and the request that made it (docs/jobs.md)."""

from __future__ import annotations

from typing import Any

from pydantic import Field

from .common import ResponseModel

__all__ = ["KeptDesign"]


class KeptDesign(ResponseModel):
    """An answer kept with `?keep=true` (or a succeeded job's), with its request."""

    id: str = Field(description="The id (`design_id` in /v1/simulate, /v1/repair, studies).")
    endpoint: str = Field(description="The endpoint that answered.")
    created_at: float = Field(description="When it was kept, seconds since the Unix epoch.")
    request: dict[str, Any] = Field(description="The request body, as it was sent.")
    answer: dict[str, Any] = Field(
        description="The endpoint's answer, as it was given (the same body)."
    )
