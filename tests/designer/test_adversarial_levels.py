"""Numerical honesty under adversarial input, continued: hierarchical, repair, simulate.

The same contract as ``test_adversarial.py`` (whose independent 40-digit checks
are reused): a ``DesignError`` that says why, or claims that are true on the
returned numbers.  Known findings in modules still being edited elsewhere are
pinned by strict ``xfail`` tests (once a finding is fixed its test XPASSes, which
fails, and the marker must go); the property tests stay clear of those inputs.
"""

from __future__ import annotations

import math
from typing import Any

import mpmath
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from designer import (
    DesignError,
    assign,
    circular_motion,
    formation,
    hierarchical,
    repair,
    simulate,
)
from designer.design import RepairResult
from tests.designer.test_adversarial import (
    DPS,
    EPS,
    NO_SHRINK,
    assert_finite,
    check_design,
    check_graph,
    check_rounding,
    clustered_eigenvalues,
    dense,
    diagonal_agents,
    exact_closed_loop,
    formations,
    matched_distance,
    mp_eigenvalues,
    mp_fro,
    mp_matrix,
    mp_max,
    mp_vector,
    nearly_dependent,
    outcome,
    power_of_ten,
    random_parent,
    ratio,
    to_float,
)

# ---------------------------------------------------------------------------
# hierarchical (Section V)

LOCAL = ["star", "line", "tree", "dense"]
LEADERS = ["star", "line", "tree", "cycle", "dense"]


@st.composite
def partitions(draw: Any, n: int) -> list[list[int]]:
    order = draw(st.permutations(range(n)))
    cuts = sorted(set(draw(st.lists(st.integers(1, n - 1), max_size=3)))) if n > 1 else []
    bounds = [0, *cuts, n]
    return [list(order[bounds[k] : bounds[k + 1]]) for k in range(len(bounds) - 1)]


@settings(max_examples=50, phases=NO_SHRINK)
@given(
    data=st.data(),
    n=st.integers(2, 7),
    local=st.sampled_from(LOCAL),
    leaders=st.sampled_from(LEADERS),
)
def test_hierarchical_is_honest(data, n, local, leaders):
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n))
    groups = data.draw(partitions(n))
    margin = data.draw(power_of_ten(-7, 3))
    design = outcome(
        lambda: hierarchical(a, b, f, groups=groups, local=local, leaders=leaders, margin=margin)
    )
    if design is not None:
        check_design(design)


def _hierarchical_with_a_large_drift():
    n = 5
    f = np.exp(2j * np.pi * np.arange(n) / n) + 0.3
    a = np.array([1e150, 1.0, -1e150, 1.0, 1.0])
    return hierarchical(a, np.ones(n), f, groups=[[0, 1, 2], [3, 4]])


def test_hierarchical_root_drift_left_by_a_huge_a_is_not_claimed():
    """Found by test_hierarchical_is_honest (issue 18): a = −1e12 on the root leader leaves
    fl(a + b·(−a/b)) = 1.2e-4 in its row, so the formation drifts; M f = 0 was measured
    against max(‖M‖, |a|) = 1e12 and the design claimed convergence.  Now relative to
    max(1, ‖M‖) (7.9e-9 > tol), the rounding of A + B F included: not claimed, and said so."""
    a = np.array([-1e12, -0.722830205132591, 4.347552970513281, -1.1754943508222875e-38,
                  -3.4800662791877457])  # fmt: skip
    b = np.array([2.348982992158092, 1.01, 2.5, -0.38678634114078925, 2.8217402733077894])
    f = np.array([1, 0.4216397538014656 + 1.0081199072728628j,
                  -1.1060990336999412 + 0.6583194825675701j,
                  -0.9546400533624381 - 0.6935865977051181j,
                  0.38963791000237724 - 1.0771048428210306j])  # fmt: skip
    design = hierarchical(a, b, f, groups=[[0, 1, 2, 3, 4]], local="tree", leaders="tree",
                          margin=1000.0)  # fmt: skip
    check_design(design)
    assert not design.verification.converges
    assert any("M f" in note for note in design.verification.notes)  # and says why


def test_hierarchical_dense_level_with_a_tiny_formation():
    """Finding H3 (fixed): _dense_level divided by np.linalg.norm(g), whose squares
    underflow to 0 for a configuration below ~1e-154 (ZeroDivisionError)."""
    f = 1e-296 * np.exp(2j * np.pi * np.arange(6) / 6)
    design = hierarchical(np.zeros(6), np.ones(6), f, groups=[[0, 1, 2], [3, 4, 5]], local="dense")
    assert design.verification.converges
    check_design(design)


def test_hierarchical_large_drift_is_not_claimed():
    """Finding H1 (fixed): |aᵢ| ≫ |λ| left A + B F with a double zero eigenvalue while the
    designed loop was verified; the claims must hold for A + B F of the returned gain."""
    design = _hierarchical_with_a_large_drift()
    check_design(design)
    A, B = design.agents.dense()
    spectrum = mp_eigenvalues(exact_closed_loop(A, B, dense(design.gain)))
    if np.sum(np.abs(spectrum) < 1e-8) > 1:
        assert not design.verification.converges


# ---------------------------------------------------------------------------
# repair (Section III.B, the paper's pseudo-inverse)


def _repair_with_a_huge_gain():
    V = np.eye(3, dtype=complex)
    V[:, 0] = [1.0, 2.0, 3.0]
    b = np.array([1.0, 1e-200, 1.0])
    design = assign(np.zeros((3, 3)), np.diag(b), [0.0, -1.0, -2.0], V)
    return repair(np.zeros(3), b, design, [(0, 1)])


def test_repair_with_a_huge_gain():
    """Finding R1 (fixed): the norms of the gain change and of the repaired closed loop
    squared entries above 1e154 (b ≈ 1e-200), a RuntimeWarning overflow."""
    result = _repair_with_a_huge_gain()
    assert np.abs(result.gain).max() > 1e199  # the gain of agent 1 really is huge
    check_repair(result, np.zeros((3, 3)), np.diag([1.0, 1e-200, 1.0]), np.array([1.0, 2.0, 3.0]))


def test_repair_with_a_huge_drift_is_not_certified():
    """|a₀| = 1e17 ≫ |λ|: F̂ cancels a₀ only to rounding ±10, far above the margin; the
    verdict on the computed A + B F̂ must not be passed off as the exact loop's."""
    a = np.array([1e17, 0.0, 0.0])
    V = np.eye(3, dtype=complex)
    V[:, 0] = [1.0, 2.0, 3.0]
    design = assign(np.diag(a), np.eye(3), [0.0, -1.0, -2.0], V)
    result = repair(a, np.ones(3), design, [(1, 2)], formation=V[:, 0])
    check_repair(result, np.diag(a), np.eye(3), V[:, 0])
    assert not result.verification.converges
    assert any("only known to" in note for note in result.verification.notes)


def test_repair_refuses_an_overflowing_psi():
    """ψ = B⁻¹(V J − A V) of a subnormal b overflows: refused, the row named."""
    V = np.eye(3, dtype=complex)
    V[:, 0] = [1.0, 2.0, 3.0]
    gain = np.zeros((3, 3))
    with pytest.raises(
        DesignError, match=r"ψ = B⁻¹ \(V J − A V\) overflows.*row\(s\) \[1\]"
    ) as info:
        repair(
            np.zeros(3),
            np.array([1.0, 5e-324, 1.0]),
            gain,
            [(0, 1)],
            eigenvalues=[0.0, -1.0, -2.0],
            eigenvectors=V,
        )
    assert info.value.details["rows"] == [1]


def check_repair(result: RepairResult, A: np.ndarray, B: np.ndarray, f: np.ndarray) -> None:
    v = result.verification
    assert_finite(result.gain, result.closed_loop, result.eigenvalues, result.eigenvectors)
    assert math.isfinite(v.margin) or v.margin == math.inf
    if not v.converges:
        assert v.notes
    F = dense(result.gain)
    for source, target in result.forbidden:
        assert F[target, source] == 0  # an exact zero, as documented
    M = exact_closed_loop(A, B, F)
    check_rounding(M, np.asarray(result.closed_loop), A, B, F)
    check_graph(result.graph, np.asarray(result.closed_loop))
    with mpmath.workdps(DPS):
        change = to_float(mp_fro(mp_matrix(F) - mp_matrix(dense(result.original_gain))))
    assert result.change == pytest.approx(change, rel=1e-12)
    if not v.converges:
        return
    with mpmath.workdps(DPS):
        fm = mp_vector(f / np.abs(f).max())
        size = max(mp_fro(M), mpmath.mpf(1))
        res = ratio(mpmath.norm(M * fm), size * mpmath.norm(fm))
        scale = max(1.0, to_float(mp_max(M)))
    assert res <= v.tolerance * 1.01 + 1e-14
    spectrum = mp_eigenvalues(M)
    k = int(np.argmin(np.abs(spectrum)))
    assert abs(spectrum[k]) <= 1e-8 * scale
    rest = np.delete(spectrum, k)
    if rest.size:
        worst = float(rest.real.max())
        assert worst < 0 and worst <= -0.5 * v.margin + 1e-12 * scale, (worst, v.margin)
    assert matched_distance(spectrum, np.asarray(result.eigenvalues)) <= 1e-4 * scale


@settings(max_examples=40, phases=NO_SHRINK)
@given(data=st.data(), n=st.integers(3, 6))
def test_repair_is_honest(data, n):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n, zeros=False))
    V = data.draw(nearly_dependent(n))
    V[:, 0] = f
    lam = np.concatenate([[0.0], data.draw(clustered_eigenvalues(n - 1))])
    A, B = np.diag(a), np.diag(b)
    design = outcome(lambda: assign(A, B, lam, V))
    assume(design is not None)
    count = data.draw(st.integers(1, n))
    pairs = set()
    while len(pairs) < count:
        s, t = (int(x) for x in rng.choice(n, size=2, replace=False))
        pairs.add((s, t))
    result = outcome(lambda: repair(a, b, design, sorted(pairs), formation=f))
    if result is not None:
        check_repair(result, A, B, f)


# ---------------------------------------------------------------------------
# simulate (docs/theory.md §9)


def mp_expm_times(M: mpmath.matrix, x0: np.ndarray, t: float) -> np.ndarray:
    with mpmath.workdps(DPS):
        y = mpmath.expm(M * mpmath.mpf(t)) * mp_vector(x0)
        return np.array([complex(y[i]) for i in range(M.rows)], dtype=np.complex128)


@st.composite
def linear_designs(draw: Any) -> Any:
    """Converging linear designs from the adversarial generators: structured, custom, circular."""
    n = draw(st.integers(2, 5))
    a, b = draw(diagonal_agents(n))
    assume(np.abs(a).max() <= 1e6)
    f = draw(formations(n, zeros=False))
    kind = draw(st.sampled_from(["star", "cycle", "line", "tree", "custom", "circular"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    if kind == "custom":
        V = draw(nearly_dependent(n))
        V[:, 0] = f
        lam = np.concatenate([[0.0], draw(clustered_eigenvalues(n - 1))])
        call = lambda: formation(  # noqa: E731
            a, b, f, topology="custom", eigenvalues=lam, eigenvectors=V
        )
    elif kind == "circular":
        rate = draw(st.sampled_from([-1.0, 1.0])) * draw(power_of_ten(-2, 2))
        call = lambda: circular_motion(a, b, f, rate)  # noqa: E731
    else:
        kwargs: dict[str, Any] = {}
        if kind == "tree":
            kwargs["parent"] = random_parent(n, rng)
        call = lambda: formation(a, b, f, topology=kind, **kwargs)  # noqa: E731
    design = outcome(call)
    assume(design is not None and design.verification.converges)
    return design


@settings(max_examples=20, phases=NO_SHRINK)
@given(design=linear_designs(), data=st.data())
def test_simulate_is_honest(design, data):
    """Trajectories against 40-digit ``expm`` of the exact closed loop; metrics recomputed."""
    n = design.n
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    x0 = (rng.normal(size=n) + 1j * rng.normal(size=n)) * data.draw(power_of_ten(-100, 100))
    margin = design.verification.margin
    horizon = min(20.0 / margin, 1e6) if math.isfinite(margin) else 1.0
    times = np.linspace(0.0, horizon, 5)
    trajectory = outcome(lambda: simulate(design, x0, times))
    if trajectory is None:
        return
    assert np.all(np.isfinite(trajectory.states))
    assert math.isfinite(trajectory.target_distance)
    A, B = design.agents.dense()
    M = exact_closed_loop(A, B, dense(design.gain))
    reference = mp_expm_times(M, x0, horizon)
    got = trajectory.final_state
    scale = max(float(np.linalg.norm(reference)), float(np.linalg.norm(x0)))
    # backward-stable methods: an error of about eps·‖M‖·T, amplified by the eigenvector
    # condition (the design's, with equilibrated columns, or the modal solver's own)
    kappa = max(1.0, design.verification.condition or 1.0, trajectory.condition or 1.0)
    with mpmath.workdps(DPS):
        size = to_float(mp_fro(M))
    slack = 1e-9 + 100 * EPS * max(1.0, size * horizon) * kappa
    assert float(np.linalg.norm(got - reference)) <= slack * scale, trajectory.method
    # the reported distance to the target set (relative to max(‖x(T)‖, ‖x(0)‖), as
    # documented) is that of the reference, to the same slack
    f = np.asarray(design.formation, dtype=np.complex128)
    basis = f[:, None] if design.problem == "scalable" else np.column_stack([np.ones(n), f])
    Q, _ = np.linalg.qr(basis / np.abs(basis).max(axis=0))
    distance = float(np.linalg.norm(reference - Q @ (Q.conj().T @ reference))) / scale
    assert abs(trajectory.target_distance - distance) <= 10 * slack + 1e-12, (
        trajectory.target_distance,
        distance,
    )


def mp_span_distance(x: np.ndarray, basis: np.ndarray, scale: float) -> float:
    """``‖x − Π x‖ / scale`` at 40 digits: least squares on the exact float data (each
    column divided by its largest magnitude, which does not change the span)."""
    with mpmath.workdps(DPS):
        X, Bm = mp_vector(x), mp_matrix(basis)
        for k in range(Bm.cols):
            peak = max(abs(Bm[i, k]) for i in range(Bm.rows))
            for i in range(Bm.rows):
                Bm[i, k] /= peak
        c = mpmath.lu_solve(Bm.H * Bm, Bm.H * X)
        return to_float(mpmath.norm(X - Bm * c) / mpmath.mpf(scale))


def mp_scale(*xs: np.ndarray) -> float:
    """``max ‖x‖`` (what simulate's distances are relative to), at 40 digits."""
    with mpmath.workdps(DPS):
        return to_float(max(mpmath.norm(mp_vector(x)) for x in xs))


@pytest.mark.parametrize("size", [1e-20, 1e-300, 1.0, 1e200])
def test_simulate_target_distance_of_a_small_formation(size):
    """Finding S2 (fixed): a basis column was kept only when |R_kk| > 1e-14·max(1, max|R|),
    an absolute floor, so a formation with ‖f‖ < 1e-14 was dropped and a converged state
    was reported at distance ≈ 1."""
    f = size * np.array([1.0, 2.0, 3.0])
    x0 = np.array([1.0, -2.0, 0.5j])
    design = formation(np.zeros(3), np.ones(3), f, topology="star")
    trajectory = simulate(design, x0, np.linspace(0.0, 40.0, 3))
    xT = trajectory.final_state
    want = mp_span_distance(xT, f[:, None], mp_scale(xT, x0))
    # x(40) = (wᵀx(0)) f + O(e⁻⁴⁰): converged, and reported as the 40-digit distance says
    assert want < 1e-12
    assert abs(trajectory.target_distance - want) <= 1e-15


@pytest.mark.parametrize("size", [1e15, 1e-15, 1e150])
def test_simulate_target_distance_next_to_a_huge_formation(size):
    """Finding S2 (b, fixed): max|R| covered all columns, so the column 1 of the basis
    [1, f] was dropped next to a large f (0.53 was reported for a converged state)."""
    n = 4
    f = size * np.exp(2j * np.pi * np.arange(n) / n) * (1 + 0.1 * np.arange(n))
    x0 = np.array([1.0, -2.0, 0.5j, 3.0])
    design = circular_motion(np.zeros(n), np.ones(n), f, 1.0)
    assert design.verification.converges
    trajectory = simulate(design, x0, np.linspace(0.0, 40.0, 161))
    xT = trajectory.final_state
    want = mp_span_distance(xT, np.column_stack([np.ones(n), f]), mp_scale(xT, x0))
    assert want < 1e-12
    assert abs(trajectory.target_distance - want) <= 1e-15
    # a state off the target set: x(T) + δ with δ ⟂ span{1, f}, at the distance ‖δ‖
    Q = np.linalg.qr(np.column_stack([np.ones(n), f / size, np.eye(n)[:, :2]]))[0]
    delta = 1e-9 * Q[:, 2]
    moved = simulate(design, x0 + delta, np.linspace(0.0, 1e-300, 2))  # x(T) ≈ x(0)
    xT = moved.final_state
    want = mp_span_distance(xT, np.column_stack([np.ones(n), f]), mp_scale(xT, x0 + delta))
    assert want > 1e-11
    assert moved.target_distance == pytest.approx(want, rel=1e-6)


def test_simulate_conditions_its_modal_solution_on_scaled_columns():
    """Finding S1 (fixed): cond(V) was that of the unscaled V, ≈ 5e154 for a formation column
    of size 1e150 (cond ≈ 24 once scaled): method='modal' raised IllConditionedError."""
    f = 1e150 * np.array([1.0, 2.0, 3.0])
    V = np.eye(3, dtype=complex)
    V[:, 0] = f
    V[2, 1] = 1.0  # not a star (which "auto" would solve in closed form)
    design = formation(
        np.zeros(3), np.ones(3), f, topology="custom", eigenvalues=[0, -1, -2], eigenvectors=V
    )
    x0 = np.array([1.0, -2.0, 0.5j])
    horizon = 40.0
    trajectory = simulate(design, x0, np.linspace(0.0, horizon, 4), method="modal")
    assert trajectory.method == "modal"
    Vd = V / np.abs(V).max(axis=0)  # equilibrated columns (any scaling by 2^k within 2×)
    assert trajectory.condition <= 4 * np.linalg.cond(Vd)
    A, B = design.agents.dense()
    reference = mp_expm_times(exact_closed_loop(A, B, dense(design.gain)), x0, horizon)
    np.testing.assert_allclose(trajectory.final_state, reference, rtol=0, atol=1e-13)
    # the fitted and predicted c of the limit c f are about 1e-150 and agree
    c = trajectory.metrics["c_predicted"]
    assert abs(trajectory.metrics["c_fitted"] - c) <= 1e-12 * abs(c)
    assert 1e-151 < abs(c) < 1e-149
    # "auto" picks the modal solution too (before: expm_multiply, for a poor cond(V))
    assert simulate(design, x0, np.linspace(0.0, horizon, 4)).method == "modal"


def test_simulate_with_a_huge_formation():
    """Finding S3 (fixed in simulate.py): vdot(f, f) overflowed for |f| > 1e154."""
    f = 1e200 * np.array([1.0, 2.0, 3.0])
    design = formation(np.zeros(3), np.ones(3), f, topology="star")
    trajectory = simulate(design, np.array([1.0, -2.0, 0.5j]), np.linspace(0.0, 40.0, 3))
    assert trajectory.target_distance < 1e-12


# ---------------------------------------------------------------------------
# the structured designs' certificates under a drift far above the eigenvalues


@pytest.mark.parametrize("topology", ["star", "cycle", "line", "tree"])
def test_large_drift_is_not_certified(topology):
    """|a₁| = 1e17 ≫ |λ|: F = (M − a)/b cannot cancel a in double precision, and says so."""
    n = 4
    a = np.array([0.5, 1e17, -0.3, 0.2])
    f = np.array([1.0, 2.0, -1.0, 1j])
    kwargs = {"parent": [-1, 0, 1, 1]} if topology == "tree" else {}
    design = formation(a, np.ones(n), f, topology=topology, **kwargs)
    v = design.verification
    assert not v.converges
    assert any("double precision" in note for note in v.notes), v.notes
    check_design(design)


def test_tiny_inputs_refused_with_the_agent_named():
    b = np.array([1.0, 1e-310, 1.0])
    with pytest.raises(DesignError, match=r"b is too close to zero at agent\(s\) 1 ") as info:
        formation(np.zeros(3), b, [1.0, 2.0, 3.0], topology="star")
    assert info.value.details["nodes"] == [1]


def test_sparse_and_dense_results_agree_on_adversarial_scales():
    """The same structured design through 1-D and 2-D agents: identical claims."""
    a = np.array([0.5, -2.0, 3.0, 1e-150])
    b = np.array([1e-5, 2.0, -1.0, 1e5])  # a dense B must stay invertible to 1e-13
    f = np.array([1e150, 2e150, -1e150, 3e149])
    sparse_design = formation(a, b, f, topology="line")
    dense_design = formation(np.diag(a), np.diag(b), f, topology="line")
    assert sp.issparse(sparse_design.gain)
    for design in (sparse_design, dense_design):
        check_design(design)
    assert sparse_design.verification.converges == dense_design.verification.converges
