"""Settings come from FORMATION_* variables and reach the routes."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from service.examples import EXAMPLES
from service.main import create_app
from service.settings import ENV_PREFIX, Settings, get_settings


def test_environment_variables_with_the_prefix(monkeypatch):
    assert ENV_PREFIX == "FORMATION_"
    monkeypatch.setenv("FORMATION_MAX_DENSE_AGENTS", "7")
    monkeypatch.setenv("FORMATION_MAX_BODY_BYTES", "4096")
    monkeypatch.setenv("MAX_DENSE_AGENTS", "1")  # no prefix: ignored
    s = Settings()
    assert s.max_dense_agents == 7 and s.max_body_bytes == 4096
    assert Settings.model_fields["max_body_bytes"].default == 256 * 2**20


def test_defaults_admit_a_dense_request_at_the_dense_limit():
    s = Settings()
    n = s.max_dense_agents
    # A, B real and V complex as JSON text, about 20 characters a number
    assert s.max_body_bytes >= 20 * (2 * n * n + 2 * n * n) * 0.8


def test_invalid_settings_are_refused(monkeypatch):
    monkeypatch.setenv("FORMATION_MAX_DENSE_AGENTS", "0")
    with pytest.raises(ValidationError, match="max_dense_agents"):
        Settings()


def test_dependency_override_reaches_the_routes():

    from fastapi.testclient import TestClient

    app = create_app(Settings())
    app.dependency_overrides[get_settings] = lambda: Settings(max_dense_agents=2)
    square = next(e for e in EXAMPLES if e.name == "square").body
    with TestClient(app) as c:
        r = c.post("/v1/assign", json=square)
    assert r.status_code == 422 and r.json()["limit"] == 2


def test_trajectory_value_limit(make_client):
    c = make_client(max_trajectory_values=100)
    body = next(e for e in EXAMPLES if e.name == "pentagon_formation").body
    r = c.post("/v1/formations", json=body)  # 101 samples × 5 agents
    assert r.status_code == 422
    assert "FORMATION_MAX_TRAJECTORY_VALUES" in r.json()["detail"]
