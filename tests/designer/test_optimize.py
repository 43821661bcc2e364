"""Convex topology design (docs/theory.md §5, §6): eigenvalue choice, certified repair, design
from allowed edges.

Every result is checked independently of the solver: the closed loop is
recomputed from the returned gain, its spectrum by ``numpy.linalg.eigvals``,
``M f`` by a product, requested zeros entry by entry.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import (
    IllConditionedError,
    InfeasibleDesignError,
    InvalidInputError,
    NotAchievableError,
    SolverError,
    assign,
    edge_coefficients,
    repair,
)
from designer.optimize import choose_eigenvalues, convex_repair, design_topology
from tests.paper_data import (
    EXAMPLE2_EIG,
    EXAMPLE2_V,
    PENTAGON_EIG,
    PENTAGON_V,
    SEC7_A,
    SEC7_B,
    W5,
)

Z5, O5 = np.zeros(5), np.ones(5)


# -- independent checks ---------------------------------------------------------------------


def _spectrum_margin(M: np.ndarray, f: np.ndarray) -> float:
    """``−max Re λ`` over M's eigenvalues but one at 0 (numpy eig), after checking ``M f = 0``."""
    assert np.linalg.norm(M @ f) <= 1e-9 * max(1.0, np.linalg.norm(M)) * np.linalg.norm(f)
    lam = np.linalg.eigvals(M)
    zero = int(np.argmin(np.abs(lam)))
    assert abs(lam[zero]) < 1e-7 * max(1.0, np.abs(lam).max())
    return float(-np.delete(lam, zero).real.max())


def _closed_loop(A: np.ndarray, B: np.ndarray, F: np.ndarray) -> np.ndarray:
    return A + B @ F


def _example2():
    return assign(np.zeros((5, 5)), np.eye(5), EXAMPLE2_EIG, EXAMPLE2_V)


# =============================================================================
# choose_eigenvalues
# =============================================================================


def test_spec_theorem2_coefficient_of_example2():
    # docs/theory.md §6: c_(1,3) (paper's entry (2,4): target 1, source 3) is (0, −0.5, 0, 0, 0.5)
    c = edge_coefficients(EXAMPLE2_V, [(3, 1)])[0]
    np.testing.assert_allclose(c, [0, -0.5, 0, 0, 0.5], atol=1e-15)


def test_example2_zero_forces_equal_eigenvalues():
    out = choose_eigenvalues(Z5, O5, EXAMPLE2_V, zero_edges=[(3, 1)], objective="gain", margin=1.0)
    lam = out.eigenvalues
    assert lam[0] == 0
    assert lam[1] == pytest.approx(lam[4], abs=1e-12)  # c · λ = 0.5 (λ₄ − λ₁)
    M = out.closed_loop
    np.testing.assert_allclose(M, out.gain, atol=0)  # A = 0, B = I
    np.testing.assert_allclose(M, EXAMPLE2_V @ np.diag(lam) @ np.linalg.inv(EXAMPLE2_V), atol=1e-12)
    assert abs(M[1, 3]) <= 1e-12
    assert not out.graph.has_edge(3, 1)
    assert _spectrum_margin(M, O5) >= 1.0 - 1e-9
    assert out.verification.converges and out.verification.is_real
    assert out.gain.dtype == np.float64
    assert out.solver.status == "optimal"
    # the smallest gain for margin 1 (a Frobenius bound no other feasible λ beats)
    assert out.objective_value == pytest.approx(np.linalg.norm(out.gain))


def test_example2_distinct_eigenvalues_conflict_with_the_zero():
    with pytest.raises(InfeasibleDesignError, match=r"requested zero\(s\) \[\(3, 1\)\]") as err:
        choose_eigenvalues(
            Z5, O5, EXAMPLE2_V, zero_edges=[(3, 1)], objective="gain", separation=0.1
        )
    assert err.value.details["zero_edges"] == [[3, 1]]
    assert err.value.details["minimal"] is True
    assert err.value.details["status"] in ("infeasible", "infeasible_inaccurate")


def test_example2_fixed_distinct_eigenvalues_are_named():
    with pytest.raises(
        InfeasibleDesignError, match=r"fixed eigenvalue\(s\) of column\(s\) \[1, 4\]"
    ) as err:
        choose_eigenvalues(
            Z5, O5, EXAMPLE2_V, zero_edges=[(3, 1), (2, 1)], objective="gain",
            fixed={1: -1.0, 4: -4.0},
        )  # fmt: skip
    d = err.value.details
    assert d["zero_edges"] == [[3, 1]] and d["eigenvalues"] == [1, 4]


def test_disconnecting_a_node_is_infeasible_and_the_conflict_is_irreducible():
    zeros = [(s, 2) for s in (0, 1, 3, 4)]  # every edge into agent 2
    with pytest.raises(InfeasibleDesignError) as err:
        choose_eigenvalues(Z5, O5, EXAMPLE2_V, zero_edges=zeros, objective="gain")
    conflict = [tuple(z) for z in err.value.details["zero_edges"]]
    assert conflict and set(conflict) <= set(zeros)
    assert err.value.details["minimal"] is True
    # independently: each proper subset is feasible
    for drop in conflict:
        rest = [z for z in conflict if z != drop]
        ok = choose_eigenvalues(Z5, O5, EXAMPLE2_V, zero_edges=rest, objective="gain")
        assert ok.verification.converges


def test_margin_objective_uses_the_gain_budget():
    nominal = _example2()
    budget = float(np.linalg.norm(nominal.gain))
    out = choose_eigenvalues(Z5, O5, EXAMPLE2_V, objective="margin", max_gain=budget)
    # the paper's eigenvalues are feasible (margin 1 within this budget): the optimum is no worse
    assert out.verification.margin >= 1.0 - 1e-7
    assert np.linalg.norm(out.gain) <= budget * (1 + 1e-6)
    assert _spectrum_margin(out.closed_loop, O5) == pytest.approx(out.verification.margin, rel=1e-6)


def test_sparsity_finds_a_star_on_example2():
    out = choose_eigenvalues(Z5, O5, EXAMPLE2_V, objective="sparsity", margin=1.0)
    M = out.closed_loop
    off = np.abs(M) > 1e-9 * np.abs(M).max()
    np.fill_diagonal(off, False)
    assert off.sum() == out.graph.edge_count == out.objective_value
    # fewer edges than the paper's eigenvalues give (10)
    assert out.graph.edge_count < _example2().graph.edge_count
    assert out.graph.has_spanning_tree
    assert _spectrum_margin(M, O5) >= 1.0 - 1e-7
    assert len(out.solves) >= 3  # rounds share one compiled model, then a polish


def _random_lower_triangular(rng: np.random.Generator, n: int, extra: int):
    """A closed loop chosen first: triangular in a random order, M f = 0, known eigenvalues."""
    f = rng.uniform(0.5, 2.0, n) * rng.choice([-1, 1], n)
    order = rng.permutation(n)
    lam = np.zeros(n)
    lam[order[1:]] = -rng.uniform(1.0, 3.0, n - 1) - np.arange(n - 1) * 0.5
    M = np.zeros((n, n))
    for pos in range(1, n):
        i = order[pos]
        earlier = order[:pos]
        sources = rng.choice(earlier, size=min(pos, 1 + extra), replace=False)
        w = rng.uniform(0.5, 1.5, sources.size)
        M[i, sources] = w
        M[i, i] = lam[i]
        # M f = 0 row by row: rescale the in-edges
        M[i, sources] *= -lam[i] * f[i] / (w @ f[sources])
    eig, V = np.linalg.eig(M)
    V = V.real
    # put f first, exactly
    k0 = int(np.argmin(np.abs(eig)))
    cols = [k0] + [k for k in range(n) if k != k0]
    V = V[:, cols]
    V[:, 0] = f
    return f, V, eig.real[cols], M


@settings(max_examples=6)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(4, 8), extra=st.integers(0, 2))
def test_random_feasible_patterns_are_recovered(seed, n, extra):
    rng = np.random.default_rng(seed)
    f, V, lam_true, M_true = _random_lower_triangular(rng, n, extra)
    zero_mask = np.abs(M_true) <= 1e-12
    np.fill_diagonal(zero_mask, False)
    targets, sources = np.nonzero(zero_mask)
    zeros = list(zip(sources.tolist(), targets.tolist(), strict=True))
    margin_true = float(-np.delete(lam_true, 0).max())
    a = rng.uniform(-1, 1, n)
    b = rng.uniform(0.5, 2, n) * rng.choice([-1, 1], n)
    A, B = np.diag(a), np.diag(b)
    F_true = np.linalg.solve(B, M_true - A)
    margin = 0.9 * margin_true
    out = choose_eigenvalues(a, b, V, zero_edges=zeros, objective="gain", margin=margin)
    M = _closed_loop(A, B, out.gain)
    scale = max(1.0, np.abs(M).max())
    assert np.all(np.abs(M[targets, sources]) <= 1e-9 * scale)
    assert _spectrum_margin(M, f) >= margin * (1 - 1e-6)
    # the true eigenvalues are feasible, so the optimum gain is no larger
    assert np.linalg.norm(out.gain) <= np.linalg.norm(F_true) * (1 + 1e-6)
    assert out.verification.converges
    # maximising the rate within the true gain's budget reaches at least the true rate
    best = choose_eigenvalues(
        a, b, V, zero_edges=zeros, objective="margin", max_gain=float(np.linalg.norm(F_true))
    )
    M2 = _closed_loop(A, B, best.gain)
    assert np.all(np.abs(M2[targets, sources]) <= 1e-9 * max(1.0, np.abs(M2).max()))
    assert _spectrum_margin(M2, f) >= margin_true * (1 - 1e-6)


def test_complex_formation_pentagon_zeros_are_kept():
    # Section VII pentagon: complex f, heterogeneous agents; its zeros requested
    nominal = assign(SEC7_A, SEC7_B, PENTAGON_EIG, PENTAGON_V)
    M0 = nominal.closed_loop
    zero = np.abs(M0) <= 1e-9 * np.abs(M0).max()
    np.fill_diagonal(zero, False)
    t, s = np.nonzero(zero)
    zeros = list(zip(s.tolist(), t.tolist(), strict=True))
    out = choose_eigenvalues(SEC7_A, SEC7_B, PENTAGON_V, zero_edges=zeros, objective="gain")
    assert not out.verification.is_real  # V is not self-conjugate
    M = _closed_loop(SEC7_A, SEC7_B, out.gain)
    assert np.all(np.abs(M[t, s]) <= 1e-9 * np.abs(M).max())
    assert _spectrum_margin(M, W5) >= 1.0 - 1e-6
    assert np.linalg.norm(out.gain) <= np.linalg.norm(nominal.gain) * (1 + 1e-6)


def test_conjugate_columns_get_conjugate_eigenvalues_and_a_real_gain():
    rng = np.random.default_rng(3)
    n = 5
    # a real closed loop with M 1 = 0 and two complex pairs: M = T D T⁻¹, T e₀ = 1
    T = np.eye(n) + 0.3 * rng.standard_normal((n, n))
    T[:, 0] = 1.0
    D = np.zeros((n, n))
    D[1:3, 1:3] = [[-1.0, 2.0], [-2.0, -1.0]]
    D[3:5, 3:5] = [[-2.0, 1.0], [-1.0, -2.0]]
    M = T @ D @ np.linalg.inv(T)
    eig, V = np.linalg.eig(M)
    k0 = int(np.argmin(np.abs(eig)))
    cols = [k0] + [k for k in range(n) if k != k0]
    V = V[:, cols]
    V[:, 0] = 1.0
    assert np.any(np.abs(V.imag) > 1e-3)
    out = choose_eigenvalues(np.zeros(n), np.ones(n), V, objective="gain", margin=0.5)
    assert out.verification.is_real and out.gain.dtype == np.float64
    lam = out.eigenvalues
    for k in range(1, n):
        partner = int(np.argmin(np.linalg.norm(V - np.conj(V[:, [k]]), axis=0)))
        assert lam[partner] == np.conj(lam[k])
    assert _spectrum_margin(out.gain, np.ones(n)) >= 0.5 * (1 - 1e-6)
    with pytest.raises(InvalidInputError, match="real_gain=True needs"):
        choose_eigenvalues(
            np.zeros(n), np.ones(n), V.astype(complex) * np.exp(0.3j), real_gain=True,
            objective="gain",
        )  # fmt: skip
    complex_out = choose_eigenvalues(
        np.zeros(n), np.ones(n), V, objective="gain", margin=0.5, real_gain=False
    )
    # the complex family contains the real one: the optimum is no larger
    assert np.linalg.norm(complex_out.gain) <= np.linalg.norm(out.gain) * (1 + 1e-6)


def test_single_input_fixes_eigenvalues_by_achievability():
    # m < n: column k is achievable only for the λ with (A − λI) v_k ∈ Im B
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    V = np.array([[1.0, 1.0], [0.0, -2.0]])  # f = e₀ (A f = 0); v₁ forces λ = −2
    out = choose_eigenvalues(A, B, V, objective="gain", margin=1.0)
    np.testing.assert_allclose(out.eigenvalues, [0, -2], atol=1e-12)
    M = A + B @ out.gain
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(M).real), [-2, 0], atol=1e-12)
    with pytest.raises(InfeasibleDesignError, match="even without the requested zeros"):
        choose_eigenvalues(A, B, V, objective="gain", margin=3.0)
    with pytest.raises(NotAchievableError, match="not achievable with any eigenvalue"):
        choose_eigenvalues(A, B, np.array([[1.0, 0.0], [0.0, 1.0]]), objective="gain")


def test_inputs_without_a_unique_gain_are_refused():
    V2 = np.array([[1.0, 0.0], [1.0, 1.0]])
    with pytest.raises(InvalidInputError, match="B is diagonal with zero entries"):
        choose_eigenvalues(np.zeros((2, 2)), np.diag([1.0, 0.0]), V2, objective="gain")
    with pytest.raises(InvalidInputError, match="B has dependent columns"):
        choose_eigenvalues(np.zeros((2, 2)), np.ones((2, 2)), V2, objective="gain")
    # m < n: a fixed value that contradicts the only achievable eigenvalue of a column
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(InvalidInputError, match="only achievable with eigenvalue -2"):
        choose_eigenvalues(
            A, B, np.array([[1.0, 1.0], [0.0, -2.0]]), objective="gain", fixed={1: -3.0}
        )


def test_solver_failures_carry_the_status(monkeypatch):
    import cvxpy as cp

    from designer import _convex

    def broken(self, *args, **kwargs):
        raise cp.error.SolverError("numerical trouble")

    monkeypatch.setattr(cp.Problem, "solve", broken)
    with pytest.raises(SolverError, match="Clarabel failed on the eigenvalue choice model") as err:
        choose_eigenvalues(Z5, O5, EXAMPLE2_V, objective="gain")
    assert err.value.details["status"] == "solver_error"
    monkeypatch.undo()

    class Stopped:  # a status that is neither a solution nor infeasibility
        status = "solver_error"
        value = None
        solver_stats = None
        compilation_time = 0.0

        def solve(self, **kwargs):
            assert kwargs["solver"] == cp.CLARABEL and kwargs["time_limit"] == 5.0

    with pytest.raises(SolverError, match="stopped without a solution of the test model"):
        _convex.solve(Stopped(), time_limit=5.0, context="test")  # type: ignore[arg-type]


def test_max_entry_bound_and_gain_norm():
    out = choose_eigenvalues(Z5, O5, EXAMPLE2_V, objective="margin", max_gain=2.0, gain_norm="max")
    assert np.abs(out.gain).max() <= 2.0 * (1 + 1e-6)
    assert _spectrum_margin(out.gain, O5) == pytest.approx(out.verification.margin, rel=1e-6)


def test_inaccurate_or_time_limited_answers_are_rechecked():
    rng = np.random.default_rng(0)
    f, V, lam, M = _random_lower_triangular(rng, 12, 2)
    with pytest.raises(SolverError, match="inaccurate|without a solution") as err:
        choose_eigenvalues(
            np.zeros(12), np.ones(12), V, objective="sparsity", margin=1.0, time_limit=1e-9
        )
    assert err.value.details["status"] in ("user_limit", "solver_error", "optimal_inaccurate")


def test_an_inaccurate_answer_that_passes_the_recheck_is_labelled(monkeypatch):
    import dataclasses

    import designer.optimize.eigenvalues as optimize

    real_solve = optimize.solve

    def inaccurate_solve(problem, **kwargs):
        stats = real_solve(problem, **kwargs)
        return dataclasses.replace(stats, status="optimal_inaccurate")

    monkeypatch.setattr(optimize, "solve", inaccurate_solve)
    out = choose_eigenvalues(Z5, O5, EXAMPLE2_V, zero_edges=[(3, 1)], objective="gain")
    assert out.solver.status == "optimal_inaccurate"
    assert any("objective may not be optimal" in note for note in out.verification.notes)
    assert abs(out.closed_loop[1, 3]) <= 1e-12 and _spectrum_margin(out.gain, O5) >= 1 - 1e-6


def test_zero_violation_after_recomputation_is_reported(monkeypatch):
    import designer.optimize.eigenvalues as optimize

    real_affine = optimize._affine
    monkeypatch.setattr(
        optimize, "_affine", lambda setup, zero_idx, fixed: real_affine(setup, [], fixed)
    )
    with pytest.raises(SolverError, match=r"leave requested zero\(s\) \[\(3, 1\)\] above"):
        choose_eigenvalues(
            Z5, O5, EXAMPLE2_V, zero_edges=[(3, 1)], objective="gain", fixed={1: -1.0, 4: -2.0}
        )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"objective": "fast"}, "unknown objective 'fast'"),
        ({"objective": "margin"}, "unbounded without a bound on the gain"),
        ({"gain_norm": "l1"}, "unknown gain_norm"),
        ({"margin": -1.0}, "margin must be a positive finite number"),
        ({"margin": "x"}, "margin must be a positive number"),
        ({"rounds": 0}, "rounds must be a positive integer"),
        ({"tol": 2.0}, r"tol must be a number in \(0, 1\)"),
        ({"time_limit": 0}, "time_limit must be a positive number"),
        ({"time_limit": "soon"}, "time_limit must be a positive number"),
        ({"formation_index": 7}, r"formation_index must lie in 0\.\.4"),
        ({"formation_index": 1.5}, "formation_index must be an integer"),
        ({"zero_edges": [(2, 2)]}, "self-loops"),
        ({"zero_edges": [(0, 9)]}, "out of range"),
        ({"zero_edges": [(0,)]}, r"\(source, target\) pairs of integers"),
        ({"zero_edges": 3}, "must be a list of"),
        ({"fixed": [1, 2]}, "fixed must be a mapping"),
        ({"fixed": {9: -1.0}}, "keys are eigenvector column indices"),
        ({"fixed": {0: -1.0}}, "is the formation's"),
        ({"fixed": {1: -1 + 1j}}, "is complex but column 1 is real"),
        ({"fixed": {1: np.inf}}, "is not finite"),
    ],
)
def test_choose_eigenvalues_input_errors(kwargs, match):
    kwargs = {"objective": "gain", **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        choose_eigenvalues(Z5, O5, EXAMPLE2_V, **kwargs)


def test_choose_eigenvalues_shape_and_conditioning_errors():
    with pytest.raises(InvalidInputError, match="eigenvectors must be n×n with n = 5"):
        choose_eigenvalues(Z5, O5, np.eye(4), objective="gain")
    with pytest.raises(IllConditionedError):
        choose_eigenvalues(Z5, O5, np.ones((5, 5)), objective="gain")
    pair = np.array([[1, 0, 0], [1, 1j, -1j], [1, 1, 1]])  # columns 1 and 2 are conjugate
    kept = choose_eigenvalues(
        np.zeros(3), np.ones(3), pair, objective="gain", margin=0.5, fixed={1: -1 + 1j}
    )
    np.testing.assert_array_equal(kept.eigenvalues, [0, -1 + 1j, -1 - 1j])
    assert kept.verification.is_real and kept.gain.dtype == np.float64
    with pytest.raises(InvalidInputError, match="conjugate columns and must be conjugate"):
        choose_eigenvalues(
            np.zeros(3), np.ones(3), pair, objective="gain", fixed={1: -1 + 1j, 2: -2 - 1j}
        )


# =============================================================================
# convex_repair
# =============================================================================


def _independent_repair_checks(result, A, B, F, f, forbidden, alpha, *, new_edges=False):
    F_hat = result.gain
    for s, t in forbidden:
        assert F_hat[t, s] == 0.0
    M = A + B @ F_hat
    np.testing.assert_allclose(result.closed_loop, M, atol=1e-12)
    margin = _spectrum_margin(M, f)
    assert margin >= alpha * (1 - 1e-6)
    assert result.verification.converges
    assert result.certificate["holds"] and result.certificate["certified_rate"] >= alpha * (
        1 - 1e-6
    )
    assert result.change == pytest.approx(np.linalg.norm(F_hat - F))
    if not new_edges:
        nominal = np.abs(F) > 1e-9 * np.abs(F).max()
        np.fill_diagonal(nominal, True)
        assert not np.any((np.abs(F_hat) > 0) & ~nominal)
    return margin


def test_example2_certified_repairs_beat_the_papers_pseudo_inverse():
    design = _example2()
    paper = repair(Z5, O5, design, [(3, 1)])
    A, B, F = np.zeros((5, 5)), np.eye(5), design.gain
    lyap = convex_repair(Z5, O5, F, O5, [(3, 1)], certificate="lyapunov", alpha=0.5)
    gersh = convex_repair(
        Z5, O5, F, O5, [(3, 1)], certificate="gershgorin", alpha=0.3, eigenvectors=EXAMPLE2_V
    )
    print(
        f"\nExample 2 ‖F̂ − F‖_F: paper's pseudo-inverse {paper.change:.4f}, "
        f"Lyapunov {lyap.change:.4f}, Gershgorin {gersh.change:.4f}"
    )
    assert round(paper.change, 2) == 1.82
    # docs/theory.md §5 prototype figures
    assert round(lyap.change, 2) == 1.68
    assert round(gersh.change, 2) == 1.75
    assert lyap.change < paper.change and gersh.change < paper.change
    lam_l = np.sort(np.linalg.eigvals(lyap.gain).real)
    np.testing.assert_allclose(lam_l, [-4, -3, -2, -1.41, 0], atol=0.02)
    lam_g = np.sort(np.linalg.eigvals(gersh.gain).real)
    np.testing.assert_array_equal(np.round(lam_g, 2), [-4.20, -2.93, -2.05, -1.60, 0.0])
    _independent_repair_checks(lyap, A, B, F, O5, [(3, 1)], 0.5)
    _independent_repair_checks(gersh, A, B, F, O5, [(3, 1)], 0.3)
    assert lyap.method == "convex" and lyap.solver.status == "optimal"
    assert lyap.certificate["kind"] == "lyapunov"
    P = lyap.certificate["P"]
    assert np.all(np.linalg.eigvalsh(P) > 0)
    assert gersh.certificate["kind"] == "gershgorin"
    np.testing.assert_array_equal(gersh.certificate["coordinates"][:, 0], O5)


def test_example2_default_alpha_and_column_discs():
    design = _example2()
    F = design.gain
    rows = convex_repair(Z5, O5, F, O5, [(3, 1)], eigenvectors=EXAMPLE2_V)
    cols = convex_repair(Z5, O5, F, O5, [(3, 1)], eigenvectors=EXAMPLE2_V, discs="columns")
    for r in (rows, cols):
        _independent_repair_checks(r, np.zeros((5, 5)), np.eye(5), F, O5, [(3, 1)], 0.5)
    assert rows.change < 1.82 and cols.change < 1.82
    more = convex_repair(Z5, O5, F, O5, [(3, 1)], eigenvectors=EXAMPLE2_V, allow_new_edges=True)
    _independent_repair_checks(
        more, np.zeros((5, 5)), np.eye(5), F, O5, [(3, 1)], 0.5, new_edges=True
    )
    assert more.change <= rows.change * (1 + 1e-6)  # a larger feasible set


def test_repair_dispatcher_passes_the_nominal_eigenstructure():
    design = _example2()
    via = repair(Z5, O5, design, [(3, 1)], method="convex", certificate="gershgorin", alpha=0.3)
    assert round(via.change, 2) == 1.75  # the design's own V, not eig's normalised columns
    via_l = repair(Z5, O5, design, [(3, 1)], method="convex", certificate="lyapunov")
    assert round(via_l.change, 2) == 1.68


def test_complex_repair_of_the_pentagon():
    nominal = assign(SEC7_A, SEC7_B, PENTAGON_EIG, PENTAGON_V)
    F = nominal.gain
    forbidden = [(0, 2)]  # agent 2 stops listening to agent 0
    assert abs(F[2, 0]) > 0.1
    for cert in ("gershgorin", "lyapunov"):
        r = convex_repair(
            SEC7_A, SEC7_B, F, W5, forbidden, certificate=cert, alpha=0.5,
            eigenvectors=PENTAGON_V,
        )  # fmt: skip
        _independent_repair_checks(r, SEC7_A, SEC7_B, F, W5, forbidden, 0.5)
        assert np.iscomplexobj(r.gain)


def test_disconnecting_forbidden_edges_name_the_node():
    design = _example2()
    into2 = [(0, 2), (4, 2)]  # agent 2's only in-edges
    with pytest.raises(InfeasibleDesignError, match=r"node\(s\) \[2\] unreachable") as err:
        convex_repair(Z5, O5, design.gain, O5, into2, eigenvectors=EXAMPLE2_V)
    assert err.value.details["nodes"] == [2]
    assert sorted(map(tuple, err.value.details["zero_edges"])) == into2


def test_certificate_conflict_is_an_irreducible_set_of_forbidden_edges():
    design = _example2()
    F = design.gain
    forbidden = [(0, 1), (2, 1), (3, 1), (2, 4)]
    with pytest.raises(InfeasibleDesignError, match="no gershgorin-certified repair") as err:
        convex_repair(Z5, O5, F, O5, forbidden, alpha=0.9, eigenvectors=EXAMPLE2_V)
    conflict = [tuple(p) for p in err.value.details["zero_edges"]]
    assert conflict and set(conflict) <= set(forbidden) and err.value.details["minimal"]
    with pytest.raises(InfeasibleDesignError):
        convex_repair(Z5, O5, F, O5, conflict, alpha=0.9, eigenvectors=EXAMPLE2_V)
    for drop in conflict:
        rest = [p for p in conflict if p != drop]
        ok = convex_repair(Z5, O5, F, O5, rest, alpha=0.9, eigenvectors=EXAMPLE2_V)
        _independent_repair_checks(ok, np.zeros((5, 5)), np.eye(5), F, O5, rest, 0.9)


def test_coordinates_that_do_not_fit_the_gain_certify_nothing():
    line = np.array([[0, 0, 0], [2, -2, 0], [0, 3, -3.0]])  # 0 → 1 → 2, M 1 = 0
    foreign = np.array([[1.0, 1.304, 0.947], [1.0, -0.704, -1.265], [1.0, -0.623, 0.041]])
    with pytest.raises(InfeasibleDesignError, match="even without the forbidden edges") as err:
        convex_repair(np.zeros(3), np.ones(3), line, np.ones(3), [], eigenvectors=foreign)
    assert err.value.details["zero_edges"] == []
    # the line's own eigenvectors certify it (a multiple of it is feasible)
    own = convex_repair(np.zeros(3), np.ones(3), line, np.ones(3), [])
    assert own.change == pytest.approx(0.0, abs=1e-6)


def test_lyapunov_recentres_when_the_nominal_P_is_too_narrow():
    design = _example2()
    forbidden = [(0, 1), (0, 2)]
    # with the nominal P only, the LMI is infeasible…
    with pytest.raises(InfeasibleDesignError, match="no lyapunov-certified repair"):
        convex_repair(
            Z5, O5, design.gain, O5, forbidden, certificate="lyapunov", alpha=0.9, max_recentre=0
        )
    # …a re-centred P certifies a repair
    r = convex_repair(Z5, O5, design.gain, O5, forbidden, certificate="lyapunov", alpha=0.9)
    assert r.certificate["recentred"] >= 1
    _independent_repair_checks(r, np.zeros((5, 5)), np.eye(5), design.gain, O5, forbidden, 0.9)
    P = r.certificate["P"]
    Q = r.certificate["basis"]
    G = Q.T @ r.closed_loop @ Q
    lmi = G.T @ P + P @ G + 2 * 0.9 * P
    assert np.linalg.eigvalsh(0.5 * (lmi + lmi.T)).max() <= 1e-6 * np.abs(P).max()


@settings(max_examples=5)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(4, 7))
def test_random_repairs_verify_on_the_actual_closed_loop(seed, n):
    rng = np.random.default_rng(seed)
    f = rng.uniform(0.5, 2.0, n)
    V = np.eye(n) + np.tril(rng.uniform(-0.5, 0.5, (n, n)) * (rng.random((n, n)) < 0.4), -1)
    V[:, 0] = f
    lam = np.concatenate([[0.0], -np.linspace(2.0, 4.0, n - 1)])
    a = rng.uniform(-1, 1, n)
    b = rng.uniform(0.5, 2, n)
    nominal = assign(np.diag(a), np.diag(b), lam, V)
    F = nominal.gain
    edges = nominal.graph.edges
    forbidden = [edges[int(rng.integers(len(edges)))]] if edges else []
    for cert in ("gershgorin", "lyapunov"):
        try:
            r = convex_repair(a, b, F, f, forbidden, certificate=cert, alpha=0.5, eigenvectors=V)
        except InfeasibleDesignError as err:
            assert set(map(tuple, err.details.get("zero_edges", []))) <= set(forbidden)
            continue
        _independent_repair_checks(r, np.diag(a), np.diag(b), F, f, forbidden, 0.5)


def test_time_limit_reaches_clarabel_and_iterates_are_judged_exactly():
    design = _example2()
    # stopped before the first iteration: Clarabel's starting point is refused…
    with pytest.raises(SolverError, match="fails the exact re-check") as err:
        convex_repair(
            Z5, O5, design.gain, O5, [(3, 1)], alpha=0.3, eigenvectors=EXAMPLE2_V,
            time_limit=1e-9,
        )  # fmt: skip
    assert err.value.details["status"] == "user_limit"
    # …or, when it happens to be certified, accepted and labelled as possibly not the smallest
    early = convex_repair(
        Z5, O5, design.gain, O5, [(3, 1)], certificate="lyapunov", time_limit=1e-9
    )
    assert early.solver.status == "user_limit"
    assert any("maybe not the smallest change" in note for note in early.verification.notes)
    _independent_repair_checks(early, np.zeros((5, 5)), np.eye(5), design.gain, O5, [(3, 1)], 0.5)
    assert early.change > 1.68  # not the optimum


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"certificate": "circle"}, "unknown certificate 'circle'"),
        ({"discs": "both"}, "unknown discs"),
        ({"alpha": 0.0}, "alpha must be a positive finite number"),
        ({"max_recentre": -1}, "max_recentre must be a non-negative integer"),
        ({"formation": None}, "the formation vector f is needed"),
        ({"formation": np.zeros(5)}, "f is the zero vector"),
        ({"forbidden": [(1, 1)]}, "self-loops"),
        ({"eigenvalues": EXAMPLE2_EIG}, "eigenvalues were given without eigenvectors"),
        ({"eigenvectors": np.eye(5)}, "none of the nominal eigenvectors is the formation f"),
    ],
)
def test_convex_repair_input_errors(kwargs, match):
    args = {"formation": O5, "forbidden": [(3, 1)], **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        convex_repair(
            Z5, O5, _example2().gain, args.pop("formation"), args.pop("forbidden"), **args
        )


def test_convex_repair_structural_errors():
    F = _example2().gain
    with pytest.raises(InvalidInputError, match="gain must have 5 columns"):
        convex_repair(Z5, O5, F[:, :4], O5, [(3, 1)])
    V_bad = EXAMPLE2_V.copy()
    V_bad[:, 2] = V_bad[:, 3] + 1e-14 * V_bad[:, 2]
    with pytest.raises(IllConditionedError, match="use certificate='lyapunov'"):
        convex_repair(Z5, O5, F, O5, [(3, 1)], eigenvectors=V_bad)
    # a target beyond the gain's rows (m < n)
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(InvalidInputError, match="target beyond the 1 gain rows"):
        convex_repair(A, B, np.array([[0.0, -1.0]]), np.array([1.0, 0.0]), [(0, 1)])
    with pytest.raises(InfeasibleDesignError, match="A f is not in Im B"):
        convex_repair(A, B, np.array([[-1.0, -1.0]]), np.array([0.0, 1.0]), [])
    # a row whose allowed entries all meet f_j = 0 while A f needs cancelling
    A2 = np.array([[0.0, 0.0], [1.0, 0.0]])
    F2 = np.array([[0.0, 0.0], [-1.0, -1.0]])
    with pytest.raises(
        InfeasibleDesignError, match=r"rows \[1\] of the gain cannot satisfy M f = 0"
    ):
        convex_repair(A2, np.eye(2), F2, np.array([1.0, 0.0]), [(0, 1)])


# =============================================================================
# design_topology
# =============================================================================

RING6 = [(i, (i + 1) % 6) for i in range(6)] + [((i + 1) % 6, i) for i in range(6)]


@pytest.mark.parametrize("certificate", ["gershgorin", "lyapunov"])
def test_design_on_a_ring_uses_only_allowed_edges(certificate):
    f = np.array([1.0, 2.0, -1.0, 1.5, 0.5, -2.0])
    d = design_topology(np.zeros(6), np.ones(6), f, allowed_edges=RING6, certificate=certificate)
    assert set(d.graph.edges) <= set(RING6)
    M = d.gain  # A = 0, B = I
    np.testing.assert_allclose(d.closed_loop, M, atol=0)
    assert _spectrum_margin(M, f) >= 0.5 * (1 - 1e-6)
    assert d.verification.converges
    start = d.extras["start"]
    # the tree start is feasible, so the smallest certified gain is no larger
    assert d.extras["gain_norm"] <= start["gain_norm"] * (1 + 1e-9)
    assert d.extras["gain_norm"] == pytest.approx(np.linalg.norm(d.gain))
    assert d.extras["certificate"]["holds"]
    assert d.topology == "designed" and d.structure == {"kind": "dense"}
    assert d.extras["solver"].status in ("optimal", "optimal_inaccurate")
    # the start is the BFS tree of the ring: every node's parent is a ring neighbour
    parent = start["parent"]
    for i, p in enumerate(parent):
        assert p == -1 or (int(p), i) in RING6


@pytest.mark.parametrize("certificate", ["gershgorin", "lyapunov"])
def test_design_for_the_largest_rate_within_the_start_gain(certificate):
    f = np.ones(6)
    d = design_topology(
        np.zeros(6), np.ones(6), f, allowed_edges=RING6, certificate=certificate,
        objective="margin", rounds=2,
    )  # fmt: skip
    start = d.extras["start"]
    start_rate = float(-np.delete(start["eigenvalues"], start["root"]).real.max())
    assert _spectrum_margin(d.gain, f) >= start_rate * (1 - 1e-6)
    assert np.linalg.norm(d.gain) <= start["gain_norm"] * (1 + 1e-6)
    assert set(d.graph.edges) <= set(RING6)


def test_design_with_heterogeneous_and_complex_agents():
    allowed = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0), (0, 2), (2, 0), (1, 3)]
    d = design_topology(SEC7_A, SEC7_B, W5, allowed_edges=allowed, certificate="lyapunov")
    M = SEC7_A + SEC7_B @ d.gain
    assert _spectrum_margin(M, W5) >= 0.5 * (1 - 1e-6)
    assert set(d.graph.edges) <= set(allowed)
    assert np.iscomplexobj(d.gain)
    vectors = design_topology(np.diag(SEC7_A), np.diag(SEC7_B), W5, allowed_edges=allowed)
    assert set(vectors.graph.edges) <= set(allowed)
    assert _spectrum_margin(SEC7_A + SEC7_B @ vectors.gain, W5) >= 0.5 * (1 - 1e-6)


@settings(max_examples=5)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(4, 9))
def test_random_allowed_graphs(seed, n):
    rng = np.random.default_rng(seed)
    perm = rng.permutation(n)
    chain = [(int(i), int(j)) for i, j in zip(perm[:-1], perm[1:], strict=True)]

    extra = [(int(s), int(t)) for s, t in rng.integers(0, n, (2 * n, 2)) if s != t]
    allowed = sorted(set(chain + extra))
    f = rng.uniform(0.5, 2.0, n) * rng.choice([-1, 1], n)
    try:
        d = design_topology(rng.uniform(-1, 1, n), rng.uniform(0.5, 2, n), f, allowed_edges=allowed)
    except InfeasibleDesignError as err:
        # only when no node reaches every other one through allowed edges
        import networkx as nx

        g = nx.DiGraph(allowed)
        g.add_nodes_from(range(n))
        assert not any(len(nx.descendants(g, r)) == n - 1 for r in range(n))
        assert err.value.details["nodes"]
        return
    assert set(d.graph.edges) <= set(allowed)
    a, b = d.agents.a, d.agents.b
    M = np.diag(a) + np.diag(b) @ d.gain
    assert _spectrum_margin(M, f) >= 0.5 * (1 - 1e-6)


def test_design_without_a_spanning_tree_names_the_nodes():
    allowed = [(0, 1), (1, 2), (3, 4)]  # nothing reaches 3 from {0, 1, 2} or vice versa
    with pytest.raises(InfeasibleDesignError, match="reach") as err:
        design_topology(Z5, O5, O5, allowed_edges=allowed)
    assert err.value.details["nodes"]
    into_2_and_3 = [(s, t) for t in (2, 3) for s in range(5) if s != t]
    with pytest.raises(InfeasibleDesignError) as err:  # two nodes nobody can reach
        design_topology(Z5, O5, O5, forbidden_edges=into_2_and_3)
    assert set(err.value.details["nodes"]) & {2, 3}


def test_forbidden_edges_are_removed_from_the_allowed_set():
    forbidden = [(0, 1), (0, 2)]
    d = design_topology(Z5, O5, O5, forbidden_edges=forbidden)
    assert not any(d.graph.has_edge(s, t) for s, t in forbidden)
    assert _spectrum_margin(d.gain, O5) >= 0.5 * (1 - 1e-6)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"objective": "sparsity"}, "unknown objective"),
        ({"certificate": "disc"}, "unknown certificate"),
        ({"rounds": 0}, "rounds must be a positive integer"),
        ({"alpha": -1}, "alpha must be a positive finite number"),
        ({"max_gain": 0}, "max_gain must be a positive finite number"),
        ({"allowed_edges": [(0, 0)]}, "self-loops"),
    ],
)
def test_design_topology_input_errors(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        design_topology(Z5, O5, O5, **kwargs)


def test_design_topology_needs_square_inputs():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(InvalidInputError, match=r"B square, n×n\), got B of shape \(2, 1\)"):
        design_topology(A, B, np.array([1.0, 0.0]))
