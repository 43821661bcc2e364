"""The settings table of ``docs/service.md`` cannot drift from the code.

Every field of ``service.settings.Settings`` must have a row
``| `FORMATION_<NAME>` | <default> | <meaning> |`` whose default is the
field's default as the code has it, and every row must name a field.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
from pydantic import SecretStr

from service.settings import ENV_PREFIX, Settings

ROOT = Path(__file__).resolve().parents[2]
ROW = re.compile(r"^\| `(FORMATION_[A-Z0-9_]+)` \| ([^|]+?) \| ([^|]+?) \|$", re.M)


def _section(text: str, heading: str, end: str) -> str:
    start = text.index(heading)
    stop = text.index(end, start + len(heading))
    return text[start:stop]


def _tables() -> dict[str, str]:
    service = (ROOT / "docs/service.md").read_text()
    return {"docs/service.md": _section(service, "## Settings", "\n## ")}


def _rows(section: str) -> dict[str, tuple[str, str]]:
    rows: dict[str, tuple[str, str]] = {}
    for variable, default, meaning in ROW.findall(section):
        assert variable not in rows, f"{variable} is listed twice"
        rows[variable] = (default.strip(), meaning.strip())
    return rows


def _documented(default: str) -> Any:
    """The default as the table prints it: a number (first word), ``unset`` or ``empty``."""
    if default == "unset":
        return None
    if default == "empty":
        return ""
    if default in ("true", "false"):
        return default == "true"
    first = default.split()[0]
    try:
        return float(first)
    except ValueError:
        return first.strip("`")


def _coded(value: Any) -> Any:
    if isinstance(value, SecretStr):
        value = value.get_secret_value()
    if isinstance(value, bool) or not isinstance(value, int | float):
        return value
    return float(value)


@pytest.mark.parametrize("where", ["docs/service.md"])
def test_every_setting_is_documented_with_its_default(where):
    rows = _rows(_tables()[where])
    fields = Settings.model_fields
    expected = {ENV_PREFIX + name.upper(): name for name in fields}
    missing = sorted(set(expected) - set(rows))
    assert not missing, f"{where}: settings missing from the table: {missing}"
    stale = sorted(set(rows) - set(expected))
    assert not stale, f"{where}: rows for settings that do not exist: {stale}"
    for variable, name in expected.items():
        default, meaning = rows[variable]
        assert _documented(default) == _coded(fields[name].default), (where, variable, default)
        assert len(meaning) >= 10, (where, variable, "says what it does")


def test_the_check_reads_defaults_as_printed():
    section = (
        "| `FORMATION_A` | 268435456 (256 MiB) | largest body |\n| `FORMATION_B` | unset | keys |\n"
    )
    rows = _rows(section)
    assert _documented(rows["FORMATION_A"][0]) == _coded(256 * 2**20)
    assert _documented(rows["FORMATION_B"][0]) is None
    assert _documented("empty") == "" and _documented("30") == _coded(30.0)
    assert _documented("2000") != _coded(2001)
