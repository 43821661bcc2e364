"""``POST /v1/formations/affine``: formations in 2-D and 3-D — request builder and result type.

The builder has the signature and docstring of the client method
``affine_formation`` (``DesignerClient`` and ``AsyncDesignerClient`` make it
from this function, as for every builder of :mod:`formation_client._table`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ._endpoints import Call, Options, agents_body, edges_body
from ._wire import decode_tree, encode_array

__all__ = ["AffineFormation", "AffineMap", "affine_formation", "summary_lines"]

PATH = "/v1/formations/affine"


@dataclass(frozen=True)
class AffineMap:
    """``X = P G + 1 tᵀ``: the affine image the agents reach."""

    linear: np.ndarray
    translation: np.ndarray
    singular_values: np.ndarray
    is_similarity: bool
    scale: float
    reflection: bool
    description: str

    @classmethod
    def from_wire(cls, data: Mapping[str, Any] | None) -> AffineMap | None:
        if data is None:
            return None
        return cls(
            linear=np.asarray(data["linear"], dtype=float),
            translation=np.asarray(data["translation"], dtype=float),
            singular_values=np.asarray(data["singular_values"], dtype=float),
            is_similarity=bool(data["is_similarity"]),
            scale=float(data["scale"]),
            reflection=bool(data["reflection"]),
            description=str(data["description"]),
        )


@dataclass(frozen=True)
class AffineFormation:
    """The answer of ``/v1/formations/affine`` (arrays decoded to numpy / scipy.sparse)."""

    dimension: int
    leaders: list[int]
    order: list[int]
    anchors: np.ndarray
    weights: np.ndarray
    eigenvalues: np.ndarray
    closed_loop: Any
    gain: Any
    offset: np.ndarray
    targets: np.ndarray | None
    target_map: AffineMap | None
    predicted_map: AffineMap | None
    limit: np.ndarray | None
    verification: dict[str, Any]
    trajectory: dict[str, Any] | None
    raw: dict[str, Any]

    @property
    def converges(self) -> bool:
        return bool(self.verification["converges"])

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> AffineFormation:
        tree = decode_tree(dict(data))

        def real(value: Any) -> np.ndarray | None:
            return None if value is None else np.asarray(value, dtype=float)

        closed_loop, gain = tree["closed_loop"], tree["gain"]
        return cls(
            dimension=int(tree["dimension"]),
            leaders=list(tree["leaders"]),
            order=list(tree["order"]),
            anchors=np.asarray(tree["anchors"], dtype=np.int64),
            weights=np.asarray(tree["weights"], dtype=float),
            eigenvalues=np.asarray(tree["eigenvalues"], dtype=float),
            closed_loop=closed_loop.real if hasattr(closed_loop, "real") else closed_loop,
            gain=gain.real if hasattr(gain, "real") else gain,
            offset=np.asarray(tree["offset"], dtype=float),
            targets=real(tree.get("targets")),
            target_map=AffineMap.from_wire(tree.get("target_map")),
            predicted_map=AffineMap.from_wire(tree.get("predicted_map")),
            limit=real(tree.get("limit")),
            verification=dict(tree["verification"]),
            trajectory=tree.get("trajectory"),
            raw=tree,
        )


def affine_formation(
    opts: Options,
    positions: Any,
    *,
    agents: Any = None,
    leaders: Sequence[int] | None = None,
    anchors: Sequence[Sequence[int]] | None = None,
    allowed_links: Iterable[Any] | None = None,
    eigenvalues: Any = None,
    margin: float | None = None,
    targets: Any = None,
    pose: Mapping[str, Any] | None = None,
    leader_gain: float | None = None,
    initial_positions: Any = None,
    simulate: Mapping[str, Any] | None = None,
    tol: float | None = None,
    output: Literal["auto", "dense", "sparse"] | None = None,
    encoding: Literal["json", "base64"] | None = None,
) -> Call[AffineFormation]:
    """``POST /v1/formations/affine``: a formation of real points in 2-D or 3-D.

    ``positions`` is the formation ``P`` (N × 2 or N × 3).  ``d + 1`` leaders
    (chosen, or ``leaders``) and barycentric anchors (automatic, ``anchors``,
    or among ``allowed_links`` as ``(source, target)`` pairs).  Pin the leaders
    with ``targets`` ((d + 1) × d) or ``pose={"scale", "rotation",
    "translation"}``; ``initial_positions`` predicts the limit, and
    ``simulate={"t_final", "samples"}`` returns exact trajectories.
    """

    t = opts.binary_threshold
    body: dict[str, Any] = {"positions": encode_array(positions, "positions", threshold=t)}

    def put(key: str, value: Any) -> None:
        if value is not None:
            body[key] = value

    if agents is not None:
        put("agents", agents_body(agents, opts))
    put("leaders", None if leaders is None else [int(i) for i in leaders])
    put("anchors", None if anchors is None else [[int(i) for i in row] for row in anchors])
    put("allowed_links", None if allowed_links is None else edges_body(allowed_links, "links"))
    if eigenvalues is not None:
        put("eigenvalues", encode_array(eigenvalues, "eigenvalues", threshold=t))
    put("margin", margin)
    if targets is not None:
        put("targets", encode_array(targets, "targets", threshold=t))
    if pose is not None:
        wire_pose = dict(pose)
        for key in ("rotation", "translation"):
            if wire_pose.get(key) is not None:
                wire_pose[key] = np.asarray(wire_pose[key], dtype=float).tolist()
        put("pose", wire_pose)
    put("leader_gain", leader_gain)
    if initial_positions is not None:
        put("initial_positions", encode_array(initial_positions, "initial_positions", threshold=t))
    put("simulate", None if simulate is None else dict(simulate))
    put("tol", tol)
    put("output", output)
    if encoding is None and int(np.size(positions)) >= t:
        encoding = "base64"
    put("encoding", encoding)
    return Call("POST", PATH, body, AffineFormation.from_wire)


def summary_lines(result: Mapping[str, Any]) -> list[str]:
    """A few lines about an affine answer (decoded JSON), for the command line."""
    v = result["verification"]
    lines = [
        f"affine formation in {result['dimension']}-D: {len(result['order'])} agents, "
        f"leaders {result['leaders']}",
        f"verification: converges {v['converges']} ({v['method']}), kernel residual "
        f"{v['kernel_residual']:.1e}, {v['zero_multiplicity']} zero eigenvalues, margin "
        f"{v['margin']:.6g}, max amplification {v['max_amplification']:.3g}, "
        f"depth {v['max_depth']}",
    ]
    for key in ("target_map", "predicted_map"):
        if result.get(key) is not None:
            lines.append(f"{key.replace('_', ' ')}: {result[key]['description']}")
            break
    if result.get("trajectory") is not None:
        lines.append(f"trajectory: final distance {result['trajectory']['final_distance']:.2e}")
    lines += [f"note: {note}" for note in v["notes"]]
    return lines
