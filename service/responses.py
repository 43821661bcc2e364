"""Designer results → response bodies (translation only: no numerics, no designer calls).

Each builder takes a designer result, the validated request (for its
``encoding`` and ``output`` options) and the settings, and returns a plain dict
whose large arrays are pre-serialised fragments (see :mod:`service.wire`); the
endpoint table (:mod:`service.endpoints`) names one builder per endpoint.
:func:`json_response` validates the request, runs the endpoint's work in one
worker thread and wraps the bytes in a response.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Callable, Iterator, Mapping
from typing import Any

import anyio.to_thread
import numpy as np
import scipy.sparse as sp
from fastapi.responses import Response, StreamingResponse
from pydantic import BaseModel

import designer
import designer.design

from . import wire
from .body import ParsedBody
from .settings import Settings

__all__ = [
    "json_response",
    "assignment_body",
    "design_body",
    "choice_body",
    "prediction_body",
    "repair_body",
    "simulation_body",
    "add_extras",
    "graph_body",
    "verification_body",
    "trajectory_body",
    "affine_body",
    "model_builder",
]


#: answers larger than this are streamed piece by piece instead of joined
_STREAM_BYTES = 1 << 20
#: a body up to this size is validated on the event loop (tens of microseconds), so that a
#: small design can be answered there too (see ``inline``)
INLINE_BODY_BYTES = 16 * 1024


def _encode(answer: Any) -> tuple[int, list[bytes]]:
    chunks = wire.to_chunks(answer)
    size = sum(len(c) for c in chunks)
    return size, [b"".join(chunks)] if size <= _STREAM_BYTES else chunks


async def json_response(
    body: ParsedBody[Any],
    build: Callable[[Any], Any],
    inline: Callable[[Any], bool] | None = None,
) -> Response:
    """Validate ``body`` and run ``build`` on the request model (designer call + encoding)
    in one worker thread; answer its JSON.

    One hand-over to a thread per request costs about 0.3 ms of CPU here, and
    under load the threads of concurrent requests contend for the interpreter
    lock with the event loop.  So a small body is validated on the loop, and
    when ``inline(request)`` says its design is small (a few agents, no
    trajectory: well under a millisecond, see :meth:`Endpoint.runs_inline`)
    it is answered there as well; everything else goes to one worker thread.
    """
    if inline is not None and 0 < body.size <= INLINE_BODY_BYTES:
        request = body.validate()
        if inline(request):
            size, chunks = _encode(build(request))
        else:
            size, chunks = await anyio.to_thread.run_sync(lambda: _encode(build(request)))
    else:
        size, chunks = await anyio.to_thread.run_sync(lambda: _encode(build(body.validate())))
    if len(chunks) == 1:
        return Response(chunks[0], media_type="application/json")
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


def graph_body(graph: designer.Graph) -> dict[str, Any]:
    return wire.encode_graph(graph)


def assignment_body(result: designer.Assignment, body: Any, settings: Settings) -> dict[str, Any]:
    """``/v1/assign`` answer from a :class:`designer.Assignment`."""
    limit = settings.max_dense_agents
    encoding, output = body.encoding, body.output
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
            "notes": [str(note) for note in result.notes],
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
    return x if math.isfinite(x) else None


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
    kind = type(value)
    if kind is str or kind is int or kind is bool or value is None:  # the common leaves first
        return value
    if kind is float:
        return value if math.isfinite(value) else None
    if kind is np.ndarray and value.ndim == 1:  # a design's index and node lists
        if value.dtype.kind in "iu":
            return wire.encode_index(value, encoding)
        return wire.encode_complex(value, encoding)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {
            f.name: _plain(getattr(value, f.name), encoding)
            for f in dataclasses.fields(value)
            if not _drop_unencodable(getattr(value, f.name))
        }
    if isinstance(value, float) and not np.isfinite(value):
        return None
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
    result: designer.design.RepairResult, body: Any, settings: Settings
) -> dict[str, Any]:
    """``/v1/repair`` answer from a :class:`designer.design.RepairResult`."""
    limit = settings.max_dense_agents
    encoding, output = body.encoding, body.output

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


_ENCODABLE = (np.ndarray, np.generic, dict, list, tuple, str, int, float, complex, bool)
#: exact types that are always encodable (not callable, not dataclasses): checked first
_PLAIN_TYPES = frozenset({np.ndarray, str, int, float, bool, dict, list, tuple})


def _drop_unencodable(value: Any) -> bool:
    """Objects with no JSON meaning (control-law callables, …) are left out of free-form data."""
    if type(value) in _PLAIN_TYPES:
        return False
    if value is None or sp.issparse(value):
        return False
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return False
    return callable(value) or not isinstance(value, _ENCODABLE)


def free_form(data: dict[str, Any], encoding: wire.Encoding) -> dict[str, Any]:
    """Designer ``structure``/``extras`` dicts: arrays in the wire format, objects dropped."""
    return {
        str(k): _plain(v, encoding)
        for k, v in data.items()
        if not _drop_unencodable(v) and not (isinstance(v, list | tuple) and _has_objects(v))
    }


def _has_objects(items: Any) -> bool:
    return any(_drop_unencodable(v) for v in items)


def design_body(design: Any, body: Any, settings: Settings) -> dict[str, Any]:
    """A :class:`designer.design.FormationDesign` as the common design answer."""
    if isinstance(design, designer.TeamDesign):
        return team_design_body(design, body, settings)
    limit = settings.max_dense_agents
    encoding, output = body.encoding, body.output

    def matrix(m: Any) -> dict[str, Any]:
        return wire.encode_matrix(m, output=output, encoding=encoding, max_dense=limit)

    return {
        "problem": str(design.problem),
        "topology": str(design.topology),
        "gain": matrix(design.gain),
        "closed_loop": matrix(design.closed_loop),
        "eigenvalues": wire.encode_complex(design.eigenvalues, encoding),
        "eigenvectors": None if design.eigenvectors is None else matrix(design.eigenvectors),
        "block_sizes": [int(s) for s in design.block_sizes],
        "formation": wire.encode_complex(design.formation, encoding),
        "graph": graph_body(design.graph),
        "verification": verification_body(design.verification, encoding),
        "structure": free_form(design.structure, encoding),
        "extras": free_form(design.extras, encoding),
    }


def choice_body(choice: Any, body: Any, settings: Settings) -> dict[str, Any]:
    """``/v1/topology/eigenvalues`` answer from a :class:`designer.EigenvalueChoice`."""
    limit = settings.max_dense_agents
    encoding, output = body.encoding, body.output

    def matrix(m: Any) -> dict[str, Any]:
        return wire.encode_matrix(m, output=output, encoding=encoding, max_dense=limit)

    return {
        "eigenvalues": wire.encode_complex(choice.eigenvalues, encoding),
        "gain": matrix(choice.gain),
        "closed_loop": matrix(choice.closed_loop),
        "graph": graph_body(choice.graph),
        "verification": verification_body(choice.verification, encoding),
        "objective": str(choice.objective),
        "objective_value": _finite_or_none(choice.objective_value),
        "zero_edges": [{"source": int(s), "target": int(t)} for s, t in choice.zero_edges],
        "solver": solver_body(choice.solver),
    }


def trajectory_body(traj: Any, encoding: wire.Encoding) -> dict[str, Any]:
    """A :class:`designer.Trajectory` (states always dense: samples × agents)."""
    return {
        "times": wire.encode_real(traj.times, encoding),
        "states": wire.encode_matrix(traj.states, output="dense", encoding=encoding),
        "method": str(traj.method),
        "problem": None if traj.problem is None else str(traj.problem),
        "target": str(traj.target),
        "target_distance": _finite_or_none(traj.target_distance),
        "limit": None if traj.limit is None else wire.encode_complex(traj.limit, encoding),
        "limit_distance": _finite_or_none(traj.limit_distance),
        "metrics": free_form(traj.metrics, "json"),
        "condition": _finite_or_none(traj.condition),
        "notes": [str(n) for n in traj.notes],
    }


def prediction_body(graph: designer.Graph, body: Any, settings: Settings) -> dict[str, Any]:
    """``/v1/topology/predict`` answer: the predicted graph."""
    return {"graph": graph_body(graph)}


def add_extras(
    answer: dict[str, Any], traj: Any, pictures: dict[str, Any] | None, encoding: wire.Encoding
) -> dict[str, Any]:
    """``trajectory`` (``simulate``) and ``svg`` (``render``) added to a design answer."""
    if traj is not None:
        answer["trajectory"] = trajectory_body(traj, encoding)
    if pictures is not None:
        answer["svg"] = pictures
    return answer


def simulation_body(replayed: Any, body: Any, settings: Settings) -> dict[str, Any]:
    """``/v1/simulate`` answer from ``(design, trajectory, pictures)``."""
    _, traj, pictures = replayed
    return add_extras({}, traj, pictures, body.encoding)


#: the controller table is answered for teams up to this many agents (it has a row per term)
TEAM_TABLE_MAX = 1000


def team_design_body(design: Any, body: Any, settings: Settings) -> dict[str, Any]:
    """A :class:`designer.TeamDesign` as the common design answer (docs/teams.md).

    ``gain``/``closed_loop`` are over the stacked states (``structure.state_offsets``);
    ``graph`` is between agents; ``structure.agent_edges`` says what each edge uses;
    ``block_sizes`` is empty (the spectrum is the union of the agents' own spectra);
    ``extras.controller_table`` lists what every input computes from which signal.
    """
    limit = settings.max_dense_agents
    encoding, output = body.encoding, body.output

    def matrix(m: Any) -> dict[str, Any]:
        return wire.encode_matrix(m, output=output, encoding=encoding, max_dense=limit)

    team = design.team
    structure: dict[str, Any] = {
        "kind": "team",
        "shape": design.topology,
        "parent": design.parent,
        "root": design.root,
        "state_offsets": team.state_offsets,
        "input_offsets": team.input_offsets,
        "target_state": design.target_state,
        "agent_edges": design.graph.to_dict(limit=TEAM_TABLE_MAX),
        "team": team.describe(),
        **{k: v for k, v in design.structure.items() if k in ("groups", "leaders")},
    }
    extras: dict[str, Any] = {}
    if team.size <= TEAM_TABLE_MAX:
        extras["controller_table"] = designer.controller_table(design).rows()
    eigenvectors = design.structure.get("eigenvectors")
    return {
        "problem": "scalable",
        "topology": str(design.topology),
        "gain": matrix(design.gain),
        "closed_loop": matrix(design.closed_loop),
        "eigenvalues": wire.encode_complex(design.eigenvalues(), encoding),
        "eigenvectors": None if eigenvectors is None else matrix(eigenvectors),
        "block_sizes": [],
        "formation": wire.encode_complex(design.formation, encoding),
        "graph": graph_body(design.graph.graph),
        "verification": verification_body(design.verification, encoding),
        "structure": free_form(structure, encoding),
        "extras": free_form(extras, encoding),
    }


# --------------------------------------------------------------------------- affine formations


def _affine_map_body(m: Any, encoding: wire.Encoding) -> dict[str, Any] | None:
    if m is None:
        return None
    return {
        "linear": wire.encode_real_tagged(m.linear, encoding),
        "translation": wire.encode_real(m.translation, encoding),
        "singular_values": wire.encode_real(m.singular_values, encoding),
        "is_similarity": m.is_similarity,
        "scale": m.scale,
        "reflection": m.reflection,
        "description": m.describe(),
    }


def affine_body(result: Any, body: Any, settings: Settings) -> dict[str, Any]:
    """``AffineResponse`` of a :class:`service.calls.AffineResult`."""
    design, enc = result.design, body.encoding
    v = design.verification
    summary = design.plan.summary()
    limit = None if result.predicted is None else result.predicted.apply(design.formation)
    trajectory = None
    if result.trajectory is not None:
        tr = result.trajectory
        trajectory = {
            "times": wire.encode_real(tr.times, enc),
            "positions": wire.encode_real_tagged(tr.states, enc),
            "final_distance": tr.final_distance,
            "target_distance": tr.target_distance,
            "method": tr.method,
        }
    matrix = {"output": body.output, "encoding": enc, "max_dense": settings.max_dense_agents}
    return {
        "dimension": design.dimension,
        "leaders": design.plan.leaders.tolist(),
        "order": design.plan.order.tolist(),
        "anchors": wire.encode_index(design.plan.anchors),  # rows of integers, always
        "weights": wire.encode_real_tagged(design.plan.weights, enc),
        "eigenvalues": wire.encode_real(design.eigenvalues, enc),
        "closed_loop": wire.encode_matrix(design.closed_loop, **matrix),
        "gain": wire.encode_matrix(design.gain, **matrix),
        "offset": wire.encode_real_tagged(design.offset, enc),
        "targets": None if design.targets is None else wire.encode_real_tagged(design.targets, enc),
        "target_map": _affine_map_body(design.target_map, enc),
        "predicted_map": _affine_map_body(result.predicted, enc),
        "limit": None if limit is None else wire.encode_real_tagged(limit, enc),
        "verification": {
            "converges": v.converges,
            "kernel_residual": v.kernel_residual,
            "kernel_bound_ratio": v.kernel_bound_ratio,
            "zero_multiplicity": v.zero_multiplicity,
            "semisimple": v.semisimple,
            "margin": v.margin,
            "left_residual": v.left_residual,
            "equilibrium_residual": v.equilibrium_residual,
            "dense": v.dense,
            "method": v.method,
            "tolerance": v.tolerance,
            "max_amplification": float(summary["max_amplification"]),
            "max_depth": int(summary["max_depth"]),
            "notes": list(v.notes),
        },
        "trajectory": trajectory,
    }


def link_failure_body(study: Any, request: Any, settings: Any) -> dict[str, Any]:
    """``/v1/studies/link-failures``: the study's summary and its worst cases."""
    worst = study.worst(request.worst)
    for case in worst:
        case["links"] = [list(pair) for pair in case["links"]]
    return {
        "agents": study.n,
        "links": int(study.links.shape[0]),
        "sets": int(study.sets.shape[0]),
        "total_sets": study.total_sets,
        "sampled": study.sampled,
        "nominal": study.nominal,
        "summary": study.summary(),
        "worst": worst,
        "notes": list(study.notes),
    }


def model_builder(model: type[BaseModel]) -> Callable[[Any, Any, Settings], dict[str, Any]]:
    """The response builder of an endpoint without one of its own (the endpoint table's
    default): ``model``'s fields read off the designer's result (attributes or keys), nested
    response models the same way, arrays and numbers in the request's ``encoding``."""

    def build(result: Any, body: Any, settings: Settings) -> dict[str, Any]:
        return _model_body(model, result, getattr(body, "encoding", "json"))

    return build


def _model_body(model: type[BaseModel], value: Any, encoding: wire.Encoding) -> dict[str, Any]:
    out = {}
    for name, info in model.model_fields.items():
        item = value[name] if isinstance(value, Mapping) else getattr(value, name)
        inner = _response_model(info.annotation)
        if item is None or inner is None:
            out[name] = _plain(item, encoding)
        elif isinstance(item, list | tuple):
            out[name] = [_model_body(inner, v, encoding) for v in item]
        else:
            out[name] = _model_body(inner, item, encoding)
    return out


def _response_model(annotation: Any) -> type[BaseModel] | None:
    """The response model inside ``annotation`` (``X``, ``X | None``, ``list[X]``), if any."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _response_model(arg)
        if found is not None:
            return found
    return None
