"""Problem details (RFC 9457) for domain and service errors.

A request that is well-formed but cannot be designed (not achievable,
ill-conditioned, infeasible, …) is answered 422 with
``application/problem+json``: ``type``, ``title``, ``status``, ``detail``,
the designer's stable ``code`` and the offending indices, all taken from
:meth:`designer.DesignError.to_dict`.  Schema violations keep FastAPI's own
422 body (``{"detail": [...]}``).
"""

from __future__ import annotations

import re
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import Response
from pydantic import BaseModel, ConfigDict, Field
from starlette.exceptions import HTTPException as StarletteHTTPException

from designer import DesignError

from .wire import WireError, dumps

__all__ = [
    "ServiceError",
    "Problem",
    "problem_response",
    "install_handlers",
    "wire_words",
    "PROBLEM_RESPONSES",
    "PROBLEM_MEDIA_TYPE",
    "PROBLEM_CONTENT",
]

PROBLEM_MEDIA_TYPE = "application/problem+json"

_TITLES = {
    "design_error": "Design error",
    "invalid_input": "Invalid input",
    "not_achievable": "Eigenvectors not achievable",
    "ill_conditioned": "Ill-conditioned eigenvectors",
    "infeasible": "Infeasible design",
    "solver_failed": "Convex solver failed",
    "limit_exceeded": "Limit exceeded",
    "body_too_large": "Request body too large",
    "unsupported_media_type": "Unsupported media type",
    # service.connections (written by the protocol, before the application)
    "request_timeout": "Request timeout",
    "busy": "Too many large requests in flight",
    "not_found": "Not found",
    # service.security
    "unauthorized": "API key required",
    "forbidden": "API key not accepted",
    "internal_error": "Internal server error",
    # service.jobs
    "idempotency_conflict": "Idempotency key reused",
    "job_not_finished": "Job not finished",
    "job_cancelled": "Job cancelled",
    "job_time_limit": "Job time limit",
    "worker_crashed": "Job worker crashed",
    "worker_lost": "Job worker lost",
    "method_not_allowed": "Method not allowed",
    "http_error": "HTTP error",
}


class ServiceError(Exception):
    """An error the service itself raises (limits, unknown names), with an HTTP status."""

    def __init__(self, status: int, code: str, detail: str, **details: Any) -> None:
        super().__init__(detail)
        self.status = status
        self.code = code
        self.detail = detail
        self.details = details


class Problem(BaseModel):
    """An RFC 9457 problem document, with the designer's machine-readable ``code``."""

    model_config = ConfigDict(extra="allow")

    type: str = Field(
        description="URI reference naming the problem type: `urn:formation-designer:<code>`."
    )
    title: str = Field(description="Short human-readable summary of the problem type.")
    status: int = Field(description="The HTTP status code.")
    detail: str = Field(description="What was wrong with this request, and what to do.")
    code: str = Field(
        description="Stable machine-readable name, one of: "
        + ", ".join(f"`{code}`" for code in _TITLES)
        + "."
    )
    columns: list[int] | None = Field(
        None, description="0-based eigenvector columns at fault (not_achievable, invalid_input)."
    )
    residuals: list[float] | None = Field(
        None, description="For each failing column, its relative distance from achievability."
    )
    condition: float | None = Field(
        None, description="Condition number of the eigenvector matrix (ill_conditioned)."
    )
    nodes: list[int] | None = Field(None, description="0-based agents at fault, when some are.")


#: members of a problem document that details must not overwrite
_RESERVED = {"type", "title", "status", "detail", "code"}


def problem_response(status: int, code: str, detail: str, /, **details: Any) -> Response:
    # a designer detail named like a problem member (a solver's "status") keeps its value
    # under a prefixed name
    details = {(f"solver_{k}" if k in _RESERVED else k): v for k, v in details.items()}
    body = {
        "type": f"urn:formation-designer:{code}",
        "title": _TITLES.get(code, "Error"),
        "status": status,
        "detail": detail,
        "code": code,
        **details,
    }
    return Response(dumps(body), status_code=status, media_type=PROBLEM_MEDIA_TYPE)


#: the designer's parameter names the request calls otherwise, per path (None: every path)
_WIRE_NAMES: dict[str | None, dict[str, str]] = {
    None: {"f": "formation"},
    "/v1/formations/affine": {"P": "positions", "X0": "initial_positions"},
}
#: a parameter as the subject of a clause: "f must have 5 entries", "(X0 is …"
_SUBJECT = re.compile(r"(^|[;:.] |\()([A-Za-z]\w*)(?= (?:must|is|has|needs)\b)")
#: a parameter in the library's keyword spelling: "needs parent=", "pass eigenvalues= and …"
#: (not an assignment with its value: "topology='tree'")
_KEYWORD = re.compile(r"\b([A-Za-z_]\w*)=(?=[\s,.;:)]|$)")
#: a keyword argument with its value, as JSON: "project=True" → '"project": true'
_ARGUMENT = re.compile(r"\b([A-Za-z_]\w*)=(True|False|None|'[^'\s]*')")
_JSON_VALUES = {"True": "true", "False": "false", "None": "null"}
#: a library function named in a message: "designer.spanning_tree builds one"
_FUNCTION = re.compile(r"\bdesigner\.((?:[a-z_]\w*\.)*)([A-Za-z_]\w*)")


def wire_words(message: str, path: str, served: dict[str, str] | None = None) -> str:
    """A designer message in the request's words.

    ``f must …`` → ``formation must …``; the keyword spelling ``parent=`` →
    ``parent`` (the request's field), ``project=True`` → ``"project": true``
    and ``topology='tree'`` → ``"topology": "tree"``; ``designer.formation`` → ``POST
    /v1/formations`` for a function an endpoint serves (``served``: function
    name → path), "the Python library's ``designer.spanning_tree``" otherwise.
    """
    names = {**_WIRE_NAMES[None], **_WIRE_NAMES.get(path, {})}
    message = _SUBJECT.sub(lambda m: m.group(1) + names.get(m.group(2), m.group(2)), message)
    message = _KEYWORD.sub(lambda m: names.get(m.group(1), m.group(1)), message)

    def argument(m: re.Match[str]) -> str:
        value = m.group(2)
        json = _JSON_VALUES.get(value) or '"' + value[1:-1] + '"'
        return f'"{names.get(m.group(1), m.group(1))}": {json}'

    message = _ARGUMENT.sub(argument, message)
    served = served or {}

    def function(m: re.Match[str]) -> str:
        if not m.group(1) and m.group(2) in served:
            return f"POST {served[m.group(2)]}"
        return f"the Python library's {m.group(0)}"

    return _FUNCTION.sub(function, message)


def _design_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, DesignError)
    info = exc.to_dict()
    code = str(info.pop("code"))
    detail = wire_words(str(info.pop("detail")), request.url.path, request.app.state.served)
    return problem_response(422, code, detail, **info)


def _service_error(_: Request, exc: Exception) -> Response:
    assert isinstance(exc, ServiceError)
    return problem_response(exc.status, exc.code, exc.detail, **exc.details)


def _wire_error(_: Request, exc: Exception) -> Response:
    # raised outside validation, e.g. while encoding an answer (dense output too large)
    assert isinstance(exc, WireError)
    return problem_response(422, exc.code, str(exc))


def _http_error(request: Request, exc: Exception) -> Response:
    # the router's own 404 (no such path) and 405 (wrong method): problem documents too
    assert isinstance(exc, StarletteHTTPException)
    status, path = exc.status_code, request.url.path
    headers = dict(exc.headers or {})
    if status == 404:
        code, detail = "not_found", f"no endpoint at {path}; /openapi.json lists the endpoints."
    elif status == 405:
        allowed = headers.get("Allow") or headers.get("allow")
        code = "method_not_allowed"
        detail = f"{request.method} is not allowed on {path}" + (
            f"; use {allowed}." if allowed else "."
        )
    else:
        code, detail = "http_error", str(exc.detail)
    response = problem_response(status, code, detail)
    response.headers.update(headers)
    return response


def install_handlers(app: FastAPI) -> None:
    """One handler per error family; domain errors all go through ``DesignError``."""
    app.add_exception_handler(DesignError, _design_error)
    app.add_exception_handler(ServiceError, _service_error)
    app.add_exception_handler(WireError, _wire_error)
    app.add_exception_handler(StarletteHTTPException, _http_error)


PROBLEM_CONTENT = {PROBLEM_MEDIA_TYPE: {"schema": {"$ref": "#/components/schemas/Problem"}}}

#: ``responses=`` for design routes: the problem+json answers they can give
PROBLEM_RESPONSES: dict[int | str, dict[str, Any]] = {
    413: {"description": "Request body too large (body_too_large).", "content": PROBLEM_CONTENT},
    415: {
        "description": "The body is not declared as uncompressed UTF-8 JSON: a Content-Type "
        "other than application/json (or application/*+json), a charset other than UTF-8, or a "
        "Content-Encoding (unsupported_media_type).",
        "content": PROBLEM_CONTENT,
    },
    422: {
        "description": "Schema violation (FastAPI's validation body, application/json) or a "
        "request that cannot be designed (application/problem+json with a `code`).",
        "content": {
            # one schema for both bodies, so that generated clients parse either
            "application/json": {"schema": {"$ref": "#/components/schemas/UnprocessableEntity"}},
            **PROBLEM_CONTENT,
        },
    },
}
