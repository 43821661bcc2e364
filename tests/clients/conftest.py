"""Fixtures for the client tests: the service in-process, and a real uvicorn on loopback.

The live server is started once per session (uvicorn serving a socket the
kernel bound to a free loopback port) and shared by every live test: the
hand-written client, the generated Python client and the TypeScript client.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from formation_client import DesignerClient
from service.main import create_app
from service.settings import Settings
from tests.live_server import uvicorn_on_free_port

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


#: the keys of ``keyed_server`` (FORMATION_API_KEYS) and of the in-process ``keyed_app``
API_KEYS = ("k-2f9c81", "k-77ab03")


@contextlib.contextmanager
def _uvicorn(**env_overrides: str) -> Iterator[str]:
    """Serve ``service.main:app`` with uvicorn on a free loopback port; yields its base URL."""
    with uvicorn_on_free_port(env_overrides, start_timeout=60) as (base, _pid):
        yield base


@pytest.fixture(scope="session")
def live_server() -> Iterator[str]:
    """Base URL of a real uvicorn serving ``service.main:app`` on a free loopback port."""
    with _uvicorn() as base:
        yield base


@pytest.fixture(scope="session")
def keyed_server() -> Iterator[str]:
    """Like ``live_server``, started with ``FORMATION_API_KEYS`` set to :data:`API_KEYS`."""
    with _uvicorn(FORMATION_API_KEYS=",".join(API_KEYS)) as base:
        yield base


@pytest.fixture(scope="session")
def keyed_app():
    """The service in-process with :data:`API_KEYS` required (``Settings(api_keys=...)``)."""
    return create_app(Settings(api_keys=",".join(API_KEYS)))
