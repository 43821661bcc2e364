"""Problem 1 for teams of agents with their own dynamics (docs/theory.md §12).

``y(t) = C x(t) → c f``: ``0`` a simple eigenvalue of ``M = A + B F`` with
eigenvector ``x* = (fᵢ ξᵢ)ᵢ`` (so ``C x* = f``), all others ``Re < 0``; then
``x(t) → (wᵀ x(0)) x*`` with ``w`` the left eigenvector, ``wᵀ x* = 1``.

**Tree closed form** (star, line, any spanning tree, and the hierarchical
tree of trees).  Each agent gets a local gain ``Kᵢ`` (designer/team_local.py)
and a follower with parent ``p(i)`` uses only its parent's *position*:

    uᵢ = Kᵢ xᵢ − (fᵢ / f_{p(i)}) Gᵢ y_{p(i)},   Gᵢ = Kᵢ ξᵢ − ωᵢ.

At ``x*`` this gives ``uᵢ = fᵢ ωᵢ`` and ``Aᵢ fᵢ ξᵢ + Bᵢ fᵢ ωᵢ = 0``, so
``M x* = 0``.  In a topological order ``M`` is block lower triangular, so its
spectrum is the union of the diagonal blocks' spectra: the root's ``{0} ∪ …``
and each follower's ``Aᵢ + Bᵢ Kᵢ``.  With ``nᵢ = 1`` this is the paper's
star/tree form (``M[i, p] = −λᵢ fᵢ/f_p``): first-order agents go through this
same code.

**Verification, on the returned numbers.**  ``M`` is recomputed as
``A + B F`` from the returned sparse gain; then (i) every entry outside the
diagonal blocks must sit in a block ``(i, p(i))`` (block triangular), (ii)
each diagonal block is compared with the certified local loop it should
equal, the deviation entering the spectrum bound (team_local.py), and (iii)
``‖M x*‖ / (‖M‖ ‖x*‖)`` together with the entrywise rounding bound of
``A + B F`` must be within the tolerance.  No dense eigen-solve; O(nnz).

Cost: O(Σ nᵢ³) for the local gains (one per distinct model and role), O(nnz)
for the rest, vectorised over agents.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp

from . import topologies, tree_structure
from ._checks import as_tolerance, as_vector
from ._compat import historical
from ._linalg import divide_exactly, power_of_two_scale, safe_norm
from .design import Verification
from .errors import InvalidInputError
from .graph import DEFAULT_TOL
from .team import Team, as_team
from .team_custom import custom_team_design
from .team_graph import agent_graph
from .team_local import LocalGain, local_gain
from .team_result import TeamDesign

__all__ = ["TeamDesign", "team_formation", "team_hierarchical", "TEAM_TOPOLOGIES"]

#: topologies accepted by :func:`team_formation`
TEAM_TOPOLOGIES = ("star", "line", "tree", "custom")

_U = 0.5 * float(np.finfo(float).eps) * 1.01


# ---------------------------------------------------------------------------
# inputs


def _formation(f: Any, N: int) -> np.ndarray:
    vec = as_vector("f", f, length=N).astype(np.complex128)
    if not np.any(vec):
        raise InvalidInputError("f is the zero vector; give a nonzero formation configuration.")
    return vec


def _parent_for(
    topology: str, N: int, parent: Any, root: int | None, order: Sequence[int] | None
) -> tuple[np.ndarray, int]:
    if topology == "star":
        r = 0 if root is None else topologies._node("root", root, N)
        p = np.full(N, r, dtype=np.int64)
        p[r] = -1
        return p, r
    if topology == "line":
        if order is None:
            r = 0 if root is None else topologies._node("root", root, N)
            seq = np.array([r, *[i for i in range(N) if i != r]], dtype=np.int64)
        else:
            seq = np.asarray(order, dtype=np.int64)
            if seq.shape != (N,) or not np.array_equal(np.sort(seq), np.arange(N)):
                raise InvalidInputError(f"order must be a permutation of 0..{N - 1}.")
        p = np.empty(N, dtype=np.int64)
        p[seq[0]] = -1
        p[seq[1:]] = seq[:-1]
        return p, int(seq[0])
    if parent is None:
        raise InvalidInputError(
            "topology='tree' needs parent= (parent[i] is the agent i listens to, −1 for the "
            "root); designer.spanning_tree builds one from allowed edges."
        )
    p = tree_structure._parent_array(parent, N)
    roots = np.flatnonzero(p < 0)
    if roots.size != 1:
        raise InvalidInputError(
            f"parent must have exactly one root (entry −1), got {roots.size}: "
            f"{roots[:20].tolist()}.",
            nodes=roots.tolist(),
        )
    r = int(roots[0])
    if root is not None and int(root) != r:
        raise InvalidInputError(f"root={root} but parent has its root at {r}.", nodes=[r])
    return p, r


def _spectra(
    team: Team, eigenvalues: Any, root: int
) -> tuple[np.ndarray, list[tuple[int, bool, Any]]]:
    """Group agents by (model, role, requested spectrum): ``gain_of`` and the group keys."""
    N = team.size
    kinds = team.kind_array
    if eigenvalues is None or isinstance(eigenvalues, dict):
        spec = eigenvalues or {}
        unknown = set(spec) - {m.name for m in team.models}
        if unknown:
            raise InvalidInputError(
                f"eigenvalues names model(s) {sorted(unknown)} that are not in this team "
                f"({sorted({m.name for m in team.models})})."
            )
        gain_of = kinds.copy()  # followers: one group per model
        keys: list[tuple[int, bool, Any]] = []
        for k, m in enumerate(team.models):
            keys.append((k, False, spec.get(m.name)))
        root_spec = spec.get(team.models[kinds[root]].name)
        if root_spec is not None:
            values = np.atleast_1d(np.asarray(root_spec, dtype=np.complex128))
            root_spec = np.concatenate([[0.0], values[:-1]])
        keys.append((int(kinds[root]), True, root_spec))
        gain_of[root] = len(keys) - 1
        return gain_of, keys
    try:
        items = list(eigenvalues)
    except TypeError as err:
        raise InvalidInputError(
            "eigenvalues must be None, a dict {model name: follower eigenvalues} or one entry "
            "per agent."
        ) from err
    if len(items) == N - 1:
        items = items[:root] + [None] + items[root:]
    if len(items) != N:
        raise InvalidInputError(
            f"eigenvalues must have one entry per agent (N = {N}) or per non-root agent "
            f"(N − 1 = {N - 1}), got {len(items)}."
        )
    index: dict[tuple[int, bool, tuple[complex, ...] | None], int] = {}
    keys = []
    gain_of = np.empty(N, dtype=np.int64)
    for i, value in enumerate(items):
        is_root = i == root
        if value is None:
            vals = None
        else:
            arr = np.atleast_1d(np.asarray(value, dtype=np.complex128))
            vals = tuple(complex(v) for v in arr.tolist())
        key = (int(kinds[i]), is_root, vals)
        g = index.setdefault(key, len(keys))
        if g == len(keys):
            keys.append((key[0], is_root, None if vals is None else np.asarray(vals)))
        gain_of[i] = g
    return gain_of, keys


# ---------------------------------------------------------------------------
# the closed form


def _coo_blocks(
    team: Team, gains: Sequence[LocalGain], gain_of: np.ndarray
) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
    """The diagonal blocks ``Kᵢ`` of ``F`` as COO parts (vectorised per local gain)."""
    rows, cols, vals = [], [], []
    s_off, i_off = team.state_offsets, team.input_offsets
    for g, lg in enumerate(gains):
        agents = np.flatnonzero(gain_of == g)
        br, bc = np.nonzero(lg.gain)
        if agents.size == 0 or br.size == 0:
            continue
        rows.append((i_off[agents][:, None] + br[None, :]).ravel())
        cols.append((s_off[agents][:, None] + bc[None, :]).ravel())
        vals.append(np.broadcast_to(lg.gain[br, bc], (agents.size, br.size)).ravel())
    return rows, cols, vals


def _coupling_blocks(
    team: Team,
    gains: Sequence[LocalGain],
    gain_of: np.ndarray,
    parent: np.ndarray,
    f: np.ndarray,
) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
    """``F[i, p(i)] = −(fᵢ/f_p) Gᵢ C_p``: positions only (vectorised per gain and parent model)."""
    rows, cols, vals = [], [], []
    s_off, i_off = team.state_offsets, team.input_offsets
    kinds = team.kind_array
    followers = np.flatnonzero(parent >= 0)
    ratio = np.zeros(team.size, dtype=np.complex128)
    ratio[followers] = f[followers] / f[parent[followers]]
    for g, lg in enumerate(gains):
        if lg.root:
            continue
        agents = followers[gain_of[followers] == g]
        ga = np.flatnonzero(lg.coupling)
        if agents.size == 0 or ga.size == 0:
            continue
        pk = kinds[parent[agents]]
        for q in np.unique(pk).tolist():
            sub = agents[pk == q]
            C = team.models[q].C
            cc = np.flatnonzero(C)
            coef = np.multiply.outer(lg.coupling[ga], C[cc])  # (|ga|, |cc|)
            r = (i_off[sub][:, None, None] + ga[None, :, None]).repeat(cc.size, axis=2)
            c = (s_off[parent[sub]][:, None, None] + cc[None, None, :]).repeat(ga.size, axis=1)
            v = -ratio[sub][:, None, None] * coef[None, :, :]
            rows.append(r.ravel())
            cols.append(c.ravel())
            vals.append(v.ravel())
    return rows, cols, vals


def _assemble(
    team: Team, parts: tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]
) -> sp.csr_array:
    rows, cols, vals = parts
    shape = (team.inputs, team.states)
    if not rows:
        return sp.csr_array(shape, dtype=np.float64)
    data = np.concatenate(vals)
    if not np.iscomplexobj(data) or not np.any(data.imag):
        data = np.ascontiguousarray(np.real(data))
    F = sp.csr_array(sp.coo_array((data, (np.concatenate(rows), np.concatenate(cols))), shape))
    F.sum_duplicates()
    F.eliminate_zeros()
    return F


def _closed_loop(team: Team, F: sp.csr_array) -> sp.csr_array:
    M = sp.csr_array(team.A + team.B @ F)
    M.sum_duplicates()
    M.eliminate_zeros()
    return M


# ---------------------------------------------------------------------------
# verification


def _block_deviation(
    team: Team,
    M: sp.csr_array,
    gains: Sequence[LocalGain],
    gain_of: np.ndarray,
    parent: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Per local gain, ``‖(diagonal block of M) − D‖`` bound; and the off-pattern entries.

    Returns ``(deviation per gain, indices of agents with an entry outside the
    tree's blocks)``.  O(nnz), vectorised.
    """
    M = sp.csr_array(M)
    r = np.repeat(np.arange(M.shape[0], dtype=np.int64), np.diff(M.indptr))
    c, v = M.indices.astype(np.int64), M.data
    ar, ac = team.state_agent[r], team.state_agent[c]
    same = ar == ac
    off = ~same
    ao, co = ar[off], ac[off]
    bad_agents = np.unique(ao[parent[ao] != co])
    # diagonal blocks: every stored entry against D, and D's nonzeros that are missing
    a = ar[same]
    base = team.state_offsets[a]
    g = gain_of[a]
    orders = np.array([lg.closed_loop.shape[0] for lg in gains], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(orders**2)[:-1]]).astype(np.int64)
    flat = np.concatenate([lg.closed_loop.ravel() for lg in gains])
    expected = flat[starts[g] + (r[same] - base) * orders[g] + (c[same] - base)]
    diff = np.abs(v[same] - expected)
    deviation = np.zeros(len(gains))
    for k, lg in enumerate(gains):
        sel = g == k
        if np.any(sel):
            deviation[k] = float(diff[sel].max()) * lg.closed_loop.shape[0]
    stored_nonzero = np.bincount(a[expected != 0], minlength=team.size)
    need = np.array([np.count_nonzero(lg.closed_loop) for lg in gains], dtype=np.int64)
    missing = np.flatnonzero(stored_nonzero != need[gain_of])
    for k in np.unique(gain_of[missing]).tolist():
        deviation[k] = max(deviation[k], float(np.abs(gains[k].closed_loop).max()) * 2)
    return deviation, bad_agents


def _left_eigenvector(
    team: Team, root_gain: LocalGain, root: int, f: np.ndarray, notes: list[str]
) -> np.ndarray | None:
    """``w``: zero outside the root's states, ``w_rᵀ D_r = 0``, ``wᵀ x* = 1``."""
    D = root_gain.closed_loop
    _, _, vh = np.linalg.svd(D.T)
    w_r = np.conj(vh[-1])
    scale = complex(w_r @ (f[root] * root_gain.model.rest_state))
    if scale == 0 or not np.isfinite(scale):
        notes.append("the left eigenvector cannot be normalised (wᵀ x* = 0): not reported")
        return None
    w_r = w_r / scale
    w = np.zeros(team.states, dtype=np.complex128)
    lo = int(team.state_offsets[root])
    w[lo : lo + D.shape[0]] = w_r
    if not np.all(np.isfinite(w)):
        notes.append("the left eigenvector overflows for this scale of f: not reported")
        return None
    return w


def verify_tree(
    team: Team,
    F: sp.csr_array,
    M: sp.csr_array,
    f: np.ndarray,
    parent: np.ndarray,
    root: int,
    gains: Sequence[LocalGain],
    gain_of: np.ndarray,
    tol: float,
) -> tuple[Verification, np.ndarray]:
    """Problem 1 on a block-triangular team loop, read off its structure (module docstring)."""
    notes: list[str] = []
    deviation, bad = _block_deviation(team, M, gains, gain_of, parent)
    if bad.size:
        notes.append(
            f"agent(s) {bad[:10].tolist()} use agents other than their parent: the closed "
            "loop is not block triangular"
        )
    margins = []
    for k, lg in enumerate(gains):
        if not np.any(gain_of == k):
            continue
        cert = lg.certified_margin(deviation[k])
        margins.append(cert)
        if not cert > 0:
            who = np.flatnonzero(gain_of == k)[:10].tolist()
            notes.append(
                f"the own loop of agent(s) {who} ({lg.model.name}) is not certified stable: "
                f"assigned margin {lg.margin:.3g}, uncertainty {lg.radius(deviation[k]):.2e}"
            )
    certified = min(margins) if margins else float("inf")
    design_margin = min(
        (lg.margin for k, lg in enumerate(gains) if np.any(gain_of == k)), default=float("inf")
    )
    x_star = team.rest_states * np.repeat(f, team.orders)
    s = power_of_two_scale(x_star)
    xs = divide_exactly(x_star, s)
    norm = safe_norm(M)
    miss = safe_norm(M @ xs)
    denom = norm * safe_norm(xs)
    formation_residual = miss / denom if denom > 0 else miss
    mag = np.abs(xs)
    m_max = int(team.input_counts.max())
    gamma = (m_max + 1) * _U / (1 - (m_max + 1) * _U)
    spread_vec = gamma * (abs(team.A) @ mag + abs(team.B) @ (abs(F) @ mag))
    spread = safe_norm(spread_vec) / denom if denom > 0 else 0.0
    if formation_residual > tol:
        notes.append(f"‖M x*‖ / (‖M‖‖x*‖) = {formation_residual:.2e}: x* is not in the kernel of M")
    elif formation_residual + spread > tol:
        notes.append(
            f"the rounding of A + B F (±{spread:.2e} relative) exceeds the tolerance: "
            "M x* = 0 is not certified; rescale the agents' dynamics or the formation"
        )
    root_gain = gains[int(gain_of[root])]
    w = _left_eigenvector(team, root_gain, root, f, notes)
    converges = bool(bad.size == 0 and certified > 0 and formation_residual + spread <= tol)
    real = not np.iscomplexobj(F)
    verification = Verification(
        converges=converges,
        margin=design_margin,
        residual=float(max(lg.residual for lg in gains)),
        formation_residual=float(formation_residual),
        condition=float(max(lg.condition for lg in gains)),
        is_real=real,
        tolerance=tol,
        method="structure",
        left_eigenvector=w,
        notes=tuple(notes),
    )
    return verification, x_star


# ---------------------------------------------------------------------------
# public functions


def _tree_design(
    team: Team,
    f: np.ndarray,
    parent: np.ndarray,
    root: int,
    eigenvalues: Any,
    margin: float,
    tol: float,
    topology: str,
    structure: dict[str, Any],
) -> TeamDesign:
    N = team.size
    tree_structure._topological_order(parent, root)  # refuses cycles, names stray agents
    internal = np.unique(parent[parent >= 0])
    topologies._require_nonzero(f, internal, "the tree closed form (f_i / f_parent)")
    if N == 1:
        topologies._require_nonzero(f, np.array([root]), "the root's rest state x* = f ξ")
    gain_of, keys = _spectra(team, eigenvalues, root)
    gains = []
    for k, is_root, spec in keys:
        who = (
            f"the root (agent {root})"
            if is_root
            else f"the followers of model {team.models[k].name!r}"
        )
        gains.append(
            local_gain(
                team.models[k], root=is_root, eigenvalues=spec, margin=margin, tol=tol, who=who
            )
        )
    parts_d = _coo_blocks(team, gains, gain_of)
    parts_c = _coupling_blocks(team, gains, gain_of, parent, f)
    F = _assemble(team, tuple(a + b for a, b in zip(parts_d, parts_c, strict=True)))  # type: ignore[arg-type]
    M = _closed_loop(team, F)
    verification, x_star = verify_tree(team, F, M, f, parent, root, gains, gain_of, tol)
    graph = agent_graph(team, M, F, tol=tol)
    return TeamDesign(
        team=team,
        formation=f,
        gain=F,
        closed_loop=M,
        target_state=x_star,
        topology=topology,
        parent=parent,
        root=root,
        local_gains=tuple(gains),
        gain_of=gain_of,
        graph=graph,
        verification=verification,
        structure=structure,
    )


@historical("team, f", team="team", formation="f")
def team_formation(
    team: Any,
    formation: Any,
    *,
    topology: str = "star",
    eigenvalues: Any = None,
    eigenvectors: Any = None,
    margin: float = 1.0,
    parent: Any = None,
    root: int | None = None,
    order: Sequence[int] | None = None,
    tol: float = DEFAULT_TOL,
) -> TeamDesign:
    """Drive a team's positions to the formation ``f`` (Problem 1, docs/theory.md §12).

    Parameters
    ----------
    team : Team, or AgentModel list
        The agents (:class:`designer.team.Team`).
    formation : (N,) array_like
        The formation ``f`` of the positions (complex: points of the plane); the
        historical keyword ``f=`` is still accepted.
    topology : {"star", "line", "tree", "custom"}
        Tree closed forms (O(N), sparse, followers use their parent's position
        only) or a custom eigenstructure of the stacked system through
        :func:`designer.assign` (small teams; see :func:`designer.team_custom.custom_team_design`).
    eigenvalues : optional
        Tree forms: None (defaults of designer/team_local.py, scaled by
        ``margin``), a dict ``{model name: follower eigenvalues}`` (the root of
        that model takes ``0`` and the first ``nᵢ − 1`` of them), or one entry
        per agent (each the ``nᵢ`` eigenvalues of its own loop, the root's with
        one 0; a scalar for first-order agents; ``N − 1`` entries skip the
        root).  custom: one per state.
    eigenvectors : (Σnᵢ, Σnᵢ) array_like, optional
        custom only.
    margin : float
        Scale of the default eigenvalues: every agent converges at least at this rate.
    parent : (N,) array_like of int, optional
        tree: ``parent[i]`` is the agent ``i`` listens to (``−1`` at the root).
    root : int, optional
        star/line: the leader (default 0).
    order : sequence of int, optional
        line: the agents from the head down (default ``root`` then index order).
    tol : float
        Relative zero tolerance and the residual accepted as exact.

    Returns
    -------
    TeamDesign

    Raises
    ------
    InvalidInputError
        Bad shapes; ``f`` zero where the closed form divides by it (agents
        named); a root spectrum without exactly one 0.
    NotAchievableError, IllConditionedError
        From the local (or stacked) :func:`designer.assign`, naming the agent.

    Notes
    -----
    Tree forms: O(Σ nᵢ³) for the distinct local gains, O(nnz) vectorised for
    the rest; 10⁶ double integrators take a few seconds (benchmarks/bench_team.py).

    Examples
    --------
    >>> import numpy as np
    >>> from designer.team import Team, double_integrator
    >>> from designer.team_design import team_formation
    >>> team = Team.homogeneous(double_integrator(damping=0.2), 5)
    >>> design = team_formation(team, np.exp(2j * np.pi * np.arange(5) / 5))
    >>> design.verification.converges, design.graph.graph.kind
    (True, 'star')
    >>> bool(design.graph.position_only.all())  # followers use their parent's position only
    True
    """
    team_ = as_team(team)
    tol = as_tolerance(tol)
    if topology not in TEAM_TOPOLOGIES:
        raise InvalidInputError(
            f"topology must be one of {', '.join(TEAM_TOPOLOGIES)}, got {topology!r}."
        )
    margin_ = topologies._margin(margin)
    f_vec = _formation(formation, team_.size)
    if topology == "custom":
        if parent is not None or root is not None or order is not None:
            raise InvalidInputError("parent=, root= and order= apply to the tree topologies.")
        return custom_team_design(team_, f_vec, eigenvalues, eigenvectors, tol)
    if eigenvectors is not None:
        raise InvalidInputError(
            f"eigenvectors= applies to topology='custom' only; the {topology} fixes its own."
        )
    if parent is not None and topology != "tree":
        raise InvalidInputError(f"parent= applies to topology='tree', not to {topology!r}.")
    if order is not None and topology != "line":
        raise InvalidInputError(f"order= applies to topology='line', not to {topology!r}.")
    p, r = _parent_for(topology, team_.size, parent, root, order)
    return _tree_design(team_, f_vec, p, r, eigenvalues, margin_, tol, topology, {})


@historical("team, f, groups", team="team", formation="f", groups="groups")
def team_hierarchical(
    team: Any,
    formation: Any,
    groups: Sequence[Sequence[int]],
    *,
    group_topology: str = "star",
    leader_topology: str = "star",
    eigenvalues: Any = None,
    margin: float = 1.0,
    tol: float = DEFAULT_TOL,
) -> TeamDesign:
    """Hierarchical synthesis for teams: a tree of trees (docs/theory.md §8, §12).

    Each group's first member is its leader; inside a group the members follow
    the leader (``group_topology="star"``) or each other in the listed order
    (``"line"``); the leaders follow the first group's leader the same way
    (``leader_topology``).  The result is one spanning tree, designed and
    verified by the tree closed form, so the leader level needs no separate
    design and Erratum 1 (the leaders' drift) cannot arise: every agent's own
    loop ``Aᵢ + Bᵢ Kᵢ`` already holds or cancels its drift.

    Parameters
    ----------
    team : Team, or AgentModel list
        The agents (:class:`designer.team.Team`).
    formation : (N,) array_like
        The formation ``f`` of the positions (the historical ``f=`` is still accepted).
    groups : list of lists of int
        A partition of the agents, 0-based; each group's first member is its leader.
    group_topology, leader_topology : {"star", "line"}
        Inside each group, and among the leaders: everyone follows the leader
        (``"star"``) or the previous one in the listed order (``"line"``).
    eigenvalues : optional
        As in :func:`team_formation` (tree forms).
    margin : float
        Scale of the default eigenvalues: every agent converges at least at this rate.
    tol : float
        Relative zero tolerance and the residual accepted as exact.

    Returns
    -------
    TeamDesign
        ``topology="hierarchical"``; ``structure`` has the groups, the leaders
        and the two topologies.

    Raises
    ------
    InvalidInputError
        Groups that are not a partition of the agents, an empty group, an
        unknown group/leader topology.
    """
    team_ = as_team(team)
    N = team_.size
    for name, value in (("group_topology", group_topology), ("leader_topology", leader_topology)):
        if value not in ("star", "line"):
            raise InvalidInputError(f"{name} must be 'star' or 'line', got {value!r}.")
    members = [np.asarray(list(g), dtype=np.int64) for g in groups]
    if not members or any(g.size == 0 for g in members):
        raise InvalidInputError("groups must be a non-empty list of non-empty agent lists.")
    flat = np.concatenate(members)
    if flat.size != N or not np.array_equal(np.sort(flat), np.arange(N)):
        raise InvalidInputError(
            f"groups must list every agent 0..{N - 1} exactly once (a partition), got "
            f"{flat.size} entries."
        )
    parent = np.full(N, -1, dtype=np.int64)
    for g in members:
        if group_topology == "star":
            parent[g[1:]] = g[0]
        else:
            parent[g[1:]] = g[:-1]
    leaders = np.array([g[0] for g in members], dtype=np.int64)
    if leader_topology == "star":
        parent[leaders[1:]] = leaders[0]
    else:
        parent[leaders[1:]] = leaders[:-1]
    tol = as_tolerance(tol)
    f_vec = _formation(formation, N)
    structure = {
        "groups": [g.tolist() for g in members],
        "leaders": leaders.tolist(),
        "group_topology": group_topology,
        "leader_topology": leader_topology,
    }
    return _tree_design(
        team_,
        f_vec,
        parent,
        int(leaders[0]),
        eigenvalues,
        topologies._margin(margin),
        tol,
        "hierarchical",
        structure,
    )
