"""Affine formations of agents with their own dynamics, each axis a copy of the model.

docs/theory.md §12 and §13.  Agent ``i`` is an :class:`~designer.team.AgentModel`
``(Aᵢ, Bᵢ, Cᵢ)`` on every axis (a real model acts on ``x``, ``y``, ``z`` alike):
``Ẋᵢ = Aᵢ Xᵢ + Bᵢ Uᵢ`` with ``Xᵢ ∈ R^{nᵢ×d}``, position ``Yᵢ = Cᵢ Xᵢ ∈ R^d``.
With the anchors and barycentric weights ``αᵢ`` of :mod:`designer.anchors` and
the local gains of :mod:`designer.team_local` (``Gᵢ = Kᵢ ξᵢ − ωᵢ``):

- follower: ``Uᵢ = Kᵢ Xᵢ − Gᵢ Σₖ αᵢₖ Y_{aₖ}`` (its anchors' **positions** only);
- free leader: ``Uₗ = Kₗ Xₗ`` with the root's local gain (``0`` simple with
  eigenvector ``ξₗ``): it comes to rest wherever its own dynamics take it;
- pinned leader: ``Uₗ = Kₗ Xₗ − Gₗ Tₗ`` with a stable local gain: it comes to rest
  at ``Yₗ = Tₗ`` (``(Dₗ ξₗ − Bₗ Gₗ) Tₗ = 0``).

At ``Xᵢ = ξᵢ Yᵢ`` with ``Y = P G + 1 tᵀ`` every follower's input is ``ωᵢ Yᵢ`` and
``Aᵢ ξᵢ + Bᵢ ωᵢ = 0``: the stacked ``M = A + B F`` has the kernel
``E = (ξᵢ [Pᵢ, 1])ᵢ`` (``d + 1`` columns).  In the anchor order ``M`` is block
lower triangular, so its spectrum is the union of its diagonal blocks' —
certified per agent by :meth:`LocalGain.certified_margin` against the block
actually returned.  With first-order agents this is :func:`designer.affine_formation`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_matrix, as_positive, as_tolerance
from ._compat import historical
from .affine import DENSE_CHECK_MAX, AffineMap, AffineVerification, checked_plan, similar_copy
from .anchors import AnchorPlan
from .errors import InvalidInputError
from .team import Team, as_team
from .team_local import LocalGain, local_gain

__all__ = ["AffineTeamDesign", "affine_team_formation"]

_EPS = float(np.finfo(float).eps)


@dataclass(frozen=True, eq=False)
class AffineTeamDesign:
    """An affine formation of a team: gain, affine offset, closed loop and verification.

    Attributes
    ----------
    formation : ndarray, shape (N, d)
    team : Team
    plan : AnchorPlan
    gain : scipy.sparse.csr_array, shape (Σmᵢ, Σnᵢ)
        ``F`` (the same on every axis): ``U = F X + g``.
    offset : ndarray, shape (Σmᵢ, d)
        ``g`` (nonzero on pinned leaders' inputs only).
    closed_loop : scipy.sparse.csr_array, shape (Σnᵢ, Σnᵢ)
        ``M = A + B F`` recomputed from the returned gain.
    forcing : ndarray, shape (Σnᵢ, d)
        ``B g``: ``Ẋ = M X + B g``.
    kernel : ndarray, shape (Σnᵢ, d + 1)
        ``E = (ξᵢ [Pᵢ, 1])ᵢ``.
    local_gains : tuple of LocalGain
        Distinct local gains; ``gain_of[i]`` indexes agent ``i``'s.
    gain_of : ndarray of int64, shape (N,)
    targets, target_map, verification
        As in :class:`designer.affine.AffineDesign`.
    """

    formation: np.ndarray
    team: Team
    plan: AnchorPlan
    gain: sp.csr_array
    offset: np.ndarray
    closed_loop: sp.csr_array
    forcing: np.ndarray
    kernel: np.ndarray
    local_gains: tuple[LocalGain, ...]
    gain_of: np.ndarray
    targets: np.ndarray | None
    target_map: AffineMap | None
    verification: AffineVerification
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        """``N``: the number of agents."""
        return int(self.formation.shape[0])

    @property
    def dimension(self) -> int:
        return int(self.formation.shape[1])

    @property
    def states(self) -> int:
        """``Σ nᵢ``."""
        return int(self.closed_loop.shape[0])

    def predicted_map(self, X0: Any = None) -> AffineMap:
        """The affine map of the limit positions: from the targets, or the leaders' ``X(0)``.

        ``X0`` is the stacked state (``Σnᵢ × d``).  A free leader's position tends
        to ``wₗᵀ Xₗ(0)``, ``wₗ`` the left eigenvector of its root block for 0
        with ``wₗᵀ ξₗ = 1``.
        """
        if self.target_map is not None:
            return self.target_map
        if X0 is None:
            raise InvalidInputError("free leaders: give X(0) (Σnᵢ × d states) to predict.")
        x0 = as_matrix("X0", X0, rows=self.states, cols=self.dimension)
        offsets = self.team.state_offsets
        rows = []
        for leader in self.plan.leaders.tolist():
            local = self.local_gains[int(self.gain_of[leader])]
            _, _, vh = np.linalg.svd(local.closed_loop.T)
            w = np.real_if_close(vh[-1].conj())
            w = w / (w @ local.model.rest_state)
            rows.append(np.real(w @ x0[offsets[leader] : offsets[leader + 1]]))
        ext = np.hstack([self.formation[self.plan.leaders], np.ones((self.dimension + 1, 1))])
        return AffineMap.from_matrix(np.linalg.solve(ext, np.asarray(rows)))

    def limit(self, X0: Any = None) -> np.ndarray:
        """The limit positions ``P G + 1 tᵀ`` (N × d)."""
        return self.predicted_map(X0).apply(self.formation)

    def limit_states(self, X0: Any = None) -> np.ndarray:
        """The limit state ``(ξᵢ Yᵢ)ᵢ`` (Σnᵢ × d)."""
        Y = self.limit(X0)
        xi = self.team.rest_states
        return xi[:, None] * Y[self.team.state_agent]


def _blocks_of(M: sp.csr_array, team: Team) -> np.ndarray:
    """The diagonal blocks of ``M``, stacked (N × n_max × n_max, zero-padded)."""
    coo = M.tocoo()
    agent_r = team.state_agent[coo.row]
    agent_c = team.state_agent[coo.col]
    keep = agent_r == agent_c
    off = team.state_offsets
    n_max = int(team.orders.max())
    out = np.zeros((team.size, n_max, n_max))
    a = agent_r[keep]
    np.add.at(out, (a, coo.row[keep] - off[a], coo.col[keep] - off[a]), coo.data[keep])
    return out


def _verify(design_parts: dict[str, Any], tol: float, pinned: bool) -> AffineVerification:
    P = design_parts["P"]
    plan: AnchorPlan = design_parts["plan"]
    team: Team = design_parts["team"]
    M: sp.csr_array = design_parts["M"]
    F: sp.csr_array = design_parts["F"]
    E: np.ndarray = design_parts["E"]
    locals_: tuple[LocalGain, ...] = design_parts["locals"]
    gain_of: np.ndarray = design_parts["gain_of"]
    n, d = P.shape
    notes: list[str] = []
    ok = True
    # 1. the kernel on the followers' rows, against the rounding of A + B F and of M E
    is_leader = np.zeros(n, dtype=bool)
    is_leader[plan.leaders] = True
    rows = ~is_leader[team.state_agent] if pinned else np.ones(M.shape[0], dtype=bool)
    R = M @ E
    scale = float(np.sqrt((M.data**2).sum())) or 1.0
    kernel_residual = float(np.linalg.norm(R[rows]) / (scale * np.linalg.norm(E)))
    width = int(team.orders.max()) + int(team.input_counts.max()) + d + 2
    absM = abs(team.A) + abs(team.B) @ abs(F)
    bound = 8 * width * _EPS * (absM @ np.abs(E)).max(axis=1)
    resid = np.abs(R).max(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(bound > 0, resid / bound, np.where(resid > 0, np.inf, 0.0))
    bound_ratio = float(ratio[rows].max()) if np.any(rows) else 0.0
    if bound_ratio > 1.0:
        ok = False
        notes.append(f"M E is not zero to rounding ({bound_ratio:.3g} times its bound).")
    # 2. block triangular in the anchor order
    pos = np.empty(n, dtype=np.int64)
    pos[plan.order] = np.arange(n)
    coo = M.tocoo()
    ar, ac = team.state_agent[coo.row], team.state_agent[coo.col]
    off = ar != ac
    if np.any(pos[ac[off]] >= pos[ar[off]]):
        ok = False
        notes.append("M is not block triangular in the anchor order.")
    if not pinned and np.any(off & is_leader[ar] & (coo.data != 0)):
        ok = False
        notes.append("a free leader listens to another agent.")
    # 3. each diagonal block against its certified local loop
    blocks = _blocks_of(M, team)
    margins = np.empty(n)
    for g, local in enumerate(locals_):
        members = np.flatnonzero(gain_of == g)
        k = local.model.order
        dev = np.linalg.norm(blocks[members, :k, :k] - local.closed_loop, axis=(1, 2))
        margins[members] = [local.certified_margin(float(x)) for x in dev]
    margin = float(margins.min())
    if not margin > 0:
        worst = int(np.argmin(margins))
        ok = False
        notes.append(f"agent {worst}'s block is not certified stable (margin {margin:.3g}).")
    ext = np.hstack([P[plan.leaders], np.ones((d + 1, 1))])
    cond = float(np.linalg.cond(ext))
    if not cond < 1e8:
        ok = False
        notes.append(f"the leaders' points are (nearly) affinely dependent (condition {cond:.3g}).")
    equilibrium_residual = 0.0
    if pinned:
        Xs = design_parts["limit_states"]
        res = M @ Xs + design_parts["forcing"]
        denom = scale * float(np.linalg.norm(Xs)) + float(np.linalg.norm(design_parts["forcing"]))
        equilibrium_residual = float(np.linalg.norm(res) / (denom or 1.0))
        if equilibrium_residual > 1e4 * width * _EPS * max(1.0, float(plan.amplification.max())):
            ok = False
            notes.append(f"the predicted limit is not an equilibrium ({equilibrium_residual:.3g}).")
    dense = None
    method = "structure"
    if M.shape[0] <= DENSE_CHECK_MAX:
        method = "structure+dense"
        Md = M.toarray()
        ev = np.linalg.eigvals(Md)
        near = np.abs(ev) <= 1e-6 * max(1.0, float(np.abs(Md).max()))
        sv = np.linalg.svd(Md, compute_uv=False)
        rank = int(np.count_nonzero(sv > tol * max(float(sv[0]), 1.0) * Md.shape[0]))
        max_real = float(ev[~near].real.max()) if np.any(~near) else float("-inf")
        dense = {"zero_eigenvalues": int(near.sum()), "max_real": max_real, "rank": rank}
        expect = 0 if pinned else d + 1
        if int(near.sum()) != expect or rank != Md.shape[0] - expect or not max_real < 0:
            ok = False
            notes.append(
                f"the dense check disagrees: {int(near.sum())} zero eigenvalues (expected "
                f"{expect}), rank {rank}, largest other real part {max_real:.3g}."
            )
    return AffineVerification(
        converges=ok,
        kernel_residual=kernel_residual,
        kernel_bound_ratio=bound_ratio,
        zero_multiplicity=0 if pinned else d + 1,
        semisimple=not pinned,
        margin=margin,
        left_residual=0.0,
        equilibrium_residual=equilibrium_residual,
        dense=dense,
        method=method,
        tolerance=tol,
        notes=tuple(notes),
    )


@historical("P, team, *, allowed", positions="P", team="team", allowed_links="allowed")
def affine_team_formation(
    positions: Any,
    team: Any,
    *,
    leaders: Any = None,
    anchors: Any = None,
    allowed_links: Any = None,
    targets: Any = None,
    pose: dict[str, Any] | None = None,
    margin: float = 1.0,
    tol: float = 1e-9,
) -> AffineTeamDesign:
    """An affine formation (d = 2, 3) of a team of agent models (module notes).

    Parameters
    ----------
    positions : array_like, shape (N, d)
        The formation ``P`` (the historical ``P=`` and ``allowed=`` are still accepted).
    team : Team, AgentModel or list of AgentModel
        Real models (each axis a copy); an :class:`AgentModel` is used for all ``N``.
    leaders, anchors, allowed_links, targets, pose
        As in :func:`designer.affine_formation`.
    margin : float
        Local gains' default eigenvalues ``−margin·(1, 2, …)`` (root: ``0, −margin, …``).
    tol : float

    Returns
    -------
    AffineTeamDesign

    Raises
    ------
    InvalidInputError, InfeasibleDesignError, IllConditionedError
        As :func:`designer.affine_formation`; complex models are refused.
    NotAchievableError
        A model cannot hold a position or be stabilised (from the local gains).

    Notes
    -----
    O(Σ nᵢ³) for the local gains (one per distinct model and role), O(nnz) for
    the rest; a dense check of ``M`` up to :data:`DENSE_CHECK_MAX` states.
    """
    tol = as_tolerance(tol)
    margin_value = as_positive("margin", margin)
    assert margin_value is not None
    Parr, plan = checked_plan(positions, leaders=leaders, anchors=anchors, allowed=allowed_links)
    n, d = Parr.shape
    tm = as_team(team, size=n) if not isinstance(team, list | tuple) else as_team(team)
    if tm.size != n:
        raise InvalidInputError(f"the team has {tm.size} agents but P has {n} rows.")
    if not tm.is_real:
        raise InvalidInputError("affine formations need real agent models (each axis a copy).")
    if pose is not None:
        if targets is not None:
            raise InvalidInputError("give either targets or pose, not both.")
        targets = similar_copy(Parr[plan.leaders], **pose)
        leaders = None
    pinned = targets is not None
    is_leader = np.zeros(n, dtype=bool)
    is_leader[plan.leaders] = True
    # one local gain per (model, role): free leaders are roots, everyone else stable
    cache: dict[tuple[int, bool], int] = {}
    locals_: list[LocalGain] = []
    gain_of = np.empty(n, dtype=np.int64)
    kinds = tm.kind_array
    for i in range(n):
        key = (int(kinds[i]), bool(is_leader[i] and not pinned))
        if key not in cache:
            cache[key] = len(locals_)
            model = tm.models[key[0]]
            locals_.append(
                local_gain(model, root=key[1], margin=margin_value, tol=tol, who=f"agent {i}")
            )
        gain_of[i] = cache[key]
    s_off, u_off = tm.state_offsets, tm.input_offsets
    r_idx: list[np.ndarray] = []
    c_idx: list[np.ndarray] = []
    vals: list[np.ndarray] = []
    for i in range(n):
        local = locals_[int(gain_of[i])]
        K = np.real(local.gain)
        m_i, n_i = K.shape
        rr, cc = np.meshgrid(np.arange(m_i), np.arange(n_i), indexing="ij")
        r_idx.append(u_off[i] + rr.ravel())
        c_idx.append(s_off[i] + cc.ravel())
        vals.append(K.ravel())
        if not is_leader[i]:
            G = np.real(local.coupling)
            for a, alpha in zip(plan.anchors[i].tolist(), plan.weights[i].tolist(), strict=True):
                Ca = np.real(tm.models[int(kinds[a])].C)
                block = -alpha * np.outer(G, Ca)
                rr, cc = np.meshgrid(np.arange(m_i), np.arange(Ca.size), indexing="ij")
                r_idx.append(u_off[i] + rr.ravel())
                c_idx.append(s_off[a] + cc.ravel())
                vals.append(block.ravel())
    data = np.concatenate(vals)
    rows, cols = np.concatenate(r_idx), np.concatenate(c_idx)
    keep = data != 0
    F = sp.csr_array((data[keep], (rows[keep], cols[keep])), shape=(tm.inputs, tm.states))
    F.sum_duplicates()
    g = np.zeros((tm.inputs, d))
    target_rows = None
    target_map = None
    if pinned:
        T = as_matrix("targets", targets, rows=d + 1, cols=d)
        given = plan.leaders if leaders is None else np.asarray(leaders, dtype=np.int64)
        where = {int(v): k for k, v in enumerate(given.tolist())}
        target_rows = T[[where[int(v)] for v in plan.leaders.tolist()]]
        for k, leader in enumerate(plan.leaders.tolist()):
            G = np.real(locals_[int(gain_of[leader])].coupling)
            g[u_off[leader] : u_off[leader + 1]] = -np.outer(G, target_rows[k])
        ext = np.hstack([Parr[plan.leaders], np.ones((d + 1, 1))])
        target_map = AffineMap.from_matrix(np.linalg.solve(ext, target_rows))
    M = sp.csr_array(tm.A + tm.B @ F)
    M.sum_duplicates()
    forcing = np.asarray(tm.B @ g)
    xi = tm.rest_states
    E = xi[:, None] * np.hstack([Parr, np.ones((n, 1))])[tm.state_agent]
    parts: dict[str, Any] = {
        "P": Parr,
        "plan": plan,
        "team": tm,
        "M": M,
        "F": F,
        "E": E,
        "locals": tuple(locals_),
        "gain_of": gain_of,
        "forcing": forcing,
    }
    if target_map is not None:
        parts["limit_states"] = xi[:, None] * target_map.apply(Parr)[tm.state_agent]
    verification = _verify(parts, tol, pinned)
    return AffineTeamDesign(
        formation=Parr,
        team=tm,
        plan=plan,
        gain=F,
        offset=g,
        closed_loop=M,
        forcing=forcing,
        kernel=E,
        local_gains=tuple(locals_),
        gain_of=gain_of,
        targets=target_rows,
        target_map=target_map,
        verification=verification,
    )
