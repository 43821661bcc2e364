"""Access control (issue 8, item 5): optional API keys, CORS closed by default, request ids,
no stack traces or file paths in any answer."""

from __future__ import annotations

import logging
import re
import sys
from pathlib import Path

import anyio.to_thread
import pytest
from fastapi.testclient import TestClient
from pydantic import SecretStr, ValidationError
from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import PlainTextResponse
from starlette.routing import Route

import service.security as security
from service.examples import EXAMPLES
from service.main import create_app
from service.security import KeyRing, RequestContextMiddleware, RequestIdFilter, request_id
from service.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
KEYS = ("alpha-7f3c1e", "beta-90d2aa")
SQUARE = next(e for e in EXAMPLES if e.name == "square")


def _operations(document: dict) -> list[tuple[str, str]]:
    return [(path, method) for path, item in document["paths"].items() for method in item]


def _call(client: TestClient, path: str, method: str, headers: dict | None = None):
    path = path.replace("{name}", "square")
    if method == "post":
        return client.post(path, json={}, headers=headers)
    return client.request(method.upper(), path, headers=headers)


@pytest.fixture
def keyed(make_client) -> TestClient:
    return make_client(api_keys=",".join(KEYS))


@pytest.fixture
def document() -> dict:
    return create_app(Settings()).openapi()


def assert_no_internals(text: str) -> None:
    """No traceback, no source location, no path of this machine."""
    assert "Traceback" not in text
    assert not re.search(r'File "[^"]*", line \d+', text)
    assert not re.search(r"\w\.py\b", text)
    for path in {str(ROOT), sys.prefix, sys.base_prefix}:
        assert path not in text


# --------------------------------------------------------------------------- API keys


def test_without_keys_every_endpoint_is_open(client, document):
    # the document declares the key as optional (a deployment may require it)
    assert document["components"]["securitySchemes"]["bearerAuth"]["scheme"] == "bearer"
    for path, method in _operations(document):
        op = document["paths"][path][method]
        assert op["security"] == ([] if path == "/health" else [{}, {"bearerAuth": []}])
        r = _call(client, path, method)
        assert r.status_code not in (401, 403), (path, method, r.status_code)


def test_with_keys_every_endpoint_but_health_needs_one(keyed, document):
    health = keyed.get("/health")
    assert health.status_code == 200 and health.json()["status"] == "ok"
    paths = [(p, m) for p, m in _operations(document) if p != "/health"]
    # paths near the open ones are not open
    paths += [
        ("/health/x", "get"),
        ("/docs/x", "get"),
        ("/static", "get"),
        ("/openapi.yaml", "get"),
    ]
    assert len(paths) >= 15
    for path, method in paths:
        r = _call(keyed, path, method)
        assert r.status_code == 401, (path, method, r.status_code, r.text)
        assert r.headers["content-type"] == "application/problem+json"
        assert r.headers["www-authenticate"].startswith("Bearer")
        body = r.json()
        assert body["code"] == "unauthorized" and body["status"] == 401
        assert "Authorization: Bearer <key>" in body["detail"]


@pytest.mark.parametrize(
    "header",
    ["Basic YWxwaGE6Yg==", "Bearer", "Bearer   ", "alpha-7f3c1e", "Token alpha-7f3c1e"],
    ids=["basic", "bearer-empty", "bearer-blank", "bare-key", "other-scheme"],
)
def test_a_header_that_is_not_a_bearer_key_is_401(keyed, header):
    r = keyed.get("/v1/examples", headers={"Authorization": header})
    assert r.status_code == 401 and r.json()["code"] == "unauthorized"


def test_a_wrong_key_is_403_and_never_echoed_or_logged(keyed, caplog):
    wrong = "gamma-not-a-key-5521"
    caplog.set_level(logging.DEBUG)
    for value in (wrong, KEYS[0] + "x", KEYS[0][:-1]):
        r = keyed.get("/v1/examples", headers={"Authorization": f"Bearer {value}"})
        assert r.status_code == 403
        body = r.json()
        assert body["code"] == "forbidden" and body["status"] == 403
        assert "not one of this service's keys" in body["detail"]
        assert value not in r.text
    ok = keyed.post(
        SQUARE.endpoint, json=SQUARE.body, headers={"Authorization": f"Bearer {KEYS[0]}"}
    )
    assert ok.status_code == 200
    logged = "\n".join(
        f"{rec.getMessage()} {rec.args!r} {rec.__dict__!r}" for rec in caplog.records
    )
    assert "GET /v1/examples 403" in logged  # the requests were logged ...
    for secret in (wrong, *KEYS):
        assert secret not in logged  # ... without any key, right or wrong


def test_every_configured_key_is_accepted(keyed):
    for key in KEYS:
        r = keyed.get("/v1/examples/square", headers={"Authorization": f"bearer {key}"})
        assert r.status_code == 200 and r.json()["name"] == "square"


def test_keys_are_checked_before_the_body_is_read(keyed):
    # invalid JSON: parsing it would answer 422; the key check answers first
    r = keyed.post("/v1/assign", content=b"{not json", headers={"content-type": "application/json"})
    assert r.status_code == 401


def test_settings_and_keyring_do_not_show_the_keys(monkeypatch):
    monkeypatch.setenv("FORMATION_API_KEYS", " alpha-7f3c1e, beta-90d2aa ,")
    settings = Settings()
    ring = KeyRing.from_settings(settings)
    assert len(ring) == 2
    assert ring.accepts("alpha-7f3c1e") and ring.accepts("beta-90d2aa")
    assert not ring.accepts("alpha") and not ring.accepts("")
    for text in (repr(settings), str(settings), repr(ring)):
        assert "alpha-7f3c1e" not in text and "beta-90d2aa" not in text
    assert not KeyRing.from_settings(Settings(api_keys=None))  # unset: no keys, open


@pytest.mark.parametrize("value", ["", " , ", ",,", " \t\n"], ids=repr)
def test_a_key_setting_without_keys_refuses_to_start(monkeypatch, value):
    """Set but holding no key: an error at start-up, never a service without keys."""
    monkeypatch.setenv("FORMATION_API_KEYS", value)
    with pytest.raises(ValidationError, match="FORMATION_API_KEYS is set but holds no key"):
        Settings()
    with pytest.raises(ValidationError, match="holds no key"):
        Settings(api_keys=value)
    # settings built without validation are checked again when the app is built
    unchecked = Settings.model_construct(api_keys=SecretStr(value))
    with pytest.raises(ValueError, match="holds no key"):
        create_app(unchecked)


@pytest.mark.parametrize(
    "value",
    ["alpha-7f3c1e,k-\u00fcber-secret", "k\u00a0secret-1", "secret\x00key", "caf\u00e9"],
    ids=["umlaut", "nbsp", "nul", "accent"],
)
def test_keys_must_be_printable_ascii_and_are_not_shown_in_the_error(value):
    with pytest.raises(ValidationError) as info:
        Settings(api_keys=value)
    text = str(info.value)
    assert "not printable ASCII" in text and "key " in text
    for part in re.split(r"[,\s]+", value, flags=re.ASCII):
        if part:
            assert part not in text  # neither the bad key nor its neighbours


def test_a_key_with_punctuation_is_accepted_whole():
    ring = KeyRing.from_settings(Settings(api_keys="a!b#c$~%, x_y.z"))
    assert len(ring) == 2 and ring.accepts("a!b#c$~%") and ring.accepts("x_y.z")


def test_key_comparison_is_constant_time_over_every_key(monkeypatch):
    calls: list[tuple[bytes, bytes]] = []
    real = security.hmac.compare_digest

    def spy(a: bytes, b: bytes) -> bool:
        calls.append((a, b))
        return real(a, b)

    monkeypatch.setattr(security.hmac, "compare_digest", spy)
    ring = KeyRing(["k1", "k2-longer", "k3"])
    for presented, expected in (("k1", True), ("k3", True), ("nope", False), ("k" * 500, False)):
        calls.clear()
        assert ring.accepts(presented) is expected
        # every configured key is compared, also after a match, on equal-length digests
        assert len(calls) == 3
        assert {len(a) for a, _ in calls} == {len(b) for _, b in calls} == {32}


def test_the_document_declares_the_keys_when_they_are_set(keyed):
    doc = keyed.get("/openapi.json", headers={"Authorization": f"Bearer {KEYS[1]}"}).json()
    scheme = doc["components"]["securitySchemes"]["bearerAuth"]
    assert scheme == {**scheme, "type": "http", "scheme": "bearer"}
    for path, method in _operations(doc):
        op = doc["paths"][path][method]
        if path == "/health":
            assert op["security"] == []
            continue
        assert op["security"] == [{"bearerAuth": []}]
        for status in ("401", "403"):
            schema = op["responses"][status]["content"]["application/problem+json"]["schema"]
            assert schema == {"$ref": "#/components/schemas/Problem"}


# --------------------------------------------------------------------------- documentation


def test_the_documentation_pages_open_without_a_key(keyed):
    """/docs, /redoc, their assets and /openapi.json carry no secrets; a browser sends no key."""
    docs = keyed.get("/docs")
    assert docs.status_code == 200 and "swagger-ui" in docs.text
    redoc = keyed.get("/redoc")
    assert redoc.status_code == 200 and "redoc" in redoc.text.lower()
    assets = set(re.findall(r"""["'](/static/docs/[^"']+)["']""", docs.text + redoc.text))
    assert {a.rsplit("/", 1)[-1] for a in assets} >= {
        "swagger-ui-bundle.js",
        "swagger-ui.css",
        "redoc.offline.js",  # ReDoc without its CDN logo (service.docs)
    }
    for asset in assets:
        r = keyed.get(asset)
        assert r.status_code == 200 and len(r.content) > 100, asset
    # the page's document declares the key as required, so "Authorize" asks for it
    doc = keyed.get("/openapi.json")
    assert doc.status_code == 200
    assert doc.json()["paths"]["/v1/assign"]["post"]["security"] == [{"bearerAuth": []}]
    # ... and the API behind it still needs the key
    assert keyed.get("/v1/examples").status_code == 401


@pytest.mark.parametrize(
    "path",
    ["/static/docs/../../v1/examples", "/static/docs/%2e%2e/%2e%2e/v1/examples", "/static/docs/"],
)
def test_the_open_asset_prefix_reaches_only_the_assets(keyed, path):
    # the client removes plain dot segments (then the key check answers); the encoded ones
    # reach the server as /static/docs/../.. and go to the static files, which refuse them
    r = keyed.get(path)
    assert r.status_code in (401, 404), (path, r.status_code, r.text[:200])
    assert r.json()["code"] in ("unauthorized", "not_found")
    assert "square" not in r.text  # never the examples list


# --------------------------------------------------------------------------- CORS


PREFLIGHT = {
    "Origin": "https://app.example",
    "Access-Control-Request-Method": "POST",
    "Access-Control-Request-Headers": "authorization,content-type",
}


def test_cors_is_closed_by_default(client):
    r = client.get("/health", headers={"Origin": "https://app.example"})
    assert r.status_code == 200
    assert not any(h.startswith("access-control-") for h in r.headers)
    pre = client.options("/v1/assign", headers=PREFLIGHT)
    assert pre.status_code != 200
    assert not any(h.startswith("access-control-") for h in pre.headers)


def test_cors_opens_to_the_configured_origins_only(make_client):
    c = make_client(cors_origins="https://app.example, https://other.example", api_keys=KEYS[0])
    pre = c.options("/v1/assign", headers=PREFLIGHT)  # browsers send no key on a preflight
    assert pre.status_code == 200
    assert pre.headers["access-control-allow-origin"] == "https://app.example"
    allowed = pre.headers["access-control-allow-headers"].lower()
    assert "authorization" in allowed and "content-type" in allowed
    stranger = c.options("/v1/assign", headers={**PREFLIGHT, "Origin": "https://evil.example"})
    assert stranger.status_code == 400
    assert "access-control-allow-origin" not in stranger.headers
    r = c.get(
        "/v1/examples",
        headers={"Origin": "https://other.example", "Authorization": f"Bearer {KEYS[0]}"},
    )
    assert r.status_code == 200
    assert r.headers["access-control-allow-origin"] == "https://other.example"
    assert "x-request-id" in r.headers["access-control-expose-headers"].lower()


# --------------------------------------------------------------------------- request ids


def test_every_answer_has_a_request_id(client, keyed):
    seen = set()
    answers = [
        client.get("/health"),
        client.get("/v1/examples/nope"),
        client.post("/v1/assign"),
        keyed.get("/v1/examples"),
        client.post(SQUARE.endpoint, json=SQUARE.body),
    ]
    for r in answers:
        rid = r.headers["x-request-id"]
        assert re.fullmatch(r"[0-9a-f]{32}", rid)
        seen.add(rid)
    assert len(seen) == len(answers)


def test_a_client_request_id_is_kept_when_it_is_a_short_token(client):
    r = client.get("/health", headers={"X-Request-ID": "job-42.step:3"})
    assert r.headers["x-request-id"] == "job-42.step:3"
    for bad in ("a" * 129, "two words", "semi;colon", "ü-umlaut".encode()):
        r = client.get("/health", headers={"X-Request-ID": bad})
        assert re.fullmatch(r"[0-9a-f]{32}", r.headers["x-request-id"]), bad


def test_request_logs_carry_the_request_id(client, caplog):
    records: list[logging.LogRecord] = []

    class Keep(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            records.append(record)

    handler = Keep()
    handler.addFilter(RequestIdFilter())
    logger = logging.getLogger("service.requests")
    logger.addHandler(handler)
    caplog.set_level(logging.INFO, logger="service.requests")
    try:
        r = client.get("/v1/examples/square", headers={"X-Request-ID": "trace-me-1"})
    finally:
        logger.removeHandler(handler)
    lines = [(rec.request_id, rec.getMessage()) for rec in records]  # type: ignore[attr-defined]
    assert ("trace-me-1", lines[-1][1]) == lines[-1]
    assert re.fullmatch(r"GET /v1/examples/square 200 \d+\.\d ms", lines[-1][1])
    assert r.headers["x-request-id"] == "trace-me-1"


def test_worker_threads_see_the_request_id():
    async def endpoint(_: Request) -> PlainTextResponse:
        return PlainTextResponse(await anyio.to_thread.run_sync(request_id))

    app = RequestContextMiddleware(Starlette(routes=[Route("/", endpoint)]))
    with TestClient(app) as c:
        r = c.get("/")
    assert r.text == r.headers["x-request-id"] != "-"
    assert request_id() == "-"  # outside a request


# --------------------------------------------------------------------------- no internals


def test_an_unhandled_error_is_a_bare_500_with_the_request_id(monkeypatch, caplog):
    import designer

    def broken(*args, **kwargs):
        raise RuntimeError(f"boom in {ROOT / 'designer' / 'graph.py'}, line 12")

    monkeypatch.setattr(designer, "predict_edges", broken)
    body = next(e for e in EXAMPLES if e.endpoint == "/v1/topology/predict").body
    caplog.set_level(logging.ERROR, logger="service.requests")
    with TestClient(create_app(Settings()), raise_server_exceptions=False) as c:
        r = c.post("/v1/topology/predict", json=body)
    assert r.status_code == 500
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["code"] == "internal_error" and problem["status"] == 500
    assert problem["detail"] == (
        "the service failed on this request; the server log has the details under this request id."
    )
    assert problem["request_id"] == r.headers["x-request-id"]
    assert "boom" not in r.text
    assert_no_internals(r.text)
    # the details are in the log, under the same request id
    failed = [rec for rec in caplog.records if rec.exc_info]
    assert failed and "boom" in str(failed[-1].exc_info[1])


def _bad_requests(c: TestClient):
    square = SQUARE.body
    yield c.post("/v1/assign", content=b'{"A": [[1,', headers={"content-type": "application/json"})
    yield c.post("/v1/assign", content=b"\xff\xfe", headers={"content-type": "application/json"})
    yield c.post("/v1/assign", json={**square, "A": "eye"})
    yield c.post("/v1/assign", json={**square, "A": [[1, 2], [3]]})
    yield c.post("/v1/assign", json={**square, "A": [[1e300] * 4] * 4})
    yield c.post(
        "/v1/assign", json={**square, "A": {"dtype": "float64", "shape": [4, 4], "base64": "!!"}}
    )
    yield c.post("/v1/assign", json={**square, "A": {"dtype": {}, "shape": [], "base64": ""}})
    yield c.post("/v1/assign", json={**square, "typo": 1})
    yield c.post("/v1/assign", json={**square, "eigenvectors": [[0] * 4] * 4})
    yield c.post("/v1/assign", json={**square, "project": "yes"})
    yield c.post("/v1/formations", json={"agents": {"a": [0, 0], "b": [0, 1]}, "formation": [1, 2]})
    yield c.post("/v1/simulate", json={"design": {"endpoint": "/v1/assign", "body": {"A": 1}}})
    yield c.get("/v1/examples/..%2F..%2Fetc%2Fpasswd")
    yield c.get("/no/such/path")
    yield c.delete("/v1/assign")
    yield c.post("/v1/assign", content=b"x" * 5000, headers={"content-type": "application/json"})


def test_no_stack_traces_or_paths_in_error_answers(make_client):
    c = make_client(max_body_bytes=4096)
    statuses = set()
    for r in _bad_requests(c):
        assert 400 <= r.status_code < 500, r.text
        statuses.add(r.status_code)
        assert_no_internals(r.text)
        assert r.headers["x-request-id"]
    assert statuses == {404, 405, 413, 422}
