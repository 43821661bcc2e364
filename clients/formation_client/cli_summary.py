"""The command line's summaries: a few lines saying what an endpoint answered.

``formation-designer design`` and ``job result`` print them (:func:`summarize`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import scipy.sparse as sp

from . import types as t
from ._affine import PATH as AFFINE_PATH
from ._affine import summary_lines as affine_summary
from ._studies import summary_lines as study_summary

__all__ = ["summarize"]


def _fmt_complex(z: complex) -> str:
    z = complex(z)
    if abs(z.imag) < 5e-5:
        return f"{z.real:.4f}"
    sign = "+" if z.imag >= 0 else "-"
    return f"{z.real:.4f}{sign}{abs(z.imag):.4f}j"


def _fmt_values(values: np.ndarray, limit: int = 8) -> str:
    values = np.asarray(values).ravel()
    shown = ", ".join(_fmt_complex(v) for v in values[:limit])
    more = f", … ({values.size} in all)" if values.size > limit else ""
    return f"[{shown}{more}]"


def _fmt_matrix(name: str, m: Any) -> str:
    if m is None:
        return f"{name}: —"
    if sp.issparse(m):
        return f"{name}: {m.shape[0]}×{m.shape[1]} sparse, {m.nnz} nonzeros"
    m = np.asarray(m)
    kind = "complex" if np.iscomplexobj(m) else "real"
    return f"{name}: {m.shape[0]}×{m.shape[1]} dense {kind}"


def _graph_lines(g: t.Graph, limit: int = 12) -> list[str]:
    pairs = g.pairs
    shown = ", ".join(f"{s}→{t_}" for s, t_ in pairs[:limit])
    more = f", … ({len(pairs)} in all)" if len(pairs) > limit else ""
    roots = list(g.roots[:10]) + (["…"] if len(g.roots) > 10 else [])
    return [
        f"graph: {g.n} agents, {len(pairs)} edges, kind {g.kind}, roots {roots}, "
        f"spanning tree {'yes' if g.has_spanning_tree else 'no'}",
        f"edges (source→target): {shown}{more}" if pairs else "edges: none",
    ]


def _verification_lines(v: t.Verification | None) -> list[str]:
    if v is None:
        return []
    parts = [f"residual {v.residual:.1e}"]
    if v.condition_number is not None:
        parts.append(f"cond(V) {v.condition_number:.3g}")
    if v.converges is not None:
        parts.append(f"converges {'yes' if v.converges else 'NO'}")
    if v.margin is not None:
        parts.append(f"margin {v.margin:.4g}")
    parts.append("real gain" if v.is_real else "complex gain")
    lines = ["verification: " + ", ".join(parts)]
    lines += [f"note: {n}" for n in v.notes]
    return lines


def summarize(endpoint: str, result: Any) -> str:
    """A few lines saying what came back."""
    lines = [f"{endpoint}"]
    if endpoint == AFFINE_PATH:
        lines += affine_summary(result if isinstance(result, Mapping) else result.raw)
    elif isinstance(result, t.LinkFailureStudy):
        lines += study_summary(result)
    elif isinstance(result, t.Prediction):
        lines += _graph_lines(result.graph)
    elif isinstance(result, t.Trajectory):
        lines += _trajectory_lines(result)
    elif hasattr(result, "gain"):
        lines.append(_fmt_matrix("gain", result.gain))
        if getattr(result, "eigenvalues", None) is not None:
            lines.append(f"eigenvalues: {_fmt_values(result.eigenvalues)}")
        if getattr(result, "graph", None) is not None:
            lines += _graph_lines(result.graph)
        lines += _verification_lines(getattr(result, "verification", None))
        if isinstance(result, t.Repair):
            lines.append(f"change ‖F̂ − F‖ = {result.change:.4f}")
        trajectory = getattr(result, "trajectory", None)
        if trajectory is not None:
            lines += _trajectory_lines(trajectory)
    else:
        # a result the summaries do not know: its decoded JSON (typed results keep it in raw)
        lines.append(json.dumps(_jsonable(getattr(result, "raw", result)), indent=2)[:2000])
    return "\n".join(lines)


def _trajectory_lines(tr: t.Trajectory) -> list[str]:
    line = f"trajectory: {tr.times.size} samples to t = {float(tr.times[-1]):g}"
    if tr.method:
        line += f" ({tr.method})"
    if tr.target_distance is not None:
        line += f", final distance to the target set {tr.target_distance:.2e}"
    return [line]


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        if np.iscomplexobj(value):
            return {"re": value.real.tolist(), "im": value.imag.tolist()}
        return value.tolist()
    if sp.issparse(value):
        return _jsonable(value.toarray())
    if isinstance(value, complex):
        return {"re": value.real, "im": value.imag}
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value
