"""Faults in-process (issue 8, item 4); ``make fault`` checks the same against a live uvicorn.

Bodies over the limit are refused before they are read, a client that hangs
up is not a server error, a convex request over its time limit is a clear
``solver_failed``, and the BLAS thread cap of the settings is applied.
"""

from __future__ import annotations

import logging

import anyio
import pytest
from threadpoolctl import threadpool_info

from scripts.fault import convex_repair_body
from service.main import create_app, limit_blas_threads
from service.settings import Settings


def _scope(path: str, headers: dict[str, str]) -> dict:
    return {
        "type": "http",
        "asgi": {"version": "3.0"},
        "http_version": "1.1",
        "method": "POST",
        "scheme": "http",
        "path": path,
        "raw_path": path.encode(),
        "query_string": b"",
        "root_path": "",
        "headers": [(k.lower().encode(), v.encode()) for k, v in headers.items()],
        "client": ("127.0.0.1", 5000),
        "server": ("127.0.0.1", 8000),
    }


def _serve(app, scope: dict, chunks: list[dict]) -> tuple[list[dict], int]:
    """Run one request through the ASGI app; the messages sent and how many were received."""
    sent: list[dict] = []
    received = 0

    async def receive() -> dict:
        nonlocal received
        received += 1
        if received <= len(chunks):
            return chunks[received - 1]
        await anyio.sleep(30)  # a client that never sends more: the test would time out
        return {"type": "http.disconnect"}

    async def send(message: dict) -> None:
        sent.append(message)

    async def main() -> None:
        with anyio.fail_after(20):
            await app(scope, receive, send)

    anyio.run(main)
    return sent, received


def _status_and_body(sent: list[dict]) -> tuple[int, bytes]:
    status = next(m["status"] for m in sent if m["type"] == "http.response.start")
    body = b"".join(m.get("body", b"") for m in sent if m["type"] == "http.response.body")
    return status, body


@pytest.fixture
def small_limit_app():
    return create_app(Settings(max_body_bytes=4096))


def test_a_declared_oversized_body_is_refused_before_any_of_it_is_read(small_limit_app):
    scope = _scope("/v1/assign", {"content-type": "application/json", "content-length": "10000000"})
    sent, received = _serve(small_limit_app, scope, [])
    status, body = _status_and_body(sent)
    assert (status, received) == (413, 0)
    assert b'"code":"body_too_large"' in body and b"limit of 4096 bytes" in body


def test_a_streamed_oversized_body_is_read_only_up_to_the_limit(small_limit_app):
    # no length; 1 KiB pieces of text that is not JSON, more than the client would ever send
    piece = {"type": "http.request", "body": b"\x00" * 1024, "more_body": True}
    scope = _scope("/v1/assign", {"content-type": "application/json"})
    sent, received = _serve(small_limit_app, scope, [piece] * 100)
    status, body = _status_and_body(sent)
    assert status == 413 and b'"code":"body_too_large"' in body  # not 422: never parsed
    assert received == 5  # 5 KiB is the first total over 4 KiB: nothing read after it


def test_a_client_that_hangs_up_mid_body_is_not_a_server_error(small_limit_app, caplog):
    caplog.set_level(logging.INFO, logger="service.requests")
    chunks = [
        {"type": "http.request", "body": b'{"A": [[1', "more_body": True},
        {"type": "http.disconnect"},
    ]
    sent, received = _serve(small_limit_app, _scope("/v1/assign", {}), chunks)
    assert sent == [] and received == 2  # nothing to answer to a client that is gone
    assert not [r for r in caplog.records if r.levelno >= logging.ERROR]
    assert any("POST /v1/assign client disconnected" in r.getMessage() for r in caplog.records)


def test_a_convex_request_over_its_time_limit_is_solver_failed_and_the_app_goes_on(make_client):
    c = make_client(convex_time_limit=0.001)
    r = c.post("/v1/repair", json=convex_repair_body(10))
    assert r.status_code == 422
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["code"] == "solver_failed"
    assert problem["solver_status"] == "user_limit"  # Clarabel stopped at the time limit
    assert "fails the exact re-check on the returned numbers" in problem["detail"]
    # the same request with the default limit is a certified repair
    ok = make_client().post("/v1/repair", json=convex_repair_body(10))
    assert ok.status_code == 200, ok.text
    assert c.get("/health").status_code == 200


def _openblas_threads() -> list[int]:
    return [p["num_threads"] for p in threadpool_info() if p["internal_api"] == "openblas"]


def test_blas_threads_follow_the_setting():
    assert Settings().blas_threads == 1
    try:
        limit_blas_threads(2)
        assert set(_openblas_threads()) <= {1, 2}
        create_app(Settings(blas_threads=1))
        threads = _openblas_threads()
        assert threads and set(threads) == {1}
        limit_blas_threads(0)  # 0 leaves the libraries as they are
        assert set(_openblas_threads()) == {1}
    finally:
        limit_blas_threads(1)


def test_blas_threads_setting_is_validated(monkeypatch):
    monkeypatch.setenv("FORMATION_BLAS_THREADS", "-1")
    with pytest.raises(ValueError, match="blas_threads"):
        Settings()


def test_convex_models_over_the_convex_agent_limit_are_refused(make_client):
    """The time limit bounds the solver's iterations, not the model's set-up: n is capped."""
    assert Settings().max_convex_agents == 40
    c = make_client(max_convex_agents=8)
    body = convex_repair_body(10)
    design = {"agents": body["agents"], "formation": body["formation"], "alpha": 0.5}
    for path, request in (("/v1/repair", body), ("/v1/topology/design", design)):
        r = c.post(path, json=request)
        assert r.status_code == 422, r.text
        problem = r.json()
        assert (problem["code"], problem["agents"], problem["limit"]) == ("limit_exceeded", 10, 8)
        assert "FORMATION_MAX_CONVEX_AGENTS" in problem["detail"]
        assert "use the 'pseudoinverse' repair or a structured topology" in problem["detail"]
    paper = c.post("/v1/repair", json={**body, "method": "pseudoinverse"})
    assert paper.status_code == 200, paper.text  # the paper's repair has no such model
