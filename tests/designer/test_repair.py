"""The paper's pseudo-inverse repair (Section III.B; docs/theory.md §5): Example 2, invariants."""

from __future__ import annotations

import sys
import types

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from designer import (
    IllConditionedError,
    InvalidInputError,
    assign,
    repair,
)
from designer.repair import problem1_verification
from tests.paper_data import (
    EXAMPLE2_EIG,
    EXAMPLE2_F,
    EXAMPLE2_V,
    PENTAGON_EIG,
    PENTAGON_V,
    SEC7_A,
    SEC7_B,
)
from tests.spectra import assert_same_spectrum

ZEROS5 = np.zeros(5)
ONES5 = np.ones(5)


def _example2():
    return assign(np.zeros((5, 5)), np.eye(5), EXAMPLE2_EIG, EXAMPLE2_V)


def _problem1_holds(M: np.ndarray, f: np.ndarray) -> bool:
    """Independent check: M f = 0, one eigenvalue at 0, all others Re < 0 (numpy eig)."""
    lam = np.linalg.eigvals(M)
    near_zero = np.abs(lam) < 1e-7
    return bool(
        np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)
        and near_zero.sum() == 1
        and np.all(lam[~near_zero].real < -1e-7)
    )


def _least_squares_row(V: np.ndarray, psi_row: np.ndarray, forbidden_cols: list[int]) -> np.ndarray:
    """F̂_iᵀ = pinv(V̂ᵀ) ψ_iᵀ with the forbidden unknowns deleted (paper eq. (Fi_hat))."""
    n = V.shape[0]
    keep = [j for j in range(n) if j not in forbidden_cols]
    row = np.zeros(n, dtype=complex)
    row[keep] = np.linalg.pinv(V[keep, :].T) @ psi_row
    return row


# -- the paper's Example 2 ------------------------------------------------------------------


@pytest.mark.parametrize(
    "agents",
    [(ZEROS5, ONES5), (np.zeros((5, 5)), np.eye(5))],
    ids=["vectors", "matrices"],
)
def test_example2_paper_numbers(agents):
    design = _example2()
    np.testing.assert_allclose(design.gain, EXAMPLE2_F, atol=1e-12)  # the printed F
    result = repair(*agents, design, [(3, 1)])  # paper's entry (2,4): agent 2 ignores agent 4
    F_hat = result.gain
    np.testing.assert_array_equal(np.round(F_hat[1], 4), [1.8571, -1.4286, 0.8571, 0.0, -1.2857])
    assert F_hat[1, 3] == 0.0
    np.testing.assert_array_equal(np.delete(F_hat, 1, axis=0), np.delete(EXAMPLE2_F, 1, axis=0))
    lam = np.sort(np.linalg.eigvals(F_hat).real)  # A + B F̂ = F̂ here
    np.testing.assert_array_equal(np.round(lam, 4), [-4, -3, -2, -1.4286, 0])
    np.testing.assert_allclose(np.sort(result.eigenvalues.real), lam, atol=1e-12)
    assert result.verification.converges
    assert result.verification.method == "eigensolve"
    assert result.verification.margin == pytest.approx(10 / 7)
    assert np.linalg.norm(result.closed_loop @ ONES5) < 1e-12
    assert result.change == pytest.approx(np.linalg.norm(F_hat - EXAMPLE2_F))
    assert round(result.change, 2) == 1.82  # docs/theory.md §5: "1.82 for the paper's method"
    assert result.verification.is_real
    assert F_hat.dtype == np.float64
    assert not result.graph.has_edge(3, 1)
    assert result.forbidden == ((3, 1),)
    assert result.method == "pseudoinverse"
    # consensus value predicted by the left eigenvector: agent 0 is the root, so c = x₀(0)
    w = result.verification.left_eigenvector
    np.testing.assert_allclose(w @ result.closed_loop, 0, atol=1e-12)
    np.testing.assert_allclose(w, [1, 0, 0, 0, 0], atol=1e-12)


def test_example2_from_raw_gain_and_eigenstructure():
    result = repair(
        ZEROS5, ONES5, EXAMPLE2_F, [(3, 1)], eigenvalues=EXAMPLE2_EIG, eigenvectors=EXAMPLE2_V
    )
    np.testing.assert_array_equal(
        np.round(result.gain[1], 4), [1.8571, -1.4286, 0.8571, 0.0, -1.2857]
    )
    assert result.verification.converges
    # the formation came from the eigenvector of λ = 0 (consensus)
    np.testing.assert_allclose(result.closed_loop @ ONES5, 0, atol=1e-12)


def test_recomputed_eigenvectors_match_the_eigenvalues():
    result = repair(ZEROS5, ONES5, _example2(), [(3, 1)])
    V, lam, M = result.eigenvectors, result.eigenvalues, result.closed_loop
    np.testing.assert_allclose(M @ V, V * lam, atol=1e-12)
    # the paper's v̂₂ direction: only agent 2 (index 1) moves in the −10/7 mode
    k = int(np.argmin(np.abs(lam + 10 / 7)))
    v = V[:, k] / V[1, k]
    np.testing.assert_allclose(v, [0, 1, 0, 0, 0], atol=1e-12)


# -- several constraints, several rows, general agents --------------------------------------


def test_several_entries_per_row_and_several_rows():
    rng = np.random.default_rng(7)
    n = 6
    V = rng.normal(size=(n, n))
    V[:, 0] = 1.0
    lam = np.array([0, -1, -2, -3, -4, -5.0])
    design = assign(np.zeros((n, n)), np.eye(n), lam, V)
    forbidden = [(0, 2), (3, 2), (5, 2), (1, 4), (2, 0)]
    result = repair(np.zeros(n), np.ones(n), design, forbidden)
    psi = V * lam  # B⁻¹ (V J − A V) with A = 0, B = I
    for row, cols in {2: [0, 3, 5], 4: [1], 0: [2]}.items():
        np.testing.assert_allclose(
            result.gain[row], _least_squares_row(V, psi[row], cols).real, atol=1e-10
        )
        assert np.all(result.gain[row, cols] == 0.0)
    for row in (1, 3, 5):
        np.testing.assert_array_equal(result.gain[row], design.gain[row])
    assert result.forbidden == ((2, 0), (0, 2), (3, 2), (5, 2), (1, 4))
    for s, t in forbidden:
        assert not result.graph.has_edge(s, t)
    assert result.verification.converges == _problem1_holds(result.closed_loop, np.ones(n))


def test_heterogeneous_unstable_agents_use_psi_with_A_and_B():
    # Section VII agents (unstable, negative inputs) and the pentagon eigenstructure
    design = assign(SEC7_A, SEC7_B, PENTAGON_EIG, PENTAGON_V)
    a, b = np.diag(SEC7_A), np.diag(SEC7_B)
    result = repair(a, b, design, [(0, 3), (1, 4)])
    psi = (PENTAGON_V * PENTAGON_EIG - a[:, None] * PENTAGON_V) / b[:, None]
    np.testing.assert_allclose(result.gain[3], _least_squares_row(PENTAGON_V, psi[3], [0]))
    np.testing.assert_allclose(result.gain[4], _least_squares_row(PENTAGON_V, psi[4], [1]))
    assert result.gain[3, 0] == 0 and result.gain[4, 1] == 0
    np.testing.assert_allclose(result.closed_loop, SEC7_A + SEC7_B @ result.gain, atol=1e-12)
    f = PENTAGON_V[:, 0]
    assert result.verification.converges == _problem1_holds(result.closed_loop, f)
    assert_same_spectrum(result.eigenvalues, np.linalg.eigvals(result.closed_loop), atol=1e-9)


def test_jordan_chain_design_keeps_the_chain_term_in_psi():
    # the paper's line eigenstructure (eq. (line eig)), standard chain convention
    # (docs/theory.md §10)
    f = np.array([1.0, 2.0, -1.0, 0.5])
    n = f.size
    V = np.zeros((n, n))
    V[:, 0] = f
    for k in range(1, n):  # v_k = −(0, …, 0, f_{n−k+1..n})
        V[n - k :, k] = -f[n - k :]
    lam = np.array([0, -1, -1, -1.0])
    sizes = (1, 3)
    design = assign(np.zeros((n, n)), np.eye(n), lam, V, block_sizes=sizes)
    assert design.graph.kind == "line"
    result = repair(np.zeros(n), np.ones(n), design, [(1, 2)])
    VJ = V * lam
    VJ[:, 2:] += V[:, 1:3]  # generalized eigenvectors: (M − λI) v_j = v_{j−1}
    np.testing.assert_allclose(result.gain[2], _least_squares_row(V, VJ[2], [1]).real, atol=1e-12)
    assert result.gain[2, 1] == 0
    # agent 2 now listens to the root instead, at rate 1/2: still a formation
    assert result.graph.has_edge(0, 2) and not result.graph.has_edge(1, 2)
    assert _problem1_holds(result.closed_loop, f)
    assert result.verification.converges
    assert result.verification.margin == pytest.approx(0.5)


def test_failure_is_reported_not_raised():
    # a star design: forbidding the root → 3 edge leaves agent 3 with no neighbour at all
    f = np.array([1.0, 2.0, 3.0, 4.0])
    V = np.column_stack([f, np.eye(4)[:, 1:]])
    design = assign(np.zeros((4, 4)), np.eye(4), [0, -1, -2, -3], V)
    assert design.graph.kind == "star"
    result = repair(np.zeros(4), np.ones(4), design, [(0, 3)])
    assert result.gain[3, 0] == 0
    assert not result.verification.converges
    assert not _problem1_holds(result.closed_loop, f)
    assert result.verification.left_eigenvector is None
    assert result.verification.notes


def test_already_zero_entry_changes_nothing():
    design = _example2()
    result = repair(ZEROS5, ONES5, design, [(1, 2)])  # F[2, 1] is already 0 in the paper's F
    np.testing.assert_allclose(result.gain, EXAMPLE2_F, atol=1e-12)
    assert result.change < 1e-12
    assert result.verification.converges


@settings(max_examples=25)
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(3, 7),
    k=st.integers(1, 6),
)
def test_random_repairs_zero_exactly_and_report_the_truth(seed, n, k):
    rng = np.random.default_rng(seed)
    a = rng.uniform(-2, 2, n)
    b = rng.uniform(0.5, 2, n) * rng.choice([-1, 1], n)
    f = rng.normal(size=n) + 1j * rng.normal(size=n)
    V = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    V[:, 0] = f
    assume(np.linalg.cond(V) < 1e6)
    lam = np.r_[0, -rng.uniform(0.5, 3, n - 1)]
    design = assign(np.diag(a), np.diag(b), lam, V)
    off = [(s, t) for t in range(n) for s in range(n) if s != t]
    picks = rng.choice(len(off), size=min(k, len(off)), replace=False)
    forbidden = [off[p] for p in picks]
    result = repair(a, b, design, forbidden)
    for s, t in forbidden:
        assert result.gain[t, s] == 0
        assert result.closed_loop[t, s] == 0
    changed_rows = {t for _, t in forbidden}
    psi = (V * lam - a[:, None] * V) / b[:, None]
    for row in range(n):
        if row in changed_rows:
            cols = [s for s, t in forbidden if t == row]
            np.testing.assert_allclose(
                result.gain[row], _least_squares_row(V, psi[row], cols), atol=1e-8
            )
        else:
            np.testing.assert_array_equal(result.gain[row], design.gain[row])
    lam_hat = np.linalg.eigvals(result.closed_loop)
    others = lam_hat[np.argsort(np.abs(lam_hat))[1:]]
    assume(np.all(np.abs(others.real) > 1e-6))  # no borderline verdicts
    assert result.verification.converges == _problem1_holds(result.closed_loop, f)
    if result.verification.converges:
        assert result.verification.margin == pytest.approx(-others.real.max(), rel=1e-6)


# -- the method switch ----------------------------------------------------------------------


def test_convex_method_dispatches_to_optimize(monkeypatch):
    calls = []

    def convex_repair(agents, gain, formation, forbidden, **options):
        calls.append((agents, gain, formation, forbidden, options))
        return "convex result"

    fake = types.ModuleType("designer.optimize")
    fake.convex_repair = convex_repair  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "designer.optimize", fake)
    out = repair(ZEROS5, ONES5, _example2(), [(3, 1)], method="convex", decay=0.5)
    assert out == "convex result"
    (agents, gain, formation, forbidden, options) = calls[0]
    # the agents are parsed once, in repair (designer.as_agents), and handed on
    np.testing.assert_array_equal(agents.a, ZEROS5)
    np.testing.assert_array_equal(agents.b, ONES5)
    np.testing.assert_allclose(gain, EXAMPLE2_F, atol=1e-12)
    np.testing.assert_allclose(formation, ONES5)
    assert forbidden == [(3, 1)]
    # the nominal eigenstructure the design carries is handed on (Gershgorin coordinates)
    np.testing.assert_allclose(options.pop("eigenvectors"), EXAMPLE2_V)
    np.testing.assert_allclose(options.pop("eigenvalues"), EXAMPLE2_EIG)
    assert options == {"decay": 0.5, "tol": 1e-9}


# -- every input error ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "forbidden", "message"),
    [
        ({"method": "magic"}, [(3, 1)], "unknown repair method 'magic'"),
        ({}, [(5, 1)], r"forbidden edge\(s\) \[\(5, 1\)\] out of range"),
        ({}, [(0, -1)], "out of range"),
        ({}, [(2, 2)], r"forbidden edge\(s\) \[\(2, 2\)\] are on the diagonal"),
        ({}, [(1, 2, 3)], "must be \\(source, target\\) pairs of integers"),
        ({}, [(1.5, 2)], "pairs of integers"),
        ({}, 7, "forbidden must be a list of \\(source, target\\) pairs"),
        ({"decay": 1.0}, [(3, 1)], r"unexpected option\(s\) \['decay'\]"),
        ({"eigenvectors": np.eye(4), "eigenvalues": [0, 1, 2, 3]}, [(3, 1)], "must be n×n"),
        ({"eigenvectors": EXAMPLE2_V}, [(3, 1)], "without eigenvalues"),
    ],
    ids=[
        "method",
        "source-range",
        "target-range",
        "diagonal",
        "triple",
        "non-integer",
        "not-iterable",
        "options",
        "V-shape",
        "no-eigenvalues",
    ],
)
def test_invalid_inputs(kwargs, forbidden, message):
    with pytest.raises(InvalidInputError, match=message) as info:
        repair(ZEROS5, ONES5, _example2(), forbidden, **kwargs)
    assert info.value.code == "invalid_input"


def test_invalid_edge_is_named_in_details():
    with pytest.raises(InvalidInputError) as info:
        repair(ZEROS5, ONES5, _example2(), [(3, 1), (4, 4), (0, 9)])
    assert info.value.details["edges"] == [[0, 9]]  # range is checked first
    with pytest.raises(InvalidInputError) as info:
        repair(ZEROS5, ONES5, _example2(), [(3, 1), (4, 4)])
    assert info.value.details["edges"] == [[4, 4]]


def test_raw_gain_needs_its_eigenstructure():
    with pytest.raises(InvalidInputError, match="a raw gain needs its eigenstructure"):
        repair(ZEROS5, ONES5, EXAMPLE2_F, [(3, 1)])
    with pytest.raises(InvalidInputError, match="eigenvalues were given without eigenvectors"):
        repair(ZEROS5, ONES5, EXAMPLE2_F, [(3, 1)], eigenvalues=EXAMPLE2_EIG)


def test_gain_shape_must_match_the_agents():
    with pytest.raises(InvalidInputError, match=r"the gain must be m×n = 4×4"):
        repair(
            np.zeros(4),
            np.ones(4),
            EXAMPLE2_F,
            [(3, 1)],
            eigenvalues=[0, 1, 2, 3],
            eigenvectors=np.eye(4),
        )


def test_agents_are_needed_without_a_formation_design():
    with pytest.raises(InvalidInputError, match="A and B are needed"):
        repair(None, None, _example2(), [(3, 1)])


def test_singular_eigenvectors_are_refused():
    V = EXAMPLE2_V.copy()
    V[:, 4] = V[:, 3]
    with pytest.raises(IllConditionedError, match="singular or ill-conditioned"):
        repair(ZEROS5, ONES5, EXAMPLE2_F, [(3, 1)], eigenvalues=EXAMPLE2_EIG, eigenvectors=V)


# -- structured designs and the real convex method -----------------------------------------


def test_structured_design_is_repaired_with_its_closed_loop_eigenvectors():
    from designer import formation

    a, b = np.diag(SEC7_A), np.diag(SEC7_B)
    f = np.array([1.0, 2.0, -1.0, 0.5, 3.0])
    design = formation(a, b, f, topology="star", eigenvalues=[0, -1, -2, -3, -4])
    assert design.eigenvectors is None and design.graph.kind == "star"
    # agent 2 may not listen to the root: its row is re-solved with the root column deleted
    result = repair(None, None, design, [(0, 2)])
    assert result.gain[2, 0] == 0
    assert not result.graph.has_edge(0, 2)
    np.testing.assert_allclose(result.closed_loop, SEC7_A + SEC7_B @ result.gain, atol=1e-12)
    assert result.verification.converges == _problem1_holds(result.closed_loop, f)
    # agent 2 had nobody else to listen to: f is lost, and that is reported
    assert not result.verification.converges


def test_line_design_without_its_chain_is_refused_with_advice():
    from designer import formation

    design = formation(np.zeros(4), np.ones(4), [1.0, 2.0, 3.0, 4.0], topology="line")
    with pytest.raises(IllConditionedError, match="pass eigenvalues=, eigenvectors= and block_s"):
        repair(None, None, design, [(1, 2)])


def test_convex_method_through_the_switch_on_example2():
    # docs/theory.md §5: the certified Lyapunov repair changes the gain by 1.68 (paper's: 1.82)
    result = repair(ZEROS5, ONES5, _example2(), [(3, 1)], method="convex", certificate="lyapunov")
    assert result.method == "convex"
    assert result.gain[1, 3] == 0
    assert round(result.change, 2) == 1.68
    assert result.verification.converges
    assert _problem1_holds(result.closed_loop, ONES5)


# -- double precision at the edges (issue 8, item 2) ---------------------------------------


def _tiny_formation_design(scale: float):
    V = np.eye(3, dtype=complex)
    V[:, 0] = scale * np.array([1.0, 2.0, 3.0])
    return V, assign(np.zeros((3, 3)), np.eye(3), [0.0, -1.0, -2.0], V)


def test_a_change_that_overflows_is_refused():
    V = np.eye(3, dtype=complex)
    V[:, 0] = [1.0, 2.0, 3.0]
    gain = np.full((3, 3), -1.7e308)  # ‖F̂ − F‖ of row 1 is about √3 · 1.7e308
    with pytest.raises(InvalidInputError, match=r"the change ‖F̂ − F‖ of the repair .* overflows"):
        repair(np.zeros(3), np.ones(3), gain, [(0, 1)], eigenvalues=[0, -1, -2], eigenvectors=V)


def test_a_tiny_formation_column_is_not_a_singular_eigenvector_matrix():
    """V = [1e-300 f, e₁, e₂] is well conditioned once its columns are scaled."""
    V, design = _tiny_formation_design(1e-300)
    result = repair(np.zeros(3), np.ones(3), design, [(2, 1)])
    assert result.gain[1, 2] == 0
    # the paper's least squares weighs the equation fᵀ x = 0 by |f| ≈ 1e-300, below lstsq's
    # cut-off: f is lost, and the verification says so (checked independently)
    assert result.verification.converges == _problem1_holds(result.closed_loop, V[:, 0] * 1e300)
    assert not result.verification.converges
    assert any("no longer an eigenvector" in note for note in result.verification.notes)


def test_problem1_verification_of_tiny_and_huge_loops():
    """Norms on M and f scaled by powers of two: no overflow at 1e300, no underflow at 1e-300;
    the verdict and the formation residual do not depend on those scales."""
    from designer.repair import problem1_verification

    _, design = _tiny_formation_design(1.0)
    f = np.array([1.0, 2.0, 3.0])
    reference, _, _ = problem1_verification(design.closed_loop, f, is_real=True)
    assert reference.converges
    for m_scale, f_scale in [(1e300, 1.0), (1e-300, 1.0), (1.0, 1e300), (1.0, 1e-300)]:
        v, lam, _ = problem1_verification(design.closed_loop * m_scale, f * f_scale, is_real=True)
        assert v.formation_residual <= 1e-15
        # eigenvalues of a scaled loop are the scaled eigenvalues (recomputed by numpy)
        np.testing.assert_allclose(
            np.sort(lam.real),
            np.sort(np.linalg.eigvals(design.closed_loop).real) * m_scale,
            atol=1e-12 * m_scale,
        )
        if m_scale >= 1.0:
            assert v.converges, (m_scale, f_scale, v.notes)


def test_a_left_eigenvector_that_overflows_is_not_reported():
    """wᵀ f = 1 makes w about 1/|f|: for f ≈ 1e-310 that is not a double."""
    from designer.repair import problem1_verification

    _, design = _tiny_formation_design(1.0)
    f = 1e-310 * np.array([1.0, 2.0, 3.0])
    v, _, _ = problem1_verification(design.closed_loop, f, is_real=True)
    assert v.converges
    assert v.left_eigenvector is None
    assert any("left eigenvector" in note and "overflows" in note for note in v.notes)
    # with f of unit size the same loop has one, and it is one: wᵀ M = 0, wᵀ f = 1
    unit = np.array([1.0, 2.0, 3.0])
    v1, _, _ = problem1_verification(design.closed_loop, unit, is_real=True)
    w = v1.left_eigenvector
    np.testing.assert_allclose(w @ design.closed_loop, 0.0, atol=1e-12)
    assert w @ unit == pytest.approx(1.0)


def test_a_rounding_bound_above_the_margin_is_not_certified():
    """The exact A + B F̂ differs from the computed loop by up to the rounding bound."""
    from designer.repair import problem1_verification

    _, design = _tiny_formation_design(1.0)
    M = np.asarray(design.closed_loop)
    f = np.array([1.0, 2.0, 3.0])
    small, _, _ = problem1_verification(M, f, is_real=True, rounding=np.full((3, 3), 1e-14))
    assert small.converges
    large, _, _ = problem1_verification(M, f, is_real=True, rounding=np.full((3, 3), 0.2))
    assert not large.converges  # Bauer–Fike: cond(V̂)·‖E‖_F ≥ 0.6 > margin / 2 = 0.5
    assert any("only known to" in note for note in large.notes)


# ---------------------------------------------------------------------------
# review findings F2 and the reported condition (second session)


def _rigid_design():
    import designer

    f = np.array([1, 1j, 1, -1j, 0.5])  # f2 = f0: follower 2 already ignores leader 1
    return designer.rigid_formation(np.zeros(5), np.ones(5), f, 1.0)


def _circular_design():
    import designer

    f = np.array([1, 2j, -1, 0.5])
    return designer.circular_motion(np.zeros(4), np.ones(4), f, 1.0)


@pytest.mark.parametrize("make", [_rigid_design, _circular_design], ids=["rigid", "circular"])
@pytest.mark.parametrize("method", ["pseudoinverse", "convex"])
def test_repair_refuses_rigid_and_circular_designs(make, method):
    """Review F2: a rigid or circular design was checked against Problem 1 and always
    reported 'does not converge' (0 is double for rigid, M f = jb f for circular)."""
    design = make()
    assert design.verification.converges
    with pytest.raises(
        InvalidInputError, match=r"^repair supports Problem 1 \(scalable\) designs only"
    ) as err:
        repair(None, None, design, [(1, 2)], method=method)
    message = str(err.value)
    assert design.problem in message and "edge_coefficients" in message
    assert err.value.details["problem"] == design.problem


def test_a_defective_loop_reports_no_condition_number():
    """cond(V̂) of a defective loop can be ∞ (numpy's eigenvectors exactly dependent): it is
    reported as None with a note, as Verification.condition is documented (finite or None),
    and such a loop is not certified."""
    M = np.array([[0.0, 0.0], [1.0, 0.0]])  # a Jordan block at 0: 0 is not simple
    f = np.array([0.0, 1.0])
    assert np.all(M @ f == 0)
    with np.errstate(all="ignore"):
        assert not np.isfinite(np.linalg.cond(np.linalg.eig(M.astype(complex))[1]))
    for rounding in (None, np.full((2, 2), 1e-30)):
        v, lam, _ = problem1_verification(M, f, is_real=True, rounding=rounding)
        assert v.condition is None
        assert any("numerically dependent" in note for note in v.notes)
        assert not v.converges
        np.testing.assert_array_equal(lam, [0, 0])
