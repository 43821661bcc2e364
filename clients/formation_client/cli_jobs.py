"""``formation-designer job submit|status|wait|cancel|result``: jobs of a running server.

A job is a request answered in the background by the server's ``/v1/jobs`` (docs/jobs.md):
``submit`` posts a request file as ``design`` reads it and prints the job's id; ``wait``
follows it with a progress line on a terminal and prints the same summary as ``design``;
``status``, ``cancel`` and ``result`` do what they say.  The commands talk to ``--url``
(default the local ``formation-designer serve``).  The helpers this module needs from
:mod:`formation_client.cli` (reading a request, summaries) are handed in (:class:`Tools`),
so it does not import that module.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import IO, Any

from . import _jobs as jobs
from ._client import DEFAULT_BASE_URL, DesignerClient
from ._endpoints import Call
from ._table import parse_for

__all__ = ["Tools", "add_parser", "run"]

_EPILOG = f"""\
examples:
  formation-designer serve &                                 # a server with its job runner
  formation-designer examples pentagon_star_link_failures > study.json
  formation-designer job submit study.json                   # prints the job's id
  formation-designer job wait 5f0c…                          # progress line, then a summary
  formation-designer job status 5f0c…
  formation-designer job result 5f0c… --json out.json        # the full answer
  formation-designer job cancel 5f0c…
  formation-designer job submit study.json --wait --url {DEFAULT_BASE_URL}
"""


@dataclass(frozen=True)
class Tools:
    """What the job commands use of the command line module."""

    load_request: Callable[[str, str | None], tuple[str, dict[str, Any]]]
    summarize: Callable[[str, Any], str]
    api_key: Callable[[argparse.Namespace], str | None]
    write_json: Callable[[Any, str, IO[str]], None]
    api_key_option: Callable[[argparse.ArgumentParser], None]


def add_parser(sub: Any, tools: Tools) -> None:
    """The ``job`` command and its five subcommands."""
    fmt = argparse.RawDescriptionHelpFormatter
    job = sub.add_parser(
        "job",
        help="submit a request as a job of a running server, follow it, fetch its answer",
        description="Jobs of a running server (POST /v1/jobs, docs/jobs.md).",
        epilog=_EPILOG,
        formatter_class=fmt,
    )
    actions = job.add_subparsers(dest="job_command", metavar="ACTION")
    actions.required = True

    def server(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--url", default=DEFAULT_BASE_URL, help=f"the server (default {DEFAULT_BASE_URL})"
        )
        tools.api_key_option(p)

    submit = actions.add_parser("submit", help="submit FILE.json as a job; print its id")
    submit.add_argument("file", metavar="FILE.json", help="request body or example (- for stdin)")
    submit.add_argument("--endpoint", help="the endpoint of a bare body (as for design)")
    submit.add_argument("--idempotency-key", help="the same key returns the same job")
    submit.add_argument("--wait", action="store_true", help="then wait and summarize")
    for name, p in (("submit", submit),) + tuple(
        (n, actions.add_parser(n, help=h))
        for n, h in (
            ("status", "where a job is"),
            ("wait", "wait for a job (progress line on a terminal), then summarize"),
            ("cancel", "cancel a job"),
            ("result", "a finished job's answer, summarized (--json: in full)"),
        )
    ):
        if name != "submit":
            p.add_argument("id", help="the job's id")
        server(p)
        if name in ("submit", "wait", "result"):
            p.add_argument(
                "--json", metavar="OUT.json", help="write the full answer (- for stdout)"
            )
        if name in ("submit", "wait"):
            p.add_argument("--no-progress", action="store_true", help="no progress line")
            p.add_argument("--timeout", type=float, help="give up waiting after this many seconds")


def _status_line(status: jobs.JobStatus) -> str:
    line = f"job {status.id} {status.status} {status.fraction:.0%} ({status.endpoint})"
    detail = status.message or status.stage
    if detail:
        line += f": {detail}"
    if status.elapsed_seconds is not None:
        line += f", {status.elapsed_seconds:.1f} s"
    if status.error:
        line += f"\n  error {status.error.get('code')}: {status.error.get('detail')}"
    return line


def _answer(client: DesignerClient, job: jobs.Job, args: argparse.Namespace, out: IO[str],
            tools: Tools) -> int:  # fmt: skip
    raw = client._send(jobs.result_call(job.id, lambda data: data))
    if args.json is not None:
        tools.write_json(raw, args.json, out)
    if args.json != "-":
        out.write(tools.summarize(job.endpoint, parse_for(job.endpoint)(raw)) + "\n")
        if args.json is not None:
            out.write(f"answer written to {args.json}\n")
    return 0


def _wait(client: DesignerClient, job: jobs.Job, args: argparse.Namespace, out: IO[str],
          err: IO[str], tools: Tools) -> int:  # fmt: skip
    status = job.status()
    line = jobs._ProgressLine(not args.no_progress, err)
    waited = 0.0
    delay = 0.2
    try:
        while not status.done:
            line.show(status)
            if args.timeout is not None and waited >= args.timeout:
                out.write(_status_line(status) + "\n")
                return 3
            time.sleep(delay)
            waited += delay
            delay = min(delay * 1.5, 2.0)
            status = job.status()
        line.show(status)
    finally:
        line.close()
    if status.status != "succeeded":
        out.write(_status_line(status) + "\n")
        if status.status == "cancelled":
            return 1
    return _answer(client, job, args, out, tools)


def run(args: argparse.Namespace, out: IO[str], err: IO[str], tools: Tools) -> int:
    """Run ``job ACTION``; exit status 0, 1 (refused, failed, cancelled) or 3 (timed out)."""
    with DesignerClient(args.url, api_key=tools.api_key(args)) as client:
        if args.job_command == "submit":
            endpoint, body = tools.load_request(args.file, args.endpoint)
            call: Call[Any] = Call("POST", endpoint, dict(body), parse_for(endpoint))
            status = client._send(jobs.submit_call(call, args.idempotency_key))
            job = jobs.Job(client, status, call.parse)
            if not args.wait:
                out.write(_status_line(status) + "\n")
                out.write(f"follow it: formation-designer job wait {job.id}\n")
                return 0
            return _wait(client, job, args, out, err, tools)
        job = client.job(args.id)
        if args.job_command == "status":
            out.write(_status_line(job.last) + "\n")
            return 0
        if args.job_command == "cancel":
            out.write(_status_line(job.cancel()) + "\n")
            return 0
        if args.job_command == "wait":
            return _wait(client, job, args, out, err, tools)
        return _answer(client, job, args, out, tools)
