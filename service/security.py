"""Access control and request tracing: optional API keys, CORS, request ids.

Three pure ASGI middlewares, installed by :func:`install_security` (outermost
first):

* :class:`RequestContextMiddleware` gives every HTTP request an id (the
  client's ``X-Request-ID`` when it is a short token, otherwise a fresh one),
  answers it in the ``X-Request-ID`` header, logs one line per request with
  it (logger ``service.requests``) and turns an unhandled exception into a
  500 problem document that names the id and nothing else — no stack trace,
  no file path (the traceback goes to the log, under the same id).  A client
  that hangs up before its body is read is logged as such, not as an error.
* Starlette's ``CORSMiddleware``, only when ``Settings.cors_origins`` is set:
  CORS is closed by default (no ``Access-Control-Allow-*`` header is ever
  sent, so browsers refuse cross-origin calls).
* :class:`ApiKeyMiddleware`, only when ``Settings.api_keys`` is set: every
  path except ``/health`` and the documentation (:func:`is_open`: ``/docs``,
  ``/redoc``, their assets under ``/static/docs/``, ``/openapi.json``, and the page at ``/``
  with its assets under ``/static/web/``,
  which carry no secrets and which a browser loads without a key) needs
  ``Authorization: Bearer <key>`` — 401 without it, 403 with a key that is
  not one of the configured ones.  The check runs before the body is read.
  A setting that holds no key refuses to start (``Settings`` validation,
  and :func:`install_security` again): it never opens the service.  Keys
  are compared as SHA-256 digests with :func:`hmac.compare_digest`, against
  every configured key (no early exit), and are never logged or echoed.

When keys are configured the OpenAPI document says so (an HTTP bearer
security scheme on every operation except ``/health``, and the 401/403
answers); without keys the document is unchanged.
"""

from __future__ import annotations

import hashlib
import hmac
import logging
import re
import sys
import time
import uuid
from collections.abc import Callable, Iterable
from contextvars import ContextVar
from typing import Any

from fastapi import FastAPI
from starlette.datastructures import Headers, MutableHeaders
from starlette.middleware.cors import CORSMiddleware
from starlette.requests import ClientDisconnect
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .docs import STATIC_URL
from .errors import PROBLEM_CONTENT, problem_response
from .settings import Settings, split_keys
from .web import WEB_URL

__all__ = [
    "install_security",
    "ApiKeyMiddleware",
    "RequestContextMiddleware",
    "KeyRing",
    "request_id",
    "REQUEST_ID_HEADER",
    "OPEN_PATHS",
    "OPEN_PREFIX",
    "is_open",
    "SECURITY_SCHEME",
]

REQUEST_ID_HEADER = "X-Request-ID"
#: paths answered without a key: the liveness probe, and the documentation pages and the
#: document they load (no secrets; a browser sends no Authorization header for them)
OPEN_PATHS = frozenset({"/health", "/docs", "/redoc", "/openapi.json", "/"})
#: path prefix of the documentation pages' assets (service.docs.STATIC_URL), open too
OPEN_PREFIX = STATIC_URL + "/"
#: path prefix of the interactive page's assets (service.web.WEB_URL), open too: the page
#: holds no secret, and its API calls carry the key typed into it
WEB_PREFIX = WEB_URL + "/"
#: name of the security scheme in the OpenAPI document
SECURITY_SCHEME = "bearerAuth"

#: a client's request id is kept only when it is a short token (no log injection)
_CLIENT_ID = re.compile(r"[A-Za-z0-9._:-]{1,128}")
_request_id: ContextVar[str] = ContextVar("request_id", default="-")

logger = logging.getLogger("service.requests")


def request_id() -> str:
    """The id of the request being served (``"-"`` outside a request).

    Worker threads started with ``anyio.to_thread`` see it too (the context
    is copied), so designer calls can log under the request's id.
    """
    return _request_id.get()


class RequestIdFilter(logging.Filter):
    """Adds ``record.request_id`` so that formats may use ``%(request_id)s``."""

    def filter(self, record: logging.LogRecord) -> bool:
        record.request_id = _request_id.get()
        return True


# --------------------------------------------------------------------------- keys


class KeyRing:
    """The configured API keys, kept as SHA-256 digests.

    Digests make every comparison the same length, so
    :func:`hmac.compare_digest` takes the same time whatever the presented
    key; every configured key is compared (no early exit), so the time does
    not say which key nearly matched either.  ``repr`` shows the count only.
    """

    def __init__(self, keys: Iterable[str]) -> None:
        self._digests = [_digest(k) for k in keys if k]

    def __len__(self) -> int:
        return len(self._digests)

    def __repr__(self) -> str:
        return f"KeyRing({len(self._digests)} keys)"

    def accepts(self, presented: str) -> bool:
        candidate = _digest(presented)
        found = False
        for digest in self._digests:
            found |= hmac.compare_digest(candidate, digest)
        return found

    @classmethod
    def from_settings(cls, settings: Settings) -> KeyRing:
        """Keys from ``Settings.api_keys`` (:func:`service.settings.split_keys`); empty when
        unset.  A set value that holds no key raises ``ValueError``."""
        secret = settings.api_keys
        return cls(split_keys(secret.get_secret_value()) if secret is not None else ())


def _digest(key: str) -> bytes:
    return hashlib.sha256(key.encode("utf-8", "surrogateescape")).digest()


def _bearer_token(headers: Headers) -> str | None:
    value = headers.get("authorization")
    if value is None:
        return None
    scheme, _, token = value.strip().partition(" ")
    token = token.strip()
    if scheme.lower() != "bearer" or not token:
        return None
    return token


def is_open(path: str) -> bool:
    """Whether ``path`` is answered without a key (:data:`OPEN_PATHS`, :data:`OPEN_PREFIX`).

    A path under the assets prefix is routed to the static files only (the
    router matches the raw path; ``..`` never leaves the mount).
    """
    return path in OPEN_PATHS or path.startswith((OPEN_PREFIX, WEB_PREFIX))


class ApiKeyMiddleware:
    """Refuses requests without a configured key (401) or with a wrong one (403)."""

    def __init__(self, app: ASGIApp, keys: KeyRing) -> None:
        self.app = app
        self.keys = keys

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or is_open(scope["path"]):
            await self.app(scope, receive, send)
            return
        token = _bearer_token(Headers(scope=scope))
        if token is None:
            response = problem_response(
                401,
                "unauthorized",
                "this service needs an API key: send the header 'Authorization: Bearer <key>' "
                "(every endpoint except /health and the documentation pages).",
            )
            response.headers["WWW-Authenticate"] = 'Bearer realm="formation-designer"'
        elif not self.keys.accepts(token):
            # the presented key is neither logged nor echoed
            response = problem_response(
                403,
                "forbidden",
                "the API key in the Authorization header is not one of this service's keys.",
            )
        else:
            await self.app(scope, receive, send)
            return
        await response(scope, receive, send)


# --------------------------------------------------------------------------- request ids


class RequestContextMiddleware:
    """Request ids, one log line per request, and a bare 500 on unhandled errors."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        incoming = Headers(scope=scope).get(REQUEST_ID_HEADER)
        rid = incoming if incoming and _CLIENT_ID.fullmatch(incoming) else uuid.uuid4().hex
        token = _request_id.set(rid)
        status: list[int] = []
        start = time.perf_counter()

        async def send_with_id(message: Message) -> None:
            if message["type"] == "http.response.start":
                status.append(int(message["status"]))
                MutableHeaders(scope=message).append(REQUEST_ID_HEADER, rid)
            await send(message)

        outcome: str | int = "-"
        try:
            await self.app(scope, receive, send_with_id)
        except ClientDisconnect:
            # the client hung up before its body was read: no one to answer, not an error
            outcome = "client disconnected"
        except Exception:
            logger.exception("unhandled error in %s %s", scope["method"], scope["path"])
            if status:
                raise  # the answer has started: the server closes the connection
            response = problem_response(
                500,
                "internal_error",
                "the service failed on this request; the server log has the details under "
                "this request id.",
                request_id=rid,
            )
            await response(scope, receive, send_with_id)
            # re-raised so that servers and test clients see the failure as before
            raise
        finally:
            elapsed = 1e3 * (time.perf_counter() - start)
            logger.info(
                "%s %s %s %.1f ms",
                scope["method"],
                scope["path"],
                status[0] if status else outcome,
                elapsed,
            )
            _request_id.reset(token)


# --------------------------------------------------------------------------- installing


def _configure_logging() -> None:
    """A stderr handler for ``service.requests`` unless logging is configured already."""
    if logger.handlers or logging.getLogger().handlers:
        return  # the deployment (or pytest) has its own handlers; records propagate there
    handler = logging.StreamHandler(sys.stderr)
    handler.addFilter(RequestIdFilter())
    handler.setFormatter(
        logging.Formatter("%(asctime)s %(levelname)s [%(request_id)s] %(name)s: %(message)s")
    )
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)


def _origins(settings: Settings) -> list[str]:
    return [o for o in re.split(r"[,\s]+", settings.cors_origins) if o]


_UNAUTHORIZED = {
    "description": "No API key, when the service needs one (unauthorized).",
    "content": PROBLEM_CONTENT,
}
_FORBIDDEN = {
    "description": "An API key that is not one of the service's (forbidden).",
    "content": PROBLEM_CONTENT,
}


def secure_document(document: dict[str, Any], *, required: bool) -> dict[str, Any]:
    """Declare bearer keys in an OpenAPI document (in place; idempotent).

    The scheme, and the 401/403 answers of every operation but ``/health``, are
    always declared: whether keys are needed is a setting of the deployment,
    not of the API, and generated clients then parse those answers either way.
    ``required`` (keys configured) makes the key mandatory; otherwise it is
    optional (``security: [{}, {bearerAuth: []}]``).
    """
    schemes = document.setdefault("components", {}).setdefault("securitySchemes", {})
    schemes[SECURITY_SCHEME] = {
        "type": "http",
        "scheme": "bearer",
        "description": "An API key of this service, sent as `Authorization: Bearer <key>`: "
        "needed on every endpoint except /health when the service is started with "
        "FORMATION_API_KEYS, ignored otherwise.",
    }
    for path, item in document.get("paths", {}).items():
        for operation in item.values():
            if path in OPEN_PATHS:
                operation["security"] = []
                continue
            operation["security"] = (
                [{SECURITY_SCHEME: []}] if required else [{}, {SECURITY_SCHEME: []}]
            )
            responses = operation.setdefault("responses", {})
            responses.setdefault("401", _UNAUTHORIZED)
            responses.setdefault("403", _FORBIDDEN)
    return document


def install_security(app: FastAPI, settings: Settings) -> None:
    """Install request ids, CORS (when configured) and API keys (when configured).

    Call after ``app.openapi`` is set: the document is wrapped by
    :func:`secure_document` (the key required when keys are configured).
    """
    # a set value that holds no key raises here (and in Settings validation): never open
    keys = KeyRing.from_settings(settings)
    if keys:
        app.add_middleware(ApiKeyMiddleware, keys=keys)
    build: Callable[[], dict[str, Any]] = app.openapi
    required = bool(keys)
    app.openapi = lambda: secure_document(build(), required=required)  # type: ignore[method-assign]
    origins = _origins(settings)
    if origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=origins,
            allow_methods=["GET", "POST"],
            allow_headers=["Authorization", "Content-Type", REQUEST_ID_HEADER],
            expose_headers=[REQUEST_ID_HEADER],
            max_age=600,
        )
    # added last: the outermost, so that 401/403 and CORS answers carry an id too
    app.add_middleware(RequestContextMiddleware)
    _configure_logging()
