"""The OpenAPI document: committed, generator-friendly, described, with paper examples."""

from __future__ import annotations

import re
from pathlib import Path

from service.export_openapi import main as export_main
from service.export_openapi import render
from service.main import create_app
from service.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = ROOT / "openapi" / "openapi.json"
FASTAPI_OWN = {"HTTPValidationError", "ValidationError"}


def _document():
    return create_app(Settings()).openapi()


def test_committed_document_matches_the_app():
    assert COMMITTED.read_text(encoding="utf-8") == render(_document()), (
        "openapi/openapi.json is stale: run `make openapi`"
    )


def test_export_script_writes_the_same_text(tmp_path):
    out = tmp_path / "openapi.json"
    assert export_main([str(out)]) == 0
    assert out.read_text(encoding="utf-8") == COMMITTED.read_text(encoding="utf-8")
    assert export_main([]) == 2


def test_operation_ids_are_tag_dash_name_and_unique():
    from service.main import ROUTERS

    doc = create_app(Settings()).openapi()
    expected = {
        (route.path, method.lower()): f"{route.tags[0]}-{route.name}"
        for router in ROUTERS
        for route in router.routes
        for method in route.methods
    }
    got = {
        (path, method): op["operationId"]
        for path, item in doc["paths"].items()
        for method, op in item.items()
    }
    assert got == expected
    assert len(set(got.values())) == len(got)
    assert {"assign-assign", "topology-predict", "health-health"} <= set(got.values())


def test_every_post_has_a_request_model_with_paper_examples():
    doc = _document()
    schemas = doc["components"]["schemas"]
    for path, item in doc["paths"].items():
        if "post" not in item:
            continue
        media = item["post"]["requestBody"]["content"]["application/json"]
        name = media["schema"]["$ref"].rsplit("/", 1)[1]
        assert schemas[name].get("examples"), f"{name} has no example"
        assert media.get("examples"), f"{path} has no named examples"
        for example in media["examples"].values():
            assert example["summary"] and example["value"]


def test_every_request_object_has_an_example():
    """Every object schema reachable from a request body carries an example."""
    doc = _document()
    schemas = doc["components"]["schemas"]
    wire_forms = {
        "BinaryArray",
        "BinaryMatrix",
        "BinaryVector",
        "RealBinaryMatrix",
        "ComplexNumber",
        "ComplexNumberInput",
        "ComplexVector",
        "ComplexVectorInput",
        "DenseMatrix",
        "DenseMatrixInput",
        "RealDenseMatrix",
        "SparseMatrix",
        "SparseMatrixInput",
    }  # documented by the conventions, not examples
    seen: set[str] = set()

    def visit(node):
        if isinstance(node, dict):
            ref = node.get("$ref")
            if ref:
                name = ref.rsplit("/", 1)[1]
                if name not in seen:
                    seen.add(name)
                    visit(schemas[name])
            for value in node.values():
                visit(value)
        elif isinstance(node, list):
            for value in node:
                visit(value)

    for item in doc["paths"].values():
        if "post" in item:
            visit(item["post"]["requestBody"])
    missing = [
        name
        for name in sorted(seen)
        if schemas[name].get("type") == "object"
        and name not in wire_forms
        and not schemas[name].get("examples")
    ]
    assert not missing, missing


def test_every_field_has_a_description():
    schemas = _document()["components"]["schemas"]
    missing = [
        f"{name}.{prop}"
        for name, schema in schemas.items()
        if name not in FASTAPI_OWN
        for prop, spec in schema.get("properties", {}).items()
        if not spec.get("description")
    ]
    assert not missing, missing


def test_request_and_response_models_are_separate():
    doc = _document()
    names = set(doc["components"]["schemas"])
    assert not [n for n in names if n.endswith(("-Input", "-Output"))]
    responses = set()
    requests = set()
    for item in doc["paths"].values():
        for op in item.values():
            if "requestBody" in op:
                ref = op["requestBody"]["content"]["application/json"]["schema"]["$ref"]
                requests.add(ref.rsplit("/", 1)[1])
            # the success answer (202 for a submitted job; a job's result is any endpoint's)
            ok = next(r for code, r in op["responses"].items() if code.startswith("2"))
            schema = ok.get("content", {}).get("application/json", {}).get("schema", {})
            if "$ref" in schema:
                responses.add(schema["$ref"].rsplit("/", 1)[1])
    assert not requests & responses
    # complex numbers are explicit {re, im} objects, never pydantic's complex (a string)
    schemas = doc["components"]["schemas"]
    assert schemas["ComplexNumber"]["properties"]["re"]["type"] == "number"
    strings = {
        f"{name}.{prop}"
        for name, schema in schemas.items()
        if name not in FASTAPI_OWN
        for prop, spec in schema.get("properties", {}).items()
        if spec.get("type") == "string" and "enum" not in spec and "const" not in spec
    }
    allowed = {
        "base64",
        "name",
        "description",
        "endpoint",
        "status",
        "version",
        "method",
        "type",
        "title",
        "detail",
        "code",
        "format",
        "dtype",
        "target",
        "objective",
        "topology",
        "graph",
        # jobs: the id, the progress stage and message, the links
        "id",
        "stage",
        "message",
        "self",
        "result",
    }
    assert {s.split(".")[1] for s in strings} <= allowed, strings


def test_problem_responses_are_documented():
    doc = _document()
    op = doc["paths"]["/v1/assign"]["post"]
    content = op["responses"]["422"]["content"]
    assert content["application/problem+json"]["schema"]["$ref"].endswith("/Problem")
    # one application/json schema for both 422 bodies, so that generated clients parse either
    union = doc["components"]["schemas"]["UnprocessableEntity"]
    assert content["application/json"]["schema"]["$ref"].endswith("/UnprocessableEntity")
    assert [s["$ref"].rsplit("/", 1)[1] for s in union["anyOf"]] == [
        "HTTPValidationError",
        "Problem",
    ]
    assert "413" in op["responses"]
    assert "Problem" in doc["components"]["schemas"]


def test_docs_page_works_offline(client):
    page = client.get("/docs")
    assert page.status_code == 200
    assets = re.findall(r"""(?:src|href)=["']([^"']+)["']""", page.text)
    assert assets and not [a for a in assets if a.startswith(("http:", "https:", "//"))]
    scripts = re.findall(r"url:\s*'([^']+)'", page.text)
    assert scripts == ["/openapi.json"]
    for asset in assets:
        r = client.get(asset)
        assert r.status_code == 200 and len(r.content) > 1000, asset
    assert client.get("/redoc").status_code == 200
    assert client.get("/openapi.json").json() == _document()


def _subclasses(cls: type) -> list[type]:
    return [cls] + [c for sub in cls.__subclasses__() for c in _subclasses(sub)]


def test_problem_code_lists_every_code_the_service_answers():
    """The documented ``code`` values cover the designer's error classes and every code
    the service's own sources pass to a problem document (read from the sources, so that a
    new code cannot be left out of the document)."""
    from designer.errors import DesignError

    documented = set(
        re.findall(r"`([a-z_]+)`", _document()["components"]["schemas"]["Problem"]["properties"]
                   ["code"]["description"])
    )  # fmt: skip
    designer_codes = {cls.code for cls in _subclasses(DesignError)}
    service_codes: set[str] = set()
    for path in (ROOT / "service").rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        service_codes |= set(re.findall(r"ServiceError\(\s*\d+,\s*\"([a-z_]+)\"", text))
        service_codes |= set(re.findall(r"problem_response\(\s*\d+,\s*\"([a-z_]+)\"", text))
        service_codes |= set(re.findall(r"\bcode(?:,\s*detail)?\s*=\s*\"([a-z_]+)\"", text))
    assert {"limit_exceeded", "unauthorized", "not_found"} <= service_codes  # the scan works
    answered = designer_codes | service_codes
    assert answered <= documented, answered - documented
