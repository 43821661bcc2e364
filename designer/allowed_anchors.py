"""Anchors of an affine formation from allowed links (docs/theory.md §13).

Each follower's anchors must be among its allowed in-neighbours.  Followers are
placed in rounds from a leader set: an agent is placed as soon as ``d + 1`` of
its allowed in-neighbours are placed and affinely independent (placing more
never hurts, so for given leaders the rounds find the largest placeable set, at
the smallest depth).  What cannot be placed makes the request infeasible, and
the agents are named.  See :mod:`designer.anchors` for the weights and the
amplification.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from .anchors import (
    _NEIGHBOURS,
    FLAT,
    MAX_ANCHOR_CONDITION,
    AnchorPlan,
    _as_leaders,
    _choose_among,
    _diameter,
    _distance_to_hull,
    _finish_plan,
    barycentric_weights,
    check_formation,
)
from .errors import InfeasibleDesignError, InvalidInputError

__all__ = ["anchors_from_allowed"]


def _as_edges(allowed: Any, n: int) -> sp.csr_array:
    """Allowed links as a boolean CSR ``L[i, j]`` = "``i`` may listen to ``j``"."""
    if sp.issparse(allowed) or (isinstance(allowed, np.ndarray) and allowed.shape == (n, n)):
        mat = (
            sp.csr_array(allowed, dtype=bool)
            if sp.issparse(allowed)
            else sp.csr_array(np.asarray(allowed, dtype=bool))
        )
        if mat.shape != (n, n):
            raise InvalidInputError(
                f"allowed as a matrix must be N × N = {n} × {n} (entry [i, j]: i may listen "
                f"to j), got shape {mat.shape}."
            )
        mat = mat.tolil()
        mat.setdiag(False)
        return sp.csr_array(mat.tocsr())
    try:
        pairs = np.asarray(list(allowed))
    except (TypeError, ValueError) as err:
        raise InvalidInputError(
            f"allowed must be (source, target) pairs or an N × N boolean matrix: {err}"
        ) from err
    if pairs.size == 0:
        pairs = np.zeros((0, 2), dtype=np.int64)
    if pairs.ndim != 2 or pairs.shape[1] != 2 or not np.issubdtype(pairs.dtype, np.integer):
        raise InvalidInputError(
            "allowed must be a list of (source, target) integer pairs (the target may listen "
            f"to the source) or an N × N boolean matrix; got an array of shape {pairs.shape}."
        )
    bad = np.flatnonzero(np.any((pairs < 0) | (pairs >= n), axis=1))
    if bad.size:
        raise InvalidInputError(
            f"allowed links {pairs[bad[:10]].tolist()} name agents outside 0..{n - 1}.",
            edges=pairs[bad[:20]].tolist(),
        )
    keep = pairs[:, 0] != pairs[:, 1]
    src, dst = pairs[keep, 0], pairs[keep, 1]
    return sp.csr_array((np.ones(src.size, dtype=bool), (dst, src)), shape=(n, n))


def _greedy_spanning(P: np.ndarray, nodes: np.ndarray, point: int) -> np.ndarray | None:
    """``d + 1`` affinely independent members of ``nodes`` near ``point`` (greedy), or None."""
    d = P.shape[1]
    if nodes.size < d + 1:
        return None
    order = np.argsort(np.linalg.norm(P[nodes] - P[point], axis=1), kind="stable")
    sub = P[nodes]
    size = _diameter(sub)
    chosen = [int(order[0])]
    for _ in range(d):
        dist = _distance_to_hull(sub, chosen)
        nxt = int(np.argmax(dist))
        if dist[nxt] <= FLAT * max(size, 1e-300):
            return None
        chosen.append(nxt)
    return nodes[chosen]


def _place(
    arr: np.ndarray, links: sp.csr_array, lead: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
    """Bootstrap rounds from ``lead``: placed mask, anchors, weights, condition, levels."""
    n, d = arr.shape
    placed = np.zeros(n, dtype=bool)
    placed[lead] = True
    anchors = np.full((n, d + 1), -1, dtype=np.int64)
    weights = np.zeros((n, d + 1))
    condition = np.ones(n)
    gain = np.ones(n)
    levels: list[np.ndarray] = []
    while True:
        counts = links @ placed.astype(np.int64)
        ready = np.flatnonzero(~placed & (counts >= d + 1))
        newly: list[int] = []
        for i in ready.tolist():
            nbrs = links.indices[links.indptr[i] : links.indptr[i + 1]]
            nbrs = nbrs[placed[nbrs]]
            k = min(_NEIGHBOURS, nbrs.size)
            near = nbrs[np.argsort(np.linalg.norm(arr[nbrs] - arr[i], axis=1), kind="stable")[:k]]
            a, w, c = _choose_among(arr, np.asarray([i]), near[None, :], gain, None)
            if a[0, 0] < 0:
                spanning = _greedy_spanning(arr, nbrs, i)
                if spanning is None:
                    continue
                w2, c2 = barycentric_weights(arr, np.asarray([i]), spanning[None, :])
                if not c2[0] <= MAX_ANCHOR_CONDITION:
                    continue
                a, w, c = spanning[None, :], w2, c2
            anchors[i], weights[i], condition[i] = a[0], w[0], c[0]
            newly.append(i)
        if not newly:
            return placed, anchors, weights, condition, levels
        # one round's agents listen only to earlier rounds: the depth is the round
        idx = np.asarray(newly, dtype=np.int64)
        placed[idx] = True
        gain[idx] = (np.abs(weights[idx]) * gain[anchors[idx]]).sum(axis=1)
        levels.append(idx)


def _leader_candidates(arr: np.ndarray, links: sp.csr_array, trials: int) -> list[np.ndarray]:
    """Leader sets to try: the forced leaders (too few in-links) completed by the in-neighbours
    of one follower (so that it is placed at once), for the best-linked followers; last a
    spread simplex."""
    n, d = arr.shape
    indegree = np.diff(links.indptr)
    forced = np.flatnonzero(indegree < d + 1)
    if forced.size > d + 1:
        raise InfeasibleDesignError(
            f"{forced.size} agents have fewer than d + 1 = {d + 1} allowed in-neighbours "
            f"({forced[:20].tolist()}{' …' if forced.size > 20 else ''}), so each would "
            f"have to be a leader, but a {d}-D affine formation has exactly {d + 1}; allow "
            "more links into those agents.",
            agents=forced.tolist(),
            usable_anchors=indegree[forced].tolist(),
        )
    out: list[np.ndarray] = []

    def add(chosen: list[int]) -> None:
        cand = np.sort(np.asarray(chosen, dtype=np.int64))
        if cand.size != d + 1 or np.unique(cand).size != d + 1:
            return
        _, cond = barycentric_weights(arr, cand[:1], cand[None, :])
        if cond[0] <= MAX_ANCHOR_CONDITION and not any(np.array_equal(cand, c) for c in out):
            out.append(cand)

    # a follower w placed at once: d + 1 of its own allowed in-neighbours lead (its
    # neighbours then share them); the agents with the most allowed in-links first
    for w in np.argsort(-indegree, kind="stable").tolist():
        if len(out) >= trials - 1:
            break
        nbrs = links.indices[links.indptr[w] : links.indptr[w + 1]]
        if forced.size:
            pool = np.union1d(forced, nbrs)
            extra = _greedy_spanning(arr, pool, w)
            if extra is not None:
                # keep the forced leaders, fill with the nearest spanning ones
                chosen = forced.tolist()
                for v in extra.tolist():
                    if len(chosen) < d + 1 and v not in chosen:
                        trial = [*chosen, v]
                        if _distance_to_hull(arr, chosen)[v] > FLAT * _diameter(arr):
                            chosen = trial
                add(chosen)
        else:
            spanning = _greedy_spanning(arr, nbrs, w)
            if spanning is not None:
                add(spanning.tolist())
    # and a spread simplex through the forced leaders
    chosen = forced.tolist()
    while len(chosen) < d + 1:
        if chosen:
            dist = _distance_to_hull(arr, chosen)
        else:
            dist = np.linalg.norm(arr - arr.mean(axis=0), axis=1)
        dist[chosen] = -1.0
        chosen.append(int(np.argmax(dist)))
    add(chosen)
    return out


def anchors_from_allowed(
    P: Any, allowed: Any, *, leaders: Any = None, trials: int = 16
) -> AnchorPlan:
    """Anchors among each follower's allowed in-neighbours (docs/theory.md §13).

    Parameters
    ----------
    P : array_like, shape (N, d)
    allowed : iterable of (source, target) or (N, N) boolean array / sparse matrix
        Link ``(j, i)`` (or entry ``[i, j]``): agent ``i`` may listen to ``j``.
    leaders : sequence of int, optional
        Default: the agents with fewer than ``d + 1`` allowed in-neighbours must
        lead; up to ``trials`` leader sets are tried (``d + 1`` allowed
        in-neighbours of one of the best-linked agents, then a spread simplex)
        and the first that places everyone is kept.
    trials : int
        Leader sets tried when ``leaders`` is omitted.

    Raises
    ------
    InfeasibleDesignError
        Some agents never get ``d + 1`` affinely independent allowed anchors
        placed before them (``details["agents"]``, with each one's count of
        usable anchors in ``details["usable_anchors"]``; for the leader set that
        placed the most), or more than ``d + 1`` agents have fewer than
        ``d + 1`` allowed in-neighbours.

    Notes
    -----
    Rounds: every agent whose placed allowed in-neighbours span the space is
    placed (anchored to the best ``d + 1`` of its nearest ones, as in
    :func:`automatic_anchors`).  Placing more never hurts, so for given
    leaders this finds the largest placeable set, with the smallest depth.
    O(trials · rounds · (N + |E|)).
    """
    arr = check_formation(P)
    links = _as_edges(allowed, arr.shape[0])
    d = arr.shape[1]
    if leaders is None:
        candidates = _leader_candidates(arr, links, max(1, int(trials)))
    else:
        candidates = [_as_leaders(arr, leaders)]
    best: tuple[np.ndarray, tuple[Any, ...]] | None = None
    for lead in candidates:
        result = _place(arr, links, lead)
        if result[0].all():
            placed, anchors, weights, condition, levels = result
            return _finish_plan(lead, levels, anchors, weights, condition, "allowed")
        if best is None or result[0].sum() > best[1][0].sum():
            best = (lead, result)
    if best is None:
        raise InfeasibleDesignError(
            f"no d + 1 = {d + 1} affinely independent leaders fit the allowed links.", agents=[]
        )
    lead, (placed, *_rest) = best
    left = np.flatnonzero(~placed)
    usable = (links @ placed.astype(np.int64))[left]
    shown = left[:20].tolist()
    raise InfeasibleDesignError(
        f"no order gives agent(s) {shown}{' …' if left.size > 20 else ''} d + 1 = {d + 1} "
        f"affinely independent allowed anchors placed before them (usable anchors: "
        f"{usable[:20].tolist()}; leaders {lead.tolist()}"
        + (f", best of {len(candidates)} leader sets tried" if len(candidates) > 1 else "")
        + "); allow links into them from agents whose points span the space, or choose "
        "other leaders.",
        agents=left.tolist(),
        usable_anchors=usable.tolist(),
        leaders=lead.tolist(),
    )
