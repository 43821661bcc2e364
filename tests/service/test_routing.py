"""The endpoint table's routes find their arguments themselves, exactly as FastAPI would.

:class:`service.routing.EndpointRoute` serves a request without FastAPI's dependency solving:
it reads the settings, the body and the ``keep`` query itself.  The oracle for ``keep`` is
FastAPI's own reading of a ``bool`` query parameter, in an application of its own.
"""

from __future__ import annotations

import pytest
from fastapi import FastAPI, Query
from fastapi.testclient import TestClient

from service.endpoints import ENDPOINTS
from service.examples import EXAMPLES
from service.main import create_app
from service.routing import ROUTERS, EndpointRoute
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
