"""Problems 2 and 3: rigid formation and circular motion, two leaders (docs/theory.md §3).

- :func:`rigid_formation` — Problem 2, ``x → c·1 + d f e^{jθ}``: the 2-rooted
  eigenstructure of eq. (2rooted) plus the leaders' distance law ``r(x₀, x₁)``
  (Section VI.A).
- :func:`circular_motion` — Problem 3, ``x → c·1 + c' f e^{jbt}``, optionally
  encircling a static target appended as an extra agent (Section VI.B, VII).

With leaders ``l₀, l₁`` and ``μ`` the formation's eigenvalue (0 for Problem 2,
``jb`` for Problem 3) every follower ``i`` obeys
``ẋᵢ = λᵢ xᵢ + αᵢ x_{l₀} + βᵢ x_{l₁}`` with ``α + β + λ = 0`` (``M 1 = 0``) and
``α f_{l₀} + β f_{l₁} + λ fᵢ = μ fᵢ`` (``M f = μ f``); the leaders' 2×2 block
``K`` has eigenvalues ``0`` and ``μ`` with eigenvectors ``(1, 1)`` and
``(f_{l₀}, f_{l₁})``.  This is exactly the closed loop that eq. (2rooted) and the
paper's target-encircling eigenstructure produce (Theorem 2).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_tolerance, as_vector, dense, is_sparse
from ._compat import historical
from ._linalg import (
    divide_exactly,
    power_of_two_scale,
    safe_norm,
)
from .agents import Agents, as_agents
from .design import FormationDesign, Problem, Verification
from .errors import InvalidInputError
from .formations import _formation_vector
from .graph import DEFAULT_TOL, Graph, zero_threshold
from .small_closed_forms import RIGID_NOTE, small_two_leaders
from .structural_checks import (
    _diagonal,
    _eigensolve_guard,
    _entries,
    _finite_left,
    _formation_check,
    _mismatch,
    _realization_note,
    _rounding_note,
    realize_checked,
)
from .topologies import (
    ZERO_FORMATION,
)

__all__ = ["rigid_formation", "circular_motion", "rigid_vector_field", "RigidControl"]

#: eigenvector matrices of two-leader designs are stored densely up to this many agents
DENSE_EIGENVECTORS_MAX = 2048


# ---------------------------------------------------------------------------
# Problems 2 and 3: two leaders


def _follower_eigenvalues(eigenvalues: Any, N: int, mu: complex, what: str) -> np.ndarray:
    """Eigenvalues of the ``N − 2`` followers (given alone, or after ``0, μ`` in a full list)."""
    if eigenvalues is None:
        return np.full(N - 2, -1.0, dtype=np.complex128)
    vec = as_vector("eigenvalues", eigenvalues).astype(np.complex128)
    if vec.size == N:
        if vec[0] != 0 or vec[1] != mu:
            raise InvalidInputError(
                f"a full eigenvalue list for the {what} starts with 0 and {mu:.6g} (the "
                f"formation's eigenvalues), got {vec[0]:.6g} and {vec[1]:.6g}; or pass only the "
                f"{N - 2} followers' eigenvalues."
            )
        return vec[2:]
    if vec.size == N - 2:
        return vec
    raise InvalidInputError(
        f"eigenvalues must list the {N - 2} followers' eigenvalues (or all {N}, starting with "
        f"0 and {mu:.6g}), got {vec.size}."
    )


def _two_leader_loop(
    f: np.ndarray, leaders: tuple[int, int], mu: complex, lam: np.ndarray
) -> tuple[sp.csr_array, np.ndarray]:
    """The two-leader closed loop (module docstring) and its follower indices. O(n)."""
    n = f.size
    l0, l1 = leaders
    f0, f1 = f[l0], f[l1]
    is_follower = np.ones(n, dtype=bool)
    is_follower[[l0, l1]] = False
    followers = np.flatnonzero(is_follower)
    fi = f[followers]
    beta = ((mu - lam) * fi + lam * f0) / (f1 - f0)
    alpha = -lam - beta
    # leaders: K = [[1, f0], [1, f1]] diag(0, μ) [[1, f0], [1, f1]]⁻¹
    K = (mu / (f1 - f0)) * np.array([[-f0, f0], [-f1, f1]], dtype=np.complex128)
    # three entries per follower row (itself and the two leaders), two per leader row;
    # padded to three columns per row, sorted within rows, then the pads dropped
    cols = np.full((n, 3), n, dtype=np.int64)
    vals = np.zeros((n, 3), dtype=np.complex128)
    cols[followers] = np.column_stack(
        [followers, np.full_like(followers, l0), np.full_like(followers, l1)]
    )
    vals[followers] = np.column_stack([lam, alpha, beta])
    cols[[l0, l1], :2] = [[l0, l1], [l0, l1]]
    vals[[l0, l1], :2] = K
    within = np.argsort(cols, axis=1, kind="stable")
    cols = np.take_along_axis(cols, within, axis=1)
    vals = np.take_along_axis(vals, within, axis=1)
    keep = cols < n
    indptr = np.concatenate(([0], np.cumsum(keep.sum(axis=1))))
    M = sp.csr_array((vals[keep], cols[keep], indptr), shape=(n, n))
    M.eliminate_zeros()
    return M, followers


def _two_leader_eigenvectors(
    f: np.ndarray, leaders: tuple[int, int], followers: np.ndarray
) -> np.ndarray | None:
    """``V = [1, f, e_followers]`` (eq. (2rooted)), dense, for modest ``n``."""
    n = f.size
    if n > DENSE_EIGENVECTORS_MAX:
        return None
    V = np.zeros((n, n), dtype=np.complex128)
    V[:, 0] = 1.0
    V[:, 1] = f
    V[followers, 2 + np.arange(followers.size)] = 1.0
    return V


def _verify_two_leaders(
    M: sp.csr_array | np.ndarray,
    M0: sp.csr_array,
    graph: Graph,
    f: np.ndarray,
    leaders: tuple[int, int],
    mu: complex,
    tol: float,
    real: bool,
    problem: Problem,
    rounding: sp.csr_array | np.ndarray,
) -> tuple[Verification, np.ndarray | None]:
    """Problems 2/3 by structure: leader block ``K`` closed, followers read only the leaders.

    In the order (leaders, followers) ``M`` is block lower triangular with a
    2×2 leader block and a diagonal follower block, so its spectrum is
    ``eig(K) ∪ {M[i, i]}``; ``eig(K)`` is computed in closed form.
    """
    n = f.size
    l0, l1 = leaders
    rows, cols, vals = _entries(M)
    thr = zero_threshold(M, tol)
    big = np.abs(vals) > thr
    is_leader = np.zeros(n, dtype=bool)
    is_leader[[l0, l1]] = True
    allowed = np.where(is_leader[rows], is_leader[cols], (cols == rows) | is_leader[cols])
    off_pattern = big & ~allowed
    tiny = ~big & ~allowed & (vals != 0)
    dense_K = np.zeros((2, 2), dtype=np.complex128)
    in_block = np.flatnonzero(is_leader[rows] & is_leader[cols])
    np.add.at(
        dense_K,
        ((rows[in_block] == l1).astype(int), (cols[in_block] == l1).astype(int)),
        vals[in_block],
    )
    # the 2×2 block's eigenvalues in closed form, on K scaled by a power of two (no
    # overflow of tr² when a huge drift left rounding garbage in the leaders' rows)
    k_scale = power_of_two_scale(dense_K)
    K_unit = divide_exactly(dense_K, k_scale)
    tr = K_unit[0, 0] + K_unit[1, 1]
    det = K_unit[0, 0] * K_unit[1, 1] - K_unit[0, 1] * K_unit[1, 0]
    disc = np.sqrt(tr * tr - 4 * det)
    with np.errstate(over="ignore"):
        eig_K = np.array([(tr + disc) / 2, (tr - disc) / 2]) * k_scale
    want = np.array([0.0, mu])
    # the marginal eigenvalues 0 and μ are held to tol on the scale of the designed leader
    # block (not of all of M: fast followers would let a positive "0" of the leaders pass,
    # review F1's pattern); the exact K of the returned gain is within K_spread of eig_K
    K0 = (
        dense(M0[[l0, l1]][:, [l0, l1]])
        if is_sparse(M0)
        else np.asarray(M0)[np.ix_([l0, l1], [l0, l1])]
    )
    thr_K = tol * max(1.0, abs(mu), float(np.abs(K0).max()))
    match = min(
        max(abs(eig_K[0] - want[0]), abs(eig_K[1] - want[1])),
        max(abs(eig_K[1] - want[0]), abs(eig_K[0] - want[1])),
    )
    diag = _diagonal(M)
    follower_diag = diag[~is_leader]
    margin = float(-follower_diag.real.max()) if follower_diag.size else float("inf")
    notes: list[str] = []
    method = "structure"
    if tiny.any() and not is_sparse(M):
        guard, note = _eigensolve_guard(np.asarray(M), [0.0, mu])
        margin = min(margin, guard)
        method = "structure+eigensolve"
        notes.append(note)
    ones = np.ones(n, dtype=np.complex128)
    M_norm = safe_norm(M)
    res_ones, spread_ones = _formation_check(M, rounding, ones, M_norm=M_norm)
    res_f, spread_f = _formation_check(M, rounding, f, mu, M_norm=M_norm)
    formation_residual = max(res_ones, res_f)
    structure_ok = not off_pattern.any() and match <= thr_K
    if off_pattern.any():
        notes.append("a follower listens to another follower, or a leader to a follower")
    if match > thr_K:
        notes.append(f"the leaders' block has eigenvalues {eig_K[0]:.6g}, {eig_K[1]:.6g}")
    if not margin > 0:
        notes.append("some follower's eigenvalue has Re ≥ 0: the formation is not reached")
    if formation_residual > tol:
        notes.append(f"residual of M 1 = 0, M f = μ f: {formation_residual:.2e}")
    if problem == "rigid":
        two_rooted = graph.is_k_rooted([l0, l1])
        if not two_rooted:
            notes.append("the graph is not 2-rooted with roots at the two leaders")
        notes.append(RIGID_NOTE)
        structure_ok = structure_ok and two_rooted
    # the exact A + B F: followers' eigenvalues within the diagonal rounding, the leaders'
    # 2×2 block within κ(T)·‖E_K‖ (Bauer–Fike, T = [[1, f_l0], [1, f_l1]] its eigenvectors)
    diag_error = np.abs(_diagonal(rounding))
    spread = float(diag_error[~is_leader].max()) if n > 2 else 0.0
    e_rows, e_cols, e_vals = _entries(rounding)
    in_K = is_leader[e_rows] & is_leader[e_cols]
    T_K = np.array([[1.0, f[l0]], [1.0, f[l1]]], dtype=np.complex128)
    T_K = T_K / np.abs(T_K).max(axis=0)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        kappa = float(np.linalg.cond(T_K))
    K_spread = kappa * safe_norm(e_vals[in_K]) if np.isfinite(kappa) else float("inf")
    f_spread = max(spread_ones, spread_f)
    certified = (
        margin > spread and match + K_spread <= thr_K and formation_residual + f_spread <= tol
    )
    if structure_ok and margin > 0 and formation_residual <= tol and not certified:
        _rounding_note(max(spread, K_spread, f_spread), "eigenvalues, relative M f", notes)
    converges = bool(structure_ok and margin > 0 and formation_residual <= tol and certified)
    # left eigenvectors live on the leaders: rows of [[1, f_l0], [1, f_l1]]⁻¹, in closed form
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        Y = np.array([[f[l1], -f[l0]], [-1.0, 1.0]], dtype=np.complex128) / (f[l1] - f[l0])
    left: np.ndarray | None = None
    if np.all(np.isfinite(Y)):
        left = np.zeros((2, n), dtype=np.complex128)
        left[:, [l0, l1]] = Y
    else:
        _finite_left(Y[0], notes)
    mismatch = _mismatch(M, M0)
    _realization_note(mismatch, tol, notes)
    verification = Verification(
        converges=converges,
        margin=margin,
        residual=mismatch,
        formation_residual=formation_residual,
        condition=None,
        is_real=real,
        tolerance=tol,
        method=method,
        left_eigenvector=None if problem == "rigid" or left is None else left[0],
        notes=tuple(notes),
    )
    return verification, left


def _require_distinct(f: np.ndarray, i: int, j: int, why: str) -> None:
    if abs(f[i] - f[j]) <= ZERO_FORMATION * float(np.abs(f).max()):
        raise InvalidInputError(
            f"f[{i}] = f[{j}] ({f[i]:.6g}): {why}; choose a formation whose agents {i} and {j} "
            "are at different places.",
            nodes=[i, j],
        )


@dataclass(frozen=True, eq=False)
class RigidControl:
    """The nonlinear rigid-formation control of Section VI.A, eq. (rigidformation_control).

    ``u(x) = F x + B⁻¹ [r(x₀, x₁); 0]`` with the leaders' distance law
    ``r(x₀,x₁) = ((x₁−x₀)(|x₁−x₀|² − d²|f₁−f₀|²), (x₀−x₁)(|x₀−x₁|² − d²|f₀−f₁|²))``
    (docs/theory.md §3).  Calling the object evaluates ``u``; :meth:`vector_field` gives
    ``ẋ = A x + B u(x) = M x + [r; 0]`` for an ODE solver.

    Attributes
    ----------
    gain : ndarray or scipy.sparse array
    closed_loop : ndarray or scipy.sparse array
        The linear part ``M = A + B F``.
    agents : Agents
    formation : ndarray
    size : float
        ``d``.
    leaders : tuple of int
        ``(0, 1)``.
    """

    gain: np.ndarray | sp.sparray
    closed_loop: np.ndarray | sp.sparray
    agents: Agents
    formation: np.ndarray
    size: float
    leaders: tuple[int, int] = (0, 1)

    @property
    def leader_distance(self) -> float:
        """The distance the leaders converge to: ``d |f₁ − f₀|``."""
        l0, l1 = self.leaders
        return float(self.size * abs(self.formation[l1] - self.formation[l0]))

    def leader_law(self, x0: complex, x1: complex) -> tuple[complex, complex]:
        """``r(x₀, x₁)``: pulls the leaders to distance ``d |f₁ − f₀|``, keeps their direction."""
        target = self.leader_distance**2
        gap = x1 - x0
        push = abs(gap) ** 2 - target
        return gap * push, -gap * push

    def _leader_input(self, x: np.ndarray) -> np.ndarray:
        l0, l1 = self.leaders
        r0, r1 = self.leader_law(x[l0], x[l1])
        e = np.zeros(x.shape[0], dtype=np.complex128)
        e[l0], e[l1] = r0, r1
        return e

    def __call__(self, x: Any) -> np.ndarray:
        """The control ``u(x) = F x + B⁻¹ [r(x₀, x₁); 0]``."""
        state = np.asarray(x, dtype=np.complex128)
        e = self._leader_input(state)
        if self.agents.is_diagonal:
            assert self.agents.b is not None
            correction = e / self.agents.b
        else:
            assert self.agents.B is not None
            correction = np.linalg.solve(self.agents.B, e)
        return np.asarray(self.gain @ state, dtype=np.complex128) + correction

    def vector_field(self, x: Any) -> np.ndarray:
        """``ẋ = A x + B u(x) = M x + [r(x₀, x₁); 0]`` (complex state, shape (n,))."""
        state = np.asarray(x, dtype=np.complex128)
        return np.asarray(self.closed_loop @ state, dtype=np.complex128) + self._leader_input(state)


def _square_inputs(agents: Agents, what: str) -> None:
    if not agents.is_diagonal:
        assert agents.B is not None
        if agents.B.shape[0] != agents.B.shape[1]:
            raise InvalidInputError(
                f"the {what} needs one input per agent (B square and invertible), got B of "
                f"shape {agents.B.shape}."
            )


@historical("a, b, f, d", agents="a, b", formation="f", size="d")
def rigid_formation(
    agents: Any,
    formation: Any,
    size: float,
    *,
    eigenvalues: Any = None,
    tol: float = DEFAULT_TOL,
) -> FormationDesign:
    """Design a rigid formation of size ``d`` (Problem 2, Section VI.A).

    Step (i): the 2-rooted eigenstructure of eq. (2rooted) — eigenvalue 0 twice
    with eigenvectors ``1`` and ``f``, the unit vectors ``e_i`` for the
    followers ``i ≥ 2`` with ``Re λᵢ < 0`` — realised in closed form: the
    leaders 0 and 1 have zero rows, follower ``i`` has
    ``M[i, i] = λᵢ``, ``M[i, 1] = λᵢ (f₀ − fᵢ)/(f₁ − f₀)``,
    ``M[i, 0] = λᵢ (fᵢ − f₁)/(f₁ − f₀)``.  Steps (ii)–(iii): the leaders add
    ``r(x₀, x₁)`` (see :class:`RigidControl`), so ``x → c·1 + d f e^{jθ}`` for
    every ``x(0)`` with ``x₀(0) ≠ x₁(0)`` (Proposition 5).

    Parameters
    ----------
    agents : Agents, (a, b) or (A, B)
        The agents (1-D diagonal or 2-D full with ``B`` square invertible; a
        pair, a mapping or an :class:`Agents`, see :func:`as_agents`).
    formation : (n,) array_like
        The formation ``f``, ``n ≥ 2``, ``f₀ ≠ f₁``.
    size : float
        The size ``d > 0``.  The historical form ``rigid_formation(a, b, f, d)``
        (also ``d=``) is still accepted.
    eigenvalues : array_like, optional
        The ``n − 2`` followers' eigenvalues (or all ``n``, starting 0, 0 as in
        the paper).  Default −1.
    tol : float

    Returns
    -------
    FormationDesign
        ``problem="rigid"``; ``extras`` has ``size`` (d), ``leaders`` (0, 1),
        ``leader_distance`` (``d|f₁ − f₀|``) and ``control`` (a
        :class:`RigidControl`: ``u(x)`` and the vector field);
        ``verification.converges`` covers the linear part (two zero
        eigenvalues with eigenvectors 1 and f, followers stable, 2-rooted at
        the leaders).

    Raises
    ------
    InvalidInputError
        ``d ≤ 0``, ``f₀ = f₁``, ``n < 2``, wrong lengths, non-finite input, ``b = 0``.

    Notes
    -----
    O(n) time and memory for diagonal agents (sparse gain).
    """
    tol = as_tolerance(tol)
    agents = as_agents(agents)
    f, d = formation, size
    _square_inputs(agents, "rigid formation")
    n = agents.n
    f_vec = _formation_vector(f, n)
    if n < 2:
        raise InvalidInputError("a rigid formation needs at least two agents (the two leaders).")
    try:
        size = float(d)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"d must be a positive number, got {d!r}.") from err
    if not (np.isfinite(size) and size > 0):
        raise InvalidInputError(f"d must be a positive finite size (d > 0), got {d!r}.")
    _require_distinct(f_vec, 0, 1, "the leaders' distance law divides by f₁ − f₀")
    lam = _follower_eigenvalues(eigenvalues, n, 0.0, "rigid formation")
    leaders = (0, 1)
    small = small_two_leaders(agents, f_vec, leaders, 0.0, lam, tol, "rigid")
    if small is not None:  # a clean design of a few diagonal agents, on vectors
        F, M, graph, verification, _, followers = small
    else:
        M0, followers = _two_leader_loop(f_vec, leaders, 0.0, lam)
        r = realize_checked(agents, M0)  # dense checks for a small design, as formation()
        F, M, graph = r.gain, r.closed_loop, r.graph(tol)
        verification, _ = _verify_two_leaders(
            r.M, r.M0, graph, f_vec, leaders, 0.0, tol, r.real, "rigid", r.rounding
        )
    control = RigidControl(
        gain=F, closed_loop=M, agents=agents, formation=f_vec, size=size, leaders=leaders
    )
    eigen = np.concatenate([[0.0, 0.0], lam]).astype(np.complex128)
    return FormationDesign(
        problem="rigid",
        topology="two-rooted",
        agents=agents,
        formation=f_vec,
        gain=F,
        closed_loop=M,
        eigenvalues=eigen,
        eigenvectors=_two_leader_eigenvectors(f_vec, leaders, followers),
        block_sizes=(1,) * n,
        graph=graph,
        verification=verification,
        structure={"kind": "leaders", "leaders": leaders, "followers": followers},
        extras={
            "size": size,
            "leaders": leaders,
            "leader_distance": control.leader_distance,
            "control": control,
        },
    )


def rigid_vector_field(design: FormationDesign) -> Callable[[np.ndarray], np.ndarray]:
    """The right-hand side ``x ↦ A x + B u(x)`` of a rigid formation, for ODE solvers.

    Parameters
    ----------
    design : FormationDesign
        A result of :func:`rigid_formation`.

    Returns
    -------
    callable
        ``(n,) complex → (n,) complex``: ``M x + [r(x₀, x₁); 0]``.

    Raises
    ------
    InvalidInputError
        The design is not a rigid formation.
    """
    control = design.extras.get("control") if design.problem == "rigid" else None
    if not isinstance(control, RigidControl):
        raise InvalidInputError(
            f"rigid_vector_field needs a design from rigid_formation (problem 'rigid'), got "
            f"problem {design.problem!r}; a linear design's vector field is x ↦ M x."
        )
    return control.vector_field


@historical("a, b, f, rate", agents="a, b", formation="f", rate="rate")
def circular_motion(
    agents: Any,
    formation: Any,
    rate: float,
    *,
    target: bool | None = None,
    eigenvalues: Any = None,
    tol: float = DEFAULT_TOL,
) -> FormationDesign:
    """Circular motion in formation ``f`` at angular rate ``b`` (Problem 3, Section VI.B).

    ``x → c·1 + c' f e^{jbt}``: eigenvalue 0 with eigenvector ``1``, ``jb`` with
    eigenvector ``f``, the others with ``Re < 0`` (Proposition 6);
    counter-clockwise for ``b > 0``.  Two leaders carry the two marginal modes
    (module docstring) and every other agent listens to both.

    With ``target=True`` a static target is appended as agent ``n``
    (``a = 0``, ``b = 1``, formation component 0) and made the root: it is the
    first leader (its row is zero, it never moves) and agent 0 the second
    (``ẋ₀ = jb (x₀ − x_target)``), so the agents circle around the target —
    the paper's Section VII example.

    Parameters
    ----------
    agents : Agents, (a, b) or (A, B)
        The agents (1-D diagonal or 2-D full with ``B`` square invertible; a
        pair, a mapping or an :class:`Agents`, see :func:`as_agents`).
        The historical form ``circular_motion(a, b, f, rate)`` is still accepted.
    formation : (n,) array_like
        The formation ``f`` (relative to the target when there is one).
    rate : float
        ``b``, real and nonzero.
    target : bool, optional
        Append a static target to encircle.
    eigenvalues : array_like, optional
        The followers' eigenvalues (all agents but the two leaders, in index
        order), or the full list starting with ``0, j·rate`` as in the paper.
        Default −1.
    tol : float

    Returns
    -------
    FormationDesign
        ``problem="circular"``; ``extras`` has ``rate``, ``leaders``,
        ``target_index`` (``n`` or None) and ``left_eigenvectors`` (the rows
        predicting the centre ``c = w₀ᵀx(0)`` and ``c' = w₁ᵀx(0)``);
        ``eigenvectors`` is ``[1, f, e_followers]`` for modest ``n``.

    Raises
    ------
    InvalidInputError
        ``rate`` zero, complex or non-finite; ``f₀ = f₁`` (no target) or
        ``f₀ = 0`` (with a target); wrong lengths; ``b = 0``.

    Notes
    -----
    O(n) time and memory for diagonal agents (sparse gain).
    """
    tol = as_tolerance(tol)
    agents = as_agents(agents)
    f = formation
    _square_inputs(agents, "circular motion")
    if isinstance(rate, complex) or np.iscomplexobj(rate):
        raise InvalidInputError(f"rate must be a real angular rate, got {rate!r}.")
    try:
        b_rate = float(rate)
    except (TypeError, ValueError) as err:
        raise InvalidInputError(f"rate must be a real nonzero number, got {rate!r}.") from err
    if not (np.isfinite(b_rate) and b_rate != 0):
        raise InvalidInputError(
            f"rate must be a finite nonzero angular rate (b ≠ 0), got {rate!r}; with b = 0 "
            "there is no rotation (use formation())."
        )
    if target not in (None, False, True):
        raise InvalidInputError(f"target must be True, False or None, got {target!r}.")
    n = agents.n
    f_vec = _formation_vector(f, n)
    mu = 1j * b_rate
    if target:
        if agents.is_diagonal:
            assert agents.a is not None and agents.b is not None
            agents = Agents(a=np.append(agents.a, 0.0), b=np.append(agents.b, 1.0))
        else:
            assert agents.A is not None and agents.B is not None
            A = np.zeros((n + 1, n + 1), dtype=np.result_type(agents.A, float))
            A[:n, :n] = agents.A
            B = np.zeros((n + 1, n + 1), dtype=np.result_type(agents.B, float))
            B[:n, :n] = agents.B
            B[n, n] = 1.0
            agents = Agents(A=A, B=B)
        f_vec = np.append(f_vec, 0.0)
        if abs(f_vec[0]) <= ZERO_FORMATION * float(np.abs(f_vec).max()):
            raise InvalidInputError(
                "f[0] = 0, but agent 0 circles the target at f[0] and the others follow it: "
                "give agent 0 a nonzero formation position.",
                nodes=[0],
            )
        leaders = (n, 0)
        target_index: int | None = n
    else:
        if n < 2:
            raise InvalidInputError("circular motion needs at least two agents (the two leaders).")
        _require_distinct(f_vec, 0, 1, "the two leaders carry the modes 1 and f")
        leaders = (0, 1)
        target_index = None
    N = f_vec.size
    lam = _follower_eigenvalues(eigenvalues, N, mu, "circular motion")
    small = small_two_leaders(agents, f_vec, leaders, mu, lam, tol, "circular")
    left: np.ndarray | None
    if small is not None:  # a clean design of a few diagonal agents, on vectors
        F, M, graph, verification, left, followers = small
    else:
        M0, followers = _two_leader_loop(f_vec, leaders, mu, lam)
        r = realize_checked(agents, M0)
        F, M, graph = r.gain, r.closed_loop, r.graph(tol)
        verification, left = _verify_two_leaders(
            r.M, r.M0, graph, f_vec, leaders, mu, tol, r.real, "circular", r.rounding
        )
    eigen = np.concatenate([[0.0, mu], lam]).astype(np.complex128)
    return FormationDesign(
        problem="circular",
        topology="target" if target else "two-leader",
        agents=agents,
        formation=f_vec,
        gain=F,
        closed_loop=M,
        eigenvalues=eigen,
        eigenvectors=_two_leader_eigenvectors(f_vec, leaders, followers),
        block_sizes=(1,) * N,
        graph=graph,
        verification=verification,
        structure={"kind": "leaders", "leaders": leaders, "followers": followers},
        extras={
            "rate": b_rate,
            "leaders": leaders,
            "target_index": target_index,
            "left_eigenvectors": left,
        },
    )
