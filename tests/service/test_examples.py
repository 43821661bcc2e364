"""GET /v1/examples: every worked example is posted back to its endpoint and succeeds."""

from __future__ import annotations

import pytest

from service.examples import EXAMPLES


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
    assert "graph" in r.json()


def test_unknown_example_is_a_404_problem(client):
    r = client.get("/v1/examples/nope")
    assert r.status_code == 404
    assert r.headers["content-type"] == "application/problem+json"
    body = r.json()
    assert body["code"] == "not_found"
    assert "square" in body["detail"]
