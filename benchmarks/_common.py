"""Small helpers shared by the benchmark scripts: timing, Markdown tables, machine line."""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable, Sequence
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


def median_time(fn: Callable[[], object], repeats: int = 3, warmup: int = 1) -> float:
    """Median wall time of ``fn()`` over ``repeats`` runs, after ``warmup`` untimed runs."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def machine() -> str:
    import numpy as np
    import scipy

    return (
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
        f"numpy {np.__version__}, scipy {scipy.__version__}"
    )


def table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    def cell(x: object) -> str:
        if isinstance(x, float):
            if x != x:  # nan
                return "—"
            return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"
        return str(x)

    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(cell(x) for x in row) + " |" for row in rows]
    return "\n".join(lines)


def report(topic: str, title: str, body: str, runs: str = "medians of repeated runs") -> None:
    """Print a result and keep a copy in ``benchmarks/results/<topic>.md``.

    ``runs`` says, in the footer, how many runs each time is taken over.
    """
    text = f"### {title}\n\n{body}\n\n_Machine: {machine()}; {runs}._\n"
    print(text)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / f"{topic}.md").write_text(text)
