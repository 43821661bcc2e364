"""``DesignerClient`` and ``AsyncDesignerClient``: one method per endpoint of the service.

Every endpoint is described once, in :mod:`formation_client._endpoints` (or a
module of its own, such as :mod:`formation_client._affine`): a builder with the
method's signature and docstring that returns a
:class:`~formation_client._endpoints.Call` (method, path, encoded body, and the
parser of the answer).  The two classes make their public methods from those
builders (:mod:`formation_client._methods`; the POST endpoints' are listed in
:mod:`formation_client._table`, generated from the service's endpoint table) and
differ only in how a call is sent: ``_send`` through an ``httpx.Client`` (``time.sleep`` between
retries) or an ``httpx.AsyncClient`` (``await asyncio.sleep``).  Headers,
URLs, the retry policy and the decoding of answers are shared (:class:`_Base`).

Both send through an ``httpx`` client — their own, or one passed as
``http_client`` (for example ``fastapi.testclient.TestClient(app)``, which
runs the service in-process, or
``httpx.AsyncClient(transport=httpx.ASGITransport(app))``).

Retries (with exponential backoff, ``Retry-After`` honoured up to the cap)
are made only where repeating cannot do anything twice: for ``GET`` requests
on a dropped connection, a timeout or a 429/502/503/504 answer, and for any
request whose connection could not be opened at all (it never reached the
server).  A ``POST`` that may have reached the server is never repeated.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import Any, Literal, TypeVar

import httpx
import orjson

from . import _endpoints as ep
from . import _jobs as jobs
from . import _table as table
from . import types as t
from ._local import InProcessTransport, local_app
from ._methods import async_method as _async
from ._methods import sync_method as _sync
from ._post import post as _post
from ._wire import DEFAULT_BINARY_THRESHOLD
from .errors import (
    APIConnectionError,
    APIResponseError,
    APITimeoutError,
    error_from_response,
)

__all__ = [
    "DesignerClient",
    "AsyncDesignerClient",
    "DEFAULT_BASE_URL",
    "DEFAULT_TIMEOUT",
    "BUILDERS",
]

T = TypeVar("T")

DEFAULT_BASE_URL = "http://127.0.0.1:8000"
#: generous read time for large designs; a short connect time so retries start soon
DEFAULT_TIMEOUT = httpx.Timeout(120.0, connect=5.0)
_RETRY_STATUSES = frozenset({429, 502, 503, 504})
_MAX_BACKOFF = 8.0

Encoding = Literal["json", "base64"]
Output = Literal["auto", "dense", "sparse"]

#: every builder a client method is made from, by method name
BUILDERS: dict[str, Callable[..., ep.Call[Any]]] = {
    **table.BUILDERS,
    **ep.GET_BUILDERS,
    "post": _post,
}


# --------------------------------------------------------------------------- shared


class _Base:
    """What the sync and async clients share: URLs, headers, retry policy, parsing."""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        # the class's own methods and those of its table of endpoints (used by it alone)
        for owner in cls.__mro__[: cls.__mro__.index(_Base)]:
            for name, value in vars(owner).items():
                if hasattr(value, "_builder"):
                    value.__qualname__ = f"{cls.__qualname__}.{name}"

    def __init__(
        self,
        base_url: str,
        *,
        api_key: str | None,
        timeout: float | httpx.Timeout | None,
        max_retries: int,
        retry_backoff: float,
        binary_threshold: int,
        http_client: httpx.Client | httpx.AsyncClient | None,
    ) -> None:
        if max_retries < 0:
            raise ValueError(f"max_retries must be ≥ 0, got {max_retries}.")
        self.base_url = base_url.rstrip("/")
        self.api_key = api_key
        self.timeout = DEFAULT_TIMEOUT if timeout is None else timeout
        self.max_retries = max_retries
        self.retry_backoff = retry_backoff
        self._opts = ep.Options(binary_threshold=binary_threshold)
        self._relative = http_client is not None and bool(str(http_client.base_url))
        # an injected client keeps its own timeout unless one is given explicitly: then no
        # timeout is passed per request (not even httpx's USE_CLIENT_DEFAULT, which a client
        # of another httpx line, such as starlette's TestClient on httpx2, takes for a value)
        self._request_timeout: dict[str, Any] = (
            {"timeout": timeout} if http_client is not None and timeout is not None else {}
        )

    def _url(self, path: str) -> str:
        # an injected client with its own base_url (TestClient's http://testserver) wins
        return path if self._relative else f"{self.base_url}{path}"

    def _headers(self, has_body: bool) -> dict[str, str]:
        headers = {"accept": "application/json, application/problem+json"}
        if has_body:
            headers["content-type"] = "application/json"
        if self.api_key:
            headers["authorization"] = f"Bearer {self.api_key}"
        return headers

    def _request(self, call: ep.Call[Any]) -> dict[str, Any]:
        """The keyword arguments of ``httpx``'s ``request`` for ``call``."""
        content = (
            None
            if call.body is None
            else orjson.dumps(call.body, option=orjson.OPT_SERIALIZE_NUMPY)
        )
        headers = self._headers(content is not None)
        if call.headers:
            headers.update(call.headers)
        return {
            "method": call.method,
            "url": self._url(call.path),
            "content": content,
            "headers": headers,
            **self._request_timeout,
        }

    def _retry_exception(self, call: ep.Call[Any], exc: httpx.TransportError) -> bool:
        if isinstance(exc, httpx.ConnectError | httpx.ConnectTimeout):
            return True  # never reached the server: safe for every method
        return call.idempotent and isinstance(
            exc, httpx.TimeoutException | httpx.NetworkError | httpx.RemoteProtocolError
        )

    def _retry_status(self, call: ep.Call[Any], response: httpx.Response) -> bool:
        return call.idempotent and response.status_code in _RETRY_STATUSES

    def _delay(self, attempt: int, response: httpx.Response | None = None) -> float:
        delay = self.retry_backoff * (2**attempt)
        if response is not None:
            after = response.headers.get("retry-after")
            if after is not None:
                try:
                    delay = max(delay, float(after))
                except ValueError:
                    pass
        return min(delay, _MAX_BACKOFF)

    def _retry_delay(
        self,
        call: ep.Call[Any],
        attempt: int,
        *,
        error: httpx.TransportError | None = None,
        response: httpx.Response | None = None,
    ) -> float | None:
        """Seconds to wait before repeating ``call``, or ``None``: do not repeat it.

        ``attempt`` counts the retries made so far; ``error`` is the transport
        failure of the last try, or ``response`` its answer.
        """
        if attempt >= self.max_retries:
            return None
        if error is not None:
            return self._delay(attempt) if self._retry_exception(call, error) else None
        if response is not None and self._retry_status(call, response):
            return self._delay(attempt, response)
        return None

    @staticmethod
    def _transport_error(exc: httpx.TransportError, call: ep.Call[Any]) -> APIConnectionError:
        what = f"{call.method} {call.path}"
        try:
            request: httpx.Request | None = exc.request
        except RuntimeError:  # raised by httpx when the error carries no request
            request = None
        if isinstance(exc, httpx.TimeoutException):
            return APITimeoutError(f"{what}: timed out ({exc}).", request=request)
        return APIConnectionError(
            f"{what}: could not reach the service ({type(exc).__name__}: {exc}); is it "
            "running (formation-designer serve) and is the base_url right?",
            request=request,
        )

    @staticmethod
    def _parse(call: ep.Call[T], response: httpx.Response) -> T:
        if response.status_code >= 400:
            raise error_from_response(response)
        try:
            data = orjson.loads(response.content)
        except orjson.JSONDecodeError as err:
            raise APIResponseError(
                f"{call.method} {call.path}: the answer is not JSON ({err}).", response=response
            ) from err
        try:
            return call.parse(data)
        except (KeyError, TypeError, ValueError) as err:
            raise APIResponseError(
                f"{call.method} {call.path}: unexpected answer ({type(err).__name__}: {err}); "
                "client and server versions may differ.",
                response=response,
            ) from err


# --------------------------------------------------------------------------- sync


class DesignerClient(table.SyncEndpoints, _Base):
    """Synchronous client of the formation-designer service.

    Parameters
    ----------
    base_url : str
        Where the service runs (``formation-designer serve`` starts it on
        ``http://127.0.0.1:8000``).
    api_key : str, optional
        Sent as ``Authorization: Bearer <key>`` on every request: one of the
        service's ``FORMATION_API_KEYS`` (or a gateway's key).  Without the
        right key a service with keys answers 401
        (:class:`~formation_client.AuthenticationError`, ``code``
        ``unauthorized``) or 403 (:class:`~formation_client.PermissionDeniedError`,
        ``code`` ``forbidden``); ``/health`` needs none.
    timeout : float or httpx.Timeout, optional
        Per-request timeout (default 120 s to read, 5 s to connect).
    max_retries : int
        Retries of idempotent ``GET`` requests and of connections that could
        not be opened (default 2), with exponential backoff from ``retry_backoff``
        seconds.
    binary_threshold : int
        Arrays with at least this many numbers travel in the binary base64 form,
        and answers are asked for in it when they will be that large.
    http_client : httpx.Client, optional
        Send through this client instead (``TestClient(app)`` runs the service
        in-process); it is not closed by :meth:`close`.

    Examples
    --------
    >>> with DesignerClient("http://127.0.0.1:8000") as client:  # doctest: +SKIP
    ...     design = client.assign(np.zeros((4, 4)), np.eye(4), [0, -1, -2, -3], V)
    ...     design.gain  # numpy array
    """

    def __init__(
        self,
        base_url: str = DEFAULT_BASE_URL,
        *,
        api_key: str | None = None,
        timeout: float | httpx.Timeout | None = None,
        max_retries: int = 2,
        retry_backoff: float = 0.25,
        binary_threshold: int = DEFAULT_BINARY_THRESHOLD,
        http_client: httpx.Client | None = None,
    ) -> None:
        super().__init__(
            base_url,
            api_key=api_key,
            timeout=timeout,
            max_retries=max_retries,
            retry_backoff=retry_backoff,
            binary_threshold=binary_threshold,
            http_client=http_client,
        )
        self._owns_client = http_client is None
        self._http = http_client if http_client is not None else httpx.Client(timeout=self.timeout)

    @classmethod
    def local(cls, app: Any = None, **options: Any) -> DesignerClient:
        """A client of the service running in this process (no server, no socket).

        ``app`` defaults to the formation-designer service
        (:func:`~formation_client._local.local_app`); ``options`` are the
        constructor's (``binary_threshold``, …).  Closing the client shuts the
        in-process service down.
        """
        http = httpx.Client(
            transport=InProcessTransport(app), base_url="http://local", timeout=None
        )
        client = cls(http_client=http, max_retries=0, **options)
        client._owns_client = True  # close the transport (and the app's lifespan) with it
        return client

    # -- plumbing -------------------------------------------------------------

    def close(self) -> None:
        """Close the underlying HTTP client (when this client created it)."""
        if self._owns_client:
            self._http.close()

    def __enter__(self) -> DesignerClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _send(self, call: ep.Call[T]) -> T:
        request = self._request(call)
        attempt = 0
        while True:
            try:
                response = self._http.request(**request)
            except httpx.TransportError as exc:
                delay = self._retry_delay(call, attempt, error=exc)
                if delay is None:
                    raise self._transport_error(exc, call) from exc
            else:
                delay = self._retry_delay(call, attempt, response=response)
                if delay is None:
                    return self._parse(call, response)
            time.sleep(delay)
            attempt += 1

    # -- endpoints (the POST ones: formation_client._table) --------------------

    examples = _sync(ep.examples)
    example = _sync(ep.example)
    health = _sync(ep.health)
    post = _sync(_post)

    def run_example(self, example: t.Example | str) -> Any:
        """Post a paper example (or the example called ``example``) to its endpoint."""
        if isinstance(example, str):
            example = self.example(example)
        return self.post(example.endpoint, example.body)

    # -- jobs (formation_client._jobs) ----------------------------------------

    def submit(
        self, endpoint: str, /, *args: Any, idempotency_key: str | None = None, **kwargs: Any
    ) -> jobs.Job:
        """Send a request as a job (``POST /v1/jobs``) instead of waiting for its answer.

        ``endpoint`` is a client method's name (``"formation"``, ``"link_failures"``, …) and
        ``args``/``kwargs`` its arguments, or a path and its request body
        (``submit("/v1/formations", body)``).  The :class:`~formation_client.Job` gives
        ``status()``, ``wait(progress=True)``, ``cancel()`` and ``result()`` — the method's
        own typed answer.  ``idempotency_key`` (default: a new one) makes a retried submit
        return the same job instead of running it twice.
        """
        call = jobs.job_request(self._opts, BUILDERS, endpoint, args, kwargs)
        status = self._send(jobs.submit_call(call, idempotency_key))
        return jobs.Job(self, status, call.parse)

    def job(self, job_id: str) -> jobs.Job:
        """The job ``job_id`` (submitted earlier, by any client), its answer parsed by
        endpoint."""
        status = self._send(jobs.status_call(job_id))
        return jobs.Job(self, status, table.parse_for(status.endpoint))


# --------------------------------------------------------------------------- async


class AsyncDesignerClient(table.AsyncEndpoints, _Base):
    """Asynchronous twin of :class:`DesignerClient` (same methods, awaited).

    ``http_client`` may be an ``httpx.AsyncClient``, e.g.
    ``httpx.AsyncClient(transport=httpx.ASGITransport(app), base_url="http://testserver")``
    for an in-process service.
    """

    def __init__(
        self,
        base_url: str = DEFAULT_BASE_URL,
        *,
        api_key: str | None = None,
        timeout: float | httpx.Timeout | None = None,
        max_retries: int = 2,
        retry_backoff: float = 0.25,
        binary_threshold: int = DEFAULT_BINARY_THRESHOLD,
        http_client: httpx.AsyncClient | None = None,
    ) -> None:
        super().__init__(
            base_url,
            api_key=api_key,
            timeout=timeout,
            max_retries=max_retries,
            retry_backoff=retry_backoff,
            binary_threshold=binary_threshold,
            http_client=http_client,
        )
        self._owns_client = http_client is None
        self._http = (
            http_client if http_client is not None else httpx.AsyncClient(timeout=self.timeout)
        )
        self._app: Any = None
        self._lifespan: Any = None

    @classmethod
    def local(cls, app: Any = None, **options: Any) -> AsyncDesignerClient:
        """A client of the service running on this event loop (use ``async with``).

        ``async with`` enters the application's lifespan and leaves it on exit.
        """
        app = app if app is not None else local_app()
        http = httpx.AsyncClient(
            transport=httpx.ASGITransport(app=app), base_url="http://local", timeout=None
        )
        client = cls(http_client=http, max_retries=0, **options)
        client._owns_client = True
        client._app = app
        return client

    async def aclose(self) -> None:
        """Close the underlying HTTP client (when this client created it)."""
        if self._lifespan is not None:
            lifespan, self._lifespan = self._lifespan, None
            await lifespan.__aexit__(None, None, None)
        if self._owns_client:
            await self._http.aclose()

    async def __aenter__(self) -> AsyncDesignerClient:
        router = getattr(self._app, "router", None)
        if router is not None and self._lifespan is None:
            self._lifespan = router.lifespan_context(self._app)
            await self._lifespan.__aenter__()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.aclose()

    async def _send(self, call: ep.Call[T]) -> T:
        request = self._request(call)
        attempt = 0
        while True:
            try:
                response = await self._http.request(**request)
            except httpx.TransportError as exc:
                delay = self._retry_delay(call, attempt, error=exc)
                if delay is None:
                    raise self._transport_error(exc, call) from exc
            else:
                delay = self._retry_delay(call, attempt, response=response)
                if delay is None:
                    return self._parse(call, response)
            await asyncio.sleep(delay)
            attempt += 1

    # -- endpoints (the POST ones: formation_client._table) --------------------

    examples = _async(ep.examples)
    example = _async(ep.example)
    health = _async(ep.health)
    post = _async(_post)

    async def run_example(self, example: t.Example | str) -> Any:
        """See :meth:`DesignerClient.run_example`."""
        if isinstance(example, str):
            example = await self.example(example)
        return await self.post(example.endpoint, example.body)

    async def submit(
        self, endpoint: str, /, *args: Any, idempotency_key: str | None = None, **kwargs: Any
    ) -> jobs.AsyncJob:
        """See :meth:`DesignerClient.submit`."""
        call = jobs.job_request(self._opts, BUILDERS, endpoint, args, kwargs)
        status = await self._send(jobs.submit_call(call, idempotency_key))
        return jobs.AsyncJob(self, status, call.parse)

    async def job(self, job_id: str) -> jobs.AsyncJob:
        """See :meth:`DesignerClient.job`."""
        status = await self._send(jobs.status_call(job_id))
        return jobs.AsyncJob(self, status, table.parse_for(status.endpoint))
