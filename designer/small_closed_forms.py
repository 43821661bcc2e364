"""The closed forms for a few diagonal agents, on O(n) vectors (docs/theory.md §3, §4).

:func:`designer.formation`'s star, line, tree and cycle for ``2 ≤ n ≤``
:data:`~designer.structural_checks.SMALL_DESIGN_N` diagonal agents
``ẋᵢ = aᵢxᵢ + bᵢuᵢ``.  A tree's closed loop has two entries per row (its
diagonal ``λᵢ`` and ``(i, p(i))``), a cycle's the diagonal and ``(i, i+1)``;
here each is a pair of vectors, and the gain ``F = B⁻¹(M₀ − A)``, the closed
loop ``M = A + B F`` recomputed from it, the rounding bound
``u (|b| |F| + |M|)``, the checks of :mod:`designer.structural_checks` and the
graph are computed on those vectors with the same floating-point operations
as the general path — the same gain, closed loop, margin, residuals and graph,
without the set-up of sparse arrays and of a dense reachability analysis,
which is most of a five-agent design.

The verdict is the general path's, read off the same structure: a tree's loop
is triangular in a topological order, so its spectrum is its diagonal; a
cycle's ``D⁻¹ M D`` is circulant.  The functions here answer only *clean*
designs — converging, certified against the rounding of ``A + B F``, every
designed edge above the zero threshold, no note to write — and return None
otherwise; the caller then runs the general path, which writes the notes.
So a design from here is never labelled "converges" unless the general
verifier would say so on the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import scipy.sparse as sp

from . import structural_checks
from ._linalg import csr_from_parts, divide_exactly, power_of_two_scale, safe_norm
from .agents import Agents
from .design import FormationDesign, Verification
from .errors import InvalidInputError
from .graph import Graph, _kind, _source_components
from .topologies import ZERO_FORMATION, _margin, _node, _node_eigenvalues, tree

__all__ = ["small_closed_form", "small_two_leaders", "RIGID_NOTE"]

#: unit roundoff with the margin of :func:`designer.structural_checks._rounding_bound`
_U = 0.5 * float(np.finfo(float).eps) * 1.01


def small_closed_form(
    name: str,
    agents: Agents,
    f: np.ndarray,
    eigenvalues: Any,
    margin: float,
    parent: Any,
    root: int | None,
    tol: float,
) -> FormationDesign | None:
    """:func:`designer.formation` of the closed form ``name``, or None for the general path.

    None when the agents are not diagonal, ``n`` is outside
    ``2..SMALL_DESIGN_N``, an argument is not the plain case handled here
    (the general path then raises its own error), or the design is not clean
    (module docstring).  O(n) plus the two returned CSR arrays.
    """
    n = f.size
    if not (agents.is_diagonal and 2 <= n <= structural_checks.SMALL_DESIGN_N):
        return None
    try:
        if name == "star":
            return None if parent is not None else _star(agents, f, eigenvalues, margin, root, tol)
        if name == "line":
            if parent is not None or eigenvalues is not None:
                return None
            return _line(agents, f, margin, root, tol)
        if name == "cycle":
            if parent is not None or eigenvalues is not None or root not in (None, 0):
                return None
            return _cycle(agents, f, margin, tol)
        if name == "tree" and parent is not None:
            return _tree(agents, f, eigenvalues, margin, parent, root, tol)
    except InvalidInputError:
        return None  # the general path raises it, with its own wording
    return None


# ---------------------------------------------------------------------------
# the four closed forms


def _star(
    agents: Agents, f: np.ndarray, eigenvalues: Any, margin: float, root: int | None, tol: float
) -> FormationDesign | None:
    n = f.size
    r = 0 if root is None else _node("root", root, n)
    lam = _node_eigenvalues(eigenvalues, n, r, _margin(margin))
    if abs(f[r]) <= ZERO_FORMATION * float(np.abs(f).max()):
        return None  # the general path names the root
    parent = np.full(n, r, dtype=np.int64)
    parent[r] = -1
    nodes = np.arange(n, dtype=np.int64)
    nonroot = nodes[1:] if r == 0 else nodes[nodes != r]
    order = nodes if r == 0 else np.concatenate(([r], nonroot))
    done = _tree_design(agents, f, parent, r, nonroot, lam, tol)
    if done is None:
        return None
    structure = _tree_structure(parent, r, order, "star")
    return _design(agents, f, done, "star", lam.copy(), (1,) * n, structure)


def _line(
    agents: Agents, f: np.ndarray, margin: float, root: int | None, tol: float
) -> FormationDesign | None:
    n = f.size
    s = _margin(margin)
    seq = np.arange(n, dtype=np.int64)
    if root is not None:
        r0 = _node("root", root, n)
        seq = np.concatenate(([r0], seq[seq != r0]))
    r = int(seq[0])
    if np.any(np.abs(f[seq[:-1]]) <= ZERO_FORMATION * float(np.abs(f).max())):
        return None  # f zero on an inner node: the general path names it
    parent = np.empty(n, dtype=np.int64)
    parent[r] = -1
    parent[seq[1:]] = seq[:-1]
    lam = np.full(n, -s, dtype=np.complex128)
    lam[r] = 0.0
    nonroot = np.flatnonzero(parent >= 0)
    done = _tree_design(agents, f, parent, r, nonroot, lam, tol)
    if done is None:
        return None
    # −s on every non-root node, each listening to the previous one, every weight nonzero
    # (_tree_design checked the edges): one Jordan chain, as topologies.line
    if n == 2:  # two blocks of size one: node order, as topologies._tree_loop
        eig = lam.copy()
    else:
        eig = np.repeat(np.array([0.0, lam[nonroot[0]]], dtype=np.complex128), (1, n - 1))
    structure = _tree_structure(parent, r, seq, "line")
    return _design(agents, f, done, "line", eig, (1, n - 1), structure)


def _tree(
    agents: Agents,
    f: np.ndarray,
    eigenvalues: Any,
    margin: float,
    parent: Any,
    root: int | None,
    tol: float,
) -> FormationDesign | None:
    loop = tree(f, parent, eigenvalues, root=root, margin=margin)  # validation, Jordan blocks
    assert loop.parent is not None and loop.root is not None and loop.order is not None
    lam = np.asarray(loop.closed_loop.diagonal(), dtype=np.complex128)
    nonroot = np.flatnonzero(loop.parent >= 0)
    done = _tree_design(agents, f, loop.parent, loop.root, nonroot, lam, tol)
    if done is None:
        return None
    structure = _tree_structure(loop.parent, loop.root, loop.order, loop.kind)
    return _design(agents, f, done, "tree", loop.eigenvalues, loop.block_sizes, structure)


def _cycle(agents: Agents, f: np.ndarray, margin: float, tol: float) -> FormationDesign | None:
    n = f.size
    if np.any(np.abs(f) <= ZERO_FORMATION * float(np.abs(f).max())):
        return None  # the general path names the agents where f is zero
    gap = 1.0 - np.cos(2.0 * np.pi / n)
    s = _margin(margin) / gap
    layout = _cycle_layout(n)
    nxt = layout.cols
    fs = divide_exactly(f, power_of_two_scale(f))  # exact: only ratios of f matter
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        off = (s * fs / fs[nxt]).astype(np.complex128)
        D = np.concatenate((np.full(n, -s, dtype=np.complex128), off))
        parts = _realize(agents, layout, D)
        if parts is None:
            return None
        F, M, E, real = parts
        M_d, M_o = M[:n], M[n:]
        thr = tol * max(1.0, float(np.abs(M).max()))
        if not np.abs(M_o).min() > thr:
            return None  # a designed edge below the zero threshold: another graph
        # C = D⁻¹ M D entry by entry, c₀ + c₁ωᵏ its spectrum, as structural_checks._verify_cycle
        c_d = M_d * fs / fs
        c_o = M_o * fs[nxt] / fs
        c0, c1 = complex(c_d.mean()), complex(c_o.mean())
        deviation = float(np.sqrt(np.sum(np.abs(c_d - c0) ** 2) + np.sum(np.abs(c_o - c1) ** 2)))
        zero = abs(complex(np.mean(c_d + c_o)))
        k = np.arange(1, n)
        step = -2.0 * np.sin(np.pi * k / n) ** 2 + 1j * np.sin(2.0 * np.pi * k / n)
        margin_value = float(-((c0 + c1) + c1 * step).real.max()) - deviation
        residual, f_spread = _formation(layout, M, E, fs)
        # the exact A + B F is within E of M: D⁻¹ E D moves the circulant's eigenvalues
        spread = safe_norm(np.concatenate((E[:n], E[n:] * np.abs(f[nxt] / f))))
        mismatch = _mismatch(M, D)
        w = 1.0 / (n * f)
    circulant = deviation <= tol * max(1.0, abs(c0), abs(c1)) * np.sqrt(n)
    certified = margin_value > spread and residual + f_spread <= tol
    clean = circulant and margin_value > 0 and zero <= thr and residual <= tol and certified
    if not (clean and mismatch <= tol and np.isfinite(w).all()):
        return None
    verification = Verification(
        converges=True,
        margin=margin_value,
        residual=mismatch,
        formation_residual=residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method="structure",
        left_eigenvector=w,
    )
    done = _finish(layout, F, M, verification, tol)
    eigenvalues = s * (np.exp(2j * np.pi * np.arange(n) / n) - 1.0)
    eigenvalues[0] = 0.0
    structure = {"kind": "cycle", "scale": float(s)}
    return _design(agents, f, done, "cycle", eigenvalues, (1,) * n, structure)


# ---------------------------------------------------------------------------
# Problems 2 and 3: two leaders

#: the note every rigid formation carries (designer.two_leaders writes the same)
RIGID_NOTE = (
    "the leaders follow r(x₀, x₁): the rigid formation is reached from every x(0) "
    "with x₀(0) ≠ x₁(0) (Proposition 5)"
)


def small_two_leaders(
    agents: Agents,
    f: np.ndarray,
    leaders: tuple[int, int],
    mu: complex,
    lam: np.ndarray,
    tol: float,
    problem: str,
) -> tuple[sp.csr_array, sp.csr_array, Graph, Verification, np.ndarray, np.ndarray] | None:
    """The two-leader closed loop of :mod:`designer.two_leaders` on vectors, or None.

    Follower ``i`` has ``M[i, i] = λᵢ``, ``α`` at ``(i, l₀)`` and ``β`` at
    ``(i, l₁)``; the leaders' rows hold the 2×2 block ``K``.  The checks of
    :func:`designer.two_leaders._verify_two_leaders` on the same numbers:
    ``K``'s eigenvalues ``0, μ`` in closed form (within the rounding of
    ``A + B F``, Bauer–Fike with ``κ([[1, f_l₀], [1, f_l₁]])``), the followers'
    diagonal, ``M 1 = 0`` and ``M f = μ f``, 2-rooted at the leaders for
    Problem 2.  Returns ``(gain, closed_loop, graph, verification,
    left_eigenvectors, followers)`` for a clean design of ``3 ≤ N ≤
    SMALL_DESIGN_N`` diagonal agents, None otherwise (the general path).
    """
    N = f.size
    if not (agents.is_diagonal and 3 <= N <= structural_checks.SMALL_DESIGN_N):
        return None
    l0, l1 = leaders
    is_follower = np.ones(N, dtype=bool)
    is_follower[[l0, l1]] = False
    followers = np.flatnonzero(is_follower)
    f0, f1 = f[l0], f[l1]
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        # the closed form of two_leaders._two_leader_loop, the same expressions
        fi = f[followers]
        beta = ((mu - lam) * fi + lam * f0) / (f1 - f0)
        alpha = -lam - beta
        K = (mu / (f1 - f0)) * np.array([[-f0, f0], [-f1, f1]], dtype=np.complex128)
        diag = np.empty(N, dtype=np.complex128)
        diag[followers] = lam
        diag[l0], diag[l1] = K[0, 0], K[1, 1]
        # two off-diagonal slots per row in column order: followers (l₀, l₁), leaders the other
        slot_col = np.full((N, 2), -1, dtype=np.int64)
        slot_val = np.zeros((N, 2), dtype=np.complex128)
        first, second = (0, 1) if l0 < l1 else (1, 0)
        slot_col[followers, first], slot_col[followers, second] = l0, l1
        slot_val[followers, first], slot_val[followers, second] = alpha, beta
        slot_col[l0, 0], slot_val[l0, 0] = l1, K[0, 1]
        slot_col[l1, 0], slot_val[l1, 0] = l0, K[1, 0]
        keep = (slot_col >= 0) & (slot_val != 0)  # M₀'s zeros are not stored
        rows = np.repeat(np.arange(N, dtype=np.int64), 2).reshape(N, 2)[keep]
        cols, off = slot_col[keep], slot_val[keep]
        layout = _pattern(N, rows, cols)
        D = np.concatenate((diag, off))
        parts = _realize(agents, layout, D)
        if parts is None:
            return None
        F, M, E, real = parts
        thr = tol * max(1.0, float(np.abs(M).max()))
        if not np.abs(M[N:]).min(initial=np.inf) > thr:
            return None  # an entry below the zero threshold: another graph
        at = {(int(r), int(c)): N + k for k, (r, c) in enumerate(zip(rows, cols, strict=True))}
        k01, k10 = at.get((l0, l1)), at.get((l1, l0))
        block = np.array(
            [
                [M[l0], 0.0 if k01 is None else M[k01]],
                [0.0 if k10 is None else M[k10], M[l1]],
            ],
            dtype=np.complex128,
        )
        # K's eigenvalues in closed form on K scaled by a power of two, as the general check
        k_scale = power_of_two_scale(block)
        K_unit = divide_exactly(block, k_scale)
        tr = K_unit[0, 0] + K_unit[1, 1]
        det = K_unit[0, 0] * K_unit[1, 1] - K_unit[0, 1] * K_unit[1, 0]
        disc = np.sqrt(tr * tr - 4 * det)
        eig_K = np.array([(tr + disc) / 2, (tr - disc) / 2]) * k_scale
        K0 = np.array(
            [[D[l0], 0.0 if k01 is None else D[k01]], [0.0 if k10 is None else D[k10], D[l1]]]
        )
        thr_K = tol * max(1.0, abs(mu), float(np.abs(K0).max()))
        match = min(max(abs(eig_K[0]), abs(eig_K[1] - mu)), max(abs(eig_K[1]), abs(eig_K[0] - mu)))
        margin = float(-M[followers].real.max())
        ones = np.ones(N, dtype=np.complex128)
        res_ones, spread_ones = _formation(layout, M, E, ones)
        fs = divide_exactly(f, power_of_two_scale(f))
        res_f, spread_f = _formation(layout, M, E, fs, mu)
        spread = float(E[followers].max())
        e_K = [E[l0]] + [E[k] for k in (k01, k10) if k is not None] + [E[l1]]
        T_K = np.array([[1.0, f0], [1.0, f1]], dtype=np.complex128)
        T_K = T_K / np.abs(T_K).max(axis=0)
        kappa = float(np.linalg.cond(T_K))
        K_spread = kappa * safe_norm(np.array(e_K)) if np.isfinite(kappa) else float("inf")
        Y = np.array([[f1, -f0], [-1.0, 1.0]], dtype=np.complex128) / (f1 - f0)
        mismatch = _mismatch(M, D)
    formation_residual = max(res_ones, res_f)
    structure_ok = match <= thr_K
    notes: tuple[str, ...] = ()
    if problem == "rigid":
        structure_ok = structure_ok and layout.components == ((l0,), (l1,)) and layout.count == 2
        notes = (RIGID_NOTE,)
    f_spread = max(spread_ones, spread_f)
    certified = (
        margin > spread and match + K_spread <= thr_K and formation_residual + f_spread <= tol
    )
    converges = structure_ok and margin > 0 and formation_residual <= tol and certified
    if not (converges and mismatch <= tol and np.isfinite(Y).all()):
        return None
    left = np.zeros((2, N), dtype=np.complex128)
    left[:, [l0, l1]] = Y
    verification = Verification(
        converges=True,
        margin=margin,
        residual=mismatch,
        formation_residual=formation_residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method="structure",
        left_eigenvector=None if problem == "rigid" else left[0],
        notes=notes,
    )
    gain, closed_loop, _, graph = _finish(layout, F, M, verification, tol)
    return gain, closed_loop, graph, verification, left, followers


# ---------------------------------------------------------------------------
# the closed loop on vectors: its diagonal, then one off-diagonal entry per listed row


@dataclass(frozen=True, slots=True)
class _Layout:
    """Where the entries of a closed loop sit: ``n`` diagonal ones, then ``(rows[k], cols[k])``.

    The off-diagonal entries are in row-major order (rows ascending, columns
    ascending within a row), as :func:`designer.graph_of` lists edges;
    ``perm`` puts all entries (diagonal first, then the off-diagonal ones) in
    canonical CSR order, whose column indices and row pointers are
    ``indices`` and ``indptr``.  ``components``, ``count``, ``roots`` and
    ``kind`` are the graph's when every off-diagonal entry is an edge, from
    :mod:`designer.graph`'s own functions.  Cached per pattern: read-only
    arrays, copied into every result.
    """

    n: int
    rows: np.ndarray
    cols: np.ndarray
    row_of: np.ndarray
    perm: np.ndarray
    sorted_rows: np.ndarray
    indices: np.ndarray
    indptr: np.ndarray
    zeros: np.ndarray
    #: every row holds at most one off-diagonal entry
    unique_rows: bool
    components: tuple[tuple[int, ...], ...]
    count: int
    roots: tuple[int, ...]
    kind: str


@lru_cache(maxsize=256)
def _layout(n: int, rows_bytes: bytes, cols_bytes: bytes) -> _Layout:
    rows = np.frombuffer(rows_bytes, dtype=np.int64)
    cols = np.frombuffer(cols_bytes, dtype=np.int64)
    nodes = np.arange(n, dtype=np.int64)
    row_of = np.concatenate((nodes, rows))
    col_of = np.concatenate((nodes, cols))
    perm = np.lexsort((col_of, row_of))
    sorted_rows = row_of[perm]
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.bincount(sorted_rows, minlength=n), out=indptr[1:])
    arrays = (rows, cols, row_of, perm, sorted_rows, col_of[perm].astype(np.int32), indptr)
    zeros = np.zeros(rows.size)
    for array in (*arrays, zeros):
        array.flags.writeable = False
    components, count = _source_components(n, cols, rows)
    roots = components[0] if len(components) == 1 else ()
    unique_rows = bool(np.unique(rows).size == rows.size)
    kind = _kind(n, cols, rows, roots)
    return _Layout(n, *arrays, zeros, unique_rows, components, count, roots, kind)  # type: ignore[arg-type]


def _pattern(n: int, rows: np.ndarray, cols: np.ndarray) -> _Layout:
    return _layout(n, rows.astype(np.int64).tobytes(), cols.astype(np.int64).tobytes())


@lru_cache(maxsize=64)
def _cycle_layout(n: int) -> _Layout:
    nodes = np.arange(n, dtype=np.int64)
    return _pattern(n, nodes, (nodes + 1) % n)


def _realize(agents: Agents, layout: _Layout, D: np.ndarray) -> tuple[Any, ...] | None:
    """``F``, ``M`` and the rounding bound ``E`` on the layout's entries (``D`` is ``M₀``'s).

    :func:`~designer.structural_checks._realize_dense` entry by entry, the same
    operations in the same order: ``F = M₀ · (1/b) + (−a/b)`` (the sum on the
    diagonal only: ``+ 0`` elsewhere is exact), ``M = F b + a``,
    ``E = u (|b| |F| + |M|)``.  None when ``1/b`` or a result is not finite, or
    a designed entry off the diagonal has a zero gain or closed-loop value (the
    general path handles those patterns).  The last value says the gain is
    real.  The caller holds ``np.errstate``.
    """
    a, b = agents.a, agents.b
    assert a is not None and b is not None
    n = layout.n
    inv_b = 1.0 / b
    b_all = b[layout.row_of]
    F = D * inv_b[layout.row_of] + np.concatenate((-a / b, layout.zeros))
    if not np.isfinite(F).all() or not F[n:].all():
        return None
    real = not (np.iscomplexobj(a) or np.iscomplexobj(b) or F.imag.any())
    if real:
        F = F.real
    M = F * b_all + np.concatenate((a, layout.zeros))
    if not np.isfinite(M).all() or not M[n:].all():
        return None
    E = (np.abs(b_all) * np.abs(F) + np.abs(M)) * _U
    return F, M, E, real


def _formation(
    layout: _Layout, M: np.ndarray, E: np.ndarray, fs: np.ndarray, mu: complex = 0.0
) -> tuple[float, float]:
    """``‖M f − μ f‖ / (‖M‖ ‖f‖)`` and the rounding's share of it, on the layout's entries.

    :func:`~designer.structural_checks._formation_check`: ``fs`` is ``f``
    scaled by a power of two, ``‖M‖`` the Frobenius norm.
    """
    n, rows, cols = layout.n, layout.rows, layout.cols
    magnitude = np.abs(fs)
    Mf = M[:n] * fs
    Ef = E[:n] * magnitude
    if layout.unique_rows:
        Mf[rows] += M[n:] * fs[cols]
        Ef[rows] += E[n:] * magnitude[cols]
    else:
        np.add.at(Mf, rows, M[n:] * fs[cols])
        np.add.at(Ef, rows, E[n:] * magnitude[cols])
    if mu != 0:
        Mf = Mf - mu * fs
    denominator = safe_norm(M) * safe_norm(fs)
    relative = structural_checks._relative
    return relative(safe_norm(Mf), denominator), relative(safe_norm(Ef), denominator)


def _mismatch(M: np.ndarray, D: np.ndarray) -> float:
    """‖M − M₀‖_F / ‖M₀‖_F (:func:`~designer.structural_checks._mismatch`)."""
    return structural_checks._relative(safe_norm(M - D), safe_norm(D))


def _tree_design(
    agents: Agents,
    f: np.ndarray,
    parent: np.ndarray,
    root: int,
    nonroot: np.ndarray,
    lam: np.ndarray,
    tol: float,
) -> tuple[sp.csr_array, sp.csr_array, Verification, Graph] | None:
    """A tree's gain, closed loop, verification and graph — or None (not clean).

    The checks of :func:`~designer.structural_checks._verify_tree`: the entries
    are on the tree pattern by construction, the root row is its diagonal
    (zero to the threshold), the margin is ``−max Re M[i, i]`` over the other
    nodes, certified against the rounding bound of each diagonal entry, and
    ``M f = 0`` to ``tol`` with the rounding's share included.
    """
    n = f.size
    layout = _pattern(n, nonroot, parent[nonroot])
    p = layout.cols
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        # ratios of f scaled exactly by a power of two, as topologies._tree_loop
        fs = divide_exactly(f, power_of_two_scale(f))
        diag = lam.copy()
        diag[root] = 0.0
        D = np.concatenate((diag, -lam[nonroot] * fs[nonroot] / fs[p]))
        parts = _realize(agents, layout, D)
        if parts is None:
            return None
        F, M, E, real = parts
        abs_M = np.abs(M)
        thr = tol * max(1.0, float(abs_M.max()))
        if abs_M[root] > thr or not abs_M[n:].min() > thr:
            return None  # the root row drifts, or a designed edge is below the threshold
        margin = float(-M[nonroot].real.max())
        residual, f_spread = _formation(layout, M, E, fs)
        mismatch = _mismatch(M, D)
        spread = float(E[nonroot].max())
        w_root = 1.0 / f[root]
    certified = margin > spread and residual + f_spread <= tol
    if not (margin > 0 and residual <= tol and certified and mismatch <= tol):
        return None
    if not np.isfinite(w_root):
        return None  # 1/f overflows: the general path says so
    w = np.zeros(n, dtype=np.complex128)
    w[root] = w_root
    verification = Verification(
        converges=True,
        margin=margin,
        residual=mismatch,
        formation_residual=residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method="structure",
        left_eigenvector=w,
    )
    return _finish(layout, F, M, verification, tol)


def _finish(
    layout: _Layout,
    F: np.ndarray,
    M: np.ndarray,
    verification: Verification,
    tol: float,
) -> tuple[sp.csr_array, sp.csr_array, Verification, Graph]:
    """The returned gain and closed loop (canonical CSR) and the graph.

    Every off-diagonal entry of ``M`` is an edge (the callers checked them
    against the zero threshold), so the edges are the layout's, in row-major
    order as :func:`designer.graph_of` lists them, and the roots and source
    component are the layout's.  The gain stores its nonzeros, the closed loop
    its off-diagonal entries and the whole diagonal — the arrays of the
    general path.  The gain's own edges are its off-diagonal entries above its
    own threshold.
    """
    n, perm = layout.n, layout.perm
    F_data = F[perm]
    if F_data.all():
        F_indices, F_indptr = layout.indices.copy(), layout.indptr.copy()
    else:  # a zero diagonal gain (aᵢ = λᵢ, or a = 0 at the root): not stored
        keep = F_data != 0
        F_data, F_indices = F_data[keep], layout.indices[keep]
        F_indptr = np.zeros(n + 1, dtype=np.int32)
        np.cumsum(np.bincount(layout.sorted_rows[keep], minlength=n), out=F_indptr[1:])
    gain = csr_from_parts(F_data, F_indices, F_indptr, (n, n))
    closed_loop = csr_from_parts(M[perm], layout.indices.copy(), layout.indptr.copy(), (n, n))
    F_off = np.abs(F[n:])
    talk = F_off > tol * max(1.0, float(np.abs(F).max()))
    graph = Graph(
        n=n,
        sources=layout.cols.copy(),
        targets=layout.rows.copy(),
        weights=M[n:].astype(np.complex128),
        roots=layout.roots,
        source_components=layout.components,
        source_count=layout.count,
        kind=layout.kind,  # type: ignore[arg-type]
        tolerance=float(tol),
        communication_sources=layout.cols[talk],
        communication_targets=layout.rows[talk],
    )
    return gain, closed_loop, verification, graph


def _tree_structure(parent: np.ndarray, root: int, order: np.ndarray, shape: str) -> dict:
    return {"kind": "tree", "parent": parent, "root": root, "order": order, "shape": shape}


def _design(
    agents: Agents,
    f: np.ndarray,
    done: tuple[sp.csr_array, sp.csr_array, Verification, Graph],
    topology: str,
    eigenvalues: np.ndarray,
    block_sizes: tuple[int, ...],
    structure: dict,
) -> FormationDesign:
    gain, closed_loop, verification, graph = done
    return FormationDesign(
        problem="scalable",
        topology=topology,
        agents=agents,
        formation=f,
        gain=gain,
        closed_loop=closed_loop,
        eigenvalues=eigenvalues,
        eigenvectors=None,
        block_sizes=block_sizes,
        graph=graph,
        verification=verification,
        structure=structure,
        extras={},
    )
