"""Fixtures for the client tests: the service in-process, and a real uvicorn on loopback.

The live server is started once per session (uvicorn serving a socket the
kernel bound to a free loopback port) and shared by every live test: the
hand-written client, the generated Python client and the TypeScript client.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
import warnings
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

with warnings.catch_warnings():
    # starlette's test client prefers httpx2; the project uses httpx
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from formation_client import DesignerClient
from service.main import create_app
from service.settings import Settings

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def app():
    return create_app(Settings())


@pytest.fixture(scope="session")
def test_client(app) -> Iterator[TestClient]:
    with TestClient(app) as c:
        yield c


@pytest.fixture(scope="session")
def client(test_client) -> DesignerClient:
    """The hand-written client running the service in-process (``TestClient(app)``)."""
    return DesignerClient(http_client=test_client)


@pytest.fixture
def client_for():
    """A hand-written client for an in-process app with its own settings."""
    opened: list[TestClient] = []

    def factory(**overrides) -> DesignerClient:
        tc = TestClient(create_app(Settings(**overrides)))
        tc.__enter__()
        opened.append(tc)
        return DesignerClient(http_client=tc)

    yield factory
    for tc in opened:
        tc.__exit__(None, None, None)


@pytest.fixture(scope="session")
def live_server() -> Iterator[str]:
    """Base URL of a real uvicorn serving ``service.main:app`` on a free loopback port."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.bind(("127.0.0.1", 0))
    sock.listen(64)
    port = sock.getsockname()[1]
    env = {k: v for k, v in os.environ.items() if not k.startswith("FORMATION_")}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "uvicorn",
            "service.main:app",
            "--fd",
            str(sock.fileno()),
            "--log-level",
            "warning",
        ],
        cwd=ROOT,
        env=env,
        pass_fds=[sock.fileno()],
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                if httpx.get(f"{base}/health", timeout=2).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            assert proc.poll() is None, "uvicorn exited during start-up"
            assert time.monotonic() < deadline, "uvicorn did not come up within 60 s"
            time.sleep(0.1)
        yield base
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        sock.close()
