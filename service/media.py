"""Request media types: a request body must be JSON, sent as JSON (415 otherwise).

The routes read the raw body and parse it as JSON whatever the request says
it is, so a ``text/plain`` or form-encoded body was designed as if it were
JSON, and a gzip body answered "str is not valid UTF-8".  :class:`JsonBodyOnly`
(a pure ASGI middleware) answers ``415 Unsupported Media Type`` — a problem
document with the code ``unsupported_media_type`` — before the body is read,
when a request that declares a body (POST, PUT or PATCH with a nonzero
``Content-Length`` or a ``Transfer-Encoding``; without one the route answers
as before: 405 on a GET-only path, 422 "body required" on a design)

* has no ``Content-Type``, or one that is not ``application/json`` or an
  ``application/*+json`` type, or a ``charset`` other than UTF-8 (JSON is
  UTF-8, RFC 8259 §8.1);
* has a ``Content-Encoding`` other than ``identity`` (the service does not
  decompress bodies: send them uncompressed, or let a reverse proxy inflate
  them).
"""

from __future__ import annotations

from starlette.types import ASGIApp, Receive, Scope, Send

from .errors import problem_response

__all__ = ["JsonBodyOnly", "media_problem"]

_BODY_METHODS = frozenset({"POST", "PUT", "PATCH"})


def media_problem(content_type: str | None, content_encoding: str | None) -> str | None:
    """What is wrong with these headers for a JSON body (``None`` when nothing is)."""
    if content_encoding is not None and content_encoding.strip().lower() not in ("", "identity"):
        return (
            f"the body is sent with Content-Encoding {content_encoding!r}; the service reads "
            "uncompressed JSON only: send it without compression."
        )
    if content_type is None:
        return "the request has no Content-Type; send the JSON body as application/json."
    kind, _, params = content_type.partition(";")
    kind = kind.strip().lower()
    main, _, sub = kind.partition("/")
    if not (kind == "application/json" or (main == "application" and sub.endswith("+json"))):
        return (
            f"the body is sent as {kind or 'an empty type'!r}; the service accepts JSON only: "
            "send it as application/json."
        )
    for param in params.split(";"):
        name, _, value = param.partition("=")
        if name.strip().lower() == "charset":
            charset = value.strip().strip('"').lower()
            if charset not in ("utf-8", "utf8"):
                return f"the body is declared as charset {charset!r}; JSON is UTF-8 (RFC 8259)."
    return None


_WATCHED = (b"content-length", b"transfer-encoding", b"content-type", b"content-encoding")


def _body_headers(raw: list[tuple[bytes, bytes]]) -> tuple[bool, str | None, str | None]:
    """``(declares a body, Content-Type, Content-Encoding)`` read off the ASGI headers in one
    pass (the first of a repeated header, as ``Headers.get``; names are lower case in ASGI):
    a body is declared by a ``Transfer-Encoding`` or a ``Content-Length`` other than 0."""
    found: dict[bytes, bytes] = {}
    for name, value in raw:
        if name in _WATCHED and name not in found:
            found[name] = value
    length = found.get(b"content-length")
    declares = b"transfer-encoding" in found or (
        length is not None and length.decode("latin-1").strip() != "0"
    )
    kind, encoding = found.get(b"content-type"), found.get(b"content-encoding")
    return (
        declares,
        None if kind is None else kind.decode("latin-1"),
        None if encoding is None else encoding.decode("latin-1"),
    )


class JsonBodyOnly:
    """415 for a request body that is not declared as uncompressed UTF-8 JSON."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["method"] in _BODY_METHODS:
            declares, content_type, content_encoding = _body_headers(scope["headers"])
            if not declares:  # no body: the route says what is missing
                await self.app(scope, receive, send)
                return
            if content_type == "application/json" and content_encoding is None:
                detail = None  # the common case, as media_problem would say
            else:
                detail = media_problem(content_type, content_encoding)
            if detail is not None:
                response = problem_response(415, "unsupported_media_type", detail)
                await response(scope, receive, send)
                return
        await self.app(scope, receive, send)
