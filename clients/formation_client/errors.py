"""Exceptions raised by the clients: one class per HTTP status, and the designer's errors.

The tree (after anthropic-sdk-python's ``_exceptions.py``)::

    FormationClientError
    ├── APIConnectionError            the request did not get an answer
    │   └── APITimeoutError
    ├── APIResponseError              an answer that is not what the endpoint documents
    └── APIStatusError                any 4xx / 5xx answer: status_code, code, detail, body
        ├── BadRequestError           400
        ├── AuthenticationError       401
        ├── PermissionDeniedError     403
        ├── NotFoundError             404 (unknown example name, …)
        ├── MethodNotAllowedError     405
        ├── ConflictError             409
        ├── PayloadTooLargeError      413 (body_too_large)
        ├── UnprocessableEntityError  422
        │   ├── RequestValidationError   FastAPI's schema-violation body (``errors``)
        │   └── DesignError              problem+json with a ``code`` (also a ValueError)
        │       ├── InvalidInputError        invalid_input
        │       ├── NotAchievableError       not_achievable (``columns``, ``residuals``)
        │       ├── IllConditionedError      ill_conditioned (``condition``)
        │       ├── InfeasibleDesignError    infeasible
        │       ├── SolverError              solver_failed
        │       └── LimitExceededError       limit_exceeded
        ├── RateLimitError            429
        └── InternalServerError       ≥ 500
            └── ServiceUnavailableError  503

``DesignError`` and its subclasses have the names of :mod:`designer.errors`
and, like them, are ``ValueError``\\ s; they carry the problem's ``code``,
``detail`` and the offending indices (``columns``, ``nodes``, …, all in
``details``).
"""

from __future__ import annotations

from typing import Any

import httpx

__all__ = [
    "FormationClientError",
    "APIConnectionError",
    "APITimeoutError",
    "APIResponseError",
    "APIStatusError",
    "BadRequestError",
    "AuthenticationError",
    "PermissionDeniedError",
    "NotFoundError",
    "MethodNotAllowedError",
    "ConflictError",
    "PayloadTooLargeError",
    "UnprocessableEntityError",
    "RequestValidationError",
    "DesignError",
    "InvalidInputError",
    "NotAchievableError",
    "IllConditionedError",
    "InfeasibleDesignError",
    "SolverError",
    "LimitExceededError",
    "RateLimitError",
    "InternalServerError",
    "ServiceUnavailableError",
    "error_from_response",
]

_PROBLEM_KEYS = ("type", "title", "status", "detail", "code")


class FormationClientError(Exception):
    """Base class of every error the clients raise."""


class APIConnectionError(FormationClientError):
    """No answer: the server could not be reached, or the connection broke."""

    def __init__(self, message: str, *, request: httpx.Request | None = None) -> None:
        super().__init__(message)
        self.request = request


class APITimeoutError(APIConnectionError):
    """The server did not answer within the client's timeout."""


class APIResponseError(FormationClientError):
    """A 2xx answer the client cannot read (not JSON, or not the documented shape)."""

    def __init__(self, message: str, *, response: httpx.Response | None = None) -> None:
        super().__init__(message)
        self.response = response


class APIStatusError(FormationClientError):
    """An answer with a 4xx or 5xx status.

    Attributes
    ----------
    status_code : int
    code : str or None
        The problem's machine-readable ``code`` (``not_found``, ``body_too_large``, …)
        when the answer is ``application/problem+json``.
    detail : str
        What the server said was wrong.
    details : dict
        The problem's other members (offending indices, limits, …).
    body : Any
        The decoded JSON body (or the text when it is not JSON).
    response : httpx.Response
    """

    status_code: int = 0

    def __init__(
        self,
        message: str,
        *,
        response: httpx.Response,
        body: Any = None,
        code: str | None = None,
        detail: str | None = None,
        details: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(message)
        self.response = response
        self.status_code = response.status_code
        self.body = body
        self.code = code
        self.detail = detail if detail is not None else message
        self.details: dict[str, Any] = dict(details or {})

    def __getattr__(self, name: str) -> Any:
        # problem members (columns, nodes, condition, limit, …) read as attributes
        details = self.__dict__.get("details", {})
        if name in details:
            return details[name]
        raise AttributeError(name)


class BadRequestError(APIStatusError):
    status_code = 400


class AuthenticationError(APIStatusError):
    status_code = 401


class PermissionDeniedError(APIStatusError):
    status_code = 403


class NotFoundError(APIStatusError):
    status_code = 404


class MethodNotAllowedError(APIStatusError):
    status_code = 405


class ConflictError(APIStatusError):
    status_code = 409


class PayloadTooLargeError(APIStatusError):
    """413: the request body is larger than the server's limit (``body_too_large``)."""

    status_code = 413


class UnprocessableEntityError(APIStatusError):
    """422: a schema violation or a request that cannot be designed."""

    status_code = 422


class RequestValidationError(UnprocessableEntityError):
    """FastAPI's schema-violation answer; ``errors`` is its list of ``{loc, msg, type}``."""

    def __init__(self, message: str, *, errors: list[dict[str, Any]], **kwargs: Any) -> None:
        super().__init__(message, **kwargs)
        self.errors = errors


class DesignError(UnprocessableEntityError, ValueError):
    """The request was understood but cannot be designed (the designer's ``DesignError``)."""


class InvalidInputError(DesignError):
    """``invalid_input``: inputs of the wrong shape, inconsistent options (``nodes``, …)."""


class NotAchievableError(DesignError):
    """``not_achievable``: eigenvector ``columns`` that feedback cannot assign."""

    @property
    def columns(self) -> list[int]:
        return list(self.details.get("columns") or [])

    @property
    def residuals(self) -> list[float]:
        return list(self.details.get("residuals") or [])


class IllConditionedError(DesignError):
    """``ill_conditioned``: the eigenvector matrix is (nearly) singular (``condition``)."""

    @property
    def condition(self) -> float | None:
        value = self.details.get("condition")
        return None if value is None else float(value)


class InfeasibleDesignError(DesignError):
    """``infeasible``: the design problem has no solution (conflicting constraints named)."""


class SolverError(DesignError):
    """``solver_failed``: the convex solver stopped without a usable answer."""


class LimitExceededError(DesignError):
    """``limit_exceeded``: more agents (or samples) than the server's limits allow."""


class RateLimitError(APIStatusError):
    status_code = 429


class InternalServerError(APIStatusError):
    status_code = 500


class ServiceUnavailableError(InternalServerError):
    status_code = 503


_BY_STATUS: dict[int, type[APIStatusError]] = {
    400: BadRequestError,
    401: AuthenticationError,
    403: PermissionDeniedError,
    404: NotFoundError,
    405: MethodNotAllowedError,
    409: ConflictError,
    413: PayloadTooLargeError,
    422: UnprocessableEntityError,
    429: RateLimitError,
    503: ServiceUnavailableError,
}

_BY_CODE: dict[str, type[DesignError]] = {
    "design_error": DesignError,
    "invalid_input": InvalidInputError,
    "not_achievable": NotAchievableError,
    "ill_conditioned": IllConditionedError,
    "infeasible": InfeasibleDesignError,
    "solver_failed": SolverError,
    "limit_exceeded": LimitExceededError,
}


def _validation_message(errors: list[Any]) -> str:
    parts = []
    for item in errors[:5]:
        if isinstance(item, dict):
            loc = ".".join(str(p) for p in item.get("loc", []))
            parts.append(f"{loc}: {item.get('msg', '')}")
    more = f" (and {len(errors) - 5} more)" if len(errors) > 5 else ""
    return "request does not match the schema: " + "; ".join(parts) + more


def error_from_response(response: httpx.Response) -> APIStatusError:
    """The exception for a 4xx/5xx ``response`` (problem+json decoded when present)."""
    status = response.status_code
    try:
        body: Any = response.json()
    except ValueError:
        body = response.text
    cls: type[APIStatusError] = _BY_STATUS.get(
        status, InternalServerError if status >= 500 else APIStatusError
    )
    if isinstance(body, dict) and isinstance(body.get("code"), str):
        code = body["code"]
        detail = str(body.get("detail", ""))
        details = {k: v for k, v in body.items() if k not in _PROBLEM_KEYS}
        if status == 422:
            cls = _BY_CODE.get(code, DesignError)
        message = f"{status} {code}: {detail}"
        return cls(message, response=response, body=body, code=code, detail=detail, details=details)
    if status == 422 and isinstance(body, dict) and isinstance(body.get("detail"), list):
        errors = [e for e in body["detail"] if isinstance(e, dict)]
        message = _validation_message(errors)
        return RequestValidationError(
            message,
            errors=errors,
            response=response,
            body=body,
            code="validation_error",
            detail=message,
        )
    text = body.get("detail") if isinstance(body, dict) else body
    message = f"{status} {response.reason_phrase}: {str(text)[:500]}"
    return cls(message, response=response, body=body, detail=str(text))
