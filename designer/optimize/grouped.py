"""Large designs by groups: the sparse convex design per group, concurrently (docs/convex.md).

The agents are cut into groups, each with a leader: with ``group_size`` the
breadth-first spanning tree of the allowed graph is cut bottom-up into
connected subtrees of about that many agents (a subtree's top is its leader,
and the tree edge into it is an allowed edge from the parent group); with
``groups`` the caller's partition is used (``groups[0][0]`` the global root,
each group's first agent its leader).  Then

- every group is designed on its own, on the allowed edges inside it
  (:func:`_design_group`, a picklable task run through
  :func:`designer.parallel.run_tasks`: a process pool by default, Dask with a
  client or ``FORMATION_DASK_ADDRESS``), with the sparse scaled-Gershgorin
  model in which the group's leader sits one level *above* the group: its
  column is in the followers' discs with the scale ``|f_ℓ| / κ``;
- the leader level is fixed: leader ``ℓ`` of a group listens to one agent
  ``s`` of its parent group, ``M_ℓℓ = −2α``, ``M_ℓs = 2α f_ℓ / f_s``
  (``M f = 0`` on that row);
- the closed loop is block lower triangular in the order of the group tree,
  and the scaled discs of the *whole* loop certify it with the scale
  ``μ_g dᵢ`` (``dᵢ`` the group's own, ``μ_g`` grown along the group tree so
  that every leader row's disc fits): the returned design is verified as one
  (:func:`designer.verification.sparse_problem1_verification`: ``M f = 0``,
  the certificate with rounding bounds, balanced shift-invert Arnoldi; the
  dense eigen-solve too for n ≤ 300).

A group whose solve stops short keeps its spanning-tree start (certified by
the same discs), and the design says so: ``extras["improved"]`` is False and
the group's status is in ``extras["groups"]`` and the notes.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order

from ..design import Agents, FormationDesign, SolverStats
from ..errors import InfeasibleDesignError, InvalidInputError
from ..graph import graph_of
from ..parallel import TaskEngine, run_tasks
from ..verification import (
    DENSE_CHECK_AGENTS,
    problem1_verification,
    sparse_problem1_verification,
)
from .sparse_conic import solve_discs
from .sparse_design import _fro, _links, gain_of_entries
from .sparse_gershgorin import ScalingState, SparseEntries, depth_scaling

__all__ = ["design_by_groups", "tree_groups"]

#: a leader's eigenvalue, in units of alpha (its disc keeps half of the room to −alpha)
LEADER_RATE = 2.0
#: the environment variable naming a Dask scheduler for the groups
DASK_ADDRESS = "FORMATION_DASK_ADDRESS"


@dataclass(frozen=True)
class GroupTask:
    """One group's model: local indices, the leader first (picklable)."""

    index: int
    a: np.ndarray
    b: np.ndarray
    f: np.ndarray
    sources: np.ndarray
    targets: np.ndarray
    parent: np.ndarray
    depth: np.ndarray
    leader_in_discs: bool
    alpha: float
    real: bool
    time_limit: float
    max_iter: int | None


@dataclass(frozen=True)
class GroupAnswer:
    """A group's gain rows (local indices, the leader's row left out) and how it was found."""

    index: int
    rows: np.ndarray
    cols: np.ndarray
    values: np.ndarray
    scale: np.ndarray
    stats: SolverStats
    optimised: bool
    start_rows: np.ndarray
    start_cols: np.ndarray
    start_values: np.ndarray


def _local_start(task: GroupTask) -> sp.csr_array:
    """The group's spanning-tree closed form as a gain, ``λᵢ = −α (1 + depth)`` (theory §4)."""
    n = task.a.size
    child = np.flatnonzero(task.parent >= 0)
    p = task.parent[child]
    lam = -task.alpha * (1.0 + np.maximum(task.depth[child], 0))
    m_diag = lam
    m_par = -lam * task.f[child] / task.f[p]
    rows = np.concatenate([child, child])
    cols = np.concatenate([child, p])
    M = np.concatenate([m_diag, m_par])
    F = (M - np.where(rows == cols, task.a[rows], 0.0)) / task.b[rows]
    dtype = np.float64 if task.real else np.complex128
    data = np.real(F) if task.real else F
    return sp.csr_array((data.astype(dtype), (rows, cols)), shape=(n, n))


def _design_group(task: GroupTask) -> GroupAnswer:
    """The smallest gain of one group at rate alpha (runs in a worker)."""
    n = task.a.size
    depth = task.depth.astype(np.float64)
    if task.leader_in_discs:
        depth = depth.copy()
        depth[0] = -1.0  # the leader one level above its group, its column in the discs
    base = depth_scaling(task.f, depth, 0)
    scale = ScalingState(root=-1 if task.leader_in_discs else 0, scale=base.scale, how=base.how)
    start = _local_start(task)
    stats = SolverStats(status="not solved", solve_time=0.0, compile_time=0.0, iterations=None)
    F: sp.csr_array | None = None
    try:
        entries = SparseEntries.build(n, np.arange(1, n), task.sources, task.targets, task.f,
                                      complex_model=not task.real)  # fmt: skip
        x, stats, _ = solve_discs(
            entries, task.a, task.b, scale, task.alpha, objective="gain", reference=None,
            fixed_norm2=0.0, max_gain=None, time_limit=task.time_limit, max_iter=task.max_iter,
            threads=1,
        )  # fmt: skip
        if x is not None:
            F = gain_of_entries(entries, x, task.a, task.b, 0, task.real)
    except InfeasibleDesignError as err:
        stats = replace(stats, status=f"infeasible ({err})")
    used = F if F is not None else start
    C = sp.coo_array(used)
    S = sp.coo_array(start)
    keep, keep_s = C.row > 0, S.row > 0
    return GroupAnswer(
        index=task.index, rows=C.row[keep], cols=C.col[keep], values=C.data[keep],
        scale=scale.scale, stats=stats, optimised=F is not None,
        start_rows=S.row[keep_s], start_cols=S.col[keep_s], start_values=S.data[keep_s],
    )  # fmt: skip


def tree_groups(parent: np.ndarray, order: np.ndarray, root: int, group_size: int) -> np.ndarray:
    """Group ids: the breadth-first tree cut bottom-up into connected subtrees.

    A node whose uncut subtree reaches ``group_size`` agents starts a group
    (it is the group's leader); the root's group keeps what is left.  Groups
    are connected through tree edges, so each has a spanning tree from its
    leader, and the tree edge into a leader comes from its parent group.
    """
    n = parent.size
    size = np.ones(n, dtype=np.int64)
    cut = np.zeros(n, dtype=bool)
    par = parent.tolist()
    sz = size.tolist()
    for v in order[::-1].tolist():
        if v == root:
            continue
        if sz[v] >= group_size:
            cut[v] = True
        else:
            sz[par[v]] += sz[v]
    gid = np.full(n, -1, dtype=np.int64)
    gid[root] = 0
    count = 1
    g = gid.tolist()
    for v in order[1:].tolist():
        if cut[v]:
            g[v] = count
            count += 1
        else:
            g[v] = g[par[v]]
    return np.asarray(g, dtype=np.int64)


def _explicit_ids(groups: Any, n: int, root_hint: int | None) -> tuple[np.ndarray, np.ndarray]:
    """Group ids and leaders of a caller's partition (``groups[k][0]`` leads group k)."""
    from ..groups import _explicit_groups

    parts = _explicit_groups(groups, n)
    gid = np.empty(n, dtype=np.int64)
    for k, members in enumerate(parts):
        gid[members] = k
    leaders = np.asarray([int(m[0]) for m in parts], dtype=np.int64)
    if root_hint is not None and int(root_hint) != int(leaders[0]):
        raise InvalidInputError(
            f"root {root_hint} is not the leader of groups[0] ({int(leaders[0])}): with groups "
            "the first agent of the first group is the global root."
        )
    return gid, leaders


def _local_bfs(k: int, ls: np.ndarray, lt: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local parent, depth (−1: unreached) and the local edges, breadth-first from agent 0."""
    G = sp.csr_array((np.ones(ls.size), (ls, lt)), shape=(k, k))
    order, pred = breadth_first_order(G, 0, directed=True, return_predecessors=True)
    parent = np.where(pred < 0, -1, pred).astype(np.int64)
    parent[0] = -1
    depth = np.full(k, -1, dtype=np.int64)
    depth[0] = 0
    for v in order[1:].tolist():
        depth[v] = depth[parent[v]] + 1
    return parent, depth, np.stack([ls, lt])


def design_by_groups(
    agents: Agents,
    formation: np.ndarray,
    f_model: np.ndarray,
    sources: np.ndarray,
    targets: np.ndarray,
    tree_parent: np.ndarray,
    tree_order: np.ndarray,
    root: int,
    *,
    groups: Any,
    group_size: int | None,
    alpha: float,
    tol: float,
    time_limit: float,
    engine: TaskEngine = None,
    workers: int | None = None,
    max_iter: int | None = None,
) -> FormationDesign:
    """The grouped sparse design (see :func:`designer.optimize.design_topology`)."""
    assert agents.a is not None and agents.b is not None
    n = formation.size
    real = not (np.any(np.imag(agents.a)) or np.any(np.imag(agents.b)) or np.any(formation.imag))
    a = np.real(agents.a).astype(np.float64) if real else np.asarray(agents.a, np.complex128)
    b = np.real(agents.b).astype(np.float64) if real else np.asarray(agents.b, np.complex128)
    f = f_model.real.astype(np.float64) if real else f_model.astype(np.complex128)
    f_check = formation.real.astype(np.complex128) if real else formation
    if groups is not None:
        gid, leaders = _explicit_ids(groups, n, None)
        root = int(leaders[0])
    else:
        assert group_size is not None
        gid = tree_groups(tree_parent, tree_order, root, group_size)
        leaders = np.full(int(gid.max()) + 1, -1, dtype=np.int64)
        leaders[0] = root
        cut = np.flatnonzero((tree_parent >= 0) & (gid != gid[np.maximum(tree_parent, 0)]))
        leaders[gid[cut]] = cut
    count = leaders.size
    # members of each group, the leader first
    by_group = np.argsort(gid, kind="stable")
    bounds = np.searchsorted(gid[by_group], np.arange(count + 1))
    members = []
    for k in range(count):
        m = by_group[bounds[k] : bounds[k + 1]]
        members.append(np.concatenate([[leaders[k]], m[m != leaders[k]]]))
    inside = gid[sources] == gid[targets]
    into_leader = targets == leaders[gid[targets]]
    e_src, e_tgt = sources[inside & ~into_leader], targets[inside & ~into_leader]
    e_order = np.argsort(gid[e_tgt], kind="stable")
    e_src, e_tgt = e_src[e_order], e_tgt[e_order]
    e_bounds = np.searchsorted(gid[e_tgt], np.arange(count + 1))
    local: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    depth_of = np.zeros(n, dtype=np.int64)
    loc = np.empty(n, dtype=np.int64)
    for k in range(count):
        loc[members[k]] = np.arange(members[k].size)
    for k in range(count):
        sl = slice(e_bounds[k], e_bounds[k + 1])
        parent_k, depth_k, pairs = _local_bfs(members[k].size, loc[e_src[sl]], loc[e_tgt[sl]])
        unreached = members[k][depth_k < 0]
        if unreached.size:
            raise InfeasibleDesignError(
                f"in group {k} the leader {int(members[k][0])} reaches no agent(s) "
                f"{unreached[:20].tolist()} through allowed edges inside the group: allow "
                "edges there or regroup.",
                status="infeasible",
                nodes=unreached.tolist(),
                groups=[k],
            )
        local.append((parent_k, depth_k, pairs))
        depth_of[members[k]] = depth_k
    # the group tree: each leader listens to the shallowest allowed source of a reached group
    group_parent = np.full(count, -1, dtype=np.int64)
    source = np.full(count, -1, dtype=np.int64)
    cross = (~inside) & into_leader
    c_src, c_tgt = sources[cross], targets[cross]
    rank = np.lexsort((depth_of[c_src], gid[c_src]))
    c_src, c_tgt = c_src[rank], c_tgt[rank]
    reached = np.zeros(count, dtype=bool)
    reached[0] = True
    frontier = [0]
    while frontier:
        nxt = []
        hit = np.isin(gid[c_src], frontier)
        for s_, t_ in zip(c_src[hit].tolist(), c_tgt[hit].tolist(), strict=True):
            h = int(gid[t_])
            if not reached[h]:
                reached[h] = True
                group_parent[h], source[h] = gid[s_], s_
                nxt.append(h)
        frontier = nxt
    if not reached.all():
        lost = np.flatnonzero(~reached)
        raise InfeasibleDesignError(
            f"group(s) {lost[:20].tolist()} cannot follow the rest: no allowed edge into their "
            "leader from a group that the root's group reaches.",
            status="infeasible",
            groups=lost.tolist(),
        )
    tasks = [
        GroupTask(
            index=k,
            a=a[members[k]],
            b=b[members[k]],
            f=f[members[k]],
            sources=local[k][2][0],
            targets=local[k][2][1],
            parent=local[k][0],
            depth=local[k][1],
            leader_in_discs=k != 0,
            alpha=alpha,
            real=real,
            time_limit=time_limit,
            max_iter=max_iter,
        )  # fmt: skip
        for k in range(count)
    ]
    if engine is None and os.environ.get(DASK_ADDRESS):
        engine = os.environ[DASK_ADDRESS]
    answers = run_tasks(_design_group, tasks, engine=engine, workers=workers,
                        weights=[int(m.size) for m in members])  # fmt: skip

    # the group tree order (parents first) and the scale multipliers μ_g (log2)
    order = [0]
    children: list[list[int]] = [[] for _ in range(count)]
    for h in range(1, count):
        children[int(group_parent[h])].append(h)
    for g in order:
        order.extend(children[g])
    log_mu = np.zeros(count)
    lam = LEADER_RATE * alpha
    for h in order[1:]:
        g, s_ = int(group_parent[h]), int(source[h])
        ell = int(leaders[h])
        d_s = float(answers[g].scale[loc[s_]])
        d_l = float(answers[h].scale[0])
        m_ls = lam * abs(f[ell]) / abs(f[s_])
        # |M_ℓs| μ_g d_s / (μ_h d_ℓ) ≤ (λ − α) / 2: the leader's disc ends at −(λ + α)/2
        log_mu[h] = log_mu[g] + np.log2(m_ls * d_s / (d_l * 0.5 * (lam - alpha)))
    log_mu -= 0.5 * (log_mu.max() + log_mu.min())

    def assemble(use_start: np.ndarray) -> tuple[sp.csr_array, np.ndarray]:
        rows, cols, vals, scale = [], [], [], np.empty(n)
        for k, ans in enumerate(answers):
            mk = members[k]
            if use_start[k]:
                r_, c_, v_ = ans.start_rows, ans.start_cols, ans.start_values
            else:
                r_, c_, v_ = ans.rows, ans.cols, ans.values
            rows.append(mk[r_])
            cols.append(mk[c_])
            vals.append(v_)
            scale[mk] = ans.scale * 2.0 ** log_mu[k]
        lead = leaders[1:]
        src = source[1:]
        rows += [np.asarray([root]), lead, lead]
        cols += [np.asarray([root]), lead, src]
        vals += [
            np.asarray([-a[root] / b[root]]),
            (-lam - a[lead]) / b[lead],
            lam * f[lead] / (f[src] * b[lead]),
        ]
        data = np.concatenate([np.asarray(v, dtype=np.complex128) for v in vals])
        F = sp.csr_array(
            (np.real(data) if real else data, (np.concatenate(rows), np.concatenate(cols))),
            shape=(n, n),
        )
        return F, scale

    optimised = np.asarray([ans.optimised for ans in answers])
    notes = [
        f"designed by {count} group(s) on {sources.size} allowed edge(s), root {root} "
        "(sparse_gershgorin per group, leaders one level above their groups)"
    ]
    stopped = [k for k in range(count) if not optimised[k]]
    if stopped:
        shown = ", ".join(f"{k}: {answers[k].stats.status}" for k in stopped[:10])
        notes.append(
            f"{len(stopped)} group(s) kept their spanning-tree start (solver stopped short: "
            f"{shown}); improved: False"
        )
    F_hat, scale = assemble(~optimised)
    verification, M_hat, rate, lam_found = sparse_problem1_verification(
        a, b, F_hat, f_check, root, scale, is_real=real, tol=tol, notes=tuple(notes),
        arnoldi=n > DENSE_CHECK_AGENTS,
    )  # fmt: skip
    if not verification.converges and optimised.any():
        notes.append(
            "the assembled optimised design failed its check; returning every group's "
            "spanning-tree start (improved: False)"
        )
        optimised[:] = False
        F_hat, scale = assemble(~optimised)
        verification, M_hat, rate, lam_found = sparse_problem1_verification(
            a, b, F_hat, f_check, root, scale, is_real=real, tol=tol, notes=tuple(notes),
            arnoldi=n > DENSE_CHECK_AGENTS,
        )  # fmt: skip
    F_start, _ = assemble(np.ones(count, dtype=bool))
    eigenvalues = lam_found if lam_found is not None else np.zeros(0, np.complex128)
    eigenvectors = None
    if n <= DENSE_CHECK_AGENTS:
        dense_check, eigenvalues, eigenvectors = problem1_verification(
            M_hat.toarray(), f_check, is_real=real, tol=tol
        )
        agree = dense_check.margin >= rate * (1 - 1e-4) or not verification.converges
        verification = replace(
            verification,
            converges=bool(verification.converges and dense_check.converges and agree),
            notes=verification.notes + (f"dense eigen-solve: margin {dense_check.margin:.6g}",),
        )
    if n <= DENSE_CHECK_AGENTS and eigenvalues.size == n:
        others = np.delete(eigenvalues, int(np.argmin(np.abs(eigenvalues))))
        found = float(-others.real.max()) if others.size else None
    else:
        found = None if lam_found is None or not lam_found.size else float(-lam_found.real.max())
    improved = bool(optimised.all() and verification.converges)
    group_rows = [
        {
            "group": k,
            "size": int(members[k].size),
            "leader": int(leaders[k]),
            "parent_group": int(group_parent[k]),
            "source": int(source[k]),
            "status": answers[k].stats.status,
            "optimised": bool(optimised[k]),
            "solve_time": answers[k].stats.solve_time,
        }
        for k in range(count)
    ]
    solves = tuple(ans.stats for ans in answers)
    worst = next((s for s in solves if s.status != "optimal"), solves[0])
    return FormationDesign(
        problem="scalable",
        topology="designed",
        agents=agents,
        formation=formation,
        gain=F_hat if n > DENSE_CHECK_AGENTS else F_hat.toarray(),
        closed_loop=M_hat if n > DENSE_CHECK_AGENTS else M_hat.toarray(),
        eigenvalues=eigenvalues,
        eigenvectors=eigenvectors,
        block_sizes=(1,) * (eigenvalues.size if eigenvectors is not None else 0),
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        structure={"kind": "sparse" if n > DENSE_CHECK_AGENTS else "dense", "root": int(root)},
        extras={
            "solver": worst,
            "solves": solves,
            "certificate": {
                "kind": "sparse_gershgorin",
                "alpha": alpha,
                "certified_rate": rate,
                "holds": bool(rate >= alpha * (1 - 1e-6)),
                "root": int(root),
                "scale": scale,
                "scaling": "per group |f| κ^depth (leader one level above), times μ_g along "
                "the group tree",
                "rounds": [],
                "eigen_check": found,
            },
            "groups": group_rows,
            "start": {"root": int(root), "gain_norm": _fro(F_start)},
            "objective": "gain",
            "gain_norm": _fro(F_hat),
            "allowed_edges": int(sources.size),
            "links": _links(F_hat),
            "improved": improved,
            "time_limit": time_limit,
        },
    )
