"""``make fuzz``: schemathesis against a live uvicorn (issue 8, item 1).

Starts ``uvicorn service.main:app`` with 2 workers on a free 127.0.0.1 port
and runs ``schemathesis run`` on its ``/openapi.json`` with the examples,
coverage and fuzzing phases, a fixed seed and ``--max-examples`` generated
requests per operation.  The checks are schemathesis' own (no 5xx; status
codes, media types, headers and bodies as documented; invalid requests
refused) plus the project's (:mod:`scripts.fuzz_checks`: problem+json on every
non-validation 4xx, no internals in any answer, ``X-Request-ID``).

Prints a Markdown summary (also written to ``scripts/results/fuzz.md``) and
exits with schemathesis' status: non-zero on any failure.

    python -m scripts.fuzz [--max-examples 100] [--seed 8] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from scripts.fuzz_checks import BUILTIN_CHECKS
from scripts.server import ROOT, LiveServer, write_result

CUSTOM_CHECKS = ("problem_details", "no_internals", "request_id_header")


def run(max_examples: int, seed: int, workers: int, log: Path) -> tuple[int, dict[str, Any], float]:
    env = {"FORMATION_CONVEX_TIME_LIMIT": "5"}
    with (
        LiveServer(workers=workers, env=env, log_path=log) as server,
        tempfile.TemporaryDirectory() as tmp,
    ):
        report = Path(tmp) / "report.json"
        command = [
            str(Path(sys.executable).with_name("schemathesis")),
            "run",
            f"{server.base_url}/openapi.json",
            "--phases", "examples,coverage,fuzzing",
            "--checks", ",".join((*BUILTIN_CHECKS, *CUSTOM_CHECKS)),
            "--max-examples", str(max_examples),
            "--seed", str(seed),
            # one schemathesis worker: two threads once crashed CPython 3.11's compiler inside
            # Hypothesis ("AST constructor recursion depth mismatch"), a tool error
            "--workers", "1",
            "--continue-on-failure",
            "--request-timeout", "120",
            "--report", "json",
            "--report-json-path", str(report),
        ]  # fmt: skip
        child_env = dict(os.environ)
        child_env["SCHEMATHESIS_HOOKS"] = "scripts.fuzz_checks"
        child_env["PYTHONPATH"] = os.pathsep.join(
            filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])
        )
        start = time.perf_counter()
        code = subprocess.call(command, cwd=ROOT, env=child_env)
        elapsed = time.perf_counter() - start
        data = json.loads(report.read_text()) if report.exists() else {}
    return code, data, elapsed


def summary(data: dict[str, Any], code: int, elapsed: float, args: argparse.Namespace) -> str:
    cases = data.get("test_cases", {})
    lines = [
        "## Fuzzing (`make fuzz`)",
        "",
        f"schemathesis {data.get('schemathesis_version', '?')} against uvicorn with "
        f"{args.workers} workers on 127.0.0.1; phases examples, coverage, fuzzing; "
        f"seed {args.seed}, up to {args.max_examples} generated requests per operation and phase; "
        f"{platform.machine()}, {os.cpu_count()} cores, load average "
        f"{os.getloadavg()[0]:.1f} at the end (the machine is shared).",
        "",
        f"**{cases.get('generated', 0)} requests** to "
        f"{data.get('operations', {}).get('tested', 0)} operations in {elapsed:.0f} s: "
        f"**{len(data.get('failures', []))} failure kinds**, "
        f"{len(data.get('errors', []))} errors of the tool; exit code {code}.",
        "",
        "Checks: " + ", ".join(f"`{c}`" for c in (*BUILTIN_CHECKS, *CUSTOM_CHECKS)) + ".",
        "",
        "| operation | examples (accepted / refused) | coverage (accepted / refused) | "
        "fuzzing (accepted / refused) |",
        "|---|---|---|---|",
    ]
    rates = data.get("valid_rates", {})
    for operation in sorted(rates):
        cells = []
        for phase in ("examples", "coverage", "fuzzing"):
            r = rates[operation].get(phase)
            cells.append(f"{r['accepted']} / {r['rejected']}" if r else "–")
        lines.append(f"| `{operation}` | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Accepted: a 2xx answer; refused: a 4xx (invalid or undesignable input, as documented).",
    ]
    if data.get("failures"):
        lines += ["", "| failure | code | count | operations |", "|---|---|---|---|"]
        for failure in data["failures"]:
            ops = ", ".join(f"`{o}`" for o in failure.get("operations", []))
            lines.append(f"| {failure['title']} | {failure['code']} | {failure['count']} | {ops} |")
    warnings = {k: v for k, v in data.get("warnings", {}).items() if v}
    if warnings:
        lines += [
            "",
            "schemathesis warnings: "
            + "; ".join(f"{k}: {', '.join(v)}" for k, v in warnings.items()),
        ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-examples", type=int, default=100)
    parser.add_argument("--seed", type=int, default=8)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "uvicorn.log"
        code, data, elapsed = run(args.max_examples, args.seed, args.workers, log)
        server_errors = [
            line for line in log.read_text(errors="replace").splitlines() if "Traceback" in line
        ]
    text = summary(data, code, elapsed, args)
    if server_errors:
        text += f"\nThe server logged {len(server_errors)} tracebacks.\n"
    print(text)
    path = write_result("fuzz", text)
    print(f"written to {path.relative_to(ROOT)}")
    if not data:
        print("schemathesis wrote no report", file=sys.stderr)
        return 2
    return 1 if code or server_errors or data.get("failures") or data.get("errors") else 0


if __name__ == "__main__":
    raise SystemExit(main())
