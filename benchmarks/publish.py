"""Copy the latest benchmark tables into ``docs/benchmarks.md`` and the README's headline table.

Every ``bench_*.py`` writes its table to ``benchmarks/results/<topic>.md``; this
script rebuilds ``docs/benchmarks.md`` from those files, and the README's one
headline table (the paper's Table beside this project, between the
``<!-- headline: hierarchical -->`` markers) from ``hierarchical.md``, so that both
quote exactly what was measured last.  ``tests/test_readme.py`` checks that the
committed page and table equal :func:`render` and :func:`headline`.

    python benchmarks/publish.py          # rewrite docs/benchmarks.md and the README table
    python benchmarks/publish.py --check  # exit 1 if either is stale
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "README.md"
PAGE = ROOT / "docs" / "benchmarks.md"
HEADING = "# Benchmarks"
#: the README's headline table: between these markers
HEADLINE = re.compile(r"(<!-- headline: hierarchical -->\n)(.*?)(<!-- /headline -->)", re.S)
#: topic pages that carry a results file between ``<!-- bench: topic -->`` markers
TOPIC_PAGES = {
    "convex_scale": ROOT / "docs" / "convex.md",
    "service": ROOT / "docs" / "reliability.md",
}
BENCH_BLOCK = r"(<!-- bench: {topic} -->\n)(.*?)(<!-- /bench -->)"
#: (column of the first table of hierarchical.md, the README's name for it)
HEADLINE_COLUMNS = (
    ("agents", "agents"),
    ("paper: centralized (s)", "paper: centralized (s)"),
    ("paper: hierarchical (s)", "paper: hierarchical (s)"),
    ("(b) `assign` (s)", "`assign`, centralized (s)"),
    ("(d) hierarchical, star groups (s)", "hierarchical, star groups (s)"),
)

INTRO = """\
`make bench` runs every script in `benchmarks/` and prints its table (also kept in
`benchmarks/results/`, and copied here by `benchmarks/publish.py`, which also copies the
hierarchical table's first columns into the README). Tests never assert
durations. All numbers below were measured on this project's 2-core machine, which other
work shared, so absolute seconds are noisy; ratios are measured in the same run."""

#: (results file, heading on the page, text before the results)
SECTIONS: tuple[tuple[str, str, str], ...] = (
    (
        "assign",
        "`assign` against a bare LAPACK solve and `place_poles`",
        "Diagonal A and B (every agent with its own input) and generic complex eigenvectors; "
        "the baselines are one `numpy.linalg.solve` and one `scipy.linalg.solve` of the same "
        "size, timed alternately with `assign` in the same run. Target (issue 18): at most 1.5 "
        "at n = 1000. The table is a run with nothing else on the machine (its load average "
        "is below it); a run on a machine shared with other test suites (load average 4–5) "
        "gave n = 1000 at 1.18 (1.35 against scipy) — there the solves' BLAS threads wait for "
        "a core, which inflates the small baselines most. `numpy.linalg.solve` and scipy's "
        "bundle their own OpenBLAS: `assign` factors and multiplies on scipy's only (a second "
        "thread pool spinning beside the LU cost more than the products). The code before "
        "and after issue 18's change alternated in one process at n = 1000 (7 rounds each, "
        "three runs, load average 6): 1.39–1.77 before, 1.06–1.58 after; with one BLAS "
        "thread (load average 5): n = 1000 1.24 → 1.14, n = 500 2.0 → 2.1 (the residual is "
        "an exact n³ product up to n = 512), n = 100 3.9 → 3.8.",
    ),
    (
        "small",
        "Small designs: the paper's examples one call at a time",
        "The small designs of `make load`, timed in-process against `place_poles` and one "
        "solve of the same size.",
    ),
    (
        "small_paths",
        "The n ≤ 16 paths against `place_poles`",
        "`benchmarks/bench_small_paths.py`: every n ≤ 16 design path — `formation` (star, "
        "cycle, line, tree, custom), `rigid_formation`, `circular_motion`, `hierarchical` and "
        "`assign` — at n = 5, 8 and 16, each timed alternately with `scipy.signal.place_poles` "
        "on the same system in the same run (issue 18's target: at most 2×).  Star, line, tree "
        "and cycle of up to 32 diagonal agents, and the two-leader designs, are computed on "
        "O(n) vectors (`designer/small_closed_forms.py`): the general path's numbers and "
        "checks without sparse set-up; a design that is not clean (no convergence, a note) "
        "goes to the general path.  Hierarchical designs of up to 32 agents assemble and "
        "verify on dense arrays (the same numbers).  `custom` of up to 32 diagonal agents "
        "with simple eigenvalues is computed in one pass (`designer/small_custom.py`): "
        "`assign`'s gain, closed loop, rounding bound and residual, then the eigenvalue-shift "
        "bound from the residual's own `M V − V J`, the left eigenvector and `M f`, with one "
        "LU of `V` — the general path's numbers, array for array (hypothesis tests); a design "
        "that needs the compensated closed loop, has Jordan blocks or any note goes to the "
        "general path.",
    ),
    (
        "hierarchical",
        "Hierarchical synthesis beside the paper's Table",
        "`make bench` (`benchmarks/bench_hierarchical.py`) measures, on random heterogeneous "
        "agents, (a) the paper's own centralized procedure (a kernel of `[λI − A, B]` per "
        "eigenvalue, O(n⁴)), (b) `assign` on the same centralized problem, (c) hierarchical "
        "with dense group designs and (d) hierarchical with closed-form star groups, beside "
        "the paper's published seconds (Matlab R2014b, i7-4510U laptop):",
    ),
    (
        "team",
        "Teams of double integrators",
        "`benchmarks/bench_team.py`: Problem 1 for 10⁴–10⁶ double integrators designed and "
        "verified by `team_formation` (docs/teams.md), beside the scalar `formation` star of the "
        "same run:",
    ),
    ("simulate", "Simulation", ""),
    ("affine", "Affine formations in 3-D", ""),
    ("optimize", "Convex models", ""),
    (
        "lyapunov",
        "Diagonal Lyapunov beside scaled Gershgorin",
        "`benchmarks/bench_lyapunov.py`: `design_topology` with the certificates "
        "`lyapunov_diagonal` and `sparse_gershgorin` on the same random geometric teams "
        "(docs/theory.md §5).",
    ),
    (
        "eigenvalues",
        "Choosing eigenvalues at scale",
        "`benchmarks/bench_eigenvalues.py`: `choose_eigenvalues` with 3n requested zeros "
        "(docs/theory.md §6), beside one LAPACK solve of the same size measured in the same run.",
    ),
    (
        "convex_scale",
        "Convex design at scale",
        "`benchmarks/bench_convex_scale.py`: the sparse certificate on random geometric "
        "graphs from 100 to 10⁵ agents (docs/convex.md):",
    ),
    ("peers", "Against peers: one LAPACK solve, the paper, `place_poles`, `control.place`", ""),
    ("wire", "The service's boolean check of numeric lists", ""),
)


def _body(topic: str) -> str:
    """A results file without its own heading line."""
    lines = (RESULTS / f"{topic}.md").read_text(encoding="utf-8").strip().splitlines()
    if lines and lines[0].startswith("#"):
        lines = lines[1:]
    return "\n".join(lines).strip()


def render() -> str:
    """``docs/benchmarks.md``, from its heading to the end of its last table."""
    parts = [HEADING, "", INTRO]
    for topic, title, before in SECTIONS:
        parts += ["", f"## {title}", ""]
        if before:
            parts += [before, ""]
        parts.append(_body(topic))
    return "\n".join(parts) + "\n"


def topic_page(topic: str, text: str) -> str:
    """``text`` (a topic page) with its ``<!-- bench: topic -->`` block set to the results."""
    pattern = re.compile(BENCH_BLOCK.format(topic=topic), re.S)
    if pattern.search(text) is None:
        raise ValueError(f"no <!-- bench: {topic} --> block")
    return pattern.sub(lambda m: m.group(1) + _body(topic) + "\n" + m.group(3), text)


def _fresh(topic: str, path: Path) -> bool:
    text = path.read_text(encoding="utf-8")
    return text == topic_page(topic, text)


def _cells(row: str) -> list[str]:
    return [cell.strip() for cell in row.strip().strip("|").split("|")]


def headline() -> str:
    """The README's headline table: chosen columns of the first table of ``hierarchical.md``."""
    lines = (RESULTS / "hierarchical.md").read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    table = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        table.append(_cells(line))
    header, rows = table[0], table[2:]
    at = [header.index(column) for column, _ in HEADLINE_COLUMNS]
    out = ["| " + " | ".join(name for _, name in HEADLINE_COLUMNS) + " |"]
    out.append("|" + "---|" * len(at))
    out += ["| " + " | ".join(row[i] for i in at) + " |" for row in rows]
    return "\n".join(out) + "\n"


def readme_headline(text: str) -> str:
    """The headline table as the README has it (between the markers)."""
    match = HEADLINE.search(text)
    if match is None:
        raise ValueError("README.md has no <!-- headline: hierarchical --> table")
    return match.group(2)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    page = render()
    readme = README.read_text(encoding="utf-8")
    table = headline()
    if "--check" in args:
        stale = [
            name
            for name, fresh in (
                ("docs/benchmarks.md", PAGE.read_text(encoding="utf-8") == page),
                ("README.md's headline table", readme_headline(readme) == table),
                *((str(path.relative_to(ROOT)), _fresh(topic, path))
                  for topic, path in TOPIC_PAGES.items()),
            )  # fmt: skip
            if not fresh
        ]
        if stale:
            print(f"{', '.join(stale)} stale: run `python benchmarks/publish.py`")
            return 1
        return 0
    PAGE.write_text(page, encoding="utf-8")
    for topic, path in TOPIC_PAGES.items():
        path.write_text(topic_page(topic, path.read_text(encoding="utf-8")), encoding="utf-8")
    readme = HEADLINE.sub(lambda m: m.group(1) + table + m.group(3), readme)
    README.write_text(readme, encoding="utf-8")
    print(f"docs/benchmarks.md rebuilt from {len(SECTIONS)} results files; README table updated")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
