"""designer.plot: the paper's figures as real PNG/SVG files, read back; no pyplot state touched."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch

from designer import InvalidInputError, assign, formation, plot, simulate
from tests import paper_data as P

ROOT = Path(__file__).resolve().parents[2]


def _examples():
    spec = importlib.util.spec_from_file_location(
        "paper_figures", ROOT / "examples" / "paper_figures.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def figures():
    ex = _examples()
    return {
        "pentagon": ex.pentagon()[0],
        "rigid": ex.rigid()[0],
        "encircling": ex.encircling()[0],
        "example1": ex.example1(),
    }


def _check_png(path: Path) -> None:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert 10_000 < len(data) < 300_000, len(data)
    image = imread(path)
    assert image.ndim == 3 and image.shape[0] > 300 and image.shape[1] > 300
    # a picture, not a blank canvas: many distinct colours
    colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 50


def _check_svg(path: Path) -> None:
    assert path.stat().st_size > 20_000
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg")
    paths = [el for el in root.iter() if el.tag.endswith("path")]
    assert len(paths) > 30


@pytest.mark.parametrize("name", ["pentagon", "rigid", "encircling", "example1"])
def test_every_example_writes_a_valid_svg(figures, name, tmp_path):
    # (the PNGs are checked below, as the example script writes them)
    _check_svg(plot.save(figures[name], tmp_path / f"{name}.svg"))


def test_example_script_writes_the_readme_pictures(tmp_path):
    _examples().main(tmp_path)
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == [
        "example1_graphs.png",
        "pentagon.png",
        "rigid_pentagon.png",
        "target_encircling.png",
    ]
    for p in tmp_path.glob("*.png"):
        _check_png(p)
        assert p.stat().st_size <= 150_000  # modest enough for the README


def test_plotting_never_touches_pyplot():
    code = (
        "import sys, designer\n"
        "assert 'matplotlib' not in sys.modules, 'import designer pulled in matplotlib'\n"
        "import numpy as np\n"
        "from designer import assign, plot, simulate\n"
        "f = np.array([1, 1j, -1, -1j])\n"
        "V = np.column_stack([f, [1, 1, 0, 0], [0, 1, 1, 0], [0, 0, 1, 0]])\n"
        "d = assign(np.zeros((4, 4)), np.eye(4), [0, -1, -2, -3], V)\n"
        "fig = plot.trajectories(simulate(d, [1, 2, 3, 4j], np.linspace(0, 5, 51)))\n"
        "plot.topology(d)\n"
        "import io; fig.savefig(io.BytesIO(), format='png')\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot was imported'\n"
        "print('ok')\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


# ---------------------------------------------------------------------------
# what is drawn


@pytest.fixture(scope="module")
def pentagon_traj():
    design = assign(P.SEC7_A, P.SEC7_B, P.PENTAGON_EIG, P.PENTAGON_V)
    return simulate(design, [1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j], np.linspace(0, 12, 241))


def test_trajectories_draws_paths_markers_and_the_final_outline(pentagon_traj):
    fig = plot.trajectories(pentagon_traj)
    ax = fig.axes[0]
    lines = list(ax.get_lines())
    paths = [
        ln for ln in lines if ln.get_marker() in ("None", None, "") and ln.get_linestyle() == "-"
    ]
    assert len(paths) == 5
    X = pentagon_traj.states
    for i, ln in enumerate(paths):
        np.testing.assert_allclose(ln.get_xdata(), X[:, i].real)
        np.testing.assert_allclose(ln.get_ydata(), X[:, i].imag)
    starts = [ln for ln in lines if ln.get_marker() == "x"]
    ends = [ln for ln in lines if ln.get_marker() == "o"]
    assert len(starts) == 5 and len(ends) == 5
    np.testing.assert_allclose(sorted(ln.get_xdata()[0] for ln in starts), sorted(X[0].real))
    np.testing.assert_allclose(sorted(ln.get_xdata()[0] for ln in ends), sorted(X[-1].real))
    # the outline: the five final positions, closed, going around the pentagon (agents in
    # the order of the angles of f = e^{2πjk/5}: 4, 0, 1, 2, 3 from angle 0)
    (outline,) = [ln for ln in lines if ln.get_linestyle() == "--"]
    ring = outline.get_xdata() + 1j * outline.get_ydata()
    assert ring.size == 6 and ring[0] == ring[-1]
    order = [int(np.argmin(np.abs(X[-1] - z))) for z in ring[:-1]]
    assert sorted(order) == [0, 1, 2, 3, 4]
    k = order.index(4)
    assert order[k:] + order[:k] == [4, 0, 1, 2, 3]
    assert ax.get_aspect() == 1.0
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[:5] == [f"agent {i}" for i in range(5)]
    assert "start (x)" in texts and "end (○)" in texts and "final formation" in texts


def test_trajectories_marks_the_encircled_target():
    fig, traj = _examples().encircling()
    ax = fig.axes[0]
    stars = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
    assert len(stars) == 1
    assert stars[0].get_xdata()[0] == pytest.approx(1.0) and stars[0].get_ydata()[
        0
    ] == pytest.approx(1.0)
    (outline,) = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert outline.get_xdata().size == 6  # the five agents, not the target


def test_trajectories_into_a_given_axes(pentagon_traj):
    fig, axes = plot.subplots(1, 2)
    out = plot.trajectories(pentagon_traj, ax=axes[0, 1], legend=False, outline=False)
    assert out is fig
    assert len(axes[0, 0].get_lines()) == 0 and len(axes[0, 1].get_lines()) == 15
    assert axes[0, 1].get_legend() is None


def test_topology_draws_one_arrow_per_edge_from_source_to_target():
    design = assign(np.zeros((4, 4)), np.eye(4), P.SQUARE_EIG, P.SQUARE_V)
    fig = plot.topology(design, weights=True)
    ax = fig.axes[0]
    arrows = [p for p in ax.patches if isinstance(p, FancyArrowPatch)]
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert len(arrows) == design.graph.edge_count == 6
    assert len(circles) == 4
    # nodes at the formation f = (1, j, −1, −j); the root (agent 3) filled differently
    centres = np.array([c.center[0] + 1j * c.center[1] for c in circles])
    np.testing.assert_allclose(centres, P.SQUARE_F, atol=1e-12)
    assert circles[3].get_facecolor() != circles[0].get_facecolor()
    # each arrow runs from its source's circle to its target's (posA/posB are the centres)
    drawn = set()
    for arrow in arrows:
        a, b = arrow._posA_posB  # the endpoints matplotlib was given (centres of the nodes)
        s = int(np.argmin(np.abs(centres - (a[0] + 1j * a[1]))))
        t = int(np.argmin(np.abs(centres - (b[0] + 1j * b[1]))))
        drawn.add((s, t))
    assert drawn == set(design.graph.edges)
    labels = {t.get_text() for t in ax.texts}
    assert {"0", "1", "2", "3", "1j", "-2-1j"} <= labels  # nodes and the weights M[0,3], M[1,3]


def test_topology_of_consensus_falls_back_to_a_circle():
    # f = 1 puts every agent on the same point: the nodes go on a circle instead
    design = assign(np.zeros((4, 4)), np.eye(4), P.CONSENSUS_EIG, P.CONSENSUS_V)
    fig = plot.topology(design)
    circles = [p for p in fig.axes[0].patches if isinstance(p, Circle)]
    centres = np.array([c.center[0] + 1j * c.center[1] for c in circles])
    gaps = np.abs(centres[:, None] - centres[None, :])[~np.eye(4, dtype=bool)]
    assert gaps.min() > 0.5
    arrows = [p for p in fig.axes[0].patches if isinstance(p, FancyArrowPatch)]
    assert len(arrows) == design.graph.edge_count


def test_topology_communication_edges_and_explicit_positions():
    design = assign(P.COUPLED_A, np.eye(4), P.SQUARE_EIG, P.SQUARE_V)
    pos = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    fig = plot.topology(design.graph, pos, edges="communication")
    arrows = [p for p in fig.axes[0].patches if isinstance(p, FancyArrowPatch)]
    assert len(arrows) == len(design.graph.communication_edges) == 8
    circles = [p for p in fig.axes[0].patches if isinstance(p, Circle)]
    np.testing.assert_allclose([c.center for c in circles], pos)


# ---------------------------------------------------------------------------
# errors


def test_save_needs_a_known_suffix(pentagon_traj, tmp_path):
    fig = plot.trajectories(pentagon_traj)
    with pytest.raises(InvalidInputError, match=r"cannot write 'x.jpg': the file name must end in"):
        plot.save(fig, tmp_path / "x.jpg")
    assert plot.save(fig, tmp_path / "x.pdf").read_bytes()[:4] == b"%PDF"


def test_trajectories_input_errors(pentagon_traj):
    with pytest.raises(InvalidInputError, match="needs a designer.Trajectory"):
        plot.trajectories([])
    with pytest.raises(InvalidInputError, match="labels must name each of the 5 agents, got 2"):
        plot.trajectories(pentagon_traj, labels=["a", "b"])
    with pytest.raises(InvalidInputError, match="names must name each of the 1 trajectories"):
        plot.trajectories(pentagon_traj, names=["x", "y"])
    other = simulate(
        assign(np.zeros((4, 4)), np.eye(4), P.SQUARE_EIG, P.SQUARE_V), np.ones(4), [0.0, 1.0]
    )
    with pytest.raises(InvalidInputError, match="same number of agents, got \\[4, 5\\]"):
        plot.trajectories([pentagon_traj, other])


def test_topology_input_errors():
    design = assign(np.zeros((4, 4)), np.eye(4), P.SQUARE_EIG, P.SQUARE_V)
    with pytest.raises(InvalidInputError, match="topology needs a designer.Graph"):
        plot.topology(np.eye(4))
    with pytest.raises(InvalidInputError, match="positions must be 4 finite points"):
        plot.topology(design, np.zeros(3))
    with pytest.raises(InvalidInputError, match="edges must be 'closed_loop' or 'communication'"):
        plot.topology(design, edges="gain")
    with pytest.raises(InvalidInputError, match="labels must name each of the 4 nodes"):
        plot.topology(design, labels=["a"])


def test_legend_proxy_lines_are_not_data(pentagon_traj):
    # the legend's marker explanations are proxies, not extra artists on the axes
    fig = plot.trajectories(pentagon_traj)
    on_axes = fig.axes[0].get_lines()
    assert all(isinstance(ln, Line2D) for ln in on_axes)
    assert len(on_axes) == 5 * 3 + 1  # path, start, end per agent, and the outline


def test_plot_messages_name_the_real_problem():
    """review F8: a NaN position was reported as a wrong shape; subplots(0, 1) leaked
    matplotlib's ValueError."""
    d = formation(np.zeros(3), np.ones(3), np.array([1.0, 2, 3]), topology="star")
    with pytest.raises(InvalidInputError, match=r"positions must be finite \(entry 1 is nan\)"):
        plot.topology(d, positions=[1, np.nan, 2])
    with pytest.raises(InvalidInputError, match=r"positions must be finite \(entry 2 is"):
        plot.topology(d, positions=[[0, 0], [1, 0], [np.inf, 1]])
    with pytest.raises(InvalidInputError, match="positions must be numbers"):
        plot.topology(d, positions=["a", "b", "c"])
    for rows, cols, name in ((0, 1, "nrows"), (1, -2, "ncols"), (1.5, 1, "nrows")):
        with pytest.raises(InvalidInputError, match=f"{name} must be a positive integer"):
            plot.subplots(rows, cols)
    fig, axes = plot.subplots(2, 3)
    assert axes.shape == (2, 3)
