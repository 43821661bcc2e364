"""Slow clients (slowloris) against a live uvicorn: closed within the deadlines, /health answers.

A live server on 127.0.0.1 (one worker, the service's own protocol,
``service.connections``) with short deadlines; 200 sockets are opened and
held in three ways — silent after connecting, request headers never
finished, a body that stops after a few bytes — while ``/health`` is asked
every few tenths of a second.  Every socket must be closed by the server
within its deadline (plus a margin for a loaded machine), the ones with a
request in progress answered ``408``, and ``/health`` must keep answering.
All loops are bounded by wall-clock deadlines.
"""

from __future__ import annotations

import select
import socket
import time

import httpx
import pytest

from scripts.server import HOST, LiveServer

HEADER_TIMEOUT = 2.0
BODY_TIMEOUT = 2.0
KEEP_ALIVE = 1.0
MARGIN = 8.0  # seconds beyond the deadline a loaded machine may need to close them all


@pytest.fixture(scope="module")
def server():
    env = {
        "FORMATION_HEADER_TIMEOUT": str(HEADER_TIMEOUT),
        "FORMATION_BODY_TIMEOUT": str(BODY_TIMEOUT),
        "FORMATION_KEEP_ALIVE_TIMEOUT": str(KEEP_ALIVE),
    }
    with LiveServer(workers=1, env=env) as live:
        yield live


@pytest.fixture(scope="module")
def capped_server():
    """One large body at a time, and deadlines long enough not to release it meanwhile."""
    env = {
        "FORMATION_MAX_LARGE_BODIES": "1",
        "FORMATION_LARGE_BODY_BYTES": "1000",
        "FORMATION_BODY_TIMEOUT": "60",
    }
    with LiveServer(workers=1, env=env) as live:
        yield live


def _open(port: int, first: bytes) -> socket.socket:
    sock = socket.create_connection((HOST, port), timeout=5)
    if first:
        sock.sendall(first)
    sock.setblocking(False)
    return sock


def _wait_closed(socks: dict[socket.socket, bytearray], deadline: float, health) -> list[float]:
    """Read until every socket is closed by the server (or the deadline); /health meanwhile."""
    health_times = []
    next_health = time.monotonic()
    open_ = set(socks)
    while open_ and time.monotonic() < deadline:
        if time.monotonic() >= next_health:
            start = time.monotonic()
            assert health().status_code == 200
            health_times.append(time.monotonic() - start)
            next_health = time.monotonic() + 0.3
        ready, _, _ = select.select(list(open_), [], [], 0.1)
        for sock in ready:
            try:
                data = sock.recv(65536)
            except (ConnectionResetError, BlockingIOError):
                data = b""
            if data:
                socks[sock] += data
            else:
                open_.discard(sock)
    return health_times


def test_slow_connections_are_closed_while_health_answers(server):
    head = b"POST /v1/assign HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\n"
    kinds = {
        "silent": b"",
        "partial headers": head,
        "slow body": head + b"content-length: 800\r\n\r\n" + b'{"A": [[0',
    }
    socks: dict[socket.socket, bytearray] = {}
    kind_of: dict[socket.socket, str] = {}
    opened = time.monotonic()
    for k in range(200):
        kind = list(kinds)[k % 3]
        sock = _open(server.port, kinds[kind])
        socks[sock] = bytearray()
        kind_of[sock] = kind
    with httpx.Client(base_url=server.base_url, timeout=5) as client:
        # /health answers at once while all 200 are held
        start = time.monotonic()
        assert client.get("/health").status_code == 200
        assert time.monotonic() - start < HEADER_TIMEOUT
        deadline = opened + max(HEADER_TIMEOUT, BODY_TIMEOUT) + MARGIN
        health_times = _wait_closed(socks, deadline, lambda: client.get("/health"))
        closed_after = time.monotonic() - opened
    still_open = [kind_of[s] for s in socks if s.fileno() != -1 and _is_open(s)]
    for sock in socks:
        sock.close()
    assert not still_open, f"{len(still_open)} slow connections still open: {set(still_open)}"
    assert closed_after >= min(HEADER_TIMEOUT, BODY_TIMEOUT) * 0.9  # not closed before the deadline
    assert health_times, "/health was not asked while the slow connections were held"
    for sock, data in socks.items():
        if kind_of[sock] == "silent":
            assert data == b""  # nothing was asked, nothing is answered
        else:
            assert data.startswith(b"HTTP/1.1 408 "), (kind_of[sock], bytes(data[:80]))
            assert b"connection: close" in data.lower()


def _is_open(sock: socket.socket) -> bool:
    try:
        return sock.recv(1, socket.MSG_PEEK) != b""
    except BlockingIOError:
        return True
    except OSError:
        return False


def test_idle_keep_alive_connection_is_closed(server):
    sock = socket.create_connection((HOST, server.port), timeout=5)
    sock.sendall(b"GET /health HTTP/1.1\r\nhost: x\r\n\r\n")
    start = time.monotonic()
    data = b""
    sock.settimeout(KEEP_ALIVE + MARGIN)
    while True:
        chunk = sock.recv(65536)
        if not chunk:
            break
        data += chunk
    assert data.startswith(b"HTTP/1.1 200 ")
    assert KEEP_ALIVE * 0.9 <= time.monotonic() - start < KEEP_ALIVE + 3.0  # uvicorn: 5 s
    sock.close()


def test_large_bodies_beyond_the_cap_are_refused_before_reading(capped_server):
    """FORMATION_MAX_LARGE_BODIES=1: a second large body in flight is a 503 with Retry-After."""
    head = b"POST /v1/assign HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\n"
    head += b"content-length: 5000\r\n\r\n"
    first = _open(capped_server.port, head)
    try:
        time.sleep(1.0)  # the server has read the first one's headers
        r = httpx.post(
            capped_server.base_url + "/v1/assign", content=b"x" * 5000, timeout=5,
            headers={"content-type": "application/json"},
        )  # fmt: skip
        assert r.status_code == 503
        assert r.headers["retry-after"] == "1"
        assert r.headers["content-type"] == "application/problem+json"
        # a small body is still served
        assert httpx.get(capped_server.base_url + "/health", timeout=5).status_code == 200
    finally:
        first.close()
    # once the first is gone, a large body is read again (and judged on its content)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        r = httpx.post(
            capped_server.base_url + "/v1/assign", content=b"x" * 5000, timeout=5,
            headers={"content-type": "application/json"},
        )  # fmt: skip
        if r.status_code != 503:
            break
        time.sleep(0.2)
    assert r.status_code == 422
