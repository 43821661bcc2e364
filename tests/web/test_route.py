"""The page's route without a browser: / and its assets, open with and without API keys."""

from __future__ import annotations

from fastapi.testclient import TestClient

from service.main import create_app
from service.settings import Settings
from service.web import WEB_DIR


def test_root_serves_the_page_with_a_strict_policy() -> None:
    with TestClient(create_app(Settings())) as c:
        r = c.get("/")
        assert r.status_code == 200
        assert r.headers["content-type"].startswith("text/html")
        assert r.text == (WEB_DIR / "index.html").read_text()
        policy = r.headers["content-security-policy"]
        assert "default-src 'self'" in policy and "connect-src 'self'" in policy
        for asset in ("app.js", "style.css"):
            a = c.get(f"/static/web/{asset}")
            assert a.status_code == 200 and a.content == (WEB_DIR / asset).read_bytes()
        assert c.get("/static/web/missing.js").status_code == 404
        # the page is not an API operation: the document does not list it
        assert "/" not in c.get("/openapi.json").json()["paths"]


def test_the_page_is_open_when_the_api_needs_a_key() -> None:
    settings = Settings(api_keys="k1")
    with TestClient(create_app(settings)) as c:
        assert c.get("/").status_code == 200
        assert c.get("/static/web/app.js").status_code == 200
        assert c.get("/v1/examples").status_code == 401
        assert c.get("/v1/examples", headers={"Authorization": "Bearer k1"}).status_code == 200
        # the assets prefix opens nothing else
        assert c.get("/static/web/../v1/examples").status_code in (401, 404)
