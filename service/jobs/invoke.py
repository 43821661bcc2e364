"""Answer ``POST <endpoint>`` with a body by calling the ASGI application in this process.

A job's answer is, by construction, the synchronous endpoint's: the worker builds the same
application (:func:`service.jobs.worker.job_app`, the routes of
:func:`service.main.create_app`) and hands it one HTTP request, with no
network and no server.  Whatever declares the routes, validates the body, checks the
limits and encodes the answer is exactly what a synchronous request goes through.
"""

from __future__ import annotations

import asyncio
from typing import Any

__all__ = ["call_app", "call_asgi"]


async def call_asgi(
    app: Any, method: str, path: str, body: bytes
) -> tuple[int, str, bytes]:
    """``(status, media type, body)`` of one HTTP request handed to ``app`` (a coroutine).

    No socket and no server; the benchmarks time the service this way too.
    """
    scope = {
        "type": "http",
        "asgi": {"version": "3.0", "spec_version": "2.3"},
        "http_version": "1.1",
        "method": method,
        "scheme": "http",
        "path": path,
        "raw_path": path.encode(),
        "query_string": b"",
        "root_path": "",
        "headers": [
            (b"host", b"jobs.local"),
            (b"content-type", b"application/json"),
            (b"content-length", str(len(body)).encode()),
        ],
        "client": ("127.0.0.1", 0),
        "server": ("127.0.0.1", 0),
        "state": {},
    }
    sent = False
    done = asyncio.Event()

    async def receive() -> dict[str, Any]:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        await done.wait()
        return {"type": "http.disconnect"}

    status = 500
    media_type = "application/octet-stream"
    chunks: list[bytes] = []

    async def send(message: dict[str, Any]) -> None:
        nonlocal status, media_type
        if message["type"] == "http.response.start":
            status = int(message["status"])
            for key, value in message.get("headers", []):
                if key.lower() == b"content-type":
                    media_type = value.decode("latin-1")
        elif message["type"] == "http.response.body":
            chunks.append(bytes(message.get("body", b"")))
            if not message.get("more_body", False):
                done.set()

    try:
        await app(scope, receive, send)
    finally:
        done.set()
    return status, media_type, b"".join(chunks)


def call_app(app: Any, path: str, body: bytes, method: str = "POST") -> tuple[int, str, bytes]:
    """``(status, media type, body)`` of ``method path`` on ``app``."""
    return asyncio.run(call_asgi(app, method, path, body))
