"""``DesignerClient`` and ``AsyncDesignerClient``: one method per endpoint of the service.

Both send the calls built in :mod:`formation_client._endpoints` through an
``httpx`` client — their own, or one passed as ``http_client`` (for example
``fastapi.testclient.TestClient(app)``, which runs the service in-process,
or ``httpx.AsyncClient(transport=httpx.ASGITransport(app))``).

Retries (with exponential backoff, ``Retry-After`` honoured up to the cap)
are made only where repeating cannot do anything twice: for ``GET`` requests
on a dropped connection, a timeout or a 429/502/503/504 answer, and for any
request whose connection could not be opened at all (it never reached the
server).  A ``POST`` that may have reached the server is never repeated.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Literal, TypeVar

import httpx
import orjson

from . import _endpoints as ep
from . import types as t
from ._local import InProcessTransport, local_app
from ._wire import DEFAULT_BINARY_THRESHOLD
from .errors import (
    APIConnectionError,
    APIResponseError,
    APITimeoutError,
    error_from_response,
)

__all__ = ["DesignerClient", "AsyncDesignerClient", "DEFAULT_BASE_URL", "DEFAULT_TIMEOUT"]

T = TypeVar("T")

DEFAULT_BASE_URL = "http://127.0.0.1:8000"
#: generous read time for large designs; a short connect time so retries start soon
DEFAULT_TIMEOUT = httpx.Timeout(120.0, connect=5.0)
_RETRY_STATUSES = frozenset({429, 502, 503, 504})
_MAX_BACKOFF = 8.0

Encoding = Literal["json", "base64"]
Output = Literal["auto", "dense", "sparse"]


class _Base:
    """What the sync and async clients share: URLs, headers, retry policy, parsing."""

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
        # an injected client keeps its own timeout unless one is given explicitly
        self._request_timeout: Any = (
            timeout if http_client is not None and timeout is not None else httpx.USE_CLIENT_DEFAULT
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

    def _content(self, call: ep.Call[Any]) -> bytes | None:
        if call.body is None:
            return None
        return orjson.dumps(call.body, option=orjson.OPT_SERIALIZE_NUMPY)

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


class DesignerClient(_Base):
    """Synchronous client of the formation-designer service.

    Parameters
    ----------
    base_url : str
        Where the service runs (``formation-designer serve`` starts it on
        ``http://127.0.0.1:8000``).
    api_key : str, optional
        Sent as ``Authorization: Bearer <key>`` (for a gateway in front of the
        service; the service itself needs none).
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
        content = self._content(call)
        headers = self._headers(content is not None)
        attempt = 0
        while True:
            try:
                response = self._http.request(
                    call.method,
                    self._url(call.path),
                    content=content,
                    headers=headers,
                    timeout=self._request_timeout,
                )
            except httpx.TransportError as exc:
                if attempt < self.max_retries and self._retry_exception(call, exc):
                    time.sleep(self._delay(attempt))
                    attempt += 1
                    continue
                raise self._transport_error(exc, call) from exc
            if attempt < self.max_retries and self._retry_status(call, response):
                time.sleep(self._delay(attempt, response))
                attempt += 1
                continue
            return self._parse(call, response)

    # -- endpoints ------------------------------------------------------------

    def assign(
        self,
        A: Any,
        B: Any,
        eigenvalues: Any,
        eigenvectors: Any,
        *,
        block_sizes: Sequence[int] | None = None,
        project: bool | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.Assignment:
        """``POST /v1/assign``: F with (A + B F) V = V J (SPEC §2).

        ``A`` (n×n), ``B`` (n×m), ``eigenvalues`` (n) and ``eigenvectors`` (n×n,
        columns) are array-likes, complex allowed (``B`` may be scipy.sparse).
        ``block_sizes`` groups columns into Jordan chains; ``project`` replaces
        non-achievable columns by the closest achievable ones instead of raising
        :class:`~formation_client.NotAchievableError`.  ``simulate``
        (``{"x0", "t_final", "samples"}``) adds a trajectory, ``render="svg"``
        pictures.  ``None`` leaves the server's default.
        """
        return self._send(
            ep.assign(
                self._opts,
                A=A,
                B=B,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                project=project,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    def predict_edges(
        self,
        eigenvalues: Any,
        eigenvectors: Any,
        *,
        block_sizes: Sequence[int] | None = None,
        tol: float | None = None,
    ) -> t.Prediction:
        """``POST /v1/topology/predict``: the graph of M = V J V⁻¹ without a gain (Theorem 2)."""
        return self._send(
            ep.predict_edges(
                self._opts,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                tol=tol,
            )
        )

    def repair(
        self,
        agents: Any,
        gain: Any,
        forbidden: Iterable[Any],
        *,
        eigenvalues: Any,
        eigenvectors: Any,
        block_sizes: Sequence[int] | None = None,
        formation: Any = None,
        method: Literal["pseudoinverse", "convex"] | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
    ) -> t.Repair:
        """``POST /v1/repair``: remove ``forbidden`` edges ``(source, target)`` from ``gain``.

        ``agents`` is ``(a, b)`` (1-D, diagonal agents), ``(A, B)`` (matrices)
        or a mapping with those keys.  ``method="pseudoinverse"`` is the paper's
        Section III.B (it may fail: see ``verification.converges``);
        ``"convex"`` a certified repair (SPEC §5).
        """
        return self._send(
            ep.repair(
                self._opts,
                agents=agents,
                gain=gain,
                forbidden=forbidden,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                formation=formation,
                method=method,
                tol=tol,
                output=output,
                encoding=encoding,
            )
        )

    def formation(
        self,
        agents: Any,
        formation: Any,
        *,
        topology: Literal["star", "cycle", "line", "tree", "custom"] | None = None,
        eigenvalues: Any = None,
        eigenvectors: Any = None,
        block_sizes: Sequence[int] | None = None,
        margin: float | None = None,
        parent: Sequence[int] | None = None,
        root: int | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """``POST /v1/formations``: Problem 1, the agents converge to c·f (Proposition 1).

        ``topology`` ``star`` (default), ``cycle``, ``line`` or ``tree`` (with
        ``parent``) are O(n) closed forms answered sparse (SPEC §4); ``custom``
        assigns the given ``eigenvalues`` / ``eigenvectors`` exactly.
        """
        return self._send(
            ep.formation(
                self._opts,
                agents=agents,
                formation=formation,
                topology=topology,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                margin=margin,
                parent=parent,
                root=root,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    def rigid_formation(
        self,
        agents: Any,
        formation: Any,
        size: float,
        *,
        eigenvalues: Any = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """``POST /v1/formations/rigid``: Problem 2, a rigid formation of size d (``size``).

        Agents 0 and 1 lead; the inter-leader distance converges to
        ``size·|f₁ − f₀|`` (``extras`` reports it; the nonlinear leader law runs in
        simulations).
        """
        return self._send(
            ep.rigid_formation(
                self._opts,
                agents=agents,
                formation=formation,
                size=size,
                eigenvalues=eigenvalues,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    def circular_motion(
        self,
        agents: Any,
        formation: Any,
        rate: float,
        *,
        target: bool | None = None,
        eigenvalues: Any = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """``POST /v1/formations/circular``: Problem 3, circle at angular ``rate`` b (b > 0: ccw).

        ``target=True`` appends a static target as agent n and makes it the root
        (target encircling, Section VII).
        """
        return self._send(
            ep.circular_motion(
                self._opts,
                agents=agents,
                formation=formation,
                rate=rate,
                target=target,
                eigenvalues=eigenvalues,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    def hierarchical(
        self,
        agents: Any,
        formation: Any,
        *,
        groups: Sequence[Sequence[int]] | None = None,
        group_size: int | None = None,
        local: Literal["star", "line", "tree", "dense"] | None = None,
        leaders: Literal["star", "line", "tree", "cycle", "dense"] | None = None,
        margin: float | None = None,
        local_margin: float | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """``POST /v1/hierarchical``: hierarchical synthesis (Section V, Erratum 1 fixed).

        ``agents`` are diagonal ``(a, b)``; ``groups`` (each led by its first member)
        or ``group_size`` partition them.  The answer is sparse, O(n).
        """
        return self._send(
            ep.hierarchical(
                self._opts,
                agents=agents,
                formation=formation,
                groups=groups,
                group_size=group_size,
                local=local,
                leaders=leaders,
                margin=margin,
                local_margin=local_margin,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    def choose_eigenvalues(
        self,
        agents: Any,
        eigenvectors: Any,
        *,
        zero_edges: Iterable[Any] = (),
        objective: Literal["margin", "gain", "sparsity"] | None = None,
        margin: float | None = None,
        max_gain: float | None = None,
        gain_norm: Literal["fro", "max"] | None = None,
        real_gain: bool | None = None,
        formation_index: int | None = None,
        fixed: Mapping[int, Any] | Iterable[tuple[int, Any]] | None = None,
        separation: float | None = None,
        rounds: int | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
    ) -> t.EigenvalueChoice:
        """``POST /v1/topology/eigenvalues``: eigenvalues for fixed eigenvectors (SPEC §6).

        ``zero_edges`` are ``(source, target)`` entries of M that must vanish;
        infeasible requests raise :class:`~formation_client.InfeasibleDesignError`.
        """
        return self._send(
            ep.choose_eigenvalues(
                self._opts,
                agents=agents,
                eigenvectors=eigenvectors,
                zero_edges=zero_edges,
                objective=objective,
                margin=margin,
                max_gain=max_gain,
                gain_norm=gain_norm,
                real_gain=real_gain,
                formation_index=formation_index,
                fixed=fixed,
                separation=separation,
                rounds=rounds,
                tol=tol,
                output=output,
                encoding=encoding,
            )
        )

    def design_topology(
        self,
        agents: Any,
        formation: Any,
        *,
        allowed_edges: Iterable[Any] | None = None,
        forbidden_edges: Iterable[Any] | None = None,
        alpha: float | None = None,
        objective: Literal["gain", "margin"] | None = None,
        certificate: Literal["gershgorin", "lyapunov"] | None = None,
        max_gain: float | None = None,
        root: int | None = None,
        rounds: int | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.TopologyDesign:
        """``POST /v1/topology/design``: a Problem 1 design inside ``allowed_edges``
        (or avoiding ``forbidden_edges``), certified by convex optimisation (SPEC §6).
        """
        return self._send(
            ep.design_topology(
                self._opts,
                agents=agents,
                formation=formation,
                allowed_edges=allowed_edges,
                forbidden_edges=forbidden_edges,
                alpha=alpha,
                objective=objective,
                certificate=certificate,
                max_gain=max_gain,
                root=root,
                rounds=rounds,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    def simulate(
        self,
        design: Any,
        x0: Any,
        t_final: float,
        *,
        samples: int | None = None,
        method: str | None = None,
        encoding: Encoding | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.Simulation:
        """``POST /v1/simulate``: simulate the design made by ``design`` from ``x0`` to ``t_final``.

        ``design`` is the request that makes it: ``(endpoint, body)``,
        ``{"endpoint", "body"}`` or an :class:`~formation_client.Example`.  The
        service recomputes the design and solves the closed loop exactly (SPEC §9).
        """
        return self._send(
            ep.simulate(
                self._opts,
                design=design,
                x0=x0,
                t_final=t_final,
                samples=samples,
                method=method,
                encoding=encoding,
                render=render,
            )
        )

    def examples(self) -> list[t.Example]:
        """``GET /v1/examples``: the paper's worked examples as ready-to-send bodies."""
        return self._send(ep.examples(self._opts))

    def example(self, name: str) -> t.Example:
        """``GET /v1/examples/{name}``: one example (``NotFoundError`` for an unknown name)."""
        return self._send(ep.example(self._opts, name=name))

    def health(self) -> t.Health:
        """``GET /health``: liveness and the server's version."""
        return self._send(ep.health(self._opts))

    def post(self, endpoint: str, body: Mapping[str, Any]) -> Any:
        """Send any request ``body`` to the ``POST`` ``endpoint`` (e.g. an example's).

        numpy arrays inside ``body`` are encoded; the answer is parsed into the
        endpoint's result type (a decoded dict for endpoints the client does not
        know).
        """
        return self._send(ep.post(self._opts, endpoint=endpoint, body=body))

    def run_example(self, example: t.Example | str) -> Any:
        """Post a paper example (or the example called ``example``) to its endpoint."""
        if isinstance(example, str):
            example = self.example(example)
        return self.post(example.endpoint, example.body)


class AsyncDesignerClient(_Base):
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
        content = self._content(call)
        headers = self._headers(content is not None)
        attempt = 0
        while True:
            try:
                response = await self._http.request(
                    call.method,
                    self._url(call.path),
                    content=content,
                    headers=headers,
                    timeout=self._request_timeout,
                )
            except httpx.TransportError as exc:
                if attempt < self.max_retries and self._retry_exception(call, exc):
                    await asyncio.sleep(self._delay(attempt))
                    attempt += 1
                    continue
                raise self._transport_error(exc, call) from exc
            if attempt < self.max_retries and self._retry_status(call, response):
                await asyncio.sleep(self._delay(attempt, response))
                attempt += 1
                continue
            return self._parse(call, response)

    async def assign(
        self,
        A: Any,
        B: Any,
        eigenvalues: Any,
        eigenvectors: Any,
        *,
        block_sizes: Sequence[int] | None = None,
        project: bool | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.Assignment:
        """See :meth:`DesignerClient.assign`."""
        return await self._send(
            ep.assign(
                self._opts,
                A=A,
                B=B,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                project=project,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    async def predict_edges(
        self,
        eigenvalues: Any,
        eigenvectors: Any,
        *,
        block_sizes: Sequence[int] | None = None,
        tol: float | None = None,
    ) -> t.Prediction:
        """See :meth:`DesignerClient.predict_edges`."""
        return await self._send(
            ep.predict_edges(
                self._opts,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                tol=tol,
            )
        )

    async def repair(
        self,
        agents: Any,
        gain: Any,
        forbidden: Iterable[Any],
        *,
        eigenvalues: Any,
        eigenvectors: Any,
        block_sizes: Sequence[int] | None = None,
        formation: Any = None,
        method: Literal["pseudoinverse", "convex"] | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
    ) -> t.Repair:
        """See :meth:`DesignerClient.repair`."""
        return await self._send(
            ep.repair(
                self._opts,
                agents=agents,
                gain=gain,
                forbidden=forbidden,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                formation=formation,
                method=method,
                tol=tol,
                output=output,
                encoding=encoding,
            )
        )

    async def formation(
        self,
        agents: Any,
        formation: Any,
        *,
        topology: Literal["star", "cycle", "line", "tree", "custom"] | None = None,
        eigenvalues: Any = None,
        eigenvectors: Any = None,
        block_sizes: Sequence[int] | None = None,
        margin: float | None = None,
        parent: Sequence[int] | None = None,
        root: int | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """See :meth:`DesignerClient.formation`."""
        return await self._send(
            ep.formation(
                self._opts,
                agents=agents,
                formation=formation,
                topology=topology,
                eigenvalues=eigenvalues,
                eigenvectors=eigenvectors,
                block_sizes=block_sizes,
                margin=margin,
                parent=parent,
                root=root,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    async def rigid_formation(
        self,
        agents: Any,
        formation: Any,
        size: float,
        *,
        eigenvalues: Any = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """See :meth:`DesignerClient.rigid_formation`."""
        return await self._send(
            ep.rigid_formation(
                self._opts,
                agents=agents,
                formation=formation,
                size=size,
                eigenvalues=eigenvalues,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    async def circular_motion(
        self,
        agents: Any,
        formation: Any,
        rate: float,
        *,
        target: bool | None = None,
        eigenvalues: Any = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """See :meth:`DesignerClient.circular_motion`."""
        return await self._send(
            ep.circular_motion(
                self._opts,
                agents=agents,
                formation=formation,
                rate=rate,
                target=target,
                eigenvalues=eigenvalues,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    async def hierarchical(
        self,
        agents: Any,
        formation: Any,
        *,
        groups: Sequence[Sequence[int]] | None = None,
        group_size: int | None = None,
        local: Literal["star", "line", "tree", "dense"] | None = None,
        leaders: Literal["star", "line", "tree", "cycle", "dense"] | None = None,
        margin: float | None = None,
        local_margin: float | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.FormationDesign:
        """See :meth:`DesignerClient.hierarchical`."""
        return await self._send(
            ep.hierarchical(
                self._opts,
                agents=agents,
                formation=formation,
                groups=groups,
                group_size=group_size,
                local=local,
                leaders=leaders,
                margin=margin,
                local_margin=local_margin,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    async def choose_eigenvalues(
        self,
        agents: Any,
        eigenvectors: Any,
        *,
        zero_edges: Iterable[Any] = (),
        objective: Literal["margin", "gain", "sparsity"] | None = None,
        margin: float | None = None,
        max_gain: float | None = None,
        gain_norm: Literal["fro", "max"] | None = None,
        real_gain: bool | None = None,
        formation_index: int | None = None,
        fixed: Mapping[int, Any] | Iterable[tuple[int, Any]] | None = None,
        separation: float | None = None,
        rounds: int | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
    ) -> t.EigenvalueChoice:
        """See :meth:`DesignerClient.choose_eigenvalues`."""
        return await self._send(
            ep.choose_eigenvalues(
                self._opts,
                agents=agents,
                eigenvectors=eigenvectors,
                zero_edges=zero_edges,
                objective=objective,
                margin=margin,
                max_gain=max_gain,
                gain_norm=gain_norm,
                real_gain=real_gain,
                formation_index=formation_index,
                fixed=fixed,
                separation=separation,
                rounds=rounds,
                tol=tol,
                output=output,
                encoding=encoding,
            )
        )

    async def design_topology(
        self,
        agents: Any,
        formation: Any,
        *,
        allowed_edges: Iterable[Any] | None = None,
        forbidden_edges: Iterable[Any] | None = None,
        alpha: float | None = None,
        objective: Literal["gain", "margin"] | None = None,
        certificate: Literal["gershgorin", "lyapunov"] | None = None,
        max_gain: float | None = None,
        root: int | None = None,
        rounds: int | None = None,
        tol: float | None = None,
        output: Output | None = None,
        encoding: Encoding | None = None,
        simulate: Mapping[str, Any] | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.TopologyDesign:
        """See :meth:`DesignerClient.design_topology`."""
        return await self._send(
            ep.design_topology(
                self._opts,
                agents=agents,
                formation=formation,
                allowed_edges=allowed_edges,
                forbidden_edges=forbidden_edges,
                alpha=alpha,
                objective=objective,
                certificate=certificate,
                max_gain=max_gain,
                root=root,
                rounds=rounds,
                tol=tol,
                output=output,
                encoding=encoding,
                simulate=simulate,
                render=render,
            )
        )

    async def simulate(
        self,
        design: Any,
        x0: Any,
        t_final: float,
        *,
        samples: int | None = None,
        method: str | None = None,
        encoding: Encoding | None = None,
        render: Literal["svg"] | None = None,
    ) -> t.Simulation:
        """See :meth:`DesignerClient.simulate`."""
        return await self._send(
            ep.simulate(
                self._opts,
                design=design,
                x0=x0,
                t_final=t_final,
                samples=samples,
                method=method,
                encoding=encoding,
                render=render,
            )
        )

    async def examples(self) -> list[t.Example]:
        """See :meth:`DesignerClient.examples`."""
        return await self._send(ep.examples(self._opts))

    async def example(self, name: str) -> t.Example:
        """See :meth:`DesignerClient.example`."""
        return await self._send(ep.example(self._opts, name=name))

    async def health(self) -> t.Health:
        """See :meth:`DesignerClient.health`."""
        return await self._send(ep.health(self._opts))

    async def post(self, endpoint: str, body: Mapping[str, Any]) -> Any:
        """See :meth:`DesignerClient.post`."""
        return await self._send(ep.post(self._opts, endpoint=endpoint, body=body))

    async def run_example(self, example: t.Example | str) -> Any:
        """See :meth:`DesignerClient.run_example`."""
        if isinstance(example, str):
            example = await self.example(example)
        return await self.post(example.endpoint, example.body)
