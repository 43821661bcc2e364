"""The generated-client matrix (issue 18): mainstream generators' clients call every example.

Each generator makes a client from ``openapi/openapi.json`` the way a new user
would (default options), and that client posts every paper example of
``GET /v1/examples`` to a live uvicorn, reads the answer back through its own
models and checks it (:func:`tests.clients.test_generated.check_answer`: the
paper's numbers where it prints them, the server's verification otherwise).

* openapi-python-client: the committed copy, in ``test_generated.py``.
* OpenAPI Generator ``python`` and ``typescript-fetch``: the jar of the
  ``openapi-generator-cli`` package (dev extra), run on the machine's Java;
  generated once per session into a temporary folder.  The TypeScript output
  is compiled with the ``tsc`` of ``clients/generated/typescript``.
* openapi-typescript + openapi-fetch: ``clients/generated/typescript/examples.mjs``
  with the committed ``schema.d.ts`` (type-checked by ``test_generated.py``).

A generator whose tool is missing (Java, node, the npm packages) is skipped
and the skip says which tool and how to get it.
"""

from __future__ import annotations

import importlib
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.clients.test_generated import check_answer

ROOT = Path(__file__).resolve().parents[2]
DOCUMENT = ROOT / "openapi" / "openapi.json"
TS_DIR = ROOT / "clients" / "generated" / "typescript"
TSC = TS_DIR / "node_modules" / ".bin" / "tsc"
NODE = shutil.which("node")
JAVA = shutil.which("java")
PACKAGE = "fd_openapi_generator"

pytestmark = pytest.mark.live


def _jar() -> Path | None:
    try:
        import openapi_generator_cli  # noqa: PLC0415  (a dev tool, absent from some installs)
    except ImportError:
        return None
    jar = Path(openapi_generator_cli.__file__).with_name("openapi-generator.jar")
    return jar if jar.is_file() else None


def _needs_generator() -> Path:
    jar = _jar()
    if jar is None:
        pytest.skip("OpenAPI Generator is not installed (the dev extra's openapi-generator-cli)")
    if JAVA is None:
        pytest.skip("java is not on PATH: OpenAPI Generator's clients are not exercised")
    return jar


def _generate(jar: Path, generator: str, out: Path, *options: str) -> Path:
    proc = subprocess.run(
        [str(JAVA), "-jar", str(jar), "generate", "-i", str(DOCUMENT), "-g", generator,
         "-o", str(out), *options],
        capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return out


def _operations() -> list[dict[str, Any]]:
    """Every POST operation: path, operation id, tag and request model name."""
    doc = json.loads(DOCUMENT.read_text())
    out = []
    for path, item in doc["paths"].items():
        op = item.get("post")
        if op is None:
            continue
        ref = op["requestBody"]["content"]["application/json"]["schema"]["$ref"]
        out.append(
            {
                "path": path,
                "operation": op["operationId"],
                "tag": op["tags"][0],
                "model": ref.rsplit("/", 1)[1],
            }
        )
    return out


def _examples(base: str) -> list[dict[str, Any]]:
    """The examples as the live server lists them (not this process's copies, which other
    tests may have changed)."""
    listed = httpx.get(f"{base}/v1/examples", timeout=60).json()["examples"]
    return [{"name": e["name"], "endpoint": e["endpoint"], "body": e["body"]} for e in listed]


def _sends(sent: Any, body: Any) -> bool:
    """``sent`` carries ``body`` unchanged: every key and number of it (a generator may add
    the document's defaults, e.g. ``"encoding": "json"``, or nulls for unset options)."""
    if isinstance(body, dict):
        return isinstance(sent, dict) and all(
            k in sent and _sends(sent[k], v) for k, v in body.items()
        )
    if isinstance(body, list):
        return (
            isinstance(sent, list)
            and len(sent) == len(body)
            and all(_sends(s, b) for s, b in zip(sent, body, strict=True))
        )
    return bool(sent == body and type(sent) is type(body)) or (
        isinstance(body, int | float) and not isinstance(body, bool) and sent == body
    )


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name.replace("-", "_")).lower()


def _camel(name: str) -> str:
    head, *rest = re.split(r"[-_]", name)
    return head + "".join(p[:1].upper() + p[1:] for p in rest)


# --------------------------------------------------------------------------- python


@pytest.fixture(scope="session")
def openapi_generator_python(tmp_path_factory):
    jar = _needs_generator()
    out = tmp_path_factory.mktemp("openapi-generator-python")
    _generate(jar, "python", out, f"--additional-properties=packageName={PACKAGE}")
    sys.path.insert(0, str(out))
    try:
        yield importlib.import_module(PACKAGE)
    finally:
        sys.path.remove(str(out))
        for name in [m for m in sys.modules if m.split(".")[0] == PACKAGE]:
            del sys.modules[name]


def test_openapi_generator_python_client_posts_every_example(openapi_generator_python, live_server):
    pkg = openapi_generator_python
    operations = {op["path"]: op for op in _operations()}
    config = pkg.Configuration(host=live_server)
    called = set()
    with pkg.ApiClient(config) as api_client:
        for example in _examples(live_server):
            op = operations[example["endpoint"]]
            api_cls = getattr(pkg, op["tag"].capitalize() + "Api")
            method = getattr(api_cls(api_client), _snake(op["operation"]) + "_with_http_info")
            model_module = importlib.import_module(f"{PACKAGE}.models.{_snake(op['model'])}")
            body = getattr(model_module, op["model"]).from_dict(example["body"])
            # the model sends what the example says (nothing dropped, renamed or added)
            assert _sends(json.loads(body.to_json()), example["body"]), example["name"]
            response = method(body, _request_timeout=120)
            assert response.status_code == 200, example["name"]
            check_answer(example["name"], response.data.to_dict())
            called.add(op["path"])
    # every POST operation that has a worked example was called
    listed = {e["endpoint"] for e in _examples(live_server)}
    assert called == set(operations) & listed, sorted(set(operations) & listed - called)


# --------------------------------------------------------------------------- typescript-fetch

_FETCH_DRIVER = """\
import * as client from "./src/index";

declare const process: { argv: string[] };
declare function require(name: string): { readFileSync(path: string, enc: string): string };

const [base, planFile] = process.argv.slice(2);
const plan = JSON.parse(require("fs").readFileSync(planFile, "utf8"));
const config = new client.Configuration({ basePath: base });

async function main(): Promise<void> {
  const out: Record<string, unknown>[] = [];
  for (const step of plan) {
    const lib = client as unknown as Record<string, any>;
    const api = new lib[step.api](config);
    const model = lib[step.model + "FromJSON"](step.body);
    const sent = lib[step.model + "ToJSON"](model);
    try {
      const answer = await api[step.method]({ [step.param]: model });
      out.push({ name: step.name, sent, answer: lib[step.response + "ToJSON"](answer) });
    } catch (err: any) {
      const text = err?.response ? await err.response.text() : String(err);
      out.push({ name: step.name, sent, error: text });
    }
  }
  console.log(JSON.stringify(out));
}
main();
"""


@pytest.fixture(scope="session")
def typescript_fetch(tmp_path_factory):
    jar = _needs_generator()
    if NODE is None:
        pytest.skip("node is not on PATH: the typescript-fetch client is not exercised")
    if not TSC.exists():
        pytest.skip(
            "clients/generated/typescript/node_modules is missing (`make test` runs npm ci)"
        )
    out = tmp_path_factory.mktemp("typescript-fetch")
    _generate(jar, "typescript-fetch", out / "src")
    (out / "driver.ts").write_text(_FETCH_DRIVER)
    config = {
        "compilerOptions": {
            "target": "ES2020",
            "module": "commonjs",
            "lib": ["ES2020", "DOM"],
            "types": [],
            "strict": True,
            "skipLibCheck": True,
            "outDir": "js",
        },
        "files": ["driver.ts"],
    }
    (out / "tsconfig.json").write_text(json.dumps(config))
    proc = subprocess.run(
        [str(TSC), "-p", "tsconfig.json"],
        cwd=out, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-5000:] + proc.stderr[-3000:]
    return out


def test_typescript_fetch_client_posts_every_example(typescript_fetch, live_server):
    doc = json.loads(DOCUMENT.read_text())
    operations = {op["path"]: op for op in _operations()}
    plan = []
    for example in _examples(live_server):
        op = operations[example["endpoint"]]
        ok = doc["paths"][op["path"]]["post"]["responses"]["200"]
        response = ok["content"]["application/json"]["schema"]["$ref"].rsplit("/", 1)[1]
        plan.append(
            {
                "name": example["name"],
                "api": op["tag"].capitalize() + "Api",
                "method": _camel(op["operation"]),
                "param": op["model"][:1].lower() + op["model"][1:],
                "model": op["model"],
                "response": response,
                "body": example["body"],
            }
        )
    plan_file = typescript_fetch / "plan.json"
    plan_file.write_text(json.dumps(plan))
    proc = subprocess.run(
        [str(NODE), str(typescript_fetch / "js" / "driver.js"), live_server, str(plan_file)],
        capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = json.loads(proc.stdout)
    assert [r["name"] for r in results] == [p["name"] for p in plan]
    for step, result in zip(plan, results, strict=True):
        # the models send what the example says: no array flattened to {}, no key renamed
        assert _sends(result["sent"], step["body"]), (step["name"], result["sent"])
        assert "error" not in result, (step["name"], result.get("error", "")[:500])
        check_answer(step["name"], result["answer"])


# --------------------------------------------------------------------------- openapi-typescript


def test_openapi_typescript_client_posts_every_example(live_server):
    if NODE is None:
        pytest.skip("node is not on PATH: the openapi-typescript client is not exercised")
    if not (TS_DIR / "node_modules" / "openapi-fetch").is_dir():
        pytest.skip(
            "clients/generated/typescript/node_modules is missing (`make test` runs npm ci)"
        )
    proc = subprocess.run(
        [NODE, "examples.mjs", live_server],
        cwd=TS_DIR, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    results = json.loads(proc.stdout)
    assert sorted(r["name"] for r in results) == sorted(e["name"] for e in _examples(live_server))
    for result in results:
        assert result["status"] == 200, (result["name"], result.get("error"))
        check_answer(result["name"], result["answer"])
