"""The stability certificates of the convex models, one class each, in one registry.

A certificate proves that a closed loop ``M`` with ``M f = 0`` has, besides the
formation's simple eigenvalue 0, only eigenvalues with ``Re λ ≤ −rate``
(Problem 1, Proposition 1; docs/theory.md §3, §5).  Each class says

- how it builds its coordinates (:meth:`Certificate.coordinates`),
- what its constraints are and how large the model grows (:attr:`Certificate.model`,
  :attr:`Certificate.size`),
- the rate it certifies for given numbers (:meth:`Certificate.rate`),
- how it re-centres between rounds (:meth:`Certificate.recentre`),
- how it reports itself (:meth:`Certificate.describe`).

:data:`CERTIFICATES` is the registry the library, the service's request schemas
and the generated clients read; ``"auto"`` (:func:`choose`) picks one by size.
This module imports no solver: the models live in :mod:`.sparse_gershgorin`,
:mod:`.lyapunov_diagonal` and :mod:`.dense`, loaded when a certificate is used.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

__all__ = [
    "Certificate",
    "SparseGershgorin",
    "EigenGershgorin",
    "Lyapunov",
    "LyapunovDiagonal",
    "CERTIFICATES",
    "CERTIFICATE_NAMES",
    "DESIGN_CERTIFICATE_NAMES",
    "DESIGN_ONLY",
    "AUTO",
    "DENSE_MODEL_AGENTS",
    "choose",
]

#: the largest n for which ``"auto"`` uses a dense certificate (an ``n² × |free|`` map)
DENSE_MODEL_AGENTS = 30
#: the name that lets the library choose
AUTO = "auto"


@dataclass(frozen=True)
class Certificate:
    """A stability certificate of Problem 1 (base class; one subclass per certificate)."""

    name: ClassVar[str]
    #: one line for users (service schema, docs)
    summary: ClassVar[str]
    #: "socp", "lp" (real data) or "sdp"
    model: ClassVar[str]
    #: how the model grows ("O(edges + n)", "O(n² p)")
    size: ClassVar[str]
    #: True when the model never builds a dense n×n object
    sparse: ClassVar[bool]
    #: needs every agent to have its own scalar input (diagonal A and B)
    needs_diagonal_agents: ClassVar[bool] = False

    def coordinates(self, **data: Any) -> Any:
        """The certificate's coordinates for the nominal design (see the subclasses)."""
        raise NotImplementedError

    def rate(self, state: Any, closed_loop: Any) -> float:
        """The decay rate the certificate proves for ``closed_loop`` (on the given numbers)."""
        raise NotImplementedError

    def recentre(self, state: Any, closed_loop: Any, alpha: float) -> Any:
        """New coordinates centred on ``closed_loop`` (a previous round's answer)."""
        raise NotImplementedError

    def describe(self) -> dict[str, Any]:
        """How the certificate reports itself (name, model, size, summary)."""
        return {
            "kind": self.name,
            "model": self.model,
            "size": self.size,
            "sparse": self.sparse,
            "summary": self.summary,
        }


@dataclass(frozen=True)
class SparseGershgorin(Certificate):
    """Scaled Gershgorin discs on ``G = M[followers, followers]`` (docs/theory.md §5).

    With the root's row of ``M`` zero, ``spec(M) = {0} ∪ spec(G)``.  For a
    positive scaling ``d``, every eigenvalue of ``D⁻¹ G D`` lies in a disc
    ``Re Gᵢᵢ + Σⱼ |Gᵢⱼ| dⱼ/dᵢ ≤ −rate``: one second-order cone per allowed
    in-edge and one linear row per agent, variables only the allowed entries
    and the diagonal, ``M f = 0`` eliminated row by row.  The first scaling is
    ``dᵢ = |fᵢ| κ^{depth(i)}`` (breadth-first depth in the allowed graph, κ = 2);
    re-centring replaces it by the best scaling for the previous answer (the
    Perron vector of its comparison matrix, by inverse iteration).
    """

    name: ClassVar[str] = "sparse_gershgorin"
    summary: ClassVar[str] = (
        "scaled Gershgorin discs on the followers' block, one cone per allowed edge: "
        "O(edges + n), large teams"
    )
    model: ClassVar[str] = "socp"
    size: ClassVar[str] = "O(edges + n)"
    sparse: ClassVar[bool] = True
    needs_diagonal_agents: ClassVar[bool] = True

    def coordinates(self, **data: Any) -> Any:
        from .sparse_gershgorin import depth_scaling

        return depth_scaling(data["formation"], data["depth"])

    def rate(self, state: Any, closed_loop: Any) -> float:
        from .sparse_gershgorin import disc_rates

        return float(disc_rates(closed_loop, state.root, state.scale).min(initial=float("inf")))

    def recentre(self, state: Any, closed_loop: Any, alpha: float) -> Any:
        from .sparse_gershgorin import perron_scaling

        return perron_scaling(closed_loop, state.root, state.scale)


@dataclass(frozen=True)
class EigenGershgorin(Certificate):
    """Gershgorin discs in the nominal eigen-coordinates ``(V⁻¹ M V)[1:, 1:]``.

    docs/theory.md §5; the ``n² × |free|`` map makes it a small-n certificate.
    """

    name: ClassVar[str] = "gershgorin"
    summary: ClassVar[str] = (
        "Gershgorin discs in the nominal eigen-coordinates V⁻¹ M V: dense n²×|free| map, small n"
    )
    model: ClassVar[str] = "socp"
    size: ClassVar[str] = "O(n² p)"
    sparse: ClassVar[bool] = False

    def coordinates(self, **data: Any) -> Any:
        from .dense import _gershgorin_coordinates

        return _gershgorin_coordinates(data["eigenvectors"], data["formation"])

    def rate(self, state: Any, closed_loop: Any) -> float:
        from .dense import _certificate_rate

        return _certificate_rate(state, closed_loop, "rows")[0]

    def recentre(self, state: Any, closed_loop: Any, alpha: float) -> Any:
        import numpy as np

        from .dense import _gershgorin_coordinates

        _, V = np.linalg.eig(closed_loop)
        return _gershgorin_coordinates(V, state.data["coordinates"][:, 0])


@dataclass(frozen=True)
class Lyapunov(Certificate):
    """The Lyapunov LMI ``Gᴴ P + P G ⪯ −2α P`` with ``P`` from the nominal design.

    docs/theory.md §5; an (n−1)×(n−1) PSD cone, small n.
    """

    name: ClassVar[str] = "lyapunov"
    summary: ClassVar[str] = (
        "Lyapunov LMI with P from the nominal design (SDP, tighter): dense, small n"
    )
    model: ClassVar[str] = "sdp"
    size: ClassVar[str] = "O(n² p), an (n−1)×(n−1) PSD cone"
    sparse: ClassVar[bool] = False

    def coordinates(self, **data: Any) -> Any:
        from .dense import _lyapunov_coordinates

        return _lyapunov_coordinates(data["closed_loop"], data["formation"], data["alpha"])

    def rate(self, state: Any, closed_loop: Any) -> float:
        from .dense import _certificate_rate

        return _certificate_rate(state, closed_loop, "rows")[0]

    def recentre(self, state: Any, closed_loop: Any, alpha: float) -> Any:
        from .dense import _lyapunov_from

        Q = state.data["basis"]
        return _lyapunov_from(Q, Q.conj().T @ closed_loop @ Q, alpha)


@dataclass(frozen=True)
class LyapunovDiagonal(Certificate):
    """``Gᴴ P + P G ⪯ −2 rate P`` with a diagonal ``P`` on ``G = M[followers, followers]``.

    docs/theory.md §5.  In the exactly sparse coordinates of
    :class:`SparseGershgorin` (the root's row zero, ``M f = 0`` eliminated row by
    row), with ``S = −(Gᴴ P + P G) − 2 rate P`` kept scaled diagonally dominant:
    one rotated cone per allowed pair of agents, one row per agent.  Bilinear in
    ``(G, P)``: a gain step (``P`` fixed) and a P step (the gain fixed, the most
    interior ``P``) alternate for ``rounds``; every round's rate is certified
    on its numbers by ``eigvalsh`` of ``P^{-1/2}(Gᴴ P + P G)P^{-1/2}`` with
    rounding margins (:mod:`.lyapunov_diagonal`).  Design only (``design_topology``).
    """

    name: ClassVar[str] = "lyapunov_diagonal"
    summary: ClassVar[str] = (
        "diagonal Lyapunov P on the followers' block, kept scaled diagonally dominant "
        "(one cone per allowed pair), alternating with P: O(edges + n), large teams"
    )
    model: ClassVar[str] = "socp"
    size: ClassVar[str] = "O(edges + n)"
    sparse: ClassVar[bool] = True
    needs_diagonal_agents: ClassVar[bool] = True

    def coordinates(self, **data: Any) -> Any:
        from .lyapunov_diagonal import pair_structure

        return pair_structure(data["entries"], data["root"])

    def rate(self, state: Any, closed_loop: Any) -> float:
        """The rate ``state.p`` proves for ``closed_loop`` (no rounding bound; eigvalsh)."""
        import scipy.sparse as sp

        from .lyapunov_diagonal import lyapunov_rate

        M = sp.csr_array(closed_loop)
        return lyapunov_rate(M, state.root, state.p, sp.csr_array(M.shape))

    def recentre(self, state: Any, closed_loop: Any, alpha: float) -> Any:
        """The P step; ``state`` is ``(pairs, entries, LyapunovState)``."""
        from .lyapunov_diagonal import solve_p_step

        pairs, entries, lyapunov = state
        return solve_p_step(closed_loop, pairs, entries, lyapunov, alpha, time_limit=30.0)[0]


#: name → certificate, in the order offered to users
CERTIFICATES: dict[str, Certificate] = {
    c.name: c for c in (SparseGershgorin(), EigenGershgorin(), Lyapunov(), LyapunovDiagonal())
}
#: certificates of design_topology only (convex_repair does not offer them yet)
DESIGN_ONLY: tuple[str, ...] = (LyapunovDiagonal.name,)
#: what convex_repair accepts (the registry's names but the design-only ones, and "auto")
CERTIFICATE_NAMES: tuple[str, ...] = (AUTO, *(c for c in CERTIFICATES if c not in DESIGN_ONLY))
#: what design_topology accepts
DESIGN_CERTIFICATE_NAMES: tuple[str, ...] = (AUTO, *CERTIFICATES)


def choose(name: str, n: int, diagonal_agents: bool) -> Certificate:
    """The certificate for ``name`` (``"auto"``: sparse unless n is small or agents are coupled).

    ``"auto"`` keeps the dense eigen-coordinate Gershgorin model for
    ``n ≤ DENSE_MODEL_AGENTS`` (measurably less conservative there, see
    docs/convex.md) and whenever the agents are coupled (matrices ``A``, ``B``:
    the sparse model writes ``F = (M − A) / b`` row by row).
    """
    if name == AUTO:
        if diagonal_agents and n > DENSE_MODEL_AGENTS:
            return CERTIFICATES[SparseGershgorin.name]
        return CERTIFICATES[EigenGershgorin.name]
    return CERTIFICATES[name]
