"""The groups of hierarchical synthesis (Section V; docs/theory.md §8): balanced partitions
and the checks on caller-given groups and their leaders.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import as_count
from .errors import InvalidInputError
from .topologies import ZERO_FORMATION  # |f_i| at or below this fraction of max |f| is zero

__all__ = ["balanced_group_sizes", "balanced_groups"]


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
    agents = np.arange(n, dtype=np.int64)
    ends = np.cumsum(sizes).tolist()
    # np.split's views, without its per-call set-up
    return [agents[lo:hi] for lo, hi in zip([0, *ends[:-1]], ends, strict=True)]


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


def _check_configurations(
    groups: list[np.ndarray],
    f: np.ndarray,
    explicit: bool,
    *,
    zero: np.ndarray | None = None,
    layout: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> None:
    """No group with a zero configuration; no leader where ``f`` is zero (named).

    ``zero`` (:func:`_zero_mask` of ``f``) and ``layout`` (the groups' sizes, their
    concatenation and their leaders) when the caller has them.
    """
    if zero is None:
        zero = _zero_mask(f)
    if layout is None:
        sizes, members = np.array([g.size for g in groups]), np.concatenate(groups)
        leaders = np.array([g[0] for g in groups])
    else:
        sizes, members, leaders = layout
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


def _lead_with_nonzero(
    groups: list[np.ndarray], f: np.ndarray, zero: np.ndarray | None = None
) -> list[np.ndarray]:
    """Automatic groups: the first member with ``f ≠ 0`` becomes the leader (moved to front).

    ``zero``: :func:`_zero_mask` of ``f``, when the caller has it.
    """
    if zero is None:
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
