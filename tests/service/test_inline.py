"""Small designs answered on the event loop give the answers of the worker-thread path (issue 18).

A body of at most ``responses.INLINE_BODY_BYTES`` for an endpoint marked
``small_inline`` is validated on the loop, and its design runs there when the
closed loop has at most ``endpoints.INLINE_AGENTS`` agents and no trajectory or
picture is asked for.  The answers — bytes, status, problem details — must be
those of the threaded path, and nothing large may run on the loop.
"""

from __future__ import annotations

from unittest import mock

import anyio.to_thread
import pytest

from service import endpoints, responses
from service.endpoints import ENDPOINTS, INLINE_AGENTS, endpoint
from service.examples import EXAMPLES
from service.schemas.teams import TeamAgents

INLINE_PATHS = [e.path for e in ENDPOINTS if e.small_inline]


def _threaded(client, path, body):
    with mock.patch.object(responses, "INLINE_BODY_BYTES", 0):
        return client.post(path, json=body)


def _counting_threads():
    """Patch anyio's hand-over to a thread with a counting wrapper; returns the counter."""
    calls = {"n": 0}
    original = anyio.to_thread.run_sync

    async def counted(*args, **kwargs):
        calls["n"] += 1
        return await original(*args, **kwargs)

    return calls, mock.patch.object(responses.anyio.to_thread, "run_sync", counted)


def test_the_inline_rows_are_the_closed_form_and_one_solve_designs():
    assert set(INLINE_PATHS) == {
        "/v1/assign",
        "/v1/formations",
        "/v1/formations/rigid",
        "/v1/formations/circular",
    }


@pytest.mark.parametrize(
    "example", [e for e in EXAMPLES if e.endpoint in INLINE_PATHS], ids=lambda e: e.name
)
def test_inline_answers_equal_threaded_answers(client, example):
    calls, patch = _counting_threads()
    with patch:
        inline = client.post(example.endpoint, json=example.body)
    threaded = _threaded(client, example.endpoint, example.body)
    assert inline.status_code == threaded.status_code
    assert inline.content == threaded.content
    request = endpoint(example.endpoint).request.model_validate(example.body)
    small = (
        request.closed_loop_size() <= INLINE_AGENTS
        and not isinstance(getattr(request, "agents", None), TeamAgents)
        and getattr(request, "simulate", None) is None
        and getattr(request, "render", None) is None
    )
    assert (calls["n"] == 0) == small  # answered on the loop exactly when small


def test_errors_are_the_same_inline(client):
    body = {"agents": {"a": [0, 0, 0], "b": [1, 0, 1]}, "formation": [1, 2, 3]}
    inline = client.post("/v1/formations", json=body)
    threaded = _threaded(client, "/v1/formations", body)
    assert inline.status_code == threaded.status_code == 422
    assert inline.json() == threaded.json()
    bad = {"agents": {"a": [0, 0], "b": [1, 1]}, "formation": [1, "x"]}
    inline, threaded = client.post("/v1/formations", json=bad), _threaded(
        client, "/v1/formations", bad
    )
    assert inline.status_code == threaded.status_code == 422
    assert inline.json() == threaded.json()


def test_large_designs_go_to_a_thread(client):
    n = INLINE_AGENTS + 1
    body = {"agents": {"a": [0.0] * n, "b": [1.0] * n}, "formation": list(range(1, n + 1))}
    calls, patch = _counting_threads()
    with patch:
        answer = client.post("/v1/formations", json=body)
    assert answer.status_code == 200 and answer.json()["verification"]["converges"]
    assert calls["n"] == 1


def test_a_short_body_declaring_a_large_matrix_is_not_validated_on_the_loop():
    big = {"format": "coo", "shape": [5000, 5000], "row": [0], "col": [0], "re": [1.0]}
    assert not endpoints._small_shapes({"A": big, "B": [[1.0]]})
    assert not endpoint("/v1/assign").inline_candidate({"A": big})
    assert not endpoints._small_shapes({"x": [{"shape": "many"}]})
    small = {"format": "coo", "shape": [3, 3], "row": [0], "col": [0], "re": [1.0]}
    assert endpoints._small_shapes({"A": small, "v": [[1, 2], [3, 4]]})
    assert not endpoint("/v1/repair").inline_candidate({})  # not a small_inline row
