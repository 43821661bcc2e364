"""Convex designs and repairs on random instances, every claim recomputed at 40 digits.

For ``design_topology`` (both certificates ``auto`` picks) and
``repair(method="convex")``: the closed loop ``A + B F`` is formed exactly from
the returned double-precision numbers in mpmath, and ``M f``, the allowed
pattern and the spectrum (mpmath's own eigen-solver at 40 significant digits,
independent of LAPACK and ARPACK) are checked against what the result claims.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from designer import InfeasibleDesignError, design_topology, repair
from tests.designer.test_optimize_sparse import dense, geometric

DIGITS = 40


def exact_loop(a, b, F) -> mpmath.matrix:
    n = F.shape[0]
    M = mpmath.matrix(n, n)
    for i in range(n):
        for j in range(n):
            value = complex(F[i, j])
            if value or i == j:
                M[i, j] = mpmath.mpc(b[i]) * mpmath.mpc(value) + (a[i] if i == j else 0)
    return M


def check_claims(a, b, F, f, allowed, claimed_rate: float) -> None:
    """``M f = 0``, pattern ⊆ allowed, one eigenvalue 0 and the rest left of −claimed_rate."""
    mpmath.mp.dps = DIGITS
    F = dense(F)
    n = F.shape[0]
    rows, cols = np.nonzero(F - np.diag(np.diag(F)))
    assert set(zip(cols.tolist(), rows.tolist(), strict=True)) <= set(allowed)
    M = exact_loop(a, b, F)
    fm = mpmath.matrix([mpmath.mpc(complex(x)) for x in f])
    residual = mpmath.norm(M * fm) / (mpmath.norm(M) * mpmath.norm(fm))
    assert residual < mpmath.mpf("1e-12")
    lam = sorted(mpmath.eig(M, left=False, right=False), key=lambda z: -float(mpmath.re(z)))
    scale = max(abs(z) for z in lam)
    assert abs(lam[0]) <= mpmath.mpf("1e-10") * scale  # the formation's 0
    if n > 1:
        assert float(-mpmath.re(lam[1])) >= claimed_rate * (1 - 1e-9)


@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(6, 14),
    certificate=st.sampled_from(["auto", "sparse_gershgorin"]),
)
def test_designs_hold_at_40_digits(seed, n, certificate):
    a, b, f, allowed = geometric(n, seed, degree=4.5)
    d = design_topology(a, b, f, allowed_edges=allowed, certificate=certificate)
    assert d.verification.converges
    cert = d.extras["certificate"]
    rate = cert["certified_rate"] if certificate == "sparse_gershgorin" else d.verification.margin
    if d.extras["improved"]:
        assert cert["certified_rate"] >= 0.5 * (1 - 1e-6)
    check_claims(a, b, d.gain, f, allowed, min(rate, d.verification.margin))


@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(8, 14))
def test_convex_repairs_hold_at_40_digits(seed, n):
    a, b, f, allowed = geometric(n, seed, degree=5)
    d = design_topology(a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin")
    F = dense(d.gain)
    root = d.extras["certificate"]["root"]
    # the largest in-link of the agent with the most in-links (not the root)
    indeg = np.count_nonzero(F - np.diag(np.diag(F)), axis=1)
    indeg[root] = -1
    i = int(np.argmax(indeg))
    if indeg[i] < 2:
        return  # a tree: every link is needed, nothing to repair
    row = np.abs(F[i]).copy()
    row[i] = 0
    edge = (int(np.argmax(row)), i)
    try:
        r = repair(a, b, d, [edge], method="convex")
    except InfeasibleDesignError:
        return  # said so, no claim made
    assert r.verification.converges
    G = dense(r.gain)
    assert G[edge[1], edge[0]] == 0
    nominal = {(int(c), int(w)) for w, c in zip(*np.nonzero(F), strict=True) if w != c}
    check_claims(a, b, G, f, nominal, r.certificate["certified_rate"])
    assert r.change == pytest.approx(np.linalg.norm(G - F))
