"""``GET /v1/examples``: the paper's worked examples as request bodies."""

from __future__ import annotations

from typing import Any

from pydantic import Field

from .common import ResponseModel

__all__ = ["ExampleOut", "ExampleList", "HealthOut"]


class ExampleOut(ResponseModel):
    """A ready-to-send request body taken from the paper."""

    name: str = Field(description="Short name, used in /v1/examples/{name}.")
    description: str = Field(description="Which example of the paper, and what it shows.")
    endpoint: str = Field(description="Path to POST the body to, e.g. /v1/assign.")
    body: dict[str, Any] = Field(description="The request body, in the wire format.")


class ExampleList(ResponseModel):
    """Every worked example the service knows."""

    examples: list[ExampleOut] = Field(description="The examples, in the paper's order.")


class HealthOut(ResponseModel):
    """Liveness."""

    status: str = Field(description="Always `ok` when the service answers.")
    version: str = Field(description="Version of formation-designer.")
