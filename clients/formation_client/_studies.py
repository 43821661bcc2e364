"""``POST /v1/studies/…``: studies of a design — request builders.

Each builder has the signature and docstring of the client method of the same name
(``DesignerClient`` and ``AsyncDesignerClient`` make it, as for every builder listed in
:mod:`formation_client._table`; the body helpers are :mod:`formation_client._endpoints`').
"""

from __future__ import annotations

from typing import Any

from . import types as t
from ._endpoints import Call, Options, _put, design_field

__all__ = ["link_failures", "summary_lines"]


def link_failures(
    opts: Options,
    design: Any,
    *,
    k: int | None = None,
    sample: int | None = None,
    seed: int | None = None,
    worst: int | None = None,
) -> Call[t.LinkFailureStudy]:
    """``POST /v1/studies/link-failures``: does the team still converge when up to ``k``
    links fail, to which shape, with what margin (docs/theory.md §3)?

    ``design`` is the request that makes a Problem 1 design — ``(endpoint, body)``,
    ``{"endpoint", "body"}`` or an :class:`~formation_client.Example` — or the id of a
    kept design (a ``str``).  ``sample`` studies that many random failure sets instead of
    all of them; ``worst`` is how many of the worst sets the answer lists.  Large studies
    belong in a job: ``client.submit("link_failures", design, k=2).wait(progress=True)``.
    """
    body: dict[str, Any] = design_field(design, opts)
    _put(body, "k", k)
    _put(body, "sample", sample)
    _put(body, "seed", seed)
    _put(body, "worst", worst)
    return Call("POST", "/v1/studies/link-failures", body, t.LinkFailureStudy.from_wire)


def summary_lines(study: t.LinkFailureStudy, worst: int = 3) -> list[str]:
    """A few lines on a link-failure study (the command line's summary)."""
    summary = study.summary
    counts = ", ".join(f"{k} {v}" for k, v in summary["counts"].items() if v)
    lines = [
        f"{study.agents} agents, {study.links} links; {study.sets} failure sets"
        + (f" (a sample of {study.total_sets})" if study.sampled else ""),
        f"outcomes: {counts}; converging fraction {summary['converging_fraction']:.3f}",
    ]
    distance, margin = summary.get("distance"), summary.get("margin")
    if distance and margin:
        lines.append(
            f"converging sets: distance from f max {distance['max']:.3g}, median "
            f"{distance['median']:.3g}; margin min {margin['min']:.3g}"
        )
    for case in study.worst[:worst]:
        links = ", ".join(f"{a}→{b}" for a, b in case["links"])
        what = case["status"]
        if case.get("distance") is not None:
            what += f", distance {case['distance']:.3g}"
        lines.append(f"worst: [{links}] {what}")
    lines += [f"note: {n}" for n in study.notes]
    return lines
