"""Design from an allowed edge set: :func:`design_topology` (docs/theory.md §6).

The paper leaves this open: a spanning tree of the allowed graph in closed form
(docs/theory.md §4), then improved inside the allowed set by a certified convex model.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order

from .._checks import as_count
from .._compat import historical
from .._convex import (
    GainPattern,
    Infeasible,
    as_agents,
    as_pair_array,
    check_time_limit,
    inaccurate,
)
from .._linalg import power_of_two_scale
from ..design import FormationDesign, SolverStats
from ..errors import IllConditionedError, InvalidInputError
from ..graph import DEFAULT_TOL, graph_of
from ..verification import problem1_verification, rounding_bound
from ._common import (
    _choice,
    _dense,
    _diagonal_if_possible,
    _formation,
    _input_inverse,
    _is_real,
    _moderate,
    _positive,
    _representable,
    _tolerance,
)
from .certificates import CERTIFICATES, DESIGN_CERTIFICATE_NAMES, choose
from .dense import (
    _Certificate,
    _certificate_rate,
    _gershgorin_coordinates,
    _lyapunov_coordinates,
    _lyapunov_from,
    _solve_certified,
)
from .repair import _certificate_dict


def _tree_eigenvectors(f: np.ndarray, parent: np.ndarray, root: int, lam: np.ndarray) -> np.ndarray:
    """Eigenvectors of the tree closed form (docs/theory.md §4), in closed form.

    Column ``root`` is ``f``; column ``i`` (eigenvalue ``λ_i``) is supported on
    the subtree of ``i``: ``v[i] = 1`` and, parents first,
    ``v[c] = λ_c f_c v[p(c)] / (f_{p(c)} (λ_c − λ_i))`` — row ``c`` of
    ``(M − λ_i I) v = 0``.  Needs ``λ_c ≠ λ_i`` for every descendant ``c``.
    """
    n = f.size
    order = breadth_first_order(
        sp.csr_array(
            (np.ones(n - 1), (parent[parent >= 0], np.flatnonzero(parent >= 0))), shape=(n, n)
        ),
        root,
        directed=True,
        return_predecessors=False,
    )
    V = np.zeros((n, n), dtype=np.complex128)
    V[:, root] = f
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(n)
    for i in order[1:]:
        V[i, i] = 1.0
        for c in order[position[i] + 1 :]:
            p = parent[c]
            if V[p, i] != 0:
                V[c, i] = lam[c] * f[c] * V[p, i] / (f[p] * (lam[c] - lam[i]))
    return V


#: what design_topology optimises (docs/convex.md)
OBJECTIVES = ("gain", "margin", "links", "cost")
#: the objectives only the sparse certificate offers
SPARSE_OBJECTIVES = ("links", "cost")


def _link_costs(
    link_cost: Any, allowed_edges: Any, edges: np.ndarray, f: np.ndarray, n: int
) -> np.ndarray:
    """One cost per edge of ``edges`` (source, target): given per allowed edge, or distances."""
    pairs = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if link_cost is None:
        return np.asarray(np.abs(f[pairs[:, 0]] - f[pairs[:, 1]]), dtype=np.float64)
    if allowed_edges is None:
        raise InvalidInputError(
            "link_cost needs allowed_edges: one cost per allowed edge, in the same order."
        )
    given = list(allowed_edges)
    try:
        cost = np.asarray(link_cost, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"link_cost must be a list of numbers, got {link_cost!r}.") from err
    if cost.size != len(given):
        raise InvalidInputError(
            f"link_cost has {cost.size} value(s) for {len(given)} allowed edge(s): give one "
            "cost per allowed edge, in the same order."
        )
    if not np.all(np.isfinite(cost)) or np.any(cost < 0):
        raise InvalidInputError("link_cost must be finite and nonnegative (a cost per edge).")
    # the pairs were validated by as_pairs already
    raw = np.asarray([(int(s_), int(t_)) for s_, t_ in given], dtype=np.int64).reshape(-1, 2)
    keys = raw[:, 1] * n + raw[:, 0]
    unique, inverse = np.unique(keys, return_inverse=True)
    smallest = np.full(unique.size, np.inf)
    np.minimum.at(smallest, inverse, cost)
    return np.asarray(smallest[np.searchsorted(unique, pairs[:, 1] * n + pairs[:, 0])])


def _grouped(
    diagonal: Any,
    formation: np.ndarray,
    edges: np.ndarray,
    parent: np.ndarray,
    order: np.ndarray,
    root: int,
    certificate: str,
    *,
    groups: Any,
    group_size: Any,
    objective: str,
    rounds: int,
    alpha: float,
    tol: float,
    time_limit: float,
    engine: Any,
) -> FormationDesign:
    """Checks of the grouped design's options, then :func:`.grouped.design_by_groups`."""
    from ..agents import Agents
    from .grouped import design_by_groups

    if groups is not None and group_size is not None:
        raise InvalidInputError("give groups or group_size, not both.")
    if not isinstance(diagonal, Agents) or not diagonal.is_diagonal:
        raise InvalidInputError(
            "a design by groups needs agents with their own scalar inputs (a, b vectors, or "
            "diagonal A and B): it uses the sparse certificate."
        )
    if certificate != "sparse_gershgorin":
        raise InvalidInputError(
            f"a design by groups uses certificate 'sparse_gershgorin' (or 'auto'), got "
            f"{certificate!r}."
        )
    if objective != "gain" or rounds != 1:
        raise InvalidInputError(
            f"a design by groups minimises the gain in one round per group (objective 'gain', "
            f"rounds 1), got objective {objective!r}, rounds {rounds}."
        )
    size = None
    if group_size is not None:
        size = as_count("group_size", group_size)
        if size < 2:
            raise InvalidInputError(f"group_size must be at least 2, got {size}.")
    pairs = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    return design_by_groups(
        diagonal, formation, formation / power_of_two_scale(formation), pairs[:, 0],
        pairs[:, 1], parent, order, root, groups=groups, group_size=size, alpha=alpha,
        tol=tol, time_limit=time_limit, engine=engine,
    )  # fmt: skip


@historical("a_or_A, b_or_B, f", agents="a_or_A, b_or_B", formation="f")
def design_topology(
    agents: Any,
    formation: Any,
    *,
    allowed_edges: Any = None,
    forbidden_edges: Any = None,
    alpha: float = 0.5,
    objective: str = "gain",
    certificate: str = "auto",
    max_gain: float | None = None,
    root: int | None = None,
    rounds: int = 1,
    link_cost: Any = None,
    groups: Any = None,
    group_size: int | None = None,
    engine: Any = None,
    tol: float = DEFAULT_TOL,
    time_limit: float = 30.0,
) -> FormationDesign:
    """A formation gain whose graph uses only allowed edges (docs/theory.md §6).

    1. A breadth-first spanning tree of the allowed graph from a root that
       reaches every node (:func:`designer.topologies.spanning_tree`); none
       means no design exists.
    2. The tree closed form (docs/theory.md §4) with eigenvalue ``−alpha (1 + depth)`` at
       each node: distinct along every root path, so the start is
       diagonalizable, its eigenvectors are known in closed form, and it
       certifiably decays at twice the rate ``alpha``.
    3. The certified model of :func:`convex_repair` over every allowed entry
       (and the diagonal), with the start's coordinates: ``objective="gain"``
       minimises ``‖F‖_F`` at decay rate ``alpha``; ``objective="margin"``
       maximises the certified rate subject to ``‖F‖_F ≤ max_gain`` (default:
       the start's gain).  ``rounds > 1`` re-centres the certificate on the
       previous answer (its eigenvectors, or its Lyapunov ``P``) and re-solves,
       keeping the best.

    Parameters
    ----------
    agents : Agents, (a, b) or (A, B)
        The agents (a pair, a mapping or an :class:`Agents`,
        :func:`designer.as_agents`); ``B`` square and invertible (every agent
        has its own input).  The historical form ``design_topology(a, b, f, …)``
        is still accepted.
    formation : (n,) array_like
        The formation ``f``.
    allowed_edges : iterable of (source, target), optional
        Edges the design may use (default: every pair).
    forbidden_edges : iterable of (source, target), optional
        Removed from the allowed set.
    alpha : float
        Decay rate to certify (every objective but ``"margin"``), or the floor
        of the start's rate.
    objective : {"gain", "margin", "links", "cost"}
        What the certified model optimises (docs/convex.md, "Objectives"):

        - ``"gain"``: the smallest ``‖F‖_F`` at decay rate ``alpha``;
        - ``"margin"``: the largest certified rate with ``‖F‖_F ≤ max_gain``
          (default: the spanning-tree start's gain);
        - ``"links"`` (sparse certificate): the fewest links at rate
          ``alpha`` — reweighted ℓ1 (``REWEIGHT_ROUNDS`` solves with weights
          ``1 / (|Fₑ| + ε)``), then the smallest gain on the links kept;
        - ``"cost"`` (sparse certificate): the cheapest links at rate
          ``alpha``, ``min Σₑ costₑ |Fₑ|`` with ``link_cost``.

        ``"links"`` and ``"cost"`` also take ``max_gain`` as a bound on ``‖F‖_F``.
    certificate : {"auto", "sparse_gershgorin", "gershgorin", "lyapunov", "lyapunov_diagonal"}
        The stability certificate (``designer.optimize.certificates``):
        ``"auto"`` is ``"sparse_gershgorin"`` for scalar agents above 30 (and
        for the objectives ``"links"`` and ``"cost"``), else ``"gershgorin"``;
        ``"lyapunov_diagonal"`` is a diagonal Lyapunov ``P`` in the sparse
        coordinates, alternated with the gain for ``rounds`` (O(edges + n),
        scalar agents; docs/theory.md §5).
    max_gain : float, optional
        ``"margin"``: bound on ``‖F‖_F``; ``"links"``, ``"cost"``: an optional bound.
    root : int, optional
        Preferred root of the spanning tree.
    rounds : int
        Certificate re-centring rounds (1: none).
    link_cost : array_like, optional
        ``"cost"`` only: one nonnegative cost per edge of ``allowed_edges``,
        in its order (a repeated edge keeps its smallest cost); default the
        distance ``|f_source − f_target|`` of each allowed edge.
    groups : list of lists of int, optional
        Design by groups (sparse certificate, objective ``"gain"``): a
        partition of the agents, each group's first agent its leader and
        ``groups[0][0]`` the global root.  Each group is designed on the
        allowed edges inside it, its leader listening to an allowed agent of
        an earlier group; the groups run concurrently on ``engine``, and the
        whole returned design is verified as one (docs/convex.md, "Groups").
    group_size : int, optional
        Instead of ``groups``: the breadth-first spanning tree cut into
        connected groups of about this many agents.
    engine : None, "serial", Executor, dask.distributed.Client or str, optional
        Where the groups run (:func:`designer.parallel.run_tasks`): default a
        process pool, or the Dask scheduler named by ``FORMATION_DASK_ADDRESS``
        when it is set.
    tol, time_limit : float

    Returns
    -------
    FormationDesign
        ``topology="designed"``, ``structure={"kind": "dense"}``, the
        eigenvalues and eigenvectors from an eigen-solve of the returned closed
        loop; ``extras`` holds ``solver`` (the final :class:`SolverStats`),
        ``solves``, ``certificate`` (as in :func:`convex_repair`, recomputed on
        the returned numbers), ``start`` (the spanning tree: ``parent``,
        ``root``, ``eigenvalues``, ``gain_norm``), ``gain_norm`` and
        ``objective``.  When the optimised gain fails the exact checks (never
        expected), the certified tree start is returned with a note.

    Raises
    ------
    InfeasibleDesignError
        The allowed graph has no spanning tree: ``details["nodes"]`` names the
        nodes the best root cannot reach.
    InvalidInputError
        Shapes, unknown objective / certificate, ``B`` not square invertible,
        ``f`` zero on a node the tree needs as a parent.

    Notes
    -----
    The tree is O(n + |E|); the model has one unknown per allowed entry and is
    built as in :func:`convex_repair` (O(n² p)).  Gershgorin scales to
    n ≈ 100 with sparse allowed sets (the tree's eigenvectors are supported on
    subtrees, so the certificate map stays sparse); the Lyapunov LMI to n ≈ 40
    (real ``f``).  Re-centring rounds rebuild the model (see
    :func:`convex_repair`).  The allowed edges constrain the gain's pattern —
    what the agents exchange; with a coupled ``A`` the closed loop also shows
    the physical coupling (docs/theory.md §1).

    Examples
    --------
    >>> import numpy as np
    >>> from designer import design_topology
    >>> ring = [(i, (i + 1) % 6) for i in range(6)] + [((i + 1) % 6, i) for i in range(6)]
    >>> d = design_topology(np.zeros(6), np.ones(6), np.ones(6), allowed_edges=ring)
    >>> set(d.graph.edges) <= set(ring), d.verification.converges
    (True, True)
    """
    from ..topologies import gain_from_closed_loop, spanning_tree, tree

    tol = _tolerance(tol)
    time_limit = check_time_limit(time_limit)
    objective = _choice("objective", objective, OBJECTIVES)
    certificate = _choice("certificate", certificate, DESIGN_CERTIFICATE_NAMES)
    alpha_ = _positive("alpha", alpha)
    assert alpha_ is not None
    bound = _positive("max_gain", max_gain, allow_none=True)
    if isinstance(rounds, bool) or not isinstance(rounds, int) or rounds < 1:
        raise InvalidInputError(f"rounds must be a positive integer, got {rounds!r}.")
    agents = as_agents(agents)
    n = agents.n
    m = agents.n if agents.is_diagonal else agents.B.shape[1]  # type: ignore[union-attr]
    if m != n:
        raise InvalidInputError(
            f"design_topology needs every agent to have its own input (B square, n×n), got B "
            f"of shape {agents.B.shape}."  # type: ignore[union-attr]
        )
    diagonal = _diagonal_if_possible(agents)
    kind = choose(certificate, n, diagonal.is_diagonal)
    if (groups is not None or group_size is not None) and certificate == "auto":
        if diagonal.is_diagonal:
            kind = CERTIFICATES["sparse_gershgorin"]
    if objective in SPARSE_OBJECTIVES and kind.name != "sparse_gershgorin":
        if certificate != "auto" or not diagonal.is_diagonal:
            raise InvalidInputError(
                f"objective {objective!r} needs certificate 'sparse_gershgorin' (agents with "
                f"their own scalar inputs), got certificate {certificate!r}"
                + ("" if diagonal.is_diagonal else " and coupled agents")
                + ". Use objective 'gain' or 'margin' otherwise."
            )
        kind = CERTIFICATES["sparse_gershgorin"]
    if link_cost is not None and objective != "cost":
        raise InvalidInputError(
            f"link_cost is used by objective 'cost' only, got objective {objective!r}."
        )
    if kind.sparse:
        agents = diagonal
    if kind.needs_diagonal_agents and not agents.is_diagonal:
        raise InvalidInputError(
            f"certificate {kind.name!r} needs agents with their own scalar inputs (a, b "
            "vectors, or diagonal A and B); use certificate='gershgorin' or 'lyapunov' for "
            "coupled agents (small n)."
        )
    certificate = kind.name
    formation = _formation(formation, n)
    if allowed_edges is None:
        ii, jj = np.nonzero(~np.eye(n, dtype=bool))
        allowed = np.stack([jj, ii], axis=1).astype(np.int64)
    else:
        allowed = as_pair_array("allowed_edges", allowed_edges, n)
    removed = as_pair_array("forbidden_edges", forbidden_edges, n)
    # (k, 2) arrays, not lists of tuples: 6·10⁵ allowed edges at n = 10⁵
    edges = allowed[~np.isin(allowed[:, 1] * n + allowed[:, 0], removed[:, 1] * n + removed[:, 0])]
    costs = None
    if objective == "cost":
        costs = _link_costs(link_cost, allowed_edges, edges, formation, n)

    parent, tree_root = spanning_tree(n, edges, root=root)
    depth = np.zeros(n, dtype=np.int64)
    order = breadth_first_order(
        sp.csr_array(
            (np.ones(n - 1), (parent[parent >= 0], np.flatnonzero(parent >= 0))), shape=(n, n)
        ),
        tree_root,
        directed=True,
        return_predecessors=False,
    )
    for i in order[1:]:
        depth[i] = depth[parent[i]] + 1
    lam0 = (-alpha_ * (1.0 + depth)).astype(np.complex128)
    lam0[tree_root] = 0.0
    if groups is not None or group_size is not None:
        return _grouped(
            diagonal, formation, edges, parent, order, tree_root, kind.name,
            groups=groups, group_size=group_size, objective=objective, rounds=rounds,
            alpha=alpha_, tol=tol, time_limit=time_limit, engine=engine,
        )  # fmt: skip
    start = tree(formation, parent, lam0, root=tree_root)
    if kind.name == "lyapunov_diagonal":
        from .lyapunov_design import design_lyapunov_diagonal

        pairs = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        return design_lyapunov_diagonal(
            agents, formation, formation / power_of_two_scale(formation),
            pairs[:, 0], pairs[:, 1], parent, tree_root, lam0, start.closed_loop,
            alpha=alpha_, objective=objective, max_gain=bound, rounds=rounds, tol=tol,
            time_limit=time_limit,
        )  # fmt: skip
    if kind.sparse:
        from .sparse_design import design_sparse

        pairs = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        return design_sparse(
            agents, formation, formation / power_of_two_scale(formation),
            pairs[:, 0], pairs[:, 1], parent, tree_root, depth, lam0, start.closed_loop,
            alpha=alpha_, objective=objective, max_gain=bound, rounds=rounds, tol=tol,
            time_limit=time_limit, link_cost=costs,
        )  # fmt: skip
    A, B = (np.asarray(x) for x in agents.dense())
    M0: np.ndarray = _dense(start.closed_loop).astype(np.complex128)
    F0 = _dense(gain_from_closed_loop(agents, start.closed_loop))
    for what, X in (("A", A), ("B", B), ("the spanning-tree start's gain", F0)):
        _moderate(what, X)

    real_model = _is_real(A, B, formation)
    # only f's direction matters (M f = 0): the model uses f scaled exactly by a power of two
    f_model = formation / power_of_two_scale(formation)
    f_model = f_model.real.astype(np.complex128) if real_model else f_model
    f_check = formation.real.astype(np.complex128) if real_model else formation
    if real_model:
        A, B, M0, F0 = A.real, B.real, M0.real, F0.real
    solve_b, _ = _input_inverse(B)
    with np.errstate(over="ignore"):
        rhs = -solve_b(_representable(A @ f_model))
    free = np.eye(n, dtype=bool)
    free[edges[:, 1], edges[:, 0]] = True
    free |= np.abs(F0) > 0
    pattern = GainPattern.build(free, f_model, rhs, complex_model=not real_model)
    if certificate == "gershgorin":
        V0 = _tree_eigenvectors(f_model, parent, tree_root, lam0)
        cert = _gershgorin_coordinates(V0, f_model)
    else:
        cert = _lyapunov_coordinates(M0.astype(np.complex128), f_model, alpha_)
    F0_norm = float(np.linalg.norm(F0))
    budget = bound if bound is not None else F0_norm
    start_info = {
        "parent": parent,
        "root": int(tree_root),
        "eigenvalues": lam0,
        "gain_norm": F0_norm,
    }

    solves: list[SolverStats] = []
    best: tuple[float, np.ndarray, _Certificate, SolverStats] | None = None
    for round_ in range(rounds):
        try:
            x, cert_used, stats, round_solves, _ = _solve_certified(
                pattern, cert, A, B, F0, f_model, alpha_, "rows", time_limit, 0,
                reference=None, objective="change" if objective == "gain" else "margin",
                max_gain=budget,
            )  # fmt: skip
        except Infeasible as err:
            solves.append(err.stats)
            break
        solves += round_solves
        if inaccurate(stats):
            break  # a stopped solver is reported (improved: False), never used
        F_x = pattern.gain(x)
        score = (
            float(np.linalg.norm(F_x))
            if objective == "gain"
            else -_certificate_rate(cert_used, A + B @ F_x, "rows")[0]
        )
        if best is None or score < best[0]:
            best = (score, x, cert_used, stats)
        if round_ + 1 < rounds:
            M_x = A + B @ F_x
            try:
                if certificate == "gershgorin":
                    _, Vx = np.linalg.eig(M_x)
                    cert = _gershgorin_coordinates(Vx, f_model)
                else:
                    Q = cert_used.data["basis"]
                    cert = _lyapunov_from(Q, Q.conj().T @ M_x @ Q, alpha_)
            except (IllConditionedError, InvalidInputError):
                break

    notes: list[str] = [
        f"designed on {len(edges)} allowed edge(s) from a spanning tree rooted at {tree_root} "
        f"({certificate}, objective {objective})"
    ]

    def verified(F_: np.ndarray) -> tuple[np.ndarray, Any]:
        """``A + B F`` of a gain that may be returned, and Problem 1 checked on it (with
        its rounding): never on a closed form the gain was designed from."""
        M_ = A + B @ F_
        return M_, problem1_verification(
            M_,
            f_check,
            is_real=real_model,
            tol=tol,
            notes=tuple(notes),
            rounding=rounding_bound(agents, A, B, F_, M_),
        )

    chosen: tuple[np.ndarray, np.ndarray, dict[str, Any], SolverStats | None, Any] | None = None
    if best is not None:
        _, x, cert_used, stats = best
        F_hat = pattern.gain(x)
        F_hat = pattern.gain(x, drop=1e-9 * max(1.0, float(np.abs(F_hat).max())))
        M_hat, checked = verified(F_hat)
        rate, parts = _certificate_rate(cert_used, M_hat, "rows")
        rate_ok = objective == "margin" or rate >= alpha_ * (1 - 1e-6)
        if checked[0].converges and rate > 0 and rate_ok:
            cert_dict = _certificate_dict(cert_used, alpha_, rate, parts, "rows", 0)
            chosen = (F_hat, M_hat, cert_dict, stats, checked)
        else:
            notes.append(
                f"the optimised gain failed the exact check (certified rate {rate:.3g}, "
                f"converges {checked[0].converges}); returning the spanning-tree start"
            )
    else:
        last = solves[-1].status if solves else "not solved"
        notes.append(
            f"the certified model gave no solution (Clarabel status {last!r}); returning the "
            "spanning-tree start (improved: False)"
        )
    chosen_ok = chosen is not None
    if chosen is None:
        # A + B F₀ of the returned gain, not the tree's closed form M₀: a drift |aᵢ| ≫ |λ|
        # cannot be cancelled in floating point
        M_start, checked = verified(F0)
        rate, parts = _certificate_rate(cert, M_start, "rows")
        cert_dict = _certificate_dict(cert, alpha_, rate, parts, "rows", 0)
        chosen = (F0, M_start, cert_dict, solves[-1] if solves else None, checked)
    F_hat, M_hat, cert_dict, stats_final, (verification, lam, vecs) = chosen
    return FormationDesign(
        problem="scalable",
        topology="designed",
        agents=agents,
        formation=formation,
        gain=F_hat,
        closed_loop=M_hat,
        eigenvalues=lam,
        eigenvectors=vecs,
        block_sizes=(1,) * n,
        graph=graph_of(M_hat, F_hat, tol=tol),
        verification=verification,
        structure={"kind": "dense"},
        extras={
            "solver": stats_final,
            "solves": tuple(solves),
            "certificate": cert_dict,
            "start": start_info,
            "objective": objective,
            "gain_norm": float(np.linalg.norm(F_hat)),
            "allowed_edges": len(edges),
            "improved": chosen_ok,
            "time_limit": time_limit,
        },
    )
