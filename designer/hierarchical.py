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

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from . import topologies
from ._checks import as_block_sizes, as_count, as_matrix, as_positive, as_tolerance, as_vector
from ._linalg import divide_exactly, power_of_two_scale, safe_norm
from .agents import Agents, as_agents
from .assign import assign
from .closed_forms import CLOSED_FORMS, TREES
from .design import FormationDesign, Verification
from .errors import DesignError, InvalidInputError
from .formations import parallel_eigenvector
from .graph import DEFAULT_TOL, graph_of
from .topologies import ZERO_FORMATION  # |f_i| at or below this fraction of max |f| is zero

__all__ = ["hierarchical", "balanced_groups", "structural_verification"]

#: the local (group) topologies; a cycle cannot be local: its leader would not be the root
LOCAL_TOPOLOGIES = (*TREES, "dense", "custom")
#: the leader-level topologies
LEADER_TOPOLOGIES = (*TREES, *(t for t in CLOSED_FORMS if t not in TREES), "dense", "custom")
#: strongly connected blocks up to this size get a dense eigen-solve in the verification
MAX_DENSE_BLOCK = 4000
#: above this many agents the residual ‖(A + BF) − M_designed‖ is estimated by a random probe
EXACT_RESIDUAL_LIMIT = 100_000

EigenstructureSpec = Callable[[np.ndarray], Sequence[Any]]


# -- groups ---------------------------------------------------------------------------------


def balanced_group_sizes(
    n: int, *, group_count: int | None = None, group_size: int | None = None
) -> np.ndarray:
    """The sizes of :func:`balanced_groups`' groups, without building them.

    Parameters and defaults as :func:`balanced_groups`.

    Returns
    -------
    ndarray of int64
        One size per group, larger ones first, differing by at most one.

    Notes
    -----
    O(number of groups): a caller can check limits before any O(n) work.
    """
    if group_count is not None and group_size is not None:
        raise InvalidInputError("give group_count or group_size, not both.")
    if group_size is not None:
        count = -(-n // as_count("group_size", group_size))
    elif group_count is not None:
        count = as_count("group_count", group_count)
    else:
        count = max(1, int(round(np.sqrt(n))))
    count = max(1, min(count, n))
    base, extra = divmod(n, count)
    sizes = np.full(count, base, dtype=np.int64)
    sizes[:extra] += 1
    return sizes


def balanced_groups(
    n: int, *, group_count: int | None = None, group_size: int | None = None
) -> list[np.ndarray]:
    """Split agents ``0..n-1`` into consecutive groups of nearly equal size.

    Parameters
    ----------
    n : int
        Number of agents.
    group_count : int, optional
        Number of groups; default ``round(√n)`` (the paper's "balanced"
        partition of Section VII: 500 agents → 16 groups of 23 and 6 of 22).
    group_size : int, optional
        Largest group size instead: ``ceil(n / group_size)`` groups.

    Returns
    -------
    list of ndarray of int64
        The groups, larger ones first, sizes differing by at most one
        (:func:`balanced_group_sizes`).

    Notes
    -----
    O(n).
    """
    sizes = balanced_group_sizes(n, group_count=group_count, group_size=group_size)
    return np.split(np.arange(n, dtype=np.int64), np.cumsum(sizes)[:-1])


def _explicit_groups(groups: Any, n: int) -> list[np.ndarray]:
    """Validate explicit groups: a partition of ``0..n-1`` into non-empty lists of indices."""
    try:
        items = list(groups)
    except TypeError as err:
        raise InvalidInputError(
            f"groups must be a list of lists of agent indices, got {groups!r}."
        ) from err
    if not items:
        raise InvalidInputError("groups is empty; give at least one group (leader first).")
    out: list[np.ndarray] = []
    empty: list[int] = []
    for k, item in enumerate(items):
        try:
            arr = np.asarray(item)
        except (TypeError, ValueError) as err:
            raise InvalidInputError(
                f"group {k} is not a list of agent indices: {err}", groups=[k]
            ) from err
        if arr.size == 0:
            empty.append(k)
            out.append(np.zeros(0, dtype=np.int64))
            continue
        if arr.ndim != 1 or not (
            np.issubdtype(arr.dtype, np.integer)
            or (np.issubdtype(arr.dtype, np.floating) and np.all(arr == np.round(arr)))
        ):
            raise InvalidInputError(
                f"group {k} must be a flat list of integer agent indices, got {item!r}.",
                groups=[k],
            )
        out.append(arr.astype(np.int64))
    if empty:
        raise InvalidInputError(
            f"group(s) {empty[:20]} are empty; every group needs at least its leader.",
            groups=empty,
        )
    flat = np.concatenate(out)
    bad = np.unique(flat[(flat < 0) | (flat >= n)])
    if bad.size:
        raise InvalidInputError(
            f"agent index(es) {bad[:20].tolist()} in groups are out of range 0..{n - 1}.",
            agents=bad.tolist(),
        )
    counts = np.bincount(flat, minlength=n)
    twice = np.flatnonzero(counts > 1)
    if twice.size:
        owners = {
            int(i): [k for k, g in enumerate(out) if np.any(g == i)] for i in twice[:20].tolist()
        }
        raise InvalidInputError(
            f"groups overlap: agent(s) {twice[:20].tolist()} appear in more than one group "
            f"(agent → groups: {owners}); the groups must partition the agents.",
            agents=twice.tolist(),
        )
    missing = np.flatnonzero(counts == 0)
    if missing.size:
        more = f" (and {missing.size - 20} more)" if missing.size > 20 else ""
        raise InvalidInputError(
            f"agent(s) {missing[:20].tolist()}{more} belong to no group; the groups must "
            "partition all the agents.",
            agents=missing.tolist(),
        )
    return out


def _zero_mask(f: np.ndarray) -> np.ndarray:
    return np.abs(f) <= ZERO_FORMATION * float(np.abs(f).max())


def _check_configurations(groups: list[np.ndarray], f: np.ndarray, explicit: bool) -> None:
    """No group with a zero configuration; no leader where ``f`` is zero (named)."""
    zero = _zero_mask(f)
    sizes = np.array([g.size for g in groups])
    members = np.concatenate(groups)
    group_ids = np.repeat(np.arange(len(groups)), sizes)
    nonzero_count = np.bincount(group_ids, weights=~zero[members], minlength=len(groups))
    dead = np.flatnonzero(nonzero_count == 0)
    if dead.size:
        raise InvalidInputError(
            f"group(s) {dead[:20].tolist()} have a zero configuration (f is zero on all their "
            "agents): a group formation needs a nonzero g_k. Merge those agents into other "
            "groups.",
            groups=dead.tolist(),
        )
    leaders = np.array([g[0] for g in groups])
    bad = np.flatnonzero(zero[leaders])
    if bad.size:
        hint = (
            "reorder those groups so that their first member has f ≠ 0"
            if explicit
            else "this should not happen with automatic groups"
        )
        raise InvalidInputError(
            f"f is zero on the leader(s) {leaders[bad][:20].tolist()} of group(s) "
            f"{bad[:20].tolist()}: every structure divides by the leader's f; {hint}.",
            groups=bad.tolist(),
            agents=leaders[bad].tolist(),
        )


def _lead_with_nonzero(groups: list[np.ndarray], f: np.ndarray) -> list[np.ndarray]:
    """Automatic groups: the first member with ``f ≠ 0`` becomes the leader (moved to front)."""
    zero = _zero_mask(f)
    out = []
    for g in groups:
        if zero[g[0]]:
            ok = np.flatnonzero(~zero[g])
            if ok.size:
                k = int(ok[0])
                g = np.concatenate(([g[k]], np.delete(g, k)))
        out.append(g)
    return out


# -- agents ---------------------------------------------------------------------------------


def _diagonal_agents(a: Any, b: Any) -> Agents:
    """Decoupled first-order agents (1-D ``a``, ``b``, or diagonal matrices)."""
    agents = as_agents(a, b)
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


def _heap_parent(size: int) -> np.ndarray:
    """Local parent array of a balanced binary tree on ``0..size-1`` (root 0)."""
    q = np.arange(size, dtype=np.int64)
    parent = (q - 1) // 2
    parent[0] = -1
    return parent


def _spec(spec: Any, g: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray, Any]:
    """``(eigenvalues, eigenvectors, block_sizes)`` for a dense/custom design of ``g``."""
    size = g.size
    if callable(spec):
        out = list(spec(g))
        if len(out) not in (2, 3):
            raise InvalidInputError(
                "a custom eigenstructure function must return (eigenvalues, eigenvectors) or "
                "(eigenvalues, eigenvectors, block_sizes) for the configuration it receives."
            )
        return np.asarray(out[0]), np.asarray(out[1]), out[2] if len(out) == 3 else None
    # the star eigenstructure (eq. (star eig)) through the dense assignment
    V = np.eye(size, dtype=np.complex128)
    V[:, 0] = g
    lam = np.full(size, -margin, dtype=np.complex128)
    lam[0] = 0.0
    return lam, V, None


def _clean(M: np.ndarray, tol: float, rounding: float, what: str) -> np.ndarray:
    """Exact zeros where a dense design has entries ``≤ tol·max(1, |M|)`` (docs/theory.md §1).

    Only rounding may be dropped: an entry above ``rounding`` (the accuracy of
    the computed ``M``) but below the zero threshold is part of the designed
    loop, and dropping it would change the spectrum the design reports (leader
    eigenvalues ``[1e-3, −1e6, −2e6]``: the ``1e-3`` entry is below
    ``1e-9·2e6``).  That is refused, with what to do.
    """
    out = M.copy()
    small = np.abs(out) <= tol * max(1.0, float(np.abs(out).max()))
    dropped = np.abs(out[small])
    if dropped.size and float(dropped.max()) > rounding:
        raise InvalidInputError(
            f"{what}: the eigenstructure gives closed-loop entries as small as "
            f"{float(dropped.max()):.3g}, below the zero threshold tol·max|M| = "
            f"{tol * max(1.0, float(np.abs(out).max())):.3g} but above rounding "
            f"({rounding:.2g}); they would be read as missing edges (docs/theory.md §1) and "
            "change the spectrum. Choose eigenvalues closer in magnitude, or a smaller tol.",
        )
    out[small] = 0.0
    return out


def _formation_column(
    lam: np.ndarray, V: np.ndarray, sizes: np.ndarray, g: np.ndarray, tol: float, what: str
) -> int:
    """The column of ``V`` that is the configuration ``g`` (up to scale), eigenvalue 0.

    It must start a Jordan block, be parallel to ``g`` to ``√tol``
    (:func:`designer.formations.parallel_eigenvector`) and have the eigenvalue
    0 to ``tol`` (absolute: a positive "zero" next to fast modes would let the
    group drift along ``g``).  O(n²).
    """
    best = parallel_eigenvector(lam, V, sizes, g, tol)
    if best < 0:
        raise InvalidInputError(
            f"{what}: no eigenvector column is the configuration g (up to a factor); the "
            "eigenstructure must have g as the eigenvector of the eigenvalue 0 (any column).",
        )
    if not abs(lam[best]) <= tol:
        raise InvalidInputError(
            f"{what}: the configuration g is column {best} of the eigenvectors, but its "
            f"eigenvalue is {complex(lam[best]):.4g}, not 0; give it the eigenvalue 0.",
            columns=[int(best)],
        )
    return int(best)


def _dense_level(
    a: np.ndarray,
    b: np.ndarray,
    g: np.ndarray,
    spec: Any,
    margin: float,
    tol: float,
    *,
    what: str,
    root_row: bool,
) -> tuple[np.ndarray, np.ndarray, tuple[int, ...], int]:
    """A level designed by :func:`designer.assign`.

    Returns the closed loop, its eigenvalues and block sizes as assigned, and
    the column ``k0`` of the configuration ``g`` (eigenvalue exactly 0: a value
    within ``tol`` of 0 is assigned as 0, so the reported spectrum is the loop's).
    """
    lam, V, sizes = _spec(spec, g, margin)
    try:
        V_ = as_matrix("eigenvectors", V, rows=g.size, cols=g.size).astype(np.complex128)
        lam_ = as_vector("eigenvalues", lam, length=g.size).astype(np.complex128)
        sizes_ = as_block_sizes(sizes, g.size)
        k0 = _formation_column(lam_, V_, sizes_, g, tol, what)
        block = int(np.searchsorted(np.cumsum(sizes_), k0, side="right"))
        lam_[k0 : k0 + int(sizes_[block])] = 0.0  # the whole block of g: exactly 0
        design = assign(np.diag(a), np.diag(b), lam_, V_, block_sizes=sizes_.tolist(), tol=tol)
    except DesignError as err:
        if err.message.startswith(what):
            raise
        raise type(err)(f"{what}: {err.message}", **err.details) from err  # type: ignore[call-arg]
    M = np.asarray(design.closed_loop, dtype=np.complex128)
    scale = max(1.0, float(np.abs(M).max()))
    # g scaled exactly and safe norms: the squares of a configuration below ~1e-154
    # underflow and M g of one near 1e308 overflows (finding H3)
    g_unit = divide_exactly(g, power_of_two_scale(g))
    miss = safe_norm(M @ g_unit) / (scale * safe_norm(g_unit))
    if miss > np.sqrt(tol):
        raise InvalidInputError(
            f"{what}: the eigenstructure does not have the configuration g as eigenvector for "
            f"eigenvalue 0 (‖M g‖ relative {miss:.2e}); give g the eigenvalue 0.",
        )
    if root_row:
        row = float(np.abs(M[0]).max())
        if row > np.sqrt(tol) * scale:
            cols = np.flatnonzero(np.abs(M[0]) > np.sqrt(tol) * scale).tolist()
            raise InvalidInputError(
                f"{what}: the eigenstructure does not make the leader (first member) the unique "
                f"root — its closed-loop row has entries at local column(s) {cols[:20]}; the "
                "hierarchy needs the leader row zero (e.g. the star eigenstructure).",
            )
        M[0] = 0.0
    # the computed M = V J V⁻¹ is accurate to about cond(V)·eps·‖M‖ per entry
    rounding = 64 * g.size * float(np.finfo(float).eps) * float(design.condition) * scale
    M = _clean(M, tol, rounding, what)
    return M, np.asarray(design.eigenvalues), tuple(design.block_sizes), k0


def _structured_leaders(
    kind: str, g0: np.ndarray, margin: float
) -> tuple[sp.csr_array, np.ndarray, tuple[int, ...], np.ndarray]:
    """Leader-level closed loop from the closed forms: (M₀, eigenvalues, blocks, left vector)."""
    l = g0.size
    if l == 1:
        return (
            sp.csr_array((1, 1), dtype=np.complex128),
            np.zeros(1, dtype=np.complex128),
            (1,),
            1.0 / g0,
        )
    parent = _heap_parent(l) if kind == "tree" else None  # the default tree: a binary heap
    loop = CLOSED_FORMS[kind].build(g0, None, margin, parent, None)
    return (
        sp.csr_array(loop.closed_loop),
        np.asarray(loop.eigenvalues),
        tuple(loop.block_sizes),
        np.asarray(loop.left_eigenvector()),
    )


Triplets = tuple[np.ndarray, np.ndarray, np.ndarray]


def _structured_followers(
    local: str,
    f: np.ndarray,
    members: np.ndarray,
    starts: np.ndarray,
    local_margin: float,
) -> tuple[Triplets, np.ndarray, tuple[int, ...], np.ndarray]:
    """All groups' follower rows at once, from the closed forms (step (i) for every group).

    Star groups (the common, hot case) are written directly from the star's
    closed form (docs/theory.md §4, eq. (star eig)): ``M[i, i] = λ``,
    ``M[i, leader] = −λ f_i / f_leader`` — a star is always diagonalizable, so
    its Jordan blocks are all ones.  Line and tree groups go through
    :func:`designer.topologies.tree` once for all groups: the groups form a
    forest rooted at the leaders, and hung from one virtual root (index ``n``)
    it is a single tree; the leaders' rows and the virtual node are dropped
    afterwards (they belong to the leader level).  The leaders get a
    placeholder eigenvalue different from the followers' so that the tree's
    Jordan analysis stays inside each group.

    Returns the followers' closed-loop entries ``(rows, cols, values)``, their
    eigenvalues and Jordan block sizes, and the group level's global parent
    array (leaders: −1).  O(n).
    """
    n = members.size
    sizes = np.diff(starts)
    group_start = np.repeat(starts[:-1], sizes)
    q = np.arange(n, dtype=np.int64) - group_start  # local index of each position
    leaders = members[starts[:-1]]
    if local == "star":
        followers = members[q > 0]
        lead = members[group_start[q > 0]]
        lam = np.full(followers.size, -local_margin, dtype=np.complex128)
        rows = np.concatenate([followers, followers])
        cols = np.concatenate([followers, lead])
        vals = np.concatenate([lam, -lam * f[followers] / f[lead]])
        parent = np.full(n, -1, dtype=np.int64)
        parent[followers] = lead
        present = vals != 0
        if not present.all():
            rows, cols, vals = rows[present], cols[present], vals[present]
        return (
            (rows, cols, vals),
            lam,
            (1,) * followers.size,
            parent,
        )
    local_parent = q - 1 if local == "line" else (q - 1) // 2
    parent_ext = np.empty(n + 1, dtype=np.int64)
    parent_ext[members] = members[group_start + local_parent]
    parent_ext[leaders] = n
    parent_ext[n] = -1
    placeholder = -(2.0 * local_margin + 1.0)
    lam_ext = np.full(n + 1, -local_margin, dtype=np.complex128)
    lam_ext[leaders] = placeholder
    lam_ext[n] = 0.0
    f_ext = np.append(f, np.abs(f).max())  # the virtual root: any nonzero value
    loop = topologies.tree(f_ext, parent_ext, lam_ext)
    coo = sp.coo_array(loop.closed_loop)
    is_follower = np.ones(n + 1, dtype=bool)
    is_follower[leaders] = False
    is_follower[n] = False
    keep = is_follower[coo.row] & (coo.data != 0)
    # the followers' Jordan blocks: drop the virtual root's and the placeholder's blocks
    block_values = np.asarray(loop.block_eigenvalues)
    block_sizes = np.asarray(loop.block_sizes, dtype=np.int64)
    drop = (block_values == 0.0) | (block_values == placeholder)
    follower_values, follower_sizes = block_values[~drop], block_sizes[~drop]
    parent = parent_ext[:n].copy()
    parent[leaders] = -1
    return (
        (coo.row[keep].astype(np.int64), coo.col[keep].astype(np.int64), coo.data[keep]),
        np.repeat(follower_values, follower_sizes),
        tuple(follower_sizes.tolist()),
        parent,
    )


# -- verification by structure ---------------------------------------------------------------


def _cycle_eigenvalues(block: np.ndarray) -> np.ndarray | None:
    """Eigenvalues of ``d I + W`` with ``W`` a weighted cyclic permutation, else None.

    ``W^L = (Π w) I``, so the eigenvalues are ``d + (Π w)^{1/L} ωᵏ``.  O(L).
    """
    L = block.shape[0]
    d = np.diag(block)
    off = block - np.diag(d)
    nz = off != 0
    if not (np.all(nz.sum(axis=0) == 1) and np.all(nz.sum(axis=1) == 1)):
        return None
    if not np.allclose(d, d[0], rtol=1e-14, atol=1e-14 * max(1.0, float(np.abs(d).max()))):
        return None
    weights = off[nz]
    radius = np.exp(np.sum(np.log(weights.astype(np.complex128))) / L)
    return d[0] + radius * np.exp(2j * np.pi * np.arange(L) / L)


def _left_product(M: sp.csr_array, w: np.ndarray) -> np.ndarray:
    """``wᵀ M`` from the rows where ``w`` is nonzero (a leader level's few rows)."""
    support = np.flatnonzero(w)
    return np.asarray(M[support].T @ w[support])


def structural_verification(
    closed_loop: sp.sparray | np.ndarray,
    formation: np.ndarray,
    *,
    reference: sp.sparray | np.ndarray | None = None,
    agents: Agents | None = None,
    gain: sp.sparray | np.ndarray | None = None,
    left_eigenvector: np.ndarray | None = None,
    is_real: bool = False,
    tol: float = DEFAULT_TOL,
    notes: Sequence[str] = (),
) -> Verification:
    """Problem 1 on a sparse closed loop, read off its block-triangular structure.

    The strongly connected components of ``M``'s pattern (exact nonzeros),
    in a topological order of the condensation, make ``M`` block triangular,
    so ``spec(M)`` is the union of the diagonal blocks' spectra: a single node
    contributes its diagonal entry; a weighted cycle with a constant diagonal
    its closed-form spectrum; any other block (at most ``MAX_DENSE_BLOCK``
    nodes) a dense eigen-solve of that block only.  Problem 1 holds iff
    ``M f = 0`` (relative ``tol``), exactly one eigenvalue is zero and all the
    others have ``Re < 0``.  Certified here: the eigenvalue nearest 0 is 0
    within its bound and is the only one with ``|λ| ≤ tol·scale``, and every
    other has ``Re λ < −bound`` and ``< −tol·scale``, where the bound of a
    diagonal entry or a cycle's closed form is ``tol·scale`` and that of an
    eigen-solved block of size ``k`` is Bauer–Fike's
    ``cond(X)·16·k·eps·scale`` (``X`` its computed eigenvectors; infinite
    when they are numerically dependent).  A slow stable mode (``−1e-6``) is
    not a zero; a value inside its bound is reported "not certified".

    Parameters
    ----------
    closed_loop : (n, n) sparse or dense array
        The loop to verify: pass ``A + B F`` recomputed from the returned gain,
        not the loop the gain was designed from (with ``|aᵢ| ≫ |λ|`` the two
        differ: ``F = (M − a)/b`` can cancel ``M`` in floating point).
    formation : (n,) ndarray
    reference : (n, n) sparse or dense array, optional
        The designed loop: ``residual`` is ``‖closed_loop − reference‖ /
        (‖A‖ + ‖B‖‖F‖)`` (with ``agents`` and ``gain``; ``‖reference‖``
        otherwise).
    agents, gain : optional
        Diagonal agents and the gain: they set the residual's scale and the
        rounding scale ``max(1, |M|, |A|, |B||F|)`` below which an eigenvalue
        counts as zero.
    left_eigenvector : (n,) ndarray, optional
        A candidate ``w`` (``wᵀ M = 0``, ``wᵀ f = 1``); it is checked on ``M``
        and reported only if it passes.  Without one, ``e_r / f_r`` is tried
        when the zero eigenvalue sits on a node ``r`` that listens to nobody.

    Notes
    -----
    O(n + nnz) plus ``Σ |S|³`` over the non-trivial blocks that are not
    cycles (the leader level of a dense hierarchical design, for instance).
    Norms are scaled, so entries up to the floating-point range are fine.
    """
    M = sp.csr_array(closed_loop, dtype=np.complex128)
    if not M.has_canonical_format or not np.all(M.data):
        M = sp.csr_array(M, copy=True)  # never modify the caller's matrix
        M.sum_duplicates()
        M.eliminate_zeros()
    n = M.shape[0]
    f = np.asarray(formation, dtype=np.complex128)
    messages = list(notes)
    data_abs = np.abs(M.data)
    M_max = float(data_abs.max()) if data_abs.size else 0.0
    M_norm = safe_norm(data_abs)  # canonical CSR: no duplicates
    scale = max(1.0, M_max)
    F_norm = 0.0
    operands = 0.0  # the largest term of fl(A + B F), when the agents are known
    diagonal_agents = agents is not None and gain is not None and agents.is_diagonal
    if diagonal_agents:
        assert agents is not None and agents.a is not None and agents.b is not None
        F = sp.csr_array(gain)
        F.sum_duplicates()
        F_norm = safe_norm(F.data)
        F_max = float(np.abs(F.data).max()) if F.nnz else 0.0
        # the magnitude of the operands of fl(A + B F): rounding lives at eps times this
        operands = max(float(np.abs(agents.a).max()), float(np.abs(agents.b).max()) * F_max)
        scale = max(scale, operands)
    # M f with M and f scaled to unit size, so that nothing overflows or underflows
    f_max = float(np.abs(f).max())
    f_unit = f / f_max if f_max > 0 else f
    safe = 1e-100 <= M_max <= 1e100  # products with a unit f can neither overflow nor vanish
    M_unit = M
    if not (safe or M_max == 0):
        # the stored entries divided part by part: scipy's M / M_max multiplies by 1/M_max,
        # which overflows for a subnormal M_max (found by fuzzing with margin = 5e-324)
        M_unit = sp.csr_array(M, copy=True)
        M_unit.data = divide_exactly(M_unit.data, M_max)
    M_unit_norm = M_norm if safe else (M_norm / M_max if M_max > 0 else 0.0)
    if safe:
        # relative to the operands of fl(A + B F) too: when their terms cancel (one agent,
        # M = a + b(−a/b) = 2e−16) ‖M‖ is rounding noise and M f / ‖M‖ would be 1
        M_unit_norm = max(M_unit_norm, operands)
    if M_max > 0 and f_max > 0:
        formation_residual = safe_norm(M_unit @ f_unit) / (M_unit_norm * safe_norm(f_unit))
    else:
        formation_residual = 0.0
    residual = 0.0
    if reference is not None:
        R = sp.csr_array(reference)
        if n <= EXACT_RESIDUAL_LIMIT:
            gap = safe_norm(sp.csr_array(M - R).data)
        else:
            # E‖D x‖² = ‖D‖_F² for x with independent ±1 entries: one probe, two matvecs,
            # and no third matrix in memory
            probe = np.where(np.random.default_rng(0).random(n) < 0.5, -1.0, 1.0)
            gap = safe_norm(M @ probe - R @ probe)
        if diagonal_agents:
            assert agents is not None and agents.a is not None and agents.b is not None
            denom = safe_norm(agents.a) + safe_norm(agents.b) * F_norm
        else:
            denom = safe_norm(sp.csr_array(reference).data)
        residual = gap / denom if denom > 0 else 0.0

    # -- the spectrum block by block; SCCs ignore self-loops, so M's own pattern will do
    pattern = sp.csr_array((np.ones(M.nnz, dtype=np.int8), M.indices, M.indptr), shape=(n, n))
    count, labels = connected_components(pattern, directed=True, connection="strong")
    diag = np.asarray(M.diagonal(), dtype=np.complex128)
    component_size = np.bincount(labels, minlength=count)
    spectrum = [diag[component_size[labels] == 1]]
    singleton_nodes = np.flatnonzero(component_size[labels] == 1)
    big = np.flatnonzero(component_size > 1)
    unverified = False
    # how far each computed eigenvalue may be from the exact one of M: a diagonal entry or a
    # cycle's closed form is exact up to rounding (tol·scale covers it); an eigen-solved
    # block by Bauer–Fike, cond(X)·‖ΔB‖ with ‖ΔB‖ ≤ 16·k·eps·scale for its computed
    # eigenvectors X (infinite for a numerically defective block: nothing certified)
    zero_tol = tol * scale
    eps = float(np.finfo(float).eps)
    block_values: list[np.ndarray] = []
    block_errors: list[np.ndarray] = []
    if big.size:
        order = np.argsort(labels, kind="stable")
        bounds = np.concatenate(([0], np.cumsum(component_size)))
        for c in big.tolist():
            nodes = np.sort(order[bounds[c] : bounds[c + 1]])
            block = M[nodes][:, nodes].toarray()
            values = _cycle_eigenvalues(block)
            error = zero_tol
            if values is None:
                if nodes.size > MAX_DENSE_BLOCK:
                    unverified = True
                    messages.append(
                        f"a strongly connected block of {nodes.size} agents is too large for a "
                        "dense eigen-solve; convergence not verified."
                    )
                    continue
                values, X = np.linalg.eig(block)
                with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                    cond_X = float(np.linalg.cond(X))
                if not np.isfinite(cond_X):
                    cond_X = float("inf")
                error = max(zero_tol, cond_X * 16 * nodes.size * eps * scale)
            block_values.append(values)
            block_errors.append(np.full(values.size, error))
    singles = spectrum[0]
    blocks = np.concatenate(block_values) if block_values else np.zeros(0, np.complex128)
    lam = np.concatenate([singles, blocks])
    errors = np.concatenate([np.full(singles.size, zero_tol), *block_errors])
    # the formation's zero is the eigenvalue nearest 0; it must be 0 within its bound, and
    # every other one stable beyond its own bound
    k0 = int(np.argmin(np.abs(lam))) if lam.size else -1
    zero_found = k0 >= 0 and bool(np.abs(lam[k0]) <= errors[k0])
    rest = np.ones(lam.size, dtype=bool)
    if zero_found:
        rest[k0] = False
    others, other_errors = lam[rest], errors[rest]
    extra_zeros = int(np.sum(np.abs(others) <= zero_tol)) if zero_found else 0
    uncertain = (others.real >= -other_errors) & (others.real < -zero_tol)
    margin = float(-others.real.max()) if others.size else float("inf")
    simple_zero = zero_found and extra_zeros == 0
    holds = formation_residual <= tol
    converges = bool(
        holds and not unverified and simple_zero and not uncertain.any() and margin > zero_tol
    )
    if not holds:
        messages.append(
            f"‖M f‖/(‖M‖‖f‖) = {formation_residual:.3g} > {tol:.0e}: f is not an eigenvector "
            "for eigenvalue 0."
        )
    if not unverified:
        if not zero_found:
            smallest = f"{complex(lam[k0]):.3g}" if lam.size else "none"
            messages.append(
                f"no eigenvalue is zero (the nearest to 0 is {smallest}); Problem 1 needs a "
                "simple zero eigenvalue."
            )
        elif extra_zeros:
            messages.append(
                f"{extra_zeros + 1} eigenvalues are zero (|λ| ≤ {tol:.0e}·{scale:.3g}; scale = "
                "max(1, |M|, |A|, |B||F|)); Problem 1 needs a simple zero eigenvalue."
            )
        elif not margin > zero_tol:
            messages.append(
                f"an eigenvalue other than the formation's 0 has Re ≥ 0 (to {tol:.0e}·"
                f"{scale:.3g}; margin {margin:.3g})."
            )
        elif uncertain.any():
            shown = ", ".join(f"{z:.3g}" for z in others[uncertain][:5])
            bound = float(other_errors[uncertain].max())
            messages.append(
                f"eigenvalue(s) {shown} of a coupled block are within their perturbation bound "
                f"({bound:.2g}: cond of its eigenvectors × rounding) of Re λ = 0: convergence "
                "not certified."
            )

    # -- the left eigenvector: wᵀ M = 0, wᵀ f = 1
    w = left_eigenvector
    if w is None and simple_zero:
        zero_singletons = singleton_nodes[np.abs(diag[singleton_nodes]) <= zero_tol]
        if zero_singletons.size == 1:
            r = int(zero_singletons[0])
            row = M.indices[M.indptr[r] : M.indptr[r + 1]]
            if np.all(row == r) and f[r] != 0:  # r listens to nobody: the root
                w = np.zeros(n, dtype=np.complex128)
                w[r] = 1.0 / f[r]
    if w is not None:
        w = np.asarray(w, dtype=np.complex128)
        w_max = float(np.abs(w).max()) if w.size else 0.0
        ok = w.shape == (n,) and w_max > 0 and np.isfinite(w_max)
        if ok:
            w_unit = w / w_max
            left_gap = safe_norm(_left_product(M_unit, w_unit))
            ok = left_gap <= np.sqrt(tol) * M_unit_norm * safe_norm(w_unit) and (
                abs(complex(w_unit @ f) * w_max - 1.0) <= np.sqrt(tol)
            )
        if not ok:
            messages.append("the left eigenvector candidate failed its check wᵀM = 0, wᵀf = 1.")
            w = None
        elif is_real and not np.any(w.imag):
            w = w.real.copy()
    return Verification(
        converges=converges,
        margin=margin,
        residual=residual,
        formation_residual=formation_residual,
        condition=None,
        is_real=is_real,
        tolerance=tol,
        method="structure",
        left_eigenvector=w if converges else None,
        notes=tuple(messages),
    )


# -- the public function --------------------------------------------------------------------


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


def hierarchical(
    a: Any,
    b: Any,
    f: Any,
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
    a, b : (n,) array_like
        Decoupled heterogeneous agents ``ẋᵢ = aᵢxᵢ + bᵢuᵢ`` (``bᵢ ≠ 0``;
        unstable ``aᵢ > 0`` are fine).  Diagonal matrices are accepted.
    f : (n,) array_like
        The formation (complex); nonzero on every leader.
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
    sparse, and a strongly-connected-components pass for the verification.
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
    >>> design = hierarchical(a, b, f, groups=[[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11]])
    >>> design.verification.converges, design.graph.kind
    (True, 'tree')
    """
    agents = _diagonal_agents(a, b)
    n = agents.n
    fv = as_vector("f", f, length=n).astype(np.complex128)
    if not np.any(fv):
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
    if groups is not None:
        group_list = _explicit_groups(groups, n)
    else:
        group_list = _lead_with_nonzero(balanced_groups(n, group_size=group_size), fv)
    _check_configurations(group_list, fv, explicit=groups is not None)

    assert agents.a is not None and agents.b is not None
    a_vec, b_vec = agents.a, agents.b
    sizes = np.array([g.size for g in group_list], dtype=np.int64)
    starts = np.concatenate(([0], np.cumsum(sizes)))
    members = np.concatenate(group_list)
    leader_idx = members[starts[:-1]]
    l = leader_idx.size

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
    M0c = sp.coo_array(M0)

    # step (iii): assemble; F = B⁻¹(M − A) = F_low + F_high with F₀ for (0, B₀)
    closed_loop = sp.csr_array(
        (
            np.concatenate([follower_entries[2], M0c.data]),
            (
                np.concatenate([follower_entries[0], leader_idx[M0c.row]]),
                np.concatenate([follower_entries[1], leader_idx[M0c.col]]),
            ),
        ),
        shape=(n, n),
        dtype=np.complex128,
    )
    closed_loop.eliminate_zeros()
    gain = topologies.gain_from_closed_loop(agents, closed_loop)

    eigenvalues = np.concatenate([np.asarray(lam0, complex), follower_lam])
    # distinct follower values: one per structured level, few for dense ones (no O(n log n) sort)
    follower_values = (
        np.array([-local_margin_], dtype=np.complex128)
        if isinstance(local_choice, str) and local_choice in TREES
        else np.unique(follower_lam)
    )
    overlap = bool(follower_lam.size) and bool(
        np.isin(follower_values, np.asarray(lam0, complex)).any()
    )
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
    gain = sp.csr_array(gain)
    gain_data = np.asarray(gain.data)
    if np.iscomplexobj(gain_data) and not np.any(gain_data.imag):
        gain = sp.csr_array(gain.real)
    is_real = not np.iscomplexobj(np.asarray(gain.data))
    # verify what the gain does: A + B F recomputed from the returned gain, with the designed
    # loop as the reference (they differ when |aᵢ| ≫ |λ| cancels M in F = (M − a)/b)
    designed = closed_loop
    closed_loop = topologies.scaled_plus_diagonal(gain, b_vec, a_vec)
    closed_loop.eliminate_zeros()
    verification = structural_verification(
        closed_loop,
        fv,
        reference=designed,
        agents=agents,
        gain=gain,
        left_eigenvector=left,
        is_real=bool(is_real),
        tol=tol,
        notes=notes,
    )
    # diagonal A and B: F's off-diagonal pattern is M's (docs/theory.md §1), so it is read once
    graph = graph_of(closed_loop, tol=tol)
    graph = dataclasses.replace(
        graph, communication_sources=graph.sources, communication_targets=graph.targets
    )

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
