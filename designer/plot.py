"""Pictures of trajectories and communication graphs (matplotlib, Agg, no display).

:func:`trajectories` draws what the paper's Fig. 2–4 show — each agent's path
in the complex plane, ``x`` at the start, ``○`` at the end and the final
formation's outline — and :func:`topology` draws a communication graph with
arrows from source to target (the paper's Fig. 1, Example 1).

Figures are :class:`matplotlib.figure.Figure` objects on an Agg canvas created
without :mod:`matplotlib.pyplot`: nothing here selects a backend for, opens a
window in, or registers a figure with a user's pyplot session.  Pass ``ax=``
to draw into an axes of your own figure instead.  ``import designer`` does not
import this module (nor matplotlib); use ``from designer import plot``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch

from .assign import Assignment
from .design import FormationDesign
from .errors import InvalidInputError
from .figures import AGENT_COLORS, FORMATS, finish, new_axes, save, subplots
from .graph import Graph
from .robustness import STATUSES, LinkFailureStudy
from .simulate import Trajectory

__all__ = [
    "trajectories",
    "topology",
    "robustness",
    "formation3d",
    "subplots",
    "save",
    "FORMATS",
    "PROJECTIONS",
]


def _outline_order(
    points: np.ndarray, formation: np.ndarray | None, exclude: set[int]
) -> list[int]:
    """Agents of the final formation's outline, in order of angle around its centre.

    The order comes from ``f`` when known (so that the outline is the designed
    shape even before convergence); agents at the formation's centre (the
    encircled target, ``fᵢ`` at the centroid) are left out.
    """
    n = points.size
    ref = formation if formation is not None and formation.size == n else points
    keep = [i for i in range(n) if i not in exclude]
    if len(keep) < 3:
        return keep
    sub = ref[keep]
    centre = sub.mean()
    radius = np.abs(sub - centre)
    on_rim = radius > 1e-9 * max(float(radius.max()), 1e-300)
    kept = [k for k, r in zip(keep, on_rim, strict=True) if r]
    angles = np.angle(ref[kept] - centre)
    return [kept[i] for i in np.argsort(angles, kind="stable")]


def trajectories(
    traj: Trajectory | Sequence[Trajectory],
    *,
    ax: Axes | None = None,
    labels: Sequence[str] | None = None,
    names: Sequence[str] | None = None,
    outline: bool = True,
    legend: bool = True,
    title: str | None = None,
    path: str | Path | None = None,
    figsize: tuple[float, float] = (6.4, 4.8),
    dpi: float = 110,
) -> Figure:
    """Draw agents' paths in the complex plane, as the paper's Fig. 2–4.

    Parameters
    ----------
    traj : Trajectory or sequence of Trajectory
        One trajectory, or several drawn on the same axes (the paper's Fig. 3
        overlays the rigid pentagon for d = 5, 10, 15).
    ax : matplotlib Axes, optional
        Draw into this axes; by default a new Agg figure is made.
    labels : sequence of str, optional
        One legend label per agent (default ``agent 0``, ``agent 1``, … —
        0-based like the rest of the library).
    names : sequence of str, optional
        One name per trajectory, written next to its final outline
        (e.g. ``"d = 5"``).
    outline : bool
        Draw the final formation's outline (dashed), agents ordered by the
        angle of ``fᵢ`` around the centre of ``f``.
    legend : bool
        Show the agents and the marker meanings (``x`` start, ``○`` end).
    title : str, optional
    path : str or Path, optional
        Also write the figure there (``.png``, ``.svg`` or ``.pdf``).
    figsize : (float, float)
        Size in inches of a new figure.
    dpi : float
        Resolution of a PNG.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The axes have equal aspect so that formations keep their shape.  An
    encircled target (``metrics["target_index"]``) is marked and left out of
    the outline.  O(T n) to draw.
    """
    trajs = [traj] if isinstance(traj, Trajectory) else list(traj)
    if not trajs or not all(isinstance(t, Trajectory) for t in trajs):
        raise InvalidInputError(
            "trajectories needs a designer.Trajectory or a non-empty list of them "
            "(from designer.simulate)."
        )
    n = trajs[0].n
    if any(t.n != n for t in trajs):
        raise InvalidInputError(
            "all trajectories drawn together must have the same number of agents, got "
            f"{sorted({t.n for t in trajs})}."
        )
    if labels is not None and len(labels) != n:
        raise InvalidInputError(f"labels must name each of the {n} agents, got {len(labels)}.")
    if names is not None and len(names) != len(trajs):
        raise InvalidInputError(
            f"names must name each of the {len(trajs)} trajectories, got {len(names)}."
        )
    agent_labels = list(labels) if labels is not None else [f"agent {i}" for i in range(n)]
    fig, axes = new_axes(ax, figsize)
    colors = [AGENT_COLORS[i % len(AGENT_COLORS)] for i in range(n)]
    for k, tr in enumerate(trajs):
        X = np.vstack([tr.initial_state[None, :], tr.states]) if tr.times[0] > 0 else tr.states
        target = tr.metrics.get("target_index")
        for i in range(n):
            axes.plot(
                X[:, i].real,
                X[:, i].imag,
                color=colors[i],
                lw=1.1,
                alpha=0.9,
                label=agent_labels[i] if k == 0 else None,
                zorder=2,
            )
            axes.plot(
                X[0, i].real,
                X[0, i].imag,
                marker="x",
                ms=7,
                mew=1.6,
                color=colors[i],
                ls="none",
                zorder=4,
            )
            axes.plot(
                X[-1, i].real,
                X[-1, i].imag,
                marker="o",
                ms=8,
                mew=1.6,
                mfc="white",
                mec=colors[i],
                ls="none",
                zorder=5,
            )
        final = X[-1]
        if outline:
            exclude = {int(target)} if target is not None else set()
            order = _outline_order(final, tr.formation, exclude)
            if len(order) >= 2:
                ring = final[order + [order[0]]] if len(order) >= 3 else final[order]
                axes.plot(ring.real, ring.imag, ls="--", lw=1.0, color="0.25", zorder=3)
            if names is not None and order:
                top = max(order, key=lambda i: final[i].imag)
                axes.annotate(
                    names[k],
                    (final[top].real, final[top].imag),
                    textcoords="offset points",
                    xytext=(0, 9),
                    ha="center",
                    fontsize=9,
                    color="0.15",
                )
        if target is not None:
            t_i = int(target)
            axes.plot(
                final[t_i].real,
                final[t_i].imag,
                marker="*",
                ms=13,
                color="black",
                mfc="gold",
                ls="none",
                zorder=6,
                label="target" if k == 0 else None,
            )
    # room above the outlines for their names
    axes.margins(x=0.06, y=0.12 if names is not None else 0.06)
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("Re x")
    axes.set_ylabel("Im x")
    axes.grid(True, alpha=0.3)
    if title:
        axes.set_title(title)
    if legend:
        handles, texts = axes.get_legend_handles_labels()
        handles += [
            Line2D([], [], marker="x", ls="none", color="0.2", mew=1.6, label="start"),
            Line2D([], [], marker="o", ls="none", mfc="white", mec="0.2", mew=1.6, label="end"),
        ]
        texts += ["start (x)", "end (○)"]
        if outline:
            handles.append(Line2D([], [], ls="--", color="0.25"))
            texts.append("final formation")
        axes.legend(
            handles,
            texts,
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
            fontsize=8,
            frameon=False,
            borderaxespad=0.0,
        )
    return finish(fig, path, dpi)


def _graph_and_positions(graph: Any, positions: Any) -> tuple[Graph, np.ndarray | None]:
    default: np.ndarray | None = None
    if isinstance(graph, FormationDesign):
        default = np.asarray(graph.formation, complex)
        graph = graph.graph
    elif isinstance(graph, Assignment):
        zero = np.flatnonzero(np.abs(graph.eigenvalues) <= 1e-12)
        if zero.size == 1:
            default = np.asarray(graph.eigenvectors[:, zero[0]], complex)
        graph = graph.graph
    if not isinstance(graph, Graph):
        raise InvalidInputError(
            "topology needs a designer.Graph, an Assignment or a FormationDesign, got "
            f"{type(graph).__name__}."
        )
    if positions is None:
        return graph, default
    try:
        pos = np.asarray(positions)
    except (TypeError, ValueError) as err:  # ragged lists
        raise InvalidInputError(
            f"positions must be {graph.n} finite points (complex, or an n×2 array of x, y): {err}"
        ) from err
    if pos.dtype.kind not in "biufc":
        raise InvalidInputError(
            f"positions must be numbers (complex, or an n×2 array of x, y), got dtype {pos.dtype}."
        )
    if pos.ndim == 2 and pos.shape == (graph.n, 2) and not np.iscomplexobj(pos):
        pos = pos[:, 0] + 1j * pos[:, 1]
    if pos.shape != (graph.n,):
        raise InvalidInputError(
            f"positions must be {graph.n} finite points (complex, or an n×2 array of x, y), "
            f"got shape {np.shape(positions)}."
        )
    bad = np.flatnonzero(~np.isfinite(pos))
    if bad.size:
        raise InvalidInputError(
            f"positions must be finite (entry {int(bad[0])} is {pos[bad[0]]}); give every "
            "agent a finite position.",
            nodes=bad.tolist(),
        )
    return graph, pos.astype(complex)


def topology(
    graph: Graph | Assignment | FormationDesign,
    positions: Any = None,
    *,
    ax: Axes | None = None,
    labels: Sequence[str] | None = None,
    title: str | None = None,
    edges: str = "closed_loop",
    weights: bool = False,
    path: str | Path | None = None,
    figsize: tuple[float, float] = (4.6, 4.6),
    dpi: float = 110,
) -> Figure:
    """Draw a communication graph with arrows from source to target.

    Parameters
    ----------
    graph : Graph, Assignment or FormationDesign
        The graph (a design's ``graph``).  Edge ``j → i``: agent ``i`` uses
        agent ``j``'s state (``M[i, j] ≠ 0``, docs/theory.md §1).
    positions : (n,) complex or (n, 2) array_like, optional
        Where to draw the agents.  Default: the formation ``f`` of a design
        (the zero-eigenvalue eigenvector of an assignment); agents on a circle
        when there is none or when ``f`` puts agents on top of each other
        (consensus, ``f = 1``).
    ax : matplotlib Axes, optional
    labels : sequence of str, optional
        Node labels (default the 0-based indices).
    title : str, optional
    edges : {"closed_loop", "communication"}
        The closed loop's edges, or the gain's own pattern (what each input
        reads; differs when ``A`` is not diagonal).
    weights : bool
        Write each edge's weight ``M[i, j]`` next to it (small graphs).
    path : str or Path, optional
        Also write the figure there (``.png``, ``.svg`` or ``.pdf``).
    figsize : (float, float)
    dpi : float

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Roots (nodes that reach every node) are filled orange.  A pair of opposite
    edges is drawn as two arcs.  O(n + |E|) artists: meant for small graphs.
    """
    g, pos = _graph_and_positions(graph, positions)
    if edges not in ("closed_loop", "communication"):
        raise InvalidInputError(f"edges must be 'closed_loop' or 'communication', got {edges!r}.")
    n = g.n
    if labels is not None and len(labels) != n:
        raise InvalidInputError(f"labels must name each of the {n} nodes, got {len(labels)}.")
    node_labels = list(labels) if labels is not None else [str(i) for i in range(n)]
    if pos is None or _degenerate(pos):
        # top first, counter-clockwise
        pos = 1j * np.exp(2j * np.pi * np.arange(n) / max(n, 1))
    span = float(np.ptp(pos.real)) if n > 1 else 1.0
    span = max(span, float(np.ptp(pos.imag)) if n > 1 else 1.0, 1e-12)
    spacing = _min_spacing(pos) if n > 1 else span
    radius = min(0.09 * span, 0.3 * spacing)
    if edges == "closed_loop":
        pairs = g.edges
        weight_of = dict(zip(pairs, g.weights.tolist(), strict=True))
    else:
        pairs = g.communication_edges
        weight_of = {}
    pair_set = set(pairs)
    fig, axes = new_axes(ax, figsize)
    roots = set(g.roots)
    circles = []
    for i in range(n):
        c = Circle(
            (pos[i].real, pos[i].imag),
            radius,
            facecolor="#ffb74d" if i in roots else "#e3f2fd",
            edgecolor="0.2",
            lw=1.2,
            zorder=3,
        )
        axes.add_patch(c)
        circles.append(c)
        axes.text(
            pos[i].real,
            pos[i].imag,
            node_labels[i],
            ha="center",
            va="center",
            fontsize=10,
            zorder=4,
        )
    for source, target in pairs:
        if source == target:
            continue
        bend = 0.2 if (target, source) in pair_set else 0.0
        arrow = FancyArrowPatch(
            (pos[source].real, pos[source].imag),
            (pos[target].real, pos[target].imag),
            patchA=circles[source],
            patchB=circles[target],
            arrowstyle="-|>",
            mutation_scale=13,
            lw=1.1,
            color="0.25",
            connectionstyle=f"arc3,rad={bend}",
            zorder=2,
        )
        axes.add_patch(arrow)
        if weights and (source, target) in weight_of:
            spot = _label_spot(pos[source], pos[target], bend, 0.05 * span)
            axes.text(
                spot.real,
                spot.imag,
                _format_weight(complex(weight_of[(source, target)])),
                fontsize=7,
                ha="center",
                va="center",
                color="0.1",
                zorder=5,
                bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85},
            )
    pad = 2.2 * radius
    axes.set_xlim(float(pos.real.min()) - pad, float(pos.real.max()) + pad)
    axes.set_ylim(float(pos.imag.min()) - pad, float(pos.imag.max()) + pad)
    axes.set_aspect("equal")
    axes.set_axis_off()
    if title:
        axes.set_title(title)
    if roots:
        axes.legend(
            [Line2D([], [], marker="o", ls="none", mfc="#ffb74d", mec="0.2", ms=10)],
            ["root" if len(roots) == 1 else "roots"],
            loc="lower right",
            fontsize=8,
            frameon=False,
        )
    return finish(fig, path, dpi)


def _label_spot(start: complex, end: complex, bend: float, offset: float) -> complex:
    """Where to write an edge's weight: on an arc at its middle, beside a straight edge.

    matplotlib's ``arc3`` puts the Bézier control point at ``mid − j·rad·(end − start)``;
    a straight edge gets its label 42 % of the way from the source (so that two
    crossing edges do not write on the same spot) and ``offset`` to its left.
    """
    delta = end - start
    if bend:
        control = (start + end) / 2 - 1j * bend * delta
        return (start + 2 * control + end) / 4
    return start + 0.42 * delta + offset * 1j * delta / max(abs(delta), 1e-300)


def _min_spacing(pos: np.ndarray) -> float:
    d = np.abs(pos[:, None] - pos[None, :])
    d[np.diag_indices(pos.size)] = np.inf
    return float(d.min())


def _degenerate(pos: np.ndarray) -> bool:
    """True when two agents would be drawn on top of each other."""
    if pos.size < 2:
        return False
    scale = max(float(np.abs(pos - pos.mean()).max()), 1e-300)
    return _min_spacing(pos) <= 0.05 * scale or float(np.abs(pos - pos.mean()).max()) == 0.0


def _format_weight(w: complex) -> str:
    re, im = round(w.real, 2), round(w.imag, 2)
    if im == 0:
        return f"{re:g}"
    if re == 0:
        return f"{im:g}j"
    return f"{re:g}{im:+g}j"


def robustness(
    study: LinkFailureStudy,
    formation: Any,
    *,
    path: str | Path | None = None,
    dpi: float = 110,
    title: str | None = None,
) -> Figure:
    """Two panels of a link-failure study (:func:`designer.robustness.link_failures`).

    Left: the formation ``f`` in the plane with each link coloured by what its failure
    alone does — the new limit's distance from ``f``, red where the team no longer
    converges (links whose single failure was not studied are grey).  Right: the
    distribution of the distance over the converging failure sets, by number of failed
    links, with how many sets of each size did not converge.
    """
    from matplotlib import colormaps
    from matplotlib.colors import Normalize

    f = np.asarray(formation, dtype=complex).reshape(-1)
    if f.size != study.n:
        raise InvalidInputError(f"formation has {f.size} points for a study of {study.n} agents")
    fig, axes = subplots(1, 2, figsize=(10.5, 4.6))
    ax, hist = axes[0, 0], axes[0, 1]
    sizes = study.sizes
    converging = study.status == STATUSES.index("converges")
    finite = study.distance[converging]
    top = float(finite.max()) if finite.size else 1.0
    norm = Normalize(0.0, max(top, 1e-12))
    cmap = colormaps["viridis"]
    single = {int(study.sets[i, 0]): i for i in np.flatnonzero(sizes == 1)}
    for e, (s, t) in enumerate(study.links.tolist()):
        i = single.get(e)
        if i is None:
            color, width = "#bbbbbb", 0.6
        elif converging[i]:
            color, width = cmap(norm(study.distance[i])), 1.4
        else:
            color, width = "#d62728", 2.0
        ax.annotate(
            "",
            xy=(f[t].real, f[t].imag),
            xytext=(f[s].real, f[s].imag),
            arrowprops={
                "arrowstyle": "-|>",
                "color": color,
                "lw": width,
                "shrinkA": 3,
                "shrinkB": 3,
                "mutation_scale": 7,
            },
        )
    ax.scatter(f.real, f.imag, s=12, color="black", zorder=3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("single link failures: distance of the new shape")
    fig.colorbar(
        _scalar_mappable(norm, cmap), ax=ax, shrink=0.8, label="distance from f (sin angle)"
    )
    bins = np.linspace(0.0, max(top, 1e-12), 31)
    for size in np.unique(sizes):
        mine = sizes == size
        lost = int(np.count_nonzero(mine & ~converging))
        hist.hist(
            study.distance[mine & converging],
            bins=bins,
            alpha=0.6,
            label=f"{size} failed: {int(mine.sum())} sets, {lost} do not converge",
        )
    hist.set_xlabel("distance of the new limit from f")
    hist.set_ylabel("failure sets")
    hist.legend(fontsize=8)
    hist.set_title(title or f"{study.n} agents, {study.links.shape[0]} links")
    return finish(fig, path, dpi)


def _scalar_mappable(norm: Any, cmap: Any) -> Any:
    from matplotlib.cm import ScalarMappable

    mappable = ScalarMappable(norm=norm, cmap=cmap)
    mappable.set_array([])
    return mappable


# d-dimensional affine formations (designer/plot_affine.py, docs/theory.md §13)
from .plot_affine import PROJECTIONS, formation3d  # noqa: E402
