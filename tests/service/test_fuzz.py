"""Property-based API fuzzing (issue 8, item 1): schemathesis against the app's own document.

In-process (ASGI), deterministic (fixed seed, derandomized Hypothesis), a
bounded number of examples per operation; ``make fuzz`` runs the same checks
against a live uvicorn with the coverage phase and many more examples.

Checks on every answer: no 5xx; status code, media type, headers and body as
documented; requests the document calls invalid are refused
(``negative_data_rejection``); every 4xx that is not FastAPI's validation body
is an RFC 9457 problem document; no traceback or path in any answer; an
``X-Request-ID`` on every answer (:mod:`scripts.fuzz_checks`).

Below the fuzz test: one regression test per finding, each on the exact input
that failed, with the message it now gets.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import schemathesis
import scipy.linalg
from fastapi.testclient import TestClient
from schemathesis.specs.openapi.checks import positive_data_acceptance

from scripts.fuzz_checks import CHECKS
from service.examples import EXAMPLES
from service.main import create_app
from service.settings import Settings

from .helpers import as_binary, decode

#: generated requests per operation (valid and invalid ones), besides the document's examples
EXAMPLES_PER_OPERATION = 30
SEED = 8

CONFIG = schemathesis.Config.from_dict(
    {
        "seed": SEED,
        "generation": {
            "max-examples": EXAMPLES_PER_OPERATION,
            "deterministic": True,
            "database": "none",
        },
        # the coverage phase (thousands of cases) runs in `make fuzz`
        "phases": {"coverage": {"enabled": False}, "stateful": {"enabled": False}},
    }
)
# a short convex time limit keeps every generated convex request short
APP = create_app(Settings(convex_time_limit=2.0))
schema = schemathesis.openapi.from_asgi("/openapi.json", APP, config=CONFIG)


@schema.parametrize()
def test_the_api_answers_as_its_document_says(case):
    case.call_and_validate(excluded_checks=[positive_data_acceptance], additional_checks=CHECKS)


# --------------------------------------------------------------------------- findings


@pytest.fixture(scope="module")
def raw() -> TestClient:
    """A client that shows 500s as answers instead of raising."""
    with TestClient(create_app(Settings()), raise_server_exceptions=False) as c:
        yield c


def _example(name: str) -> dict:
    return next(e for e in EXAMPLES if e.name == name).body


def _assert_validation_error(r, field: str, message: str) -> None:
    assert r.status_code == 422, r.text
    errors = r.json()["detail"]
    assert any(field in map(str, e["loc"]) and message in e["msg"] for e in errors), errors


def test_finding_binary_dtype_that_is_not_a_string(raw):
    """Was a 500 (``TypeError: unhashable type``) on every array field."""
    for dtype in ({}, [], ["float64"]):
        bad = {"dtype": dtype, "shape": [], "base64": ""}
        body = {**_example("square"), "eigenvectors": bad}
        _assert_validation_error(
            raw.post("/v1/assign", json=body),
            "eigenvectors",
            "binary dtype must be one of ['complex128', 'float64', 'int64']",
        )


def test_finding_binary_dtype_in_a_body_for_the_decoder_process(make_client):
    """The same input in a body parsed by the decoder process: a 422, and the decoder lives on."""
    c = make_client(process_decode_bytes=1024)
    n = 40
    body = {
        "A": as_binary(np.zeros((n, n)), "float64"),
        "B": as_binary(np.eye(n), "float64"),
        "eigenvalues": as_binary(-1.0 - np.arange(n), "float64"),
        "eigenvectors": {"dtype": {"x": 1}, "shape": [n, n], "base64": ""},
    }
    r = c.post("/v1/assign", json=body)
    _assert_validation_error(r, "eigenvectors", "binary dtype must be one of")
    body["eigenvectors"] = as_binary(np.eye(n) + np.triu(np.ones((n, n)), 1), "float64")
    assert c.post("/v1/assign", json=body).status_code == 200


def test_finding_index_too_large_for_int64(raw):
    """A coo index ≥ 2⁶³ warned (and gave a garbage index) in the cast to int64."""
    eigenvectors = {"format": "coo", "shape": [2, 2], "row": [9.3e18], "col": [0], "re": [1.0]}
    body = {"eigenvalues": [0, -1], "eigenvectors": eigenvectors}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = raw.post("/v1/topology/predict", json=body)
    _assert_validation_error(
        r, "eigenvectors", "eigenvectors.row: index 9.3e+18 is not below 2**63"
    )


def test_finding_complex_array_without_im(raw):
    """``{"re": [...]}`` alone was taken as real although the document requires ``im``."""
    body = _example("pentagon_formation")
    x0 = body["simulate"]["x0"]
    body = {**body, "simulate": {**body["simulate"], "x0": {"re": x0["re"]}}}
    _assert_validation_error(
        raw.post("/v1/formations", json=body), "x0", "a complex array needs 'im' as well as 're'"
    )
    body["simulate"]["x0"] = x0["re"]  # a real vector is a plain list
    assert raw.post("/v1/formations", json=body).status_code == 200


@pytest.mark.parametrize(
    ("endpoint", "field", "value", "message"),
    [
        ("/v1/assign", "project", 0, "Input should be a valid boolean"),
        ("/v1/assign", "project", "true", "Input should be a valid boolean"),
        ("/v1/assign", "block_sizes", [1.0, 1.5, 1.0, 1.0], "Input should be a valid integer"),
        ("/v1/repair", "forbidden", [{"source": 3, "target": False}], "valid integer"),
        ("/v1/repair", "forbidden", [{"source": "3", "target": 1}], "valid integer"),
        ("/v1/formations", "margin", "2", "Input should be a valid number"),
    ],
    ids=[
        "bool-from-int",
        "bool-from-text",
        "int-from-float",
        "int-from-bool",
        "int-from-text",
        "float-from-text",
    ],
)
def test_finding_lax_types(raw, endpoint, field, value, message):
    """Pydantic's lax mode took 0 for false, "3" for 3 and 1.5 for an integer; now strict.

    (2.0 is an integer in JSON Schema, so the document's integers take it: see
    test_integers_written_with_a_fraction_part_are_integers.)
    """
    name = {
        "/v1/assign": "square",
        "/v1/repair": "repair_example2",
        "/v1/formations": "pentagon_formation",
    }[endpoint]
    body = {**_example(name), field: value}
    _assert_validation_error(raw.post(endpoint, json=body), field, message)


def test_integers_written_with_a_fraction_part_are_integers(raw):
    """JSON Schema's integers include 2.0: the document allows it, so the server takes it."""
    body = {**_example("square"), "block_sizes": [1.0, 1, 1, 1]}
    r = raw.post("/v1/assign", json=body)
    assert r.status_code == 200, r.text
    assert r.json()["block_sizes"] == [1, 1, 1, 1]
    body = {**_example("pentagon_formation")}
    body["simulate"] = {**body["simulate"], "samples": 11.0}
    r = raw.post("/v1/formations", json=body)
    assert r.status_code == 200, r.text
    assert len(decode(r.json()["trajectory"]["times"])) == 11


def test_finding_star_trajectory_at_large_times(raw):
    """A star's closed form gave NaN (0·∞) for t ≥ about 710/|λ|: null states in the answer.

    Checked against the limit x(∞) = f (wᵀx₀)/(wᵀf), w the left null vector of
    the returned closed loop, computed here with scipy.
    """
    body = _example("pentagon_formation")
    body = {
        **body,
        "topology": "star",
        "eigenvectors": None,
        "eigenvalues": None,
        "block_sizes": None,
        "simulate": {**body["simulate"], "t_final": 1e6, "samples": 5},
    }
    r = raw.post("/v1/formations", json=body)
    assert r.status_code == 200, r.text
    answer = r.json()
    states = decode(answer["trajectory"]["states"])
    assert np.all(np.isfinite(states))
    M = decode(answer["closed_loop"])
    f, x0 = decode(body["formation"]), decode(body["simulate"]["x0"])
    w = scipy.linalg.null_space(M.T)[:, 0]
    limit = f * (w @ x0) / (w @ f)
    assert np.allclose(states[-1], limit, rtol=1e-9, atol=1e-9)
    assert answer["trajectory"]["target_distance"] < 1e-9


@pytest.mark.parametrize(
    ("method", "path", "status", "code", "detail"),
    [
        ("GET", "/no/such/path", 404, "not_found", "no endpoint at /no/such/path"),
        (
            "DELETE",
            "/v1/assign",
            405,
            "method_not_allowed",
            "DELETE is not allowed on /v1/assign; use POST.",
        ),
        ("POST", "/health", 405, "method_not_allowed", "POST is not allowed on /health; use GET."),
    ],
)
def test_finding_router_errors_are_problem_documents(raw, method, path, status, code, detail):
    """The router's own 404 and 405 were ``{"detail": "Not Found"}`` (not problem+json)."""
    r = raw.request(method, path)
    assert r.status_code == status
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert (problem["status"], problem["code"]) == (status, code)
    assert problem["detail"].startswith(detail)
    if status == 405:
        assert r.headers["allow"] in detail


@pytest.mark.parametrize("endpoint", ["/v1/formations", "/v1/hierarchical"])
def test_finding_subnormal_margin(raw, endpoint):
    """``margin = 5e-324`` gave a null residual: norms divided complex data by a subnormal
    peak (numpy's complex division goes through 1/peak = ∞).  Now a number, and the design
    honestly does not converge (its eigenvalues are 0 to double precision)."""
    if endpoint == "/v1/formations":
        body = {**_example("pentagon_star"), "margin": 5e-324}
    else:
        body = {**_example("hierarchical_decagon"), "margin": 5e-324, "local_margin": 5e-324}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = raw.post(endpoint, json=body)
    assert r.status_code == 200, r.text
    verification = r.json()["verification"]
    assert isinstance(verification["residual"], float)
    assert verification["converges"] is False


def test_safe_norm_of_subnormal_complex_data():
    import math

    from designer._linalg import safe_norm

    z = np.full(4, 1e-320 + 1e-320j)
    assert safe_norm(z) == pytest.approx(math.hypot(*([1e-320] * 8)), rel=1e-3)
    assert safe_norm(np.array([3 + 4j, 0])) == 5.0
    assert safe_norm(np.array([1e200 + 1e200j])) == pytest.approx(math.hypot(1e200, 1e200))


def test_other_http_errors_are_problem_documents_too():
    from starlette.exceptions import HTTPException

    app = create_app(Settings())

    @app.get("/teapot", include_in_schema=False)
    async def teapot() -> None:
        raise HTTPException(418, "short and stout")

    with TestClient(app) as c:
        r = c.get("/teapot")
    assert r.status_code == 418 and r.headers["content-type"] == "application/problem+json"
    assert r.json() == {
        "type": "urn:formation-designer:http_error",
        "title": "HTTP error",
        "status": 418,
        "detail": "short and stout",
        "code": "http_error",
    }
