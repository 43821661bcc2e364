"""The OpenAPI document: FastAPI's, plus the request models read off the event loop.

Routes read their bodies raw (:mod:`service.body`), so FastAPI does not see
the request models; their schemas are generated here in validation mode and
merged into ``components.schemas``.  A name used both by a request and a
response must have the same schema in both (no ``-Input``/``-Output``
split); building the document fails otherwise.  Components are sorted by
name so that the committed ``openapi/openapi.json`` is stable.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from pydantic.json_schema import models_json_schema

from .body import REQUEST_MODELS
from .errors import Problem
from .examples import Example

__all__ = ["build_openapi", "media_examples"]

DESCRIPTION = """\
Design formation-control gains for multi-agent systems by eigenstructure
assignment (Motoyama & Cai, "Top-Down Synthesis of Multi-Agent Formation
Control").

**Wire conventions.** A complex array is `{"re": [...], "im": [...]}` of equal
shapes; a purely real input may be a plain (nested) array and a scalar a plain
number. Every complex-typed field of a response uses `{"re", "im"}`, real or
not. A sparse matrix is `{"format": "coo", "shape": [rows, cols], "row": [...],
"col": [...], "re": [...], "im": [...]}`, a dense one `{"format": "dense", "re":
[[...]], "im": [[...]]}`. Agents are 0-based; an edge `{"source": j, "target":
i, "weight": {"re", "im"}}` means agent i uses agent j's state (M[i, j] ≠ 0).
Agents are `{"a": [...], "b": [...]}` (diagonal) or `{"A": ..., "B": ...}`.
Large arrays may travel as `{"dtype": "float64" | "complex128" | "int64",
"shape": [...], "base64": "..."}` (little-endian, C order, padded base64),
accepted anywhere an array is; answers use it when the request says
`"encoding": "base64"`.

**Errors.** Schema violations: 422 with FastAPI's `{"detail": [...]}`. Requests
that are well-formed but cannot be designed: 422 `application/problem+json`
(RFC 9457) with a stable `code` (`not_achievable`, `ill_conditioned`,
`infeasible`, `invalid_input`, `limit_exceeded`, …) and the offending indices.
Bodies over the size limit: 413.

**Limits** are set by `FORMATION_*` environment variables (see the README).
"""


def media_examples(examples: list[Example]) -> dict[str, Any]:
    """Named OpenAPI examples for a request body."""
    return {e.name: {"summary": e.description, "value": e.body} for e in examples}


def build_openapi(app: FastAPI) -> dict[str, Any]:
    """FastAPI's document with the request schemas added (cached on the app)."""
    if app.openapi_schema:
        return app.openapi_schema
    schema = get_openapi(
        title=app.title,
        version=app.version,
        description=app.description,
        routes=app.routes,
        tags=app.openapi_tags,
    )
    models = [(m, "validation") for _, m in sorted(REQUEST_MODELS.items())]
    models.append((Problem, "serialization"))
    _, defs = models_json_schema(models, ref_template="#/components/schemas/{model}")
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    for name, definition in defs.get("$defs", {}).items():
        if name in components and components[name] != definition:
            raise RuntimeError(
                f"schema {name!r} differs between its request and response uses; "
                "give the request and the response their own models."
            )
        components[name] = definition
    # the 422 answer of design routes: FastAPI's validation body or a problem document
    components["UnprocessableEntity"] = {
        "title": "UnprocessableEntity",
        "description": "A 422 answer: FastAPI's validation body (schema violations) or an "
        "RFC 9457 problem document (requests that cannot be designed).",
        "anyOf": [
            {"$ref": "#/components/schemas/HTTPValidationError"},
            {"$ref": "#/components/schemas/Problem"},
        ],
    }
    schema["components"]["schemas"] = dict(sorted(components.items()))
    app.openapi_schema = schema
    return schema
