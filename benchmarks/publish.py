"""Copy the latest benchmark tables into the README's "Measured" section (``make bench``).

Every ``bench_*.py`` writes its table to ``benchmarks/results/<topic>.md``; this
script rebuilds the section from those files, so that the README quotes exactly
what was measured last.  ``tests/test_readme.py`` checks that the section equals
:func:`render` of the committed results.

    python benchmarks/publish.py          # rewrite README.md
    python benchmarks/publish.py --check  # exit 1 if README.md is stale
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "README.md"
HEADING = "## Measured"

INTRO = """\
`make bench` runs every script in `benchmarks/` and prints its table (also kept in
`benchmarks/results/`, and copied here by `benchmarks/publish.py`). Tests never assert
durations. All numbers below were measured on this project's 2-core machine, which other
work shared, so absolute seconds are noisy; ratios are measured in the same run."""

#: (results file, README heading, README-only text before the results)
SECTIONS: tuple[tuple[str, str, str], ...] = (
    ("assign", "`assign` against a bare LAPACK solve and `place_poles`", ""),
    (
        "small",
        "Small designs: the paper's examples one call at a time",
        "The small designs of `make load`, timed in-process against `place_poles` and one "
        "solve of the same size.",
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
    ("simulate", "Simulation", ""),
    ("optimize", "Convex models", ""),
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
    """The "Measured" section, from its heading to the end of its last table."""
    parts = [HEADING, "", INTRO]
    for topic, title, before in SECTIONS:
        parts += ["", f"### {title}", ""]
        if before:
            parts += [before, ""]
        parts.append(_body(topic))
    return "\n".join(parts) + "\n"


def split(text: str) -> tuple[str, str, str]:
    """README text as (before, the Measured section, after)."""
    start = text.index(f"\n{HEADING}\n") + 1
    end = text.find("\n## ", start + len(HEADING))
    end = len(text) if end < 0 else end + 1
    return text[:start], text[start:end], text[end:]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    text = README.read_text(encoding="utf-8")
    before, section, after = split(text)
    new = render() + ("\n" if after else "")
    if "--check" in args:
        if section != new:
            print("README.md's Measured section is stale: run `python benchmarks/publish.py`")
            return 1
        return 0
    README.write_text(before + new + after, encoding="utf-8")
    print(f"README.md: Measured section rebuilt from {len(SECTIONS)} results files")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
