"""Numerical honesty under adversarial input, continued: the convex models (docs/theory.md §5, §6).

The contract of ``test_adversarial.py``: a ``DesignError`` that says why, or
claims that are true on the returned numbers.  ``design_topology``,
``choose_eigenvalues`` and the certified ``repair(method="convex")`` are
checked on the gain they return: ``A + B F`` rebuilt at 40 digits, its
spectrum from mpmath, Problem 1 (``M f = 0``, 0 simple, every other
eigenvalue with ``Re λ ≤ −margin/2``) whenever ``converges`` is claimed.
Every example is a handful of small (n ≤ 4) convex solves.
"""

from __future__ import annotations

from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import InvalidInputError, choose_eigenvalues, design_topology, formation, repair
from designer.design import Verification
from tests.designer.test_adversarial import (
    DPS,
    NO_SHRINK,
    assert_finite,
    check_design,
    dense,
    diagonal_agents,
    exact_closed_loop,
    formations,
    mp_eigenvalues,
    mp_fro,
    mp_vector,
    outcome,
    power_of_ten,
    ratio,
)


def check_problem1(
    A: np.ndarray, B: np.ndarray, F: Any, f: np.ndarray, v: Verification, closed_loop: Any
) -> None:
    """Problem 1's claims of ``v``, recomputed on the returned gain ``F`` at 40 digits."""
    F = dense(F)
    assert_finite(F, dense(closed_loop))
    M = exact_closed_loop(A, B, F)
    if not v.converges:
        assert v.notes, "converges=False without a note saying why"
        return
    assert v.margin > 0
    fm = mp_vector(f / np.abs(f).max())
    with mpmath.workdps(DPS):
        size = max(mp_fro(M), mpmath.mpf(1))
        res = ratio(mpmath.norm(M * fm), size * mpmath.norm(fm))
    assert res <= max(v.tolerance, 1e-13) * 1.01 + 1e-14, res
    spectrum = list(mp_eigenvalues(M))
    spectrum.pop(int(np.argmin(np.abs(spectrum))))
    if spectrum:
        worst = float(np.max(np.real(spectrum)))
        assert worst <= -0.5 * v.margin, (worst, v.margin)


def test_design_topology_checks_the_start_it_returns():
    """Review finding F0: when the certified model is infeasible, the spanning-tree start is
    returned; with a drift |a₁| = 1e16 its A + B F₀ has lost a₁'s cancellation (the loop has
    eigenvalues ±8.8e-9 where the tree has -1), so it must not be reported as converging."""
    n = 4
    a = np.array([0.0, 1e16, 0.0, 0.0])
    f = np.ones(n)
    design = design_topology(a, np.ones(n), f, allowed_edges=[(0, 1), (1, 2), (2, 3)])
    A, B = design.agents.dense()
    spectrum = mp_eigenvalues(exact_closed_loop(A, B, dense(design.gain)))
    assert np.max(spectrum.real) > 0  # the returned gain does not solve Problem 1
    assert not design.verification.converges
    assert any("f is no longer an eigenvector" in note for note in design.verification.notes)
    check_design(design)


def _line(n: int) -> list[tuple[int, int]]:
    return [(i, i + 1) for i in range(n - 1)]


@settings(max_examples=25, phases=NO_SHRINK, deadline=None)
@given(data=st.data(), n=st.integers(3, 4), ring=st.booleans())
def test_design_topology_is_honest(data, n, ring):
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n, zeros=False))
    edges = _line(n) + ([(n - 1, 0)] if ring else [])
    design = outcome(lambda: design_topology(a, b, f, allowed_edges=edges, rounds=1))
    if design is not None:
        check_design(design)
        assert set(design.graph.communication_edges) <= set(edges)


@settings(max_examples=25, phases=NO_SHRINK, deadline=None)
@given(data=st.data(), n=st.integers(3, 4))
def test_choose_eigenvalues_is_honest(data, n):
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n, zeros=False))
    V = np.eye(n, dtype=np.complex128)
    V[:, 0] = f
    V[0, 0] = f[0] if f[0] != 0 else 1.0
    zero = data.draw(st.sampled_from([(), ((1, 2),), ((2, 1), (1, 2))]))
    margin = data.draw(power_of_ten(-3, 2))
    choice = outcome(
        lambda: choose_eigenvalues(
            a, b, V, zero_edges=zero, objective="gain", margin=margin, rounds=1
        )
    )
    if choice is None:
        return
    check_problem1(
        np.diag(a), np.diag(b), choice.gain, V[:, 0], choice.verification, choice.closed_loop
    )
    M = dense(choice.closed_loop)
    for s, t in zero:
        assert abs(M[t, s]) <= choice.verification.tolerance * max(1.0, np.abs(M).max())


@settings(max_examples=25, phases=NO_SHRINK, deadline=None)
@given(data=st.data(), n=st.integers(3, 4))
def test_convex_repair_is_honest(data, n):
    a, b = data.draw(diagonal_agents(n))
    f = data.draw(formations(n, zeros=False, scale=(-150, 150)))
    design = outcome(lambda: formation(a, b, f, topology="star", margin=1.0))
    if design is None:
        return
    forbidden = [(0, n - 1)]  # the star's hub feeds every agent: one link it may not use
    result = outcome(lambda: repair(None, None, design, forbidden, method="convex"))
    if result is None:
        return
    A, B = design.agents.dense()
    check_problem1(A, B, result.gain, f, result.verification, result.closed_loop)
    assert dense(result.gain)[n - 1, 0] == 0


def test_convex_models_refuse_data_beyond_their_range():
    """Quadratic forms of the models (‖F‖², Gram matrices) would overflow: a clear error."""
    n = 3
    f = np.array([1.0, 2.0, 3.0])
    V = np.eye(n, dtype=np.complex128)
    V[:, 0] = f
    with pytest.raises(InvalidInputError, match=r"B⁺ V has entries up to .* beyond the 1e\+100"):
        choose_eigenvalues(np.zeros(n), np.array([1.0, 1e-200, 1.0]), V, margin=1.0,
                           objective="gain")  # fmt: skip
    with pytest.raises(InvalidInputError, match=r"^A has entries up to 1e\+120") as err:
        design_topology(np.array([1e120, 0.0, 0.0]), np.ones(n), f, allowed_edges=_line(n))
    assert err.value.details["limit"] == 1e100


def test_convex_models_refuse_a_gain_beyond_double_precision():
    n = 3
    b = np.array([1.0, 5e-324, 1.0])  # subnormal: 1/b overflows
    V = np.eye(n, dtype=np.complex128)
    V[:, 0] = [1.0, 2.0, 3.0]
    with pytest.raises(InvalidInputError, match="exceed double precision"):
        choose_eigenvalues(np.ones(n), b, V, margin=1.0, objective="gain")
