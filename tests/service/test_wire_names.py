"""Refusals speak the wire's language (issue 18 item 5): field names the request uses, no numpy.

Every worked example is posted with one field broken at a time (derived from
the example itself: a per-agent list one entry short, a number negated, a
matrix with a ragged row, a tag misspelled, …).  Each refusal must

* name fields as the request does: a name the message gives a property to
  ("<name> must …", "<name> is …") is a field of that endpoint's request
  (its document's properties), never a library parameter such as ``f`` or
  ``X0``;
* leak no implementation: no numpy wording, no Python function, no
  ``parent=``-style keyword.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

from service.examples import EXAMPLES
from service.main import create_app
from service.settings import Settings

#: implementation words no answer may contain
LEAKS = re.compile(
    r"numpy|ndarray|np\.|dtype\(|inhomogeneous|setting an array element|array\(|\w+\(\)"
    r"|\b\w+=(?!=)|Traceback|pydantic"
)
#: "<name> must|is|has …": a name the message gives a property to
SUBJECT = re.compile(r"(?:^|[;:.] |\()([A-Za-z_][\w.\[\]]*) (?:must|is|are|has|needs)\b")
#: words that may start such a clause without being a field
ENGLISH = {
    "the",
    "it",
    "this",
    "that",
    "a",
    "an",
    "each",
    "every",
    "one",
    "which",
    "there",
    "design",
    "gain",
    "matrix",
    "vector",
    "loop",
    "team",
    "agent",
    "agents",
    "node",
    "formation",
    "problem",
    "request",
    "body",
    "rows",
    "row",
    "entries",
    "column",
    "columns",
    "value",
    "index",
}


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app(Settings())) as c:
        yield c


@pytest.fixture(scope="module")
def document(client) -> dict[str, Any]:
    return client.get("/openapi.json").json()


def _wire_names(document: dict[str, Any]) -> set[str]:
    """Every property name of every request schema (the wire's field names)."""
    names: set[str] = set()
    for schema in document["components"]["schemas"].values():
        names |= set(schema.get("properties", {}))
    return names


def _broken(value: Any) -> Iterator[tuple[str, Any]]:
    """Ways to break one field, derived from its example value."""
    if isinstance(value, bool):
        yield "flipped", not value
    elif isinstance(value, int | float):
        yield "negative", -abs(value) - 1
    elif isinstance(value, str):
        yield "misspelled", value + "x"
    elif isinstance(value, list) and value:
        yield "one short", value[:-1]
        if isinstance(value[0], list) and len(value[0]) > 1:
            yield "ragged", [value[0][:-1], *value[1:]]
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            yield "zeros", [0 for _ in value]
    elif isinstance(value, dict) and "re" in value and isinstance(value["re"], list):
        short = {k: (v[:-1] if k in ("re", "im") else v) for k, v in value.items()}
        yield "one short", short


def _fields(
    body: dict[str, Any], path: tuple[str, ...] = ()
) -> Iterator[tuple[tuple[str, ...], Any]]:
    for key, value in body.items():
        yield (*path, key), value
        if isinstance(value, dict) and "re" not in value:
            yield from _fields(value, (*path, key))


def _with(body: dict[str, Any], path: tuple[str, ...], value: Any) -> dict[str, Any]:
    out = copy.deepcopy(body)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


CASES = [
    (e.name, e.endpoint, path, how, _with(e.body, path, broken))
    for e in EXAMPLES
    for path, value in _fields(e.body)
    for how, broken in _broken(value)
]


def _messages(data: dict[str, Any]) -> list[str]:
    detail = data.get("detail")
    if isinstance(detail, list):
        return [str(d.get("msg", "")) for d in detail]
    return [str(detail)]


@pytest.mark.parametrize(
    ("endpoint", "body"),
    [(c[1], c[4]) for c in CASES],
    ids=[f"{c[0]}:{'.'.join(c[2])}:{c[3]}" for c in CASES],
)
def test_a_broken_example_is_refused_in_wire_names(client, document, endpoint, body):
    r = client.post(endpoint, json=body)
    if r.status_code < 400:
        return  # still a valid request (e.g. a negated option that is allowed)
    assert r.status_code in (413, 422), r.text
    names = _wire_names(document)
    for message in _messages(r.json()):
        assert not LEAKS.search(message), message
        for subject in SUBJECT.findall(message):
            head = re.split(r"[.\[]", subject)[0]
            assert head in names or head.lower() in ENGLISH, (subject, message)
