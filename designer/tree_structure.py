"""The structure of a directed tree given by its parents (docs/theory.md §4): parent
arrays checked, topological orders, and the Jordan blocks of a tree's closed loop
(equal eigenvalues along a path share a block).  O(n) or O(n log n), no dense matrix.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order

from .errors import InvalidInputError


def _parent_array(parent: Any, n: int) -> np.ndarray:
    try:
        arr = np.asarray(parent)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"parent must be an array of integers: {err}") from err
    if arr.ndim != 1 or arr.size != n:
        raise InvalidInputError(
            f"parent must be a 1-D array with one entry per agent (n = {n}), got shape {arr.shape}."
        )
    if not np.issubdtype(arr.dtype, np.integer):
        if (
            np.issubdtype(arr.dtype, np.floating)
            and np.all(np.isfinite(arr))
            and np.all(arr == np.round(arr))
        ):
            arr = arr.astype(np.int64)
        else:
            raise InvalidInputError(
                f"parent must hold integer node indices (−1 for the root), got dtype {arr.dtype}."
            )
    arr = arr.astype(np.int64)
    bad = np.flatnonzero((arr < -1) | (arr >= n))
    if bad.size:
        raise InvalidInputError(
            f"parent entries must lie in 0..{n - 1} (or be −1 for the root); "
            f"node(s) {bad[:20].tolist()} have parents {arr[bad[:20]].tolist()}.",
            nodes=bad.tolist(),
        )
    selfloop = np.flatnonzero(arr == np.arange(n))
    if selfloop.size:
        raise InvalidInputError(
            f"node(s) {selfloop[:20].tolist()} are their own parent; "
            "a node listens to another node, or is the root (parent −1).",
            nodes=selfloop.tolist(),
        )
    return arr


def _children_graph(parent: np.ndarray) -> sp.csr_array:
    """Adjacency ``parent → child`` of a parent array."""
    n = parent.size
    child = np.flatnonzero(parent >= 0)
    return sp.csr_array((np.ones(child.size, dtype=np.int8), (parent[child], child)), shape=(n, n))


#: up to this many nodes a tree is walked by a plain loop instead of scipy's csgraph, whose
#: set-up (a sparse adjacency, its validation) costs more than the walk of a small tree
_SMALL_TREE_N = 64


def _small_breadth_first(parent: np.ndarray, root: int) -> np.ndarray:
    """``breadth_first_order`` from ``root`` along ``parent → child``, children ascending."""
    children: list[list[int]] = [[] for _ in range(parent.size)]
    for child, p in enumerate(parent.tolist()):
        if p >= 0:
            children[p].append(child)
    order = [root]
    seen = {root}
    for v in order:  # grows while it is walked: a queue
        for c in children[v]:
            if c not in seen:
                seen.add(c)
                order.append(c)
    return np.asarray(order, dtype=np.int64)


def _topological_order(parent: np.ndarray, root: int) -> np.ndarray:
    """Breadth-first order from the root; every node must be reached (no cycles)."""
    n = parent.size
    if n == 1:
        return np.zeros(1, dtype=np.int64)
    if n <= _SMALL_TREE_N:
        order = _small_breadth_first(parent, root)
    else:
        order = breadth_first_order(
            _children_graph(parent), root, directed=True, return_predecessors=False
        )
    if order.size != n:
        reached = np.zeros(n, dtype=bool)
        reached[order] = True
        stray = np.flatnonzero(~reached)
        raise InvalidInputError(
            f"parent does not describe a tree rooted at {root}: node(s) {stray[:20].tolist()} "
            "never reach the root by following parents (they lie on a cycle or hang from one).",
            nodes=stray.tolist(),
        )
    return np.asarray(order, dtype=np.int64)


def _first_marked_ancestor(eparent: np.ndarray, marked: np.ndarray) -> np.ndarray:
    """For every node, its nearest strict ancestor that is ``marked`` (−1 if none).

    Pointer jumping: ``ptr[v]`` only ever skips unmarked nodes, and each round
    doubles the skipped stretch, so O(n log depth) vectorised work.
    """
    ptr = eparent.copy()
    while True:
        active = np.flatnonzero(ptr >= 0)
        active = active[~marked[ptr[active]]]
        if active.size == 0:
            return ptr
        ptr[active] = ptr[ptr[active]]


def _forest_depth(fparent: np.ndarray) -> np.ndarray:
    """Depth of every node in a forest given by parent pointers (list ranking, O(n log n))."""
    depth = (fparent >= 0).astype(np.int64)
    anc = fparent.copy()
    while True:
        active = np.flatnonzero(anc >= 0)
        if active.size == 0:
            return depth
        up = anc[active]
        depth[active] += depth[up]
        anc[active] = anc[up]


#: above this many levels the bottom-up height pass runs as a plain loop
_MAX_LEVEL_PASSES = 2048


def _forest_heights(fparent: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Height (longest path down to a leaf) of each of ``nodes`` in the forest ``fparent``.

    ``fparent`` links members of ``nodes`` only.  Deepest level first, one
    vectorised pass per level; a plain loop for very deep forests.  O(n).
    """
    n = fparent.size
    height = np.zeros(n, dtype=np.int64)
    depth = _forest_depth(fparent)[nodes]
    deepest_first = np.argsort(-depth, kind="stable")
    by_depth = nodes[deepest_first]
    levels = int(depth.max()) + 1 if depth.size else 0
    if levels <= _MAX_LEVEL_PASSES:
        cuts = np.flatnonzero(np.diff(depth[deepest_first])) + 1
        for level in np.split(by_depth, cuts):
            ups = fparent[level]
            keep = ups >= 0
            np.maximum.at(height, ups[keep], height[level[keep]] + 1)
        return height[nodes]
    h = height.tolist()
    up = fparent.tolist()
    for v in by_depth.tolist():
        p = up[v]
        if p >= 0 and h[v] + 1 > h[p]:
            h[p] = h[v] + 1
    return np.asarray(h, dtype=np.int64)[nodes]


def _partition(heights: np.ndarray) -> list[int]:
    """Jordan block sizes from the heights of one eigenvalue's induced forest.

    Blocks of size at least ``k``: the nodes of height exactly ``k − 1``.
    """
    at_least = np.bincount(heights)
    exactly = at_least - np.append(at_least[1:], 0)
    sizes: list[int] = []
    for size in range(at_least.size, 0, -1):
        sizes.extend([size] * int(exactly[size - 1]))
    return sizes


def _same_value_ancestors_dfs(
    eparent: np.ndarray, order: np.ndarray, inverse: np.ndarray, repeated: np.ndarray
) -> np.ndarray:
    """Nearest same-valued effective ancestor of every node, for many repeated values.

    One depth-first search with a stack per value (a plain loop, O(n)).
    """
    n = eparent.size
    children: list[list[int]] = [[] for _ in range(n)]
    ep = eparent.tolist()
    for v in order.tolist():
        p = ep[v]
        if p >= 0:
            children[p].append(v)
    cls = inverse.tolist()
    rep = repeated.tolist()
    stacks: dict[int, list[int]] = {}
    sanc = [-1] * n
    for start in (v for v in order.tolist() if ep[v] < 0):
        todo: list[tuple[int, bool]] = [(start, True)]
        while todo:
            v, entering = todo.pop()
            if entering:
                if rep[v]:
                    st = stacks.setdefault(cls[v], [])
                    if st:
                        sanc[v] = st[-1]
                    st.append(v)
                todo.append((v, False))
                todo.extend((c, True) for c in reversed(children[v]))
            elif rep[v]:
                stacks[cls[v]].pop()
    return np.asarray(sanc, dtype=np.int64)


#: up to this many repeated eigenvalues are handled by vectorised pointer jumping each
_MAX_VECTORISED_VALUES = 8


def _jordan_blocks(
    parent: np.ndarray, order: np.ndarray, lam: np.ndarray, weights: np.ndarray
) -> tuple[np.ndarray, tuple[int, ...]]:
    """Jordan blocks of a tree closed loop, read off the tree (no eigen-solve).

    For an eigenvalue ``μ`` let ``S`` be the nodes with ``λ_i = μ`` and link each
    to its nearest proper ancestor in ``S`` along edges that are present
    (``M[i, p(i)] ≠ 0``).  Then the number of Jordan blocks of ``μ`` of size at
    least ``k`` is the number of ``S``-nodes whose height in that induced
    forest is ``k − 1`` (so the blocks are as many as its leaves and as long
    as its longest paths).  Each row of ``M − μI`` has one off-diagonal entry,
    so powers of it follow unique tree paths; the tests confirm the rule
    against exact rational ranks of ``(M − μI)ᵏ``.

    Returns the eigenvalue of each block and the block sizes; when all blocks
    have size one the eigenvalues are in node order, otherwise grouped by
    value (values in order of first appearance from the root).

    O(n) for distinct eigenvalues and for stars; O(n log n) vectorised for a
    few repeated values; a plain O(n) loop for many repeated values.
    """
    n = lam.size
    if n <= _SMALL_TREE_N:
        return _small_jordan_blocks(parent, order, lam, weights)
    uniq, inverse, counts = _classes(lam, parent)
    if counts.max() == 1:
        return lam.copy(), (1,) * n
    # edges that are really present (weights[i] = M[i, p(i)] = −λ_i f_i / f_p may vanish)
    eparent = np.where((parent >= 0) & (weights != 0), parent, -1)
    repeated = counts[inverse] > 1
    has = eparent >= 0
    same_parent = np.zeros(n, dtype=bool)
    same_parent[has] = inverse[eparent[has]] == inverse[has]
    # quick exit: when every present parent is a root of the effective forest
    # and differs in value, no repeated eigenvalue has a same-valued ancestor
    # (stars, and trees whose repeated values sit on siblings)
    top = np.zeros(n, dtype=bool)
    top[has] = eparent[eparent[has]] < 0
    if not np.any(repeated & has & (same_parent | ~top)):
        return lam.copy(), (1,) * n
    values = np.flatnonzero(counts > 1)
    if values.size <= _MAX_VECTORISED_VALUES:
        sanc = np.full(n, -1, dtype=np.int64)
        for c in values.tolist():
            marked = inverse == c
            members = np.flatnonzero(marked)
            sanc[members] = _first_marked_ancestor(eparent, marked)[members]
    else:
        sanc = _same_value_ancestors_dfs(eparent, order, inverse, repeated)
    # sanc links same-valued nodes only: one height pass serves every value
    members = np.flatnonzero(repeated)
    heights = _forest_heights(sanc, members)
    first_seen = np.full(uniq.size, n, dtype=np.int64)
    np.minimum.at(first_seen, inverse[order], np.arange(n))
    ordered = np.argsort(first_seen, kind="stable")
    by_class = np.argsort(inverse[members], kind="stable")
    cls_sorted = inverse[members][by_class]
    cuts = np.flatnonzero(np.diff(cls_sorted)) + 1
    parts: dict[int, np.ndarray] = {}
    for chunk in np.split(by_class, cuts):
        c = int(inverse[members[chunk[0]]])
        parts[c] = np.asarray(_partition(heights[chunk]), dtype=np.int64)
    nblocks = np.ones(uniq.size, dtype=np.int64)
    for c, sizes_c in parts.items():
        nblocks[c] = sizes_c.size
    block_values = np.repeat(uniq[ordered], nblocks[ordered])
    sizes = np.ones(block_values.size, dtype=np.int64)
    start = np.empty(uniq.size, dtype=np.int64)
    start[ordered] = np.concatenate(([0], np.cumsum(nblocks[ordered])[:-1]))
    for c, sizes_c in parts.items():
        sizes[start[c] : start[c] + sizes_c.size] = sizes_c
    return block_values.astype(np.complex128), tuple(sizes.tolist())


def _small_jordan_blocks(
    parent: np.ndarray, order: np.ndarray, lam: np.ndarray, weights: np.ndarray
) -> tuple[np.ndarray, tuple[int, ...]]:
    """:func:`_jordan_blocks` of a small tree by plain loops: the same rule, the same output.

    The same classes of equal eigenvalues, the same quick exits (node order),
    the nearest same-valued ancestor along the present edges by walking up
    (O(n · depth)), heights bottom-up in reverse breadth-first order, blocks
    grouped by value in order of first appearance from the root.
    """
    n = lam.size
    values = lam.tolist()
    par = parent.tolist()
    present = (weights != 0).tolist()
    classes: dict[complex, int] = {}
    inverse = [classes.setdefault(x, len(classes)) for x in values]
    counts = [0] * len(classes)
    for c in inverse:
        counts[c] += 1
    if max(counts) == 1:
        return lam.copy(), (1,) * n
    ep = [p if p >= 0 and present[i] else -1 for i, p in enumerate(par)]
    repeated = [counts[c] > 1 for c in inverse]
    # the quick exit of _jordan_blocks: every present parent is a root of the effective
    # forest and of another value (stars, repeated values on siblings)
    if not any(
        repeated[i] and p >= 0 and (inverse[p] == inverse[i] or ep[p] >= 0)
        for i, p in enumerate(ep)
    ):
        return lam.copy(), (1,) * n
    sanc = [-1] * n
    for i in range(n):
        if repeated[i]:
            up = ep[i]
            while up >= 0 and inverse[up] != inverse[i]:
                up = ep[up]
            sanc[i] = up
    walk = order.tolist()
    height = [0] * n
    for v in reversed(walk):  # an ancestor comes before its descendants in the walk
        up = sanc[v]
        if up >= 0 and height[v] + 1 > height[up]:
            height[up] = height[v] + 1
    first_seen: dict[int, int] = {}
    for position, v in enumerate(walk):
        first_seen.setdefault(inverse[v], position)
    block_values: list[complex] = []
    sizes: list[int] = []
    for c in sorted(first_seen, key=first_seen.__getitem__):
        members = [height[i] for i in range(n) if inverse[i] == c]
        value = values[inverse.index(c)]
        part = _partition(np.asarray(members, dtype=np.int64)) if counts[c] > 1 else [1]
        block_values.extend([value] * len(part))
        sizes.extend(part)
    return np.asarray(block_values, dtype=np.complex128), tuple(sizes)


def _classes(lam: np.ndarray, parent: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``np.unique(lam, return_inverse, return_counts)``, without a sort in the common case.

    The default eigenvalues (the root's 0, ``−margin`` elsewhere) give two classes.
    """
    nonroot = parent >= 0
    if nonroot.any():
        mu = lam[np.argmax(nonroot)]
        root_value = lam[~nonroot]
        if mu != 0 and np.all(root_value == 0) and np.all(lam[nonroot] == mu):
            inverse = nonroot.astype(np.int64)
            counts = np.array([int((~nonroot).sum()), int(nonroot.sum())], dtype=np.int64)
            return np.array([0.0, mu], dtype=np.complex128), inverse, counts
    uniq, inverse, counts = np.unique(lam, return_inverse=True, return_counts=True)
    return uniq, inverse.reshape(-1), counts
