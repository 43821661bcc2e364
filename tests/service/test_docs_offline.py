"""/docs and /redoc load nothing from another host (issue 18: ReDoc fetched its logo from a CDN)."""

from __future__ import annotations

import re

import pytest

_URL = re.compile(rb"""(?:src|href)\s*=\s*["'](https?:)?//""")


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_pages_reference_no_other_host(client, page):
    html = client.get(page)
    assert html.status_code == 200
    assert not _URL.search(html.content), page
    for asset in re.findall(rb"""(?:src|href)=["'](/static/docs/[^"']+)""", html.content):
        r = client.get(asset.decode())
        assert r.status_code == 200, asset
        assert b"cdn.redoc.ly" not in r.content and b"cdn.jsdelivr.net" not in r.content, asset


def test_redoc_bundle_has_no_cdn_logo(client):
    html = client.get("/redoc").text
    assert "/static/docs/redoc.offline.js" in html
    bundle = client.get("/static/docs/redoc.offline.js")
    assert bundle.headers["content-type"].startswith("text/javascript")
    assert b"https://cdn." not in bundle.content
    assert len(bundle.content) > 100_000  # the whole bundle, not a stub
