"""Generate the Python and TypeScript clients from ``openapi/openapi.json`` (``make clients``).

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
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCUMENT = ROOT / "openapi" / "openapi.json"
PY_DIR = ROOT / "clients" / "generated" / "python"
PY_CONFIG = PY_DIR / "config.yaml"
PY_PACKAGE = "formation_designer_client"
TS_DIR = ROOT / "clients" / "generated" / "typescript"
TS_OUTPUT = "schema.d.ts"
TS_GENERATOR = TS_DIR / "node_modules" / ".bin" / "openapi-typescript"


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
