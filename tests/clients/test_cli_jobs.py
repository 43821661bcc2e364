"""``formation-designer job …`` against a real uvicorn: submit, status, wait, result, cancel."""

from __future__ import annotations

import io
import json
import re

import pytest

from formation_client.cli import main


def _run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


@pytest.mark.slow
def test_job_commands(live_server, tmp_path):
    example = tmp_path / "pentagon.json"
    code, text, _ = _run("examples", "pentagon_star")
    assert code == 0
    example.write_text(text)
    code, submitted, _ = _run("job", "submit", str(example), "--url", live_server)
    assert code == 0, submitted
    job_id = re.search(r"job ([0-9a-f]{32}) queued", submitted).group(1)
    assert f"formation-designer job wait {job_id}" in submitted
    code, waited, _ = _run("job", "wait", job_id, "--url", live_server, "--timeout", "120")
    assert code == 0 and waited.startswith("/v1/formations") and "gain" in waited
    code, status, _ = _run("job", "status", job_id, "--url", live_server)
    assert code == 0 and f"job {job_id} succeeded 100%" in status
    answer = tmp_path / "answer.json"
    code, _, _ = _run("job", "result", job_id, "--url", live_server, "--json", str(answer))
    # the full answer is the synchronous one
    code_sync, sync, _ = _run("design", str(example), "--url", live_server, "--json", "-")
    assert code == code_sync == 0
    assert json.loads(answer.read_text()) == json.loads(sync)
    # submitted and waited for in one go, with the same idempotency key twice: one job
    first = _run("job", "submit", str(example), "--url", live_server, "--idempotency-key", "k1")
    second = _run("job", "submit", str(example), "--url", live_server, "--idempotency-key", "k1")
    ids = [re.search(r"job ([0-9a-f]{32})", r[1]).group(1) for r in (first, second)]
    assert ids[0] == ids[1]
    code, cancelled, _ = _run("job", "cancel", ids[0], "--url", live_server)
    assert code == 0 and ids[0] in cancelled
    code, _, err = _run("job", "status", "0" * 32, "--url", live_server)
    assert code == 1 and "not_found" in err


def test_job_needs_an_action():
    with pytest.raises(SystemExit):
        main(["job"], stdout=io.StringIO(), stderr=io.StringIO())


def test_design_summarizes_a_link_failure_study(tmp_path):
    example = tmp_path / "study.json"
    code, text, _ = _run("examples", "pentagon_star_link_failures")
    example.write_text(text)
    code, summary, _ = _run("design", str(example), "--no-progress")
    study = json.loads(_run("design", str(example), "--no-progress", "--json", "-")[1])
    assert code == 0 and summary.startswith("/v1/studies/link-failures")
    assert (
        f"{study['agents']} agents, {study['links']} links; {study['sets']} failure sets" in summary
    )
    assert f"converging fraction {study['summary']['converging_fraction']:.3f}" in summary
