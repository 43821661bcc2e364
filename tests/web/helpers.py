"""What the browser tests share: driving the page, reading its downloads, checking designs."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from .conftest import WAIT_MS


def design(page: Any) -> str:
    """Presses Design and waits for the verdict (or the message); returns the verdict text."""
    page.click("#design")
    page.wait_for_function(
        "() => !document.querySelector('#busy') || document.querySelector('#busy').hidden",
        timeout=WAIT_MS,
    )
    page.wait_for_selector("#converges, #message:not([hidden])", timeout=WAIT_MS)
    verdict = page.locator("#converges")
    return verdict.inner_text() if verdict.count() else ""


def message(page: Any) -> str:
    box = page.locator("#message")
    return "" if box.get_attribute("hidden") is not None else box.inner_text()


def download(page: Any, button: str) -> Path:
    with page.expect_download(timeout=WAIT_MS) as info:
        page.click(button)
    return Path(info.value.path())


def design_json(page: Any) -> dict[str, Any]:
    return json.loads(download(page, "#dl-json").read_text())


def matrix(m: dict[str, Any]) -> np.ndarray:
    """A MatrixOut of the wire (dense or coo; the page asks for JSON) as a numpy array."""
    if m.get("format") == "coo":
        out = np.zeros(m["shape"], dtype=complex)
        np.add.at(out, (m["row"], m["col"]), np.asarray(m["re"]) + 1j * np.asarray(m["im"]))
        return out
    return np.asarray(m["re"]) + 1j * np.asarray(m["im"])


def vector(v: dict[str, Any] | list[float]) -> np.ndarray:
    if isinstance(v, list):
        return np.asarray(v, dtype=complex)
    return np.asarray(v["re"]) + 1j * np.asarray(v["im"])


def pixel(page: Any, i: int, kind: str = "targets") -> tuple[float, float]:
    """Page coordinates of agent i's point on the formation canvas."""
    box = page.locator("#formation").bounding_box()
    p = page.evaluate(f"() => window.formationDesigner.pixelOf({i}, '{kind}')")
    return box["x"] + p["x"], box["y"] + p["y"]


def click_agent(page: Any, i: int) -> None:
    x, y = pixel(page, i)
    page.mouse.click(x, y)


def state(page: Any) -> dict[str, Any]:
    return page.evaluate("() => JSON.parse(JSON.stringify(window.formationDesigner.state()))")


def place_preset(page: Any, kind: str, n: int) -> None:
    page.select_option("#preset", kind)
    page.fill("#preset-n", str(n))
    page.click("#apply-preset")
