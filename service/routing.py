"""The ``POST`` routes, made from the endpoint table (:data:`service.endpoints.ENDPOINTS`).

One ``APIRouter`` per resource (tag), in the table's order; each route reads
its body raw (:func:`service.body.read_json_body`), documents its request model
and the paper's examples for its path, and answers through
:meth:`service.endpoints.Endpoint.answer` (on the event loop when small, otherwise
in one worker thread).

Each route is an :class:`EndpointRoute`: FastAPI documents it from its route
function's signature like any other route (the ``keep`` query, the settings
and body dependencies), but a request is served by :meth:`EndpointRoute.get_route_handler`'s
handler, which finds those three arguments itself — the settings of the
application (or the test override of :func:`service.settings.get_settings`),
the body through :func:`service.body.read_json_body`, ``keep`` parsed as FastAPI
parses a ``bool`` query — and calls the same route function.  FastAPI's
per-request dependency solving cost about as much as validating and encoding
an n = 5 design together (docs/reliability.md); errors, their order (body
before query) and their ``loc``s are FastAPI's.
"""

import inspect
from collections.abc import Callable, Coroutine
from typing import Annotated, Any

import anyio.to_thread
from fastapi import APIRouter, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import Response
from fastapi.routing import APIRoute
from pydantic import TypeAdapter, ValidationError
from starlette.routing import Match
from starlette.types import ASGIApp, Receive, Scope, Send

from . import designs, wire
from .body import ParsedBody, json_body, read_json_body, request_body_doc
from .decoding import unparse
from .endpoints import ENDPOINTS, Endpoint
from .errors import PROBLEM_CONTENT, PROBLEM_RESPONSES
from .openapi import media_examples
from .responses import json_response
from .settings import Settings, SettingsDep, get_settings

__all__ = [
    "ROUTERS",
    "SERVED",
    "route",
    "kept_response",
    "EndpointRoute",
    "EndpointLane",
    "install_lane",
    "keep_query",
    "app_settings",
]


def route(endpoint: Endpoint) -> Any:
    """The route function of ``endpoint``: ``(body, settings) -> Response``."""
    body_type = Annotated[ParsedBody[endpoint.request], json_body(endpoint.request)]  # type: ignore[name-defined]

    async def serve(
        request: Request, body: Any, settings: Settings, keep: bool = False
    ) -> Response:
        if settings.worker_agents is not None and hasattr(endpoint.request, "closed_loop_size"):
            hook = getattr(request.app.state, "run_as_job", None)
            if hook is not None:
                offloaded = await in_worker(endpoint, body, settings, request.app, hook)
                if offloaded is not None:
                    return offloaded
        if keep:
            return await kept_response(endpoint, body, settings)
        small = endpoint.inline_candidate(body.document, shapeless=body.shapeless)
        return await json_response(
            body,
            lambda model: endpoint.answer(model, settings),
            endpoint.runs_inline if small else None,
        )

    serve.__annotations__ = {
        "request": Request,
        "body": body_type,
        "settings": SettingsDep,
        "keep": KeepQuery,
        "return": Response,
    }
    serve.__name__ = serve.__qualname__ = endpoint.name
    serve.__doc__ = endpoint.description
    _ROWS[serve] = endpoint
    return serve


#: the row of each route function made by :func:`route`
_ROWS: dict[Callable[..., Any], Endpoint] = {}
_BOOL = TypeAdapter(bool)


async def app_settings(request: Request) -> Settings:
    """What ``SettingsDep`` gives a route: the application's settings, or what an override of
    :func:`service.settings.get_settings` in ``app.dependency_overrides`` returns (called
    without arguments, awaited when it is a coroutine function)."""
    override = request.app.dependency_overrides.get(get_settings)
    if override is None:
        return request.app.state.settings  # type: ignore[no-any-return]
    value = override()
    return await value if inspect.isawaitable(value) else value  # type: ignore[no-any-return]


def keep_query(request: Request) -> bool:
    """The ``keep`` query parameter as FastAPI reads a ``bool`` query: absent is False, the
    last value counts, pydantic's lax ``bool`` (``true``/``1``/``yes``/``on``, …), else a 422
    at ``["query", "keep"]``."""
    if not request.scope.get("query_string"):
        return False
    value = request.query_params.get("keep")
    if value is None:
        return False
    try:
        return _BOOL.validate_python(value)
    except ValidationError as err:
        raise RequestValidationError(
            [{**e, "loc": ("query", "keep", *e["loc"])} for e in err.errors(include_url=False)]
        ) from None


class EndpointRoute(APIRoute):
    """A route of the endpoint table: documented by FastAPI, served without its dependency
    solving (see the module's description)."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        serve = self.endpoint
        model = _ROWS[serve].request

        async def handle(request: Request) -> Response:
            settings = await app_settings(request)
            body = await read_json_body(request, model, settings)
            response: Response = await serve(request, body, settings, keep_query(request))
            return response

        return handle


class EndpointLane:
    """The router's entry (``Router.middleware_stack``): a request to a fixed path goes
    straight to its route; everything else to ``app`` (the router's matching, as before).

    FastAPI finds a route by trying the included routers in turn: about 85 µs of CPU for
    ``GET /health`` in-process, 40 % of that request (docs/reliability.md).  Here the path
    is one dictionary look-up, for every route of ``routers`` without path parameters:

    - a ``POST`` of the endpoint table goes to its :class:`EndpointRoute`'s handler,
      without FastAPI's two ``AsyncExitStack`` objects and exception wrapper (for
      dependencies with ``yield``, which these routes do not have);
    - any other fixed path (``GET /health``, ``/v1/examples``, ``POST /v1/jobs``, …) is
      matched by its own route (``route.matches``, the one test the router would end with)
      and handled by it, as the router hands it over.

    What the router does for such a request is kept: ``scope["route"]``, ``endpoint``
    and ``path_params`` are set, errors propagate to the application's exception handlers,
    and a method the route does not take (405), a trailing slash (redirected) or a
    ``root_path`` (the router strips it) is left to the router.  The lane takes only the
    routes of ``routers``, included first: a path no earlier route of the application
    can take.
    """

    def __init__(self, app: ASGIApp, routes: list[EndpointRoute], others: list[APIRoute]) -> None:
        self.app = app
        self._routes = {r.path: (r, r.get_route_handler()) for r in routes}
        self._others = {(m, r.path): r for r in others for m in sorted(r.methods or ())}

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and not scope.get("root_path"):
            method, path = scope["method"], scope["path"]
            found = self._routes.get(path) if method == "POST" else None
            if found is not None:
                route, handle = found
                scope["route"] = route
                scope["endpoint"] = route.endpoint
                scope["path_params"] = {}
                response = await handle(Request(scope, receive, send))
                await response(scope, receive, send)
                return
            other = self._others.get((method, path))
            if other is not None:
                match, child_scope = other.matches(scope)
                if match is Match.FULL:
                    scope.update(child_scope)
                    await other.handle(scope, receive, send)
                    return
        await self.app(scope, receive, send)


def install_lane(app: Any, routers: Any) -> None:
    """Put an :class:`EndpointLane` in front of ``app``'s router for the fixed-path routes
    of ``routers`` (``APIRouter`` objects included in ``app`` as they are, without a prefix,
    before any other route that could take the same path)."""
    routes = [r for router in routers for r in router.routes if isinstance(r, EndpointRoute)]
    others = [
        r
        for router in routers
        for r in router.routes
        if isinstance(r, APIRoute) and not isinstance(r, EndpointRoute) and not r.param_convertors
    ]
    if routes or others:
        app.router.middleware_stack = EndpointLane(app.router.middleware_stack, routes, others)


KeepQuery = Annotated[
    bool,
    Query(
        description="Keep the answer and its request in the job store: the answer carries "
        "`Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the "
        "studies take `design_id` instead of the request (docs/jobs.md)."
    ),
]


async def kept_response(endpoint: Endpoint, body: ParsedBody[Any], settings: Settings) -> Response:
    """The answer of ``endpoint``, kept (``?keep=true``): the same body, with its id."""

    def work() -> tuple[bytes, str]:
        answer = b"".join(wire.to_chunks(endpoint.answer(body.validate(), settings)))
        return answer, designs.keep(settings, endpoint.path, body.document, answer)

    answer, design_id = await anyio.to_thread.run_sync(work)
    headers = {"Design-Id": design_id, "Location": f"/v1/designs/{design_id}"}
    return Response(answer, media_type="application/json", headers=headers)


#: the answer of a request whose design_id names no kept design
_NO_DESIGN = {
    404: {
        "description": "design_id names no kept design (not_found): expired or never kept.",
        "content": PROBLEM_CONTENT,
    }
}


def _responses(e: Endpoint) -> dict[int | str, dict[str, Any]]:
    """The documented error answers of a row (404 when it takes a design_id)."""
    if "design_id" in e.request.model_fields:
        return {**PROBLEM_RESPONSES, **_NO_DESIGN}
    return PROBLEM_RESPONSES


async def in_worker(
    endpoint: Endpoint, body: ParsedBody[Any], settings: Settings, app: Any, hook: Any
) -> Response | None:
    """A request designing at least ``FORMATION_WORKER_AGENTS`` agents, answered by a job
    worker (``hook``: :func:`service.jobs.manager.run_as_job`); None for a smaller one.

    The job's id comes back as ``Formation-Job`` (and, being a kept design's id, as
    ``Design-Id``): the answer is the endpoint's own, made in a process that then ends.
    """
    model = await anyio.to_thread.run_sync(body.validate)
    assert settings.worker_agents is not None
    if model.closed_loop_size() < settings.worker_agents:
        return None
    text = await anyio.to_thread.run_sync(unparse, body.document)
    job_id, status, media_type, answer = await hook(app, endpoint.path, text)
    headers = {"Formation-Job": job_id, "Design-Id": job_id, "Location": f"/v1/designs/{job_id}"}
    return Response(answer, status_code=status, media_type=media_type, headers=headers)


def _routers() -> tuple[APIRouter, ...]:
    routers: dict[str, APIRouter] = {}
    for e in ENDPOINTS:
        router = routers.setdefault(e.tag, APIRouter(tags=[e.tag]))
        router.add_api_route(
            e.path,
            route(e),
            methods=["POST"],
            response_model=e.response,
            responses=_responses(e),
            summary=e.summary,
            description=e.description,
            name=e.name,
            openapi_extra=request_body_doc(e.request, media_examples(e.examples)),
            route_class_override=EndpointRoute,
        )
    return tuple(routers.values())


#: one router per resource, in the order of the endpoint table
ROUTERS: tuple[APIRouter, ...] = _routers()
#: the library function each route serves → its path (named in error messages)
SERVED: dict[str, str] = {row.function: row.path for row in ENDPOINTS}
