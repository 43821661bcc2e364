"""The two levels of hierarchical synthesis (Section V, steps (i) and (ii); docs/theory.md §8).

Each group's follower rows and the leader level, from the closed forms of
:mod:`designer.closed_forms` (O(n), sparse) or from dense eigenstructures
through :func:`designer.assign`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from . import topologies
from ._checks import as_block_sizes, as_matrix, as_vector
from ._linalg import csr_from_parts, divide_exactly, power_of_two_scale, safe_norm
from .assign import assign
from .closed_forms import CLOSED_FORMS
from .errors import DesignError, InvalidInputError
from .formations import parallel_eigenvector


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
    if kind == "star":
        star = _star_leaders(g0, margin)
        if star is not None:
            return star
    parent = _heap_parent(l) if kind == "tree" else None  # the default tree: a binary heap
    loop = CLOSED_FORMS[kind].build(g0, None, margin, parent, None)
    return (
        loop.closed_loop,  # a fresh canonical csr_array
        np.asarray(loop.eigenvalues),
        tuple(loop.block_sizes),
        np.asarray(loop.left_eigenvector()),
    )


def _star_leaders(
    g0: np.ndarray, margin: float
) -> tuple[sp.csr_array, np.ndarray, tuple[int, ...], np.ndarray] | None:
    """:func:`designer.topologies.star` of the leaders (root 0, eigenvalues ``−margin``), direct.

    The same closed form and floating-point operations (``M[i, i] = λ``,
    ``M[i, 0] = −λ g_i / g_0`` on ``g`` scaled by a power of two), without the
    general builder's set-up.  None when ``g₀`` vanishes, an entry is zero (then
    not stored) or ``1/g₀`` overflows: the builder handles (and names) those.
    """
    l = g0.size
    if not abs(g0[0]) > topologies.ZERO_FORMATION * float(np.abs(g0).max()):
        return None
    lam = np.full(l, -margin, dtype=np.complex128)
    lam[0] = 0.0
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        fs = divide_exactly(g0, power_of_two_scale(g0))
        off = -lam[1:] * fs[1:] / fs[0]
        w0 = 1.0 / g0[0]
    if not (off.all() and np.isfinite(off).all() and np.isfinite(w0)):
        return None
    data = np.empty(2 * (l - 1), dtype=np.complex128)
    data[0::2], data[1::2] = off, lam[1:]  # row i: (i, 0) then (i, i)
    indices = np.zeros(2 * (l - 1), dtype=np.int64)
    indices[1::2] = np.arange(1, l)
    indptr = np.concatenate(([0], np.arange(0, 2 * l - 1, 2)))
    left = np.zeros(l, dtype=np.complex128)
    left[0] = w0
    M = csr_from_parts(data, indices, indptr, (l, l))
    return M, lam.copy(), (1,) * l, left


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
    sizes = starts[1:] - starts[:-1]
    group_start = np.repeat(starts[:-1], sizes)
    q = np.arange(n, dtype=np.int64) - group_start  # local index of each position
    leaders = members[starts[:-1]]
    if local == "star":
        is_follower = q > 0
        followers = members[is_follower]
        lead = members[group_start[is_follower]]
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
