"""The sparse scaled-Gershgorin certificate of design_topology (docs/theory.md §5, §6).

Every claim is recomputed here without the library's checks: ``M = diag(a) +
diag(b) F`` from the returned gain, ``M f`` by a product, the pattern against the
allowed edges, the spectrum by ``numpy.linalg.eigvals`` and, for small n, by
mpmath at 40 digits.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from designer import InvalidInputError, design_topology
from designer.optimize.certificates import (
    AUTO,
    CERTIFICATE_NAMES,
    CERTIFICATES,
    DENSE_MODEL_AGENTS,
    DESIGN_CERTIFICATE_NAMES,
    DESIGN_ONLY,
    choose,
)
from designer.verification import DENSE_CHECK_AGENTS, certified_disc_rate


def geometric(n: int, seed: int, degree: float = 6.0):
    """A connected random geometric graph (both directions), heterogeneous agents, f = positions."""
    rng = np.random.default_rng(seed)
    while True:
        pos = rng.uniform(0, 1, (n, 2))
        pairs = cKDTree(pos).query_pairs(np.sqrt(degree / (np.pi * n)), output_type="ndarray")
        edges = np.concatenate([pairs, pairs[:, ::-1]])
        adjacency = sp.csr_array((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
        if sp.csgraph.connected_components(adjacency, directed=False)[0] == 1:
            break
    a, b = rng.uniform(-1, 1, n), rng.uniform(0.5, 2, n)
    return a, b, pos[:, 0] + 1j * pos[:, 1], [tuple(e) for e in edges.tolist()]


def dense(X):
    return X.toarray() if sp.issparse(X) else np.asarray(X)


def recomputed_margin(a, b, F, f, allowed) -> float:
    """``M f = 0``, pattern ⊆ allowed, and ``−max Re λ`` of the non-formation eigenvalues."""
    F = dense(F)
    M = np.diag(a) + np.diag(b) @ F
    n = M.shape[0]
    assert np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)
    rows, cols = np.nonzero(F - np.diag(np.diag(F)))
    assert set(zip(cols.tolist(), rows.tolist(), strict=True)) <= set(allowed)
    lam = np.linalg.eigvals(M)
    zero = int(np.argmin(np.abs(lam)))
    assert abs(lam[zero]) <= 1e-8 * np.abs(lam).max()
    assert n == lam.size
    return float(-np.delete(lam, zero).real.max())


def test_registry_names_and_auto_choice():
    assert CERTIFICATE_NAMES[0] == AUTO
    assert set(CERTIFICATES) == {
        "sparse_gershgorin",
        "gershgorin",
        "lyapunov",
        "lyapunov_diagonal",
    }
    # convex_repair offers the registry but the design-only certificates; design_topology all
    assert set(CERTIFICATE_NAMES[1:]) == set(CERTIFICATES) - set(DESIGN_ONLY)
    assert DESIGN_CERTIFICATE_NAMES == (AUTO, *CERTIFICATES)
    assert choose(AUTO, DENSE_MODEL_AGENTS + 1, True).name == "sparse_gershgorin"
    assert choose(AUTO, DENSE_MODEL_AGENTS, True).name == "gershgorin"
    assert choose(AUTO, 1000, False).name == "gershgorin"  # coupled agents: dense only
    for c in CERTIFICATES.values():
        report = c.describe()
        assert report["kind"] == c.name and report["size"] and report["summary"]
    assert CERTIFICATES["sparse_gershgorin"].sparse
    assert not CERTIFICATES["lyapunov"].sparse


@settings(max_examples=4, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(35, 70))
def test_random_sparse_designs_hold_on_the_returned_numbers(seed, n):
    a, b, f, allowed = geometric(n, seed)
    d = design_topology(a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin")
    cert = d.extras["certificate"]
    assert cert["kind"] == "sparse_gershgorin"
    assert d.extras["improved"] and d.verification.converges
    margin = recomputed_margin(a, b, d.gain, f, allowed)
    assert cert["certified_rate"] >= 0.5 * (1 - 1e-6)
    # the certificate is a lower bound of the true rate
    assert margin >= cert["certified_rate"] * (1 - 1e-6)
    # the certified rate recomputed here from the returned numbers and the reported scaling
    M = sp.csr_array(np.diag(a) + np.diag(b) @ dense(d.gain))
    rate, _ = certified_disc_rate(M, sp.csr_array(M.shape), cert["root"], cert["scale"])
    assert rate >= 0.5 * (1 - 1e-6)
    # the tree start is feasible: the optimum is no larger
    assert d.extras["gain_norm"] <= d.extras["start"]["gain_norm"] * (1 + 1e-9)
    assert d.extras["gain_norm"] == pytest.approx(np.linalg.norm(dense(d.gain)))


def test_small_sparse_design_against_40_digit_eigenvalues():
    a, b, f, allowed = geometric(12, 7, degree=5)
    d = design_topology(a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin")
    assert d.verification.converges
    mpmath.mp.dps = 40
    F = dense(d.gain)
    M = mpmath.matrix(12, 12)
    for i in range(12):
        for j in range(12):
            # the exact A + B F of the returned double-precision numbers
            M[i, j] = mpmath.mpc(b[i]) * mpmath.mpc(complex(F[i, j])) + (a[i] if i == j else 0)
    lam = mpmath.eig(M, left=False, right=False)
    lam = sorted(lam, key=lambda z: -float(mpmath.re(z)))
    assert abs(lam[0]) < mpmath.mpf("1e-14")  # the formation's 0 (root row: a_r + b_r F_rr)
    assert float(-mpmath.re(lam[1])) >= d.extras["certificate"]["certified_rate"] * (1 - 1e-9)


def test_rounds_re_centre_the_scaling_and_report_each_rate():
    a, b, f, allowed = geometric(60, 3)
    d = design_topology(a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin", rounds=3)
    rounds = d.extras["certificate"]["rounds"]
    assert [r["round"] for r in rounds] == [1, 2, 3]
    assert all(r["certified_rate"] >= 0.5 * (1 - 1e-6) for r in rounds)
    assert "Perron" in rounds[1]["scaling"]
    # every round is feasible for the next (the Perron scaling certifies the previous answer)
    norms = [r["gain_norm"] for r in rounds]
    assert all(
        later <= earlier * (1 + 1e-6) for earlier, later in zip(norms, norms[1:], strict=False)
    )
    assert d.extras["gain_norm"] == pytest.approx(min(norms))
    assert recomputed_margin(a, b, d.gain, f, allowed) >= 0.5 * (1 - 1e-6)


def test_margin_objective_under_the_start_gain():
    a, b, f, allowed = geometric(50, 11)
    d = design_topology(
        a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin", objective="margin"
    )
    assert d.extras["improved"]
    start = d.extras["start"]
    assert np.linalg.norm(dense(d.gain)) <= start["gain_norm"] * (1 + 1e-6)
    rate = d.extras["certificate"]["certified_rate"]
    assert rate >= start["certified_rate"] * (1 - 1e-6)
    assert recomputed_margin(a, b, d.gain, f, allowed) >= rate * (1 - 1e-6)


def test_a_stopped_solver_is_reported_never_passed_off_as_optimised():
    a, b, f, allowed = geometric(60, 5)
    d = design_topology(
        a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin", time_limit=1e-6
    )
    assert d.extras["improved"] is False
    status = d.extras["solver"].status
    assert status not in ("optimal",)
    assert any(status in note and "improved: False" in note for note in d.verification.notes)
    # what is returned is the certified tree start, and it does converge
    assert d.extras["gain_norm"] == pytest.approx(d.extras["start"]["gain_norm"])
    assert d.verification.converges
    assert recomputed_margin(a, b, d.gain, f, allowed) >= 0.5 * (1 - 1e-6)


def test_large_design_is_sparse_and_checked_by_the_certificate_and_arnoldi():
    n = DENSE_CHECK_AGENTS + 50
    a, b, f, allowed = geometric(n, 2)
    d = design_topology(a, b, f, allowed_edges=allowed)  # auto: sparse at this size
    assert sp.issparse(d.gain) and sp.issparse(d.closed_loop)
    assert d.structure["kind"] == "sparse" and d.verification.method == "certificate"
    assert d.verification.converges and d.extras["improved"]
    cert = d.extras["certificate"]
    found = cert["eigen_check"]
    assert found is not None and found >= cert["certified_rate"] * (1 - 1e-4)
    # an independent dense check of the sparse answer
    assert recomputed_margin(a, b, d.gain, f, allowed) >= cert["certified_rate"] * (1 - 1e-6)
    assert d.extras["links"] <= len(allowed)


def test_sparse_certificate_needs_scalar_agents():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    with pytest.raises(InvalidInputError, match="own scalar inputs"):
        design_topology(A, np.eye(2), np.ones(2), certificate="sparse_gershgorin")


# -- the sparse repair ----------------------------------------------------------------------


def _heavy_in_edges(d, count: int):
    """The largest-weight in-edge of the ``count`` agents with the most used in-edges."""
    F = sp.coo_array(sp.csr_array(dense(d.gain)))
    off = F.row != F.col
    root = d.extras["certificate"]["root"]
    indeg = np.bincount(F.row[off], minlength=F.shape[0])
    chosen = []
    for i in np.argsort(-indeg, kind="stable"):
        if i == root or len(chosen) == count:
            continue
        here = off & (F.row == i)
        j = F.col[here][np.argmax(np.abs(F.data[here]))]
        chosen.append((int(j), int(i)))
    return chosen


@pytest.mark.parametrize("hops", [0, 1, 2])
def test_sparse_repair_removes_the_edges_and_holds_on_the_returned_numbers(hops):
    from designer import repair

    a, b, f, allowed = geometric(80, 21)
    d = design_topology(a, b, f, allowed_edges=allowed)
    root = d.extras["certificate"]["root"]
    forbidden = _heavy_in_edges(d, 3)
    # one of them from the root: that agent has to move one level down
    F = dense(d.gain)
    from_root = [i for i in np.flatnonzero(F[:, root]) if i != root and np.count_nonzero(F[i]) > 2]
    forbidden.append((root, int(from_root[0])))
    r = repair(a, b, d, forbidden, method="convex", hops=hops)
    cert = r.certificate
    assert cert["kind"] == "sparse_gershgorin" and r.verification.converges
    G = dense(r.gain)
    for s, t in forbidden:
        assert G[t, s] == 0
    # only the nominal's edges (no new ones), rows outside the variable set untouched
    nominal_edges = {(int(j), int(i)) for i, j in zip(*np.nonzero(F), strict=True) if i != j}
    assert recomputed_margin(a, b, G, f, nominal_edges) >= 0.5 * (1 - 1e-6)
    fixed = np.setdiff1d(np.arange(80), cert["variable_rows"])
    np.testing.assert_array_equal(G[fixed], F[fixed])
    assert {t for _, t in forbidden} <= set(cert["variable_rows"].tolist())
    assert r.change == pytest.approx(np.linalg.norm(G - F)) and r.change > 0


def test_a_stopped_repair_is_an_error_with_the_status():
    from designer import SolverError, repair

    a, b, f, allowed = geometric(60, 4)
    d = design_topology(a, b, f, allowed_edges=allowed)
    with pytest.raises(SolverError, match="not done") as err:
        repair(a, b, d, _heavy_in_edges(d, 2), method="convex", time_limit=1e-6)
    assert err.value.details["status"] != "optimal"


def test_the_eigen_check_balances_a_deep_chain_exactly():
    """A chain 0 → 1 → … → 299 with ``Mᵢᵢ = −1``: one Jordan-like block, spectrum {0, −1}.

    The certificate (scale 4^depth) proves 0.75.  Arnoldi on the unscaled G
    returns pseudo-eigenvalues near −0.12 (a rounding-size perturbation of a
    199-long chain moves eigenvalues by ~(1e-16)^(1/n)); on the exactly similar
    D⁻¹GD (powers of two) the Ritz values stay in the certified half-plane.
    """
    from designer.verification import power_of_two_balance, sparse_problem1_verification

    n = 300
    i = np.arange(1, n)
    F = sp.csr_array(
        (np.r_[-np.ones(n - 1), np.ones(n - 1)], (np.r_[i, i], np.r_[i, i - 1])), shape=(n, n)
    )
    scale = 4.0 ** np.arange(n)
    D = power_of_two_balance(scale)
    assert D is not None and np.all(np.log2(D) == np.round(np.log2(D)))
    v, _, rate, lam = sparse_problem1_verification(
        np.zeros(n), np.ones(n), F, np.ones(n), 0, scale, is_real=True
    )
    assert v.converges and rate == pytest.approx(0.75, rel=1e-12)
    assert lam is not None and lam.real.max() <= -rate
    assert not any("contradicted" in note for note in v.notes)


def test_the_sparse_model_reports_an_iteration_limit():
    from designer.optimize.sparse_conic import solve_discs
    from designer.optimize.sparse_gershgorin import SparseEntries, depth_scaling

    a, b, f, allowed = geometric(40, 9)
    pairs = np.asarray(allowed)
    depth = sp.csgraph.shortest_path(
        sp.csr_array((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(40, 40)),
        indices=0, unweighted=True,
    ).astype(int)  # fmt: skip
    entries = SparseEntries.build(40, np.arange(1, 40), pairs[:, 0], pairs[:, 1], f,
                                  complex_model=True)  # fmt: skip
    common = {"objective": "gain", "reference": None, "fixed_norm2": 0.0, "max_gain": None}
    common["time_limit"] = 30.0
    x, stats, _ = solve_discs(entries, a, b, depth_scaling(f, depth, 0), 0.5, max_iter=2, **common)
    assert x is None and stats.status == "user_limit" and stats.iterations == 2
    x, stats, _ = solve_discs(entries, a, b, depth_scaling(f, depth, 0), 0.5, **common)
    assert x is not None and stats.status == "optimal"
