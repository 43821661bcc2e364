"""Connection hygiene for uvicorn: header and body read deadlines, connection and body caps.

uvicorn closes an idle keep-alive connection after ``timeout_keep_alive``, but
it sets no deadline on a connection that never completes its request: a
socket opened and left silent, request headers sent a byte at a time, or a
body that trickles in are held for as long as the client likes (slowloris),
and a few thousand of them lock everybody out.  :class:`GuardedHttpToolsProtocol`
is uvicorn's httptools protocol with

* a **header deadline**: from the moment a connection is opened (and again
  when the first byte of each following request arrives) its request line
  and headers must be complete within ``Settings.header_timeout`` seconds;
* a **body deadline**: a request's body must be complete within
  ``Settings.body_timeout`` seconds of its headers;
* the **keep-alive timeout** and the **connection cap** of the settings
  (``keep_alive_timeout``; ``max_connections``, uvicorn's
  ``limit_concurrency``: beyond it a request is answered 503);
* a cap on **large bodies in flight**: at most ``max_large_bodies`` requests
  per process declaring more than ``large_body_bytes`` (or sent chunked, size
  unknown) are read at a time; another is answered 503 with ``Retry-After``
  before its body is read.

A missed deadline closes the connection, after a ``408 Request Timeout``
with ``Connection: close`` when part of a request had arrived and no response
has started (the application sees the client as disconnected); a connection
that never sent a byte is closed silently, as an idle keep-alive one.  It is selected with
``uvicorn --http service.connections:GuardedHttpToolsProtocol`` (what
``formation-designer serve`` and the reliability scripts run); the settings
come from the same ``FORMATION_*`` environment as the application's.
Behind a reverse proxy the proxy should enforce the same limits itself
(docs/reliability.md gives an nginx and a Caddy configuration).
"""

from __future__ import annotations

import asyncio
import json
from functools import lru_cache
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from .settings import Settings

__all__ = ["GuardedHttpToolsProtocol", "PROTOCOL", "connection_settings", "uvicorn_options"]

#: the import string uvicorn's ``--http`` option takes
PROTOCOL = "service.connections:GuardedHttpToolsProtocol"


@lru_cache(maxsize=1)
def connection_settings() -> Settings:
    """The process's settings (from the environment, read once)."""
    return Settings()


def uvicorn_options(settings: Settings) -> dict[str, Any]:
    """Keyword arguments of ``uvicorn.run`` / ``uvicorn.Config`` for these settings."""
    return {
        "http": PROTOCOL,
        "timeout_keep_alive": settings.keep_alive_timeout,
        "limit_concurrency": settings.max_connections,
    }


def _problem(status: int, reason: str, kind: str, detail: str, extra: bytes = b"") -> bytes:
    body = json.dumps(
        {"type": f"urn:formation-designer:{kind}", "title": reason, "status": status,
         "detail": detail, "code": kind},
        ensure_ascii=False,
    ).encode()  # fmt: skip
    return (
        f"HTTP/1.1 {status} {reason}\r\n".encode()
        + b"content-type: application/problem+json\r\n"
        + f"content-length: {len(body)}\r\n".encode()
        + extra
        + b"connection: close\r\n\r\n"
        + body
    )


class GuardedHttpToolsProtocol(HttpToolsProtocol):
    """uvicorn's httptools protocol with read deadlines and caps (see the module docstring)."""

    #: requests with a large body being read or answered in this process
    large_in_flight = 0

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        settings = connection_settings()
        self.header_timeout = settings.header_timeout
        self.body_timeout = settings.body_timeout
        self.large_body_bytes = settings.large_body_bytes
        self.max_large_bodies = settings.max_large_bodies
        self.timeout_keep_alive = settings.keep_alive_timeout
        limit = settings.max_connections
        if self.limit_concurrency is None or limit < self.limit_concurrency:
            self.limit_concurrency = limit
        self._deadline: asyncio.TimerHandle | None = None
        self._large = False
        self._refused = False
        self._begun = False  # a byte of the current request has arrived
        self._body_pending = False  # headers complete, body not (yet) complete

    # -- deadlines
    def _arm(self, seconds: float, what: str) -> None:
        self._disarm()
        self._deadline = self.loop.call_later(seconds, self._expired, what)

    def _disarm(self) -> None:
        if self._deadline is not None:
            self._deadline.cancel()
            self._deadline = None

    def _expired(self, what: str) -> None:
        self._deadline = None
        if self.transport.is_closing():
            return
        responding = self.cycle is not None and self.cycle.response_started
        if self._begun and not responding:
            seconds = self.header_timeout if what == "headers" else self.body_timeout
            self.transport.write(
                _problem(
                    408, "Request Timeout", "request_timeout",
                    f"the request {what} did not arrive within {seconds:g} s; send the request "
                    "without pauses (or raise FORMATION_HEADER_TIMEOUT / FORMATION_BODY_TIMEOUT).",
                )
            )  # fmt: skip
        self.transport.close()

    # -- the protocol's own events
    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._arm(self.header_timeout, "headers")

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        self._release_large()
        super().connection_lost(exc)

    def on_message_begin(self) -> None:
        super().on_message_begin()
        self._begun = True
        if not self._refused:
            self._arm(self.header_timeout, "headers")

    def data_received(self, data: bytes) -> None:
        super().data_received(data)
        # the body deadline is armed once the data at hand is parsed, and only when the body
        # is still incomplete: a request whose body came with its headers (the common case)
        # sets no timer at all, instead of one set and cancelled within this call
        if self._body_pending and self._deadline is None and not self.transport.is_closing():
            self._arm(self.body_timeout, "body")

    def on_headers_complete(self) -> None:
        self._disarm()
        length, chunked = self._body_headers()
        if self._refuse_large(length, chunked):
            return
        super().on_headers_complete()
        self._body_pending = chunked or bool(length)

    def on_body(self, body: bytes) -> None:
        if not self._refused:
            super().on_body(body)

    def on_message_complete(self) -> None:
        self._disarm()
        self._body_pending = False
        if not self._refused:
            super().on_message_complete()

    def on_response_complete(self) -> None:
        self._release_large()
        self._begun = False
        super().on_response_complete()

    # -- large bodies
    def _body_headers(self) -> tuple[int | None, bool]:
        """The declared length (the first numeric ``Content-Length``) and whether a
        ``Transfer-Encoding`` is given, in one pass over the headers."""
        length: int | None = None
        chunked = False
        for name, value in self.headers:
            if name == b"content-length":
                if length is None and value.isdigit():
                    length = int(value)
            elif name == b"transfer-encoding":
                chunked = True
        return length, chunked

    def _refuse_large(self, length: int | None, chunked: bool) -> bool:
        """Answer 503 (and close) when this would be one large body too many in flight."""
        if not (chunked or (length is not None and length > self.large_body_bytes)):
            return False
        cls = type(self)
        if cls.large_in_flight >= self.max_large_bodies:
            self.transport.write(
                _problem(
                    503, "Service Unavailable", "busy",
                    f"{cls.large_in_flight} requests with bodies over {self.large_body_bytes} "
                    "bytes are already being served by this process; retry shortly.",
                    b"retry-after: 1\r\n",
                )
            )  # fmt: skip
            self._refused = True
            self.transport.close()
            return True
        cls.large_in_flight += 1
        self._large = True
        return False

    def _release_large(self) -> None:
        if self._large:
            type(self).large_in_flight -= 1
            self._large = False
