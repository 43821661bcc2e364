"""The interactive page at ``/`` and its assets under ``/static/web`` (built from ``web/src``).

The page (issue 16) is plain HTML, CSS and one JavaScript bundle built by
esbuild from ``web/src`` into ``service/static/web`` and committed, so a
machine without node serves it; ``tests/web/test_build.py`` rebuilds it and
fails on drift when npm is present.  It calls the API through the generated
TypeScript client on the same origin, loads nothing from elsewhere, and is
open without an API key (it holds no secret; its calls carry the key typed
into it).  See docs/web.md.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.responses import FileResponse
from fastapi.staticfiles import StaticFiles

__all__ = ["install_web", "WEB_URL", "WEB_DIR"]

#: where the built page lives in the package, and the URL prefix of its assets
WEB_DIR = Path(__file__).resolve().parent / "static" / "web"
WEB_URL = "/static/web"

#: a strict policy: everything from this origin, nothing from elsewhere
CONTENT_SECURITY_POLICY = (
    "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; script-src 'self'; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"
)


def install_web(app: FastAPI) -> None:
    """Serve the page at ``/`` and its assets under :data:`WEB_URL`."""
    app.mount(WEB_URL, StaticFiles(directory=str(WEB_DIR)), name="web-assets")

    @app.get("/", include_in_schema=False)
    async def page() -> FileResponse:
        return FileResponse(
            WEB_DIR / "index.html",
            media_type="text/html",
            headers={
                "Content-Security-Policy": CONTENT_SECURITY_POLICY,
                "Cache-Control": "no-cache",
            },
        )
