"""Pictures of d-dimensional affine formations (docs/theory.md §13), for :mod:`designer.plot`.

:func:`formation3d` draws the paths of an :class:`~designer.affine_simulate.AffineTrajectory`
on matplotlib 3-D axes (``mpl_toolkits.mplot3d``) or on a 2-D projection, with the
start and end markers of :func:`designer.plot.trajectories` and the final formation's
links.  Use it as ``designer.plot.formation3d``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .affine import AffineDesign
from .affine_simulate import AffineTrajectory
from .errors import InvalidInputError
from .figures import AGENT_COLORS, finish, new_axes

__all__ = ["formation3d", "PROJECTIONS"]

#: planes of a 2-D projection of a 3-D formation
PROJECTIONS = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}


def _spread_subset(n: int, count: int, first: Sequence[int]) -> np.ndarray:
    """``first`` and evenly spaced agents, at most ``count`` in all (deterministic)."""
    if n <= count:
        return np.arange(n)
    rest = np.linspace(0, n - 1, max(count - len(first), 1)).round().astype(np.int64)
    return np.unique(np.concatenate([np.asarray(first, dtype=np.int64), rest]))


def formation3d(
    traj: Any,
    *,
    design: Any = None,
    projection: str | None = None,
    ax: Axes | None = None,
    max_paths: int = 60,
    max_links: int = 3000,
    legend: bool = True,
    title: str | None = None,
    path: str | Path | None = None,
    figsize: tuple[float, float] = (6.4, 5.2),
    dpi: float = 110,
) -> Figure:
    """Draw a d-dimensional affine formation's paths: 3-D axes, or a 2-D projection.

    Parameters
    ----------
    traj : AffineTrajectory
        From :func:`designer.affine_simulate.simulate_affine`.
    design : AffineDesign, optional
        When given, the final formation is drawn with its links (each follower
        to its anchors, at the predicted limit positions).
    projection : {"xy", "xz", "yz"}, optional
        Draw the projection on that plane (2-D axes) instead of 3-D axes.
        2-D formations are always drawn on 2-D axes.
    ax : matplotlib Axes, optional
        A 3-D axes (``projection="3d"``) or, with ``projection``, a 2-D one.
    max_paths : int
        Paths drawn for at most this many agents (leaders always among them);
        every agent's end point is drawn.
    max_links : int
        Links of the final formation drawn at most.
    legend, title, path, figsize, dpi
        As in :func:`trajectories`.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    ``x`` marks the start, ``○`` the end, ``★`` the leaders' ends; the predicted
    final formation is drawn as grey links (or dots).  O(T · max_paths + N).
    """
    if not isinstance(traj, AffineTrajectory):
        raise InvalidInputError(
            "formation3d needs an AffineTrajectory (designer.affine_simulate.simulate_affine)."
        )
    if design is not None and not isinstance(design, AffineDesign):
        raise InvalidInputError("design must be the AffineDesign the trajectory came from.")
    n, d = traj.formation.shape
    if projection is not None and projection not in PROJECTIONS:
        raise InvalidInputError(
            f"projection must be one of {sorted(PROJECTIONS)}, got {projection!r}."
        )
    if d == 2 and projection not in (None, "xy"):
        raise InvalidInputError("a 2-D formation has only the xy plane.")
    planar = d == 2 or projection is not None
    axes_idx: tuple[int, ...] = PROJECTIONS[projection or "xy"] if planar else (0, 1, 2)
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        FigureCanvasAgg(fig)
        axes = fig.add_subplot(projection=None if planar else "3d")
    else:
        fig, axes = new_axes(ax, figsize)
        if not planar and getattr(axes, "name", "") != "3d":
            raise InvalidInputError("ax must be a 3-D axes (projection='3d'), or give projection.")
    leaders = design.plan.leaders.tolist() if design is not None else []
    if design is not None and n != design.n:
        raise InvalidInputError("design and trajectory have different numbers of agents.")
    X = traj.states[:, :, axes_idx]
    limit = traj.limit[:, axes_idx]

    def draw(points: np.ndarray, *args: Any, **kwargs: Any) -> None:
        axes.plot(*(points[..., k] for k in range(points.shape[-1])), *args, **kwargs)

    # the final formation: links at the predicted limit, or dots
    if design is not None:
        fol = design.plan.followers
        pairs = np.column_stack(
            [np.repeat(fol, design.plan.anchors.shape[1]), design.plan.anchors[fol].ravel()]
        )
        if pairs.shape[0] > max_links:
            pairs = pairs[_spread_subset(pairs.shape[0], max_links, [])]
        segs = np.full((pairs.shape[0] * 3, len(axes_idx)), np.nan)
        segs[0::3] = limit[pairs[:, 0]]
        segs[1::3] = limit[pairs[:, 1]]
        draw(segs, color="0.55", lw=0.6, alpha=0.7, zorder=1)
    shown = _spread_subset(n, max(int(max_paths), 1), leaders)
    for k, i in enumerate(shown.tolist()):
        color = AGENT_COLORS[k % len(AGENT_COLORS)]
        draw(X[:, i], color=color, lw=1.0, alpha=0.85, zorder=2)
        draw(X[:1, i], marker="x", ms=6, mew=1.4, color=color, ls="none", zorder=4)
    small = 3 if n > 200 else 7
    draw(X[-1], marker="o", ms=small, mew=1.0, mfc="white", mec="0.2", ls="none", zorder=5)
    if leaders:
        draw(X[-1, leaders], marker="*", ms=12, color="black", mfc="gold", ls="none", zorder=6)
    names = "xyz"
    axes.set_xlabel(names[axes_idx[0]])
    axes.set_ylabel(names[axes_idx[1]])
    if planar:
        axes.set_aspect("equal", adjustable="datalim")
        axes.grid(True, alpha=0.3)
    else:
        axes3d: Any = axes  # a mpl_toolkits.mplot3d Axes3D
        axes3d.set_zlabel(names[axes_idx[2]])
        lo = np.minimum(X.min(axis=(0, 1)), limit.min(axis=0))
        hi = np.maximum(X.max(axis=(0, 1)), limit.max(axis=0))
        axes3d.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9 * float(np.max(hi - lo)))))
    if title:
        axes.set_title(title)
    if legend:
        handles = [
            Line2D([], [], marker="x", ls="none", color="0.2", mew=1.4),
            Line2D([], [], marker="o", ls="none", mfc="white", mec="0.2"),
        ]
        texts = ["start (x)", "end (○)"]
        if leaders:
            handles.append(Line2D([], [], marker="*", ls="none", color="black", mfc="gold", ms=10))
            texts.append("leaders")
        if design is not None:
            handles.append(Line2D([], [], color="0.55", lw=0.8))
            texts.append("final formation (links)")
        axes.legend(handles, texts, loc="upper left", fontsize=8, frameon=False)
    return finish(fig, path, dpi)
