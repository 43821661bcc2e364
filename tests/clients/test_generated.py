"""The generated clients: no drift from ``openapi/openapi.json``, and they work on a live server.

* The hand-written client's table (``clients/formation_client/_table.py``): regenerated
  from the service's endpoint table and compared with the committed copy.

* Python (``clients/generated/python``, openapi-python-client): regenerated into
  a temporary folder and compared file by file with the committed copy; the
  committed package is imported from its folder (nothing installed) and every
  operation it generated is called against uvicorn on a loopback port, each
  POST operation with every paper example the service lists for its endpoint.
* TypeScript (``clients/generated/typescript``, openapi-typescript + openapi-fetch):
  regenerated and compared, type-checked with ``tsc`` (which checks the Node
  script against the generated types), and the Node script posts the paper's
  square formation to the live server and checks the gain.  These need ``node``
  and the packages ``make test`` installs with ``npm ci``; without them they
  skip and say why.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import json
import pkgutil
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests import paper_data as paper

ROOT = Path(__file__).resolve().parents[2]
PRINTED = 5e-5


def _load_generator():
    spec = importlib.util.spec_from_file_location("clients_generate", ROOT / "clients/generate.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


gen = _load_generator()


# --------------------------------------------------------------------------- the table


def test_the_client_table_matches_the_endpoint_table():
    committed = gen.TABLE.read_text(encoding="utf-8")
    assert committed == gen.table_source(), "formation_client/_table.py is stale: make clients"


def test_the_table_generator_names_a_missing_builder():
    with pytest.raises(gen.GenerationError, match="write one builder"):
        gen._builder("no_such_method", gen._builder_modules())


# --------------------------------------------------------------------------- Python


def test_generated_python_client_matches_the_openapi_document(tmp_path):
    fresh = gen.generate_python(tmp_path / gen.PY_PACKAGE)
    stale = gen.differences(gen.PY_DIR / gen.PY_PACKAGE, fresh)
    assert not stale, f"clients/generated/python is stale ({stale[:10]}): run `make clients`"


@pytest.fixture(scope="module")
def generated():
    """The committed generated package, imported from its folder (nothing installed)."""
    sys.path.insert(0, str(gen.PY_DIR))
    try:
        package = importlib.import_module(gen.PY_PACKAGE)
        assert Path(package.__file__).is_relative_to(gen.PY_DIR)
        yield package
    finally:
        sys.path.remove(str(gen.PY_DIR))
        for name in [m for m in sys.modules if m.split(".")[0] == gen.PY_PACKAGE]:
            del sys.modules[name]


def _operations(package) -> dict[str, Any]:
    """Every generated operation module: ``{"assign_assign": module, ...}``."""
    api = importlib.import_module(f"{package.__name__}.api")
    found = {}
    for tag in pkgutil.iter_modules(api.__path__):
        tag_pkg = importlib.import_module(f"{api.__name__}.{tag.name}")
        for op in pkgutil.iter_modules(tag_pkg.__path__):
            found[op.name] = importlib.import_module(f"{tag_pkg.__name__}.{op.name}")
    return found


class _AnyBody:
    def to_dict(self) -> dict[str, Any]:
        return {}


def _route(module) -> tuple[str, str, type | None]:
    """(method, path template, request body model) of a generated operation."""
    params = inspect.signature(module._get_kwargs).parameters
    body_model = None
    if "body" in params:
        annotation = inspect.signature(module.sync_detailed).parameters["body"].annotation
        body_model = getattr(module, annotation) if isinstance(annotation, str) else annotation
        kwargs = module._get_kwargs(body=_AnyBody())
        return kwargs["method"].upper(), kwargs["url"], body_model
    kwargs = module._get_kwargs(**{p: f"__{p}__" for p in params})
    path = kwargs["url"]
    for p in params:
        path = path.replace(f"__{p}__", "{" + p + "}")
    return kwargs["method"].upper(), path, None


def _complex(m: dict[str, Any]) -> np.ndarray:
    """A dense wire matrix ({format: dense, re, im}) decoded here, independently."""
    assert m.get("format") == "dense", m.keys()
    return np.asarray(m["re"], float) + 1j * np.asarray(m["im"], float)


def check_answer(name: str, answer: dict[str, Any]) -> None:
    """Paper numbers where the paper prints them; the server's verification otherwise."""
    if "verification" in answer and "kernel_bound_ratio" in answer["verification"]:
        # an affine formation: its kernel within the rounding bound, converging
        assert answer["verification"]["kernel_bound_ratio"] <= 1, name
        assert answer["verification"]["converges"] is True, name
        # and its real matrices read back as numbers: barycentric weights, one row per
        # agent, d + 1 per row, each follower's row summing to 1 (a leader's row: −1 anchors)
        assert answer["weights"]["format"] == "dense", (name, answer["weights"])
        weights = np.asarray(answer["weights"]["re"], float)
        anchors = np.asarray(answer["anchors"], int)
        assert weights.shape == anchors.shape == (len(answer["order"]), answer["dimension"] + 1)
        followers = np.setdiff1d(np.arange(len(anchors)), answer["leaders"])
        assert np.all(anchors[answer["leaders"]] == -1) and np.all(anchors[followers] >= 0)
        np.testing.assert_allclose(weights[followers].sum(axis=1), 1.0, atol=1e-9, err_msg=name)
    elif "verification" in answer:
        assert answer["verification"]["residual"] < 1e-8, name
    if name == "square":
        F = _complex(answer["gain"])
        np.testing.assert_allclose(F.real, paper.SQUARE_CLOSED_LOOP.real, atol=PRINTED)
        np.testing.assert_allclose(F.imag, paper.SQUARE_CLOSED_LOOP.imag, atol=PRINTED)
        assert answer["graph"]["roots"] == [3]
    if name == "pentagon":
        F = _complex(answer["gain"])
        np.testing.assert_allclose(F.real, paper.PENTAGON_F.real, atol=PRINTED)
        np.testing.assert_allclose(F.imag, paper.PENTAGON_F.imag, atol=PRINTED)
    if name == "repair_example2":
        row = _complex(answer["gain"])[1]
        np.testing.assert_allclose(row.real, [1.8571, -1.4286, 0.8571, 0, -1.2857], atol=PRINTED)
        assert {"source": 3, "target": 1} not in [
            {"source": e["source"], "target": e["target"]} for e in answer["graph"]["edges"]
        ]
    if name == "predict_example2":
        pairs = {(e["source"], e["target"]) for e in answer["graph"]["edges"]}
        assert (3, 1) in pairs  # the paper's entry (2,4)


@pytest.mark.live
def test_generated_python_client_calls_every_operation_on_a_live_server(generated, live_server):
    with generated.Client(base_url=live_server, timeout=60.0) as client:
        _call_every_operation(generated, client)


def _call_every_operation(generated, client) -> None:
    operations = _operations(generated)
    assert operations, "the generated package has no operations"
    examples_op = next(m for m in operations.values() if _route(m)[1] == "/v1/examples")
    listed = examples_op.sync(client=client)
    examples = [e.to_dict() for e in listed.examples]
    called: dict[str, int] = {}
    jobs = {op: m for op, m in operations.items() if _route(m)[1].startswith("/v1/jobs")}
    job_id = None
    if jobs:
        job_id = _call_job_operations(jobs, client, examples)
        called.update(dict.fromkeys(jobs, 1))
    for op_name, module in sorted(operations.items()):
        if op_name in jobs:
            continue
        method, path, body_model = _route(module)
        if method == "GET" and "{name}" in path:
            response = module.sync_detailed(client=client, name="square")
            assert response.status_code == 200, response.content[:300]
            assert response.parsed.to_dict() == next(e for e in examples if e["name"] == "square")
            missing = module.sync_detailed(client=client, name="no-such-example")
            assert missing.status_code == 404 and missing.parsed.code == "not_found"
            called[op_name] = 1
        elif method == "GET" and "{design_id}" in path:
            # a succeeded job is a kept design: its request and its answer
            assert job_id is not None, "kept designs need the jobs flow"
            response = module.sync_detailed(client=client, design_id=job_id)
            assert response.status_code == 200, response.content[:300]
            assert response.parsed.endpoint == "/v1/formations" and response.parsed.id == job_id
            missing = module.sync_detailed(client=client, design_id="0" * 32)
            assert missing.status_code == 404 and missing.parsed.code == "not_found"
            called[op_name] = 1
        elif method == "GET":
            response = module.sync_detailed(client=client)
            assert response.status_code == 200, response.content[:300]
            if path == "/health":
                assert response.parsed.status == "ok"
            called[op_name] = 1
        else:
            mine = [e for e in examples if e["endpoint"] == path]
            assert mine, f"no paper example for {method} {path} in /v1/examples"
            for example in mine:
                body = body_model.from_dict(example["body"])
                response = module.sync_detailed(client=client, body=body)
                assert response.status_code == 200, (example["name"], response.content[:300])
                assert type(response.parsed).__name__.endswith("Response"), example["name"]
                check_answer(example["name"], response.parsed.to_dict())
            called[op_name] = len(mine)
    assert set(called) == set(operations)


def _call_job_operations(jobs, client, examples) -> str:
    """The jobs flow through the generated operations: submit, status, result, list, cancel."""
    ops = {(_route(m)[0], _route(m)[1]): m for m in jobs.values()}
    square = next(e for e in examples if e["endpoint"] == "/v1/formations")
    submit = ops[("POST", "/v1/jobs")]
    request = _route(submit)[2].from_dict({"endpoint": square["endpoint"], "body": square["body"]})
    submitted = submit.sync_detailed(client=client, body=request)
    assert submitted.status_code == 202, submitted.content[:300]
    job_id = submitted.parsed.id
    status = ops[("GET", "/v1/jobs/{job_id}")]
    deadline = time.monotonic() + 180
    while (state := status.sync(client=client, job_id=job_id)).status.value != "succeeded":
        assert state.status.value in ("queued", "running"), state.to_dict()
        assert time.monotonic() < deadline, "the job did not finish"
        time.sleep(0.2)
    assert state.progress.fraction == 1.0
    result = ops[("GET", "/v1/jobs/{job_id}/result")].sync_detailed(client=client, job_id=job_id)
    assert result.status_code == 200
    check_answer(square["name"], json.loads(result.content))
    listed = ops[("GET", "/v1/jobs")].sync(client=client)
    assert job_id in [j.id for j in listed.jobs]
    cancelled = ops[("DELETE", "/v1/jobs/{job_id}")].sync(client=client, job_id=job_id)
    assert cancelled.status.value == "succeeded"  # a finished job stays as it is
    return job_id


@pytest.mark.live
def test_generated_python_client_reads_a_design_error(generated, live_server):
    operations = _operations(generated)
    module = next(m for m in operations.values() if _route(m)[1] == "/v1/assign")
    body = _route(module)[2].from_dict(
        {
            "A": [[0.0, 0.0], [0.0, 0.0]],
            "B": [[1.0], [0.0]],
            "eigenvalues": [0.0, -1.0],
            "eigenvectors": [[1.0, 0.0], [0.0, 1.0]],
        }
    )
    with generated.Client(base_url=live_server) as client:
        response = module.sync_detailed(client=client, body=body)
    assert response.status_code == 422 and response.parsed.code == "not_achievable"


# --------------------------------------------------------------------------- TypeScript

NODE = shutil.which("node")
TS_READY = (gen.TS_DIR / "node_modules" / "openapi-typescript").is_dir() and (
    gen.TS_DIR / "node_modules" / "openapi-fetch"
).is_dir()

needs_node = pytest.mark.skipif(
    NODE is None,
    reason="node is not installed: the TypeScript client is exercised only where node exists",
)
needs_packages = pytest.mark.skipif(
    not TS_READY,
    reason="clients/generated/typescript/node_modules is missing: `make test` and `make "
    "clients` install it with `npm ci` from the committed lockfile",
)


@needs_node
@needs_packages
def test_generated_typescript_types_match_the_openapi_document(tmp_path):
    fresh = gen.generate_typescript(tmp_path / gen.TS_OUTPUT)
    committed = gen.TS_DIR / gen.TS_OUTPUT
    assert fresh.read_text() == committed.read_text(), (
        "clients/generated/typescript/schema.d.ts is stale: run `make clients`"
    )


@needs_node
@needs_packages
def test_typescript_client_and_script_type_check_against_the_generated_types():
    tsc = gen.TS_DIR / "node_modules" / ".bin" / "tsc"
    proc = subprocess.run(
        [str(tsc), "--noEmit", "-p", "tsconfig.json"],
        cwd=gen.TS_DIR,
        capture_output=True,
        text=True,
        timeout=180,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


@needs_node
@needs_packages
@pytest.mark.live
def test_node_script_posts_the_square_formation_and_checks_the_gain(live_server):
    proc = subprocess.run(
        [NODE, "square.mjs", live_server],
        cwd=gen.TS_DIR,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads(proc.stdout)
    assert report["ok"] is True and report["roots"] == [3]
    assert report["max_abs_error"] <= PRINTED
    assert sorted(map(tuple, report["edges"])) == sorted(
        [(3, 0), (0, 1), (3, 1), (0, 2), (1, 2), (3, 2)]
    )
