"""Hierarchical synthesis (paper Section V) with the leader-level erratum fixed (docs/theory.md §8).

The agents are split into groups ``G_1..G_l``; the first member of each group is
its leader.  Step (i): each group gets a closed loop with simple eigenvalue 0,
eigenvector ``g_k = f[G_k]``, the others stable, and the leader as its unique
root, so the leader's row is zero.  Step (ii): the leaders form a higher-level
group with configuration ``g₀ = f[leaders]``.  Step (iii): the gain is the
block-diagonal group gains plus the leader-level gain on the leader positions.

**Erratum 1.**  Because the group design already cancels each leader's drift
(its row of ``A_k + B_k F_k`` is zero), the assembled leader dynamics are
``ẏ₀ = B₀ F₀ y₀``: the leader level must be designed for ``(0, B₀)``, not for
``(A₀, B₀)`` as the paper states (which loses the zero eigenvalue whenever some
leader has ``a ≠ 0``).  Here the assembled closed loop is written down level by
level — leader rows from the leader-level closed loop, the other rows from
their group's — and the gain follows as ``F = B⁻¹ (M − A)``, which is exactly
``F_low + F_high`` with ``F₀`` designed for zero drift.

In the leaders-first order the closed loop is block lower triangular
(leader level, then each group's followers), so its spectrum is that of the
leader level together with each group's follower block.  The verification
reads this structure off the returned sparse matrix (strongly connected
components), never by a dense eigen-solve of the whole loop.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp

from . import structural_checks, topologies
from ._checks import as_positive, as_tolerance, as_vector
from ._compat import historical
from .agents import Agents, as_agents
from .closed_forms import CLOSED_FORMS, TREES
from .design import FormationDesign
from .errors import InvalidInputError
from .graph import DEFAULT_TOL, checked_graph
from .groups import (
    _check_configurations,
    _explicit_groups,
    _lead_with_nonzero,
    _zero_mask,
    balanced_groups,
)
from .hierarchical_checks import structural_verification
from .hierarchical_levels import (
    _dense_level,
    _heap_parent,
    _structured_followers,
    _structured_leaders,
)

__all__ = ["hierarchical"]

#: the local (group) topologies; a cycle cannot be local: its leader would not be the root
LOCAL_TOPOLOGIES = (*TREES, "dense", "custom")
#: the leader-level topologies
LEADER_TOPOLOGIES = (*TREES, *(t for t in CLOSED_FORMS if t not in TREES), "dense", "custom")

EigenstructureSpec = Callable[[np.ndarray], Sequence[Any]]


# -- groups ---------------------------------------------------------------------------------


# -- agents ---------------------------------------------------------------------------------


def _diagonal_agents(given: Any) -> Agents:
    """Decoupled first-order agents (1-D ``a``, ``b``, or diagonal matrices)."""
    agents = as_agents(given)
    if agents.is_diagonal:
        return agents
    A, B = agents.dense()
    n = A.shape[0]
    if (
        B.shape == (n, n)
        and not np.any(A - np.diag(np.diag(A)))
        and not np.any(B - np.diag(np.diag(B)))
    ):
        return as_agents(np.diag(A), np.diag(B))
    raise InvalidInputError(
        "hierarchical synthesis needs decoupled agents ẋᵢ = aᵢxᵢ + bᵢuᵢ: give 1-D a, b (or "
        "diagonal A, B); for coupled agents use designer.formation(..., topology='custom')."
    )


# -- levels ---------------------------------------------------------------------------------


# -- verification by structure ---------------------------------------------------------------


# -- the public function --------------------------------------------------------------------


def _small_assembly(
    agents: Agents, rows: np.ndarray, cols: np.ndarray, vals: np.ndarray
) -> tuple[sp.csr_array, sp.csr_array, np.ndarray, np.ndarray, np.ndarray] | None:
    """Step (iii) for a few agents on dense arrays, or None (the sparse path).

    The designed loop ``M₀`` (the entries summed), ``F = M₀ · (1/b) + (−a/b)`` on
    its pattern and the diagonal, real when its imaginary part vanishes, and
    ``M = F b + a`` — entry by entry the operations of
    :func:`designer.topologies.gain_from_closed_loop` and
    :func:`~designer.topologies.scaled_plus_diagonal`, so the returned canonical CSR
    arrays (their nonzeros) hold the sparse path's numbers.  None above
    :data:`~designer.structural_checks.SMALL_DESIGN_N` agents, or when ``1/b`` or the
    gain is not finite (the sparse path names the agents).  Returns ``(gain,
    closed_loop, designed, F, M)``, the last three dense.
    """
    assert agents.a is not None and agents.b is not None
    a, b = agents.a, agents.b
    n = a.size
    if n > structural_checks.SMALL_DESIGN_N:
        return None
    designed = np.zeros((n, n), dtype=np.complex128)
    np.add.at(designed, (rows, cols), vals)  # duplicates summed, as the sparse constructor
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        inv_b = 1.0 / b
        F = designed * inv_b[:, None]
        F.flat[:: n + 1] += -a / b  # the diagonal
    if not (np.isfinite(inv_b).all() and np.isfinite(F).all()):
        return None
    if not F.imag.any():  # the sparse path's test: no stored imaginary part
        F = np.ascontiguousarray(F.real)
    with np.errstate(over="ignore", invalid="ignore"):
        M = F * b[:, None]
        M.flat[:: n + 1] += a
    if not np.isfinite(M).all():
        return None
    gain = structural_checks._csr_of(F, F != 0)
    closed_loop = structural_checks._csr_of(M, M != 0)
    return gain, closed_loop, designed, F, M


def _topology_choice(name: str, value: Any, allowed: Sequence[str]) -> str | Callable[..., Any]:
    if callable(value):
        return value  # type: ignore[no-any-return]
    if isinstance(value, str) and value in allowed:
        return value
    extra = (
        " (a cycle has no unique root, so it cannot be a group's topology)"
        if name == "local" and value == "cycle"
        else ""
    )
    raise InvalidInputError(
        f"{name} must be one of {', '.join(allowed)} or a function g ↦ (eigenvalues, "
        f"eigenvectors[, block_sizes]), got {value!r}{extra}.",
        **{name: repr(value)},
    )


def _positive(name: str, value: Any) -> float:
    out = as_positive(name, value)
    assert out is not None  # as_positive returns None only with allow_none
    return out


@historical("a, b, f", agents="a, b", formation="f")
def hierarchical(
    agents: Any,
    formation: Any,
    *,
    groups: Sequence[Sequence[int]] | None = None,
    group_size: int | None = None,
    local: str | EigenstructureSpec = "star",
    leaders: str | EigenstructureSpec = "star",
    margin: float = 1.0,
    local_margin: float | None = None,
    tol: float = DEFAULT_TOL,
) -> FormationDesign:
    """Hierarchical formation design (paper Section V; docs/theory.md §8 with Erratum 1 fixed).

    Parameters
    ----------
    agents : Agents or (a, b)
        Decoupled heterogeneous agents ``ẋᵢ = aᵢxᵢ + bᵢuᵢ`` (``bᵢ ≠ 0``;
        unstable ``aᵢ > 0`` are fine): a pair of 1-D ``a``, ``b`` (diagonal
        matrices are accepted), a mapping or an :class:`Agents`.  The
        historical form ``hierarchical(a, b, f, …)`` is still accepted.
    formation : (n,) array_like
        The formation ``f`` (complex); nonzero on every leader.
    groups : list of lists of int, optional
        The partition, 0-based; each group's first member is its leader.
        Default: ``round(√n)`` consecutive groups of nearly equal size (the
        paper's balanced partition), each led by its first member with
        ``f ≠ 0``.
    group_size : int, optional
        Instead of ``groups``: balanced consecutive groups of at most this size.
    local : {"star", "line", "tree", "dense", "custom"} or callable
        Each group's topology with the leader as root.  ``star``, ``line`` and
        ``tree`` (a balanced binary tree in group order) are the O(n) closed
        forms of docs/theory.md §4; ``dense`` (alias ``custom``) assigns the star
        eigenstructure (eq. (star eig)) by :func:`designer.assign` per group,
        ``O(n_k³)`` — the paper's own step (i); a callable
        ``g ↦ (eigenvalues, eigenvectors[, block_sizes])`` gives any custom
        eigenstructure (``g`` first with eigenvalue 0, leader the unique root).
    leaders : {"star", "line", "tree", "cycle", "dense", "custom"} or callable
        The leader level's topology for ``g₀ = f[leaders]``, designed for zero
        drift ``(0, B₀)`` (Erratum 1); ``dense``/``custom``/callable through
        :func:`designer.assign`, ``O(l³)``.
    margin : float
        Convergence rate of the leader level (its eigenvalues ``−margin``;
        the cycle's rate).
    local_margin : float, optional
        Groups' eigenvalue ``−local_margin``; default ``2·margin`` (groups settle
        faster than their leaders, and distinct levels keep the Jordan
        structure per level).
    tol : float
        Relative zero tolerance for dense designs and the verification.

    Returns
    -------
    FormationDesign
        ``topology="hierarchical"``, a ``scipy.sparse`` gain and closed loop,
        ``structure={"kind": "hierarchical", "groups": [...], "leaders": ...,
        "local": ..., "leader_topology": ..., "group_of": ...}`` plus ``parent``
        and ``root`` when the whole graph is a tree.  ``eigenvalues`` lists the
        leader level's, then every group's followers'; ``block_sizes`` their
        Jordan blocks (empty when leader and group eigenvalues coincide, which
        couples the levels' chains).  ``verification`` is computed by
        structure on the returned matrix (:func:`structural_verification`).

    Raises
    ------
    InvalidInputError
        Overlapping or missing agents, empty groups, indices out of range, a
        group whose configuration is zero, ``f`` zero on a leader (or on an
        internal node of a line/tree group), ``b`` zero, unknown topology
        names, ``groups`` together with ``group_size``.

    Notes
    -----
    With structured groups and leaders: O(n) time and memory — the star
    closed form written for all groups at once (line and tree groups: one
    :func:`designer.topologies.tree` call, whose Jordan analysis loops over the
    agents in Python), one closed form for the leaders, ``F = B⁻¹(M − A)``
    sparse, and a strongly-connected-components pass for the verification
    (up to ``SMALL_DESIGN_N`` = 32 agents the assembly and the checks run on
    dense arrays: the same numbers, without the set-up of sparse arrays).
    Dense designs add ``O(Σ n_k³ + l³)`` (the paper's bound).  A million agents
    in star groups: about 1.5–3 s and 0.6 GiB peak on two shared cores
    (``benchmarks/bench_hierarchical.py``).

    Examples
    --------
    >>> import numpy as np
    >>> from designer import hierarchical
    >>> rng = np.random.default_rng(0)
    >>> a, b = rng.uniform(-1, 2, 12), rng.uniform(0.5, 2, 12)
    >>> f = np.exp(2j * np.pi * np.arange(12) / 12)
    >>> design = hierarchical((a, b), f, groups=[[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11]])
    >>> design.verification.converges, design.graph.kind
    (True, 'tree')
    """
    agents = _diagonal_agents(agents)
    n = agents.n
    fv = as_vector("f", formation, length=n).astype(np.complex128)
    if not fv.any():
        raise InvalidInputError("f is the zero vector; give a nonzero formation configuration.")
    local_choice = _topology_choice("local", local, LOCAL_TOPOLOGIES)
    leader_choice = _topology_choice("leaders", leaders, LEADER_TOPOLOGIES)
    margin_ = _positive("margin", margin)
    local_margin_ = (
        2.0 * margin_ if local_margin is None else _positive("local_margin", local_margin)
    )
    tol = as_tolerance(tol)
    if groups is not None and group_size is not None:
        raise InvalidInputError("give groups or group_size, not both.")
    zero = _zero_mask(fv)
    if groups is not None:
        group_list = _explicit_groups(groups, n)
    else:
        group_list = _lead_with_nonzero(balanced_groups(n, group_size=group_size), fv, zero)
    sizes = np.array([g.size for g in group_list], dtype=np.int64)
    starts = np.concatenate(([0], np.cumsum(sizes)))
    members = np.concatenate(group_list)
    leader_idx = members[starts[:-1]]
    l = leader_idx.size
    _check_configurations(
        group_list, fv, explicit=groups is not None, zero=zero, layout=(sizes, members, leader_idx)
    )

    assert agents.a is not None and agents.b is not None
    a_vec, b_vec = agents.a, agents.b

    # step (i): the groups, leader rows zero
    parent: np.ndarray | None = None
    if isinstance(local_choice, str) and local_choice in TREES:
        follower_entries, follower_lam, follower_blocks, parent = _structured_followers(
            local_choice, fv, members, starts, local_margin_
        )
    else:
        rows_l, cols_l, vals_l = [], [], []
        lam_parts: list[np.ndarray] = []
        block_parts: list[int] = []
        for k, g in enumerate(group_list):
            if g.size == 1:
                continue
            Mk, lam_k, blocks_k, k0 = _dense_level(
                a_vec[g],
                b_vec[g],
                fv[g],
                local_choice,
                local_margin_,
                tol,
                what=f"group {k}",
                root_row=True,
            )
            r, c = np.nonzero(Mk)
            rows_l.append(g[r])
            cols_l.append(g[c])
            vals_l.append(Mk[r, c])
            # drop g's eigenvalue (column k0, the start of its Jordan block): the group's
            # zero belongs to the leader level
            lam_parts.append(np.delete(lam_k, k0))
            ends = np.cumsum(blocks_k)
            b0 = int(np.searchsorted(ends, k0, side="right"))
            shrunk = list(blocks_k)
            shrunk[b0] -= 1
            block_parts.extend(size for size in shrunk if size > 0)
        follower_entries = (
            np.concatenate(rows_l) if rows_l else np.zeros(0, np.int64),
            np.concatenate(cols_l) if cols_l else np.zeros(0, np.int64),
            np.concatenate(vals_l) if vals_l else np.zeros(0, np.complex128),
        )
        follower_lam = np.concatenate(lam_parts) if lam_parts else np.zeros(0, np.complex128)
        follower_blocks = tuple(block_parts)

    # step (ii): the leader level for zero drift (0, B₀) — Erratum 1
    g0 = fv[leader_idx]
    left0: np.ndarray | None
    if isinstance(leader_choice, str) and leader_choice in CLOSED_FORMS:
        M0, lam0, blocks0, left0 = _structured_leaders(leader_choice, g0, margin_)
    elif l == 1:
        M0, lam0, blocks0, left0 = _structured_leaders("star", g0, margin_)
    else:
        M0_dense, lam0, blocks0, _ = _dense_level(
            np.zeros(l),
            b_vec[leader_idx],
            g0,
            leader_choice,
            margin_,
            tol,
            what="leader level",
            root_row=False,
        )
        M0 = sp.csr_array(M0_dense)
        left0 = None
    # the leader level's stored entries (a CSR array: rows from its row pointers)
    M0 = M0 if isinstance(M0, sp.csr_array) else sp.csr_array(M0)
    M0_rows = np.repeat(np.arange(l, dtype=np.int64), M0.indptr[1:] - M0.indptr[:-1])
    loop_rows = np.concatenate([follower_entries[0], leader_idx[M0_rows]])
    loop_cols = np.concatenate([follower_entries[1], leader_idx[M0.indices]])
    loop_vals = np.concatenate([follower_entries[2], M0.data]).astype(np.complex128)

    eigenvalues = np.concatenate([np.asarray(lam0, complex), follower_lam])
    # distinct follower values: one per structured level, few for dense ones (no O(n log n) sort)
    follower_values = (
        np.array([-local_margin_], dtype=np.complex128)
        if isinstance(local_choice, str) and local_choice in TREES
        else np.unique(follower_lam)
    )
    leader_values = np.asarray(lam0, complex)
    if follower_values.size * leader_values.size <= 4096:  # a few against a few: one table
        shared = (follower_values[:, None] == leader_values[None, :]).any()
    else:
        shared = np.isin(follower_values, leader_values).any()
    overlap = bool(follower_lam.size) and bool(shared)
    block_sizes: tuple[int, ...] = () if overlap else (*blocks0, *follower_blocks)
    notes: list[str] = [
        "leader level designed for zero drift (0, B₀) — docs/theory.md §8, Erratum 1"
    ]
    if overlap:
        notes.append(
            "leader-level and group eigenvalues coincide, so Jordan chains may span the two "
            "levels: block_sizes not reported."
        )
    left: np.ndarray | None = None
    if left0 is not None:
        left = np.zeros(n, dtype=np.complex128)
        left[leader_idx] = left0

    # step (iii): assemble; F = B⁻¹(M − A) = F_low + F_high with F₀ for (0, B₀); then verify
    # what the gain does: A + B F recomputed from the returned gain, with the designed loop
    # as the reference (they differ when |aᵢ| ≫ |λ| cancels M in F = (M − a)/b)
    small = _small_assembly(agents, loop_rows, loop_cols, loop_vals)
    if small is not None:  # a few agents: dense arrays, the same entries as the sparse ones
        gain, closed_loop, designed, checked_gain, checked_loop = small
    else:
        designed = sp.csr_array(
            (loop_vals, (loop_rows, loop_cols)), shape=(n, n), dtype=np.complex128
        )
        designed.eliminate_zeros()
        gain = sp.csr_array(topologies.gain_from_closed_loop(agents, designed))
        gain_data = np.asarray(gain.data)
        if np.iscomplexobj(gain_data) and not np.any(gain_data.imag):
            gain = sp.csr_array(gain.real)
        closed_loop = topologies.scaled_plus_diagonal(gain, b_vec, a_vec)
        closed_loop.eliminate_zeros()
        checked_gain, checked_loop = gain, closed_loop
    is_real = not np.iscomplexobj(np.asarray(gain.data))
    verification = structural_verification(
        checked_loop,
        fv,
        reference=designed,
        agents=agents,
        gain=checked_gain,
        left_eigenvector=left,
        is_real=bool(is_real),
        tol=tol,
        notes=notes,
    )
    # diagonal A and B: F's off-diagonal pattern is M's (docs/theory.md §1), so it is read once
    # (the designer's own finite arrays: no validation needed)
    graph = checked_graph(checked_loop, None, tol, loop_pattern_is_gain=True)

    local_name = local_choice if isinstance(local_choice, str) else "custom"
    leader_name = leader_choice if isinstance(leader_choice, str) else "custom"
    group_of = np.empty(n, dtype=np.int64)
    group_of[members] = np.repeat(np.arange(l), sizes)
    structure: dict[str, Any] = {
        "kind": "hierarchical",
        "groups": group_list,
        "leaders": leader_idx,
        "group_of": group_of,
        "local": local_name,
        "leader_topology": leader_name,
    }
    if parent is not None and leader_name in TREES:
        # the whole graph is one tree: the group level's parents plus the leader level's
        if leader_name == "star":
            leader_parent = np.zeros(l, dtype=np.int64)
        elif leader_name == "line":
            leader_parent = np.arange(l, dtype=np.int64) - 1
        else:
            leader_parent = _heap_parent(l)
        parent[leader_idx[1:]] = leader_idx[leader_parent[1:]]
        structure["parent"] = parent
        structure["root"] = int(leader_idx[0])
    return FormationDesign(
        problem="scalable",
        topology="hierarchical",
        agents=agents,
        formation=fv,
        gain=gain,
        closed_loop=closed_loop,
        eigenvalues=eigenvalues,
        eigenvectors=None,
        block_sizes=block_sizes,
        graph=graph,
        verification=verification,
        structure=structure,
    )
