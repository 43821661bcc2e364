"""The endpoint table is the one list of POST endpoints: routes, document and clients follow it.

A row without a designer call or response builder of its own gets the defaults,
:func:`service.calls.direct` and :func:`service.responses.model_builder`, tested here on
requests made for the purpose.
"""

from __future__ import annotations

import typing

import numpy as np
import pytest

import designer
from formation_client import _table as client_table
from formation_client.cli import ENDPOINT_NAMES
from service import calls, responses
from service.endpoints import ENDPOINTS, REPLAYABLE, SimulateRequest, endpoint
from service.errors import ServiceError
from service.main import create_app
from service.schemas.common import (
    AgentsInput,
    BlockSizes,
    EncodingField,
    Matrix,
    RequestModel,
    ResponseModel,
    TolField,
    Vector,
)
from service.settings import Settings


def _document():
    return create_app(Settings()).openapi()


def test_every_post_route_is_a_row_of_the_table_in_its_order():
    posts = [path for path, item in _document()["paths"].items() if "post" in item]
    # then /v1/jobs, which takes a request of any row
    assert posts == [e.path for e in ENDPOINTS] + ["/v1/jobs"]


def test_each_row_documents_its_models_operation_id_and_examples():
    doc = _document()
    for e in ENDPOINTS:
        op = doc["paths"][e.path]["post"]
        assert op["operationId"] == f"{e.tag}-{e.name}"
        assert op["summary"] == e.summary and op["description"] == e.description
        media = op["requestBody"]["content"]["application/json"]
        assert media["schema"]["$ref"].endswith("/" + e.request.__name__)
        assert set(media["examples"]) == {x.name for x in e.examples}
        assert e.examples, f"{e.path} has no worked example"
        ok = op["responses"]["200"]["content"]["application/json"]["schema"]["$ref"]
        assert ok.endswith("/" + e.response.__name__)


def test_simulate_replays_exactly_the_replayable_rows():
    annotation = SimulateRequest.model_fields["design"].annotation
    # DesignRequestRef | None: the design, or a design_id instead
    (field,) = [a for a in typing.get_args(annotation) if a is not type(None)]
    union = typing.get_args(field)[0] if typing.get_origin(field) is typing.Annotated else field
    members = typing.get_args(union)
    paths = tuple(typing.get_args(m.model_fields["endpoint"].annotation)[0] for m in members)
    assert paths == REPLAYABLE
    schemas = _document()["components"]["schemas"]
    design = schemas["SimulateRequest"]["properties"]["design"]
    (ref,) = [d for d in design.get("anyOf", [design]) if "discriminator" in d]
    assert tuple(ref["discriminator"]["mapping"]) == tuple(sorted(REPLAYABLE))
    for path, member in ref["discriminator"]["mapping"].items():
        body = schemas[member.rsplit("/", 1)[1]]["properties"]["body"]["$ref"]
        assert body.endswith("/" + endpoint(path).request.__name__), path
    for path in REPLAYABLE:
        fields = endpoint(path).request.model_fields
        assert {"simulate", "render", "encoding", "output"} <= set(fields), path
        assert callable(getattr(endpoint(path).request, "closed_loop_size", None)), path


def test_the_clients_know_every_endpoint():
    # formation_client._table is generated from the table (make clients; drift-tested)
    paths = [e.path for e in ENDPOINTS]
    assert list(client_table.PARSERS) == paths
    assert list(ENDPOINT_NAMES.values()) == paths
    assert list(ENDPOINT_NAMES) == [e.cli for e in ENDPOINTS]
    assert list(client_table.BUILDERS) == [e.function for e in ENDPOINTS]


# --------------------------------------------------------------------------- the defaults


class _Conditions(RequestModel):
    """A request whose fields are designer.check_conditions' parameters."""

    A: Matrix
    B: Matrix
    eigenvalues: Vector
    eigenvectors: Matrix
    block_sizes: BlockSizes | None = None
    tol: TolField = 1e-9
    encoding: EncodingField = "json"

    def closed_loop_size(self) -> int:
        return int(self.A.shape[0])


class _Controllable(RequestModel):
    """``agents`` for designer.is_controllable's (A, B)."""

    agents: AgentsInput
    tol: float = 1e-10

    def closed_loop_size(self) -> int:
        return self.agents.n


# Example 3 of the paper: an eigenvalue equal to a₁ violates condition (ii)
EX3 = {
    "A": [[-1.0, 0.0, 0.0], [2.0, -2.0, 0.0], [0.0, 1.0, -3.0]],
    "B": [[1.0], [0.0], [0.0]],
    "eigenvalues": [-1.0, -4.0, -5.0],
    "eigenvectors": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
}


def _arrays(body):
    return {k: np.asarray(v) for k, v in body.items()}


def test_a_direct_call_passes_the_request_fields_to_its_designer_function():
    call = calls.direct("check_conditions", _Conditions)
    got = call(_Conditions.model_validate({**EX3, "tol": 1e-8}), Settings())
    want = designer.check_conditions(**_arrays(EX3), tol=1e-8)
    assert got == want and got.failing == want.failing and not got.holds


class _Formation(RequestModel):
    """``agents`` and ``formation`` for designer.formation's own."""

    agents: AgentsInput
    formation: Vector
    topology: str = "star"

    def closed_loop_size(self) -> int:
        return self.agents.n


def test_a_direct_call_gives_agents_to_the_functions_agents():
    call = calls.direct("formation", _Formation)
    a, b, f = [0.0, 0.5, -1.0, 2.0], [1.0, 2.0, -1.0, 0.5], [1, 1j, -1, -1j]
    body = {
        "agents": {"kind": "diagonal", "a": a, "b": b},
        "formation": {"re": [1, 0, -1, 0], "im": [0, 1, 0, -1]},
    }
    for topology in ("star", "line"):
        got = call(_Formation.model_validate({**body, "topology": topology}), Settings())
        want = designer.formation((np.array(a), np.array(b)), np.array(f), topology=topology)
        np.testing.assert_array_equal(got.closed_loop.toarray(), want.closed_loop.toarray())
        assert got.verification.converges


def test_a_direct_call_gives_agents_as_the_functions_first_two_parameters():
    call = calls.direct("is_controllable", _Controllable)
    A = np.diag([-1.0, -2.0, -3.0])
    for b in ([1.0, 1.0, 0.0], [1.0, 1.0, 1.0]):
        B = np.array(b)[:, None]
        body = {"agents": {"kind": "matrix", "A": A.tolist(), "B": B.tolist()}}
        got = call(_Controllable.model_validate(body), Settings())
        assert got == designer.is_controllable(A, B) == all(b)


def test_a_direct_call_checks_the_dense_limit_first():
    call = calls.direct("check_conditions", _Conditions)
    with pytest.raises(ServiceError) as err:
        call(_Conditions.model_validate(EX3), Settings(max_dense_agents=2))
    assert err.value.code == "limit_exceeded"


def test_the_table_refuses_a_request_that_its_function_cannot_take():
    class Missing(RequestModel):  # no eigenvectors
        A: Matrix
        B: Matrix
        eigenvalues: Vector

        def closed_loop_size(self) -> int:
            return 0

    class Extra(_Conditions):
        margin: float = 1.0

    class Unsized(RequestModel):
        A: Matrix
        B: Matrix
        eigenvalues: Vector
        eigenvectors: Matrix

    with pytest.raises(TypeError, match=r"without a field \['eigenvectors'\]"):
        calls.direct("check_conditions", Missing)
    with pytest.raises(TypeError, match=r"without a parameter \['margin'\]"):
        calls.direct("check_conditions", Extra)
    with pytest.raises(TypeError, match="closed_loop_size"):
        calls.direct("check_conditions", Unsized)
    with pytest.raises(TypeError, match="not a designer function"):
        calls.direct("no_such_function", _Conditions)


def test_the_default_builder_reads_the_response_models_fields_off_the_result():
    class Check(ResponseModel):
        condition: str
        holds: bool
        failing_columns: list[int]

    class Answer(ResponseModel):
        holds: bool
        failing: list[str]
        condition_ii: Check
        conditions: list[Check]

    report = designer.check_conditions(**_arrays(EX3))
    body = responses.model_builder(Answer)(report, _Conditions.model_validate(EX3), Settings())
    checks = [
        {"condition": c.condition, "holds": c.holds, "failing_columns": list(c.failing_columns)}
        for c in report.conditions
    ]
    assert body == {
        "holds": False,
        "failing": ["ii", "iii"],
        "condition_ii": checks[1],
        "conditions": checks,
    }
    Answer.model_validate(body)
