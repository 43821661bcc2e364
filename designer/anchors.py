"""Anchors of a d-dimensional affine formation: who listens to whom, and with what weights.

An affine formation (docs/theory.md §13) orders the agents so that each follower
``i`` listens to ``d + 1`` *anchors* earlier in the order whose points of ``P`` are
affinely independent; its weights ``αᵢ`` are the barycentric coordinates of
``Pᵢ`` in those anchors (``Σₖ αᵢₖ Pₐₖ = Pᵢ``, ``Σₖ αᵢₖ = 1``).  The first ``d + 1``
agents of the order are the *leaders* (no anchors).  This module checks the
formation (:func:`check_formation`), chooses the leaders (:func:`select_leaders`)
and the anchors, in three ways:

- :func:`automatic_anchors` — a well-conditioned choice: leaders a locally
  maximal-volume simplex (every point's barycentric coordinates in it are at most
  1 in magnitude), followers placed in rounds of doubling size in a fixed random
  order (each round listens only to earlier rounds, so the order is at most
  ``log₂ N`` rounds deep), each anchored to the ``d + 1`` of its nearest earlier
  agents (or the leaders) that minimise its *amplification* (below), among
  subsets whose scaled barycentric system is well conditioned;
- :func:`designer.allowed_anchors.anchors_from_allowed` — anchors among each follower's allowed
  in-neighbours, placed in rounds as soon as ``d + 1`` affinely independent ones
  are placed (the largest placeable set; what is left is infeasible and named);
- :func:`given_anchors` — the user's anchors, validated (an order exists, each
  set affinely independent).

The *amplification* of agent ``i`` is ``gᵢ = Σₖ |αᵢₖ| g_{aₖ}`` with ``g = 1`` at
the leaders: the limit position of ``i`` moves by at most ``gᵢ`` times the
largest displacement of a leader (its limit is the same barycentric combination
of its anchors' limits).  ``g = 1`` for convex combinations.

All indices are 0-based.  Cost: O(N log N) for the automatic choice (k-d trees,
batched small solves), O(N + |E|) rounds of sparse products for allowed links.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from ._checks import as_matrix
from .errors import InvalidInputError

__all__ = [
    "AnchorPlan",
    "check_formation",
    "select_leaders",
    "barycentric_weights",
    "automatic_anchors",
    "given_anchors",
    "MAX_ANCHOR_CONDITION",
]

#: a scaled barycentric system above this condition number counts as affinely dependent
MAX_ANCHOR_CONDITION = 1e8
#: the automatic choice prefers anchor sets below this condition number (well conditioned)
_PREFERRED_CONDITION = 1e3
#: points closer than this fraction of the formation's diameter are coincident
COINCIDENT = 1e-9
#: an agent farther than this fraction of the diameter from a plane/line is off it
FLAT = 1e-9
#: candidate anchors per follower for the automatic choice (nearest earlier agents)
_NEIGHBOURS = 5
#: followers solved together (bounds the batched solves' memory)
_CHUNK = 4096


@dataclass(frozen=True, eq=False)
class AnchorPlan:
    """Leaders, order, anchors and barycentric weights of an affine formation.

    Attributes
    ----------
    leaders : ndarray of int64, shape (d + 1,)
        The agents without anchors (the roots of the graph).
    order : ndarray of int64, shape (N,)
        Leaders first; every follower after all of its anchors.  ``M`` permuted
        by it is block lower triangular (docs/theory.md §13).
    anchors : ndarray of int64, shape (N, d + 1)
        ``anchors[i]`` are the agents ``i`` listens to; ``−1`` rows for leaders.
    weights : ndarray of float64, shape (N, d + 1)
        Barycentric coordinates ``αᵢ`` of ``Pᵢ`` in its anchors (rows sum to 1);
        zero rows for leaders.
    depth : ndarray of int64, shape (N,)
        0 for leaders, else ``1 + max`` over its anchors.
    condition : ndarray of float64, shape (N,)
        1-norm condition number of each follower's scaled barycentric system
        (anchors shifted to the follower and scaled to unit size); 1 for leaders.
    amplification : ndarray of float64, shape (N,)
        ``gᵢ = Σₖ |αᵢₖ| g_{anchorₖ}``, ``g = 1`` at leaders (see module notes).
    method : {"automatic", "allowed", "given"}
    """

    leaders: np.ndarray
    order: np.ndarray
    anchors: np.ndarray
    weights: np.ndarray
    depth: np.ndarray
    condition: np.ndarray
    amplification: np.ndarray
    method: str

    @property
    def n(self) -> int:
        return int(self.order.size)

    @property
    def dimension(self) -> int:
        return int(self.leaders.size - 1)

    @property
    def followers(self) -> np.ndarray:
        return self.order[self.leaders.size :]

    def summary(self) -> dict[str, float | int]:
        """Largest weight, depth, condition number and amplification (JSON-friendly)."""
        f = self.followers
        if f.size == 0:
            return {
                "max_weight": 0.0,
                "max_depth": 0,
                "max_condition": 1.0,
                "max_amplification": 1.0,
            }
        return {
            "max_weight": float(np.abs(self.weights[f]).max()),
            "max_depth": int(self.depth.max()),
            "max_condition": float(self.condition[f].max()),
            "max_amplification": float(self.amplification.max()),
        }


# ---------------------------------------------------------------------------
# the formation itself


def _diameter(P: np.ndarray) -> float:
    """The bounding box's diagonal: within a factor √d of the diameter, O(N d)."""
    return float(np.linalg.norm(P.max(axis=0) - P.min(axis=0)))


def check_formation(P: Any) -> np.ndarray:
    """Validate a formation ``P`` (N × d, d = 2 or 3, real) and return it as float64.

    Raises
    ------
    InvalidInputError
        Not a real finite N × 2 or N × 3 array; fewer than ``d + 1`` agents;
        coincident points (names the pairs); all points on one line (2-D) or
        one plane (3-D) — an affine formation needs ``d + 1`` affinely
        independent points (the message says what to change).

    Notes
    -----
    O(N log N) (a k-d tree for the coincidence test).
    """
    arr = as_matrix("P", P)
    if np.iscomplexobj(arr):
        raise InvalidInputError(
            "P must be real positions, one row per agent and one column per axis (N × 2 or "
            "N × 3); planar formations given as complex numbers go to designer.formation."
        )
    n, d = arr.shape
    if d not in (2, 3):
        raise InvalidInputError(
            f"P must have 2 or 3 columns (x, y[, z]), one row per agent; got shape {arr.shape}."
            + (" Did you pass the transpose?" if n in (2, 3) else "")
        )
    if n < d + 1:
        raise InvalidInputError(
            f"a {d}-D affine formation needs at least d + 1 = {d + 1} agents (the leaders), "
            f"got {n}."
        )
    size = _diameter(arr)
    if size == 0.0:
        raise InvalidInputError("all points of P coincide; give distinct positions.")
    pairs = cKDTree(arr).query_pairs(r=COINCIDENT * size, output_type="ndarray")
    if pairs.size:
        shown = [[int(i), int(j)] for i, j in pairs[:10]]
        raise InvalidInputError(
            f"P has coincident points: agents {shown}"
            + (f" (and {len(pairs) - 10} more pairs)" if len(pairs) > 10 else "")
            + f" are within {COINCIDENT:g} of the formation's size of each other; two agents "
            "cannot hold the same position — move one of each pair.",
            pairs=shown,
        )
    _spread_simplex(arr)  # raises on a flat formation
    return arr


def _distance_to_hull(P: np.ndarray, chosen: list[int]) -> np.ndarray:
    """Distance of every point of ``P`` from the affine hull of ``P[chosen]``."""
    base = P[chosen[0]]
    rel = P - base
    if len(chosen) == 1:
        return np.linalg.norm(rel, axis=1)
    q, _ = np.linalg.qr((P[chosen[1:]] - base).T)
    return np.linalg.norm(rel - (rel @ q) @ q.T, axis=1)


def _spread_simplex(P: np.ndarray) -> list[int]:
    """``d + 1`` well-spread, affinely independent agents (greedy), or a clear refusal."""
    n, d = P.shape
    size = _diameter(P)
    first = int(np.argmax(np.linalg.norm(P - P.mean(axis=0), axis=1)))
    chosen = [first]
    for k in range(1, d + 1):
        dist = _distance_to_hull(P, chosen)
        nxt = int(np.argmax(dist))
        if dist[nxt] <= FLAT * size:
            what = "one line" if k == 2 else "one plane" if k == 3 else "one point"
            fix = (
                "move at least one agent off that line"
                if k == 2
                else "move at least one agent off that plane, or give the formation in 2-D "
                "(an N × 2 P) if it is planar"
            )
            raise InvalidInputError(
                f"P is degenerate: all {n} points lie on {what} (through agents {chosen}, "
                f"farthest agent {float(dist[nxt]):.3g} away at a formation size of "
                f"{size:.3g}), so fewer than d + 1 = {d + 1} of them are affinely independent "
                f"and no {d}-D affine formation has this shape; {fix}.",
                leaders=chosen,
            )
        chosen.append(nxt)
    return chosen


def _plain_barycentric(P: np.ndarray, simplex: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Barycentric coordinates (N × (d + 1)) of ``points`` in one simplex."""
    d = P.shape[1]
    base = P[simplex[0]]
    E = (P[simplex[1:]] - base).T  # d × d
    rest = np.linalg.solve(E, (P[points] - base).T).T
    return np.hstack([1.0 - rest.sum(axis=1, keepdims=True), rest]).reshape(-1, d + 1)


def select_leaders(P: Any, *, swaps: int = 20) -> np.ndarray:
    """``d + 1`` leaders spanning the formation: a locally maximal-volume simplex.

    A greedy start (farthest from the centroid, then farthest from the affine
    hull of those chosen) improved by exchanges: when a point has a barycentric
    coordinate ``|α_k| > 1`` in the current simplex, swapping it for vertex ``k``
    multiplies the volume by ``|α_k|``.  At the end every point's coordinates are
    at most 1 in magnitude (unless ``swaps`` ran out), so anchoring to the
    leaders has weights ``|α| ≤ 1`` and amplification ``≤ 2d + 1``.

    Returns the leaders sorted by index.  O(N d · swaps).
    """
    return _select_leaders(check_formation(P), swaps)


def _select_leaders(arr: np.ndarray, swaps: int = 20) -> np.ndarray:
    simplex = np.asarray(_spread_simplex(arr), dtype=np.int64)
    everyone = np.arange(arr.shape[0])
    for _ in range(swaps):
        alpha = np.abs(_plain_barycentric(arr, simplex, everyone))
        flat = int(np.argmax(alpha))
        point, vertex = divmod(flat, simplex.size)
        if alpha[point, vertex] <= 1.0 + 1e-9:
            break
        simplex[vertex] = point
    return np.sort(simplex)


# ---------------------------------------------------------------------------
# barycentric coordinates, batched


def barycentric_weights(
    P: np.ndarray, points: np.ndarray, anchor_sets: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Barycentric coordinates of ``P[points]`` in ``P[anchor_sets]`` and their condition.

    ``anchor_sets`` has shape ``(..., d + 1)`` with leading shape that of
    ``points``.  Each system is shifted to the point and scaled to unit size
    (``α`` is invariant under both), so the condition number measures affine
    independence only (the 1-norm condition number).  A (nearly) singular set
    gets ``α = nan`` and condition ``inf``.

    Returns ``(alpha, condition)`` of shapes ``(..., d + 1)`` and ``(...)``.
    O(count · d³).
    """
    d = P.shape[1]
    rel = P[anchor_sets] - P[points][..., None, :]  # (..., d+1, d)
    scale = np.linalg.norm(rel, axis=-1).max(axis=-1)
    scale = np.where(scale > 0, scale, 1.0)
    rel = rel / scale[..., None, None]
    system = np.concatenate([np.swapaxes(rel, -1, -2), np.ones(rel.shape[:-1])[..., None, :]], -2)
    # entries are O(1): a determinant at rounding level is a (nearly) flat anchor set; the
    # others have no zero pivot, so the batched inverse cannot fail
    good = np.abs(np.linalg.det(system)) > 64 * np.finfo(float).eps
    alpha = np.full(system.shape[:-1], np.nan)
    cond = np.full(system.shape[:-2], np.inf)
    if np.any(good):
        sub = system[good]
        inv = np.linalg.inv(sub)
        alpha[good] = inv[..., :, d]  # the solution for the right-hand side e_{d+1}
        # 1-norm condition number ‖S‖₁ ‖S⁻¹‖₁ (exact, no SVD)
        cond[good] = np.abs(sub).sum(axis=-2).max(axis=-1) * np.abs(inv).sum(axis=-2).max(axis=-1)
    return alpha, cond


def _finish_plan(
    leaders: np.ndarray,
    levels: list[np.ndarray],
    anchors: np.ndarray,
    weights: np.ndarray,
    condition: np.ndarray,
    method: str,
) -> AnchorPlan:
    """Order, depth and amplification from the followers' levels (each listens to earlier ones).

    One vectorised pass per level: O(N (d + 1)).
    """
    n = anchors.shape[0]
    depth = np.zeros(n, dtype=np.int64)
    gain = np.ones(n)
    for level in levels:
        a = anchors[level]
        depth[level] = 1 + depth[a].max(axis=1)
        gain[level] = (np.abs(weights[level]) * gain[a]).sum(axis=1)
    condition = condition.copy()
    condition[leaders] = 1.0
    order = np.concatenate([leaders, *levels]).astype(np.int64)
    return AnchorPlan(
        leaders=np.sort(leaders).astype(np.int64),
        order=order,
        anchors=anchors.astype(np.int64),
        weights=weights,
        depth=depth,
        condition=condition,
        amplification=gain,
        method=method,
    )


def _choose_among(
    P: np.ndarray,
    points: np.ndarray,
    candidates: np.ndarray,
    gain: np.ndarray,
    leaders: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each point, the best ``d + 1`` of its candidate anchors (rows; −1 = none).

    Subsets of the candidates (plus the leaders, when given) with a preferred
    condition number, scored by amplification ``Σ |α| g``; then any subset
    below :data:`MAX_ANCHOR_CONDITION`.  Returns anchors (−1 rows when no
    subset is usable), weights and condition.
    """
    d = P.shape[1]
    k = candidates.shape[1]
    subsets = np.asarray(list(combinations(range(k), d + 1)), dtype=np.int64)
    sets = candidates[:, subsets]  # (n, S, d+1)
    if leaders is not None:
        sets = np.concatenate([sets, np.broadcast_to(leaders, (points.size, 1, d + 1))], axis=1)
    usable = np.all(sets >= 0, axis=-1)
    safe = np.where(sets >= 0, sets, 0)
    alpha, cond = barycentric_weights(P, np.broadcast_to(points[:, None], usable.shape), safe)
    cond = np.where(usable, cond, np.inf)
    score = np.where(np.isfinite(alpha).all(-1), (np.abs(alpha) * gain[safe]).sum(-1), np.inf)
    preferred = np.where(cond <= _PREFERRED_CONDITION, score, np.inf)
    fallback = np.where(cond <= MAX_ANCHOR_CONDITION, score + 1e6, np.inf)
    total = np.minimum(preferred, fallback)
    best = np.argmin(total, axis=1)
    rows = np.arange(points.size)
    ok = np.isfinite(total[rows, best])
    anchors = np.where(ok[:, None], sets[rows, best], -1)
    weights = np.where(ok[:, None], alpha[rows, best], 0.0)
    return anchors, weights, np.where(ok, cond[rows, best], np.inf)


# ---------------------------------------------------------------------------
# the three ways to anchor


def _as_leaders(P: np.ndarray, leaders: Any) -> np.ndarray:
    n, d = P.shape
    try:
        arr = np.asarray(leaders)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"leaders must be a list of {d + 1} agent indices: {err}") from err
    if arr.ndim != 1 or arr.size != d + 1 or not np.issubdtype(arr.dtype, np.integer):
        raise InvalidInputError(
            f"leaders must be a list of d + 1 = {d + 1} distinct agent indices, got {leaders!r}."
        )
    arr = arr.astype(np.int64)
    if np.any((arr < 0) | (arr >= n)) or np.unique(arr).size != arr.size:
        raise InvalidInputError(
            f"leaders must be d + 1 = {d + 1} distinct indices in 0..{n - 1}, got {arr.tolist()}."
        )
    _, cond = barycentric_weights(P, arr[:1], arr[None, :])
    if not cond[0] <= MAX_ANCHOR_CONDITION:
        raise InvalidInputError(
            f"leaders {arr.tolist()} are not affinely independent (their points lie on one "
            f"{'line' if d == 2 else 'plane'}; condition {float(cond[0]):.3g}); choose d + 1 "
            "leaders that span the formation, or omit leaders to have them chosen.",
            leaders=arr.tolist(),
        )
    return np.sort(arr)


def automatic_anchors(P: Any, *, leaders: Any = None, seed: int = 0) -> AnchorPlan:
    """A well-conditioned, shallow choice of leaders and anchors (module notes).

    Parameters
    ----------
    P : array_like, shape (N, d)
    leaders : sequence of int, optional
        ``d + 1`` affinely independent agents; default :func:`select_leaders`.
    seed : int
        Seed of the random placement order (the result is deterministic).

    Notes
    -----
    Rounds of doubling size (``⌈log₂(N/(d+1))⌉`` of them) bound the depth; in
    each round a k-d tree of the agents already placed gives every new follower
    its nearest placed agents, and all ``(d+1)``-subsets of the 5 nearest plus
    the leaders are scored by amplification.  The leaders' simplex is always a
    candidate, so every amplification is at most that of anchoring to the
    leaders (``≤ 2d + 1`` with :func:`select_leaders`).  O(N log N).
    """
    arr = check_formation(P)
    n, d = arr.shape
    lead = _select_leaders(arr) if leaders is None else _as_leaders(arr, leaders)
    is_leader = np.zeros(n, dtype=bool)
    is_leader[lead] = True
    rest = np.flatnonzero(~is_leader)
    rest = rest[np.random.default_rng(seed).permutation(rest.size)]
    anchors = np.full((n, d + 1), -1, dtype=np.int64)
    weights = np.zeros((n, d + 1))
    condition = np.ones(n)
    gain = np.ones(n)
    placed = list(lead.tolist())
    levels: list[np.ndarray] = []
    start = 0
    while start < rest.size:
        stop = min(rest.size, start + len(placed))
        batch = rest[start:stop]
        pool = np.asarray(placed, dtype=np.int64)
        k = min(_NEIGHBOURS, pool.size)
        tree = cKDTree(arr[pool])
        for lo in range(0, batch.size, _CHUNK):
            pts = batch[lo : lo + _CHUNK]
            _, idx = tree.query(arr[pts], k=k)
            cand = pool[np.asarray(idx).reshape(pts.size, k)]
            a, w, c = _choose_among(arr, pts, cand, gain, lead)
            # the leaders' simplex is a candidate and well conditioned: never unusable
            assert np.all(a >= 0)
            anchors[pts], weights[pts], condition[pts] = a, w, c
            gain[pts] = (np.abs(w) * gain[a]).sum(axis=1)
        placed.extend(batch.tolist())
        levels.append(batch)
        start = stop
    return _finish_plan(lead, levels, anchors, weights, condition, "automatic")


def given_anchors(P: Any, anchors: Any) -> AnchorPlan:
    """Validate the user's anchors: ``anchors[i]`` (``d + 1`` agents) or −1 / None for leaders.

    ``anchors`` is an ``(N, d + 1)`` integer array with rows of ``−1`` for the
    leaders, or a mapping ``{follower: [d + 1 anchors]}`` (agents not in it
    lead).  Exactly ``d + 1`` leaders, affinely independent; every anchor set
    affinely independent; no cycle (an order must exist).

    Raises
    ------
    InvalidInputError
        Names the agents whose anchors are wrong (and why).  O(N).
    """
    arr = check_formation(P)
    n, d = arr.shape
    table = np.full((n, d + 1), -1, dtype=np.int64)
    if isinstance(anchors, dict):
        for key, row in anchors.items():
            if not isinstance(key, int | np.integer) or not 0 <= int(key) < n:
                raise InvalidInputError(f"anchors key {key!r} is not an agent index in 0..{n - 1}.")
            vals = np.asarray(row)
            if vals.shape != (d + 1,) or not np.issubdtype(vals.dtype, np.integer):
                raise InvalidInputError(
                    f"anchors[{key}] must be d + 1 = {d + 1} agent indices, got {row!r}."
                )
            table[int(key)] = vals
    else:
        vals = np.asarray(anchors)
        if vals.shape != (n, d + 1) or not np.issubdtype(vals.dtype, np.integer):
            raise InvalidInputError(
                f"anchors must be an N × (d + 1) = {n} × {d + 1} integer array (−1 rows for "
                f"the leaders) or a dict {{follower: anchors}}, got shape {vals.shape}."
            )
        table[:] = vals
    lead_rows = np.all(table == -1, axis=1)
    lead = np.flatnonzero(lead_rows)
    if lead.size != d + 1:
        raise InvalidInputError(
            f"anchors leave {lead.size} agents without anchors ({lead[:20].tolist()}); a "
            f"{d}-D affine formation has exactly d + 1 = {d + 1} leaders.",
            agents=lead.tolist(),
        )
    lead = _as_leaders(arr, lead)
    fol = np.flatnonzero(~lead_rows)
    rows = table[fol]
    bad = fol[np.any((rows < 0) | (rows >= n) | (rows == fol[:, None]), axis=1)]
    dup = fol[np.array([np.unique(r).size != d + 1 for r in rows], dtype=bool)] if fol.size else fol
    bad = np.union1d(bad, dup)
    if bad.size:
        raise InvalidInputError(
            f"agent(s) {bad[:20].tolist()} have invalid anchors (each follower needs d + 1 = "
            f"{d + 1} distinct other agents in 0..{n - 1}).",
            agents=bad.tolist(),
        )
    alpha, cond = barycentric_weights(arr, fol, rows)
    flat = fol[~(cond <= MAX_ANCHOR_CONDITION)]
    if flat.size:
        raise InvalidInputError(
            f"agent(s) {flat[:20].tolist()} have anchors that are not affinely independent "
            f"(on one {'line' if d == 2 else 'plane'}); give each follower d + 1 = {d + 1} "
            "anchors whose points span the space.",
            agents=flat.tolist(),
        )
    # an order: Kahn's algorithm on anchor → follower
    graph = sp.csr_array(
        (np.ones(rows.size, dtype=np.int8), (np.repeat(fol, d + 1), rows.ravel())), shape=(n, n)
    )
    from scipy.sparse.csgraph import connected_components  # noqa: PLC0415

    ncomp, labels = connected_components(graph, directed=True, connection="strong")
    sizes = np.bincount(labels, minlength=ncomp)
    cyclic = np.flatnonzero(sizes[labels] > 1)
    if cyclic.size:
        raise InvalidInputError(
            f"anchors form a cycle through agent(s) {cyclic[:20].tolist()}: no order puts "
            "every follower after its anchors; break the cycle.",
            agents=cyclic.tolist(),
        )
    out = graph.T.tocsr()  # anchor → follower
    remaining = np.full(n, d + 1, dtype=np.int64)
    remaining[lead] = 0
    levels: list[np.ndarray] = []
    frontier = lead.tolist()
    while frontier:
        nxt: list[int] = []
        for v in frontier:
            for c in out.indices[out.indptr[v] : out.indptr[v + 1]].tolist():
                remaining[c] -= 1
                if remaining[c] == 0:
                    nxt.append(c)
        frontier = nxt
        if frontier:
            levels.append(np.asarray(frontier, dtype=np.int64))
    weights = np.zeros((n, d + 1))
    weights[fol] = alpha
    condition = np.ones(n)
    condition[fol] = cond
    return _finish_plan(lead, levels, table, weights, condition, "given")
