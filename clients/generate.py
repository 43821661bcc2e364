"""Generate the Python and TypeScript clients from ``openapi/openapi.json`` (``make clients``),
and the hand-written client's table of endpoints from the service's endpoint table.

* The table: ``clients/formation_client/_table.py`` — for every row of
  ``service.endpoints.ENDPOINTS``, the builder of the client method named by the row's
  ``function`` (the function of that name in one of ``formation_client``'s modules), the
  parser of its answers (the builder's result type), the command line's short name, the
  replayable designs and the methods of ``DesignerClient`` and ``AsyncDesignerClient``.
* Python: ``openapi-python-client`` (pinned in the ``dev`` extra) with
  ``--fail-on-warning`` into ``clients/generated/python/formation_designer_client``;
  no post hooks (no formatter), so the output depends only on the document
  and the generator's version.
* TypeScript: ``openapi-typescript`` (pinned in
  ``clients/generated/typescript/package-lock.json``, installed by ``npm ci``)
  into ``clients/generated/typescript/schema.d.ts``; the fetch client is
  ``openapi-fetch`` typed by those definitions (``client.mjs``).

The drift tests call :func:`generate_python` and :func:`generate_typescript`
into temporary folders and compare with the committed copies.

Usage::

    python clients/generate.py            # regenerate both in place
    python clients/generate.py --check    # exit 1 when a committed copy is stale
"""

from __future__ import annotations

import argparse
import filecmp
import importlib
import inspect
import pkgutil
import shutil
import subprocess
import sys
import tempfile
import types
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DOCUMENT = ROOT / "openapi" / "openapi.json"
PY_DIR = ROOT / "clients" / "generated" / "python"
PY_CONFIG = PY_DIR / "config.yaml"
PY_PACKAGE = "formation_designer_client"
TS_DIR = ROOT / "clients" / "generated" / "typescript"
TS_OUTPUT = "schema.d.ts"
TS_GENERATOR = TS_DIR / "node_modules" / ".bin" / "openapi-typescript"
TABLE = ROOT / "clients" / "formation_client" / "_table.py"
#: modules of formation_client that hold no builder (the table's own machinery)
NOT_BUILDERS = {"_table", "_methods", "_post", "_client", "_jobs", "_local", "cli", "cli_jobs"}
PACKAGE_DIR = ROOT / "clients" / "formation_client"


class GenerationError(RuntimeError):
    """A generator failed or warned."""


def _run(cmd: list[str], cwd: Path) -> None:
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise GenerationError(
            f"{' '.join(cmd[:2])} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
        )


def generate_python(out: Path, document: Path = DOCUMENT) -> Path:
    """Generate the Python client package into ``out`` (replaced); returns ``out``."""
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / PY_PACKAGE
        _run(
            [
                sys.executable,
                "-m",
                "openapi_python_client",
                "generate",
                "--path",
                str(document),
                "--meta",
                "none",
                "--config",
                str(PY_CONFIG),
                "--output-path",
                str(target),
                "--fail-on-warning",
            ],
            cwd=Path(tmp),
        )
        if out.exists():
            shutil.rmtree(out)
        shutil.copytree(target, out)
    return out


def generate_typescript(out: Path, document: Path = DOCUMENT) -> Path:
    """Generate the TypeScript definitions into the file ``out``; returns ``out``.

    Needs ``npm ci`` in ``clients/generated/typescript`` first (``make clients``
    and ``make test`` do it).
    """
    if not TS_GENERATOR.exists():
        raise GenerationError(
            f"{TS_GENERATOR.relative_to(ROOT)} is missing: run `npm ci` in "
            f"{TS_DIR.relative_to(ROOT)} (make clients does)."
        )
    _run(
        [
            str(TS_GENERATOR),
            str(document),
            "--default-non-nullable",
            "false",
            "--output",
            str(out),
        ],
        cwd=TS_DIR,
    )
    return out


def _builder_modules() -> list[Any]:
    """The client's modules that may hold builders.

    Imported without the package's ``__init__`` when it is not imported yet: that imports
    the table being generated, which may be stale (naming a builder that is gone).
    """
    if "formation_client" not in sys.modules:
        package = types.ModuleType("formation_client")
        package.__path__ = [str(PACKAGE_DIR)]
        sys.modules["formation_client"] = package
    found = pkgutil.iter_modules([str(PACKAGE_DIR)])
    names = sorted(info.name for info in found if info.name not in NOT_BUILDERS)
    return [importlib.import_module(f"formation_client.{name}") for name in names]


def _builder(function: str, modules: list[Any]) -> Any:
    """The builder called ``function``: defined (not imported) in one module, returning Call."""
    found = [
        getattr(m, function)
        for m in modules
        if inspect.isfunction(getattr(m, function, None))
        and getattr(m, function).__module__ == m.__name__
        and str(inspect.signature(getattr(m, function)).return_annotation).startswith("Call[")
    ]
    if len(found) != 1:
        raise GenerationError(
            f"the endpoint table names the client method {function!r}: write one builder "
            f"`def {function}(opts: Options, ...) -> Call[Result]` in a formation_client "
            f"module (found {len(found)})."
        )
    return found[0]


def _parser(builder: Any) -> str:
    """``module.Result.from_wire`` of the builder's ``Call[Result]``."""
    returned = str(inspect.signature(builder).return_annotation)[len("Call[") : -1]
    module = sys.modules[builder.__module__]
    result = eval(returned, vars(module))  # the annotation's name, resolved where it is written
    if not callable(getattr(result, "from_wire", None)):
        raise GenerationError(f"{builder.__name__}: {returned} has no from_wire parser.")
    return f"{result.__module__.rsplit('.', 1)[1]}.{result.__qualname__}.from_wire"


def _lines(items: list[str], indent: str = "    ") -> str:
    return "".join(f"{indent}{item}\n" for item in items)


def table_source() -> str:
    """The text of ``formation_client/_table.py`` for the service's current endpoint table."""
    from service.endpoints import ENDPOINTS, REPLAYABLE

    modules = _builder_modules()
    builders = {e.function: _builder(e.function, modules) for e in ENDPOINTS}
    refs = {f: f"{b.__module__.rsplit('.', 1)[1]}.{f}" for f, b in builders.items()}
    imported = sorted({r.split(".")[0] for r in refs.values()} | {"types"})
    parsers = {e.path: _parser(builders[e.function]) for e in ENDPOINTS}
    imported = sorted(set(imported) | {p.split(".")[0] for p in parsers.values()})
    return (
        TABLE_TEMPLATE.replace("@IMPORTS@", ", ".join(imported))
        .replace("@BUILDERS@", _lines([f'"{f}": {r},' for f, r in refs.items()]))
        .replace("@PARSERS@", _lines([f'"{p}": {r},' for p, r in parsers.items()]))
        .replace("@NAMES@", _lines([f'"{e.cli}": "{e.path}",' for e in ENDPOINTS]))
        .replace("@REPLAYABLE@", _lines([f'"{p}",' for p in REPLAYABLE]))
        .replace("@SYNC@", _lines([f"{f} = sync_method({r})" for f, r in refs.items()]))
        .replace("@ASYNC@", _lines([f"{f} = async_method({r})" for f, r in refs.items()]))
    )


TABLE_TEMPLATE = '''"""The service's POST endpoints as the Python client sees them.

GENERATED by ``make clients`` (clients/generate.py) from the endpoint table,
service/endpoints.py: do not edit; tests/clients/test_generated.py fails when it is
stale.  Each row's ``function`` is a client method, made from the builder of that name
(in formation_client._endpoints, or in a module of its own with its result type).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from . import @IMPORTS@
from ._endpoints import Call
from ._methods import async_method, sync_method
from ._wire import decode_tree

__all__ = [
    "BUILDERS",
    "PARSERS",
    "ENDPOINT_NAMES",
    "REPLAYABLE",
    "parse_for",
    "SyncEndpoints",
    "AsyncEndpoints",
]

#: client method → the builder of its call, in the table's order
BUILDERS: dict[str, Callable[..., Call[Any]]] = {
@BUILDERS@}

#: endpoint path → the parser of its answers (the builder's result type)
PARSERS: dict[str, Callable[[Any], Any]] = {
@PARSERS@}

#: the command line's short names (``--endpoint NAME``) → paths
ENDPOINT_NAMES: dict[str, str] = {
@NAMES@}

#: the designs ``/v1/simulate`` can replay
REPLAYABLE: tuple[str, ...] = (
@REPLAYABLE@)


def parse_for(path: str) -> Callable[[Any], Any]:
    """The typed parser of ``path``'s answers (decoded JSON for a path not in the table)."""
    return PARSERS.get(path, decode_tree)


class SyncEndpoints:
    """``DesignerClient``'s method of every POST endpoint."""

@SYNC@

class AsyncEndpoints:
    """``AsyncDesignerClient``'s method of every POST endpoint."""

@ASYNC@'''


def differences(left: Path, right: Path) -> list[str]:
    """Relative paths that differ between two folders (or two files)."""
    if left.is_file() or right.is_file():
        same = left.is_file() and right.is_file() and filecmp.cmp(left, right, shallow=False)
        return [] if same else [left.name]
    found: list[str] = []

    def walk(cmp: filecmp.dircmp[str], prefix: str) -> None:
        found.extend(prefix + n for n in cmp.left_only + cmp.right_only + cmp.funny_files)
        # dircmp compares shallowly (size and time): compare contents
        for name in cmp.common_files:
            if not filecmp.cmp(Path(cmp.left) / name, Path(cmp.right) / name, shallow=False):
                found.append(prefix + name)
        for name, sub in cmp.subdirs.items():
            walk(sub, f"{prefix}{name}/")

    walk(filecmp.dircmp(left, right, ignore=["__pycache__"]), "")
    return sorted(found)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="only report stale copies")
    parser.add_argument("--python-only", action="store_true", help="skip TypeScript")
    parser.add_argument(
        "--document", type=Path, default=DOCUMENT, help="OpenAPI document (openapi/openapi.json)"
    )
    args = parser.parse_args(argv)
    document = args.document.resolve()
    stale: list[str] = []
    table = table_source()
    if args.check:
        if TABLE.read_text(encoding="utf-8") != table:
            stale.append("../formation_client/_table.py")
    else:
        TABLE.write_text(table, encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        py = generate_python(Path(tmp) / PY_PACKAGE, document)
        ts = None if args.python_only else generate_typescript(Path(tmp) / TS_OUTPUT, document)
        if args.check:
            stale += [f"python/{PY_PACKAGE}/{p}" for p in differences(PY_DIR / PY_PACKAGE, py)]
            if ts is not None:
                stale += [f"typescript/{p}" for p in differences(TS_DIR / TS_OUTPUT, ts)]
        else:
            if (PY_DIR / PY_PACKAGE).exists():
                shutil.rmtree(PY_DIR / PY_PACKAGE)
            shutil.copytree(py, PY_DIR / PY_PACKAGE)
            if ts is not None:
                shutil.copyfile(ts, TS_DIR / TS_OUTPUT)
    for path in stale:
        print(f"stale: clients/generated/{path}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
