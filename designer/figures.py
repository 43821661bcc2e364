"""The figure plumbing of :mod:`designer.plot`: Agg figures without pyplot, saving them.

Shared by the planar pictures (:mod:`designer.plot`) and the 3-D ones
(:mod:`designer.plot_affine`), so that neither imports the other's internals.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ._checks import as_count
from .errors import InvalidInputError

__all__ = ["FORMATS", "AGENT_COLORS", "subplots", "save", "new_axes", "finish"]

#: File formats :func:`save` writes (from the file name's suffix).
FORMATS = ("png", "svg", "pdf")

AGENT_COLORS = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#17becf",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
)


def subplots(
    nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float] | None = None
) -> tuple[Figure, np.ndarray]:
    """A new Agg-backed figure and its axes (an array of shape ``(nrows, ncols)``).

    Like ``pyplot.subplots`` but without pyplot: the figure is not registered
    anywhere and is freed with its last reference.
    """
    for name, value in (("nrows", nrows), ("ncols", ncols)):
        as_count(name, value)
    if figsize is None:
        figsize = (4.8 * ncols, 4.6 * nrows)
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.asarray(fig.subplots(nrows, ncols, squeeze=False))
    return fig, axes


def save(fig: Figure, path: str | Path, *, dpi: float = 110) -> Path:
    """Write ``fig`` to ``path``; the format comes from the suffix (png, svg or pdf).

    Metadata that changes from run to run (creation date) is left out, so the
    same figure gives the same SVG.
    """
    target = Path(path)
    fmt = target.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise InvalidInputError(
            f"cannot write {target.name!r}: the file name must end in "
            f"{', '.join('.' + f for f in FORMATS)}.",
            path=str(target),
        )
    metadata: dict[str, Any] = {"Date": None} if fmt == "svg" else {}
    if fmt == "pdf":
        metadata = {"CreationDate": None}
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.savefig(target, format=fmt, dpi=dpi, metadata=metadata)
    return target


def new_axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    """``ax`` and its figure, or a new figure of ``figsize`` and its one axes."""
    if ax is not None:
        fig = ax.get_figure()
        assert isinstance(fig, Figure)
        return fig, ax
    fig, axes = subplots(figsize=figsize)
    return fig, axes[0, 0]


def finish(fig: Figure, path: str | Path | None, dpi: float) -> Figure:
    """``fig``, saved to ``path`` first when one is given."""
    if path is not None:
        save(fig, path, dpi=dpi)
    return fig
