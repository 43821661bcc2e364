"""designer.simulate: exact trajectories against independent references, the paper's examples.

References are never our own code: 40-digit mpmath ``expm`` (small n, a few
times) or a tight ``solve_ivp`` (DOP853, rtol 1e-12) on the closed loop
``M`` itself — not ``scipy.linalg.expm`` alone (docs/theory.md §9).
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from designer import (
    DesignError,
    IllConditionedError,
    InvalidInputError,
    SolverError,
    Trajectory,
    assign,
    graph_of,
    simulate,
)
from designer.agents import Agents
from designer.design import FormationDesign, Verification
from designer.formations import formation
from designer.two_leaders import circular_motion, rigid_formation
from tests import paper_data as P

X0_PAPER = np.array([1 + 1j, 1 - 0.5j, 1, 1j, -1 + 1j])  # Section VII
X0_ENCIRCLE = np.array([1 - 0.5j, -2 + 2j, -2 + 1j, -1 + 1j, -1j, 1 + 1j])

# ---------------------------------------------------------------------------
# independent references


def mp_reference(M, x0, times, dps=40):
    """``e^{M t} x0`` in 40-digit arithmetic (mpmath), for small n and a few times."""
    M = M.toarray() if sp.issparse(M) else np.asarray(M)
    with mpmath.workdps(dps):
        Mm = mpmath.matrix([[mpmath.mpc(complex(v)) for v in row] for row in M])
        xm = mpmath.matrix([mpmath.mpc(complex(v)) for v in x0])
        out = []
        for t in times:
            y = mpmath.expm(Mm * mpmath.mpf(float(t))) * xm
            out.append([complex(y[i]) for i in range(len(x0))])
    return np.array(out)


def ode_reference(M, x0, times, rtol=1e-12):
    """A tight DOP853 solve of ``ẋ = M x`` (complex packed in real)."""
    M = M.toarray() if sp.issparse(M) else np.asarray(M, complex)
    n = M.shape[0]
    R = np.block([[M.real, -M.imag], [M.imag, M.real]])
    sol = solve_ivp(
        lambda _t, y: R @ y,
        (0.0, float(times[-1])),
        np.r_[x0.real, x0.imag],
        method="DOP853",
        t_eval=times,
        rtol=rtol,
        atol=1e-14 * max(1.0, float(np.abs(x0).max())),
    )
    assert sol.success
    return (sol.y[:n] + 1j * sol.y[n:]).T


def assert_close(states, reference, rtol):
    scale = max(1.0, float(np.abs(reference).max()))
    err = float(np.abs(states - reference).max()) / scale
    assert err <= rtol, f"max error {err:.3e} > {rtol:.0e}"


def formation_design(M, f, problem="scalable", *, V=None, eig=None, sizes=None, **kw):
    """A FormationDesign around a given closed loop (A = 0, B = I unless given)."""
    n = M.shape[0]
    graph = graph_of(M)
    ver = Verification(
        converges=True,
        margin=1.0,
        residual=0.0,
        formation_residual=0.0,
        condition=None,
        is_real=False,
        tolerance=1e-9,
        method="structure",
        left_eigenvector=kw.pop("left_eigenvector", None),
    )
    return FormationDesign(
        problem=problem,
        topology=kw.pop("topology", "custom"),
        agents=kw.pop("agents", Agents(a=np.zeros(n), b=np.ones(n))),
        formation=np.asarray(f, complex),
        gain=M,
        closed_loop=M,
        eigenvalues=np.zeros(n, complex) if eig is None else np.asarray(eig, complex),
        eigenvectors=V,
        block_sizes=tuple(sizes) if sizes is not None else (1,) * n,
        graph=graph,
        verification=ver,
        structure=kw.pop("structure", {"kind": "dense"}),
        extras=kw.pop("extras", {}),
    )


def line_eigenvectors(f):
    """Eq. (line eig): f, then the anti-triangular −f pattern (Jordan chain; docs/theory.md §10)."""
    n = len(f)
    V = np.zeros((n, n), complex)
    V[:, 0] = f
    for k in range(1, n):
        V[n - k :, k] = -np.asarray(f)[n - k :]
    return V


# ---------------------------------------------------------------------------
# the modal solution on random designs (Jordan blocks included)


@st.composite
def random_designs(draw):
    n = draw(st.integers(2, 6))
    seed = draw(st.integers(0, 2**32 - 1))
    jordan = draw(st.booleans())
    heterogeneous = draw(st.booleans())
    rng = np.random.default_rng(seed)
    sizes = []
    left = n
    while left:
        s = int(rng.integers(1, left + 1)) if jordan else 1
        sizes.append(s)
        left -= s
    block_eig = -rng.uniform(0.1, 3.0, len(sizes)) + 1j * rng.uniform(-2, 2, len(sizes))
    if draw(st.booleans()):
        block_eig[0] = 0.0  # a formation mode
    eig = np.repeat(block_eig, sizes)
    V = np.eye(n) + 0.6 * (rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n)))
    A = np.diag(rng.normal(size=n)) if heterogeneous else np.zeros((n, n))
    B = np.diag(rng.uniform(0.5, 2.0, n) * rng.choice([-1, 1], n)) if heterogeneous else np.eye(n)
    assume(np.linalg.cond(V) < 1e4)
    design = assign(A, B, eig, V, block_sizes=sizes)
    x0 = rng.normal(size=n) + 1j * rng.normal(size=n)
    return design, x0, sizes


@settings(max_examples=20)
@given(random_designs())
def test_modal_solution_matches_40_digit_expm(case):
    design, x0, sizes = case
    times = np.array([0.0, 0.37, 1.5, 4.0])
    traj = simulate(design, x0, times, method="modal")
    assert traj.method == "modal"
    reference = mp_reference(design.closed_loop, x0, times)
    assert_close(traj.states, reference, 1e-8)
    np.testing.assert_allclose(traj.states[0], x0, atol=1e-13 * max(1, np.abs(x0).max()))
    assert traj.condition is not None and traj.condition >= 1


@settings(max_examples=15)
@given(random_designs())
def test_expm_multiply_and_auto_match_a_tight_ode_solve(case):
    design, x0, _ = case
    times = np.linspace(0.0, 3.0, 7)
    reference = ode_reference(design.closed_loop, x0, times)
    for method in ("expm_multiply", "auto"):
        traj = simulate(design, x0, times, method=method)
        assert_close(traj.states, reference, 1e-8)


@pytest.mark.parametrize(("n", "growth"), [(8, 1.0), (12, 1.6), (20, 1.0)], ids=str)
def test_long_line_jordan_block_matches_mpmath(n, growth):
    # strongly non-normal: one Jordan block of size n − 1 and edge weights f_i/f_{i−1} of
    # modulus `growth` (docs/theory.md §4, line), the case where scipy.linalg.expm was seen off
    # by 3 %
    f = growth ** np.arange(n) * np.exp(2j * np.pi * np.arange(n) / n)
    design = assign(
        np.zeros((n, n)),
        np.eye(n),
        np.r_[0, -np.ones(n - 1)],
        line_eigenvectors(f),
        block_sizes=[1, n - 1],
    )
    assert design.graph.kind == "line"
    x0 = (1 + np.arange(n)) * np.exp(1j * np.arange(n))
    times = np.array([0.5, 3.0, 12.0])
    reference = mp_reference(design.closed_loop, x0, times)
    for method in ("modal", "expm_multiply"):
        traj = simulate(design, x0, times, method=method)
        assert_close(traj.states, reference, 1e-8)


def test_jordan_weights_do_not_overflow_at_long_times():
    # e^{−t} t^k / k! at t = 800 overflows if t^k and k! are formed on their own
    n = 30
    f = np.exp(2j * np.pi * np.arange(n) / n)
    design = assign(
        np.zeros((n, n)),
        np.eye(n),
        np.r_[0, -np.ones(n - 1)],
        line_eigenvectors(f),
        block_sizes=[1, n - 1],
    )
    x0 = np.arange(n) + 1j
    traj = simulate(design, x0, np.array([800.0]), method="modal")
    assert np.all(np.isfinite(traj.states))
    # by then the line has converged to x_0(0)/f_0 · f (root row zero)
    np.testing.assert_allclose(traj.states[0], x0[0] / f[0] * f, atol=1e-12)


# ---------------------------------------------------------------------------
# structured closed forms


def star_design(n, seed, *, root=0):
    rng = np.random.default_rng(seed)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    lam = -rng.uniform(0.2, 3.0, n) + 1j * rng.uniform(-1, 1, n)
    lam[root] = 0
    M = np.diag(lam).astype(complex)
    others = np.flatnonzero(np.arange(n) != root)
    M[others, root] = -lam[others] * f[others] / f[root]
    return M, f


@pytest.mark.parametrize("root", [0, 3])
def test_star_closed_form_matches_mpmath(root):
    M, f = star_design(6, 11, root=root)
    x0 = np.arange(6) * (1 - 1j) + 0.5j
    times = np.array([0.0, 0.2, 1.3, 6.0])
    for design in (
        formation_design(M, f, structure={"kind": "tree"}),
        formation_design(sp.csr_array(M), f, structure={"kind": "tree"}),
    ):
        traj = simulate(design, x0, times)
        assert traj.method == "star" and traj.metrics["root"] == root
        assert_close(traj.states, mp_reference(M, x0, times), 1e-12)
    # the formula: xᵢ(t) = e^{λᵢt}(xᵢ(0) − fᵢx_r(0)/f_r) + fᵢx_r(0)/f_r
    lam = np.diag(M)
    c = x0[root] / f[root]
    by_formula = np.exp(np.outer(times, lam)) * (x0 - f * c) + f * c
    assert_close(traj.states, by_formula, 1e-13)


def test_star_with_a_moving_root_and_equal_eigenvalues():
    # μ = λᵢ exercises the φ₁ limit of the closed form
    n = 4
    M = np.diag([-0.5, -0.5, -1.0, -0.5]).astype(complex)
    M[1:, 0] = [0.3, -1j, 2.0]
    x0 = np.array([1.0, 2j, -1, 3])
    times = np.array([0.5, 2.0, 5.0])
    traj = simulate(formation_design(M, np.ones(n)), x0, times)
    assert traj.method == "star"
    assert_close(traj.states, mp_reference(M, x0, times), 1e-12)


def cycle_loop(f, s):
    n = len(f)
    M = -s * np.eye(n, dtype=complex)
    i = np.arange(n)
    M[i, (i + 1) % n] = s * f / f[(i + 1) % n]
    return M


def test_cycle_closed_form_matches_mpmath():
    n = 7
    rng = np.random.default_rng(3)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    M = cycle_loop(f, 1.7)
    x0 = rng.normal(size=n) + 1j * rng.normal(size=n)
    times = np.array([0.0, 0.4, 2.5, 9.0])
    design = formation_design(sp.csr_array(M), f, structure={"kind": "cycle"}, topology="cycle")
    traj = simulate(design, x0, times)
    assert traj.method == "cycle" and traj.metrics["cycle_scale"] == pytest.approx(1.7)
    assert_close(traj.states, mp_reference(M, x0, times), 1e-12)
    # the cycle's limit: c = (1/n) Σ xᵢ(0)/fᵢ (w = 1/(n f)), found by the bordered solve
    assert traj.metrics["left_eigenvector_source"] == "bordered solve"
    long = simulate(design, x0, np.array([40.0]))
    c = np.mean(x0 / f)
    assert abs(long.metrics["c_predicted"] - c) < 1e-12
    assert long.target_distance < 1e-9 and long.limit_distance < 1e-9


def test_a_perturbed_cycle_is_not_taken_for_the_designed_one():
    n = 5
    f = np.exp(2j * np.pi * np.arange(n) / n)
    M = cycle_loop(f, 1.0)
    M[2, 0] = 1e-3  # one extra edge
    x0 = np.arange(n) + 0j
    times = np.array([1.0, 3.0])
    traj = simulate(formation_design(M, f, structure={"kind": "cycle"}), x0, times)
    assert traj.method == "expm_multiply"
    assert_close(traj.states, mp_reference(M, x0, times), 1e-12)
    with pytest.raises(InvalidInputError, match="method='cycle' needs the designed cycle"):
        simulate(formation_design(M, f), x0, times, method="cycle")


def test_sparse_tree_uses_expm_multiply_and_matches_mpmath():
    # a depth-3 tree (not a star): only the sparse closed loop is known
    parent = np.array([-1, 0, 0, 1, 1, 3, 2])
    n = parent.size
    rng = np.random.default_rng(5)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    lam = -rng.uniform(0.5, 2.0, n)
    lam[0] = 0
    M = sp.lil_array((n, n), dtype=complex)
    for i in range(1, n):
        M[i, i] = lam[i]
        M[i, parent[i]] = -lam[i] * f[i] / f[parent[i]]
    M = sp.csr_array(M)
    design = formation_design(M, f, structure={"kind": "tree", "parent": parent, "root": 0})
    x0 = rng.normal(size=n) + 1j * rng.normal(size=n)
    times = np.linspace(0, 5, 11)
    traj = simulate(design, x0, times)
    assert traj.method == "expm_multiply"
    reference = mp_reference(M, x0, times[[1, 4, 10]])
    assert_close(traj.states[[1, 4, 10]], reference, 1e-12)
    # a non-uniform grid goes interval by interval and agrees
    uneven = np.array([0.1, 0.35, 2.0, 5.0])
    traj2 = simulate(design, x0, uneven)
    assert_close(traj2.states[[2, 3]], mp_reference(M, x0, [2.0, 5.0]), 1e-12)
    # the tree's limit x_root(0)/f_root · f, with w = e_root/f_root from the bordered solve
    assert traj.metrics["c_predicted"] == pytest.approx(x0[0] / f[0], abs=1e-12)


def test_auto_falls_back_to_expm_multiply_when_V_is_poorly_conditioned():
    n = 4
    rng = np.random.default_rng(8)
    V = np.eye(n) + 0.5 * (rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n)))
    # columns 1 and 2 nearly parallel, cond ≈ 1e7; with equal eigenvalues M stays moderate
    V[:, 2] = V[:, 1] + 1e-7 * V[:, 2]
    eig = [0, -1, -1, -3]
    design = assign(np.zeros((n, n)), np.eye(n), eig, V)
    x0 = np.array([1, 1j, 2, -1])
    times = np.array([0.5, 2.0])
    traj = simulate(design, x0, times)
    assert traj.method == "expm_multiply"
    assert any("cond(V)" in note and "expm_multiply" in note for note in traj.notes)
    assert_close(traj.states, mp_reference(design.closed_loop, x0, times), 1e-8)
    forced = simulate(design, x0, times, method="modal")
    assert forced.method == "modal" and forced.condition > 1e6
    assert any("modal solution may be off" in note for note in forced.notes)


@pytest.mark.parametrize(
    ("topology", "method"),
    [("star", "star"), ("line", "expm_multiply"), ("tree", "expm_multiply"), ("cycle", "cycle")],
)
def test_formation_layer_designs_against_mpmath(topology, method):
    # heterogeneous agents (Section VII's), the structured closed forms of docs/theory.md §4
    n = 5
    kw = {"parent": np.array([-1, 0, 0, 1, 1])} if topology == "tree" else {}
    design = formation(np.diag(P.SEC7_A), np.diag(P.SEC7_B), P.W5, topology=topology, **kw)
    times = np.array([0.3, 2.0, 7.0])
    traj = simulate(design, X0_PAPER, times)
    assert traj.method == method
    M = design.closed_loop.toarray() if sp.issparse(design.closed_loop) else design.closed_loop
    assert_close(traj.states, mp_reference(M, X0_PAPER, times), 1e-12)
    # Proposition 1's limit (wᵀx(0)) f is reached (line: Jordan block, so give it time)
    long = simulate(design, X0_PAPER, np.array([60.0]))
    assert long.target_distance < 1e-9 and long.limit_distance < 1e-9
    assert n == design.n


def test_hierarchical_design_uses_expm_multiply_on_its_sparse_loop():
    from designer import hierarchical

    rng = np.random.default_rng(2)
    n = 9
    a = rng.normal(size=n)
    b = rng.uniform(0.5, 2.0, n) * rng.choice([-1, 1], n)
    f = np.exp(2j * np.pi * np.arange(n) / n)
    design = hierarchical(a, b, f, group_size=3)
    assert sp.issparse(design.closed_loop) and design.structure["kind"] == "hierarchical"
    x0 = rng.normal(size=n) + 1j * rng.normal(size=n)
    times = np.array([0.5, 3.0, 40.0])
    traj = simulate(design, x0, times)
    assert traj.method == "expm_multiply"
    assert_close(traj.states, mp_reference(design.closed_loop, x0, times), 1e-12)
    assert traj.target_distance < 1e-9 and traj.limit_distance < 1e-9


def test_a_formation_shrinking_to_the_origin_converges():
    # x_root(0) = 0: c = 0 and every agent goes to the origin, a point of span{f}; the
    # distance is relative to max(‖x(T)‖, ‖x(0)‖), not to the vanishing ‖x(T)‖ alone
    design = formation(np.diag(P.SEC7_A), np.diag(P.SEC7_B), P.W5, topology="star")
    x0 = np.array([0, 1, 2j, -1, 3])
    traj = simulate(design, x0, np.linspace(0, 40, 81))
    assert abs(traj.metrics["c_predicted"]) == 0
    assert np.abs(traj.final_state).max() < 1e-15
    assert traj.converged(1e-12)
    # an assignment whose every mode decays: the target set is the origin
    stable = assign(np.zeros((3, 3)), np.eye(3), [-1, -2, -3], np.eye(3) + 0.3)
    out = simulate(stable, [1, 2, 3], [0.0, 30.0])
    assert out.metrics["marginal_modes"] == [] and out.target_distance < 1e-12


# ---------------------------------------------------------------------------
# the paper's examples (Section VII): convergence at the stated final time


A7, B7 = np.diag(P.SEC7_A), np.diag(P.SEC7_B)


def test_pentagon_converges_by_t_20():
    design = assign(P.SEC7_A, P.SEC7_B, P.PENTAGON_EIG, P.PENTAGON_V)
    f = P.PENTAGON_V[:, 0]
    times = np.linspace(0, 20, 201)
    problem1 = formation(
        A7, B7, f, topology="custom", eigenvalues=P.PENTAGON_EIG, eigenvectors=P.PENTAGON_V
    )
    np.testing.assert_allclose(problem1.closed_loop, design.closed_loop, atol=1e-12)
    for d in (design, problem1):
        traj = simulate(d, X0_PAPER, times)
        assert traj.method == "modal"
        # distance of x(20) to span{f} relative to ‖x(20)‖: the slowest mode is e^{−t}
        assert traj.target_distance < 1e-6
        assert traj.converged()
        assert traj.metrics["c_error"] < 1e-6
        assert traj.limit_distance < 1e-6
    assert traj.problem == "scalable" and traj.metrics["left_eigenvector_source"] == "verification"
    # independent check of the prediction c = wᵀx(0): w from numpy's left eigenvectors
    evals, W = np.linalg.eig(design.closed_loop.T)
    w = W[:, np.argmin(np.abs(evals))]
    w = w / (w @ f)
    assert abs(traj.metrics["c_predicted"] - w @ X0_PAPER) < 1e-10
    assert_close(traj.states[-1], (w @ X0_PAPER) * f, 1e-6)
    # not yet converged at t = 2 (e^{−2} ≈ 0.14): the metric is not vacuous
    early = simulate(design, X0_PAPER, np.linspace(0, 2, 21))
    assert early.target_distance > 1e-3 and not early.converged()


def test_encircling_target_stays_put_and_the_agents_turn_at_rate_one():
    paper = assign(P.ENCIRCLE_A, P.ENCIRCLE_B, P.ENCIRCLE_EIG, P.ENCIRCLE_V)
    design = circular_motion(A7, B7, P.W5, 1.0, target=True, eigenvalues=P.ENCIRCLE_EIG)
    # the formation layer's two-leader design is the paper's eigenstructure
    M = design.closed_loop.toarray() if sp.issparse(design.closed_loop) else design.closed_loop
    np.testing.assert_allclose(M, paper.closed_loop, atol=1e-12)
    f = P.ENCIRCLE_V[:, 1]
    times = np.linspace(0, 25, 1001)
    traj = simulate(design, X0_ENCIRCLE, times)
    assert traj.method == "modal" and traj.problem == "circular"
    assert traj.target_distance < 1e-6  # x(25) in span{1, f}
    assert traj.limit_distance < 1e-6  # c·1 + c' f e^{j·25} predicted from x(0)
    assert traj.metrics["center_predicted"] == pytest.approx(1 + 1j, abs=1e-12)
    # the target (agent 5, the root) stays at its initial position 1 + j
    assert traj.metrics["target_index"] == 5
    assert traj.metrics["target_drift"] < 1e-12
    np.testing.assert_allclose(traj.states[:, 5], 1 + 1j, atol=1e-12)
    # counter-clockwise at rate b = 1 around the target, at a constant radius
    assert abs(traj.metrics["achieved_rate"] - 1.0) < 1e-6
    radius = np.abs(traj.states[-200:, :5] - (1 + 1j))
    np.testing.assert_allclose(radius, radius[-1, 0], rtol=1e-6)
    turn = np.angle((traj.states[-1, 0] - (1 + 1j)) / (traj.states[-26, 0] - (1 + 1j)))
    assert turn == pytest.approx(times[-1] - times[-26], rel=1e-6)  # +1 rad per unit time
    # the bare assignment gives the same trajectory, target set the span of {1, f}
    bare = simulate(paper, X0_ENCIRCLE, times)
    assert bare.problem is None and bare.metrics["marginal_modes"] == [0, 1]
    assert bare.target_distance < 1e-6
    np.testing.assert_allclose(bare.formation, f)
    assert_close(bare.states, traj.states, 1e-12)
    # the same design without its eigenvectors (a large one): expm_multiply, same answer
    sparse_only = formation_design(
        sp.csr_array(M),
        design.formation,
        "circular",
        extras=dict(design.extras),
        structure=dict(design.structure),
    )
    again = simulate(sparse_only, X0_ENCIRCLE, times[::40])
    assert again.method == "expm_multiply" and again.metrics["left_eigenvector_source"] == "extras"
    assert_close(again.states, traj.states[::40], 1e-10)


def leader_gap_exactly(x0, D, times):
    """The leaders' difference e = x₁ − x₀ obeys ė = −2e(|e|² − D²): |e|² is logistic."""
    e0 = x0[1] - x0[0]
    rho0 = abs(e0) ** 2
    rho = D**2 * rho0 / (rho0 + (D**2 - rho0) * np.exp(-4 * D**2 * times))
    return e0 / abs(e0) * np.sqrt(rho)


@pytest.mark.parametrize("d", [5, 10, 15])
def test_rigid_pentagon_reaches_size_d(d):
    paper = assign(P.SEC7_A, P.SEC7_B, P.RIGID_EIG, P.RIGID_V)
    design = rigid_formation(A7, B7, P.W5, d, eigenvalues=P.RIGID_EIG)
    M = design.closed_loop.toarray() if sp.issparse(design.closed_loop) else design.closed_loop
    np.testing.assert_allclose(M, paper.closed_loop, atol=1e-12)  # the paper's linear part
    times = np.linspace(0, 20, 401)
    traj = simulate(design, X0_PAPER, times)
    assert traj.method == "ode" and traj.problem == "rigid"
    assert traj.metrics["ode_method"] == "LSODA" and traj.metrics["rtol"] == 1e-10
    D = d * abs(P.W5[1] - P.W5[0])
    assert traj.metrics["target_leader_distance"] == pytest.approx(D, rel=1e-14)
    # at t = 20 the leaders are d|f₁ − f₀| apart and x is in {c·1 + d f e^{jθ}}
    assert traj.metrics["leader_distance_error"] < 1e-6
    assert traj.target_distance < 1e-6 and traj.converged()
    # the limit predicted from x(0) (conserved leader centre and direction) is reached
    assert traj.limit_distance < 1e-6
    # the leaders follow their exact solution all along; their centre never moves
    gap = traj.states[:, 1] - traj.states[:, 0]
    np.testing.assert_allclose(gap, leader_gap_exactly(X0_PAPER, D, times), rtol=1e-7, atol=1e-7)
    centre = traj.states[:, 0] + traj.states[:, 1]
    np.testing.assert_allclose(centre, X0_PAPER[0] + X0_PAPER[1], atol=1e-8)
    # the followers are the paper's pentagon of size d around the leaders
    rot = traj.metrics["rotation"]
    shape = traj.states[-1] - traj.metrics["center"]
    assert_close(shape, d * P.W5 * np.exp(1j * rot), 1e-6)


def test_rigid_ode_methods_agree():
    design = rigid_formation(A7, B7, P.W5, 5, eigenvalues=P.RIGID_EIG)
    times = np.linspace(0, 8, 81)
    stiff = simulate(design, X0_PAPER, times)
    explicit = simulate(design, X0_PAPER, times, ode_method="DOP853", rtol=1e-12)
    assert explicit.metrics["ode_method"] == "DOP853"
    assert_close(stiff.states, explicit.states, 1e-7)


def test_rigid_started_with_the_leaders_together_is_refused():
    design = rigid_formation(A7, B7, P.W5, 5)
    x0 = X0_PAPER.copy()
    x0[1] = x0[0]
    with pytest.raises(InvalidInputError, match=r"x0\[0\] = x0\[1\] = .*excluded case") as err:
        simulate(design, x0, [0, 1])
    assert err.value.details == {"leaders": [0, 1]}


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"method": "modal"}, "a rigid formation \\(Problem 2\\) is nonlinear"),
        ({"ode_method": "euler"}, "ode_method must be one of LSODA, DOP853"),
        ({"ode_max_evaluations": 0}, "ode_max_evaluations must be a positive integer"),
        ({"rtol": 0.0}, "rtol must be a number in \\(0, 1\\)"),
        ({"atol": -1.0}, "atol must be a positive number"),
    ],
    ids=["method", "ode_method", "budget", "rtol", "atol"],
)
def test_rigid_options_checked(kw, message):
    design = rigid_formation(A7, B7, P.W5, 5)
    with pytest.raises(InvalidInputError, match=message):
        simulate(design, X0_PAPER, [0, 1], **kw)


def test_rigid_solver_budget_is_a_solver_error():
    # leaders 1e40 apart: the distance loop's rate is ~1e80, far too stiff for the budget
    design = rigid_formation(A7, B7, P.W5, 5)
    x0 = np.array([0, 1e40, 0, 0, 0], complex)
    with pytest.raises(SolverError, match="needed more than 500 evaluations") as err:
        simulate(design, x0, [0, 1], ode_max_evaluations=500)
    assert err.value.code == "solver_failed"
    with pytest.raises(SolverError, match="stopped at t = 0: Required step size"):
        simulate(design, np.array([0, 1e60, 0, 0, 0], complex), [0, 1], ode_method="DOP853")


def test_assignment_without_formation_reports_its_marginal_modes():
    design = assign(np.zeros((4, 4)), np.eye(4), P.SQUARE_EIG, P.SQUARE_V)
    traj = simulate(design, [1, 2, 3, 4j], np.linspace(0, 20, 201))
    assert traj.target == "span of the modes with Re λ = 0"
    assert traj.metrics["marginal_modes"] == [0]
    assert traj.converged() and traj.metrics["c_error"] < 1e-6
    np.testing.assert_allclose(traj.formation, P.SQUARE_F)


# ---------------------------------------------------------------------------
# input checks: each error and its message


@pytest.fixture(scope="module")
def pentagon():
    return assign(P.SEC7_A, P.SEC7_B, P.PENTAGON_EIG, P.PENTAGON_V)


def test_x0_of_the_wrong_length(pentagon):
    with pytest.raises(InvalidInputError, match=r"x0 must have one entry per agent \(5\), got 4"):
        simulate(pentagon, np.ones(4), [0, 1])


def test_x0_not_finite(pentagon):
    with pytest.raises(InvalidInputError, match="x0 contains a non-finite value"):
        simulate(pentagon, [1, np.nan, 0, 0, 0], [0, 1])


@pytest.mark.parametrize(
    ("t", "message"),
    [
        ([0, 2, 1], r"t must be strictly increasing, but t\[2\] = 1 follows t\[1\] = 2"),
        ([0, 1, 1], r"strictly increasing"),
        ([-1, 0, 1], r"t must start at a time ≥ 0"),
        ([0, np.inf], r"t contains a non-finite value"),
        ([[0, 1]], r"t must be a 1-D vector"),
        ([0, 1j], r"t must be real sample times"),
        ([], r"t is empty"),
    ],
    ids=["decreasing", "repeated", "negative", "infinite", "2-D", "complex", "empty"],
)
def test_bad_time_grid(pentagon, t, message):
    with pytest.raises(InvalidInputError, match=message):
        simulate(pentagon, X0_PAPER, t)


def test_too_many_samples(pentagon):
    with pytest.raises(InvalidInputError, match=r"10001 samples, more than max_samples = 10000"):
        simulate(pentagon, X0_PAPER, np.linspace(0, 1, 10_001))
    with pytest.raises(InvalidInputError, match="more than max_samples = 5") as err:
        simulate(pentagon, X0_PAPER, np.arange(6.0), max_samples=5)
    assert err.value.details == {"samples": 6, "max_samples": 5}
    assert len(simulate(pentagon, X0_PAPER, np.arange(6.0), max_samples=6).times) == 6
    with pytest.raises(InvalidInputError, match="max_samples must be a positive integer"):
        simulate(pentagon, X0_PAPER, [0, 1], max_samples=0)


@pytest.mark.parametrize(
    ("method", "message"),
    [
        ("rk45", "method must be one of auto, modal, star, cycle, expm_multiply, ode"),
        ("ode", "method='ode' is for the nonlinear rigid formation"),
        ("star", "method='star' needs a closed loop whose only off-diagonal entries"),
        ("cycle", "method='cycle' needs the designed cycle"),
    ],
)
def test_methods_that_do_not_apply(pentagon, method, message):
    with pytest.raises(InvalidInputError, match=message):
        simulate(pentagon, X0_PAPER, [0, 1], method=method)


def test_modal_needs_eigenvectors():
    M, f = star_design(4, 2)
    M[2, 1] = 0.5  # no longer a star; a sparse design without V
    design = formation_design(sp.csr_array(M), f, structure={"kind": "tree"})
    with pytest.raises(InvalidInputError, match="method='modal' needs the design's eigenvector"):
        simulate(design, np.ones(4), [0, 1], method="modal")


def test_modal_with_a_singular_eigenvector_matrix_is_an_error():
    M, f = star_design(3, 4)
    V = np.ones((3, 3), complex)
    design = formation_design(M, f, V=V, eig=[0, -1, -2])
    with pytest.raises(IllConditionedError, match="singular or ill-conditioned"):
        simulate(design, np.ones(3), [0, 1], method="modal")


def test_not_a_design():
    with pytest.raises(
        InvalidInputError,
        match="simulate needs a designer.FormationDesign, Assignment or StructuredLoop",
    ):
        simulate(np.eye(3), np.ones(3), [0, 1])


def test_errors_are_value_errors_with_codes(pentagon):
    with pytest.raises(ValueError) as err:
        simulate(pentagon, np.ones(3), [0, 1])
    assert isinstance(err.value, DesignError)
    assert err.value.to_dict()["code"] == "invalid_input"


def test_trajectory_type(pentagon):
    traj = simulate(pentagon, X0_PAPER, np.array([0.5, 1.0]))
    assert isinstance(traj, Trajectory)
    assert traj.states.shape == (2, 5) and traj.states.dtype == np.complex128
    assert traj.n == 5
    np.testing.assert_array_equal(traj.initial_state, X0_PAPER)
    np.testing.assert_array_equal(traj.final_state, traj.states[-1])
    # x(0.5) is not x(0): the first sample is at t = 0.5, not at 0
    assert np.abs(traj.states[0] - X0_PAPER).max() > 1e-3


# ---------------------------------------------------------------------------
# double precision at the edges (issue 8, item 2)


def test_a_cycle_solution_that_overflows_is_refused():
    """y = x / f of a formation spread over 320 orders of magnitude is not a double."""
    import dataclasses

    design = formation(np.zeros(4), np.ones(4), [1.0, 1j, -1.0, -1j], topology="cycle")
    f = np.array([1e-160, 1.0, 1e160, 1.0], dtype=complex)
    n = f.size
    # the designed cycle s·diag(f)(P − I)diag(f)⁻¹ with s = 1, entries s fᵢ / fᵢ₊₁ up to 1e160
    M = -np.eye(n, dtype=complex)
    M[np.arange(n), (np.arange(n) + 1) % n] = f / np.roll(f, -1)
    spread = dataclasses.replace(design, formation=f, closed_loop=sp.csr_array(M))
    for method in ("auto", "cycle"):
        with pytest.raises(InvalidInputError, match=r"the cycle solution in y = x / f overflows"):
            simulate(spread, np.ones(n), [0.0, 1.0], method=method)


def test_coefficients_that_overflow_are_not_reported():
    """x(T) → c f with c ≈ 1e400 for f ≈ 1e-300 and x(0) ≈ 1e100: c is not a double."""
    f = 1e-300 * np.array([1.0, 2.0, 3.0])
    design = formation(np.zeros(3), np.ones(3), f, topology="star")
    x0 = 1e100 * np.array([1.0, -2.0, 0.5j])
    traj = simulate(design, x0, np.linspace(0.0, 40.0, 3))
    assert traj.metrics["c_fitted"] is None
    assert traj.limit is None and traj.limit_distance is None
    assert any("overflows double precision: not predicted" in note for note in traj.notes)
    # the state itself is fine: x(40) = x₀(0)·[1, 2, 3] up to e⁻⁴⁰ (the star's leader is fixed)
    np.testing.assert_allclose(traj.final_state, x0[0] * np.array([1, 2, 3]), rtol=1e-12)
    assert traj.target_distance < 1e-14


def test_fitted_coefficient_of_a_huge_formation():
    """c = fᴴx / fᴴf for f ≈ 1e200: fᴴf overflowed silently (BLAS) and c_fitted was 0."""
    f = 1e200 * np.array([1.0, 2.0, 3.0])
    design = formation(np.zeros(3), np.ones(3), f, topology="star")
    x0 = np.array([1.0, -2.0, 0.5j])
    traj = simulate(design, x0, np.linspace(0.0, 40.0, 3))
    # the limit is x₀(0)·[1, 2, 3] = c f with c = x₀(0) / f₀ = 1e-200
    assert traj.metrics["c_fitted"] == pytest.approx(1e-200, rel=1e-12)
    assert traj.metrics["c_predicted"] == pytest.approx(1e-200, rel=1e-12)


def test_rotation_rate_over_a_subnormal_time_span():
    """The rate is the phase change over the samples' time span: over 1e-310 the change is
    below rounding (the slope was about 1e294)."""
    n = 4
    f = np.exp(2j * np.pi * np.arange(n) / n)
    design = circular_motion(np.zeros(n), np.ones(n), f, 1.0)
    x0 = np.array([1.0, -2.0, 0.5j, 3.0])
    traj = simulate(design, x0, [0.0, 1e-310])
    assert traj.metrics["achieved_rate"] is None
    assert any("changes by less than its rounding" in note for note in traj.notes)
    np.testing.assert_allclose(traj.final_state, x0, rtol=1e-15)  # e^{M·1e-310} = I


def test_circular_limit_that_overflows_is_not_predicted():
    """c' = w₁ᵀx(0) with w₁ ≈ 1/f: for f ≈ 1e-300 and x(0) ≈ 1e61 it is not a double."""
    n = 4
    f = 1e-300 * np.exp(2j * np.pi * np.arange(n) / n)
    design = circular_motion(np.zeros(n), np.ones(n), f, 1.0)
    assert design.verification.converges
    x0 = 1e61 * np.array([1.0, -2.0, 0.5j, 3.0])
    traj = simulate(design, x0, np.linspace(0.0, 40.0, 161))
    assert traj.limit is None and "scale_predicted" not in traj.metrics
    assert any("c' = w₁ᵀx(0)" in note and "overflows" in note for note in traj.notes)
    assert np.all(np.isfinite(traj.states))


# ---------------------------------------------------------------------------
# designs that do not converge, and the work bound of expm_multiply (review F4, S1-1)


def _overflow_time(exponent_rate, x0_size):
    """The time at which e^{rate·t}·|x(0)| passes the largest double, in 40 digits."""
    mpmath.mp.dps = 40
    return float(
        (mpmath.log(mpmath.mpf(np.finfo(float).max)) - mpmath.log(x0_size)) / exponent_rate
    )


@pytest.mark.parametrize(
    ("make", "method"),
    [
        # a star with the follower eigenvalue +1: the library returns it with converges=False
        (lambda: formation(np.zeros(3), np.ones(3), [1, 2j, -1], eigenvalues=[1.0, -1]), "star"),
        (lambda: assign(np.zeros((2, 2)), np.eye(2), [1, -1], np.eye(2)), "modal"),
        (
            lambda: assign(np.zeros((3, 3)), np.eye(3), [1, 1, 1], np.eye(3), block_sizes=[3]),
            "modal",
        ),
    ],
)
def test_an_unstable_trajectory_that_overflows_is_refused(make, method):
    """e^{t} passes 1.8e308 near t = 709.8: an InvalidInputError naming the time, not a
    RuntimeWarning (an error under -W error) or inf in the states."""
    design = make()
    n = design.closed_loop.shape[0]
    x0 = np.ones(n)
    M = design.closed_loop
    lam = np.linalg.eigvals(M.toarray() if sp.issparse(M) else np.asarray(M))
    rate = float(lam.real.max())
    assert rate == pytest.approx(1.0)
    blow_up = _overflow_time(rate, 1.0)
    # before the overflow the trajectory is returned, finite, by the same method
    early = simulate(design, x0, [0.0, 0.9 * blow_up])
    assert early.method == method and np.all(np.isfinite(early.states))
    with pytest.raises(
        InvalidInputError, match=r"overflows double precision at about t = 1000"
    ) as err:
        simulate(design, x0, [0.0, 1.0, 1000.0])
    message = str(err.value)
    assert "last finite sample t = 1" in message and "Shorten t" in message
    assert "does not converge" in message or "Re λ = 1 > 0" in message
    assert f"near t ≈ {blow_up:.4g}" in message
    assert err.value.details["overflow_time"] == 1000.0


def _counted_products(M, x0, times):
    """Matrix–vector products scipy's expm_multiply really takes (a counting operator)."""
    from scipy.sparse.linalg import LinearOperator, expm_multiply

    A = sp.csr_array(M, dtype=complex)
    count = [0]

    def product(v, matrix):
        count[0] += 1 if v.ndim == 1 else v.shape[1]
        return matrix @ v

    op = LinearOperator(
        A.shape,
        matvec=lambda v: product(v, A),
        rmatvec=lambda v: product(v, A.conj().T),
        matmat=lambda v: product(v, A),
        rmatmat=lambda v: product(v, A.conj().T),
        dtype=complex,
    )
    start, stop = float(times[0]), float(times[-1])
    expm_multiply(op, x0, start=start, stop=stop, num=times.size, traceA=A.diagonal().sum())
    return count[0]


@pytest.mark.parametrize(
    ("margin", "t_final", "samples"),
    [(1.0, 20.0, 201), (30.0, 2.0, 21), (1e3, 1.0, 201), (1e3, 2.0, 3)],
)
def test_expm_work_bounds_the_products_expm_multiply_takes(margin, t_final, samples):
    """The estimate is an upper bound of the products counted on scipy's own run."""
    from designer.hierarchical import hierarchical
    from designer.trajectory_solutions import expm_work

    n = 10
    f = np.exp(2j * np.pi * np.arange(n) / n)
    design = hierarchical(
        np.linspace(-1, 1, n), np.ones(n), f, groups=[range(5), range(5, 10)], margin=margin
    )
    times = np.linspace(0.0, t_final, samples)
    products, work = expm_work(design.closed_loop, times)
    actual = _counted_products(design.closed_loop, np.ones(n, complex), times)
    assert actual <= products <= 8 * actual
    assert work == products * (design.closed_loop.nnz + n + 1000)


def test_a_simulation_over_its_work_budget_is_refused_before_it_runs():
    """The service's 460 s request (the decagon with margin 1e3 to t = 1000): refused at
    once with what to do; a budget it fits in changes nothing."""
    from designer.hierarchical import hierarchical
    from designer.trajectory_solutions import expm_work

    a, b = np.tile(np.diag(P.SEC7_A), 2), np.tile(np.diag(P.SEC7_B), 2)
    n = a.size
    f = np.exp(2j * np.pi * np.arange(n) / n)
    design = hierarchical(a, b, f, groups=[range(5), range(5, 10)], margin=1e3)
    times = np.linspace(0.0, 1000.0, 201)
    products, work = expm_work(design.closed_loop, times)
    assert products > 1e6  # the run would take millions of products
    with pytest.raises(InvalidInputError, match=r"more than the budget max_work = 1e\+08") as err:
        simulate(design, np.arange(n, dtype=float), times, max_work=1e8)
    assert "Shorten the horizon (t_final)" in str(err.value)
    assert err.value.details["work"] == work and err.value.details["max_work"] == 1e8
    # the same design over t ≤ 0.02 fits, and the budget does not change the states
    short = np.linspace(0.0, 0.02, 5)
    assert expm_work(design.closed_loop, short)[1] < 1e8
    bounded = simulate(design, np.arange(n, dtype=float), short, max_work=1e8)
    free = simulate(design, np.arange(n, dtype=float), short)
    assert bounded.method == "expm_multiply"
    np.testing.assert_array_equal(bounded.states, free.states)


@pytest.mark.parametrize("bad", ["a", 0, -1.0, float("nan"), True])
def test_max_work_must_be_a_positive_number(bad):
    design = assign(np.zeros((2, 2)), np.eye(2), [0, -1], np.eye(2))
    with pytest.raises(InvalidInputError, match=r"max_work must be a positive number or None"):
        simulate(design, [1, 2], [0, 1], max_work=bad)
