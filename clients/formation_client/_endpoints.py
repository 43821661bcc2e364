"""One request builder per endpoint: the single description the sync and async clients share.

A builder turns numpy arrays and plain Python values into a :class:`Call`:
the HTTP method, the path, the JSON body (wire format, binary above the
threshold) and the parser that turns the answer into a typed result.  Each
builder has the signature and the docstring of the client method of the
same name, with the client's :class:`Options` first: ``DesignerClient`` and
``AsyncDesignerClient`` make their methods from these builders
(:mod:`formation_client._methods`), so that the two classes differ only in how
they send a call.  No endpoint knowledge lives in the clients.  Which builder
serves which path, and the parser of each path's answers, are listed in
:mod:`formation_client._table`, generated from the service's endpoint table
(``make clients``): a new endpoint's builder goes here, or in a module of its own
with its result type (as :mod:`formation_client._affine`).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Literal, TypeVar
from urllib.parse import quote

import numpy as np
import scipy.sparse as sp

from . import types as t
from ._wire import encode_array, encode_ints, encode_matrix, encode_scalar

__all__ = ["Call", "Options", "GET_BUILDERS"]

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

    method: Literal["GET", "POST", "DELETE"]
    path: str
    body: dict[str, Any] | None
    parse: Callable[[Any], T]
    headers: Mapping[str, str] | None = None  # a job's Idempotency-Key

    @property
    def idempotent(self) -> bool:
        """Whether sending it twice does nothing twice (then it may be retried)."""
        keyed = self.headers is not None and "Idempotency-Key" in self.headers
        return self.method in ("GET", "DELETE") or keyed


#: the topologies of ``designer.formation`` (its closed-form registry, then custom) and of
#: ``designer.hierarchical``; tests/designer/test_closed_forms.py pins them to the designer
Topology = Literal["star", "cycle", "line", "tree", "custom"]
#: the certificates of a repair and of a design (designer.optimize.certificates'
#: CERTIFICATE_NAMES and DESIGN_CERTIFICATE_NAMES)
Certificate = Literal["auto", "sparse_gershgorin", "gershgorin", "lyapunov"]
DesignCertificate = Literal[Certificate, "lyapunov_diagonal"]
LocalTopology = Literal["star", "line", "tree", "dense"]
LeaderTopology = Literal["star", "line", "tree", "cycle", "dense"]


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
    """``{"a", "b"}`` / ``{"A", "B"}`` of a mapping, a pair (1-D: diagonal) or a designer.Agents."""
    thr = opts.binary_threshold
    if getattr(agents, "is_diagonal", None) is not None:  # a designer.Agents: as its pair
        agents = (agents.a, agents.b) if agents.is_diagonal else (agents.A, agents.B)
    if isinstance(agents, Mapping) and ("models" in agents or agents.get("kind") == "team"):
        return team_body(agents, opts)
    if isinstance(agents, Mapping):
        keys = set(agents) - {"kind"}
        if keys == {"a", "b"} and agents.get("kind", "diagonal") == "diagonal":
            return {
                "kind": "diagonal",
                "a": encode_array(agents["a"], "a", threshold=thr),
                "b": encode_array(agents["b"], "b", threshold=thr),
            }
        if keys == {"A", "B"} and agents.get("kind", "matrix") == "matrix":
            return {
                "kind": "matrix",
                "A": encode_matrix(agents["A"], "A", threshold=thr),
                "B": encode_matrix(agents["B"], "B", threshold=thr),
            }
        raise ValueError(
            f"agents: give {{'a': ..., 'b': ...}} (diagonal) or {{'A': ..., 'B': ...}}, "
            f"got keys {sorted(agents)}."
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


def team_body(agents: Mapping[str, Any], opts: Options) -> dict[str, Any]:
    """The team form ``{"models": [...], "count": N}`` or ``{"models": [...], "kinds": [...]}``.

    Each model is a mapping with ``kind`` (``first_order``, ``double_integrator``,
    ``integrator_chain``, ``matrices``) and its parameters (docs/teams.md).
    """
    keys = set(agents) - {"kind", "models", "count", "kinds"}
    if keys:
        raise ValueError(f"agents (team form): unknown keys {sorted(keys)}.")
    thr = opts.binary_threshold
    models = []
    for m in agents["models"]:
        model = dict(m)
        for key in ("A", "B"):
            if key in model:
                model[key] = encode_matrix(model[key], key, threshold=thr)
        if "C" in model:
            model["C"] = encode_array(model["C"], "C", threshold=thr)
        models.append(model)
    out: dict[str, Any] = {"kind": "team", "models": models}
    if "count" in agents:
        out["count"] = int(agents["count"])
    if "kinds" in agents:
        out["kinds"] = encode_ints(agents["kinds"], "kinds")
    return out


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


# --------------------------------------------------------------------------- builders


def assign(
    opts: Options,
    A: Any,
    B: Any,
    eigenvalues: Any,
    eigenvectors: Any,
    *,
    block_sizes: Sequence[int] | None = None,
    project: bool | None = None,
    tol: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
    simulate: Mapping[str, Any] | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.Assignment]:
    """``POST /v1/assign``: F with (A + B F) V = V J (docs/theory.md §2).

    ``A`` (n×n), ``B`` (n×m), ``eigenvalues`` (n) and ``eigenvectors`` (n×n,
    columns) are array-likes, complex allowed (``B`` may be scipy.sparse).
    ``block_sizes`` groups columns into Jordan chains; ``project`` replaces
    non-achievable columns by the closest achievable ones instead of raising
    :class:`~formation_client.NotAchievableError`.  ``simulate``
    (``{"x0", "t_final", "samples"}``) adds a trajectory, ``render="svg"``
    pictures.  ``None`` leaves the server's default.
    """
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
    n = int(np.shape(eigenvectors)[0])
    _put(body, "encoding", _encoding(encoding, 3 * n * n + _samples_numbers(simulate, n), opts))
    _put(body, "simulate", _simulate_body(simulate, opts))
    _put(body, "render", render)
    return Call("POST", "/v1/assign", body, t.Assignment.from_wire)


def predict_edges(
    opts: Options,
    eigenvalues: Any,
    eigenvectors: Any,
    *,
    block_sizes: Sequence[int] | None = None,
    tol: float | None = None,
) -> Call[t.Prediction]:
    """``POST /v1/topology/predict``: the graph of M = V J V⁻¹ without a gain (Theorem 2)."""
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
    agents: Any,
    gain: Any,
    forbidden: Iterable[Any],
    *,
    eigenvalues: Any,
    eigenvectors: Any,
    block_sizes: Sequence[int] | None = None,
    formation: Any = None,
    method: Literal["pseudoinverse", "convex"] | None = None,
    certificate: Certificate | None = None,
    alpha: float | None = None,
    hops: int | None = None,
    tol: float | None = None,
    time_limit: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
) -> Call[t.Repair]:
    """``POST /v1/repair``: remove ``forbidden`` edges ``(source, target)`` from ``gain``.

    ``agents`` is ``(a, b)`` (1-D, diagonal agents), ``(A, B)`` (matrices)
    or a mapping with those keys.  ``method="pseudoinverse"`` is the paper's
    Section III.B (it may fail: see ``verification.converges``);
    ``"convex"`` a certified repair (docs/theory.md §5), with ``certificate``,
    ``alpha``, ``hops`` and ``time_limit`` as in ``designer.convex_repair``.
    """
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
    _put(body, "certificate", certificate)
    _put(body, "alpha", alpha)
    _put(body, "hops", hops)
    _put(body, "tol", tol)
    _put(body, "time_limit", time_limit)
    _put(body, "output", output)
    _put(body, "encoding", _encoding(encoding, 4 * _size(eigenvectors), opts))
    return Call("POST", "/v1/repair", body, t.Repair.from_wire)


def _simulate_body(simulate: Mapping[str, Any] | None, opts: Options) -> Any:
    """``{"x0", "t_final", "samples"?, "method"?}`` with ``x0`` in the wire format."""
    if simulate is None:
        return None
    unknown = set(simulate) - {"x0", "t_final", "samples", "method"}
    if unknown or not {"x0", "t_final"} <= set(simulate):
        raise ValueError(
            "simulate: give {'x0': positions, 't_final': T} and optionally 'samples' and "
            f"'method', got keys {sorted(simulate)}."
        )
    return value_body(
        {**simulate, "x0": np.asarray(simulate["x0"], dtype=complex)}, "simulate", opts
    )


def _samples_numbers(simulate: Mapping[str, Any] | None, n: int) -> int:
    if simulate is None:
        return 0
    return 2 * n * int(simulate.get("samples", 201))


def _design_options(
    body: dict[str, Any],
    opts: Options,
    *,
    n: int,
    dense: bool,
    tol: float | None,
    output: Output | None,
    encoding: Encoding | None,
    simulate: Mapping[str, Any] | None,
    render: Literal["svg"] | None,
) -> dict[str, Any]:
    """The options every design endpoint shares (tol, output, encoding, simulate, render)."""
    _put(body, "tol", tol)
    _put(body, "output", output)
    numbers = (3 * n * n if dense else 12 * n) + _samples_numbers(simulate, n)
    _put(body, "encoding", _encoding(encoding, numbers, opts))
    _put(body, "simulate", _simulate_body(simulate, opts))
    _put(body, "render", render)
    return body


def _vector(value: Any, name: str, opts: Options) -> Any:
    return None if value is None else encode_array(value, name, threshold=opts.binary_threshold)


def formation(
    opts: Options,
    agents: Any,
    formation: Any,
    *,
    topology: Topology | None = None,
    eigenvalues: Any = None,
    eigenvectors: Any = None,
    block_sizes: Sequence[int] | None = None,
    margin: float | None = None,
    parent: Sequence[int] | None = None,
    root: int | None = None,
    tol: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
    simulate: Mapping[str, Any] | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.FormationDesign]:
    """``POST /v1/formations``: Problem 1, the agents converge to c·f (Proposition 1).

    ``topology`` ``star`` (default), ``cycle``, ``line`` or ``tree`` (with
    ``parent``) are O(n) closed forms answered sparse (docs/theory.md §4); ``custom``
    assigns the given ``eigenvalues`` / ``eigenvectors`` exactly.
    """
    body: dict[str, Any] = {
        "agents": agents_body(agents, opts),
        "formation": encode_array(formation, "formation", threshold=opts.binary_threshold),
    }
    _put(body, "topology", topology)
    _put(body, "eigenvalues", _vector(eigenvalues, "eigenvalues", opts))
    _put(
        body,
        "eigenvectors",
        None
        if eigenvectors is None
        else encode_matrix(eigenvectors, "eigenvectors", threshold=opts.binary_threshold),
    )
    _put(body, "block_sizes", None if block_sizes is None else encode_ints(block_sizes))
    _put(body, "margin", margin)
    _put(body, "parent", None if parent is None else encode_ints(parent, "parent"))
    _put(body, "root", root)
    n = int(np.size(formation))
    _design_options(
        body,
        opts,
        n=n,
        dense=topology == "custom",
        tol=tol,
        output=output,
        encoding=encoding,
        simulate=simulate,
        render=render,
    )
    return Call("POST", "/v1/formations", body, t.FormationDesign.from_wire)


def rigid_formation(
    opts: Options,
    agents: Any,
    formation: Any,
    size: float,
    *,
    eigenvalues: Any = None,
    tol: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
    simulate: Mapping[str, Any] | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.FormationDesign]:
    """``POST /v1/formations/rigid``: Problem 2, a rigid formation of size d (``size``).

    Agents 0 and 1 lead; the inter-leader distance converges to
    ``size·|f₁ − f₀|`` (``extras`` reports it; the nonlinear leader law runs in
    simulations).
    """
    body: dict[str, Any] = {
        "agents": agents_body(agents, opts),
        "formation": encode_array(formation, "formation", threshold=opts.binary_threshold),
        "size": float(size),
    }
    _put(body, "eigenvalues", _vector(eigenvalues, "eigenvalues", opts))
    _design_options(
        body,
        opts,
        n=int(np.size(formation)),
        dense=False,
        tol=tol,
        output=output,
        encoding=encoding,
        simulate=simulate,
        render=render,
    )
    return Call("POST", "/v1/formations/rigid", body, t.FormationDesign.from_wire)


def circular_motion(
    opts: Options,
    agents: Any,
    formation: Any,
    rate: float,
    *,
    target: bool | None = None,
    eigenvalues: Any = None,
    tol: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
    simulate: Mapping[str, Any] | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.FormationDesign]:
    """``POST /v1/formations/circular``: Problem 3, circle at angular ``rate`` b (b > 0: ccw).

    ``target=True`` appends a static target as agent n and makes it the root
    (target encircling, Section VII).
    """
    body: dict[str, Any] = {
        "agents": agents_body(agents, opts),
        "formation": encode_array(formation, "formation", threshold=opts.binary_threshold),
        "rate": float(rate),
    }
    _put(body, "target", target)
    _put(body, "eigenvalues", _vector(eigenvalues, "eigenvalues", opts))
    _design_options(
        body,
        opts,
        n=int(np.size(formation)) + 1,
        dense=False,
        tol=tol,
        output=output,
        encoding=encoding,
        simulate=simulate,
        render=render,
    )
    return Call("POST", "/v1/formations/circular", body, t.FormationDesign.from_wire)


def hierarchical(
    opts: Options,
    agents: Any,
    formation: Any,
    *,
    groups: Sequence[Sequence[int]] | None = None,
    group_size: int | None = None,
    local: LocalTopology | None = None,
    leaders: LeaderTopology | None = None,
    margin: float | None = None,
    local_margin: float | None = None,
    tol: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
    simulate: Mapping[str, Any] | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.FormationDesign]:
    """``POST /v1/hierarchical``: hierarchical synthesis (Section V, Erratum 1 fixed).

    ``agents`` are diagonal ``(a, b)`` or the team form ``{"models": …}`` (docs/teams.md);
    ``groups`` (each led by its first member) or ``group_size`` partition them.  The
    answer is sparse, O(n).
    """
    agents_wire = agents_body(agents, opts)
    if agents_wire["kind"] not in ("diagonal", "team"):
        raise ValueError(
            "hierarchical: agents must be diagonal, (a, b) or {'a': ..., 'b': ...}, or the team "
            "form {'models': ..., 'count' | 'kinds': ...}."
        )
    body: dict[str, Any] = {
        "agents": agents_wire,
        "formation": encode_array(formation, "formation", threshold=opts.binary_threshold),
    }
    _put(body, "groups", None if groups is None else [encode_ints(g, "groups") for g in groups])
    _put(body, "group_size", group_size)
    _put(body, "local", local)
    _put(body, "leaders", leaders)
    _put(body, "margin", margin)
    _put(body, "local_margin", local_margin)
    _design_options(
        body,
        opts,
        n=int(np.size(formation)),
        dense=False,
        tol=tol,
        output=output,
        encoding=encoding,
        simulate=simulate,
        render=render,
    )
    return Call("POST", "/v1/hierarchical", body, t.FormationDesign.from_wire)


def choose_eigenvalues(
    opts: Options,
    agents: Any,
    eigenvectors: Any,
    *,
    zero_edges: Iterable[Any] = (),
    objective: Literal["margin", "gain", "sparsity"] | None = None,
    margin: float | None = None,
    max_gain: float | None = None,
    gain_norm: Literal["fro", "max"] | None = None,
    real_gain: bool | None = None,
    formation_index: int | None = None,
    fixed: Mapping[int, Any] | Iterable[tuple[int, Any]] | None = None,
    separation: float | None = None,
    rounds: int | None = None,
    tol: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
) -> Call[t.EigenvalueChoice]:
    """``POST /v1/topology/eigenvalues``: eigenvalues for fixed eigenvectors (docs/theory.md §6).

    ``zero_edges`` are ``(source, target)`` entries of M that must vanish;
    infeasible requests raise :class:`~formation_client.InfeasibleDesignError`.
    """
    body: dict[str, Any] = {
        "agents": agents_body(agents, opts),
        "eigenvectors": encode_matrix(
            eigenvectors, "eigenvectors", threshold=opts.binary_threshold
        ),
        "zero_edges": edges_body(zero_edges, "zero_edges"),
    }
    _put(body, "objective", objective)
    _put(body, "margin", margin)
    _put(body, "max_gain", max_gain)
    _put(body, "gain_norm", gain_norm)
    _put(body, "real_gain", real_gain)
    _put(body, "formation_index", formation_index)
    if fixed is not None:
        items = fixed.items() if isinstance(fixed, Mapping) else fixed
        body["fixed"] = [
            {"column": int(c), "value": encode_scalar(v, f"fixed[{c}]")} for c, v in items
        ]
    _put(body, "separation", separation)
    _put(body, "rounds", rounds)
    _put(body, "tol", tol)
    _put(body, "output", output)
    _put(body, "encoding", _encoding(encoding, 3 * _size(eigenvectors), opts))
    return Call("POST", "/v1/topology/eigenvalues", body, t.EigenvalueChoice.from_wire)


def design_topology(
    opts: Options,
    agents: Any,
    formation: Any,
    *,
    allowed_edges: Iterable[Any] | None = None,
    forbidden_edges: Iterable[Any] | None = None,
    alpha: float | None = None,
    objective: Literal["gain", "margin", "links", "cost"] | None = None,
    certificate: DesignCertificate | None = None,
    max_gain: float | None = None,
    root: int | None = None,
    rounds: int | None = None,
    link_cost: Sequence[float] | None = None,
    tol: float | None = None,
    time_limit: float | None = None,
    output: Output | None = None,
    encoding: Encoding | None = None,
    simulate: Mapping[str, Any] | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.TopologyDesign]:
    """``POST /v1/topology/design``: a Problem 1 design inside ``allowed_edges``
    (or avoiding ``forbidden_edges``), certified by convex optimisation (docs/convex.md).
    """
    body: dict[str, Any] = {
        "agents": agents_body(agents, opts),
        "formation": encode_array(formation, "formation", threshold=opts.binary_threshold),
    }
    _put(
        body,
        "allowed_edges",
        None if allowed_edges is None else edges_body(allowed_edges, "allowed_edges"),
    )
    _put(
        body,
        "forbidden_edges",
        None if forbidden_edges is None else edges_body(forbidden_edges, "forbidden_edges"),
    )
    _put(body, "alpha", alpha)
    _put(body, "objective", objective)
    _put(body, "certificate", certificate)
    _put(body, "max_gain", max_gain)
    _put(body, "root", root)
    _put(body, "rounds", rounds)
    _put(body, "link_cost", None if link_cost is None else [float(c) for c in link_cost])
    _put(body, "time_limit", time_limit)
    _design_options(
        body,
        opts,
        n=int(np.size(formation)),
        dense=True,
        tol=tol,
        output=output,
        encoding=encoding,
        simulate=simulate,
        render=render,
    )
    return Call("POST", "/v1/topology/design", body, t.TopologyDesign.from_wire)


def design_reference(design: Any) -> dict[str, Any]:
    """``{"endpoint", "body"}`` from an :class:`~formation_client.Example`, a pair or a mapping."""
    if isinstance(design, t.Example):
        return {"endpoint": design.endpoint, "body": dict(design.body)}
    if isinstance(design, Mapping) and set(design) >= {"endpoint", "body"}:
        return {"endpoint": str(design["endpoint"]), "body": dict(design["body"])}
    if isinstance(design, tuple) and len(design) == 2:
        return {"endpoint": str(design[0]), "body": dict(design[1])}
    raise ValueError(
        "design: give the request that makes it, as (endpoint, body), "
        f"{{'endpoint': ..., 'body': ...}}, an Example or a kept design's id; got {design!r}."
    )


def design_field(design: Any, opts: Options) -> dict[str, Any]:
    """``{"design": {"endpoint", "body"}}`` of the request that makes ``design``, or
    ``{"design_id": design}`` for a kept design's id (32 hex digits: ``?keep=true``, a job's)."""
    if isinstance(design, str) and re.fullmatch("[0-9a-f]{32}", design):
        return {"design_id": design}
    ref = design_reference(design)
    body = value_body(ref["body"], "design", opts)
    return {"design": {"endpoint": ref["endpoint"], "body": body}}


def simulate(
    opts: Options,
    design: Any,
    x0: Any,
    t_final: float,
    *,
    samples: int | None = None,
    method: str | None = None,
    encoding: Encoding | None = None,
    render: Literal["svg"] | None = None,
) -> Call[t.Simulation]:
    """``POST /v1/simulate``: simulate the design made by ``design`` from ``x0`` to ``t_final``.

    ``design`` is the request that makes it: ``(endpoint, body)``,
    ``{"endpoint", "body"}`` or an :class:`~formation_client.Example`, or the id of a
    kept design (a ``str``: a succeeded job's id, or ``Design-Id`` of ``?keep=true``).  The
    service recomputes the design and solves the closed loop exactly (docs/theory.md §9).
    """
    body: dict[str, Any] = {
        **design_field(design, opts),
        "x0": encode_array(np.asarray(x0, dtype=complex), "x0", threshold=opts.binary_threshold),
        "t_final": float(t_final),
    }
    _put(body, "samples", samples)
    _put(body, "method", method)
    n = int(np.size(x0))
    _put(body, "encoding", _encoding(encoding, 2 * n * int(samples or 201), opts))
    _put(body, "render", render)
    return Call("POST", "/v1/simulate", body, t.Simulation.from_wire)


def examples(opts: Options) -> Call[list[t.Example]]:
    """``GET /v1/examples``: the paper's worked examples as ready-to-send bodies."""

    def parse(data: Any) -> list[t.Example]:
        return [t.Example.from_wire(e) for e in data["examples"]]

    return Call("GET", "/v1/examples", None, parse)


def example(opts: Options, name: str) -> Call[t.Example]:
    """``GET /v1/examples/{name}``: one example (``NotFoundError`` for an unknown name)."""
    return Call("GET", f"/v1/examples/{quote(name, safe='')}", None, t.Example.from_wire)


def health(opts: Options) -> Call[t.Health]:
    """``GET /health``: liveness and the server's version."""
    return Call("GET", "/health", None, t.Health.from_wire)


#: the builders of the GET endpoints (the POST endpoints' are listed in the generated
#: :mod:`formation_client._table`, from the service's endpoint table)
GET_BUILDERS: dict[str, Callable[..., Call[Any]]] = {
    "examples": examples,
    "example": example,
    "health": health,
}
