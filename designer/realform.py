"""Real controllers per robot: the 2×2 real form and a per-agent table (docs/theory.md §12).

Positions are points of the complex plane.  A complex gain ``g = g_r + j g_i``
acting on a planar signal ``(x, y)`` is the real block ``[[g_r, −g_i], [g_i,
g_r]]``, so every complex matrix ``X`` (``p × q``) has a real form ``R(X)``
(``2p × 2q``, coordinates interleaved: ``2k`` the x-axis, ``2k + 1`` the
y-axis of component ``k``).  ``R`` is a ring homomorphism — ``R(A + B F) =
R(A) + R(B) R(F)`` — so the real closed loop of a robot is the real form of the
designed one, and a real gain simply acts on both axes alike.

:func:`controller_table` lists, agent by agent, what each input computes from
which neighbour's which signal (``position``, or a state component by name)
with its 2×2 block: what a robotics engineer puts on the robot.  It works for
team designs (:func:`designer.team_design.team_formation`) and for the planar
designs of :func:`designer.formation`, :func:`designer.hierarchical` and the
others (each first-order agent's state is its position).
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from .design import FormationDesign
from .errors import InvalidInputError
from .team import Team
from .team_graph import position_rows
from .team_result import TeamDesign

__all__ = ["real_matrix", "RealForm", "real_form", "ControllerTable", "controller_table"]


def real_matrix(X: Any) -> sp.csr_array:
    """``R(X)``: each complex entry ``g`` becomes ``[[g_r, −g_i], [g_i, g_r]]`` (sparse, O(nnz)).

    Parameters
    ----------
    X : (p, q) array_like or scipy.sparse matrix
        A complex matrix (a gain, a closed loop); the answer is ``2p × 2q``, x and y
        interleaved per complex component.
    """
    coo = sp.coo_array(X) if sp.issparse(X) else sp.coo_array(np.atleast_2d(np.asarray(X)))
    r, c = coo.row.astype(np.int64), coo.col.astype(np.int64)
    v = np.asarray(coo.data, dtype=np.complex128)
    re, im = v.real, v.imag
    rows = np.concatenate([2 * r, 2 * r, 2 * r + 1, 2 * r + 1])
    cols = np.concatenate([2 * c, 2 * c + 1, 2 * c, 2 * c + 1])
    vals = np.concatenate([re, -im, im, re])
    keep = vals != 0
    p, q = coo.shape
    out = sp.csr_array(sp.coo_array((vals[keep], (rows[keep], cols[keep])), shape=(2 * p, 2 * q)))
    out.sum_duplicates()
    return out


@dataclass(frozen=True, eq=False)
class RealForm:
    """A design in real coordinates (x and y interleaved per complex component).

    ``closed_loop == state_matrix + input_matrix @ gain`` up to rounding.
    """

    gain: sp.csr_array
    closed_loop: sp.csr_array
    state_matrix: sp.csr_array
    input_matrix: sp.csr_array


def _planar_matrices(design: FormationDesign) -> tuple[Any, Any]:
    agents = design.agents
    if agents.is_diagonal:
        assert agents.a is not None and agents.b is not None
        return sp.diags_array(agents.a.astype(complex)), sp.diags_array(agents.b.astype(complex))
    assert agents.A is not None and agents.B is not None
    return agents.A, agents.B


def real_form(design: Any) -> RealForm:
    """The real form of a team design or a planar :class:`~designer.FormationDesign`.

    Parameters
    ----------
    design : TeamDesign or FormationDesign
        The design whose gain, closed loop, ``A`` and ``B`` are written in real
        coordinates (see :func:`real_matrix`).
    """
    if isinstance(design, TeamDesign):
        A, B = design.team.A, design.team.B
    elif isinstance(design, FormationDesign):
        A, B = _planar_matrices(design)
    else:
        raise InvalidInputError(
            f"real_form needs a TeamDesign or a FormationDesign, got {type(design).__name__}."
        )
    return RealForm(
        gain=real_matrix(design.gain),
        closed_loop=real_matrix(design.closed_loop),
        state_matrix=real_matrix(A),
        input_matrix=real_matrix(B),
    )


@dataclass(frozen=True, eq=False)
class ControllerTable:
    """What every agent's inputs compute from which signals (columns of equal length).

    Row ``k``: input ``input[k]`` of agent ``agent[k]`` adds ``gain[k] · signal``
    where the signal is component ``signal[k]`` (or the ``position``) of agent
    ``source[k]`` (``source == agent``: its own state).
    """

    agent: np.ndarray
    input: np.ndarray
    source: np.ndarray
    signal: np.ndarray
    gain: np.ndarray
    models: np.ndarray

    def __len__(self) -> int:
        return int(self.agent.size)

    def rows(self, limit: int | None = None) -> list[dict[str, Any]]:
        """Rows as dicts, each with the real 2×2 block ``[[g_r, −g_i], [g_i, g_r]]``."""
        count = len(self) if limit is None else min(limit, len(self))
        out = []
        for k in range(count):
            g = complex(self.gain[k])
            out.append(
                {
                    "agent": int(self.agent[k]),
                    "model": str(self.models[k]),
                    "input": int(self.input[k]),
                    "source": "self" if self.source[k] == self.agent[k] else int(self.source[k]),
                    "signal": str(self.signal[k]),
                    "gain": [g.real, g.imag],
                    "real_block": [[g.real, -g.imag + 0.0], [g.imag, g.real]],
                }
            )
        return out

    def to_json(self, limit: int | None = None) -> str:
        """Per agent: ``{"agent", "model", "terms": [...]}`` (JSON text)."""
        agents: dict[int, dict[str, Any]] = {}
        for row in self.rows(limit):
            entry = agents.setdefault(
                row["agent"], {"agent": row["agent"], "model": row["model"], "terms": []}
            )
            entry["terms"].append(
                {k: row[k] for k in ("input", "source", "signal", "gain", "real_block")}
            )
        return json.dumps(list(agents.values()), indent=1)

    def to_csv(self, limit: int | None = None) -> str:
        """One line per term: agent, model, input, source, signal, g_re, g_im and the 2×2 block."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["agent", "model", "input", "source", "signal", "g_re", "g_im",
                    "k_xx", "k_xy", "k_yx", "k_yy"])  # fmt: skip
        for row in self.rows(limit):
            gr, gi = row["gain"]
            block = [gr, -gi + 0.0, gi, gr]
            w.writerow(
                [row["agent"], row["model"], row["input"], row["source"], row["signal"]]
                + [repr(x) for x in [gr, gi, *block]]
            )
        return buf.getvalue()


def _team_of(design: Any) -> Team:
    if isinstance(design, TeamDesign):
        return design.team
    if isinstance(design, FormationDesign):
        agents = design.agents
        if agents.is_diagonal:
            assert agents.a is not None and agents.b is not None
            return Team.first_order(agents.a, agents.b)
        assert agents.B is not None
        if agents.B.shape[0] != agents.B.shape[1]:
            raise InvalidInputError(
                "controller_table of a design with fewer inputs than agents: the inputs are not "
                "attached to agents; use real_form(design).gain instead."
            )
        from .team import first_order

        return Team.homogeneous(first_order(0.0, 1.0), agents.B.shape[0])
    raise InvalidInputError(
        f"controller_table needs a TeamDesign or a FormationDesign, got {type(design).__name__}."
    )


def controller_table(design: Any, *, tol: float | None = None) -> ControllerTable:
    """The per-agent controller table of a design (module docstring).

    Parameters
    ----------
    design : TeamDesign or FormationDesign
        The design whose gain is read.
    tol : float, optional
        Relative tolerance for "the input uses the neighbour's position only";
        default the design's verification tolerance.

    Own terms list each own state component (by its label).  A neighbour's
    terms are one ``position`` row when the input uses only the neighbour's
    position ``y_j = C_j x_j`` (its gain ``g`` with ``row = g C_j``), otherwise one
    row per used state component.  O(nnz log nnz).
    """
    team = _team_of(design)
    tol_ = float(design.verification.tolerance if tol is None else tol)
    F = sp.coo_array(design.gain)
    r, c = F.row.astype(np.int64), F.col.astype(np.int64)
    v = np.asarray(F.data, dtype=np.complex128)
    keep = v != 0
    r, c, v = r[keep], c[keep], v[keep]
    ta, sa = team.input_agent[r], team.state_agent[c]
    names = np.array([m.name for m in team.models], dtype=object)
    labels = [np.array(m.labels, dtype=object) for m in team.models]

    def label_of(cols: np.ndarray, agents: np.ndarray) -> np.ndarray:
        out = np.empty(cols.size, dtype=object)
        kinds = team.kind_array[agents]
        local = cols - team.state_offsets[agents]
        for q in np.unique(kinds).tolist():
            sel = kinds == q
            out[sel] = labels[q][local[sel]]
        return out

    own = ta == sa
    parts = []
    # own terms
    parts.append((ta[own], r[own], sa[own], label_of(c[own], sa[own]), v[own]))
    # neighbour terms
    off = ~own
    if np.any(off):
        rows_g, src_g, g, ok = position_rows(team, r[off], c[off], v[off], tol_)
        parts.append(
            (team.input_agent[rows_g[ok]], rows_g[ok], src_g[ok],
             np.full(int(ok.sum()), "position", dtype=object), g[ok])
        )  # fmt: skip
        bad_pairs = set(zip(rows_g[~ok].tolist(), src_g[~ok].tolist(), strict=True))
        if bad_pairs:
            ro, co, vo = r[off], c[off], v[off]
            mask = np.array(
                [(a, b) in bad_pairs for a, b in zip(ro.tolist(), sa[off].tolist(), strict=True)]
            )
            parts.append(
                (team.input_agent[ro[mask]], ro[mask], sa[off][mask],
                 label_of(co[mask], sa[off][mask]), vo[mask])
            )  # fmt: skip
    agent = np.concatenate([p[0] for p in parts])
    row = np.concatenate([p[1] for p in parts])
    source = np.concatenate([p[2] for p in parts])
    signal = np.concatenate([p[3] for p in parts])
    gain = np.concatenate([p[4] for p in parts])
    order = np.lexsort((source, source != agent, row, agent))
    agent, row, source, signal, gain = (x[order] for x in (agent, row, source, signal, gain))
    return ControllerTable(
        agent=agent,
        input=row - team.input_offsets[agent],
        source=source,
        signal=signal,
        gain=gain,
        models=names[team.kind_array[agent]],
    )
