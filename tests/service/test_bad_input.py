"""A catalogue of bad requests: every one is a 4xx with a message that says what was wrong.

Never a 500 for bad input.  Schema and wire violations keep FastAPI's 422
body ``{"detail": [...]}``; well-formed requests that cannot be designed get
422 ``application/problem+json`` with a ``code``.
"""

from __future__ import annotations

import copy
import re

import numpy as np
import pytest

from service.errors import wire_words
from service.examples import EXAMPLES

from .helpers import as_binary, as_wire

SQUARE = next(e for e in EXAMPLES if e.name == "square").body
REPAIR = next(e for e in EXAMPLES if e.name == "repair_example2").body
PREDICT = next(e for e in EXAMPLES if e.name == "predict_square").body


def _with(base, **changes):
    body = copy.deepcopy(base)
    for key, value in changes.items():
        if value is ...:
            body.pop(key)
        else:
            body[key] = value
    return body


# (id, endpoint, body (dict) or raw bytes, status, kind, words that must appear)
# kind "schema": FastAPI's validation body; "problem": problem+json with that code
CATALOGUE = [
    (
        "nan-as-string",
        "/v1/assign",
        _with(SQUARE, eigenvalues=["NaN", -1, -2, -3]),
        422,
        "schema",
        ["eigenvalues", "strings"],
    ),
    (
        "infinity-literal",
        "/v1/assign",
        b'{"A": [[Infinity]], "B": [[1]], "eigenvalues": [0], "eigenvectors": [[1]]}',
        422,
        "schema",
        ["JSON"],
    ),
    (
        "overflowing-number",
        "/v1/assign",
        b'{"A": [[1e400]], "B": [[1]], "eigenvalues": [0], "eigenvectors": [[1]]}',
        422,
        "schema",
        ["JSON"],
    ),
    ("malformed-json", "/v1/assign", b'{"A": [[0]], ', 422, "schema", ["JSON"]),
    ("deeply-nested-json", "/v1/assign", b"[" * 5000 + b"]" * 5000, 422, "schema", ["JSON"]),
    ("not-an-object", "/v1/assign", [1, 2, 3], 422, "schema", ["dictionary"]),
    ("empty-body", "/v1/assign", b"", 422, "schema", ["required"]),
    (
        "ragged-rows",
        "/v1/assign",
        _with(SQUARE, A=[[0, 0, 0, 0], [0, 0], [0, 0, 0, 0], [0]]),
        422,
        "schema",
        ["A", "rectangular"],
    ),
    (
        "re-im-shapes-differ",
        "/v1/assign",
        _with(SQUARE, eigenvalues={"re": [0, -1, -2, -3], "im": [0, 0]}),
        422,
        "schema",
        ["eigenvalues", "shape"],
    ),
    ("empty-array", "/v1/assign", _with(SQUARE, eigenvalues=[]), 422, "schema", ["empty"]),
    ("empty-matrix", "/v1/assign", _with(SQUARE, A=[[]]), 422, "schema", ["A", "empty"]),
    (
        "null-entry",
        "/v1/assign",
        _with(SQUARE, eigenvalues=[0, None, -2, -3]),
        422,
        "schema",
        ["eigenvalues", "null"],
    ),
    (
        "all-boolean-entries",
        "/v1/assign",
        _with(SQUARE, eigenvalues=[True, False, True, False]),
        422,
        "schema",
        ["booleans"],
    ),
    (
        # numpy would read true as 1 next to numbers: λ = 1 assigned (review finding S3-2)
        "boolean-among-integers",
        "/v1/assign",
        _with(SQUARE, eigenvalues=[0, True, -2, -3]),
        422,
        "schema",
        ["eigenvalues", "boolean entry"],
    ),
    (
        "boolean-among-floats",
        "/v1/assign",
        _with(SQUARE, eigenvalues=[0.0, -1.5, False, -3.0]),
        422,
        "schema",
        ["eigenvalues", "boolean entry"],
    ),
    (
        "boolean-in-a-matrix-row",
        "/v1/assign",
        _with(SQUARE, A=[[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, False, 0], [0, 0, 0, 0]]),
        422,
        "schema",
        ["A", "boolean entry"],
    ),
    (
        "boolean-in-re-im",
        "/v1/assign",
        _with(SQUARE, eigenvalues={"re": [0, -1, -2, -3], "im": [0, 0, True, 0]}),
        422,
        "schema",
        ["eigenvalues.im", "boolean entry"],
    ),
    (
        "boolean-in-coo-values",
        "/v1/assign",
        _with(SQUARE, B={"format": "coo", "shape": [4, 4], "row": [0], "col": [0], "re": [True]}),
        422,
        "schema",
        ["B.re", "boolean"],
    ),
    (
        "coo-shape-huge",
        "/v1/assign",
        _with(SQUARE, A={"format": "coo", "shape": [10**8, 4], "row": [], "col": [], "re": []}),
        422,
        "schema",
        ["A: coo shape [100000000, 4]", "dense limit"],
    ),
    (
        "coo-shape-beyond-memory",
        "/v1/assign",
        _with(SQUARE, A={"format": "coo", "shape": [10**12, 4], "row": [], "col": [], "re": []}),
        422,
        "schema",
        ["dense limit"],
    ),
    (
        "coo-shape-beyond-int64",
        "/v1/assign",
        _with(SQUARE, A={"format": "coo", "shape": [2**63, 4], "row": [], "col": [], "re": []}),
        422,
        "schema",
        ["9.22e+18", "dense limit"],
    ),
    (
        "coo-more-entries-than-cells",
        "/v1/assign",
        _with(
            SQUARE, B={"format": "coo", "shape": [1, 1], "row": [0, 0], "col": [0, 0], "re": [1, 1]}
        ),
        422,
        "schema",
        ["2 coo entries", "1 cells"],
    ),
    ("three-dimensional", "/v1/assign", _with(SQUARE, A=[[[0]]]), 422, "schema", ["matrix"]),
    ("missing-field", "/v1/assign", _with(SQUARE, eigenvectors=...), 422, "schema", ["required"]),
    (
        "unknown-field-typo",
        "/v1/assign",
        _with(SQUARE, eigenvalue=[0, -1, -2, -3]),
        422,
        "schema",
        ["not permitted"],
    ),
    ("tolerance-out-of-range", "/v1/assign", _with(SQUARE, tol=2), 422, "schema", ["less"]),
    (
        "bad-encoding-option",
        "/v1/assign",
        _with(SQUARE, encoding="xml"),
        422,
        "schema",
        ["json", "base64"],
    ),
    (
        "bad-base64",
        "/v1/assign",
        _with(SQUARE, eigenvalues={"dtype": "float64", "shape": [4], "base64": "!" * 44}),
        422,
        "schema",
        ["base64"],
    ),
    (
        "binary-length-mismatch",
        "/v1/assign",
        _with(SQUARE, eigenvalues=as_binary(np.zeros(3), "float64") | {"shape": [4]}),
        422,
        "schema",
        ["bytes"],
    ),
    (
        "binary-unknown-dtype",
        "/v1/assign",
        _with(SQUARE, eigenvalues=as_binary(np.zeros(4), "float64") | {"dtype": "float16"}),
        422,
        "schema",
        ["dtype"],
    ),
    (
        "binary-negative-shape",
        "/v1/assign",
        _with(SQUARE, eigenvalues=as_binary(np.zeros(4), "float64") | {"shape": [-4]}),
        422,
        "schema",
        ["non-negative"],
    ),
    (
        "binary-nan",
        "/v1/assign",
        _with(SQUARE, eigenvalues=as_binary(np.array([0, np.nan, 1, 2]), "float64")),
        422,
        "schema",
        ["non-finite"],
    ),
    (
        "coo-index-out-of-range",
        "/v1/assign",
        _with(
            SQUARE, B={"format": "coo", "shape": [4, 4], "row": [0, 9], "col": [0, 1], "re": [1, 1]}
        ),
        422,
        "schema",
        ["out of range"],
    ),
    (
        "coo-lengths-differ",
        "/v1/assign",
        _with(
            SQUARE, B={"format": "coo", "shape": [4, 4], "row": [0, 1], "col": [0], "re": [1, 1]}
        ),
        422,
        "schema",
        ["equal length"],
    ),
    (
        "unknown-matrix-format",
        "/v1/assign",
        _with(SQUARE, B={"format": "csr", "re": [[1]]}),
        422,
        "schema",
        ["format"],
    ),
    (
        "non-square-A",
        "/v1/assign",
        _with(SQUARE, A=np.zeros((4, 3)).tolist()),
        422,
        "invalid_input",
        ["square"],
    ),
    (
        "eigenvector-shape",
        "/v1/assign",
        _with(SQUARE, eigenvectors=np.eye(3).tolist()),
        422,
        "invalid_input",
        ["n×n"],
    ),
    (
        "eigenvalue-count",
        "/v1/assign",
        _with(SQUARE, eigenvalues=[0, -1, -2]),
        422,
        "invalid_input",
        ["4 entries"],
    ),
    (
        "block-sizes-wrong-sum",
        "/v1/assign",
        _with(SQUARE, block_sizes=[1, 2]),
        422,
        "invalid_input",
        ["sum"],
    ),
    (
        "block-sizes-negative",
        "/v1/assign",
        _with(SQUARE, block_sizes=[5, -1]),
        422,
        "schema",  # the document says it (minimum 1)
        ["block_sizes", "greater than or equal to 1"],
    ),
    (
        "block-unequal-eigenvalues",
        "/v1/assign",
        _with(SQUARE, block_sizes=[1, 3]),
        422,
        "invalid_input",
        ["block"],
    ),
    (
        "zero-b",
        "/v1/assign",
        _with(SQUARE, B=np.diag([1.0, 0, 1, 1]).tolist()),
        422,
        "invalid_input",
        ["Ker B"],
    ),
    (
        "singular-eigenvectors",
        "/v1/assign",
        _with(SQUARE, eigenvectors=np.ones((4, 4)).tolist()),
        422,
        "ill_conditioned",
        ["singular"],
    ),
    (
        "not-achievable",
        "/v1/assign",
        {
            "A": np.diag([-1.0, -2, -3]).tolist(),
            "B": [[1], [0], [0]],
            "eigenvalues": [-4, -5, -6],
            "eigenvectors": (np.eye(3) + 0.1).tolist(),
        },
        422,
        "not_achievable",
        ["not achievable"],
    ),
    (
        "agents-both-forms",
        "/v1/repair",
        _with(REPAIR, agents={"a": [0] * 5, "b": [1] * 5, "A": np.eye(5).tolist()}),
        422,
        "schema",
        ["not permitted"],
    ),
    ("agents-half-given", "/v1/repair", _with(REPAIR, agents={"a": [0] * 5}), 422, "schema", ["b"]),
    (
        "repair-zero-b",
        "/v1/repair",
        _with(REPAIR, agents={"a": [0] * 5, "b": [1, 0, 1, 1, 1]}),
        422,
        "invalid_input",
        ["zero"],
    ),
    (
        "gain-wrong-shape",
        "/v1/repair",
        _with(REPAIR, gain=np.zeros((4, 5)).tolist()),
        422,
        "invalid_input",
        ["gain", "shape"],
    ),
    (
        "forbidden-out-of-range",
        "/v1/repair",
        _with(REPAIR, forbidden=[{"source": 7, "target": 1}]),
        422,
        "invalid_input",
        ["out of range"],
    ),
    (
        "forbidden-negative",
        "/v1/repair",
        _with(REPAIR, forbidden=[{"source": -1, "target": 1}]),
        422,
        "schema",
        ["greater than or equal"],
    ),
    ("forbidden-empty", "/v1/repair", _with(REPAIR, forbidden=[]), 422, "schema", ["at least"]),
    (
        "unknown-repair-method",
        "/v1/repair",
        _with(REPAIR, method="magic"),
        422,
        "schema",
        ["pseudoinverse"],
    ),
    (
        "predict-singular",
        "/v1/topology/predict",
        _with(PREDICT, eigenvectors=as_wire(np.ones((4, 4)))),
        422,
        "ill_conditioned",
        ["cond"],
    ),
]


@pytest.mark.parametrize(
    ("endpoint", "body", "status", "kind", "words"),
    [c[1:] for c in CATALOGUE],
    ids=[c[0] for c in CATALOGUE],
)
def test_bad_input_is_a_useful_4xx(client, endpoint, body, status, kind, words):
    if isinstance(body, bytes):
        r = client.post(endpoint, content=body, headers={"content-type": "application/json"})
    else:
        r = client.post(endpoint, json=body)
    assert r.status_code == status, r.text
    data = r.json()
    if kind == "schema":
        assert r.headers["content-type"] == "application/json"
        message = " ".join(f"{d['loc']} {d['msg']} {d.get('ctx', '')}" for d in data["detail"])
    else:
        assert r.headers["content-type"] == "application/problem+json"
        assert data["code"] == kind
        assert data["status"] == status
        assert data["type"] == f"urn:formation-designer:{kind}"
        assert data["title"]
        message = data["detail"]
    for word in words:
        assert word.lower() in message.lower(), message


def test_problem_names_the_failing_columns(client):
    body = next(c for c in CATALOGUE if c[0] == "not-achievable")[2]
    data = client.post("/v1/assign", json=body).json()
    assert data["columns"] == [0, 1, 2]
    assert len(data["residuals"]) == 3 and min(data["residuals"]) > 1e-9


def test_ill_conditioned_problem_carries_the_condition(client):
    body = _with(SQUARE, eigenvectors=np.ones((4, 4)).tolist())
    data = client.post("/v1/assign", json=body).json()
    assert "condition" in data  # infinite for a singular V: null in JSON


def test_agent_count_over_the_dense_limit(make_client):
    c = make_client(max_dense_agents=3)
    r = c.post("/v1/assign", json=SQUARE)
    assert r.status_code == 422
    data = r.json()
    assert data["code"] == "limit_exceeded"
    assert data["agents"] == 4 and data["limit"] == 3
    assert "FORMATION_MAX_DENSE_AGENTS" in data["detail"]


def test_coo_input_over_the_dense_limit(make_client):
    c = make_client(max_dense_agents=3)
    body = _with(
        SQUARE, B={"format": "coo", "shape": [10, 10], "row": [0], "col": [0], "re": [1.0]}
    )
    r = c.post("/v1/assign", json=body)
    assert r.status_code == 422
    assert "dense limit" in r.text


def test_body_over_the_size_limit_is_413_before_reading(make_client):
    c = make_client(max_body_bytes=2048)
    r = c.post("/v1/assign", json=_with(SQUARE, A=np.zeros((40, 40)).tolist()))
    assert r.status_code == 413
    assert r.headers["content-type"] == "application/problem+json"
    data = r.json()
    assert data["code"] == "body_too_large" and data["limit"] == 2048
    assert "base64" in data["detail"]


def test_chunked_body_over_the_size_limit_is_413(make_client):
    c = make_client(max_body_bytes=2048)

    def chunks():
        yield b'{"A": ['
        for _ in range(200):
            yield b"[0, 0, 0, 0],"
        yield b"[0, 0, 0, 0]]}"

    r = c.post("/v1/assign", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert r.json()["code"] == "body_too_large"


def test_dense_output_of_a_large_sparse_answer_is_refused():
    import scipy.sparse as sp

    from service import wire

    with pytest.raises(wire.WireError, match="dense limit") as info:
        wire.encode_matrix(sp.eye_array(10, format="csr"), output="dense", max_dense=5)
    assert info.value.code == "limit_exceeded"


def test_solver_status_does_not_overwrite_the_problem_status(client, monkeypatch):
    """A designer detail named like a problem member (the solver's status) is kept aside."""
    import designer
    from service import calls

    def stopped(*args, **kwargs):
        raise designer.SolverError("the solver stopped at its time limit", status="user_limit")

    monkeypatch.setattr(calls.designer, "design_topology", stopped)
    body = next(e for e in EXAMPLES if e.name == "design_consensus").body
    r = client.post("/v1/topology/design", json=body)
    assert r.status_code == 422
    data = r.json()
    assert data["status"] == 422 and data["code"] == "solver_failed"
    assert data["solver_status"] == "user_limit"
    assert "time limit" in data["detail"]


@pytest.mark.parametrize(
    ("endpoint", "example", "change"),
    [
        ("/v1/formations/rigid", "rigid_pentagon", {"size": 1e300}),
        ("/v1/formations/circular", "target_encircling", {"rate": -1e9}),
        ("/v1/topology/design", "design_consensus", {"alpha": 1e300}),
        ("/v1/repair", "repair_example2", {"gain": [[1e300] * 5] * 5}),
    ],
    ids=["size", "rate", "alpha", "gain-entries"],
)
def test_absurd_magnitudes_are_refused(client, endpoint, example, change):
    body = {**next(e for e in EXAMPLES if e.name == example).body, **change}
    r = client.post(endpoint, json=body)
    assert r.status_code == 422, r.text
    assert "than or equal" in r.text or "rescale" in r.text


def _resolves(document, path):
    """Whether ``path`` leads through ``document`` (keys of objects, indices of lists)."""
    for segment in path:
        if isinstance(document, dict) and isinstance(segment, str) and segment in document:
            document = document[segment]
        elif isinstance(document, list) and isinstance(segment, int) and segment < len(document):
            document = document[segment]
        else:
            return False
    return True


STAR = next(e for e in EXAMPLES if e.name == "pentagon_star").body
# errors raised inside a union member (the agents' forms, the matrices' forms):
# pydantic names the member it tried, which is not in the body
UNION_MEMBER_ERRORS = [
    ("/v1/formations", _with(STAR, agents={"a": [1.0, 2.0], "b": [1.0]}, formation=[1, 2])),
    ("/v1/formations", _with(STAR, agents={"kind": "diagonal", "a": [1.0, 2.0], "b": [1.0]},
                             formation=[1, 2])),
    ("/v1/formations", _with(STAR, agents={"a": [1.0, 2.0]}, formation=[1, 2])),
    ("/v1/assign", _with(SQUARE, eigenvectors={"re": [[1, 0], [0, 1]], "im": [[0, 0]]})),
    ("/v1/assign", _with(SQUARE, B={"format": "coo", "shape": [4, 4], "row": [0], "col": [0]})),
]  # fmt: skip


@pytest.mark.parametrize(
    ("endpoint", "body"),
    [c[1:3] for c in CATALOGUE if c[4] == "schema" and isinstance(c[2], dict)]
    + UNION_MEMBER_ERRORS,
)
def test_error_locations_are_paths_through_the_body(client, endpoint, body):
    """A ``loc`` names only what the client sent: a missing member by its key, nothing else
    that is not in the body (issue 18: ``["body", "agents", "diagonal", …]`` named a union
    member)."""
    r = client.post(endpoint, json=body)
    assert r.status_code == 422, r.text
    for error in r.json()["detail"]:
        assert error["loc"][0] == "body", error
        path = error["loc"][1:]
        if error["type"] == "missing":
            assert _resolves(body, path[:-1]) and not _resolves(body, path), error
        else:
            assert _resolves(body, path), error


def test_wire_words_names_the_request_fields_and_endpoints():
    served = {"formation": "/v1/formations"}
    say = wire_words(
        "topology='tree' needs parent= (−1 for the root); designer.spanning_tree builds one; "
        "f must be nonzero; see designer.formation or designer.team.Team; pass f=, or "
        "project=True, or f=None.",
        "/v1/formations",
        served,
    )
    assert say == (
        '"topology": "tree" needs parent (−1 for the root); the Python library\'s '
        "designer.spanning_tree builds one; formation must be nonzero; see POST /v1/formations "
        'or the Python library\'s designer.team.Team; pass formation, or "project": true, or '
        '"formation": null.'
    )


#: a library function named without saying it is the library's
BARE_FUNCTION = re.compile(r"(?<!library's )designer\.")


@pytest.mark.parametrize(
    ("endpoint", "body", "absent"),
    [
        ("/v1/formations", _with(STAR, topology="tree"), ["parent=", BARE_FUNCTION]),
        ("/v1/formations", _with(STAR, topology="custom"), ["eigenvalues=", "eigenvectors="]),
        ("/v1/formations", _with(STAR, topology="cycle", eigenvalues=[-1, -2, -3, -4]),
         ["margin="]),
    ],
)  # fmt: skip
def test_problem_details_use_the_wire_names(client, endpoint, body, absent):
    """Issue 18: a wire client reads ``parent``, not the library's keyword ``parent=``."""
    r = client.post(endpoint, json=body)
    assert r.status_code == 422 and r.headers["content-type"] == "application/problem+json"
    detail = r.json()["detail"]
    for word in absent:
        found = word.search(detail) if isinstance(word, re.Pattern) else word in detail
        assert not found, detail
    assert detail.endswith("."), detail
