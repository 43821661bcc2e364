"""Designer results → response bodies (translation only: no numerics here).

Each builder takes a designer result dataclass and the request's output
options and returns a plain dict whose large arrays are pre-serialised
fragments (see :mod:`service.wire`).  :func:`json_response` runs a builder in
a worker thread and wraps the bytes in a response.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import anyio.to_thread
import numpy as np
import scipy.sparse as sp
from fastapi.responses import Response, StreamingResponse

import designer
import designer.design

from . import wire
from .settings import Settings

__all__ = [
    "json_response",
    "assignment_body",
    "graph_body",
    "check_agents",
    "verification_body",
    "repair_body",
    "agents_arguments",
]


#: answers larger than this are streamed piece by piece instead of joined
_STREAM_BYTES = 1 << 20


async def json_response(build: Callable[[], Any]) -> Response:
    """Run ``build`` (designer call + encoding) in a worker thread; answer its JSON."""

    def work() -> list[bytes]:
        return wire.to_chunks(build())

    chunks = await anyio.to_thread.run_sync(work)
    size = sum(len(c) for c in chunks)
    if size <= _STREAM_BYTES:
        return Response(b"".join(chunks), media_type="application/json")
    return StreamingResponse(
        _coalesce(chunks), media_type="application/json", headers={"content-length": str(size)}
    )


def _coalesce(chunks: list[bytes], target: int = 1 << 18) -> Iterator[bytes]:
    """Merge runs of small pieces (dict keys, commas) into writes of about ``target`` bytes."""
    pending: list[bytes] = []
    pending_size = 0
    for chunk in chunks:
        if len(chunk) >= target:
            if pending:
                yield b"".join(pending)
                pending, pending_size = [], 0
            yield chunk
            continue
        pending.append(chunk)
        pending_size += len(chunk)
        if pending_size >= target:
            yield b"".join(pending)
            pending, pending_size = [], 0
    if pending:
        yield b"".join(pending)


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


def _finite_or_none(value: Any) -> float | None:
    if value is None:
        return None
    x = float(value)
    return x if np.isfinite(x) else None


def verification_body(v: designer.design.Verification, encoding: wire.Encoding) -> dict[str, Any]:
    """A :class:`designer.design.Verification` (infinities and NaN become null)."""
    return {
        "residual": float(v.residual),
        "condition_number": _finite_or_none(v.condition),
        "converges": bool(v.converges),
        "margin": _finite_or_none(v.margin),
        "is_real": bool(v.is_real),
        "tolerance": float(v.tolerance),
        "formation_residual": _finite_or_none(v.formation_residual),
        "method": str(v.method),
        "notes": [str(note) for note in v.notes],
        "left_eigenvector": (
            None
            if v.left_eigenvector is None
            else wire.encode_complex(v.left_eigenvector, encoding)
        ),
    }


def _plain(value: Any, encoding: wire.Encoding) -> Any:
    """Free-form designer data (certificates): arrays in the wire format, numbers as numbers."""
    if isinstance(value, np.ndarray):
        if value.ndim == 2:
            return wire.encode_matrix(value, output="dense", encoding=encoding)
        if value.dtype.kind in "iu":
            return wire.encode_index(value, encoding)
        return wire.encode_complex(value, encoding)
    if sp.issparse(value):
        return wire.encode_matrix(value, output="sparse", encoding=encoding)
    if isinstance(value, dict):
        return {str(k): _plain(v, encoding) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v, encoding) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, complex):
        return {"re": value.real, "im": value.imag}
    return value


def solver_body(stats: Any) -> dict[str, Any] | None:
    if stats is None:
        return None
    return {
        "status": str(stats.status),
        "solve_time": float(stats.solve_time),
        "compile_time": float(stats.compile_time),
        "iterations": None if stats.iterations is None else int(stats.iterations),
        "objective": _finite_or_none(stats.objective),
    }


def repair_body(
    result: designer.design.RepairResult,
    *,
    encoding: wire.Encoding,
    output: wire.Output,
    settings: Settings,
) -> dict[str, Any]:
    """``/v1/repair`` answer from a :class:`designer.design.RepairResult`."""
    limit = settings.max_dense_agents

    def matrix(m: Any) -> dict[str, Any]:
        return wire.encode_matrix(m, output=output, encoding=encoding, max_dense=limit)

    return {
        "method": str(result.method),
        "gain": matrix(result.gain),
        "original_gain": matrix(result.original_gain),
        "closed_loop": matrix(result.closed_loop),
        "eigenvalues": wire.encode_complex(result.eigenvalues, encoding),
        "eigenvectors": None
        if getattr(result, "eigenvectors", None) is None
        else matrix(result.eigenvectors),
        "graph": graph_body(result.graph),
        "verification": verification_body(result.verification, encoding),
        "change": float(result.change),
        "forbidden": [{"source": int(s), "target": int(t)} for s, t in result.forbidden],
        "certificate": None if result.certificate is None else _plain(result.certificate, encoding),
        "solver": solver_body(result.solver),
    }


def agents_arguments(agents: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(a, b)`` 1-D for diagonal agents or ``(A, B)`` matrices, as the designer takes them."""
    inner = agents.root
    if hasattr(inner, "a"):
        return inner.a, inner.b
    return inner.A, inner.B
