"""Browser tests of the page at ``/`` (issue 16): Playwright for Python driving Debian's Chromium.

Playwright's own browser download does not work offline, so the tests launch the
system Chromium (``apt-get install chromium``) found on the PATH; without one
(or without the ``playwright`` package) every browser test is skipped and the
report header says so.  A real uvicorn serves the page on a free loopback port.
Screenshots of each state go to ``tests/web/results/`` (ignored by git).
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.live_server import uvicorn_on_free_port

ROOT = Path(__file__).resolve().parents[2]
RESULTS = Path(__file__).resolve().parent / "results"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
#: generous: the machine is shared and CI runs the browser tests too (no speed is asserted)
WAIT_MS = 120_000


def chromium_path() -> str | None:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _playwright_missing() -> str | None:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright package is not installed (pip install -e '.[dev]')"
    if chromium_path() is None:
        return "no Chromium found on the PATH (apt-get install chromium)"
    return None


SKIP_REASON = _playwright_missing()


def pytest_report_header(config: pytest.Config) -> str:
    if SKIP_REASON:
        return f"web: browser tests SKIPPED: {SKIP_REASON}"
    return f"web: browser tests run in {chromium_path()}"


def serve(env_extra: dict[str, str]) -> Iterator[str]:
    """A uvicorn on a free loopback port (the kernel picks it); yields its base URL."""
    with uvicorn_on_free_port(env_extra) as (base, _pid):
        yield base


@pytest.fixture(scope="session")
def server() -> Iterator[str]:
    yield from serve({})


@pytest.fixture(scope="session")
def keyed_server() -> Iterator[str]:
    yield from serve({"FORMATION_API_KEYS": "page-test-key"})


# package scope: Playwright's sync API runs an event loop in this thread while it is open,
# and any later test's asyncio.run would fail ("cannot be called from a running event
# loop"), so the browser closes when the tests of this folder are done
@pytest.fixture(scope="package")
def browser() -> Iterator[Any]:
    if SKIP_REASON:
        pytest.skip(f"browser tests skipped: {SKIP_REASON}")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_ARGS)
        yield b
        b.close()


class PageRun:
    """A page in a fresh context, with every request it made and every script error."""

    def __init__(
        self,
        browser: Any,
        base: str,
        width: int = 1400,
        height: int = 1000,
        bypass_csp: bool = False,
    ) -> None:
        self.base = base
        # bypass_csp: only to inject axe-core (the page's policy refuses inline scripts)
        self.context = browser.new_context(
            viewport={"width": width, "height": height},
            accept_downloads=True,
            bypass_csp=bypass_csp,
        )
        self.context.set_default_timeout(WAIT_MS)
        self.requests: list[str] = []
        self.errors: list[str] = []
        # anything outside the origin is refused (and recorded by the request event first)
        self.context.route(
            "**/*",
            lambda route: (
                route.continue_() if route.request.url.startswith(base + "/") else route.abort()
            ),
        )
        self.page = self.context.new_page()
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))

    def open(self, path: str = "/") -> Any:
        self.page.goto(self.base + path)
        self.page.wait_for_selector("body[data-ready=true]", state="attached")
        return self.page

    def outside(self) -> list[str]:
        return [
            u
            for u in self.requests
            if not (u.startswith(self.base + "/") or u.startswith(("blob:", "data:")))
        ]

    def shot(self, name: str) -> Path:
        RESULTS.mkdir(exist_ok=True)
        path = RESULTS / f"{name}.png"
        self.page.screenshot(path=str(path), full_page=True)
        return path

    def close(self) -> None:
        self.context.close()


@pytest.fixture
def run(browser: Any, server: str) -> Iterator[PageRun]:
    r = PageRun(browser, server)
    yield r
    outside, errors = r.outside(), r.errors
    r.close()
    assert not outside, f"the page requested outside its origin: {outside}"
    assert not errors, f"script errors on the page: {errors}"
