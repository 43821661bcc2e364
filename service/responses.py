"""Designer results → response bodies (translation only: no numerics here).

Each builder takes a designer result dataclass and the request's output
options and returns a plain dict whose large arrays are pre-serialised
fragments (see :mod:`service.wire`).  :func:`json_response` runs a builder in
a worker thread and wraps the bytes in a response.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import anyio.to_thread
from fastapi.responses import Response

import designer

from . import wire
from .settings import Settings

__all__ = ["json_response", "assignment_body", "graph_body", "check_agents"]


async def json_response(build: Callable[[], Any]) -> Response:
    """Run ``build`` (designer call + encoding) in a worker thread; answer its JSON."""

    def work() -> bytes:
        return wire.dumps(build())

    content = await anyio.to_thread.run_sync(work)
    return Response(content, media_type="application/json")


def check_agents(n: int, settings: Settings, *, dense: bool) -> None:
    """Refuse problems over the agent limits (422 ``limit_exceeded``)."""
    from .errors import ServiceError

    limit = settings.max_dense_agents if dense else settings.max_structured_agents
    if n > limit:
        kind = "dense" if dense else "structured"
        raise ServiceError(
            422,
            "limit_exceeded",
            f"{n} agents exceed the {kind} limit of {limit} "
            f"(FORMATION_MAX_{kind.upper()}_AGENTS)"
            + (
                "; structured topologies (star, line, tree, cycle) scale further." if dense else "."
            ),
            agents=n,
            limit=limit,
        )


def graph_body(graph: designer.Graph) -> dict[str, Any]:
    return wire.encode_graph(graph)


def assignment_body(
    result: designer.Assignment,
    *,
    encoding: wire.Encoding,
    output: wire.Output,
    settings: Settings,
) -> dict[str, Any]:
    """``/v1/assign`` answer from a :class:`designer.Assignment`."""
    limit = settings.max_dense_agents
    return {
        "gain": wire.encode_matrix(result.gain, output=output, encoding=encoding, max_dense=limit),
        "closed_loop": wire.encode_matrix(
            result.closed_loop, output=output, encoding=encoding, max_dense=limit
        ),
        "eigenvalues": wire.encode_complex(result.eigenvalues, encoding),
        "eigenvectors": wire.encode_matrix(
            result.eigenvectors, output=output, encoding=encoding, max_dense=limit
        ),
        "block_sizes": [int(s) for s in result.block_sizes],
        "graph": graph_body(result.graph),
        "verification": {
            "residual": float(result.residual),
            "condition_number": float(result.condition),
            # a bare assignment poses no formation problem: no convergence verdict
            "converges": None,
            "margin": None,
            "is_real": bool(result.is_real),
            "tolerance": float(result.tolerance),
            "formation_residual": None,
            "method": "residual",
            "notes": [],
        },
        "projected": [
            {"column": int(p.column), "distance": float(p.distance)} for p in result.projected
        ],
        "controllable": bool(result.controllable),
    }
