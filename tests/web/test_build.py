"""The committed page (service/static/web) is what web/src builds to, and web/src type-checks.

Runs when the page's npm packages are installed (``make test`` runs ``npm ci`` in web/
whenever npm exists); otherwise skipped with a notice: a machine without node serves the
committed build as it is.
"""

from __future__ import annotations

import filecmp
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from .conftest import ROOT

WEB = ROOT / "web"
BUILT = ROOT / "service" / "static" / "web"
ESBUILD = WEB / "node_modules" / ".bin" / "esbuild"
TSC = WEB / "node_modules" / ".bin" / "tsc"
CLIENT_DEPS = ROOT / "clients" / "generated" / "typescript" / "node_modules" / "openapi-fetch"

needs_node = pytest.mark.skipif(
    shutil.which("node") is None or not ESBUILD.exists() or not CLIENT_DEPS.exists(),
    reason="the page's build tools are not installed (npm ci in web/ and in "
    "clients/generated/typescript; make test does both when npm exists): build drift not checked",
)


@needs_node
def test_committed_page_is_the_build_of_web_src(tmp_path: Path) -> None:
    out = tmp_path / "web"
    subprocess.run(["node", str(WEB / "build.mjs"), str(out)], cwd=WEB, check=True, timeout=300)
    built = sorted(p.name for p in out.iterdir())
    committed = sorted(p.name for p in BUILT.iterdir())
    assert built == committed
    _, mismatch, errors = filecmp.cmpfiles(out, BUILT, built, shallow=False)
    assert not mismatch and not errors, (
        f"service/static/web is stale ({mismatch or errors}): run `make web` and commit it"
    )


@needs_node
def test_page_sources_type_check_against_the_generated_client() -> None:
    proc = subprocess.run(
        [str(TSC), "--noEmit", "-p", str(WEB / "tsconfig.json")],
        cwd=WEB,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_the_built_page_loads_nothing_from_elsewhere() -> None:
    # the committed files themselves: no URL of another host to load (the SVG namespace
    # is a name, not a request); the browser tests check the requests actually made
    for path in BUILT.iterdir():
        text = path.read_text()
        hosts = set(re.findall(r"https?://([\w.-]+)", text))
        assert hosts <= {"www.w3.org"}, (path.name, hosts)
