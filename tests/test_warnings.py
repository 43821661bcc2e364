"""No warning is silenced wholesale: pytest turns every warning into an error, and stays so.

A blanket ``warnings.simplefilter("ignore")`` (or an ``ignore`` entry in pyproject's
``filterwarnings``) would hide the next deprecation of a dependency until the release that
removes it; a filter names the category it silences, so deprecations still reach the tests.
"""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ["designer", "service", "clients/formation_client", "scripts", "benchmarks", "tests"]


def test_pytest_turns_every_warning_into_an_error():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert config["filterwarnings"] == ["error"], (
        "pyproject's filterwarnings must stay ['error']: fix the warning at its cause, or filter "
        "one category and message where it is raised"
    )


def blanket_ignores(source: str) -> list[int]:
    """Lines of ``simplefilter/filterwarnings("ignore")`` calls naming no category or message."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
            continue
        if node.func.attr not in {"simplefilter", "filterwarnings"}:
            continue
        action = node.args[0] if node.args else None
        if not (isinstance(action, ast.Constant) and action.value == "ignore"):
            continue
        # simplefilter(action, category); filterwarnings(action, message, category, ...)
        named = {kw.arg for kw in node.keywords}
        if len(node.args) < 2 and not named & {"category", "message"}:
            lines.append(node.lineno)
    return lines


def test_the_check_finds_a_blanket_ignore_and_passes_a_named_category():
    source = (
        "import warnings\n"
        "warnings.simplefilter('ignore')\n"
        "warnings.simplefilter('ignore', UserWarning)\n"
        "warnings.filterwarnings('ignore')\n"
        "warnings.filterwarnings('ignore', message='x')\n"
        "warnings.filterwarnings('ignore', category=RuntimeWarning)\n"
        "warnings.simplefilter('error')\n"
    )
    assert blanket_ignores(source) == [2, 4]


def test_no_source_file_ignores_every_warning():
    found = [
        f"{path.relative_to(ROOT)}:{line}"
        for folder in SOURCES
        for path in sorted((ROOT / folder).rglob("*.py"))
        for line in blanket_ignores(path.read_text())
    ]
    assert not found, (
        "these silence every warning, deprecations included; name the category (and message) "
        "or fix the cause: " + ", ".join(found)
    )
