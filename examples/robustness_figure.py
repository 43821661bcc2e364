"""Link-failure robustness of a 40-agent tree design: the picture in docs/figures/robustness.png.

Every single and double link failure (780 sets) is evaluated with
:func:`designer.robustness.link_failures` on the process pool; the figure shows what each
link's failure alone does to the final shape, and the spread over all the sets.

Run ``python examples/robustness_figure.py [output.png]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import designer
from designer import plot
from designer.robustness import link_failures


def main(out: Path) -> None:
    n = 40
    rng = np.random.default_rng(2)
    angle = 2 * np.pi * np.arange(n) / n
    f = np.exp(1j * angle) * (1 + 0.25 * np.cos(3 * angle))
    # each agent listens to one of the three agents before it (a random spanning tree)
    parent = np.array([-1] + [max(0, i - 1 - int(rng.integers(0, 3))) for i in range(1, n)])
    design = designer.formation((np.zeros(n), np.ones(n)), f, topology="tree", parent=parent)
    study = link_failures(design, k=2, engine=None)
    summary = study.summary()
    print(f"{summary['sets']} failure sets: {summary['counts']}")
    print(f"distance of the new shape: {summary['distance']}")
    plot.robustness(study, f, path=out, title=f"{n}-agent tree: every 1- and 2-link failure")
    print(f"wrote {out}")


if __name__ == "__main__":
    default = Path(__file__).resolve().parents[1] / "docs" / "figures" / "robustness.png"
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else default)
