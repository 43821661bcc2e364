"""The endpoint table is the one list of POST endpoints: routes, document and clients follow it."""

from __future__ import annotations

import typing

from formation_client import _table as client_table
from formation_client.cli import ENDPOINT_NAMES
from service.endpoints import ENDPOINTS, REPLAYABLE, SimulateRequest, endpoint
from service.main import create_app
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
