"""``GET /v1/designs/{id}``: a kept answer (``?keep=true`` or a succeeded job) by its id.

The route only reads the store (:mod:`service.designs`); the answer's bytes are passed on
as they were kept.
"""

from __future__ import annotations

import anyio.to_thread
import orjson
from fastapi import APIRouter, Request
from fastapi.responses import Response

from .. import designs
from ..errors import PROBLEM_CONTENT
from ..schemas.designs import KeptDesign

router = APIRouter(prefix="/v1/designs", tags=["designs"])


@router.get(
    "/{design_id}",
    response_model=KeptDesign,
    responses={
        404: {"description": "No such kept design (not_found).", "content": PROBLEM_CONTENT}
    },
    summary="A kept design",
)
async def get_design(request: Request, design_id: str) -> Response:
    """The kept answer `design_id`, the endpoint that gave it and its request."""
    found = await anyio.to_thread.run_sync(designs.kept, request.app.state.settings, design_id)
    head = orjson.dumps({"id": found.id, "endpoint": found.endpoint, "created_at": found.created})
    document = b"".join((head[:-1], b',"request":', found.body, b',"answer":', found.answer, b"}"))
    return Response(document, media_type="application/json")
