"""``GET /v1/examples`` and ``/v1/examples/{name}``: the paper's examples, ready to send."""

from __future__ import annotations

from fastapi import APIRouter

from ..errors import PROBLEM_CONTENT, ServiceError
from ..examples import EXAMPLES, Example
from ..schemas.examples import ExampleList, ExampleOut

router = APIRouter(prefix="/v1/examples", tags=["examples"])


def _out(example: Example) -> ExampleOut:
    return ExampleOut(
        name=example.name,
        description=example.description,
        endpoint=example.endpoint,
        body=example.body,
    )


@router.get("", response_model=ExampleList, summary="List the paper's worked examples")
async def list_examples() -> ExampleList:
    """Every example: name, description, the endpoint to POST to, and the body."""
    return ExampleList(examples=[_out(e) for e in EXAMPLES])


@router.get(
    "/{name}",
    response_model=ExampleOut,
    summary="One worked example",
    responses={404: {"description": "No such example (not_found).", "content": PROBLEM_CONTENT}},
)
async def get_example(name: str) -> ExampleOut:
    """The example called ``name`` (see the list for the names)."""
    for example in EXAMPLES:
        if example.name == name:
            return _out(example)
    names = ", ".join(e.name for e in EXAMPLES)
    raise ServiceError(404, "not_found", f"no example named {name!r}; the examples are: {names}.")
