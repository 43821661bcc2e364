"""GET /v1/examples: every worked example is posted back to its endpoint and succeeds."""

from __future__ import annotations

import pytest

from service.endpoints import ENDPOINTS
from service.examples import EXAMPLES

RESPONSES = {e.path: e.response for e in ENDPOINTS}


def test_every_post_endpoint_has_an_example(client):
    posts = {p for p, item in client.get("/openapi.json").json()["paths"].items() if "post" in item}
    # /v1/jobs takes any other endpoint's body (and its examples)
    posts.discard("/v1/jobs")
    assert posts == set(RESPONSES)
    assert {e.endpoint for e in EXAMPLES} == posts


def test_list_has_every_example(client):
    r = client.get("/v1/examples")
    assert r.status_code == 200
    names = [e["name"] for e in r.json()["examples"]]
    assert names == [e.name for e in EXAMPLES]
    assert len(set(names)) == len(names)


@pytest.mark.parametrize("name", [e.name for e in EXAMPLES])
def test_example_posts_back_successfully(client, name):
    example = client.get(f"/v1/examples/{name}").json()
    r = client.post(example["endpoint"], json=example["body"])
    assert r.status_code == 200, r.text
    RESPONSES[example["endpoint"]].model_validate(r.json())
    if "simulate" in example["body"] or example["endpoint"] == "/v1/simulate":
        assert r.json()["trajectory"]["target_distance"] is not None


def test_unknown_example_is_a_404_problem(client):
    r = client.get("/v1/examples/nope")
    assert r.status_code == 404
    assert r.headers["content-type"] == "application/problem+json"
    body = r.json()
    assert body["code"] == "not_found"
    assert "square" in body["detail"]
