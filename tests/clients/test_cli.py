"""The command line ``formation-designer``: serve, examples, design, plot; help and errors."""

from __future__ import annotations

import io
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import numpy as np
import pytest

from formation_client import cli
from service.examples import EXAMPLES
from tests import paper_data as paper

ROOT = Path(__file__).resolve().parents[2]
PRINTED = 5e-5


class Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def run(*argv: str, stderr: io.StringIO | None = None) -> tuple[int, str, str]:
    out, err = io.StringIO(), stderr if stderr is not None else io.StringIO()
    code = cli.main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def square_file(tmp_path) -> Path:
    code, text, _ = run("examples", "square")
    assert code == 0
    path = tmp_path / "square.json"
    path.write_text(text)
    return path


def _decode(m) -> np.ndarray:
    return np.asarray(m["re"], float) + 1j * np.asarray(m["im"], float)


@pytest.mark.parametrize("command", [None, "serve", "examples", "design", "plot"])
def test_every_command_has_help_with_examples(command, capsys):
    with pytest.raises(SystemExit) as info:
        cli.main([command, "--help"] if command else ["--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    assert "examples:" in text and "formation-designer " in text
    if command:
        assert f"formation-designer {command}" in text


def test_examples_lists_and_prints_the_paper_examples():
    code, text, _ = run("examples")
    assert code == 0
    lines = text.splitlines()
    assert [line.split()[0] for line in lines] == [e.name for e in EXAMPLES]
    code, text, _ = run("examples", "pentagon")
    document = json.loads(text)
    example = next(e for e in EXAMPLES if e.name == "pentagon")
    assert document["endpoint"] == "/v1/assign" and document["body"] == example.body
    code, text, _ = run("examples", "pentagon", "--body")
    assert json.loads(text) == example.body
    code, _, err = run("examples", "nope")
    assert code == 2 and "formation-designer: error: no example named 'nope'" in err


def test_design_runs_an_example_locally_and_writes_the_answer(square_file, tmp_path):
    answer = tmp_path / "answer.json"
    code, text, err = run("design", str(square_file), "--json", str(answer))
    assert code == 0, err
    assert err == ""  # stderr is not a terminal: no progress line
    assert "graph: 4 agents, 6 edges, kind general, roots [3], spanning tree yes" in text
    assert "edges (source→target): 3→0, 0→1, 3→1, 0→2, 1→2, 3→2" in text
    assert f"answer written to {answer}" in text
    F = _decode(json.loads(answer.read_text())["gain"])
    np.testing.assert_allclose(F.real, paper.SQUARE_CLOSED_LOOP.real, atol=PRINTED)
    np.testing.assert_allclose(F.imag, paper.SQUARE_CLOSED_LOOP.imag, atol=PRINTED)
    # --json - writes only the answer to stdout
    code, text, _ = run("design", str(square_file), "--json", "-")
    assert code == 0 and json.loads(text)["graph"]["roots"] == [3]


def test_design_reads_a_bare_body_from_stdin(monkeypatch):
    body = next(e for e in EXAMPLES if e.name == "repair_example2").body
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(json.dumps(body).encode())))
    code, text, err = run("design", "-")  # the fields say /v1/repair
    assert code == 0, err
    assert text.startswith("/v1/repair\n")
    assert "eigenvalues: [0.0000, -1.4286, -2.0000, -3.0000, -4.0000]" in text
    assert "converges yes" in text


def test_design_prediction_with_an_explicit_endpoint(tmp_path):
    body = {"eigenvalues": paper.EXAMPLE2_EIG.tolist(), "eigenvectors": paper.EXAMPLE2_V.tolist()}
    path = tmp_path / "predict.json"
    path.write_text(json.dumps(body))
    code, text, err = run("design", str(path), "--endpoint", "predict")
    assert code == 0, err
    assert text.startswith("/v1/topology/predict\n") and "3→1" in text


def test_design_errors_are_reported_with_the_designers_names(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(
        json.dumps(
            {
                "A": [[0, 0], [0, 0]],
                "B": [[1], [0]],
                "eigenvalues": [0, -1],
                "eigenvectors": [[1, 0], [0, 1]],
            }
        )
    )
    code, _, err = run("design", str(bad))
    assert code == 1
    assert err.startswith("formation-designer: NotAchievableError (not_achievable): ")
    schema = tmp_path / "schema.json"
    schema.write_text(json.dumps({"A": [[0]], "B": [[1]], "eigenvalues": [0]}))
    code, _, err = run("design", str(schema), "--endpoint", "assign")
    assert code == 1
    assert "the request does not match the schema:\n  body.eigenvectors: Field required" in err


def test_usage_errors(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    code, _, err = run("design", str(broken))
    assert code == 2 and f"formation-designer: error: {broken} is not valid JSON" in err
    code, _, err = run("design", str(tmp_path / "missing.json"))
    assert code == 2 and "formation-designer: error: cannot read" in err
    vague = tmp_path / "vague.json"
    vague.write_text(json.dumps({"tol": 1e-9}))
    code, _, err = run("design", str(vague))
    assert code == 2 and "cannot tell which endpoint this body is for; give --endpoint" in err
    code, _, err = run("design", str(vague), "--endpoint", "nowhere")
    assert code == 2 and "unknown endpoint 'nowhere'; use a path such as /v1/assign" in err
    listed = tmp_path / "list.json"
    listed.write_text("[1, 2]")
    code, _, err = run("design", str(listed))
    assert code == 2 and "expected a JSON object (a request body or an example)" in err
    code, _, err = run("plot", str(vague), "-o", str(tmp_path / "x.gif"))
    assert code == 2 and "the picture must end in .svg, .png or .pdf" in err


def test_progress_shows_on_a_terminal_only(square_file):
    terminal = Terminal()
    code, _, err = run("design", str(square_file), stderr=terminal)
    assert code == 0
    assert "\r" in err and "design" in err and "/4 " in err
    assert err.endswith("\r\033[K")  # the line is cleared at the end
    code, _, err = run("design", str(square_file), "--no-progress", stderr=Terminal())
    assert code == 0 and err == ""


def test_progress_line_counts_stages():
    progress = cli.Progress(["read", "design", "write"], Terminal())
    progress.stage(1)
    line = progress._line(0)
    assert "2/3 design" in line and "██████░" in line


@pytest.mark.live
def test_design_and_examples_against_a_running_server(square_file, live_server):
    code, text, err = run("design", str(square_file), "--url", live_server)
    assert code == 0, err
    assert "roots [3]" in text
    code, text, _ = run("examples", "--url", live_server)
    assert code == 0 and text.split()[0] == "square"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.live
def test_serve_starts_the_service():
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("FORMATION_")}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "formation_client.cli",
            "serve",
            "--port",
            str(port),
            "--log-level",
            "warning",
        ],
        cwd=ROOT,
        env=env,
    )
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                health = httpx.get(f"http://127.0.0.1:{port}/health", timeout=2)
                if health.status_code == 200:
                    break
            except httpx.TransportError:
                pass
            assert proc.poll() is None, "formation-designer serve exited"
            assert time.monotonic() < deadline, "formation-designer serve did not come up"
            time.sleep(0.1)
        assert health.json()["status"] == "ok"
    finally:
        proc.terminate()
        proc.wait(timeout=15)


def test_console_script_is_installed():
    script = Path(sys.executable).with_name("formation-designer")
    assert script.exists(), "pip install -e . installs the formation-designer console script"
    proc = subprocess.run(
        [str(script), "--version"], capture_output=True, text=True, timeout=60, check=False
    )
    assert proc.returncode == 0 and proc.stdout.strip() == "formation-designer 0.1.0"


def test_a_result_the_summaries_do_not_know_is_printed_as_its_json():
    from dataclasses import dataclass, field

    @dataclass(frozen=True)
    class Unknown:  # a new endpoint's typed result: its decoded answer in raw
        holds: bool
        raw: dict = field(repr=False)

    raw = {"holds": False, "failing": ["ii"], "value": np.array([1.0, 2.0])}
    text = cli.summarize("/v1/new", Unknown(False, raw))
    head, body = text.split("\n", 1)
    assert head == "/v1/new"
    assert json.loads(body) == {"holds": False, "failing": ["ii"], "value": [1.0, 2.0]}
