"""The README's Python examples are executed exactly as printed."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCK = re.compile(r"```python\n(.*?)```(?:\s*```text\n(.*?)```)?", re.S)


def _blocks():
    return [(m.group(1), m.group(2)) for m in BLOCK.finditer(README.read_text())]


@pytest.mark.parametrize(("code", "expected"), _blocks(), ids=lambda x: (x or "")[:40])
def test_readme_example_runs_and_prints_what_the_readme_says(code, expected, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # examples that write pictures write them here
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), {"__name__": "__readme__"})
    if expected is not None:
        assert out.getvalue().strip() == expected.strip()


def test_measured_section_quotes_the_committed_benchmark_results():
    """The README's "Measured" tables are the files ``make bench`` wrote, verbatim."""
    import importlib.util

    path = README.parent / "benchmarks" / "publish.py"
    spec = importlib.util.spec_from_file_location("publish", path)
    assert spec is not None and spec.loader is not None
    publish = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(publish)
    _, section, _ = publish.split(README.read_text(encoding="utf-8"))
    assert section.rstrip("\n") == publish.render().rstrip("\n"), (
        "README.md's Measured section differs from benchmarks/results: run "
        "`python benchmarks/publish.py`"
    )
