"""designer.formations: Problems 1–3 against the paper and independent recomputation."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import linear_sum_assignment

from designer import (
    InvalidInputError,
    NotAchievableError,
    RigidControl,
    as_agents,
    assign,
    circular_motion,
    formation,
    rigid_formation,
    rigid_vector_field,
)
from designer.agents import Agents
from tests import paper_data as P

A7 = np.diag(P.SEC7_A).copy()
B7 = np.diag(P.SEC7_B).copy()
PRINTED = 5.0001e-5  # half a unit of the fourth printed digit


def _printed(gain, printed):
    G = gain.toarray() if sp.issparse(gain) else np.asarray(gain)
    np.testing.assert_allclose(G.real, printed.real, atol=PRINTED, rtol=0)
    np.testing.assert_allclose(G.imag, printed.imag, atol=PRINTED, rtol=0)


def _dense_loop(design):
    """M = A + B F recomputed from the returned gain with dense matrices."""
    A, B = design.agents.dense()
    F = design.gain.toarray() if sp.issparse(design.gain) else np.asarray(design.gain)
    M = A + B @ F
    got = design.closed_loop.toarray() if sp.issparse(design.closed_loop) else design.closed_loop
    np.testing.assert_allclose(got, M, atol=1e-12 * max(1.0, np.abs(M).max()))
    return M


def _matched(got, want):
    cost = np.abs(np.asarray(got)[:, None] - np.asarray(want)[None, :])
    rows, cols = linear_sum_assignment(cost)
    return cost[rows, cols].max()


# ---------------------------------------------------------------------------
# the paper's Section VII, through the new functions, to the printed digits


@pytest.mark.parametrize("form", ["1-D", "2-D"])
def test_pentagon_custom_design(form):
    a, b = (A7, B7) if form == "1-D" else (P.SEC7_A, P.SEC7_B)
    design = formation(
        a, b, P.W5, topology="custom", eigenvalues=P.PENTAGON_EIG, eigenvectors=P.PENTAGON_V
    )
    _printed(design.gain, P.PENTAGON_F)
    M = _dense_loop(design)
    v = design.verification
    assert v.converges and v.method == "residual" and design.structure == {"kind": "dense"}
    assert _matched(np.linalg.eigvals(M), P.PENTAGON_EIG) < 1e-9
    assert v.margin == pytest.approx(1.0)
    np.testing.assert_allclose(M @ P.W5, 0, atol=1e-12)
    w = v.left_eigenvector
    np.testing.assert_allclose(w @ M, 0, atol=1e-12)
    assert w @ P.W5 == pytest.approx(1)
    assert design.graph.has_spanning_tree  # "the topology determined by F contains a spanning tree"


@pytest.mark.parametrize("eigenvalues", [[-1, -2, -3], P.RIGID_EIG], ids=["followers", "full-list"])
def test_rigid_pentagon_gain(eigenvalues):
    design = rigid_formation(A7, B7, P.W5, 10.0, eigenvalues=eigenvalues)
    _printed(design.gain, P.RIGID_F)
    M = _dense_loop(design)
    assert design.problem == "rigid" and design.verification.converges
    assert design.graph.is_k_rooted([0, 1])  # "2-rooted with nodes 1 and 2 the only two roots"
    np.testing.assert_allclose(M @ np.ones(5), 0, atol=1e-12)
    np.testing.assert_allclose(M @ P.W5, 0, atol=1e-12)
    assert _matched(np.linalg.eigvals(M), [0, 0, -1, -2, -3]) < 1e-9
    assert design.extras["size"] == 10.0 and design.extras["leaders"] == (0, 1)
    assert design.extras["leader_distance"] == pytest.approx(10 * abs(P.W5[1] - P.W5[0]))
    # the eigenvectors of eq. (2rooted)
    np.testing.assert_allclose(design.eigenvectors, P.RIGID_V)
    assert sp.issparse(design.gain)


def test_target_encircling_gain():
    design = circular_motion(A7, B7, P.W5, 1.0, target=True, eigenvalues=[-1, -2, -3, -4])
    _printed(design.gain, P.ENCIRCLE_F)
    M = _dense_loop(design)
    v = design.verification
    assert design.problem == "circular" and v.converges
    assert design.extras["target_index"] == 5 and design.extras["rate"] == 1.0
    assert design.graph.roots == (5,)  # the target is the root
    np.testing.assert_allclose(M[5], 0, atol=1e-15)  # ẋ₆ = 0: the target stays put
    f = np.append(P.W5, 0)
    np.testing.assert_allclose(M @ np.ones(6), 0, atol=1e-12)
    np.testing.assert_allclose(M @ f, 1j * f, atol=1e-12)
    assert _matched(np.linalg.eigvals(M), P.ENCIRCLE_EIG) < 1e-9
    np.testing.assert_allclose(design.eigenvectors, P.ENCIRCLE_V)
    np.testing.assert_allclose(design.agents.a, np.diag(P.ENCIRCLE_A))
    np.testing.assert_allclose(design.agents.b, np.diag(P.ENCIRCLE_B))


def test_target_encircling_motion_circles_the_target():
    design = circular_motion(A7, B7, P.W5, 1.0, target=True, eigenvalues=[-1, -2, -3, -4])
    M = _dense_loop(design)
    x0 = np.array([1 - 0.5j, -2 + 2j, -2 + 1j, -1 + 1j, -1j, 1 + 1j])  # the paper's x(0)
    w_center, w_form = design.extras["left_eigenvectors"]
    c, c_prime = w_center @ x0, w_form @ x0
    assert c == pytest.approx(1 + 1j)  # the centre is the target's position
    f = design.formation
    for t in (30.0, 31.3):
        xt = sla.expm(M * t) @ x0  # diagonalizable, well-conditioned V: expm is fine here
        np.testing.assert_allclose(xt, c + c_prime * f * np.exp(1j * t), atol=1e-9)
    np.testing.assert_allclose(design.verification.left_eigenvector, w_center)


def test_section_iv_a_coupled_A():
    design = formation(
        P.COUPLED_A,
        np.eye(4),
        P.SQUARE_F,
        topology="custom",
        eigenvalues=P.SQUARE_EIG,
        eigenvectors=P.SQUARE_V,
    )
    _printed(design.gain, P.COUPLED_F)
    M = _dense_loop(design)
    np.testing.assert_allclose(M, P.SQUARE_CLOSED_LOOP, atol=1e-12)
    assert design.verification.converges
    # the physical links 0→? are cancelled: the gain talks more than the closed loop
    assert set(design.graph.edges) < set(design.graph.communication_edges)


def test_line_topology_closed_loop_matches_the_papers_eigenstructure():
    # formation(topology="line") = the closed loop that eq. (line eig) assigns
    # (docs/theory.md §4, §10)
    n = 5
    f = P.W5
    design = formation(A7, B7, f, topology="line")
    M = _dense_loop(design)
    want = np.diag(np.r_[0, -np.ones(n - 1)]).astype(complex)
    want[np.arange(1, n), np.arange(n - 1)] = f[1:] / f[:-1]
    np.testing.assert_allclose(M, want, atol=1e-12)
    V = np.zeros((n, n), complex)
    V[:, 0] = f
    for j in range(1, n):
        V[n - j :, j] = -f[n - j :]
    via_assign = assign(P.SEC7_A, P.SEC7_B, np.r_[0, -np.ones(n - 1)], V, block_sizes=[1, n - 1])
    np.testing.assert_allclose(via_assign.closed_loop, M, atol=1e-9)
    assert design.graph.kind == "line" and design.block_sizes == (1, n - 1)
    assert design.structure["kind"] == "tree" and design.structure["root"] == 0
    np.testing.assert_array_equal(design.structure["parent"], [-1, 0, 1, 2, 3])
    assert design.verification.converges and design.verification.method == "structure"


def test_every_structured_topology_on_the_section_vii_agents():
    for topology in ("star", "cycle", "line"):
        design = formation(A7, B7, P.W5, topology=topology)
        M = _dense_loop(design)
        assert design.graph.kind == topology
        assert design.verification.converges, design.verification.notes
        assert design.verification.margin == pytest.approx(1.0)
        if topology != "line":
            got = np.linalg.eigvals(M)
            assert -np.sort(got.real)[-2] == pytest.approx(1.0, rel=1e-9)


# ---------------------------------------------------------------------------
# property tests: random heterogeneous agents (unstable ones too), random complex f


def _complex_f(data, n):
    mags = np.array(data.draw(st.lists(st.floats(0.5, 2.0), min_size=n, max_size=n)))
    phases = np.array(data.draw(st.lists(st.floats(0, 2 * np.pi), min_size=n, max_size=n)))
    return mags * np.exp(1j * phases)


@settings(max_examples=40)
@given(
    data=st.data(),
    topology=st.sampled_from(["star", "cycle", "line", "tree"]),
    coupled=st.booleans(),
)
def test_structured_designs_converge_as_verified(data, topology, coupled):
    n = data.draw(st.integers(4, 7))
    a = np.array(data.draw(st.lists(st.floats(-5, 5), min_size=n, max_size=n)))
    b = np.array(data.draw(st.lists(st.floats(0.3, 4), min_size=n, max_size=n)))
    b *= np.array(data.draw(st.lists(st.sampled_from([-1.0, 1.0]), min_size=n, max_size=n)))
    f = _complex_f(data, n)
    kwargs = {}
    if topology == "tree":
        kwargs["parent"] = [-1, 0, 0, 1] + [data.draw(st.integers(0, i - 1)) for i in range(4, n)]
    if topology in ("star", "tree"):
        kwargs["eigenvalues"] = -np.array(
            data.draw(st.lists(st.floats(0.5, 4), min_size=n - 1, max_size=n - 1))
        )
    margin = data.draw(st.floats(0.5, 2.0))
    if coupled:
        seed = data.draw(st.integers(0, 2**16))
        A = np.diag(a) + np.random.default_rng(seed).normal(size=(n, n)) * 0.5
        design = formation(A, np.diag(b), f, topology=topology, margin=margin, **kwargs)
        assert isinstance(design.gain, np.ndarray)
    else:
        design = formation(a, b, f, topology=topology, margin=margin, **kwargs)
        assert sp.issparse(design.gain) and sp.issparse(design.closed_loop)
        assert design.gain.nnz <= 2 * n
    v = design.verification
    assert v.converges, v.notes
    M = _dense_loop(design)
    got = np.linalg.eigvals(M)
    zero = int(np.argmin(np.abs(got)))
    assert abs(got[zero]) < 1e-6
    rest = np.delete(got, zero)
    assert np.all(rest.real < 0)  # Problem 1 holds on the recomputed closed loop
    np.testing.assert_allclose(M @ f, 0, atol=1e-10 * np.abs(M).max())
    w = v.left_eigenvector
    np.testing.assert_allclose(w @ M, 0, atol=1e-10 * np.abs(M).max() * np.abs(w).max())
    assert w @ f == pytest.approx(1)
    if topology == "line":
        # −margin repeated, defective: no eig compare.  With a full A the formation layer adds a
        # dense eigen-solve, whose eigenvalues of a Jordan block of size k are only good to
        # about eps^(1/k) — so only the structure-only margin is exact.
        rel = 1e-2 if "eigensolve" in v.method else 1e-6
        assert v.margin == pytest.approx(margin, rel=rel)
    else:
        assert _matched(got, design.eigenvalues) < 1e-6
        assert v.margin == pytest.approx(-rest.real.max(), rel=1e-6)
    assert design.graph.kind == topology or coupled  # full A may add physical links


def test_left_eigenvector_predicts_the_limit():
    rng = np.random.default_rng(3)
    n = 6
    a, b = rng.normal(size=n) * 2, rng.uniform(0.5, 2, size=n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    design = formation(a, b, f, topology="star", eigenvalues=-np.arange(1.0, n))
    M = _dense_loop(design)
    x0 = rng.normal(size=n) + 1j * rng.normal(size=n)
    limit = (design.verification.left_eigenvector @ x0) * f
    np.testing.assert_allclose(sla.expm(M * 40.0) @ x0, limit, atol=1e-12 * np.abs(limit).max())


def test_large_structured_design_is_verified_by_structure():
    n = 200_000
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=n) * 3, rng.uniform(0.5, 2, size=n) * rng.choice([-1, 1], size=n)
    f = np.exp(2j * np.pi * rng.random(n))
    for topology in ("star", "line", "cycle"):
        design = formation(a, b, f, topology=topology)
        assert design.verification.converges
        assert sp.issparse(design.gain) and design.gain.nnz <= 2 * n
        assert design.verification.formation_residual < 1e-14
        assert design.graph.kind == topology
        # the cycle's margin is certified minus a rounding bound (its gains are ~n²/2π²)
        assert design.verification.margin == pytest.approx(
            1.0, rel=1e-6 if topology != "cycle" else 1e-3
        )
        assert design.verification.margin <= 1.0 + 1e-9


def test_real_data_give_real_gains():
    design = formation([1.0, -2.0, 0.5], [1.0, 2.0, -1.0], [1.0, 1.0, 1.0], topology="star")
    assert design.verification.is_real and design.gain.dtype == np.float64
    design = formation(A7, B7, P.W5, topology="star")
    assert not design.verification.is_real and np.iscomplexobj(design.gain.data)


# ---------------------------------------------------------------------------
# designs that do not converge are reported as such


def test_unstable_eigenvalue_is_reported_not_hidden():
    design = formation(A7, B7, P.W5, topology="star", eigenvalues=[-1, 0.5, -2, -3])
    v = design.verification
    assert not v.converges and v.margin == pytest.approx(-0.5)
    assert any("agent 2 has closed-loop eigenvalue" in note for note in v.notes)
    M = _dense_loop(design)
    assert np.linalg.eigvals(M).real.max() == pytest.approx(0.5)


def test_custom_with_a_second_zero_or_unstable_eigenvalue():
    eig = np.array([0, 0, -2, -3, -4])
    design = formation(A7, B7, P.W5, topology="custom", eigenvalues=eig, eigenvectors=P.PENTAGON_V)
    assert not design.verification.converges
    assert any("0 is assigned 2 times" in note for note in design.verification.notes)
    eig = np.array([0, 1, -2, -3, -4])
    design = formation(A7, B7, P.W5, topology="custom", eigenvalues=eig, eigenvectors=P.PENTAGON_V)
    assert not design.verification.converges
    assert any("has Re ≥ 0" in note for note in design.verification.notes)


def test_perturbation_bound_blocks_uncertified_designs(monkeypatch):
    # a huge residual (forced) makes the eigenvalue bound exceed the margin
    import designer.formations as Fm
    import designer.small_custom as small

    monkeypatch.setattr(Fm, "_perturbation_bound", lambda theta, block: 10.0)
    # the one-pass path of a few diagonal agents uses the same bound (and then declines)
    monkeypatch.setattr(small, "perturbation_bound", lambda theta, block: 10.0)
    design = formation(
        A7, B7, P.W5, topology="custom", eigenvalues=P.PENTAGON_EIG, eigenvectors=P.PENTAGON_V
    )
    assert not design.verification.converges
    assert any("not certified" in note for note in design.verification.notes)
    assert Fm._perturbation_bound.__name__ == "<lambda>"


def test_perturbation_bound_formula():
    from designer.formations import _perturbation_bound

    assert _perturbation_bound(1e-12, 1) == 1e-12
    assert _perturbation_bound(1e-12, 3) == pytest.approx((4e-12) ** (1 / 3))
    assert _perturbation_bound(10.0, 2) == 20.0


# ---------------------------------------------------------------------------
# the rigid formation's control law


def test_rigid_control_and_vector_field():
    design = rigid_formation(A7, B7, P.W5, 5.0, eigenvalues=[-1, -2, -3])
    control = design.extras["control"]
    assert isinstance(control, RigidControl)
    rng = np.random.default_rng(1)
    x = rng.normal(size=5) + 1j * rng.normal(size=5)
    D2 = 25 * abs(P.W5[1] - P.W5[0]) ** 2
    r0 = (x[1] - x[0]) * (abs(x[1] - x[0]) ** 2 - D2)
    r1 = (x[0] - x[1]) * (abs(x[0] - x[1]) ** 2 - D2)
    u = control(x)
    F = design.gain.toarray()
    np.testing.assert_allclose(u, F @ x + np.r_[r0, r1, 0, 0, 0] / B7, atol=1e-12)
    field = rigid_vector_field(design)
    np.testing.assert_allclose(field(x), P.SEC7_A @ x + P.SEC7_B @ u, atol=1e-12)


@pytest.mark.parametrize("d", [5.0, 10.0, 15.0])
def test_rigid_formation_reaches_its_size(d):
    # Fig. 3: pentagons of sizes 5, 10, 15 from the paper's x(0)
    design = rigid_formation(A7, B7, P.W5, d, eigenvalues=[-1, -2, -3])
    field = rigid_vector_field(design)
    x0 = np.array([1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j])

    def rhs(_t, y):
        dx = field(y[:5] + 1j * y[5:])
        return np.concatenate([dx.real, dx.imag])

    sol = solve_ivp(rhs, (0, 30), np.r_[x0.real, x0.imag], method="LSODA", rtol=1e-10, atol=1e-12)
    x = sol.y[:5, -1] + 1j * sol.y[5:, -1]
    assert abs(x[1] - x[0]) == pytest.approx(design.extras["leader_distance"], rel=1e-6)
    # in {c·1 + d f e^{jθ}}: subtract the mean, compare shapes up to rotation
    xc, fc = x - x.mean(), d * (P.W5 - P.W5.mean())
    rotation = np.vdot(fc, xc) / abs(np.vdot(fc, xc))
    np.testing.assert_allclose(xc, rotation * fc, atol=1e-5 * d)


def test_rigid_with_full_agents():
    design = rigid_formation(P.SEC7_A, P.SEC7_B, P.W5, 2.0, eigenvalues=[-1, -2, -3])
    assert isinstance(design.gain, np.ndarray)
    _printed(design.gain, P.RIGID_F)
    x = np.arange(5) + 1j
    u = design.extras["control"](x)
    np.testing.assert_allclose(
        rigid_vector_field(design)(x), P.SEC7_A @ x + P.SEC7_B @ u, atol=1e-12
    )


def test_circular_motion_without_target():
    rng = np.random.default_rng(5)
    n = 5
    a, b = rng.normal(size=n) * 2, rng.uniform(0.5, 2, size=n)
    f = P.W5
    design = circular_motion(a, b, f, -2.0)
    M = _dense_loop(design)
    assert design.verification.converges and design.extras["target_index"] is None
    np.testing.assert_allclose(M @ np.ones(n), 0, atol=1e-12)
    np.testing.assert_allclose(M @ f, -2j * f, atol=1e-12)
    assert _matched(np.linalg.eigvals(M), [0, -2j, -1, -1, -1]) < 1e-8
    assert design.graph.is_k_rooted([0, 1]) or design.graph.roots == (0, 1)


def test_circular_motion_with_full_agents_and_target():
    design = circular_motion(P.SEC7_A, P.SEC7_B, P.W5, 1.0, target=True, eigenvalues=P.ENCIRCLE_EIG)
    _printed(design.gain, P.ENCIRCLE_F)
    assert design.agents.A.shape == (6, 6) and design.agents.B[5, 5] == 1.0


# ---------------------------------------------------------------------------
# agents


def test_as_agents_forms():
    diag = as_agents([1, 2], [3, 4])
    assert diag.is_diagonal and diag.n == 2
    full = as_agents(np.eye(3), np.ones((3, 1)))
    assert not full.is_diagonal and full.B.shape == (3, 1)
    assert as_agents(diag) is diag


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (([1, 2], [1, 0]), r"b is zero at agent\(s\) \[1\]"),
        (([1, 2], np.eye(2)), "give either 1-D a and b"),
        ((np.ones((2, 3)), np.eye(2)), "A must be square"),
        ((np.eye(2), np.ones((2, 3))), "B must be n×m with m ≤ n"),
        ((np.eye(2), np.ones((3, 1))), "B must have 2 rows"),
        (([1, 2],), "b \\(or B\\) is missing"),
        ((Agents(a=np.ones(2), b=np.ones(2)), [1, 1]), "either an Agents object or a and b"),
        (([1, np.inf], [1, 1]), "non-finite"),
        (([1, 2], [1, 1, 1]), "b must have 2 entries"),
    ],
)
def test_as_agents_errors(args, message):
    with pytest.raises(InvalidInputError, match=message):
        as_agents(*args)


# ---------------------------------------------------------------------------
# every validation error of the formation layer


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: formation(A7, B7, P.W5, topology="ring"), "topology must be one of"),
        (lambda: formation(A7, B7, P.W5, topology="tree"), "topology='tree' needs parent="),
        (
            lambda: formation(A7, B7, P.W5, topology="cycle", eigenvalues=[0, -1, -1, -1, -1]),
            "the cycle's eigenvalues are fixed",
        ),
        (
            lambda: formation(A7, B7, P.W5, topology="line", eigenvalues=[0, -1, -1, -1, -1]),
            "the line's eigenvalues are fixed",
        ),
        (
            lambda: formation(A7, B7, P.W5, eigenvectors=P.PENTAGON_V),
            "apply to topology='custom' only",
        ),
        (lambda: formation(A7, B7, P.W5, parent=[-1, 0, 0, 0, 0]), "parent= applies to"),
        (
            lambda: formation(A7, B7, P.W5, topology="custom"),
            "needs eigenvalues= and eigenvectors=",
        ),
        (
            lambda: formation(
                A7,
                B7,
                P.W5,
                topology="custom",
                eigenvalues=P.PENTAGON_EIG,
                eigenvectors=P.PENTAGON_V,
                root=0,
            ),
            "apply to the structured topologies",
        ),
        (
            lambda: formation(
                A7,
                B7,
                np.ones(5),
                topology="custom",
                eigenvalues=P.PENTAGON_EIG,
                eigenvectors=P.PENTAGON_V,
            ),
            "no eigenvector column is parallel to f",
        ),
        (lambda: formation(A7, B7, P.W5, tol=0), "tol must be a number in"),
        (lambda: formation(A7, B7, P.W5, tol="x"), "tol must be a number in"),
        (lambda: formation(A7, B7, np.zeros(5)), "f is the zero vector"),
        (lambda: formation(A7, B7, P.W5[:4]), "f must have 5 entries"),
        (lambda: formation(A7, B7, np.r_[0, P.W5[1:]]), r"f is zero at node\(s\) \[0\]"),
        (lambda: formation(A7, B7, P.W5, topology="cycle", root=2), "a cycle has no root"),
        (
            lambda: formation(P.SEC7_A, P.SEC7_B[:, :3], P.W5),
            "needs one input per agent",
        ),
        (lambda: formation(A7, B7, P.W5, margin=-1), "margin must be a positive finite"),
        (lambda: rigid_formation(A7, B7, P.W5, 0.0), r"d must be a positive finite size"),
        (lambda: rigid_formation(A7, B7, P.W5, "big"), "d must be a positive number"),
        (
            lambda: rigid_formation(A7, B7, np.r_[1, 1, P.W5[2:]], 1.0),
            r"f\[0\] = f\[1\].*divides by f₁ − f₀",
        ),
        (lambda: rigid_formation([1.0], [1.0], [1.0], 1.0), "at least two agents"),
        (
            lambda: rigid_formation(A7, B7, P.W5, 1.0, eigenvalues=[-1, -2]),
            "must list the 3 followers' eigenvalues",
        ),
        (
            lambda: rigid_formation(A7, B7, P.W5, 1.0, eigenvalues=[0, -1, -1, -2, -3]),
            "starts with 0 and 0",
        ),
        (
            lambda: rigid_formation(P.SEC7_A, P.SEC7_B[:, :4], P.W5, 1.0),
            "needs one input per agent",
        ),
        (lambda: circular_motion(A7, B7, P.W5, 0.0), "finite nonzero angular rate"),
        (lambda: circular_motion(A7, B7, P.W5, 1j), "must be a real angular rate"),
        (lambda: circular_motion(A7, B7, P.W5, np.nan), "finite nonzero angular rate"),
        (lambda: circular_motion(A7, B7, P.W5, "fast"), "must be a real nonzero number"),
        (lambda: circular_motion(A7, B7, P.W5, 1.0, target=3), "target must be True"),
        (
            lambda: circular_motion(A7, B7, np.r_[0, P.W5[1:]], 1.0, target=True),
            r"f\[0\] = 0, but agent 0 circles the target",
        ),
        (
            lambda: circular_motion(A7, B7, np.r_[1, 1, P.W5[2:]], 1.0),
            r"f\[0\] = f\[1\]",
        ),
        (lambda: circular_motion([1.0], [1.0], [1.0], 1.0), "at least two agents"),
        (
            lambda: circular_motion(A7, B7, P.W5, 1.0, eigenvalues=[0, 2j, -1, -2, -3]),
            "starts with 0 and",
        ),
        (
            lambda: rigid_vector_field(formation(A7, B7, P.W5)),
            "needs a design from rigid_formation",
        ),
    ],
)
def test_validation_errors(call, message):
    with pytest.raises(InvalidInputError, match=message):
        call()


def test_custom_not_achievable_names_the_columns():
    # one input for five agents: an arbitrary pentagon is not achievable (Theorem 4)
    B = np.zeros((5, 1))
    B[0, 0] = 1.0
    with pytest.raises(NotAchievableError) as info:
        formation(
            P.SEC7_A,
            B,
            P.W5,
            topology="custom",
            eigenvalues=P.PENTAGON_EIG,
            eigenvectors=P.PENTAGON_V,
        )
    assert 0 in info.value.columns


def test_roots_and_trees_through_formation():
    from designer import spanning_tree

    design = formation(A7, B7, P.W5, topology="line", root=2)
    assert design.structure["root"] == 2 and design.graph.kind == "line"
    assert design.graph.roots == (2,)
    design = formation(A7, B7, P.W5, topology="star", root=4)
    assert design.graph.roots == (4,) and design.graph.kind == "star"
    parent, root = spanning_tree(5, [(3, 0), (0, 1), (0, 2), (2, 4), (1, 4)], root=3)
    design = formation(
        A7, B7, P.W5, topology="tree", parent=parent, root=root, eigenvalues=-np.arange(1.0, 5)
    )
    assert design.verification.converges and design.graph.roots == (3,)
    assert set(design.graph.edges) <= {(3, 0), (0, 1), (0, 2), (2, 4), (1, 4)}
    M = _dense_loop(design)
    assert _matched(np.linalg.eigvals(M), design.eigenvalues) < 1e-6


# --- review F1: the formation column's eigenvalue must be 0 (absolute), not small vs max|λ|


def test_custom_positive_zero_next_to_fast_modes_is_refused():
    """+1e-3 next to −1e6 was 'zero' to tol·max|λ|: converges=True on a diverging loop."""
    f = np.array([1.0, 2, 3])
    V = np.column_stack([f, [0, 1, 0], [0, 0, 1]])
    with pytest.raises(InvalidInputError, match=r"f is column 0 .* eigenvalue is 0\.001.*not 0"):
        formation(
            np.zeros(3),
            np.ones(3),
            f,
            topology="custom",
            eigenvalues=[1e-3, -1e6, -2e6],
            eigenvectors=V,
        )


@pytest.mark.parametrize("zero", [1e-12, -3e-10 + 2e-10j, 0.0])
@pytest.mark.parametrize("col", [0, 2])
def test_custom_formation_eigenvalue_is_assigned_exactly_zero(zero, col):
    f = np.array([1.0, 2, 3])
    V = np.eye(3)
    V[:, col] = f
    lam = np.array([-1e6, -2e6, -5e5], dtype=complex)
    lam[col] = zero
    d = formation(np.zeros(3), np.ones(3), f, topology="custom", eigenvalues=lam, eigenvectors=V)
    assert d.eigenvalues[col] == 0
    M = _dense_loop(d)
    spectrum = np.linalg.eigvals(M)
    nearest = int(np.argmin(np.abs(spectrum)))
    assert abs(spectrum[nearest]) <= 1e-9 * np.abs(spectrum).max()
    assert np.delete(spectrum, nearest).real.max() < 0
    assert d.verification.converges
    assert np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)


def test_custom_block_sizes_not_integers_is_invalid_input():
    f = np.array([1.0, 2, 3])
    with pytest.raises(InvalidInputError, match="block_sizes must be a non-empty list of positive"):
        formation(
            np.zeros(3),
            np.ones(3),
            f,
            topology="custom",
            eigenvalues=[0, -1, -2],
            eigenvectors=np.column_stack([f, [0, 1, 0], [0, 0, 1]]),
            block_sizes="ab",
        )


@pytest.mark.parametrize("problem", ["rigid", "circular"])
def test_two_leader_marginal_eigenvalues_held_to_leader_scale(problem):
    """Fast followers (−1e3) once widened the leaders' 0/jb test to tol·max|M|: with a leader
    drift of 3e8 the exact loop of the returned gain has its marginal modes 1e-8 away from
    0 and jb (40-digit check) and was certified.  Certified now means within tol."""
    import mpmath

    mpmath.mp.dps = 40
    a = np.array([1.2345678901, -0.7123456789, 0.3e-8, 0]) * 3e8
    b = np.array([0.7, 1.3, 0.9, 1.1])
    f = np.array([1, 1j, 2, -1])
    if problem == "rigid":
        d = rigid_formation(a, b, f, 1.0, eigenvalues=[-1e3, -2e3])
        marginal = [0.0, 0.0]
    else:
        d = circular_motion(a, b, f, 1.0, eigenvalues=[-1e3, -2e3])
        marginal = [0.0, 1j]
    F = d.gain.toarray() if sp.issparse(d.gain) else np.asarray(d.gain)
    M = mpmath.matrix(4, 4)
    for i in range(4):
        for j in range(4):
            M[i, j] = mpmath.mpf(b[i]) * mpmath.mpc(complex(F[i, j])) + (a[i] if i == j else 0)
    ev = sorted((complex(e) for e in mpmath.eig(M, left=False, right=False)), key=lambda z: z.real)
    miss = max(min(abs(e - m) for e in ev[-2:]) for m in marginal)
    assert miss > 1e-9  # the case is a real one: rounding moves the marginal modes past tol
    assert not d.verification.converges
    # review F7: margin is −max Re λ of the followers as designed, not a verdict
    assert d.verification.margin == pytest.approx(1e3)


def test_circular_left_eigenvector_is_the_centre_row():
    """review F5: for Problem 3 it is w₀ with w₀ᵀM = 0, w₀ᵀ1 = 1, w₀ᵀf = 0 (the centre)."""
    f = np.array([1, 2j, -1, 0.5])
    d = circular_motion(np.zeros(4), np.ones(4), f, 1.0)
    M = _dense_loop(d)
    w = d.verification.left_eigenvector
    np.testing.assert_allclose(w @ M, 0, atol=1e-12)
    assert w @ np.ones(4) == pytest.approx(1)
    assert abs(w @ f) <= 1e-12
    x0 = np.array([0.3, -1j, 2.0, 1 + 1j])
    x_t = sla.expm(M * 40 * np.pi) @ x0  # t = 20 turns: x → c·1 + c' f e^{jbt}, e^{jbt} = 1
    np.testing.assert_allclose(
        x_t - (w @ x0) * np.ones(4), (d.extras["left_eigenvectors"][1] @ x0) * f, atol=1e-8
    )
