"""design_topology(certificate="lyapunov_diagonal") (docs/theory.md §5): a diagonal Lyapunov P.

Every claim is recomputed here from the returned gain alone: ``M = diag(a) +
diag(b) F``, ``M f = 0``, the allowed pattern, the root's zero row, the
Lyapunov inequality ``Gᴴ P + P G + 2 rate P ⪯ 0`` with the returned ``P`` by
``eigvalsh`` (with a rounding margin), and the spectrum by ``numpy.linalg.eigvals``
(independent of the certificate).  The sparse Gershgorin certificate runs on the
same instance for comparison (issue 12: "Lyapunov and Gershgorin both run").
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from designer import InvalidInputError, convex_repair, design_topology
from designer.optimize import lyapunov_diagonal
from designer.optimize.certificates import CERTIFICATES, choose
from designer.optimize.lyapunov_diagonal import lyapunov_rate
from tests.designer.test_optimize_sparse import geometric

ALPHA = 0.5


def dense(X):
    return X.toarray() if sp.issparse(X) else np.asarray(X)


def check_lyapunov_design(design, a, b, f, allowed, alpha):
    """The claims, recomputed from the gain: (rate by eigvalsh, spectral margin)."""
    n = a.size
    F = dense(design.gain)
    M = np.diag(a) + np.diag(b) @ F
    np.testing.assert_allclose(dense(design.closed_loop), M, atol=1e-12 * np.abs(M).max())
    assert np.linalg.norm(M @ f) <= 1e-9 * np.linalg.norm(M) * np.linalg.norm(f)
    rows, cols = np.nonzero((np.abs(F) > 0) & ~np.eye(n, dtype=bool))
    assert set(zip(cols.tolist(), rows.tolist(), strict=True)) <= set(allowed)
    cert = design.extras["certificate"]
    root = cert["root"]
    assert not np.any(np.delete(M[root], root))  # the root's row: only its (zero) diagonal
    assert abs(M[root, root]) <= 4e-16 * max(1.0, abs(a[root]))  # a_r + b_r (−a_r / b_r)
    keep = np.delete(np.arange(n), root)
    G = M[np.ix_(keep, keep)]
    p = np.asarray(cert["P"])[keep]
    assert np.all(p > 0)
    # G^H P + P G + 2 t P ⪯ 0  ⇔  λ_max(P^{-1/2}(G^H P + P G)P^{-1/2}) ≤ −2t
    s = np.sqrt(p)
    K = (s[:, None] * G) / s[None, :]
    top = float(np.linalg.eigvalsh(K + K.conj().T).max())
    margin_rounding = 1e-10 * np.abs(K).max() * n
    assert top + margin_rounding <= -2 * alpha * (1 - 1e-6)
    lam = np.linalg.eigvals(M)
    zero = int(np.argmin(np.abs(lam)))
    assert abs(lam[zero]) <= 1e-8 * np.abs(lam).max()
    spectral = float(-np.delete(lam, zero).real.max())
    assert spectral >= cert["certified_rate"] * (1 - 1e-6)  # the certificate is a lower bound
    return -top / 2, spectral


def test_both_certificates_run_on_a_60_agent_team_and_lyapunov_is_less_conservative():
    n = 60
    a, b, f, allowed = geometric(n, seed=3)
    lyap = design_topology(
        a, b, f.real, allowed_edges=allowed, alpha=ALPHA, certificate="lyapunov_diagonal",
        rounds=2,
    )  # fmt: skip
    gersh = design_topology(
        a, b, f.real, allowed_edges=allowed, alpha=ALPHA, certificate="sparse_gershgorin"
    )
    for design in (lyap, gersh):
        assert design.extras["improved"] is True
        assert design.verification.converges
        assert design.extras["gain_norm"] < design.extras["start"]["gain_norm"]
    cert = lyap.extras["certificate"]
    assert cert["kind"] == "lyapunov_diagonal" and cert["holds"]
    assert cert["certified_rate"] >= ALPHA * (1 - 1e-6)
    assert [r["round"] for r in cert["rounds"]] == [1, 2]
    assert all(r["certified_rate"] >= ALPHA * (1 - 1e-6) for r in cert["rounds"])
    rate, spectral = check_lyapunov_design(lyap, a, b, f.real, allowed, ALPHA)
    assert rate >= ALPHA * (1 - 1e-6) and spectral >= ALPHA * (1 - 1e-6)
    # the same rate for a smaller gain: P sees both directions of a pair of links
    assert lyap.extras["gain_norm"] < gersh.extras["gain_norm"]


def test_a_complex_formation_gets_a_complex_certified_design():
    n = 12
    a, b, f, allowed = geometric(n, seed=5)
    design = design_topology(
        a, b, f, allowed_edges=allowed, alpha=ALPHA, certificate="lyapunov_diagonal"
    )
    assert design.verification.converges and design.extras["improved"]
    assert np.iscomplexobj(design.gain)
    check_lyapunov_design(design, a, b, f, allowed, ALPHA)


def test_margin_objective_certifies_a_faster_rate_within_the_start_gain():
    n = 20
    a, b, f, allowed = geometric(n, seed=8)
    design = design_topology(
        a, b, f.real, allowed_edges=allowed, alpha=ALPHA, certificate="lyapunov_diagonal",
        objective="margin",
    )  # fmt: skip
    assert design.verification.converges
    rate = design.extras["certificate"]["certified_rate"]
    assert rate > ALPHA  # the start's tree decays at 2α: within its gain there is room
    assert design.extras["gain_norm"] <= design.extras["start"]["gain_norm"] * (1 + 1e-6)
    check_lyapunov_design(design, a, b, f.real, allowed, rate * (1 - 1e-6))


@settings(max_examples=10, deadline=None)
@given(st.integers(5, 25), st.integers(0, 2**32 - 1))
def test_random_teams_are_certified_on_their_returned_numbers(n, seed):
    a, b, f, allowed = geometric(n, seed=seed)
    design = design_topology(
        a, b, f.real, allowed_edges=allowed, alpha=ALPHA, certificate="lyapunov_diagonal"
    )
    if design.extras["improved"]:
        check_lyapunov_design(design, a, b, f.real, allowed, ALPHA)
    else:  # the start, said so
        assert any("improved: False" in note for note in design.verification.notes)


def test_lyapunov_rate_refuses_what_it_cannot_prove():
    rng = np.random.default_rng(2)
    n = 6
    G = -np.eye(n - 1) * 2 + 0.1 * rng.standard_normal((n - 1, n - 1))
    M = np.zeros((n, n))
    M[1:, 1:] = G
    M[1:, 0] = -G.sum(axis=1)  # M 1 = 0
    E = sp.csr_array((n, n))
    p = np.ones(n)
    rate = lyapunov_rate(sp.csr_array(M), 0, p, E)
    expected = -np.linalg.eigvalsh(G + G.T).max() / 2
    assert rate == pytest.approx(expected, rel=1e-9) and rate <= expected
    # the root's row is not zero: the block structure {0} ∪ spec(G) does not hold
    M_bad = M.copy()
    M_bad[0, 1] = 0.1
    assert lyapunov_rate(sp.csr_array(M_bad), 0, p, E) == -np.inf
    # an unstable mode: no positive rate
    M_up = M.copy()
    M_up[2, 2] = 0.5
    assert lyapunov_rate(sp.csr_array(M_up), 0, p, E) < 0
    # a rounding bound as large as the margin removes the certificate
    assert lyapunov_rate(sp.csr_array(M), 0, p, sp.csr_array(np.full((n, n), 1.0))) < 0


def test_the_sparse_rate_test_agrees_with_eigvalsh(monkeypatch):
    n = 30
    a, b, f, allowed = geometric(n, seed=4)
    design = design_topology(
        a, b, f.real, allowed_edges=allowed, alpha=ALPHA, certificate="lyapunov_diagonal"
    )
    cert = design.extras["certificate"]
    M = sp.csr_array(dense(design.closed_loop))
    E = sp.csr_array(1e-16 * abs(M))
    dense_rate = lyapunov_rate(M, cert["root"], cert["P"], E)
    monkeypatch.setattr(lyapunov_diagonal, "DENSE_RATE_AGENTS", 0)  # the M-matrix test
    assert lyapunov_rate(M, cert["root"], cert["P"], E, alpha=ALPHA) == ALPHA
    too_fast = dense_rate * 1.01
    assert lyapunov_rate(M, cert["root"], cert["P"], E, alpha=too_fast) == -np.inf


def test_registry_and_errors():
    kind = CERTIFICATES["lyapunov_diagonal"]
    assert kind.sparse and kind.needs_diagonal_agents and kind.describe()["model"] == "socp"
    assert choose("lyapunov_diagonal", 10, True) is kind
    n = 4
    with pytest.raises(InvalidInputError, match="certificate"):
        # convex_repair does not offer it (yet): said, not replaced by another certificate
        convex_repair(np.zeros(n), np.ones(n), -np.eye(n), np.ones(n), [],
                      certificate="lyapunov_diagonal")  # fmt: skip
    A = np.eye(n) + np.diag(np.ones(n - 1), 1)
    with pytest.raises(InvalidInputError, match="scalar inputs"):
        design_topology(A, np.eye(n), np.ones(n), certificate="lyapunov_diagonal")
