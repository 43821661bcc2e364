"""``docs/clients.md`` runs exactly as printed.

Python blocks are executed and their output compared with the ``text`` block
after them (the README's convention, ``tests/test_readme.py``); the
command-line block is run through ``formation_client.cli.main`` in a
temporary folder; the JavaScript lines are taken verbatim from the Node
script the TypeScript tests run.
"""

from __future__ import annotations

import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from formation_client import cli

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "clients.md"
TEXT = DOC.read_text()
PYTHON = re.compile(r"```python\n(.*?)```(?:\s*```text\n(.*?)```)?", re.S)
SHELL = re.compile(r"```sh\n(.*?)```(?:\s*```text\n(.*?)```)?", re.S)
JS = re.compile(r"```js\n(.*?)```", re.S)


def _python_blocks():
    return [(m.group(1), m.group(2)) for m in PYTHON.finditer(TEXT)]


@pytest.mark.parametrize(("code", "expected"), _python_blocks(), ids=lambda x: (x or "")[:30])
def test_python_block_prints_what_the_doc_says(code, expected):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOC), "exec"), {"__name__": "__docs__"})
    assert expected is not None, "every Python block is followed by its output"
    assert out.getvalue().strip() == expected.strip()


def test_command_line_block_prints_what_the_doc_says(tmp_path, monkeypatch):
    blocks = [(m.group(1), m.group(2)) for m in SHELL.finditer(TEXT) if m.group(2)]
    assert len(blocks) == 1
    commands, expected = blocks[0]
    monkeypatch.chdir(tmp_path)
    printed = io.StringIO()
    for line in commands.strip().splitlines():
        words = shlex.split(line)
        assert words[0] == "formation-designer"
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
    svg = (tmp_path / "square.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg


def test_javascript_lines_are_the_node_scripts():
    source = {
        name: (ROOT / "clients/generated/typescript" / name).read_text()
        for name in ("square.mjs", "client.mjs")
    }
    lines = [line.strip() for m in JS.finditer(TEXT) for line in m.group(1).splitlines()]
    assert lines
    for line in filter(None, lines):
        assert any(line in text for text in source.values()), line
