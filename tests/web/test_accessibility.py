"""axe-core on the page (in the same Chromium), at desktop and phone width, after a design.

axe.min.js comes from web/node_modules (the page's npm devDependencies, installed by
``make test`` when npm exists); without it this test is skipped and says so.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from .conftest import ROOT, PageRun
from .helpers import design, place_preset

AXE = ROOT / "web" / "node_modules" / "axe-core" / "axe.min.js"

pytestmark = [pytest.mark.slow, pytest.mark.browser]


def violations(run: PageRun) -> list[dict]:
    run.page.add_script_tag(content=Path(AXE).read_text())
    result = run.page.evaluate("() => axe.run(document, { resultTypes: ['violations'] })")
    return result["violations"]


@pytest.mark.parametrize(("width", "height"), [(1400, 1000), (390, 844)])
def test_no_serious_accessibility_violations(browser, server: str, width: int, height: int) -> None:  # noqa: ANN001
    if not AXE.exists():
        pytest.skip("axe-core not installed: npm ci in web/ (make test does it when npm exists)")
    run = PageRun(browser, server, width=width, height=height, bypass_csp=True)
    try:
        page = run.open()
        place_preset(page, "ngon", 5)
        assert design(page) == "yes"
        page.click("#agents-details summary")
        page.click("#gain-details summary")
        found = violations(run)
        bad = [v for v in found if v["impact"] in ("serious", "critical")]
        report = "; ".join(
            f"{v['id']} ({v['impact']}): {v['help']} — {[n['target'] for n in v['nodes'][:3]]}"
            for v in bad
        )
        assert not bad, report
        others = [f"{v['id']} ({v['impact']})" for v in found if v not in bad]
        print(
            f"axe at {width}×{height}: no serious or critical violations; "
            f"others: {others or 'none'}"
        )
    finally:
        run.close()
