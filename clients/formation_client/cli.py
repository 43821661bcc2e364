"""``formation-designer``: serve the API, list the paper's examples, design and plot locally.

Commands (``formation-designer COMMAND --help`` shows each one's options and examples):

* ``serve`` — run the REST service with uvicorn (what ``make serve`` runs);
* ``examples [NAME]`` — list the paper's worked examples, or print one as JSON;
* ``design FILE.json`` — run a request body through the service in-process (no
  server needed; ``--url`` sends it to a running one) and print a summary, or
  write the answer as JSON;
* ``plot FILE.json -o out.svg|png`` — the same, then draw the communication
  graph and, when the answer has one, the trajectory;
* ``job submit|status|wait|cancel|result`` — jobs of a running server
  (:mod:`formation_client.cli_jobs`).

``FILE.json`` is either an example as ``examples NAME`` prints it (``{"name",
"endpoint", "body", …}``) or a bare request body, whose endpoint is given with
``--endpoint`` (or recognised from its fields).  Long work shows a progress
line on a terminal (stderr) and nothing when stderr is piped.

A server started with ``FORMATION_API_KEYS`` wants one of its keys: give it
with ``--api-key KEY`` or in the environment variable ``FORMATION_API_KEY``
(the option wins); it is sent as ``Authorization: Bearer KEY`` with every
request to ``--url``.  In-process runs need no key.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
import orjson
import scipy.sparse as sp

from . import __version__, cli_jobs
from . import types as t
from ._affine import PATH as AFFINE_PATH
from ._client import DEFAULT_BASE_URL, DesignerClient
from ._endpoints import Call
from ._table import ENDPOINT_NAMES, REPLAYABLE, parse_for
from .cli_summary import summarize
from .errors import APIStatusError, FormationClientError, RequestValidationError

__all__ = ["main", "build_parser", "ENDPOINT_NAMES", "CommandError", "API_KEY_ENV"]

#: environment variable with the API key sent to ``--url`` (``--api-key`` wins)
API_KEY_ENV = "FORMATION_API_KEY"


class CommandError(Exception):
    """A command-line mistake: printed as ``formation-designer: error: …``, exit status 2."""


# --------------------------------------------------------------------------- progress


class Progress:
    """A one-line progress display on a terminal: stage k/N, a spinner and the elapsed time.

    Writes nothing unless ``stream`` is a terminal (``isatty()``), so output
    piped to a file or another program stays clean.
    """

    FRAMES = "⠋⠙⠹⠸⠼⠴⠦⠧⠇⠏"

    def __init__(
        self,
        stages: Sequence[str],
        stream: IO[str] | None = None,
        *,
        enabled: bool = True,
        interval: float = 0.1,
    ) -> None:
        self.stages = list(stages)
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.active = enabled and callable(isatty) and bool(isatty())
        self.interval = interval
        self._stage = 0
        self._start = time.monotonic()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._lock = threading.Lock()

    def __enter__(self) -> Progress:
        if self.active:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._thread is not None:
            self._stop.set()
            self._thread.join()
            with self._lock:
                self.stream.write("\r\033[K")
                self.stream.flush()

    def stage(self, index: int) -> None:
        """Move to stage ``index`` (0-based)."""
        self._stage = index
        self._draw()

    def _line(self, frame: int) -> str:
        done = self._stage
        width = 20
        filled = width * done // max(1, len(self.stages))
        bar = "█" * filled + "░" * (width - filled)
        name = self.stages[min(done, len(self.stages) - 1)]
        elapsed = time.monotonic() - self._start
        spin = self.FRAMES[frame % len(self.FRAMES)]
        return f"\r{spin} [{bar}] {done + 1}/{len(self.stages)} {name}  {elapsed:5.1f} s"

    def _draw(self, frame: int = 0) -> None:
        if not self.active:
            return
        with self._lock:
            self.stream.write(self._line(frame) + "\033[K")
            self.stream.flush()

    def _run(self) -> None:
        frame = 0
        while not self._stop.wait(self.interval):
            frame += 1
            self._draw(frame)


# --------------------------------------------------------------------------- requests


def _read_json(path: str) -> Any:
    try:
        raw = sys.stdin.buffer.read() if path == "-" else Path(path).read_bytes()
    except OSError as err:
        raise CommandError(f"cannot read {path}: {err.strerror or err}") from err
    try:
        return orjson.loads(raw)
    except orjson.JSONDecodeError as err:
        raise CommandError(f"{path} is not valid JSON: {err}") from err


def _endpoint_path(name: str) -> str:
    if name.startswith("/"):
        return name
    if name in ENDPOINT_NAMES:
        return ENDPOINT_NAMES[name]
    names = ", ".join(ENDPOINT_NAMES)
    raise CommandError(
        f"unknown endpoint {name!r}; use a path such as /v1/assign or one of: {names}."
    )


def infer_endpoint(body: Mapping[str, Any]) -> str | None:
    """The endpoint a bare request body is for, when its fields say so unambiguously."""
    keys = set(body)
    if "positions" in keys:
        return AFFINE_PATH
    if "forbidden" in keys and "gain" in keys:
        return "/v1/repair"
    if {"A", "B", "eigenvalues", "eigenvectors"} <= keys:
        return "/v1/assign"
    if (
        keys <= {"eigenvalues", "eigenvectors", "block_sizes", "tol"}
        and {"eigenvalues", "eigenvectors"} <= keys
    ):
        return "/v1/topology/predict"
    if "groups" in keys or "group_size" in keys:
        return "/v1/hierarchical"
    if "agents" in keys and "formation" in keys:
        if "size" in keys:
            return "/v1/formations/rigid"
        if "rate" in keys:
            return "/v1/formations/circular"
        if not keys & {"allowed_edges", "forbidden_edges", "zeros", "x0"}:
            return "/v1/formations"
    return None


def load_request(path: str, endpoint: str | None) -> tuple[str, dict[str, Any]]:
    """``(endpoint, body)`` from an example file or a bare body (``--endpoint`` wins)."""
    document = _read_json(path)
    if not isinstance(document, dict):
        raise CommandError(f"{path}: expected a JSON object (a request body or an example).")
    found: str | None
    if "body" in document and "endpoint" in document and isinstance(document["body"], dict):
        body, found = document["body"], str(document["endpoint"])
    else:
        body, found = document, infer_endpoint(document)
    chosen = _endpoint_path(endpoint) if endpoint else found
    if chosen is None:
        raise CommandError(
            f"{path}: cannot tell which endpoint this body is for; give --endpoint (one of "
            f"{', '.join(ENDPOINT_NAMES)}) or use an example file (formation-designer "
            "examples NAME > FILE.json)."
        )
    return chosen, body


def _api_key(args: argparse.Namespace) -> str | None:
    """``--api-key``, else ``$FORMATION_API_KEY``, else none."""
    key = getattr(args, "api_key", None)
    if key is None:
        key = os.environ.get(API_KEY_ENV) or None
    return key


def _client(url: str | None, api_key: str | None) -> DesignerClient:
    """A client of the server at ``url``, or of the service in this process."""
    if url is None:
        return DesignerClient.local(api_key=api_key)
    return DesignerClient(url, api_key=api_key)


def run_request(
    endpoint: str,
    body: Mapping[str, Any],
    *,
    url: str | None,
    progress: Progress,
    api_key: str | None = None,
) -> tuple[Any, dict[str, Any]]:
    """Send ``body`` to ``endpoint`` (in-process unless ``url``): ``(typed result, raw JSON)``.

    ``api_key`` is sent as ``Authorization: Bearer <key>`` (a server with
    ``FORMATION_API_KEYS`` wants one).
    """
    with _client(url, api_key) as client:
        progress.stage(1)
        raw = client._send(_raw_call(endpoint, body))
    progress.stage(2)
    return parse_for(endpoint)(raw), raw


def _raw_call(endpoint: str, body: Mapping[str, Any]) -> Call[Any]:
    """POST ``body`` as it is, answered with the undecoded JSON document."""
    return Call("POST", endpoint, dict(body), lambda data: data)


# --------------------------------------------------------------------------- plots


def _formation_guess(endpoint: str, body: Mapping[str, Any], result: Any) -> np.ndarray | None:
    """Where to draw the agents: the formation f of the answer or of the request."""
    from ._wire import decode_array, decode_matrix

    f = getattr(result, "formation", None)
    if f is not None:
        return np.asarray(f, complex)
    if "formation" in body:
        return np.asarray(decode_array(body["formation"]), complex)
    if "eigenvectors" in body and "eigenvalues" in body:
        lam = np.asarray(decode_array(body["eigenvalues"]), complex).ravel()
        decoded: Any = decode_matrix(body["eigenvectors"])
        V = decoded.toarray() if sp.issparse(decoded) else np.asarray(decoded)
        zero = np.flatnonzero(np.abs(lam) <= 1e-12)
        if zero.size >= 1:
            return np.asarray(V[:, zero[0]], complex)
    return None


def _trajectory_of(result: Any) -> t.Trajectory | None:
    if isinstance(result, t.Trajectory):
        return result
    return getattr(result, "trajectory", None)


#: more agents than this are drawn as a graph only (paths would be a blur)
MAX_DRAWN_PATHS = 200


def default_initial_state(n: int, seed: int) -> np.ndarray:
    """Reproducible initial positions: n points uniform in the square [−2, 2]²."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-2, 2, n) + 1j * rng.uniform(-2, 2, n)


def default_horizon(result: Any) -> float:
    """Six time constants of the slowest decaying mode (at most 100)."""
    lam = np.asarray(getattr(result, "eigenvalues", np.zeros(0)), complex).ravel()
    rates = -lam.real[lam.real < -1e-9]
    slowest = float(rates.min()) if rates.size else 1.0
    return float(min(100.0, 6.0 / slowest))


def _drawn_graph(graph: t.Graph, closed_loop: Any) -> Any:
    import designer

    tolerance = graph.tolerance or 1e-9
    if closed_loop is not None and closed_loop.shape[0] == graph.n:
        return designer.graph_of(closed_loop, tol=tolerance)
    # a prediction, or a team (the closed loop is over states, the graph between agents):
    # the graph's own edges
    M = sp.coo_array(
        (
            graph.weights if graph.edges else np.zeros(0),
            ([e.target for e in graph.edges], [e.source for e in graph.edges]),
        ),
        shape=(graph.n, graph.n),
    )
    return designer.graph_of(sp.csr_array(M), tol=tolerance)


def draw(
    endpoint: str,
    body: Mapping[str, Any],
    result: Any,
    out: Path,
    *,
    trajectory: t.Trajectory | None = None,
    title: str | None = None,
) -> Path:
    """Draw the graph and/or the trajectory of a result into ``out`` (svg, png or pdf)."""
    import designer
    from designer import plot as dplot

    graph = getattr(result, "graph", None)
    trajectory = trajectory if trajectory is not None else _trajectory_of(result)
    if graph is None and trajectory is None:
        raise CommandError(f"{endpoint} answers have neither a graph nor a trajectory to draw.")
    design_body = body.get("design", {}).get("body", body) if endpoint == "/v1/simulate" else body
    positions = _formation_guess(endpoint, design_body, result)
    n = graph.n if graph is not None else int(trajectory.states.shape[1])  # type: ignore[union-attr]
    if positions is not None and positions.shape != (n,):
        positions = None
    panels = (graph is not None) + (trajectory is not None)
    fig, axes = dplot.subplots(1, panels, figsize=(5.5 * panels, 4.8))
    column = 0
    if trajectory is not None:
        traj = designer.Trajectory(
            times=trajectory.times,
            states=trajectory.states,
            method=trajectory.method or "service",
            problem=trajectory.problem,
            target=trajectory.target or "",
            target_distance=float(trajectory.target_distance or 0.0),
            limit=trajectory.limit,
            limit_distance=trajectory.limit_distance,
            initial_state=trajectory.states[0],
            formation=positions,
        )
        dplot.trajectories(traj, ax=axes[0, column], title="trajectories", legend=n <= 10)
        column += 1
    if graph is not None:
        dplot.topology(
            _drawn_graph(graph, getattr(result, "closed_loop", None)),
            positions,
            ax=axes[0, column],
            title="communication graph",
            weights=graph.n <= 6,
        )
    if title:
        fig.suptitle(title)
    return Path(dplot.save(fig, out))


# --------------------------------------------------------------------------- commands


def _cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from service.connections import connection_settings, uvicorn_options

    # read deadlines, keep-alive timeout and connection caps from the FORMATION_* settings
    uvicorn.run(
        "service.main:app",
        host=args.host,
        port=args.port,
        workers=args.workers,
        log_level=args.log_level,
        **uvicorn_options(connection_settings()),
    )
    return 0


def _local_examples() -> list[t.Example]:
    from service.examples import EXAMPLES

    return [t.Example(e.name, e.description, e.endpoint, e.body) for e in EXAMPLES]


def _cmd_examples(args: argparse.Namespace, out: IO[str]) -> int:
    if args.url:
        with _client(args.url, _api_key(args)) as client:
            examples = client.examples()
    else:
        examples = _local_examples()
    if args.name is None:
        width = max(len(e.name) for e in examples)
        for e in examples:
            out.write(f"{e.name:<{width}}  {e.endpoint:<22}  {e.description}\n")
        return 0
    found = [e for e in examples if e.name == args.name]
    if not found:
        names = ", ".join(e.name for e in examples)
        raise CommandError(f"no example named {args.name!r}; the examples are: {names}.")
    e = found[0]
    document: Any = (
        e.body
        if args.body
        else {"name": e.name, "description": e.description, "endpoint": e.endpoint, "body": e.body}
    )
    out.write(json.dumps(document, indent=2, ensure_ascii=False) + "\n")
    return 0


def _write_json(raw: Any, target: str, out: IO[str]) -> None:
    text = orjson.dumps(raw, option=orjson.OPT_INDENT_2).decode()
    if target == "-":
        out.write(text + "\n")
    else:
        Path(target).write_text(text + "\n")


def _cmd_design(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    endpoint, body = load_request(args.file, args.endpoint)
    stages = ["read request", "design", "decode answer", "write"]
    with Progress(stages, err, enabled=not args.no_progress) as progress:
        result, raw = run_request(
            endpoint, body, url=args.url, progress=progress, api_key=_api_key(args)
        )
        progress.stage(3)
        if args.json is not None:
            _write_json(raw, args.json, out)
    if args.json != "-":
        out.write(summarize(endpoint, result) + "\n")
        if args.json is not None:
            out.write(f"answer written to {args.json}\n")
    return 0


def _simulation_body(
    endpoint: str, body: Mapping[str, Any], result: Any, args: argparse.Namespace
) -> dict[str, Any]:
    """A /v1/simulate request for the design ``body`` made, from default or given options."""
    design = {k: v for k, v in body.items() if k not in ("simulate", "render", "encoding")}
    n = result.graph.n
    x0 = default_initial_state(n, args.seed)
    return {
        "design": {"endpoint": endpoint, "body": design},
        "x0": {"re": x0.real.tolist(), "im": x0.imag.tolist()},
        "t_final": args.t_final if args.t_final is not None else default_horizon(result),
        "samples": args.samples,
    }


def _cmd_plot(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    suffix = Path(args.output).suffix.lower().lstrip(".")
    if suffix not in ("svg", "png", "pdf"):
        raise CommandError(f"-o {args.output}: the picture must end in .svg, .png or .pdf.")
    endpoint, body = load_request(args.file, args.endpoint)
    if endpoint == AFFINE_PATH:
        raise CommandError(
            "plot draws planar designs; for a 2-D/3-D affine formation use "
            "designer.plot.formation3d (docs/affine.md), or `design` for a summary."
        )
    stages = ["read request", "design", "decode answer", "simulate", "draw"]
    with Progress(stages, err, enabled=not args.no_progress) as progress:
        result, _ = run_request(
            endpoint, body, url=args.url, progress=progress, api_key=_api_key(args)
        )
        trajectory = _trajectory_of(result)
        graph = getattr(result, "graph", None)
        if (
            trajectory is None
            and args.simulate
            and endpoint in REPLAYABLE
            and graph is not None
            and graph.n <= MAX_DRAWN_PATHS
        ):
            progress.stage(3)
            simulation, _ = run_request(
                "/v1/simulate",
                _simulation_body(endpoint, body, result, args),
                url=args.url,
                progress=progress,
                api_key=_api_key(args),
            )
            trajectory = simulation.trajectory
        progress.stage(4)
        path = draw(
            endpoint, body, result, Path(args.output), trajectory=trajectory, title=args.title
        )
    drawn = ["trajectory"] if trajectory is not None else []
    drawn += ["graph"] if graph is not None else []
    out.write(f"picture written to {path} ({' and '.join(drawn)})\n")
    return 0


# --------------------------------------------------------------------------- parser

_EPILOG_MAIN = """\
examples:
  formation-designer serve --port 8000
  formation-designer examples
  formation-designer examples square > square.json
  formation-designer design square.json
  formation-designer plot square.json -o square.svg
"""

_EPILOG_SERVE = """\
examples:
  formation-designer serve                      # http://127.0.0.1:8000, docs at /docs
  formation-designer serve --host 0.0.0.0 --port 9000 --workers 2
  FORMATION_MAX_DENSE_AGENTS=1000 formation-designer serve   # limits from FORMATION_*
  FORMATION_API_KEYS=k-2f9c81,k-77ab03 formation-designer serve   # Bearer keys required
                                                # (every endpoint except /health)
"""

_EPILOG_EXAMPLES = """\
examples:
  formation-designer examples                   # name, endpoint and description of each
  formation-designer examples square            # one example as JSON (endpoint and body)
  formation-designer examples square --body     # only the request body
  formation-designer examples --url http://127.0.0.1:8000   # ask a running server
  formation-designer examples --url http://127.0.0.1:8000 --api-key k-2f9c81
"""

_EPILOG_DESIGN = """\
FILE.json is an example as `formation-designer examples NAME` prints it, or a bare
request body (then --endpoint, unless its fields make the endpoint plain).

examples:
  formation-designer examples pentagon > pentagon.json
  formation-designer design pentagon.json                 # summary on stdout
  formation-designer design pentagon.json --json out.json # and the full answer
  formation-designer design body.json --endpoint repair
  formation-designer design pentagon.json --url http://127.0.0.1:8000
  FORMATION_API_KEY=k-2f9c81 formation-designer design pentagon.json --url http://127.0.0.1:8000
  formation-designer examples square --body | formation-designer design - --endpoint assign
"""

_EPILOG_PLOT = """\
Draws the agents' paths from reproducible random initial positions (through
/v1/simulate, or the trajectory the body asked for with "simulate") and the
communication graph (arrows source → target, agents at the formation's points).

examples:
  formation-designer examples square > square.json
  formation-designer plot square.json -o square.svg
  formation-designer plot square.json -o square.png --title "Example 1(i)"
  formation-designer examples hierarchical_decagon > h.json
  formation-designer plot h.json -o h.svg --t-final 8 --seed 3
  formation-designer plot h.json -o h-graph.svg --no-simulate
"""


def _api_key_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--api-key",
        metavar="KEY",
        help="API key for a --url server started with FORMATION_API_KEYS, sent as "
        f"'Authorization: Bearer KEY' (default: ${API_KEY_ENV})",
    )


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE.json", help="request body or example (- for stdin)")
    p.add_argument(
        "--endpoint", "-e", help="endpoint path or short name: " + ", ".join(ENDPOINT_NAMES)
    )
    p.add_argument("--url", help=f"send to a running server instead (e.g. {DEFAULT_BASE_URL})")
    _api_key_option(p)
    p.add_argument("--no-progress", action="store_true", help="no progress line on a terminal")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (every command with ``--help`` and examples)."""
    fmt = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="formation-designer",
        description="Formation-control gains by eigenstructure assignment (Motoyama & Cai): "
        "serve the REST API, or design and plot locally.",
        epilog=_EPILOG_MAIN,
        formatter_class=fmt,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    serve = sub.add_parser(
        "serve",
        help="run the REST service (uvicorn)",
        epilog=_EPILOG_SERVE,
        formatter_class=fmt,
        description="Run the REST service with uvicorn.",
    )
    serve.add_argument("--host", default=os.environ.get("HOST", "127.0.0.1"))
    serve.add_argument("--port", type=int, default=int(os.environ.get("PORT", "8000")))
    serve.add_argument("--workers", type=int, default=1)
    serve.add_argument(
        "--log-level", default="info", choices=["critical", "error", "warning", "info", "debug"]
    )

    examples = sub.add_parser(
        "examples",
        help="list the paper's examples or print one",
        epilog=_EPILOG_EXAMPLES,
        formatter_class=fmt,
        description="The paper's worked examples as request bodies.",
    )
    examples.add_argument("name", nargs="?", help="print this example as JSON")
    examples.add_argument("--body", action="store_true", help="print only the request body")
    examples.add_argument("--url", help="ask a running server instead of the local list")
    _api_key_option(examples)

    design = sub.add_parser(
        "design",
        help="run a request body locally and summarize",
        epilog=_EPILOG_DESIGN,
        formatter_class=fmt,
        description="Run a request body through the service in-process "
        "(no server needed) and print what came back.",
    )
    _common(design)
    design.add_argument(
        "--json",
        metavar="OUT.json",
        help="also write the full answer as JSON (- for stdout, then no summary)",
    )

    plot = sub.add_parser(
        "plot",
        help="design locally and draw the graph and trajectory",
        epilog=_EPILOG_PLOT,
        formatter_class=fmt,
        description="Run a request body locally and draw the result.",
    )
    _common(plot)
    plot.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT.svg|png",
        help="picture file (.svg, .png or .pdf)",
    )
    plot.add_argument("--title", help="figure title")
    plot.add_argument(
        "--no-simulate",
        dest="simulate",
        action="store_false",
        help="draw the graph only (by default designs are also simulated, through "
        f"/v1/simulate, when they have at most {MAX_DRAWN_PATHS} agents)",
    )
    plot.add_argument(
        "--t-final",
        type=float,
        help="simulated time (default: six time constants of the slowest mode, at most 100)",
    )
    plot.add_argument("--samples", type=int, default=301, help="time samples (default 301)")
    plot.add_argument(
        "--seed", type=int, default=0, help="seed of the random initial positions (default 0)"
    )
    cli_jobs.add_parser(sub, _TOOLS)
    return parser


_TOOLS = cli_jobs.Tools(
    load_request=load_request,
    summarize=summarize,
    api_key=_api_key,
    write_json=_write_json,
    api_key_option=_api_key_option,
)


def main(
    argv: Sequence[str] | None = None,
    *,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
) -> int:
    """Run the command line; returns the exit status (0 ok, 1 refused by the service, 2 usage)."""
    out = stdout if stdout is not None else sys.stdout
    err = stderr if stderr is not None else sys.stderr
    parser = build_parser()
    args = parser.parse_args(argv)
    commands: dict[str, Callable[[], int]] = {
        "serve": lambda: _cmd_serve(args),
        "examples": lambda: _cmd_examples(args, out),
        "design": lambda: _cmd_design(args, out, err),
        "plot": lambda: _cmd_plot(args, out, err),
        "job": lambda: cli_jobs.run(args, out, err, _TOOLS),
    }
    try:
        return commands[args.command]()
    except CommandError as e:
        err.write(f"formation-designer: error: {e}\n")
        return 2
    except RequestValidationError as e:
        err.write("formation-designer: the request does not match the schema:\n")
        for item in e.errors:
            loc = ".".join(str(p) for p in item.get("loc", []))
            err.write(f"  {loc}: {item.get('msg', '')}\n")
        return 1
    except APIStatusError as e:
        name = type(e).__name__
        err.write(f"formation-designer: {name} ({e.code or e.status_code}): {e.detail}\n")
        if e.status_code in (401, 403):
            err.write(
                f"formation-designer: give the server's key with --api-key KEY or ${API_KEY_ENV}.\n"
            )
        return 1
    except FormationClientError as e:
        err.write(f"formation-designer: {type(e).__name__}: {e}\n")
        return 1


if __name__ == "__main__":
    sys.exit(main())
