"""The custom eigenstructure of a few diagonal agents in one pass, against the general path.

``designer.small_custom`` answers ``formation(..., topology="custom")`` for
``2 ≤ n ≤ SMALL_DESIGN_N`` diagonal agents with simple eigenvalues when the design
is clean, and hands everything else to the general path (``assign`` and the
checks of ``formations._custom_design``).  Here: on random designs — clean ones,
and ones that raise (ill-conditioned ``V``, a column outside the achievable
set is impossible with every agent actuated, so: singular ``V``), that need the
compensated closed loop (a large ``a``), that carry notes (a second zero, an
eigenvalue with ``Re ≥ 0``, a residual that does not certify the margin) or
Jordan blocks — the answer is the general path's, array for array (gain, closed
loop, eigenstructure, left eigenvector, every field of the verification, the
extras and the graph), or the same error; an answer from the fast path is
verified independently (``M`` recomputed from the gain, its eigenvalues, ``M f``,
``wᵀ M``, ``wᵀ f``, the graph's edges); and it is taken when it should be.
"""

from __future__ import annotations

import importlib
from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import formation
from designer.agents import as_agents
from designer.errors import DesignError
from designer.formations import _custom_eigenstructure
from designer.small_custom import small_custom
from tests.designer.test_small_paths import same_graph

structural_checks = importlib.import_module("designer.structural_checks")
linalg_module = importlib.import_module("designer._linalg")
formations_module = importlib.import_module("designer.formations")


@st.composite
def custom_designs(draw):
    """Diagonal agents, a formation and an eigenstructure with ``f`` in some column."""
    n = draw(st.integers(2, 16))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n) * draw(st.sampled_from([0.0, 1.0, 1e3, 1e15]))
    b = rng.uniform(0.2, 3.0, size=n) * rng.choice([-1.0, 1.0], size=n)
    if draw(st.booleans()) and draw(st.booleans()):
        a = a + 1j * rng.normal(size=n)  # complex agents
    kind = draw(st.sampled_from(["complex", "real", "ones"]))
    f = {
        "complex": rng.normal(size=n) + 1j * rng.normal(size=n),
        "real": rng.normal(size=n),
        "ones": np.ones(n),
    }[kind] * draw(st.sampled_from([1.0, 1e-150, 1e150]))
    spectrum = draw(st.sampled_from(["complex", "conjugate", "real", "second zero", "unstable"]))
    others = -rng.uniform(0.5, 3.0, size=n - 1)
    if spectrum == "complex":
        others = others + 1j * rng.normal(size=n - 1)
    elif spectrum == "conjugate":  # a self-conjugate set: a real gain for real data
        half = (n - 1) // 2
        pairs = others[:half] + 1j * rng.uniform(0.1, 2.0, size=half)
        others = np.concatenate([pairs, pairs.conj(), others[2 * half :]])
    elif spectrum == "second zero":
        others[0] = 0.0
    elif spectrum == "unstable":
        others[0] = rng.uniform(0.0, 1.0)
    vectors = draw(st.sampled_from(["random", "unit", "near dependent", "singular", "real"]))
    V = {
        "random": rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n)),
        "unit": np.eye(n, dtype=np.complex128),
        "near dependent": np.eye(n) + 1e-7 * rng.normal(size=(n, n)),
        "singular": np.eye(n, dtype=np.complex128),
        "real": rng.normal(size=(n, n)),
    }[vectors].astype(np.complex128)
    if vectors == "near dependent" and n >= 3:
        V[:, 2] = V[:, 1] + draw(st.sampled_from([1e-13, 1e-6])) * rng.normal(size=n)
    if vectors == "singular" and n >= 3:
        V[:, 2] = V[:, 1]
    if vectors == "real" and spectrum == "conjugate":  # eigenvectors conjugate like the values
        half = (n - 1) // 2
        W = rng.normal(size=(n, half)) + 1j * rng.normal(size=(n, half))
        V[:, 1 : 1 + half], V[:, 1 + half : 1 + 2 * half] = W, W.conj()
    k = int(rng.integers(0, n))
    lam = np.insert(others, k, 0.0)
    V = np.delete(V, n - 1, axis=1)
    V = np.insert(V, k, f * draw(st.sampled_from([1.0, -2.5j, 1e100])), axis=1)
    block_sizes = None
    if draw(st.integers(0, 5)) == 0 and n >= 3:  # a Jordan block of two (the general path)
        j = 1 if k != 1 else 2
        if j + 1 < n and j + 1 != k:
            lam[j + 1] = lam[j]
            sizes = [1] * n
            sizes[j : j + 2] = [2]
            block_sizes = sizes
    tol = draw(st.sampled_from([1e-9, 1e-6]))
    return a, b, f, lam, V, block_sizes, tol


def _design(data):
    a, b, f, lam, V, block_sizes, tol = data
    return formation(
        (a, b),
        f,
        topology="custom",
        eigenvalues=lam,
        eigenvectors=V,
        block_sizes=block_sizes,
        tol=tol,
    )


def _same_design(fast, general) -> None:
    for name in ("gain", "closed_loop", "eigenvalues", "eigenvectors", "formation"):
        x, y = getattr(fast, name), getattr(general, name)
        assert type(x) is type(y) and x.dtype == y.dtype and x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    assert (fast.problem, fast.topology, fast.block_sizes) == (
        general.problem,
        general.topology,
        general.block_sizes,
    )
    assert fast.structure == general.structure
    assert fast.extras.keys() == general.extras.keys()
    for key, value in fast.extras.items():
        assert value == general.extras[key], key
    v, w = fast.verification, general.verification
    for field in (
        "converges",
        "margin",
        "residual",
        "formation_residual",
        "condition",
        "is_real",
        "tolerance",
        "method",
        "notes",
    ):
        assert getattr(v, field) == getattr(w, field), field
    if w.left_eigenvector is None:
        assert v.left_eigenvector is None
    else:
        assert v.left_eigenvector.dtype == w.left_eigenvector.dtype
        np.testing.assert_array_equal(v.left_eigenvector, w.left_eigenvector)
    same_graph(fast.graph, general.graph)


@pytest.mark.parametrize("small_solve_n", [linalg_module.SMALL_SOLVE_N, 0])
@settings(max_examples=150, deadline=None)
@given(custom_designs())
def test_small_custom_equals_the_general_path(small_solve_n, data):
    # small_solve_n = 0: every solve reuses the LU of V (the large-n branch of _linalg.solve)
    with mock.patch.object(linalg_module, "SMALL_SOLVE_N", small_solve_n):
        try:
            fast = _design(data)
        except DesignError as err:
            with (
                mock.patch.object(structural_checks, "SMALL_DESIGN_N", 0),
                pytest.raises(type(err)) as raised,
            ):
                _design(data)
            assert raised.value.message == err.message
            return
        with mock.patch.object(structural_checks, "SMALL_DESIGN_N", 0):
            general = _design(data)
    _same_design(fast, general)


@settings(max_examples=150, deadline=None)
@given(custom_designs())
def test_small_custom_answers_only_clean_verified_designs(data):
    a, b, f, lam, V, block_sizes, tol = data
    agents = as_agents(a, b)
    f = f.astype(np.complex128)
    try:
        k0, lam0, V0, sizes = _custom_eigenstructure(f, lam, V, block_sizes, tol)
    except DesignError:
        return
    try:
        small = small_custom(agents, f, k0, lam0, V0, sizes, tol)
    except DesignError:
        pytest.fail("the fast path raised: it must leave errors to the general path")
    if small is None:
        return
    v = small.verification
    assert v.converges and v.notes == () and v.residual <= tol
    assert small.block_sizes == (1,) * a.size
    # the closed loop recomputed here from the returned gain, in extended precision
    F = np.asarray(small.gain)
    M = np.diag(a.astype(np.clongdouble)) + np.diag(b) @ F.astype(np.clongdouble)
    M = M.astype(np.complex128)
    scale = np.abs(M).max()
    np.testing.assert_allclose(small.closed_loop, M, rtol=0, atol=1e-12 * scale)
    fs = f / np.abs(f).max()
    assert np.linalg.norm(M @ fs) <= 10 * tol * np.linalg.norm(M) * np.linalg.norm(fs)
    # 0 simple, the others certified in the open left half-plane, on the eigenvalues of M
    # itself (computed here to about ε·cond(V)·‖M‖): the smallest within the claimed shift
    # bound of 0, the others within it of the claimed ones, left of −(margin − shift)
    mu = np.linalg.eigvals(M)
    shift = small.extras["eigenvalue_shift_bound"]
    lam_scale = max(scale, float(np.abs(lam0).max()), 1.0)
    err = 10 * a.size * float(np.finfo(float).eps) * v.condition * lam_scale
    order = np.argsort(np.abs(mu))
    assert abs(mu[order[0]]) <= shift + err
    assert mu[order[1:]].real.max() <= -(v.margin - shift) + err
    assert v.margin - shift > 0
    for m in mu:
        assert np.abs(lam0 - m).min() <= shift + err
    # the left eigenvector: wᵀ f = 1 and wᵀ M = 0 (to the √tol it is reported with)
    w = v.left_eigenvector
    assert abs(w @ f - 1) <= 1e-6
    ws = w / np.abs(w).max()
    assert np.linalg.norm(ws @ M) <= 1.01 * np.sqrt(tol) * np.linalg.norm(ws) * np.linalg.norm(M)
    # the graph: the closed loop's off-diagonal entries above the zero threshold
    threshold = tol * max(1.0, scale)
    off = np.abs(np.asarray(small.closed_loop)) > threshold
    np.fill_diagonal(off, False)
    assert set(small.graph.edges) == {
        (int(j), int(i)) for i, j in zip(*np.nonzero(off), strict=True)
    }


def _plain(n: int):
    rng = np.random.default_rng(n)
    a = rng.normal(size=n)
    b = rng.uniform(0.5, 2.0, size=n)
    f = np.exp(2j * np.pi * np.arange(n) / n)
    lam = np.concatenate(([0.0], -np.linspace(1.0, 3.0, n - 1)))
    V = np.eye(n, dtype=np.complex128)
    V[:, 0] = f
    return a, b, f, lam, V


@pytest.mark.parametrize("n", [2, 5, 16, 32])
def test_the_fast_path_is_taken_for_clean_designs(n):
    a, b, f, lam, V = _plain(n)
    with mock.patch.object(formations_module, "assign", side_effect=AssertionError("general")):
        design = formation((a, b), f, topology="custom", eigenvalues=lam, eigenvectors=V)
    assert design.verification.converges and design.verification.notes == ()


@pytest.mark.parametrize(
    "change",
    ["n = 33", "jordan block", "cancellation", "unstable", "second zero", "full agents"],
)
def test_the_general_path_answers_the_rest(change):
    n = 33 if change == "n = 33" else 6
    a, b, f, lam, V = _plain(n)
    options: dict = {}
    agents = (a, b)
    if change == "jordan block":
        lam[2] = lam[1]
        options["block_sizes"] = [1, 2] + [1] * (n - 3)
    elif change == "cancellation":
        agents = (a * 1e15, b)
    elif change == "unstable":
        lam[3] = 0.5
    elif change == "second zero":
        lam[3] = 0.0
    elif change == "full agents":
        agents = (np.diag(a), np.diag(b))
    real = formations_module.assign
    with mock.patch.object(formations_module, "assign", side_effect=real) as general:
        design = formation(agents, f, topology="custom", eigenvalues=lam, eigenvectors=V, **options)
    assert general.call_count == 1
    if change in ("unstable", "second zero"):
        assert not design.verification.converges and design.verification.notes
