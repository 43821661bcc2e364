"""The README, ``docs/library.md`` and ``docs/teams.md`` run as printed; tables as measured.

Python blocks are executed and compared with the ``text`` block after them; the
command-line block is run through ``formation_client.cli.main``; the ``curl``
request is sent to the service in-process.  ``docs/clients.md`` has its own test
(``tests/clients/test_docs.py``).
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
import re
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = (README, ROOT / "docs" / "library.md", ROOT / "docs" / "teams.md")
BLOCK = re.compile(r"```python\n(.*?)```(?:\s*```text\n(.*?)```)?", re.S)
SHELL = re.compile(r"```sh\n(.*?)```(?:\s*```text\n(.*?)```)?", re.S)
CURL = re.compile(r"curl -s -X POST http://127\.0\.0\.1:8000(/\S+) .*?-d '(.*?)'", re.S)


def _blocks():
    return [
        pytest.param(m.group(1), m.group(2), page, id=f"{page.name}:{(m.group(1) or '')[:40]}")
        for page in PAGES
        for m in BLOCK.finditer(page.read_text())
    ]


@pytest.mark.parametrize(("code", "expected", "page"), _blocks())
def test_example_runs_and_prints_what_the_page_says(code, expected, page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # examples that write pictures write them here
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(page), "exec"), {"__name__": "__readme__"})
    if expected is not None:
        assert out.getvalue().strip() == expected.strip()


def test_command_line_block_prints_what_the_readme_says(tmp_path, monkeypatch):
    from formation_client import cli

    blocks = [
        (m.group(1), m.group(2))
        for m in SHELL.finditer(README.read_text())
        if m.group(2) and m.group(1).startswith("formation-designer")
    ]
    assert len(blocks) == 1
    commands, expected = blocks[0]
    monkeypatch.chdir(tmp_path)
    printed = io.StringIO()
    for line in commands.strip().splitlines():
        words = shlex.split(line)
        target = None
        if ">" in words:
            at = words.index(">")
            words, target = words[:at], words[at + 1]
        out = io.StringIO()
        assert cli.main(words[1:], stdout=out, stderr=io.StringIO()) == 0, line
        if target is None:
            printed.write(out.getvalue())
        else:
            Path(target).write_text(out.getvalue())
    assert printed.getvalue().strip() == expected.strip()


def test_curl_request_is_answered_with_a_converging_design():
    from fastapi.testclient import TestClient

    from service.main import create_app

    requests = CURL.findall(README.read_text())
    assert requests, "the README shows one curl request"
    with TestClient(create_app()) as client:
        for path, body in requests:
            answer = client.post(path, json=json.loads(body))
            assert answer.status_code == 200, answer.text
            assert answer.json()["verification"]["converges"] is True


def _publish():
    path = ROOT / "benchmarks" / "publish.py"
    spec = importlib.util.spec_from_file_location("publish", path)
    assert spec is not None and spec.loader is not None
    publish = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(publish)
    return publish


def test_benchmarks_page_quotes_the_committed_benchmark_results():
    """``docs/benchmarks.md`` is the files ``make bench`` wrote, verbatim."""
    publish = _publish()
    assert publish.PAGE.read_text(encoding="utf-8") == publish.render(), (
        "docs/benchmarks.md differs from benchmarks/results: run `python benchmarks/publish.py`"
    )


def test_topic_pages_quote_the_committed_benchmark_results():
    publish = _publish()
    for topic, path in publish.TOPIC_PAGES.items():
        text = path.read_text(encoding="utf-8")
        assert text == publish.topic_page(topic, text), (
            f"{path.name}'s {topic} table differs from benchmarks/results: run "
            "`python benchmarks/publish.py`"
        )


def test_readme_headline_table_is_the_measured_one():
    publish = _publish()
    assert publish.readme_headline(README.read_text(encoding="utf-8")) == publish.headline(), (
        "README.md's headline table differs from benchmarks/results: run "
        "`python benchmarks/publish.py`"
    )


def test_readme_links_resolve():
    text = README.read_text()
    for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text):
        if "://" not in target:
            assert (ROOT / target).exists(), target
