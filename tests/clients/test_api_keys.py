"""API keys end to end: every client against a service that requires them.

The service (``FORMATION_API_KEYS``, ``service/security.py``) wants
``Authorization: Bearer <key>`` on every path except ``/health``: 401
``unauthorized`` without one, 403 ``forbidden`` with a wrong one.  Each
client is run against such a service — in-process (``Settings(api_keys=...)``)
and on a real uvicorn started with the environment variable — with the
right key (the paper's numbers come back), without one and with a wrong one
(the client's typed errors, carrying the problem's ``code``).
"""

from __future__ import annotations

import asyncio
import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import httpx
import numpy as np
import pytest
from fastapi.testclient import TestClient

import formation_client as fc
from formation_client import cli
from tests import paper_data as paper
from tests.clients.conftest import API_KEYS
from tests.clients.test_cli import run
from tests.clients.test_client import assert_printed

ROOT = Path(__file__).resolve().parents[2]
RIGHT, OTHER = API_KEYS
WRONG = "k-not-one-of-them"
SQUARE = (paper.SQUARE_EIG, paper.SQUARE_V)


def _assign_square(client: fc.DesignerClient):
    return client.assign(np.zeros((4, 4)), np.eye(4), *SQUARE)


def _check_refusals(missing: BaseException, wrong: BaseException) -> None:
    """The 401 and 403 problem documents as the clients' typed errors."""
    assert isinstance(missing, fc.AuthenticationError)
    assert missing.status_code == 401 and missing.code == "unauthorized"
    assert "Authorization: Bearer <key>" in missing.detail
    assert missing.response.headers["www-authenticate"].startswith("Bearer")
    assert isinstance(wrong, fc.PermissionDeniedError)
    assert wrong.status_code == 403 and wrong.code == "forbidden"
    assert "not one of this service's keys" in wrong.detail
    for err in (missing, wrong):
        assert isinstance(err, fc.APIStatusError) and not isinstance(err, fc.DesignError)
        assert WRONG not in str(err) and WRONG not in err.response.text  # never echoed


# --------------------------------------------------------------------------- in-process


def test_sync_client_sends_its_key_and_raises_typed_errors_without_the_right_one(keyed_app):
    with TestClient(keyed_app) as tc:
        for key in (RIGHT, OTHER):
            design = _assign_square(fc.DesignerClient(http_client=tc, api_key=key))
            assert_printed(design.gain, paper.SQUARE_CLOSED_LOOP)
        keyless = fc.DesignerClient(http_client=tc)
        assert keyless.health().status == "ok"  # the one open path
        with pytest.raises(fc.AuthenticationError) as missing:
            _assign_square(keyless)
        with pytest.raises(fc.PermissionDeniedError) as wrong:
            fc.DesignerClient(http_client=tc, api_key=WRONG).examples()
    _check_refusals(missing.value, wrong.value)


def test_async_client_sends_its_key_and_raises_typed_errors_without_the_right_one(keyed_app):
    async def main():
        transport = httpx.ASGITransport(app=keyed_app)
        async with httpx.AsyncClient(transport=transport, base_url="http://testserver") as http:
            right = fc.AsyncDesignerClient(http_client=http, api_key=RIGHT)
            design = await right.run_example("square")
            errors = []
            for key in (None, WRONG):
                try:
                    await fc.AsyncDesignerClient(http_client=http, api_key=key).examples()
                except fc.APIStatusError as err:
                    errors.append(err)
            health = await fc.AsyncDesignerClient(http_client=http).health()
            return design, errors, health

    design, errors, health = asyncio.run(main())
    assert_printed(design.gain, paper.SQUARE_CLOSED_LOOP)
    assert health.status == "ok" and len(errors) == 2
    _check_refusals(*errors)


def _generated():
    """The committed generated package (installed in development mode by the project)."""
    return importlib.import_module("formation_designer_client")


def _documented_statuses(path: str) -> set[str]:
    document = json.loads((ROOT / "openapi/openapi.json").read_text())
    return set(document["paths"][path]["post"]["responses"])


def test_generated_client_takes_the_key_as_an_authenticated_clients_token(keyed_app):
    gen = _generated()
    assign = importlib.import_module("formation_designer_client.api.assign.assign_assign")
    get_example = importlib.import_module(
        "formation_designer_client.api.examples.examples_get_example"
    )
    errors = importlib.import_module("formation_designer_client.errors")
    models = importlib.import_module("formation_designer_client.models")
    transport = fc.InProcessTransport(keyed_app)
    args = {"httpx_args": {"transport": transport}}
    try:
        with gen.AuthenticatedClient("http://local", token=RIGHT, **args) as client:
            square = get_example.sync(client=client, name="square")
            body = models.AssignRequest.from_dict(square.body.to_dict())
            answer = assign.sync_detailed(client=client, body=body)
            assert answer.status_code == 200
            gain = answer.parsed.gain
            assert_printed(np.asarray(gain.re) + 1j * np.asarray(gain.im), paper.SQUARE_CLOSED_LOOP)
        refused = {}
        for status, client in (
            (401, gen.Client("http://local", **args)),
            (403, gen.AuthenticatedClient("http://local", token=WRONG, **args)),
        ):
            response = assign.sync_detailed(client=client, body=body)
            assert response.status_code == status
            refused[status] = json.loads(response.content)["code"]
            if str(status) in _documented_statuses("/v1/assign"):
                assert response.parsed.code == refused[status]
            else:  # undocumented in the committed document: raised on request
                assert response.parsed is None
                strict = gen.Client("http://local", raise_on_unexpected_status=True, **args)
                if status == 403:
                    strict = strict.with_headers({"Authorization": f"Bearer {WRONG}"})
                with pytest.raises(errors.UnexpectedStatus) as info:
                    assign.sync_detailed(client=strict, body=body)
                assert info.value.status_code == status
                assert json.loads(info.value.content)["code"] == refused[status]
        assert refused == {401: "unauthorized", 403: "forbidden"}
    finally:
        transport.close()


def test_in_process_runs_need_no_key_even_with_the_servers_variable_set(monkeypatch):
    monkeypatch.setenv("FORMATION_API_KEYS", RIGHT)  # meant for a server
    with fc.DesignerClient.local() as client:
        assert_printed(_assign_square(client).gain, paper.SQUARE_CLOSED_LOOP)
    with fc.DesignerClient.local(fc.local_app(api_keys=RIGHT)) as client:  # asked for
        with pytest.raises(fc.AuthenticationError, match=r"401 unauthorized"):
            client.examples()
    with fc.DesignerClient.local(fc.local_app(api_keys=RIGHT), api_key=RIGHT) as client:
        assert "square" in [e.name for e in client.examples()]


# --------------------------------------------------------------------------- command line


@pytest.mark.parametrize("command", ["examples", "design", "plot"])
def test_cli_help_documents_the_api_key_option_and_variable(command, capsys):
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--api-key KEY" in text and "$FORMATION_API_KEY" in text
    assert "Authorization: Bearer KEY" in text
    assert cli.API_KEY_ENV == "FORMATION_API_KEY"


def test_cli_serve_help_shows_how_to_require_keys(capsys):
    with pytest.raises(SystemExit):
        cli.main(["serve", "--help"])
    assert "FORMATION_API_KEYS=" in capsys.readouterr().out


@pytest.mark.live
def test_cli_sends_the_key_from_the_option_or_the_environment(tmp_path, keyed_server, monkeypatch):
    monkeypatch.delenv(cli.API_KEY_ENV, raising=False)
    square_file = tmp_path / "square.json"
    square_file.write_text(run("examples", "square")[1])
    code, text, err = run("design", str(square_file), "--url", keyed_server, "--api-key", RIGHT)
    assert code == 0, err
    assert "roots [3]" in text
    code, _, err = run("design", str(square_file), "--url", keyed_server)
    assert code == 1
    assert "AuthenticationError (unauthorized)" in err and "--api-key KEY" in err
    code, _, err = run("examples", "--url", keyed_server, "--api-key", WRONG)
    assert code == 1 and "PermissionDeniedError (forbidden)" in err and WRONG not in err
    monkeypatch.setenv(cli.API_KEY_ENV, OTHER)
    code, text, err = run("examples", "--url", keyed_server)
    assert code == 0 and text.split()[0] == "square", err
    code, _, err = run("examples", "--url", keyed_server, "--api-key", WRONG)  # option wins
    assert code == 1 and "forbidden" in err


@pytest.mark.live
def test_console_script_reads_the_key_from_the_environment(keyed_server):
    script = Path(sys.executable).with_name("formation-designer")
    env = {k: v for k, v in os.environ.items() if not k.startswith("FORMATION_")}
    argv = [str(script), "examples", "square", "--body", "--url", keyed_server]
    ok = subprocess.run(
        argv, env={**env, "FORMATION_API_KEY": RIGHT}, capture_output=True, text=True, timeout=120
    )
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["eigenvalues"] == [0, -1, -2, -3]
    refused = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=120)
    assert refused.returncode == 1 and "AuthenticationError (unauthorized)" in refused.stderr


# --------------------------------------------------------------------------- live server


@pytest.mark.live
def test_clients_against_a_uvicorn_started_with_keys(keyed_server):
    with fc.DesignerClient(keyed_server, api_key=RIGHT, timeout=30) as client:
        result = client.assign(paper.SEC7_A, paper.SEC7_B, paper.PENTAGON_EIG, paper.PENTAGON_V)
        assert_printed(result.gain, paper.PENTAGON_F)
    with fc.DesignerClient(keyed_server, timeout=30) as keyless:
        assert keyless.health().status == "ok"
        with pytest.raises(fc.AuthenticationError) as missing:
            keyless.examples()
    with fc.DesignerClient(keyed_server, api_key=WRONG, timeout=30) as wrong_client:
        with pytest.raises(fc.PermissionDeniedError) as wrong:
            _assign_square(wrong_client)
    _check_refusals(missing.value, wrong.value)

    async def main():
        async with fc.AsyncDesignerClient(keyed_server, api_key=OTHER) as client:
            return await client.run_example("square")

    assert_printed(asyncio.run(main()).gain, paper.SQUARE_CLOSED_LOOP)

    gen = _generated()
    health = importlib.import_module("formation_designer_client.api.health.health_health")
    listing = importlib.import_module(
        "formation_designer_client.api.examples.examples_list_examples"
    )
    with gen.AuthenticatedClient(keyed_server, token=RIGHT, timeout=30.0) as client:
        names = [e.name for e in listing.sync(client=client).examples]
    assert "square" in names
    with gen.Client(keyed_server, timeout=30.0) as client:
        assert listing.sync_detailed(client=client).status_code == 401
        assert health.sync_detailed(client=client).status_code == 200
