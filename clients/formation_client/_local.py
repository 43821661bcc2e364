"""The service in-process: an ``httpx`` transport that calls the ASGI application directly.

``InProcessTransport(app)`` lets a *synchronous* ``httpx.Client`` (and so
:class:`~formation_client.DesignerClient` or the generated client) talk to
``service.main:app`` without a server or a socket: each request runs on an
event loop in a helper thread (an ``anyio`` blocking portal), through
``httpx.ASGITransport``, with the application's lifespan entered once.  The
command line's ``design`` and ``plot`` run this way.
"""

from __future__ import annotations

from contextlib import AbstractContextManager
from typing import Any

import anyio.from_thread
import httpx

__all__ = ["InProcessTransport", "local_app"]


def local_app(**settings: Any) -> Any:
    """``service.main.create_app`` with one-user settings.

    Bodies are parsed in a thread (no decoder process), and no API key is
    required: the service answers only this process, which could call the
    designer directly, so a ``FORMATION_API_KEYS`` meant for a server does
    not lock the command line's in-process runs.  Keyword arguments override
    :class:`service.settings.Settings` fields (``api_keys="k"`` to require a
    key all the same); the rest come from ``FORMATION_*`` environment
    variables as usual.
    """
    from service.main import create_app
    from service.settings import Settings

    overrides: dict[str, Any] = {"process_decode_bytes": 0, "api_keys": None, **settings}
    return create_app(Settings(**overrides))


class InProcessTransport(httpx.BaseTransport):
    """Serve ``httpx.Client`` requests with the ASGI ``app`` itself (no socket).

    Parameters
    ----------
    app : ASGI application, optional
        Default: :func:`local_app` (the formation-designer service).

    Examples
    --------
    >>> import httpx
    >>> with httpx.Client(transport=InProcessTransport(), base_url="http://local") as http:
    ...     http.get("/health").json()["status"]
    'ok'
    """

    def __init__(self, app: Any = None) -> None:
        self.app = app if app is not None else local_app()
        self._portal_cm: AbstractContextManager[Any] | None = None
        self._lifespan: AbstractContextManager[Any] | None = None
        self._asgi = httpx.ASGITransport(app=self.app)

    def _portal(self) -> Any:
        if self._portal_cm is None:
            self._portal_cm = anyio.from_thread.start_blocking_portal()
            portal = self._portal_cm.__enter__()
            self._portal_obj = portal
            router = getattr(self.app, "router", None)
            lifespan = getattr(router, "lifespan_context", None)
            if lifespan is not None:
                self._lifespan = portal.wrap_async_context_manager(lifespan(self.app))
                self._lifespan.__enter__()
        return self._portal_obj

    async def _handle(self, request: httpx.Request) -> httpx.Response:
        response = await self._asgi.handle_async_request(request)
        try:
            content = b"".join([chunk async for chunk in response.aiter_raw()])
        finally:
            await response.aclose()
        return httpx.Response(
            status_code=response.status_code,
            headers=response.headers,
            content=content,
            request=request,
        )

    def handle_request(self, request: httpx.Request) -> httpx.Response:
        return self._portal().call(self._handle, request)  # type: ignore[no-any-return]

    def close(self) -> None:
        if self._portal_cm is None:
            return
        try:
            if self._lifespan is not None:
                self._lifespan.__exit__(None, None, None)
        finally:
            self._portal_cm.__exit__(None, None, None)
            self._portal_cm = None
            self._lifespan = None
