"""The endpoint table's routes find their arguments themselves, exactly as FastAPI would.

:class:`service.routing.EndpointRoute` serves a request without FastAPI's dependency solving:
it reads the settings, the body and the ``keep`` query itself.  The oracle for ``keep`` is
FastAPI's own reading of a ``bool`` query parameter, in an application of its own.
"""

from __future__ import annotations

import orjson
import pytest
from fastapi import FastAPI, Query
from fastapi.testclient import TestClient

from service.endpoints import ENDPOINTS
from service.examples import EXAMPLES
from service.main import create_app
from service.routing import ROUTERS, EndpointLane, EndpointRoute
from service.settings import Settings

STAR = {
    k: v
    for k, v in next(e for e in EXAMPLES if e.name == "pentagon_star").body.items()
    if k not in ("simulate", "render")
}
VALUES = ["true", "false", "1", "0", "yes", "no", "on", "off", "True", "FALSE", "t", "f"]
VALUES += ["y", "n", "maybe", "", " true", "2", "%00", "tru%C3%A9"]
QUERIES = [f"keep={v}" for v in VALUES]
QUERIES += ["", "keep=true&keep=false", "keep=false&keep=true", "keep=maybe&keep=true"]
QUERIES += ["keep=true&keep=maybe", "other=1", "KEEP=true", "keep"]


@pytest.fixture(scope="module")
def oracle():
    app = FastAPI()

    @app.post("/keep")
    async def keep_of(keep: bool = Query(False)) -> dict[str, bool]:
        return {"keep": keep}

    with TestClient(app) as c:
        yield c


@pytest.fixture(scope="module")
def kept(tmp_path_factory):
    settings = Settings(data_dir=str(tmp_path_factory.mktemp("kept")))
    with TestClient(create_app(settings)) as c:
        yield c


@pytest.mark.parametrize("query", QUERIES)
def test_keep_is_read_as_fastapi_reads_a_bool_query(oracle, kept, query):
    want = oracle.post(f"/keep?{query}")
    got = kept.post(f"/v1/formations?{query}", json=STAR)
    if want.status_code == 422:
        assert got.status_code == 422, got.text
        assert got.json()["detail"] == want.json()["detail"]
    else:
        assert got.status_code == 200, got.text
        assert ("design-id" in got.headers) is want.json()["keep"]


def test_the_body_is_read_before_the_query(kept):
    """FastAPI solves the body dependency before the query: a broken body is named first."""
    bad_json = kept.post(
        "/v1/formations?keep=maybe", content=b"{", headers={"content-type": "application/json"}
    )
    assert bad_json.status_code == 422
    assert bad_json.json()["detail"][0]["type"] == "json_invalid"
    empty = kept.post("/v1/formations?keep=maybe", headers={"content-type": "application/json"})
    assert empty.json()["detail"] == [{"type": "missing", "loc": ["body"], "msg": "Field required"}]
    # a body that parses but does not validate: the query is refused first (validation is later)
    invalid = kept.post("/v1/formations?keep=maybe", json={"agents": 1})
    assert [e["loc"] for e in invalid.json()["detail"]] == [["query", "keep"]]


def test_every_row_of_the_table_is_served_by_an_endpoint_route():
    served = [
        route.path
        for router in ROUTERS
        for route in router.routes
        if isinstance(route, EndpointRoute) and route.methods == {"POST"}
    ]
    assert sorted(served) == sorted(e.path for e in ENDPOINTS)


def test_an_async_settings_override_reaches_the_routes():
    from service.settings import get_settings

    app = create_app(Settings())

    async def smaller() -> Settings:
        return Settings(max_dense_agents=2)

    app.dependency_overrides[get_settings] = smaller
    square = next(e for e in EXAMPLES if e.name == "square").body
    with TestClient(app) as c:
        r = c.post("/v1/assign", json=square)
    assert r.status_code == 422 and r.json()["limit"] == 2


def _answers(client: TestClient, requests: list[tuple[str, str, bytes, dict[str, str]]]) -> list:
    out = []
    for method, path, body, headers in requests:
        r = client.request(method, path, content=body, headers=headers, follow_redirects=False)
        headers_seen = {k: v for k, v in r.headers.items() if k not in ("x-request-id", "date")}
        out.append((r.status_code, headers_seen, r.content))
    return out


def test_the_lane_answers_exactly_as_the_router(tmp_path):
    """The endpoint table's POSTs taken by :class:`EndpointLane` give the bytes, status and
    headers the router gives: the same application with the lane removed is the oracle."""
    json_type = {"content-type": "application/json"}
    cheap = [e for e in EXAMPLES if not e.body.get("simulate") and not e.body.get("render")]
    requests = [("POST", e.endpoint, orjson.dumps(e.body), json_type) for e in cheap[:8]]
    star = orjson.dumps(STAR)
    requests += [
        ("POST", "/v1/formations", star, json_type),
        ("POST", "/v1/formations?keep=maybe", star, json_type),
        ("POST", "/v1/formations", b"{", json_type),
        ("POST", "/v1/formations", b"", json_type),
        ("POST", "/v1/formations", b'{"agents": 1}', json_type),
        ("POST", "/v1/formations", star, {"content-type": "text/plain"}),
        ("POST", "/v1/formations/", star, json_type),  # the router's redirect
        ("GET", "/v1/formations", b"", {}),  # 405, with Allow
        ("PUT", "/v1/formations", star, json_type),
        ("POST", "/v1/assign", b'{"A": [[1]], "B": [[0]], "eigenvalues": [-1]}', json_type),
        # the other fixed paths: taken by their own route, the rest left to the router
        ("GET", "/health", b"", {}),
        ("GET", "/v1/examples", b"", {}),
        ("GET", "/v1/jobs", b"", {}),
        ("GET", "/v1/jobs?status=nonsense", b"", {}),
        ("HEAD", "/health", b"", {}),  # 405
        ("POST", "/health", b"", {}),  # 405
        ("GET", "/health/", b"", {}),  # the router's redirect
        ("GET", "/v1/examples/square", b"", {}),  # a path parameter: the router
    ]
    with_lane = create_app(Settings(data_dir=str(tmp_path / "a")))
    lane = with_lane.router.middleware_stack
    assert isinstance(lane, EndpointLane)
    assert {("GET", "/health"), ("GET", "/v1/examples")} <= set(lane._others)
    without = create_app(Settings(data_dir=str(tmp_path / "b")))
    without.router.middleware_stack = without.router.middleware_stack.app  # the router only
    with TestClient(with_lane) as a, TestClient(without) as b:
        got, want = _answers(a, requests), _answers(b, requests)
    assert [g[0] for g in got] == [w[0] for w in want]
    for request, g, w in zip(requests, got, want, strict=True):
        assert g == w, request[:2]


def test_the_lane_sets_what_the_router_would_in_the_scope():
    """scope["route"] and ["endpoint"] are the row's route (as the router sets them)."""
    app = create_app(Settings())
    seen: dict[str, object] = {}
    lane = app.router.middleware_stack
    assert isinstance(lane, EndpointLane)
    route, handle = lane._routes["/v1/formations"]

    async def spy(request):
        seen.update(route=request.scope["route"], endpoint=request.scope["endpoint"])
        return await handle(request)

    lane._routes["/v1/formations"] = (route, spy)
    with TestClient(app) as c:
        assert c.post("/v1/formations", json=STAR).status_code == 200
    assert seen == {"route": route, "endpoint": route.endpoint}
    assert isinstance(route, EndpointRoute) and route.path == "/v1/formations"
