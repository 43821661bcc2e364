"""The result of a team formation design: :class:`TeamDesign` (docs/theory.md §12).

Its own module so that the designs that make one (the tree closed form and the
hierarchical design in :mod:`designer.team_design`, custom eigenstructures in
:mod:`designer.team_custom`) and the modules that read one (real form, simulation)
import the type without importing each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_vector
from .design import Verification
from .errors import InvalidInputError
from .team import Team
from .team_graph import AgentGraph
from .team_local import LocalGain

__all__ = ["TeamDesign"]


@dataclass(frozen=True, eq=False)
class TeamDesign:
    """A team formation design: the gain, its closed loop, agent graph and verification.

    Attributes
    ----------
    team : Team
    formation : ndarray, shape (N,), complex
        ``f``: the positions' target shape, ``y → c f``.
    gain : scipy.sparse.csr_array, shape (Σmᵢ, Σnᵢ)
        ``F`` (``u = F x``); real dtype when ``verification.is_real``.
    closed_loop : scipy.sparse.csr_array, shape (Σnᵢ, Σnᵢ)
        ``M = A + B F`` recomputed from the returned gain.
    target_state : ndarray, shape (Σnᵢ,)
        ``x* = (fᵢ ξᵢ)ᵢ``: ``M x* = 0`` and ``C x* = f``.
    topology : str
        ``star``, ``line``, ``tree``, ``hierarchical`` or ``custom``.
    parent : ndarray of int64 or None
        Tree designs: the agent each agent listens to (``−1`` at the root).
    root : int or None
    local_gains : tuple of LocalGain
        The distinct local gains (one per model and role, or per requested spectrum).
    gain_of : ndarray of int64 or None
        Tree designs: ``local_gains[gain_of[i]]`` is agent ``i``'s.
    graph : AgentGraph
        Edges between agents (block ``M[i, j] ≠ 0``) and what each uses of its
        neighbour (position only, or which state components).
    verification : Verification
        ``left_eigenvector`` is ``w`` (length Σnᵢ) with ``wᵀ M = 0``, ``wᵀ x* = 1``.
    structure : dict
        Extra layout (hierarchical groups, the custom eigenstructure).
    """

    team: Team
    formation: np.ndarray
    gain: sp.csr_array | np.ndarray
    closed_loop: sp.csr_array | np.ndarray
    target_state: np.ndarray
    topology: str
    parent: np.ndarray | None
    root: int | None
    local_gains: tuple[LocalGain, ...]
    gain_of: np.ndarray | None
    graph: AgentGraph
    verification: Verification
    structure: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        """``Σ nᵢ``: the stacked state's size."""
        return int(self.closed_loop.shape[0])

    @property
    def size(self) -> int:
        """``N``: the number of agents."""
        return self.team.size

    def eigenvalues(self) -> np.ndarray:
        """The spectrum of ``M`` (tree designs: the union of the local spectra), length Σnᵢ."""
        if "eigenvalues" in self.structure:
            return np.asarray(self.structure["eigenvalues"])
        assert self.gain_of is not None
        parts = [g.eigenvalues for g in self.local_gains]
        return np.concatenate([parts[k] for k in self.gain_of.tolist()])

    def limit(self, x0: Any) -> complex:
        """``c = wᵀ x(0)``: the positions tend to ``c f``."""
        w = self.verification.left_eigenvector
        if w is None:
            raise InvalidInputError("this design has no representable left eigenvector.")
        x = as_vector("x0", x0, length=self.n)
        return complex(w @ x)
