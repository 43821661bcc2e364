"""``/docs`` and ``/redoc`` served with no internet: assets from the fastapi-offline package.

Neither page requests anything from another host: the JavaScript, CSS and
favicon are served from ``/static/docs``, Google fonts are off, and ReDoc's
bundle is served with its footer logo (fetched from Redocly's CDN) replaced
by an empty inline image.
"""

from __future__ import annotations

from importlib import resources

from fastapi import FastAPI, Request
from fastapi.openapi.docs import get_redoc_html, get_swagger_ui_html
from fastapi.responses import HTMLResponse, Response
from fastapi.staticfiles import StaticFiles

__all__ = ["install_docs", "STATIC_URL"]

STATIC_URL = "/static/docs"

#: ReDoc's footer loads Redocly's logo from their CDN; the served bundle shows none instead
_REDOC_LOGO = b'src:"https://cdn.redoc.ly/redoc/logo-mini.svg"'
_NO_LOGO = b'src:"data:image/svg+xml,%3Csvg xmlns=%27http://www.w3.org/2000/svg%27/%3E"'


def offline_redoc_bundle(text: bytes) -> bytes:
    """ReDoc's standalone bundle with no request to a CDN (its footer logo replaced)."""
    return text.replace(_REDOC_LOGO, _NO_LOGO)


def install_docs(app: FastAPI) -> None:
    """Swagger UI at ``/docs`` and ReDoc at ``/redoc``, with their JavaScript served locally."""
    assets = resources.files("fastapi_offline") / "static"
    redoc_js = offline_redoc_bundle((assets / "redoc.standalone.js").read_bytes())

    # registered before the mount, which would otherwise answer every path under it
    @app.get(f"{STATIC_URL}/redoc.offline.js", include_in_schema=False)
    async def redoc_bundle() -> Response:
        return Response(
            redoc_js,
            media_type="text/javascript",
            headers={"cache-control": "public, max-age=86400"},
        )

    app.mount(STATIC_URL, StaticFiles(directory=str(assets)), name="docs-assets")

    @app.get("/docs", include_in_schema=False)
    async def swagger_ui(request: Request) -> HTMLResponse:
        root = request.scope.get("root_path", "")
        return get_swagger_ui_html(
            openapi_url=f"{root}{app.openapi_url}",
            title=f"{app.title} — API",
            swagger_js_url=f"{root}{STATIC_URL}/swagger-ui-bundle.js",
            swagger_css_url=f"{root}{STATIC_URL}/swagger-ui.css",
            swagger_favicon_url=f"{root}{STATIC_URL}/favicon.png",
        )

    @app.get("/redoc", include_in_schema=False)
    async def redoc(request: Request) -> HTMLResponse:
        root = request.scope.get("root_path", "")
        return get_redoc_html(
            openapi_url=f"{root}{app.openapi_url}",
            title=f"{app.title} — API reference",
            redoc_js_url=f"{root}{STATIC_URL}/redoc.offline.js",
            redoc_favicon_url=f"{root}{STATIC_URL}/favicon.png",
            with_google_fonts=False,
        )
