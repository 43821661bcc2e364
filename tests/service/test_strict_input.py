"""Strict input (issue 18): a body must be declared JSON, and an object may not repeat a key."""

from __future__ import annotations

import gzip

import numpy as np
import orjson
import pytest

from service.decoding import JsonBodyError, parse, parse_and_pack

from .helpers import decode

SQUARE = {
    "A": [[0.0] * 4 for _ in range(4)],
    "B": np.eye(4).tolist(),
    "eigenvalues": [0, -1, -2, -3],
    "eigenvectors": {
        "re": [[1, 1, 0, 0], [0, 1, 1, 0], [-1, 0, 1, 1], [0, 0, 0, 0]],
        "im": [[0, 0, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [-1, 0, 0, 0]],
    },
}
BODY = orjson.dumps(SQUARE)


def test_json_body_is_designed(client):
    for content_type in ("application/json", "application/json; charset=utf-8",
                         "application/merge-patch+json"):  # fmt: skip
        r = client.post("/v1/assign", content=BODY, headers={"content-type": content_type})
        assert r.status_code == 200, (content_type, r.text)
        assert decode(r.json()["gain"]).shape == (4, 4)


@pytest.mark.parametrize(
    ("headers", "body", "says"),
    [
        ({"content-type": "text/plain"}, BODY, "text/plain"),
        ({"content-type": "application/x-www-form-urlencoded"}, BODY, "x-www-form-urlencoded"),
        ({"content-type": "multipart/form-data; boundary=x"}, BODY, "multipart/form-data"),
        ({"content-type": "application/json; charset=latin-1"}, BODY, "latin-1"),
        ({"content-type": "application/json", "content-encoding": "gzip"}, gzip.compress(BODY),
         "gzip"),
        ({}, BODY, "no Content-Type"),
    ],
)  # fmt: skip
def test_a_body_not_declared_json_is_415(client, headers, body, says):
    r = client.post("/v1/assign", content=body, headers=headers)
    assert r.status_code == 415, r.text
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["code"] == "unsupported_media_type" and problem["status"] == 415
    assert says in problem["detail"]


def test_get_needs_no_content_type(client):
    assert client.get("/health").status_code == 200


def test_a_request_without_a_body_is_answered_by_the_route(client):
    assert client.post("/health").status_code == 405  # not 415: no body was sent
    r = client.post("/v1/assign", content=b"", headers={"content-type": "text/plain"})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body"]


def test_a_repeated_key_is_refused(client):
    text = BODY[:-1] + b',"A":[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}'
    assert orjson.loads(text)["A"][0][0] == 1  # orjson alone keeps the last one, silently
    r = client.post("/v1/assign", content=text, headers={"content-type": "application/json"})
    assert r.status_code == 422
    (error,) = r.json()["detail"]
    assert error["type"] == "json_invalid"
    assert "duplicate key 'A'" in error["ctx"]["error"]
    assert error["loc"] == ["body", text.rindex(b'"A"')]


@pytest.mark.parametrize(
    "text",
    [
        b'{"a": 1, "a": 2}',
        b'{"x": {"k": 1, "j": 2, "k": 3}}',
        b'[{"a": 1}, {"b": 2, "b": 2}]',
        b'{"\\u0041": 1, "A": 2}',  # the same key spelled two ways
    ],
)
def test_duplicates_are_found_at_any_depth(text):
    # short bodies have their keys counted by a walk of the document, longer ones on its text
    for body in (text, b'{"pad": "' + b"x" * 600 + b'", "v": ' + text + b"}"):
        with pytest.raises(JsonBodyError, match="duplicate key"):
            parse(body)
        status, _ = parse_and_pack(body)  # the decoder process answers the same
        assert status == "json_error"


@pytest.mark.parametrize(
    "text",
    [
        b'{"a": 1, "b": {"a": 2}}',  # the same key in different objects
        b'[{"a": 1}, {"a": 2}]',
        b'{"s": "\\"a\\": 1, \\"a\\": 2", "a": 0}',  # keys inside a string are not keys
        b'{"s": "back\\\\", "t": "\\\\"}',  # escaped backslashes before closing quotes
        b"[1, 2, 3]",
    ],
)
def test_distinct_keys_are_accepted(text):
    for body in (text, b'{"pad": "' + b"x" * 600 + b'", "v": ' + text + b"}"):
        assert parse(body) == orjson.loads(body)
        assert parse_and_pack(body)[0] == "ok"


def test_coo_without_im_is_accepted_and_documented_as_optional(client):
    """The schema states what the server takes: a real coo matrix may leave out ``im``."""
    schema = client.get("/openapi.json").json()["components"]["schemas"]["SparseMatrixInput"]
    assert "im" not in schema["required"] and "re" in schema["required"]
    body = dict(SQUARE)
    body["B"] = {"format": "coo", "shape": [4, 4], "row": [0, 1, 2, 3], "col": [0, 1, 2, 3],
                 "re": [1, 1, 1, 1]}  # fmt: skip
    r = client.post("/v1/assign", json=body)
    assert r.status_code == 200, r.text
    # answers always carry im (the response form keeps it required)
    out = client.get("/openapi.json").json()["components"]["schemas"]["SparseMatrix"]
    assert "im" in out["required"]
