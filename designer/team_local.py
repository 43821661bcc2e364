"""Local gains of one agent model, and their certificate (docs/theory.md §2, §12).

Every agent of a team gets a local gain ``Kᵢ`` from :func:`designer.assign` on
its own ``(Aᵢ, Bᵢ)``: a follower's ``Aᵢ + Bᵢ Kᵢ`` has the requested stable
eigenvalues, the root's has ``0`` (eigenvector ``ξ_r``, so it holds its
position) and the others requested.  Agents with the same model and the same
requested eigenvalues share one gain, so a homogeneous team of 10⁶ agents
costs two calls of ``assign``.

Default eigenvalues (``margin = 1``): real and distinct, ``−margin·(1, 2, …, nᵢ)``
for a follower and ``(0, −margin, …, −margin·(nᵢ − 1))`` for the root; fixed
uncontrollable (stable) modes take the first places.  A double integrator
then has the characteristic polynomial ``s² + 3s + 2`` (damping ratio 1.06:
no overshoot in its own loop) and every agent converges at least at rate
``margin``.

The spectrum of ``Dᵢ = Aᵢ + Bᵢ Kᵢ`` is certified on the returned numbers: with
the assigned eigenvectors ``V`` (columns scaled by powers of two), the
eigenvalues of ``Dᵢ + Δ`` lie within ``‖V⁻¹(Dᵢ V − V Λ)‖₂ + κ(V)‖Δ‖₂`` of the
assigned ones (Bauer–Fike in the eigenvector basis), for any rounding or
deviation ``Δ`` the caller adds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._checks import as_vector
from ._linalg import column_scales
from .assign import achievable_basis, assign
from .errors import InvalidInputError, NotAchievableError
from .team import AgentModel

__all__ = ["LocalGain", "local_gain", "default_eigenvalues"]

_U = 0.5 * float(np.finfo(float).eps) * 1.01


@dataclass(frozen=True, eq=False)
class LocalGain:
    """One model's local gain for one role, with its spectrum certificate.

    Attributes
    ----------
    model : AgentModel
    root : bool
        True for the root's gain (eigenvalue 0 with eigenvector ``ξ``).
    gain : ndarray, shape (m, n)
        ``K``.
    closed_loop : ndarray, shape (n, n)
        ``D = A + B K`` computed from the returned ``K``.
    eigenvalues : ndarray, shape (n,)
        The assigned spectrum of ``D``.
    eigenvectors : ndarray, shape (n, n)
        The assigned eigenvectors (columns scaled by powers of two).
    coupling : ndarray, shape (m,)
        ``G = K ξ − ω`` (followers): ``uᵢ = K xᵢ − (fᵢ/f_p) G y_p``.  Computed as
        ``B⁺ V Λ V⁻¹ ξ`` — equal to ``K ξ − ω`` since ``B G = D ξ`` — which
        avoids the cancellation of ``K ξ − ω`` when the drift is large.
    residual : float
        ``‖V⁻¹(D V − V Λ)‖₂``: how far the eigenvalues of ``D`` can be from
        the assigned ones.
    condition : float
        ``κ₂(V)``, which multiplies any perturbation of ``D``.
    rounding : float
        ``‖γ(|A| + |B||K|)‖_F``: how far ``fl(A + B K)`` may be from the exact
        closed loop of the returned ``K``.
    """

    model: AgentModel
    root: bool
    gain: np.ndarray
    closed_loop: np.ndarray
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    coupling: np.ndarray
    residual: float
    condition: float
    rounding: float

    def radius(self, deviation: float = 0.0) -> float:
        """Bound on ``|μ − λ_k|`` for the eigenvalues ``μ`` of ``D + Δ``, ``‖Δ‖₂ ≤ deviation``."""
        return float(self.residual + self.condition * (self.rounding + deviation))

    def certified_margin(self, deviation: float = 0.0) -> float:
        """A lower bound on ``−Re μ`` over the eigenvalues that must be stable.

        For the root, also ``−inf`` unless the disc around 0 is apart from the
        others (then exactly one eigenvalue is near 0: the formation's).
        """
        r = self.radius(deviation)
        lam = self.eigenvalues
        if self.root:
            others = lam[lam != 0]
            if others.size == 0:
                return float("inf")
            if not float(np.abs(others).min()) > 2 * r:
                return float("-inf")
            return float((-others.real).min() - r)
        return float((-lam.real).min() - r)

    @property
    def margin(self) -> float:
        """``−max Re λ`` over the assigned eigenvalues that must be stable."""
        lam = self.eigenvalues[self.eigenvalues != 0] if self.root else self.eigenvalues
        return float((-lam.real).min()) if lam.size else float("inf")


def default_eigenvalues(model: AgentModel, root: bool, margin: float) -> np.ndarray:
    """The module's default spectrum (see the module docstring)."""
    fixed = list(model.uncontrollable)
    free = model.order - len(fixed) - (1 if root else 0)
    values = ([0.0] if root else []) + fixed + [-margin * (k + 1) for k in range(free)]
    return np.asarray(values, dtype=np.complex128)


def _eigenvalue_list(model: AgentModel, value: Any, root: bool, who: str) -> np.ndarray:
    lam = as_vector("eigenvalues", np.atleast_1d(value)).astype(np.complex128)
    if lam.size != model.order:
        raise InvalidInputError(
            f"{who} ({model.name}, order {model.order}) needs {model.order} eigenvalue(s) "
            f"for its own loop, got {lam.size}."
        )
    zeros = int(np.count_nonzero(lam == 0))
    if root and zeros != 1:
        raise InvalidInputError(
            f"{who} is the root: its own loop must hold its position, so exactly one of its "
            f"eigenvalues is 0 (got {zeros}); e.g. "
            f"{default_eigenvalues(model, True, 1.0).real.tolist()}."
        )
    if not root and zeros:
        raise InvalidInputError(
            f"{who} is a follower: its own loop must be stable, but an eigenvalue is 0."
        )
    return lam


def _eigenvectors(model: AgentModel, lam: np.ndarray, root: bool, who: str) -> np.ndarray:
    """Achievable eigenvectors for ``lam``: ``ξ`` for the root's 0, else ``Im N₁(λ)``.

    With several inputs a column is the projection of a unit vector onto the
    achievable subspace (different unit vectors for repeated values), and the
    conjugate of a value's vector for its conjugate (a real gain).
    """
    n = model.order
    V = np.zeros((n, n), dtype=np.complex128)
    bases: dict[complex, np.ndarray] = {}
    used: dict[complex, int] = {}
    done: dict[complex, list[np.ndarray]] = {}
    for k, value in enumerate(lam.tolist()):
        value = complex(value)
        if root and value == 0:
            V[:, k] = model.rest_state
            continue
        partner = value.conjugate()
        if model.is_real and value.imag < 0 and done.get(partner):
            V[:, k] = np.conj(done[partner].pop(0))
            continue
        if value not in bases:
            bases[value] = achievable_basis(model.A, model.B, value)
        N1 = bases[value]
        count = used.get(value, 0)
        if N1.shape[1] <= count:
            raise NotAchievableError(
                f"{who} ({model.name}) cannot take the eigenvalue {value:.6g} "
                f"{count + 1} times: it has only {N1.shape[1]} independent eigenvector(s) for it "
                "(one per input); give distinct eigenvalues.",
                columns=[k],
                residuals=[1.0],
            )
        e = np.zeros(n)
        e[(k + count) % n] = 1.0
        v = N1 @ (N1.conj().T @ e)
        if np.linalg.norm(v) < 1e-3 or count:
            v = N1[:, count]
        used[value] = count + 1
        V[:, k] = v
        if model.is_real and value.imag > 0:
            done.setdefault(value, []).append(v)
    return V


def local_gain(
    model: AgentModel,
    *,
    root: bool,
    eigenvalues: Any = None,
    margin: float = 1.0,
    tol: float = 1e-9,
    who: str = "the agent",
) -> LocalGain:
    """The local gain of one model in one role, certified (see the module docstring).

    Raises
    ------
    InvalidInputError
        Wrong number of eigenvalues; a root without exactly one 0; a follower with 0.
    NotAchievableError, IllConditionedError
        From :func:`designer.assign` (e.g. an uncontrollable mode not in the list).
    """
    lam = (
        default_eigenvalues(model, root, margin)
        if eigenvalues is None
        else _eigenvalue_list(model, eigenvalues, root, who)
    )
    V = _eigenvectors(model, lam, root, who)
    try:
        result = assign(model.A, model.B, lam, V, tol=tol)
    except NotAchievableError as err:
        raise NotAchievableError(
            f"{who} ({model.name}): {err.message}",
            columns=err.details.get("columns", []),
            residuals=err.details.get("residuals", []),
        ) from None
    K = result.gain
    D = model.A + model.B @ K
    Vs = result.eigenvectors * column_scales(result.eigenvectors)[np.newaxis, :]
    lam_a = np.asarray(result.eigenvalues, dtype=np.complex128)
    G = np.linalg.solve(Vs, D @ Vs - Vs * lam_a[np.newaxis, :])
    residual = float(np.linalg.norm(G, 2))
    condition = float(np.linalg.cond(Vs, 2))
    m = model.inputs
    gamma = (m + 1) * _U / (1 - (m + 1) * _U)
    rounding = float(np.linalg.norm(gamma * (np.abs(model.A) + np.abs(model.B) @ np.abs(K))))
    if root:
        coupling = np.zeros(m, dtype=K.dtype)
    else:
        c = np.linalg.solve(Vs, model.rest_state)
        target = Vs @ (lam_a * c)
        coupling = np.linalg.lstsq(model.B, target, rcond=None)[0]
        if np.isrealobj(K) and model.is_real:
            coupling = np.real(coupling)
    return LocalGain(
        model=model,
        root=root,
        gain=K,
        closed_loop=D,
        eigenvalues=lam_a,
        eigenvectors=Vs,
        coupling=coupling,
        residual=residual,
        condition=condition,
        rounding=rounding,
    )
