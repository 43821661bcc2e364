"""Formations in d dimensions (d = 2, 3): the barycentric closed form (docs/theory.md §13).

Positions are real, ``X ∈ R^{N×d}``, every axis under the same real closed loop
``Ẋ = M X + C`` (first-order agents per axis, ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``, the paper's
Section II model on each axis).  With the anchors of :mod:`designer.anchors`
(follower ``i`` listens to ``d + 1`` earlier agents with barycentric weights
``αᵢ``):

- ``M[i, i] = λᵢ``, ``M[i, anchorₖ] = −λᵢ αᵢₖ`` for followers, so ``M [P, 1] = 0``
  row by row;
- **free leaders**: the leaders' rows are zero.  In the anchor order ``M`` is
  block lower triangular with 1 × 1 diagonal blocks, so its spectrum is its
  diagonal ``{0 (×(d+1))} ∪ {λᵢ}``; the follower rows are independent (nonzero
  diagonal in a triangular order), so the zero eigenvalue is semisimple with
  eigenvectors ``[P, 1]``.  The left eigenvectors are
  ``W = [[P_L, 1]⁻¹, 0]`` (leader columns only; the leaders' rows of ``M`` are
  zero), and ``X(t) → [P, 1] W X(0)``: the affine image ``P G + 1 tᵀ`` of ``P``
  that sends ``P_L`` to ``X_L(0)``;
- **pinned leaders**: ``ẋₗ = −kₗ (xₗ − Tₗ)`` (``M[l, l] = −kₗ``, ``C[l] = kₗ Tₗ``).
  Every eigenvalue is then stable and the unique equilibrium is
  ``[P, 1] [P_L, 1]⁻¹ T_L``: the affine image of ``P`` sending ``P_L`` to ``T_L``,
  exactly the copy ``s P Rᵀ + 1 τᵀ`` when ``T_L`` is that copy of ``P_L``.

The control is affine, ``u = F X + g`` with ``F = B⁻¹ (M − A)`` and ``g = B⁻¹ C``
(the same ``F`` on every axis).  Everything is O(N) in ``scipy.sparse``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ._checks import as_matrix, as_positive, as_tolerance, as_vector
from ._compat import historical
from .agents import diagonal_arrays
from .allowed_anchors import anchors_from_allowed
from .anchors import AnchorPlan, automatic_anchors, given_anchors
from .errors import IllConditionedError, InvalidInputError

__all__ = [
    "AffineMap",
    "AffineVerification",
    "AffineDesign",
    "affine_formation",
    "similar_copy",
    "DENSE_CHECK_MAX",
    "MAX_AMPLIFICATION",
    "checked_plan",
]

#: up to this many agents the verification also runs a dense eigen-solve and SVD
DENSE_CHECK_MAX = 400
#: an amplification above this is refused: rounding alone would move followers by g·ε
MAX_AMPLIFICATION = 1e12
#: an amplification above this is reported in the verification notes
NOTE_AMPLIFICATION = 1e6
#: relative tolerance for "this linear map is a similarity" (equal singular values)
_SIMILARITY_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class AffineMap:
    """``X = P G + 1 tᵀ``: the affine image of a formation (row convention).

    Attributes
    ----------
    linear : ndarray, shape (d, d)
        ``G``.
    translation : ndarray, shape (d,)
        ``t``.
    singular_values : ndarray, shape (d,)
        Of ``G``; all equal (to ``scale``) iff the image is a similar copy.
    is_similarity : bool
        ``G = s Q`` with ``Q`` orthogonal (relative tolerance 1e-9): the image
        is a rotated (possibly reflected), scaled and translated copy of ``P``.
    scale : float
        Mean singular value (``s`` for a similarity).
    rotation : ndarray (d, d) or None
        ``R`` with ``X = s P Rᵀ + 1 τᵀ`` (``R = Gᵀ / s``) for a similarity.
    reflection : bool
        ``det G < 0``.
    """

    linear: np.ndarray
    translation: np.ndarray
    singular_values: np.ndarray
    is_similarity: bool
    scale: float
    rotation: np.ndarray | None
    reflection: bool

    @classmethod
    def from_matrix(cls, stacked: np.ndarray) -> AffineMap:
        """From ``[G; tᵀ]`` ((d + 1) × d)."""
        G = np.asarray(stacked[:-1], dtype=np.float64)
        t = np.asarray(stacked[-1], dtype=np.float64)
        sv = np.linalg.svd(G, compute_uv=False)
        scale = float(sv.mean())
        similar = bool(sv[0] > 0 and (sv[0] - sv[-1]) <= _SIMILARITY_TOL * sv[0])
        return cls(
            linear=G,
            translation=t,
            singular_values=sv,
            is_similarity=similar,
            scale=scale,
            rotation=(G.T / scale) if similar else None,
            reflection=bool(np.linalg.det(G) < 0),
        )

    def apply(self, P: np.ndarray) -> np.ndarray:
        """``P G + 1 tᵀ``."""
        return np.asarray(P) @ self.linear + self.translation

    def describe(self) -> str:
        """One sentence: a similar copy (scale, reflection) or an affine image (stretches)."""
        if self.is_similarity:
            assert self.rotation is not None
            turned = not np.allclose(self.rotation, np.eye(self.rotation.shape[0]), atol=1e-12)
            how = ", reflected" if self.reflection else ", rotated" if turned else ""
            return (
                f"a similar copy of P (scale {self.scale:.6g}{how}, translated by "
                f"{np.array2string(self.translation, precision=4)})"
            )
        return (
            "an affine image of P that is not a similar copy (singular values of G "
            f"{np.array2string(self.singular_values, precision=4)}: distances are stretched "
            "unequally; give leader targets that are a rotated, scaled copy of their points "
            "for the exact shape)"
        )


@dataclass(frozen=True, eq=False)
class AffineVerification:
    """What was checked on the returned closed loop, and how (docs/theory.md §13).

    Attributes
    ----------
    converges : bool
        Every check below holds: the kernel residual within its rounding bound,
        the structure (triangular in the order, the zero diagonal exactly at the
        leaders when free, every other diagonal entry with ``Re < 0``), the
        leaders affinely independent, and (small N) the dense check agrees.
    kernel_residual : float
        ``‖M [P, 1]‖_F / (‖M‖_F ‖[P, 1]‖_F)`` on the returned ``M``.
    kernel_bound_ratio : float
        Largest row ratio ``|(M [P, 1])ᵢ| / boundᵢ`` with the rounding bound
        ``boundᵢ = 8 (d + 2) ε |λᵢ| (‖[Pᵢ, 1]‖ + Σₖ |αᵢₖ| ‖[P_aₖ, 1]‖)``;
        at most 1 when the kernel holds to rounding.
    zero_multiplicity : int
        Number of zero eigenvalues read off the structure (``d + 1`` free, 0 pinned).
    semisimple : bool
        The zero eigenvalue has as many eigenvectors as its multiplicity
        (leaders' rows zero, follower rows independent).
    margin : float
        ``−max Re λ`` over the eigenvalues other than the formation's zeros.
    left_residual : float
        ``‖W [P, 1] − I‖`` for the left eigenvectors ``W`` (free leaders; 0 pinned).
    equilibrium_residual : float
        Pinned: ``‖M X* + C‖ / (‖M‖ ‖X*‖ + ‖C‖)`` at the predicted limit ``X*``; 0 free.
    dense : dict or None
        Small N: ``{"zero_eigenvalues": count, "max_real": …, "rank": …}`` from
        ``numpy.linalg.eigvals`` and the SVD of the dense ``M``.
    method : str
        ``"structure"`` or ``"structure+dense"``.
    tolerance : float
    notes : tuple of str
    """

    converges: bool
    kernel_residual: float
    kernel_bound_ratio: float
    zero_multiplicity: int
    semisimple: bool
    margin: float
    left_residual: float
    equilibrium_residual: float
    dense: dict[str, float] | None
    method: str
    tolerance: float
    notes: tuple[str, ...] = ()


@dataclass(frozen=True, eq=False)
class AffineDesign:
    """A d-dimensional affine formation: closed loop, affine control and verification.

    Attributes
    ----------
    formation : ndarray, shape (N, d)
        ``P``.
    plan : AnchorPlan
        Leaders, order, anchors, barycentric weights.
    closed_loop : scipy.sparse.csr_array, shape (N, N)
        ``M`` (the same on every axis): ``Ẋ = M X + C``.
    forcing : ndarray, shape (N, d)
        ``C`` (nonzero on pinned leaders' rows only).
    gain : scipy.sparse.csr_array, shape (N, N)
        ``F = B⁻¹ (M − A)``.
    offset : ndarray, shape (N, d)
        ``g = B⁻¹ C``; the control is ``u = F X + g`` on each axis.
    a, b : ndarray, shape (N,)
        The agents' per-axis dynamics ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``.
    eigenvalues : ndarray, shape (N,)
        The diagonal of ``M`` in node order (its spectrum, by structure).
    targets : ndarray (d + 1, d) or None
        Pinned leaders' targets, rows in ``plan.leaders`` order.
    leader_gains : ndarray (d + 1,) or None
        ``kₗ`` of the pinned leaders.
    target_map : AffineMap or None
        Pinned: the map ``P ↦ X(∞)`` (a similar copy or not, stated).
    verification : AffineVerification
    """

    formation: np.ndarray
    plan: AnchorPlan
    closed_loop: sp.csr_array
    forcing: np.ndarray
    gain: sp.csr_array
    offset: np.ndarray
    a: np.ndarray
    b: np.ndarray
    eigenvalues: np.ndarray
    targets: np.ndarray | None
    leader_gains: np.ndarray | None
    target_map: AffineMap | None
    verification: AffineVerification
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.formation.shape[0])

    @property
    def dimension(self) -> int:
        return int(self.formation.shape[1])

    @property
    def pinned(self) -> bool:
        return self.targets is not None

    def leader_system(self) -> np.ndarray:
        """``[P_L, 1]`` ((d + 1) × (d + 1)), leaders in ``plan.leaders`` order."""
        P_L = self.formation[self.plan.leaders]
        return np.hstack([P_L, np.ones((P_L.shape[0], 1))])

    def left_eigenvectors(self) -> sp.csr_array:
        """``W`` ((d + 1) × N) with ``W M = 0`` and ``W [P, 1] = I`` (free leaders).

        Supported on the leaders' columns: ``[P_L, 1]⁻¹``.  For pinned leaders
        ``M`` has no zero eigenvalue; the limit is :meth:`limit`.  O(N).
        """
        inv = np.linalg.inv(self.leader_system())  # (d+1)×(d+1), well conditioned (checked)
        d1 = inv.shape[0]
        rows = np.repeat(np.arange(d1), d1)
        cols = np.tile(self.plan.leaders, d1)
        return sp.csr_array((inv.ravel(), (rows, cols)), shape=(d1, self.n))

    def predicted_map(self, X0: Any = None) -> AffineMap:
        """The affine map of the limit: from ``X(0)`` (free) or the targets (pinned)."""
        if self.targets is not None:
            assert self.target_map is not None
            return self.target_map
        if X0 is None:
            raise InvalidInputError("free leaders: give X(0) to predict the affine image.")
        x0 = as_matrix("X0", X0, rows=self.n, cols=self.dimension)
        return AffineMap.from_matrix(np.linalg.solve(self.leader_system(), x0[self.plan.leaders]))

    def limit(self, X0: Any = None) -> np.ndarray:
        """``X(∞) = P G + 1 tᵀ`` (N × d) for this start (free) or any start (pinned)."""
        return self.predicted_map(X0).apply(self.formation)


def similar_copy(
    points: Any, *, scale: float = 1.0, rotation: Any = None, translation: Any = None
) -> np.ndarray:
    """``s · points · Rᵀ + 1 τᵀ``: targets for pinned leaders at a chosen pose.

    Parameters
    ----------
    points : (N, d) array_like
        The points to move (a formation ``P``, or its leaders' rows).
    scale : float
        ``s > 0``.
    rotation : (d, d) array_like, optional
        An orthogonal matrix ``R`` (default identity).
    translation : (d,) array_like, optional
        ``τ`` (default 0).

    O(N d²).
    """
    pts = as_matrix("points", points)
    d = pts.shape[1]
    R = np.eye(d) if rotation is None else as_matrix("rotation", rotation, rows=d, cols=d)
    if not np.allclose(R @ R.T, np.eye(d), atol=1e-9):
        raise InvalidInputError("rotation must be an orthogonal matrix (R Rᵀ = I).")
    tau = np.zeros(d) if translation is None else as_vector("translation", translation, length=d)
    s = as_positive("scale", scale)
    assert s is not None
    return s * pts @ R.T + tau


# ---------------------------------------------------------------------------
# construction


def _anchor_plan(
    P: Any, *, leaders: Any = None, anchors: Any = None, allowed: Any = None
) -> AnchorPlan:
    """Dispatch: ``anchors`` given, else ``allowed`` links, else the automatic choice."""
    if anchors is not None:
        if allowed is not None:
            raise InvalidInputError("give either anchors or allowed links, not both.")
        plan = given_anchors(P, anchors)
        if leaders is not None and not np.array_equal(np.sort(np.asarray(leaders)), plan.leaders):
            raise InvalidInputError(
                f"leaders {list(leaders)} differ from the agents without anchors "
                f"{plan.leaders.tolist()}; omit leaders when giving anchors."
            )
        return plan
    if allowed is not None:
        return anchors_from_allowed(P, allowed, leaders=leaders)
    return automatic_anchors(P, leaders=leaders)


def checked_plan(
    P: Any, *, leaders: Any = None, anchors: Any = None, allowed: Any = None
) -> tuple[np.ndarray, AnchorPlan]:
    """``P`` checked and its anchor plan, refused when its amplification is too large.

    Shared by :func:`affine_formation` and :func:`designer.affine_team.affine_team_formation`.

    Raises
    ------
    IllConditionedError
        Amplification above :data:`MAX_AMPLIFICATION` (the agents are named).
    """
    plan = _anchor_plan(P, leaders=leaders, anchors=anchors, allowed=allowed)
    amplification = float(plan.amplification.max())
    if not amplification <= MAX_AMPLIFICATION:
        worst = np.flatnonzero(plan.amplification > MAX_AMPLIFICATION)
        raise IllConditionedError(
            f"the anchors extrapolate too far: agent(s) {worst[:20].tolist()} would move by up "
            f"to {amplification:.3g} times a leader's displacement (rounding alone by "
            f"{amplification * np.finfo(float).eps:.3g} relative), so their limit is not "
            "determined in floating point; choose leaders spread across the formation, allow "
            "longer links (each follower's anchors around it), or give anchors.",
            condition=amplification,
            agents=worst.tolist(),
        )
    return as_matrix("P", P), plan


def _follower_eigenvalues(eigenvalues: Any, margin: float, plan: AnchorPlan) -> np.ndarray:
    n = plan.n
    lam = np.full(n, -margin)
    if eigenvalues is not None:
        vec = as_vector("eigenvalues", eigenvalues, length=n)
        if np.iscomplexobj(vec):
            raise InvalidInputError(
                "eigenvalues must be real: every axis shares one real closed loop."
            )
        lam = vec.copy()
    fol = plan.followers
    bad = fol[~(lam[fol] < 0)]
    if bad.size:
        raise InvalidInputError(
            f"the followers' eigenvalues must be negative (stable); agent(s) "
            f"{bad[:20].tolist()} have {lam[bad[:20]].tolist()}.",
            agents=bad.tolist(),
        )
    lam[plan.leaders] = 0.0
    return lam


def _leader_gains(leader_gain: Any, d1: int) -> np.ndarray:
    if np.ndim(leader_gain) == 0:
        k = as_positive("leader_gain", leader_gain)
        return np.full(d1, k)
    vec = as_vector("leader_gain", leader_gain, length=d1)
    if np.iscomplexobj(vec) or not np.all(vec > 0):
        raise InvalidInputError("leader_gain must be positive real numbers, one per leader.")
    return vec


def _closed_loop(plan: AnchorPlan, lam: np.ndarray, leader_diag: np.ndarray) -> sp.csr_array:
    n = plan.n
    d1 = plan.anchors.shape[1]
    fol = plan.followers
    rows = np.concatenate([np.arange(n), np.repeat(fol, d1)])
    cols = np.concatenate([np.arange(n), plan.anchors[fol].ravel()])
    diag = lam.copy()
    diag[plan.leaders] = leader_diag
    vals = np.concatenate([diag, (-lam[fol][:, None] * plan.weights[fol]).ravel()])
    keep = vals != 0
    M = sp.csr_array((vals[keep], (rows[keep], cols[keep])), shape=(n, n))
    M.sum_duplicates()
    return M


def _verify(
    P: np.ndarray,
    plan: AnchorPlan,
    M: sp.csr_array,
    C: np.ndarray,
    limit: np.ndarray | None,
    tol: float,
    pinned: bool,
) -> AffineVerification:
    """Checks on the returned ``M`` (not on the plan that built it)."""
    n, d = P.shape
    eps = np.finfo(float).eps
    notes: list[str] = []
    ok = True
    ext = np.hstack([P, np.ones((n, 1))])
    # 1. kernel residual against a rounding bound, row by row
    R = M @ ext
    scale_m = float(np.sqrt((M.data**2).sum())) or 1.0
    fol = plan.followers
    # pinned leaders' rows are −kₗ eₗ by design: the kernel is the followers' rows
    kernel_residual = float(np.linalg.norm(R[fol]) / (scale_m * np.linalg.norm(ext)))
    row_norm = np.abs(ext).max(axis=1)
    absM = abs(M)
    bound = 8 * (d + 2) * eps * (absM @ row_norm)
    ratio = np.zeros(n)
    resid = np.abs(R).max(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio[fol] = np.where(
            bound[fol] > 0, resid[fol] / bound[fol], np.where(resid[fol] > 0, np.inf, 0)
        )
    bound_ratio = float(ratio.max()) if n else 0.0
    if bound_ratio > 1.0:
        ok = False
        worst = int(np.argmax(ratio))
        notes.append(
            f"M [P, 1] is not zero to rounding at agent {worst} (residual {resid[worst]:.3g}, "
            f"{bound_ratio:.3g} times its rounding bound)."
        )
    # 2. structure: strictly lower triangular off the diagonal in the order
    pos = np.empty(n, dtype=np.int64)
    pos[plan.order] = np.arange(n)
    coo = M.tocoo()
    off = coo.row != coo.col
    if np.any(pos[coo.col[off]] >= pos[coo.row[off]]):
        ok = False
        notes.append("M is not triangular in the anchor order: the spectrum is not its diagonal.")
    diag = M.diagonal()
    is_leader = np.zeros(n, dtype=bool)
    is_leader[plan.leaders] = True
    leader_rows_off = np.any(off & is_leader[coo.row] & (coo.data != 0))
    if pinned:
        zeros = 0
        others = diag
    else:
        zeros = int(np.count_nonzero(diag[plan.leaders] == 0.0))
        if leader_rows_off or zeros != d + 1:
            ok = False
            notes.append("the leaders' rows of M are not zero.")
        others = diag[~is_leader]
    semisimple = (not pinned) and not leader_rows_off and bool(np.all(diag[~is_leader] != 0))
    margin = float(-others.max()) if others.size else float("inf")
    if not margin > 0:
        ok = False
        notes.append(
            f"an eigenvalue other than the formation's zeros has Re ≥ 0 (margin {margin:.3g})."
        )
    # 3. the leaders span the space, left eigenvectors / equilibrium
    leader_sys = ext[plan.leaders]
    cond = float(np.linalg.cond(leader_sys))
    if not cond < 1e8:
        ok = False
        notes.append(f"the leaders' points are (nearly) affinely dependent (condition {cond:.3g}).")
    left_residual = 0.0
    equilibrium_residual = 0.0
    if pinned:
        assert limit is not None
        E = M @ limit + C
        denom = scale_m * float(np.linalg.norm(limit)) + float(np.linalg.norm(C)) or 1.0
        equilibrium_residual = float(np.linalg.norm(E) / denom)
        if equilibrium_residual > 1e3 * eps * max(1.0, float(plan.amplification.max())) * (d + 2):
            ok = False
            notes.append(
                f"the predicted limit is not an equilibrium (residual {equilibrium_residual:.3g})."
            )
    else:
        W = np.linalg.inv(leader_sys)
        left_residual = float(np.abs(W @ leader_sys - np.eye(d + 1)).max())
        # W M = W · (leaders' rows of M), which the structure check found zero
    amplification = float(plan.amplification.max())
    if amplification > NOTE_AMPLIFICATION:
        worst = int(np.argmax(plan.amplification))
        notes.append(
            f"agent {worst}'s limit moves by up to {amplification:.3g} times a leader's "
            f"displacement (amplification; rounding alone moves it by about "
            f"{amplification * eps:.3g} relative): the anchors extrapolate; spread the leaders "
            "across the formation or allow longer links."
        )
    dense = None
    method = "structure"
    if n <= DENSE_CHECK_MAX:
        method = "structure+dense"
        Md = M.toarray()
        ev = np.linalg.eigvals(Md)
        mscale = max(1.0, float(np.abs(Md).max()))
        near_zero = np.abs(ev) <= 1e-6 * mscale
        sv = np.linalg.svd(Md, compute_uv=False)
        rank = int(np.count_nonzero(sv > tol * max(sv[0], 1.0) * n))
        max_real = float(ev[~near_zero].real.max()) if np.any(~near_zero) else float("-inf")
        dense = {
            "zero_eigenvalues": int(near_zero.sum()),
            "max_real": max_real,
            "rank": rank,
        }
        expect_zero = 0 if pinned else d + 1
        if int(near_zero.sum()) != expect_zero or rank != n - expect_zero or not max_real < 0:
            ok = False
            notes.append(
                f"the dense check disagrees: {int(near_zero.sum())} eigenvalues at zero "
                f"(expected {expect_zero}), rank {rank}, largest other real part {max_real:.3g}."
            )
    return AffineVerification(
        converges=ok,
        kernel_residual=kernel_residual,
        kernel_bound_ratio=bound_ratio,
        zero_multiplicity=zeros,
        semisimple=semisimple,
        margin=margin,
        left_residual=left_residual,
        equilibrium_residual=equilibrium_residual,
        dense=dense,
        method=method,
        tolerance=tol,
        notes=tuple(notes),
    )


@historical("P, *, a, b, allowed", positions="P", agents="a, b", allowed_links="allowed")
def affine_formation(
    positions: Any,
    *,
    agents: Any = None,
    leaders: Any = None,
    anchors: Any = None,
    allowed_links: Any = None,
    eigenvalues: Any = None,
    margin: float = 1.0,
    targets: Any = None,
    pose: dict[str, Any] | None = None,
    leader_gain: Any = 1.0,
    tol: float = 1e-9,
) -> AffineDesign:
    """A d-dimensional affine formation by the barycentric closed form (docs/theory.md §13).

    Parameters
    ----------
    positions : array_like, shape (N, d), d = 2 or 3
        The formation ``P`` (real points, one row per agent).  The historical
        keywords ``P=``, ``a=``, ``b=`` and ``allowed=`` are still accepted.
    agents : (a, b), mapping or Agents, optional
        Per-axis first-order agents ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ``, arrays of shape
        (N,) (default ``a = 0``, ``b = 1``; either entry of the pair may be ``None``).
    leaders : sequence of int, optional
        ``d + 1`` affinely independent leaders (default: chosen, see
        :func:`designer.anchors.select_leaders`).
    anchors : (N, d + 1) int array or dict, optional
        Given anchors (:func:`designer.anchors.given_anchors`).
    allowed_links : (source, target) pairs or N × N boolean matrix, optional
        Anchors only among allowed in-neighbours
        (:func:`designer.anchors.anchors_from_allowed`).
    eigenvalues : array_like, shape (N,), optional
        Real, negative at the followers (leader entries ignored); default ``−margin``.
    margin : float
        Default followers' eigenvalue ``−margin``.
    targets : array_like, shape (d + 1, d), optional
        Pin the leaders: row ``k`` is the target of the ``k``-th leader (in the
        order of ``leaders`` as given, or of ``plan.leaders`` when chosen).
        Omitted (and no ``pose``): free leaders (the formation up to an affine map).
    pose : dict, optional
        Pin the leaders at a similar copy of their points instead of ``targets``:
        ``{"scale": s, "rotation": R, "translation": τ}`` (any subset; see
        :func:`similar_copy`), so the whole team reaches ``s P Rᵀ + 1 τᵀ``.
    leader_gain : float or array_like (d + 1,)
        ``kₗ`` of the pinned leaders' ``ẋₗ = −kₗ (xₗ − Tₗ)``.
    tol : float
        Relative tolerance (reported; the rank test of the dense check).

    Returns
    -------
    AffineDesign

    Raises
    ------
    InvalidInputError
        Degenerate ``P`` (coplanar in 3-D, collinear in 2-D, coincident points),
        bad shapes or anchors; the message says what to change.
    InfeasibleDesignError
        Allowed links leave some agents without ``d + 1`` usable anchors (named).
    IllConditionedError
        The anchors' amplification (see :mod:`designer.anchors`) exceeds
        :data:`MAX_AMPLIFICATION`: the agents are named.

    Notes
    -----
    O(N) after the anchor choice (O(N log N) automatic); no dense matrix above
    :data:`DENSE_CHECK_MAX` agents.

    Examples
    --------
    >>> import numpy as np, designer
    >>> P = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.]])
    >>> d = designer.affine_formation(P, leaders=[0, 1, 2, 3], targets=2 * P[[0, 1, 2, 3]])
    >>> bool(d.verification.converges), d.target_map.is_similarity
    (True, True)
    >>> np.allclose(d.limit(), 2 * P)
    True
    >>> d = designer.affine_formation(P, pose={"scale": 3.0, "translation": [0, 0, 5]})
    >>> np.allclose(d.limit(), 3 * P + [0, 0, 5])
    True
    """
    tol = as_tolerance(tol)
    margin_value = as_positive("margin", margin)
    assert margin_value is not None
    Parr, plan = checked_plan(positions, leaders=leaders, anchors=anchors, allowed=allowed_links)
    n, d = Parr.shape
    a, b = diagonal_arrays(agents)
    a_vec = np.zeros(n) if a is None else as_vector("a", a, length=n)
    b_vec = np.ones(n) if b is None else as_vector("b", b, length=n)
    if np.iscomplexobj(a_vec) or np.iscomplexobj(b_vec):
        raise InvalidInputError("a and b must be real (each axis has the same real dynamics).")
    zero_b = np.flatnonzero(b_vec == 0)
    if zero_b.size:
        raise InvalidInputError(
            f"b is zero at agent(s) {zero_b[:20].tolist()}: those agents have no input; give "
            "every agent a nonzero b.",
            agents=zero_b.tolist(),
        )
    lam = _follower_eigenvalues(eigenvalues, margin_value, plan)
    if pose is not None:
        if targets is not None:
            raise InvalidInputError("give either targets or pose, not both.")
        if not isinstance(pose, dict) or set(pose) - {"scale", "rotation", "translation"}:
            raise InvalidInputError(
                "pose must be a dict with keys among 'scale', 'rotation', 'translation'."
            )
        targets = similar_copy(Parr[plan.leaders], **pose)
        leaders = None  # rows follow plan.leaders
    C = np.zeros((n, d))
    target_rows = None
    gains = None
    target_map = None
    limit = None
    if targets is not None:
        T = as_matrix("targets", targets, rows=d + 1, cols=d)
        if np.iscomplexobj(T):
            raise InvalidInputError("targets must be real positions ((d + 1) × d).")
        gains = _leader_gains(leader_gain, d + 1)
        # rows of T follow the leaders as the user listed them; store in plan.leaders order
        given = plan.leaders if leaders is None else np.asarray(leaders, dtype=np.int64)
        where = {int(v): k for k, v in enumerate(given.tolist())}
        target_rows = T[[where[int(v)] for v in plan.leaders.tolist()]]
        gains = gains[[where[int(v)] for v in plan.leaders.tolist()]]
        C[plan.leaders] = gains[:, None] * target_rows
        leader_ext = np.hstack([Parr[plan.leaders], np.ones((d + 1, 1))])
        target_map = AffineMap.from_matrix(np.linalg.solve(leader_ext, target_rows))
        limit = target_map.apply(Parr)
        M = _closed_loop(plan, lam, -gains)
    else:
        M = _closed_loop(plan, lam, np.zeros(d + 1))
    verification = _verify(Parr, plan, M, C, limit, tol, targets is not None)
    inv_b = 1.0 / b_vec
    F = sp.csr_array(sp.diags_array(inv_b) @ (M - sp.diags_array(a_vec)))
    F.sum_duplicates()
    g = inv_b[:, None] * C
    return AffineDesign(
        formation=Parr,
        plan=plan,
        closed_loop=M,
        forcing=C,
        gain=F,
        offset=g,
        a=a_vec,
        b=b_vec,
        eigenvalues=np.asarray(M.diagonal(), dtype=np.float64),
        targets=target_rows,
        leader_gains=gains,
        target_map=target_map,
        verification=verification,
    )
