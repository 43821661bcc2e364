"""One request builder per endpoint, shared by the sync and async clients.

A builder turns numpy arrays and plain Python values into a :class:`Call`:
the HTTP method, the path, the JSON body (wire format, binary above the
threshold) and the parser that turns the answer into a typed result.  The
clients only send calls; no endpoint knowledge lives in them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Literal, TypeVar
from urllib.parse import quote

import numpy as np
import scipy.sparse as sp

from . import types as t
from ._wire import decode_tree, encode_array, encode_ints, encode_matrix, encode_scalar

__all__ = ["Call", "Options", "ENDPOINTS", "parse_for"]

T = TypeVar("T")

Encoding = Literal["json", "base64"]
Output = Literal["auto", "dense", "sparse"]


@dataclass(frozen=True)
class Options:
    """Client-wide encoding options."""

    binary_threshold: int


@dataclass(frozen=True)
class Call(Generic[T]):
    """One HTTP exchange: ``method path`` with ``body``, answered through ``parse``."""

    method: Literal["GET", "POST"]
    path: str
    body: dict[str, Any] | None
    parse: Callable[[Any], T]

    @property
    def idempotent(self) -> bool:
        return self.method == "GET"


def _size(x: Any) -> int:
    if x is None:
        return 0
    if sp.issparse(x):
        return int(x.shape[0]) * int(x.shape[1])
    return int(np.size(np.asarray(x) if not isinstance(x, Mapping) else 0))


def _encoding(encoding: Encoding | None, numbers: int, opts: Options) -> Encoding | None:
    """``None`` (auto): ask for binary answers when they hold at least the threshold."""
    if encoding is not None:
        return encoding
    return "base64" if numbers >= opts.binary_threshold else None


def _put(body: dict[str, Any], key: str, value: Any) -> None:
    if value is not None:
        body[key] = value


def agents_body(agents: Any, opts: Options) -> dict[str, Any]:
    """``{"a", "b"}`` (diagonal) or ``{"A", "B"}`` from a mapping or a pair of arrays.

    A pair of 1-D arrays means diagonal agents; a pair of 2-D arrays (or sparse
    matrices) full matrices.
    """
    thr = opts.binary_threshold
    if isinstance(agents, Mapping):
        keys = set(agents)
        if keys == {"a", "b"}:
            return {
                "a": encode_array(agents["a"], "a", threshold=thr),
                "b": encode_array(agents["b"], "b", threshold=thr),
            }
        if keys == {"A", "B"}:
            return {
                "A": encode_matrix(agents["A"], "A", threshold=thr),
                "B": encode_matrix(agents["B"], "B", threshold=thr),
            }
        raise ValueError(
            f"agents: give {{'a': ..., 'b': ...}} (diagonal) or {{'A': ..., 'B': ...}}, "
            f"got keys {sorted(keys)}."
        )
    if isinstance(agents, Sequence) and len(agents) == 2:
        first, second = agents
        if not sp.issparse(first) and np.ndim(first) == 1 and np.ndim(second) == 1:
            return agents_body({"a": first, "b": second}, opts)
        return agents_body({"A": first, "B": second}, opts)
    raise ValueError(
        "agents: give a pair (a, b) of 1-D arrays (diagonal agents), a pair (A, B) of "
        "matrices, or a mapping with those keys."
    )


def edges_body(edges: Iterable[Any], name: str) -> list[dict[str, int]]:
    """``[(source, target), ...]`` (or dicts with those keys) → ``[{"source", "target"}]``."""
    out = []
    for e in edges:
        if isinstance(e, Mapping):
            out.append({"source": int(e["source"]), "target": int(e["target"])})
        else:
            source, target = e
            out.append({"source": int(source), "target": int(target)})
    return out


def value_body(value: Any, name: str, opts: Options) -> Any:
    """A field of unknown kind: numbers and arrays in the wire format, the rest as is."""
    if value is None:
        return None
    if sp.issparse(value) or isinstance(value, np.ndarray):
        return encode_matrix(value, name, threshold=opts.binary_threshold)
    if isinstance(value, complex | np.complexfloating):
        return encode_scalar(value, name)
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): value_body(v, f"{name}.{k}", opts) for k, v in value.items()}
    if isinstance(value, list | tuple):
        arr = _numeric_list(value)
        if arr is not None and arr.dtype.kind in "fc":
            # real or complex numbers (nested lists of them): binary above the threshold
            return encode_array(arr, name, threshold=opts.binary_threshold)
        if arr is not None:
            return arr.tolist()  # integers stay integers (indices, block sizes)
        return [value_body(v, name, opts) for v in value]
    return value


def _numeric_list(value: list[Any] | tuple[Any, ...]) -> np.ndarray | None:
    """``value`` as a numeric array when it is a rectangular (nested) list of numbers."""
    if not value:
        return None
    probe = value[0]
    while isinstance(probe, list | tuple) and probe:
        probe = probe[0]
    if isinstance(probe, bool) or not isinstance(probe, int | float | complex | np.number):
        return None
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError):
        return None  # ragged
    return arr if arr.dtype.kind in "iufc" else None


# --------------------------------------------------------------------------- parsers


def _json(data: Any) -> dict[str, Any]:
    return decode_tree(data)  # type: ignore[no-any-return]


def parse_for(endpoint: str) -> Callable[[Any], Any]:
    """The typed parser of an endpoint's answers (decoded JSON for unknown ones)."""
    return _PARSERS.get(endpoint, _json)


_PARSERS: dict[str, Callable[[Any], Any]] = {
    "/v1/assign": t.Assignment.from_wire,
    "/v1/topology/predict": t.Prediction.from_wire,
    "/v1/repair": t.Repair.from_wire,
    "/v1/formations": t.FormationDesign.from_wire,
    "/v1/formations/rigid": t.FormationDesign.from_wire,
    "/v1/formations/circular": t.FormationDesign.from_wire,
    "/v1/hierarchical": t.FormationDesign.from_wire,
    "/v1/topology/eigenvalues": t.EigenvalueChoice.from_wire,
    "/v1/topology/design": t.TopologyDesign.from_wire,
    "/v1/simulate": t.Trajectory.from_wire,
}


# --------------------------------------------------------------------------- builders


def assign(
    opts: Options,
    *,
    A: Any,
    B: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None,
    project: bool | None,
    tol: float | None,
    output: Output | None,
    encoding: Encoding | None,
) -> Call[t.Assignment]:
    thr = opts.binary_threshold
    body: dict[str, Any] = {
        "A": encode_matrix(A, "A", threshold=thr),
        "B": encode_matrix(B, "B", threshold=thr),
        "eigenvalues": encode_array(eigenvalues, "eigenvalues", threshold=thr),
        "eigenvectors": encode_matrix(eigenvectors, "eigenvectors", threshold=thr),
    }
    _put(body, "block_sizes", None if block_sizes is None else encode_ints(block_sizes))
    _put(body, "project", project)
    _put(body, "tol", tol)
    _put(body, "output", output)
    _put(body, "encoding", _encoding(encoding, 3 * _size(eigenvectors), opts))
    return Call("POST", "/v1/assign", body, t.Assignment.from_wire)


def predict_edges(
    opts: Options,
    *,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None,
    tol: float | None,
) -> Call[t.Prediction]:
    thr = opts.binary_threshold
    body: dict[str, Any] = {
        "eigenvalues": encode_array(eigenvalues, "eigenvalues", threshold=thr),
        "eigenvectors": encode_matrix(eigenvectors, "eigenvectors", threshold=thr),
    }
    _put(body, "block_sizes", None if block_sizes is None else encode_ints(block_sizes))
    _put(body, "tol", tol)
    return Call("POST", "/v1/topology/predict", body, t.Prediction.from_wire)


def repair(
    opts: Options,
    *,
    agents: Any,
    gain: Any,
    forbidden: Iterable[Any],
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None,
    formation: Any,
    method: Literal["pseudoinverse", "convex"] | None,
    tol: float | None,
    output: Output | None,
    encoding: Encoding | None,
) -> Call[t.Repair]:
    thr = opts.binary_threshold
    body: dict[str, Any] = {
        "agents": agents_body(agents, opts),
        "gain": encode_matrix(gain, "gain", threshold=thr),
        "eigenvalues": encode_array(eigenvalues, "eigenvalues", threshold=thr),
        "eigenvectors": encode_matrix(eigenvectors, "eigenvectors", threshold=thr),
        "forbidden": edges_body(forbidden, "forbidden"),
    }
    _put(body, "block_sizes", None if block_sizes is None else encode_ints(block_sizes))
    _put(body, "formation", None if formation is None else encode_array(formation, threshold=thr))
    _put(body, "method", method)
    _put(body, "tol", tol)
    _put(body, "output", output)
    _put(body, "encoding", _encoding(encoding, 4 * _size(eigenvectors), opts))
    return Call("POST", "/v1/repair", body, t.Repair.from_wire)


def examples(opts: Options) -> Call[list[t.Example]]:
    def parse(data: Any) -> list[t.Example]:
        return [t.Example.from_wire(e) for e in data["examples"]]

    return Call("GET", "/v1/examples", None, parse)


def example(opts: Options, *, name: str) -> Call[t.Example]:
    return Call("GET", f"/v1/examples/{quote(name, safe='')}", None, t.Example.from_wire)


def health(opts: Options) -> Call[t.Health]:
    return Call("GET", "/health", None, t.Health.from_wire)


def post(opts: Options, *, endpoint: str, body: Mapping[str, Any]) -> Call[Any]:
    """Any body to any ``POST`` endpoint; arrays in ``body`` are encoded, the answer parsed."""
    if not endpoint.startswith("/"):
        raise ValueError(f"endpoint must be a path such as /v1/assign, got {endpoint!r}.")
    encoded = value_body(dict(body), "body", opts)
    return Call("POST", endpoint, encoded, parse_for(endpoint))


ENDPOINTS = {
    "assign": assign,
    "predict_edges": predict_edges,
    "repair": repair,
    "examples": examples,
    "example": example,
    "health": health,
    "post": post,
}
