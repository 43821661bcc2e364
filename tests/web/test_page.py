"""The page at / in a real browser: team, design of every problem, convex design over drawn
links, repair, animation, downloads, a bad input, the API key, the URL, the Python snippet.

Every test also checks (in the ``run`` fixture) that the page requested nothing outside its
origin and raised no script error.  The designs the page shows are checked independently:
the downloaded closed loop's eigenvalues and formation vector are recomputed with numpy.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from tests.spectra import assert_same_spectrum

from .conftest import RESULTS, WAIT_MS, PageRun
from .helpers import (
    click_agent,
    design,
    design_json,
    download,
    matrix,
    message,
    pixel,
    place_preset,
    state,
    vector,
)

pytestmark = [pytest.mark.slow, pytest.mark.browser]


def test_place_a_team_by_clicking_dragging_and_typing(run: PageRun) -> None:
    page = run.open()
    page.click("#clear")
    box = page.locator("#formation").bounding_box()
    spots = [(0.3, 0.3), (0.7, 0.3), (0.7, 0.7), (0.3, 0.7)]
    for fx, fy in spots:
        page.mouse.click(box["x"] + fx * box["width"], box["y"] + fy * box["height"])
    agents = state(page)["agents"]
    assert len(agents) == 4
    # the picture's y axis is Im, upwards: the first two clicks (top) are above the last two
    assert agents[0]["f"]["im"] > agents[3]["f"]["im"]
    assert agents[1]["f"]["re"] > agents[0]["f"]["re"]
    assert all(a["a"] == 0 and a["b"] == 1 for a in agents)

    before = agents[2]["f"]
    x, y = pixel(page, 2)
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 40, y + 30, steps=6)
    page.mouse.up()
    after = state(page)["agents"][2]["f"]
    assert after["re"] > before["re"] and after["im"] < before["im"]

    page.click("#agents-details summary")
    target = page.locator('input[aria-label="target of agent 0"]')
    target.fill("1 - 2j")
    target.press("Tab")
    assert state(page)["agents"][0]["f"] == {"re": 1, "im": -2}
    page.locator('input[aria-label="b of agent 3"]').fill("2.5")
    page.locator('input[aria-label="b of agent 3"]').press("Tab")
    assert state(page)["agents"][3]["b"] == 2.5
    # numbers as the paper writes them: j, not 1j
    assert page.locator('input[aria-label="target of agent 0"]').input_value() == "1 - 2j"
    run.shot("team")


# (problem, topology or None, the closed loop's marginal eigenvalues, the formation's first)
PROBLEMS = [
    ("scalable", "star", [0]),
    ("scalable", "cycle", [0]),
    ("scalable", "line", [0]),
    ("scalable", "tree", [0]),
    ("rigid", None, [0, 0]),
    ("circular", None, [1j, 0]),
    ("hierarchical", "star", [0]),
]


@pytest.mark.parametrize(("problem", "topology", "marginal"), PROBLEMS)
def test_design_each_problem(
    run: PageRun, problem: str, topology: str | None, marginal: list[complex]
) -> None:
    page = run.open()
    place_preset(page, "ngon", 9 if problem == "hierarchical" else 6)
    page.select_option("#problem", problem)
    if topology:
        page.select_option("#topology", topology)
    assert design(page) == "yes", message(page)
    saved = design_json(page)
    M = matrix(saved["response"]["closed_loop"])
    f = vector(saved["response"]["formation"])
    lam = np.linalg.eigvals(M)
    scale = max(1.0, float(np.abs(M).max()))
    slow = lam[lam.real > -1e-6 * scale]
    # exactly the problem's marginal eigenvalues, every other one in the open left half plane
    assert len(slow) == len(marginal), lam
    # matched pair by pair, not sorted: the sign of a rounding-noise real part must not decide order
    assert_same_spectrum(slow, np.array(marginal, dtype=complex), atol=1e-6 * scale, rtol=1e-5)
    # and the formation is the closed loop's motion: M f = λ f for the formation's eigenvalue
    rate = marginal[0]
    assert np.linalg.norm(M @ f - rate * f) <= 1e-8 * scale * np.linalg.norm(f)
    # the graph drawn is the answer's graph (the edge count shown is the response's)
    edges = saved["response"]["graph"]["edges"]
    assert f"{len(edges)} edges" in page.locator("#verification").inner_text()
    run.shot(f"design-{problem}-{topology or 'default'}")


def reaches_all(edges: set[tuple[int, int]], root: int, n: int) -> bool:
    seen, todo = {root}, [root]
    while todo:
        u = todo.pop()
        for s, t in edges:
            if s == u and t not in seen:
                seen.add(t)
                todo.append(t)
    return len(seen) == n


def test_draw_allowed_links_and_run_the_convex_design(run: PageRun) -> None:
    page = run.open()
    place_preset(page, "ngon", 6)
    page.check('input[name="mode"][value="allowed"]')
    ring = [(i, (i + 1) % 6) for i in range(6)]
    for i, j in ring:
        click_agent(page, i)
        click_agent(page, j)
    assert sorted(tuple(sorted(p)) for p in state(page)["allowed"]) == sorted(
        tuple(sorted(p)) for p in ring
    )
    page.select_option("#topology", "custom")
    assert design(page) == "yes", message(page)
    saved = design_json(page)
    assert saved["endpoint"] == "/v1/topology/design"
    used = {(e["source"], e["target"]) for e in saved["response"]["graph"]["edges"]}
    allowed = {(i, j) for i, j in ring} | {(j, i) for i, j in ring}
    assert used and used <= allowed, used - allowed
    M = matrix(saved["response"]["closed_loop"])
    f = vector(saved["response"]["formation"])
    assert np.linalg.norm(M @ f) <= 1e-7 * np.abs(M).max() * np.linalg.norm(f)
    run.shot("convex-design")

    # a forbidden link whose removal leaves every agent reachable from agent 0, then the
    # repair: the repaired gain has an exact zero there
    source, target = next(e for e in sorted(used) if reaches_all(used - {e}, 0, 6))
    page.check('input[name="mode"][value="forbidden"]')
    click_agent(page, source)
    click_agent(page, target)
    assert state(page)["forbidden"] == [[source, target]]
    page.select_option("#p-repair", "convex")
    page.click("#repair")
    page.wait_for_selector("#verification dt:text-is('repair')", timeout=WAIT_MS)
    repaired = design_json(page)["response"]
    assert repaired["method"] == "convex"
    F = matrix(repaired["gain"])
    assert F[target, source] == 0
    assert (source, target) not in {(e["source"], e["target"]) for e in repaired["graph"]["edges"]}
    run.shot("repair")


def test_play_the_animation(run: PageRun) -> None:
    page = run.open()
    place_preset(page, "ngon", 5)
    assert design(page) == "yes"
    page.click("#random-starts")
    page.click("#simulate")
    page.wait_for_function("() => window.formationDesigner.player.framesDrawn > 0", timeout=WAIT_MS)
    assert page.locator("#time-out").inner_text() == "t = 0"
    page.click("#play")
    page.wait_for_function("() => document.querySelector('#scrub').value > 100", timeout=WAIT_MS)
    page.click("#play")  # pause
    assert page.locator("#play").get_attribute("aria-pressed") == "false"
    paused = page.locator("#time-out").inner_text()
    page.wait_for_timeout(300)
    assert page.locator("#time-out").inner_text() == paused
    page.locator("#scrub").fill("1000")
    assert page.locator("#time-out").inner_text() != paused
    assert "predicted limit" in page.locator("#sim-notes").inner_text()
    run.shot("animation")


def test_download_the_design_csv_figure_and_snippet(run: PageRun, server: str) -> None:
    page = run.open()
    place_preset(page, "ngon", 4)
    assert design(page) == "yes"
    saved = design_json(page)
    F = matrix(saved["response"]["gain"])
    # CSV: one row per nonzero F[i, j], with its real 2×2 form
    rows = download(page, "#dl-csv").read_text().strip().splitlines()
    assert rows[0].startswith("robot,listens_to,gain,")
    assert len(rows) - 1 == np.count_nonzero(F)
    for row in rows[1:]:
        cells = row.split(",")
        i, j = int(cells[0]), int(cells[1])
        re, im = float(cells[3]), float(cells[4])
        assert F[i, j] == complex(re, im)
        assert [float(c) for c in cells[5:9]] == [re, -im, im, re]
    svg = download(page, "#dl-svg").read_text()
    assert svg.startswith("<svg") and svg.count("<line") == len(saved["response"]["graph"]["edges"])
    assert download(page, "#dl-png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the Python snippet reproduces the design with the project's client
    snippet = download(page, "#dl-py").read_text()
    assert f'DesignerClient("{server}")' in snippet
    code = snippet + (
        "\nimport json, numpy as np\n"
        "g = design.gain\n"
        "G = g.toarray() if hasattr(g, 'toarray') else np.asarray(g)\n"
        "print(json.dumps({'re': G.real.tolist(), 'im': G.imag.tolist()}))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True
    )
    again = json.loads(out.stdout.strip().splitlines()[-1])
    assert np.array_equal(np.asarray(again["re"]) + 1j * np.asarray(again["im"]), F)


def test_a_bad_input_says_what_to_change(run: PageRun) -> None:
    page = run.open()
    place_preset(page, "ngon", 4)
    page.click("#agents-details summary")
    field = page.locator('input[aria-label="target of agent 0"]')
    field.fill("1 + 2x")
    field.press("Tab")
    text = message(page)
    assert "Agent 0, target" in text and "is not a number" in text and "1 + 2j" in text
    assert field.get_attribute("aria-invalid") == "true"
    run.shot("bad-input-typed")
    # a value the server refuses: its problem document, shown as is
    b = page.locator('input[aria-label="b of agent 1"]')
    b.fill("0")
    b.press("Tab")
    design(page)
    text = message(page)
    assert "b is zero at agent(s) [1]" in text and "nonzero b" in text
    assert page.locator("#converges").count() == 0
    run.shot("bad-input-server")


def test_the_link_reproduces_the_design(run: PageRun, browser) -> None:  # noqa: ANN001
    page = run.open()
    place_preset(page, "grid", 6)
    page.select_option("#problem", "circular")
    page.fill("#p-rate", "-0.5")
    page.locator("#p-rate").press("Tab")
    assert design(page) == "yes"
    first = design_json(page)["response"]
    url = page.url
    assert "#s=" in url
    other = PageRun(browser, run.base)
    try:
        page2 = other.page
        page2.goto(url)
        page2.wait_for_selector("body[data-ready=true]", state="attached")
        page2.wait_for_selector("#converges", timeout=WAIT_MS)
        assert state(page2) == state(page)
        second = design_json(page2)["response"]
        assert second["gain"] == first["gain"]
        assert not other.outside()
    finally:
        other.close()


def test_with_api_keys_the_page_asks_for_one(browser, keyed_server: str) -> None:  # noqa: ANN001
    run = PageRun(browser, keyed_server)
    try:
        page = run.open()
        assert page.locator("#key-box").is_visible()
        place_preset(page, "ngon", 4)
        design(page)
        assert "API key" in message(page)
        page.fill("#api-key", "page-test-key")
        page.locator("#api-key").press("Tab")
        assert design(page) == "yes"
        # the key is never put in the address
        assert "page-test-key" not in page.url
        run.shot("api-key")
        assert not run.outside() and not run.errors
    finally:
        run.close()


def test_phone_width(browser, server: str) -> None:  # noqa: ANN001
    run = PageRun(browser, server, width=390, height=844)
    try:
        page = run.open()
        place_preset(page, "ngon", 5)
        assert design(page) == "yes"
        width = page.evaluate("() => document.documentElement.scrollWidth")
        assert width <= 390, f"the page is {width} px wide at a 390 px viewport"
        for sel in ("#formation", "#eigen", "#motion", "#design"):
            box = page.locator(sel).bounding_box()
            assert box["x"] >= 0 and box["x"] + box["width"] <= 390, sel
        run.shot("phone")
        assert not run.outside() and not run.errors
    finally:
        run.close()


def test_2000_agent_hierarchical_design_animates(run: PageRun) -> None:
    """Frames per second of the 2000-agent animation: measured and reported, not asserted."""
    page = run.open()
    place_preset(page, "ngon", 2000)
    page.select_option("#problem", "hierarchical")
    assert design(page) == "yes", message(page)
    # a preset's team travels in the address as its name and size, not 2000 points
    assert len(page.url) < 1000, len(page.url)
    page.click("#simulate")
    page.wait_for_function("() => window.formationDesigner.player.framesDrawn > 0", timeout=WAIT_MS)
    page.select_option("#speed", "0.25")
    page.click("#play")
    measured = page.evaluate(
        """() => new Promise((done) => {
            const player = window.formationDesigner.player;
            const drawn0 = player.framesDrawn;
            let frames = 0;
            const t0 = performance.now();
            const count = (now) => {
                frames++;
                if (now - t0 < 3000) requestAnimationFrame(count);
                else done({
                    seconds: (now - t0) / 1000, frames, drawn: player.framesDrawn - drawn0,
                });
            };
            requestAnimationFrame(count);
        })"""
    )
    fps = measured["frames"] / measured["seconds"]
    drawn = measured["drawn"] / measured["seconds"]
    report = (
        f"2000-agent hierarchical animation in headless Chromium: {fps:.1f} animation frames/s, "
        f"{drawn:.1f} drawn frames/s over {measured['seconds']:.1f} s\n"
    )
    print(report)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "fps.txt").write_text(report)
    assert measured["drawn"] > 0  # it animates; how fast is reported above
    assert math.isfinite(fps)
    run.shot("hierarchical-2000")
