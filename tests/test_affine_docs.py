"""``docs/affine.md`` runs as printed: each Python block's output equals the text block after it."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

PAGE = Path(__file__).resolve().parents[1] / "docs" / "affine.md"
BLOCK = re.compile(r"```python\n(.*?)```(?:\s*```text\n(.*?)```)?", re.S)


@pytest.mark.parametrize(
    ("code", "expected"), [(m.group(1), m.group(2)) for m in BLOCK.finditer(PAGE.read_text())]
)
def test_affine_page_runs_as_printed(
    code: str, expected: str | None, tmp_path, monkeypatch
) -> None:
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(PAGE), "exec"), {"__name__": "__docs__"})
    if expected is not None:
        assert out.getvalue().strip() == expected.strip()
