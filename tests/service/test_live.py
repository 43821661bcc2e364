"""The real server: uvicorn on a free loopback port, spoken to over a real socket.

Also the responsiveness requirement of issue 6 on one worker, while an
n = 1500 dense request (about 100 MB of JSON text) is parsed and solved:
its body goes to a decoder process, ``/health`` keeps being answered while
it is in flight, and its answer is right.  The requirement's number
(``/health`` within 0.5 s) is a wall-clock bound, so it is measured and
reported by ``make fault`` (``responsive-during-large``), not asserted here;
that the event loop is never held by a parse or a solve is shown causally,
in-process, by ``tests/service/test_body.py``.
"""

from __future__ import annotations

import base64
import io
import os
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import numpy as np
import orjson
import pytest

from tests.live_server import uvicorn_on_free_port

ROOT = Path(__file__).resolve().parents[2]

pytestmark = [pytest.mark.live, pytest.mark.slow]


@pytest.fixture(scope="module")
def live() -> Iterator[tuple[str, int]]:
    """The base URL and the pid of a uvicorn (one worker: the pid is the serving process)."""
    with uvicorn_on_free_port(start_timeout=60) as live:
        yield live


def test_real_server_answers_over_a_socket(server):
    with httpx.Client(base_url=server, timeout=30) as c:
        health = c.get("/health").json()
        assert health["status"] == "ok" and health["version"]
        example = c.get("/v1/examples/square").json()
        r = c.post(example["endpoint"], json=example["body"])
        assert r.status_code == 200
        assert r.json()["graph"]["roots"] == [3]
        bad = c.post("/v1/assign", content=b"{", headers={"content-type": "application/json"})
        assert bad.status_code == 422
        assert c.get("/docs").status_code == 200
        assert c.get("/openapi.json").json()["info"]["title"] == "formation-designer"


@pytest.fixture(scope="module")
def server(live: tuple[str, int]) -> str:
    return live[0]


def _decoder_processes(pid: int) -> list[int]:
    """Children of ``pid`` running ``python -m service.decoding`` (Linux: read from /proc)."""
    found = []
    for task in os.listdir(f"/proc/{pid}/task"):
        for child in Path(f"/proc/{pid}/task/{task}/children").read_text().split():
            try:
                cmd = Path(f"/proc/{child}/cmdline").read_bytes()
            except OSError:
                continue
            if b"service.decoding" in cmd:
                found.append(int(child))
    return found


def _decode(value):
    dtype = {"float64": "<f8", "complex128": "<c16"}[value["dtype"]]
    return np.frombuffer(base64.b64decode(value["base64"]), dtype=dtype).reshape(value["shape"])


def test_health_is_answered_during_a_large_dense_request_parsed_by_a_decoder(live):
    server, server_pid = live
    n = 1500
    rng = np.random.default_rng(7)
    a = rng.uniform(-1, 1, n)
    V = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    # one repeated eigenvalue: M = V Λ V⁻¹ = −I whatever V, so the answer's graph is empty
    # and the answer stays small while the request is a full dense n = 1500 problem
    lam = -np.ones(n)
    body = orjson.dumps(
        {
            "A": np.diag(a).tolist(),
            "B": np.eye(n).tolist(),
            "eigenvalues": lam.tolist(),
            "eigenvectors": {"re": V.real.tolist(), "im": V.imag.tolist()},
            "encoding": "base64",  # keeps this client's own decoding light
        }
    )
    assert len(body) > 50e6  # JSON text: the slow case for a parser
    result: dict[str, object] = {}

    def post() -> None:
        # the answer is read as a stream of small pieces, so that this client never holds
        # the interpreter lock long enough to delay its own /health probes
        sink = io.BytesIO()
        with (
            httpx.Client(base_url=server, timeout=300) as c,
            c.stream(
                "POST", "/v1/assign", content=body, headers={"content-type": "application/json"}
            ) as r,
        ):
            for piece in r.iter_raw(1 << 16):
                sink.write(piece)
            result["status"] = r.status_code
        result["content"] = sink.getvalue()

    worker = threading.Thread(target=post, daemon=True)
    answered = 0
    decoders: set[int] = set()
    assert _decoder_processes(server_pid) == []  # none yet: no large body was sent before
    with httpx.Client(base_url=server, timeout=60) as c:
        c.get("/health")  # connection up before the large request starts
        worker.start()
        while worker.is_alive():
            assert c.get("/health").status_code == 200
            answered += worker.is_alive()  # answered while the large request is in flight
            decoders |= set(_decoder_processes(server_pid))
            time.sleep(0.05)
    worker.join(300)
    assert result["status"] == 200, result["content"][:500]
    # a loop held by the parse and the solve would answer one probe, after the large request
    assert answered >= 10, f"only {answered} /health answers while the large request ran"
    assert decoders, "the large body was not parsed in a decoder process"
    data = orjson.loads(result["content"])
    F = _decode(data["gain"])
    # the answer is right: (A + F) V = V Λ, checked here
    residual = np.linalg.norm((np.diag(a) + F) @ V - V * lam) / np.linalg.norm(V)
    assert residual < 1e-8
    assert data["graph"]["edges"] == []
