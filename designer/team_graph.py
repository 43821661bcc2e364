"""Communication graphs between agents of a team (docs/theory.md §1, §4, §12).

The graph is between **agents**, not states: edge ``j → i`` iff the block
``M[i, j]`` of the closed loop is nonzero (``i ≠ j``).  For each edge it says
what agent ``i`` uses of agent ``j``: its position only — every row of the
block is a multiple of ``C_j``, so ``i`` needs only ``y_j``, a quantity a
neighbour can measure — or which of ``j``'s state components.  Since the
stacked ``B`` is block diagonal with ``Ker Bᵢ = 0``, the block ``M[i, j] =
Bᵢ F[i, j]`` uses the same components of ``xⱼ`` as the gain block.

Everything is vectorised over the stored entries: O(nnz log nnz).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from .graph import DEFAULT_TOL, Graph, graph_of, zero_threshold
from .team import Team

__all__ = ["AgentGraph", "agent_graph"]


@dataclass(frozen=True, eq=False)
class AgentGraph:
    """Edges between agents and what each agent uses of its neighbours.

    Attributes
    ----------
    graph : Graph
        The agent-level :class:`designer.Graph` (roots, kind, …); an edge's
        weight is the block's entry of largest magnitude (for first-order
        agents, ``M[i, j]`` itself).
    sources, targets : ndarray of int64
        Edge ``k`` is ``sources[k] → targets[k]`` (sorted by target, then source).
    position_only : ndarray of bool
        Edge ``k`` needs only the source's position ``y_j = C_j x_j``.
    tolerance : float
    """

    graph: Graph
    sources: np.ndarray
    targets: np.ndarray
    position_only: np.ndarray
    tolerance: float
    _team: Team
    _indptr: np.ndarray
    _columns: np.ndarray

    @property
    def edge_count(self) -> int:
        return int(self.sources.size)

    def components(self, k: int) -> tuple[str, ...]:
        """The state components of ``sources[k]`` that ``targets[k]`` uses (by label)."""
        lo, hi = int(self._indptr[k]), int(self._indptr[k + 1])
        model = self._team.model_of(int(self.sources[k]))
        return tuple(model.labels[c] for c in np.unique(self._columns[lo:hi]).tolist())

    def uses(self, k: int) -> str:
        """``"position"`` or the used components joined by ``+``."""
        return "position" if bool(self.position_only[k]) else "+".join(self.components(k))

    def to_dict(self, limit: int | None = None) -> list[dict[str, Any]]:
        """Edges as ``{source, target, uses, components}`` (the first ``limit`` of them)."""
        count = self.edge_count if limit is None else min(limit, self.edge_count)
        return [
            {
                "source": int(self.sources[k]),
                "target": int(self.targets[k]),
                "uses": "position" if bool(self.position_only[k]) else "state",
                "components": list(self.components(k)),
            }
            for k in range(count)
        ]


def _row_major(major: np.ndarray, minor: np.ndarray) -> bool:
    """True when entries are sorted by ``major``, then ``minor`` (no sort needed)."""
    if major.size < 2:
        return True
    dm = np.diff(major)
    return bool(np.all(dm >= 0) and np.all((dm > 0) | (np.diff(minor) >= 0)))


def position_rows(
    team: Team, rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, tol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Group off-block entries by (row, source agent) and test ``row ∝ C_j``.

    ``rows``/``cols``/``vals`` are entries of a matrix whose columns are the
    stacked state and whose entries all lie outside the diagonal blocks.
    Returns, per group (sorted by row then source agent): the row, the source
    agent, the fitted gain ``g`` (``row ≈ g C_j``) and whether it fits to
    ``tol`` relative to the row block's norm.
    """
    src = team.state_agent[cols]
    if _row_major(rows, cols):  # canonical CSR order: (row, source) groups are contiguous
        r, s, c, v = rows, src, cols, vals
    else:
        order = np.lexsort((cols, src, rows))
        r, s, c, v = rows[order], src[order], cols[order], vals[order]
    start = np.flatnonzero(np.r_[True, (r[1:] != r[:-1]) | (s[1:] != s[:-1])])
    kinds = team.kind_array[s]
    lc = c - team.state_offsets[s]
    C_all = [m.C for m in team.models]
    cval = np.empty(c.size, dtype=np.complex128)
    for q, Cq in enumerate(C_all):
        sel = kinds == q
        cval[sel] = Cq[lc[sel]]
    Cnorm2 = np.array([float(np.sum(np.abs(Cq) ** 2)) for Cq in C_all])
    Cnnz = np.array([int(np.count_nonzero(Cq)) for Cq in C_all])
    gk = kinds[start]
    s_vc = np.add.reduceat(v * np.conj(cval), start)
    g = s_vc / Cnorm2[gk]
    gi = np.repeat(np.arange(start.size), np.diff(np.r_[start, c.size]))
    fit = np.add.reduceat(np.abs(v - g[gi] * cval) ** 2, start)
    hits = np.add.reduceat((cval != 0).astype(np.int64), start)
    stored_c2 = np.add.reduceat(np.abs(cval) ** 2, start)
    missing = np.where(hits == Cnnz[gk], 0.0, np.maximum(Cnorm2[gk] - stored_c2, 0.0))
    fit = fit + np.abs(g) ** 2 * missing
    row_norm2 = np.add.reduceat(np.abs(v) ** 2, start)
    ok = np.sqrt(fit) <= tol * np.sqrt(row_norm2)
    return r[start], s[start], g, ok


def agent_graph(
    team: Team, closed_loop: Any, gain: Any = None, *, tol: float = DEFAULT_TOL
) -> AgentGraph:
    """The agent-level graph of a team's closed loop ``M`` (module docstring).

    Parameters
    ----------
    team : Team
    closed_loop : (Σnᵢ, Σnᵢ) array_like or scipy.sparse array
        ``M``.  Entries at or below the relative zero tolerance are not edges.
    gain : unused
        Accepted for symmetry with :func:`designer.graph_of` (the gain's blocks
        use the same components, ``Ker Bᵢ = 0``).
    tol : float

    Notes
    -----
    O(nnz log nnz), vectorised.
    """
    M = sp.csr_array(closed_loop) if not sp.issparse(closed_loop) else closed_loop
    coo = sp.coo_array(M)
    thr = zero_threshold(M, tol)
    r, c, v = coo.row.astype(np.int64), coo.col.astype(np.int64), coo.data
    keep = np.abs(v) > thr
    r, c, v = r[keep], c[keep], v[keep]
    tgt_all, src_all = team.state_agent[r], team.state_agent[c]
    off = tgt_all != src_all
    r, c, v = r[off], c[off], v[off]
    tgt, src = tgt_all[off], src_all[off]
    N = team.size
    pair = tgt * N + src
    if _row_major(pair, c):
        pair_s, c_s, v_s = pair, c, v
    else:
        order = np.lexsort((c, pair))
        pair_s, c_s, v_s = pair[order], c[order], v[order]
    first = (
        np.flatnonzero(np.r_[True, pair_s[1:] != pair_s[:-1]])
        if pair_s.size
        else np.zeros(0, np.int64)
    )
    indptr = np.r_[first, pair_s.size].astype(np.int64)
    targets = pair_s[first] // N if first.size else np.zeros(0, np.int64)
    sources = pair_s[first] % N if first.size else np.zeros(0, np.int64)
    # weight: the block's entry of largest magnitude (first of them)
    if first.size:
        mag = np.abs(v_s)
        best = np.maximum.reduceat(mag, first)
        seg = np.repeat(np.arange(first.size), np.diff(indptr))
        is_best = mag == best[seg]
        pos = np.flatnonzero(is_best)
        firsts = np.unique(seg[pos], return_index=True)[1]
        weights = v_s[pos[firsts]]
        # one verdict per (row, source); an edge is position-only iff all its rows are
        rows_g, src_g, _, ok = position_rows(team, r, c, v, tol)
        pair_g = team.state_agent[rows_g] * N + src_g
        bad_pairs = np.unique(pair_g[~ok])
        position_only = ~np.isin(pair_s[first], bad_pairs)
    else:
        weights = np.zeros(0, dtype=np.complex128)
        position_only = np.zeros(0, dtype=bool)
    local_cols = c_s - team.state_offsets[team.state_agent[c_s]] if c_s.size else c_s
    W = sp.csr_array((weights.astype(np.complex128), (targets, sources)), shape=(N, N))
    graph = graph_of(W, tol=tol)
    return AgentGraph(
        graph=graph,
        sources=sources.astype(np.int64),
        targets=targets.astype(np.int64),
        position_only=position_only,
        tolerance=tol,
        _team=team,
        _indptr=indptr,
        _columns=local_cols.astype(np.int64),
    )
