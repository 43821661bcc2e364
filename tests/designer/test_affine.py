"""designer.affine: d-dimensional affine formations, checked by independent recomputation.

Every property is recomputed from the returned closed loop with dense numpy/scipy
(kernel, eigenvalues, rank, null space of Mᵀ) and an independent ODE integration
(solve_ivp, DOP853), never from the design's own verification.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from designer import InfeasibleDesignError, InvalidInputError
from designer.affine import affine_formation, similar_copy
from designer.anchors import select_leaders


def _rotation(angles: np.ndarray) -> np.ndarray:
    """A 3-D rotation from three angles (product of axis rotations, independent of scipy)."""
    a, b, c = angles
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    return rz @ ry @ rx


def _ode_final(M: np.ndarray, C: np.ndarray, X0: np.ndarray, t_end: float) -> np.ndarray:
    n, d = X0.shape
    sol = solve_ivp(
        lambda _t, x: (M @ x.reshape(n, d) + C).ravel(),
        (0.0, t_end),
        X0.ravel(),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    assert sol.success
    return sol.y[:, -1].reshape(n, d)


def _independent_limit(M: np.ndarray, P: np.ndarray, X0: np.ndarray) -> np.ndarray:
    """``[P 1] W X0`` with ``W`` from the null space of ``Mᵀ`` (scaled so ``W [P 1] = I``)."""
    n = P.shape[0]
    ext = np.hstack([P, np.ones((n, 1))])
    Z = sla.null_space(M.T, rcond=1e-10).T  # (d+1) × n, rows span the left kernel
    W = np.linalg.solve(Z @ ext, Z)
    return ext @ (W @ X0)


formations = st.builds(
    lambda seed, n, d: np.random.default_rng(seed).normal(size=(n, d)),
    st.integers(0, 2**32 - 1),
    st.integers(5, 24),
    st.sampled_from([2, 3]),
)


@settings(max_examples=40)
@given(P=formations, seed=st.integers(0, 2**32 - 1))
def test_free_leaders_kernel_spectrum_and_limit(P: np.ndarray, seed: int) -> None:
    n, d = P.shape
    design = affine_formation(P)
    assert design.verification.converges, design.verification.notes
    M = design.closed_loop.toarray()
    ext = np.hstack([P, np.ones((n, 1))])
    # M [P 1] = 0 recomputed densely
    assert np.abs(M @ ext).max() <= 1e-12 * max(1.0, np.abs(M).max()) * np.abs(ext).max()
    # exactly d + 1 zero eigenvalues, the rest stable
    ev = np.linalg.eigvals(M)
    zero = np.abs(ev) < 1e-7
    assert zero.sum() == d + 1
    assert ev[~zero].real.max() < -1e-3
    # semisimple: the kernel has dimension d + 1
    assert np.linalg.matrix_rank(M, tol=1e-9 * np.abs(M).max()) == n - d - 1
    # trajectories end at the affine image predicted from X(0)
    X0 = np.random.default_rng(seed).normal(size=(n, d))
    predicted = design.limit(X0)
    assert np.allclose(predicted, _independent_limit(M, P, X0), atol=1e-9)
    final = _ode_final(M, design.forcing, X0, 60.0)
    assert np.abs(final - predicted).max() < 1e-6
    # and the limit is an affine image of P: P G + 1 tᵀ with G, t from the fit
    fit, *_ = np.linalg.lstsq(ext, final, rcond=None)
    assert np.abs(ext @ fit - final).max() < 1e-6


@settings(max_examples=25)
@given(
    P=formations.filter(lambda p: p.shape[1] == 3),
    angles=st.tuples(*[st.floats(-np.pi, np.pi)] * 3),
    scale=st.floats(0.2, 5.0),
    shift=st.tuples(*[st.floats(-10, 10)] * 3),
)
def test_pinned_leaders_reach_the_rotated_scaled_copy(
    P: np.ndarray, angles: tuple[float, float, float], scale: float, shift: tuple[float, ...]
) -> None:
    n = P.shape[0]
    R = _rotation(np.asarray(angles))
    leaders = select_leaders(P)
    targets = scale * P[leaders] @ R.T + np.asarray(shift)
    design = affine_formation(P, leaders=leaders, targets=targets, leader_gain=2.0)
    assert design.verification.converges, design.verification.notes
    assert design.target_map is not None and design.target_map.is_similarity
    M = design.closed_loop.toarray()
    ev = np.linalg.eigvals(M)
    assert ev.real.max() < 0  # pinned: no zero eigenvalue left
    copy = scale * P @ R.T + np.asarray(shift)
    X0 = np.random.default_rng(n).normal(size=(n, 3)) * 3
    final = _ode_final(M, design.forcing, X0, 60.0)
    assert np.abs(final - copy).max() < 1e-6
    # the control law itself: u = F x + g with ẋ = a x + b u gives the same loop
    F = design.gain.toarray()
    assert np.allclose(np.diag(design.a) + np.diag(design.b) @ F, M, atol=1e-13)
    assert np.allclose(design.b[:, None] * design.offset, design.forcing, atol=1e-13)


def test_pinned_with_agent_dynamics_and_non_similar_targets() -> None:
    rng = np.random.default_rng(3)
    P = rng.normal(size=(14, 3))
    a = rng.uniform(-1, 1, size=14)
    b = rng.uniform(0.5, 2, size=14) * rng.choice([-1, 1], size=14)
    leaders = [0, 1, 2, 3]
    targets = P[leaders] @ np.diag([1.0, 2.0, 0.5]) + 1.0  # stretched: not a similar copy
    design = affine_formation(P, a=a, b=b, leaders=leaders, targets=targets)
    assert design.verification.converges
    assert design.target_map is not None and not design.target_map.is_similarity
    assert "not a similar copy" in design.target_map.describe()
    # the closed loop from the agents' own dynamics and the returned affine control
    F = design.gain.toarray()
    M = np.diag(a) + np.diag(b) @ F
    C = b[:, None] * design.offset
    final = _ode_final(M, C, rng.normal(size=(14, 3)), 60.0)
    assert np.abs(final - (P @ np.diag([1.0, 2.0, 0.5]) + 1.0)).max() < 1e-6
    # targets follow the leaders in the order given
    shuffled = affine_formation(P, leaders=[3, 1, 0, 2], targets=targets[[3, 1, 0, 2]])
    assert np.allclose(shuffled.limit(), design.limit())


def test_verification_catches_a_broken_loop() -> None:
    P = np.random.default_rng(0).normal(size=(10, 3))
    design = affine_formation(P)
    from designer.affine import _verify

    broken = design.closed_loop.copy()
    broken.data[-1] *= 1.0 + 1e-6  # one anchor weight off: M [P 1] ≠ 0
    v = _verify(P, design.plan, broken, design.forcing, None, 1e-9, False)
    assert not v.converges and v.kernel_bound_ratio > 1


@pytest.mark.parametrize(
    ("P", "words"),
    [
        (np.c_[np.random.default_rng(1).normal(size=(8, 2)), np.zeros(8)], ["plane", "2-D"]),
        (np.outer(np.arange(6.0), [1.0, 2.0, 3.0]), ["line"]),
        (np.outer(np.arange(6.0), [1.0, 2.0]), ["line"]),
        (np.vstack([np.eye(3), np.zeros(3), np.eye(3)[:1]]), ["coincident", "[0, 4]"]),
        (np.eye(3), ["at least"]),
        (np.ones((5, 4)), ["2 or 3 columns"]),
    ],
    ids=["coplanar-3d", "collinear-3d", "collinear-2d", "coincident", "too-few", "4-d"],
)
def test_degenerate_formations_are_refused(P: np.ndarray, words: list[str]) -> None:
    with pytest.raises(InvalidInputError) as err:
        affine_formation(P)
    for w in words:
        assert w in str(err.value)


def test_affinely_dependent_leaders_are_refused() -> None:
    P = np.vstack([np.eye(3), np.zeros(3), [[1.0, 1.0, 1.0]], [[0.5, 0.5, 0.0]]])
    with pytest.raises(InvalidInputError, match="not affinely independent"):
        affine_formation(P, leaders=[0, 1, 5, 3])  # 5 lies in the plane of 0, 1, 3


def test_similar_copy_and_docstring_example() -> None:
    P = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.0]])
    R = _rotation(np.array([0.1, 0.2, 0.3]))
    T = similar_copy(P, scale=2.0, rotation=R, translation=[1, 2, 3])
    assert np.allclose(T, 2.0 * P @ R.T + [1, 2, 3])
    with pytest.raises(InvalidInputError, match="orthogonal"):
        similar_copy(P, rotation=2 * np.eye(3))


def test_eigenvalues_are_checked() -> None:
    P = np.random.default_rng(0).normal(size=(8, 3))
    with pytest.raises(InvalidInputError, match="negative"):
        affine_formation(P, eigenvalues=np.ones(8))
    lam = -np.linspace(1, 3, 8)
    design = affine_formation(P, eigenvalues=lam)
    fol = design.plan.followers
    assert np.allclose(design.eigenvalues[fol], lam[fol])
    assert np.allclose(
        np.sort(np.linalg.eigvals(design.closed_loop.toarray()).real)[:4], np.sort(lam[fol])[:4]
    )


def test_allowed_links_are_respected_and_infeasible_agents_named() -> None:
    rng = np.random.default_rng(5)
    P = rng.normal(size=(20, 3))
    # a k-nearest-neighbour allowed graph (each agent may listen to its 7 nearest)
    dist = np.linalg.norm(P[:, None] - P[None], axis=2)
    near = np.argsort(dist, axis=1)[:, 1:8]
    links = [(int(j), int(i)) for i in range(20) for j in near[i]]
    design = affine_formation(P, allowed=links)
    assert design.verification.converges
    M = design.closed_loop.toarray()
    allowed = np.zeros((20, 20), dtype=bool)
    for j, i in links:
        allowed[i, j] = True
    off = (M != 0) & ~np.eye(20, dtype=bool)
    assert not np.any(off & ~allowed)
    # six agents with only three allowed in-neighbours: each would have to lead
    few = [(j, i) for j, i in links if i not in (1, 4, 6, 9, 12, 15) or j in near[i][:3]]
    with pytest.raises(InfeasibleDesignError) as err:
        affine_formation(P, allowed=few)
    assert err.value.details["agents"] == [1, 4, 6, 9, 12, 15]
    # an agent whose allowed in-neighbours all lie on one plane
    Q = np.vstack([np.eye(3), np.zeros(3), [[0.3, 0.3, 0.0]], [[0.2, 0.1, 0.0]], [[0.4, 0.4, 0.4]]])
    plane_links = [(0, 6), (1, 6), (3, 6), (4, 6), (5, 6)]  # 0,1,3,4,5 all have z = 0
    plane_links += [(j, i) for i in (4, 5) for j in (0, 1, 2, 3)]
    with pytest.raises(InfeasibleDesignError) as err:
        affine_formation(Q, allowed=plane_links, leaders=[0, 1, 2, 3])
    assert err.value.details["agents"] == [6]
    assert "6" in str(err.value)


def test_given_anchors() -> None:
    P = np.random.default_rng(2).normal(size=(7, 3))
    anchors = np.full((7, 4), -1)
    anchors[4] = [0, 1, 2, 3]
    anchors[5] = [0, 1, 2, 4]
    anchors[6] = [5, 4, 1, 0]
    design = affine_formation(P, anchors=anchors)
    assert design.verification.converges
    assert design.plan.depth.tolist() == [0, 0, 0, 0, 1, 2, 3]
    M = design.closed_loop.toarray()
    assert set(np.flatnonzero(M[6]).tolist()) == {0, 1, 4, 5, 6}
    cyclic = anchors.copy()
    cyclic[4] = [0, 1, 2, 6]
    with pytest.raises(InvalidInputError, match="cycle"):
        affine_formation(P, anchors=cyclic)
    flat = np.vstack([np.eye(3), np.zeros(3), [[0.2, 0.3, 0.0]], [[0.5, 0.5, 0.5]]])
    bad = np.full((6, 4), -1)
    bad[4] = [0, 1, 3, 2]
    bad[5] = [0, 1, 3, 4]  # 0, 1, 3, 4 all have z = 0
    with pytest.raises(InvalidInputError, match=r"agent\(s\) \[5\]"):
        affine_formation(flat, anchors=bad)


def test_pose_pins_the_automatic_leaders_and_the_examples_run() -> None:
    import doctest

    import designer.affine

    P = np.random.default_rng(4).normal(size=(9, 3))
    R = _rotation(np.array([0.4, -0.2, 0.9]))
    design = affine_formation(P, pose={"scale": 1.5, "rotation": R, "translation": [1, 0, 0]})
    assert np.allclose(design.limit(), 1.5 * P @ R.T + [1, 0, 0], atol=1e-12)
    with pytest.raises(InvalidInputError, match="pose"):
        affine_formation(P, pose={"angle": 1.0})
    assert doctest.testmod(designer.affine, raise_on_error=False).failed == 0


def test_extrapolating_anchors_are_refused_or_reported() -> None:
    from designer import IllConditionedError

    t = np.arange(40.0)
    P = np.c_[np.cos(t), np.sin(t), 0.3 * t]  # a helix, each point anchored to the 4 before it
    anchors = np.full((40, 4), -1)
    for i in range(4, 40):
        anchors[i] = [i - 4, i - 3, i - 2, i - 1]
    with pytest.raises(IllConditionedError) as err:
        affine_formation(P, anchors=anchors)
    # the amplification Σ|α| g recomputed independently along the chain
    g = np.ones(40)
    for i in range(4, 40):
        ext = np.c_[P[anchors[i]], np.ones(4)].T
        alpha = np.linalg.solve(ext, np.r_[P[i], 1.0])
        g[i] = np.abs(alpha) @ g[anchors[i]]
    assert err.value.details["agents"] == np.flatnonzero(g > 1e12).tolist()
    # a shorter chain passes, with the amplification stated in the notes
    short = affine_formation(P[:16], anchors=anchors[:16])
    assert short.verification.converges
    assert np.isclose(short.plan.amplification.max(), g[:16].max(), rtol=1e-6)
    assert any("amplification" in note for note in short.verification.notes) == (
        g[:16].max() > 1e6
    )
