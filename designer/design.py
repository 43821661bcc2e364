"""Result types shared by the formation layer (Problems 1–3, hierarchical, repair).

A :class:`FormationDesign` is a gain together with what is needed to trust it
(:class:`Verification`, computed on the returned numbers) and to simulate it
(the eigenstructure or the structured closed form it came from).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from .agents import Agents
from .graph import Graph

__all__ = ["Verification", "FormationDesign", "Problem", "RepairResult", "SolverStats"]

Problem = Literal["scalable", "rigid", "circular"]


@dataclass(frozen=True, eq=False)
class Verification:
    """What was checked on the returned gain, and how.

    Attributes
    ----------
    converges : bool
        The problem's convergence conditions hold on the actual closed loop
        (Problem 1: ``M f = 0``, 0 a simple eigenvalue, all others ``Re < 0``).
    margin : float
        ``−max Re λ`` over the non-formation eigenvalues, as assigned (custom)
        or read off the structure (closed forms): the convergence rate *when*
        ``converges`` is True.  It is not a verdict by itself: it can be
        positive with ``converges=False`` (a residual that does not certify
        it, ``formation_residual > tolerance``, a cycle that is not circulant,
        a zero that is not simple) — see ``converges`` and ``notes``.
    residual : float
        Relative residual of the assigned structure on the returned numbers
        (for an assignment ``(‖M V − V J‖ + ρ‖V‖) / ((‖M‖ + max|λ|)‖V‖)`` on the returned
        closed loop, see :class:`designer.Assignment`; or the structured analogue).
    formation_residual : float
        ``‖M f‖ / (‖M‖ ‖f‖)`` (and the analogue for Problems 2 and 3).
    condition : float or None
        cond(V) when an eigenvector matrix was inverted.
    is_real : bool
        The gain is a real array.
    tolerance : float
        Relative zero tolerance used.
    method : str
        How convergence was checked: ``"structure"`` (triangular in a
        topological order with a known diagonal, or circulant), ``"residual"``
        (assigned eigenstructure certified by its residual), ``"eigensolve"``.
    left_eigenvector : ndarray or None
        Problem 1 (scalable, hierarchical, repairs): ``w`` with ``wᵀ M = 0``
        and ``wᵀ f = 1``, so that ``x(t) → (wᵀ x(0)) f``.  Problem 3
        (circular): the left eigenvector ``w₀`` of the eigenvalue 0 with
        ``w₀ᵀ 1 = 1`` and ``w₀ᵀ f = 0`` — the centre is ``c = w₀ᵀ x(0)``; both
        rows (for 0 and ``jb``) are in ``extras["left_eigenvectors"]``.
        Problem 2 (rigid): None (the leaders' law is nonlinear).  None also
        when it is not representable or not accurate (a note says why).
    notes : tuple of str
        Anything a user should know (why it does not converge, …).
    """

    converges: bool
    margin: float
    residual: float
    formation_residual: float
    condition: float | None
    is_real: bool
    tolerance: float
    method: str
    left_eigenvector: np.ndarray | None = None
    notes: tuple[str, ...] = ()


@dataclass(frozen=True, eq=False)
class FormationDesign:
    """A formation gain, its closed loop, graph and verification.

    Attributes
    ----------
    problem : {"scalable", "rigid", "circular"}
        Problem 1, 2 or 3 of the paper.
    topology : str
        ``star``, ``cycle``, ``line``, ``tree``, ``custom``, ``hierarchical``, ``repaired``, …
    agents : Agents
    formation : ndarray
        The formation vector ``f``.
    gain : ndarray or scipy.sparse array, shape (m, n)
    closed_loop : ndarray or scipy.sparse array, shape (n, n)
    eigenvalues : ndarray
        The closed loop's eigenvalues (assigned, or by structure).
    eigenvectors : ndarray or None
        ``V`` when the design went through a dense eigenstructure.
    block_sizes : tuple of int
        Jordan block sizes matching ``eigenvalues`` / ``eigenvectors``.
    graph : Graph
    verification : Verification
    structure : dict
        Closed-form data of structured designs (``{"kind": "tree", "parent": …,
        "root": …}``, ``{"kind": "cycle"}``, group layout of hierarchical
        designs, …), used by the simulator for exact O(n) trajectories.
    extras : dict
        Problem-specific data (rigid: ``size`` d and the control law; circular:
        ``rate`` and ``target_index``).
    """

    problem: Problem
    topology: str
    agents: Agents
    formation: np.ndarray
    gain: np.ndarray | sp.sparray
    closed_loop: np.ndarray | sp.sparray
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray | None
    block_sizes: tuple[int, ...]
    graph: Graph
    verification: Verification
    structure: dict[str, Any] = field(default_factory=dict)
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.closed_loop.shape[0])

    @property
    def is_sparse(self) -> bool:
        return sp.issparse(self.gain)


@dataclass(frozen=True)
class SolverStats:
    """What the convex solver reported (cvxpy + Clarabel)."""

    status: str
    solve_time: float
    compile_time: float
    iterations: int | None
    objective: float | None = None


@dataclass(frozen=True, eq=False)
class RepairResult:
    """A gain repaired so that forbidden edges are absent (docs/theory.md §5).

    Attributes
    ----------
    method : {"pseudoinverse", "convex"}
    gain : ndarray
        The repaired gain; forbidden entries are exact zeros.
    original_gain : ndarray
    closed_loop : ndarray
    eigenvalues : ndarray
        Eigenvalues of the repaired closed loop (recomputed, small n).
    graph : Graph
    verification : Verification
        ``converges`` says whether Problem 1 still holds; it may not (the
        paper's method can fail) and that is reported, not raised.
    change : float
        Frobenius norm ``‖F̂ − F‖_F``.
    forbidden : tuple of (source, target)
    certificate : dict or None
        Convex repair: ``{"kind": "lyapunov", "P": …}`` or
        ``{"kind": "gershgorin", "coordinates": V, "radii": …, "centers": …}``.
    solver : SolverStats or None
    eigenvectors : ndarray or None
        Eigenvectors of the repaired closed loop matching ``eigenvalues``
        (recomputed, small n), when they were computed.
    """

    method: str
    gain: np.ndarray
    original_gain: np.ndarray
    closed_loop: np.ndarray
    eigenvalues: np.ndarray
    graph: Graph
    verification: Verification
    change: float
    forbidden: tuple[tuple[int, int], ...]
    certificate: dict[str, Any] | None = None
    solver: SolverStats | None = None
    eigenvectors: np.ndarray | None = None
