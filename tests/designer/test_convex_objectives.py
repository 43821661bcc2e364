"""The objectives of design_topology on the sparse certificate (docs/convex.md, issue 12 item 6).

Every claim is recomputed here from the returned gain: ``M f = 0``, the allowed
pattern, the spectrum (dense ``eig``), the links used and ``‖F‖_F``.
"""

from __future__ import annotations

import numpy as np
import pytest

from designer import InvalidInputError, design_topology
from tests.designer.test_optimize_sparse import dense, geometric, recomputed_margin

ALPHA = 0.5


def links_of(F) -> int:
    F = dense(F)
    return int(np.count_nonzero(F - np.diag(np.diag(F))))


@pytest.fixture(scope="module")
def instance():
    a, b, f, allowed = geometric(60, 17)
    base = design_topology(a, b, f, allowed_edges=allowed, certificate="sparse_gershgorin")
    assert base.extras["improved"] and base.verification.converges
    return a, b, f, allowed, base


def test_fewest_links_uses_no_more_links_than_the_smallest_gain_and_verifies(instance):
    a, b, f, allowed, base = instance
    d = design_topology(a, b, f, allowed_edges=allowed, objective="links")
    assert d.extras["certificate"]["kind"] == "sparse_gershgorin"  # auto chooses it
    assert d.extras["improved"] and d.verification.converges
    assert links_of(d.gain) == d.extras["links"] <= links_of(base.gain)
    # a follower needs one in-link at least: n − 1 is the floor
    assert d.extras["links"] >= 59
    assert recomputed_margin(a, b, d.gain, f, allowed) >= ALPHA * (1 - 1e-6)
    rounds = d.extras["certificate"]["rounds"]
    assert len(rounds) >= 3 and any(r.get("polish") for r in rounds)


def test_largest_rate_under_a_gain_bound_respects_the_bound(instance):
    a, b, f, allowed, base = instance
    bound = base.extras["gain_norm"]
    d = design_topology(a, b, f, allowed_edges=allowed, objective="margin", max_gain=bound,
                        certificate="sparse_gershgorin")  # fmt: skip
    assert d.extras["improved"] and d.verification.converges
    assert np.linalg.norm(dense(d.gain)) <= bound * (1 + 1e-6)
    rate = d.extras["certificate"]["certified_rate"]
    # the smallest-gain design is feasible under its own gain: at least its rate
    assert rate >= base.extras["certificate"]["certified_rate"] * (1 - 1e-5)
    assert recomputed_margin(a, b, d.gain, f, allowed) >= rate * (1 - 1e-6)
    # a larger budget certifies a faster rate
    faster = design_topology(a, b, f, allowed_edges=allowed, objective="margin",
                             max_gain=4 * bound, certificate="sparse_gershgorin")  # fmt: skip
    assert faster.extras["certificate"]["certified_rate"] > 1.5 * rate
    assert np.linalg.norm(dense(faster.gain)) <= 4 * bound * (1 + 1e-6)


def test_cheapest_links_are_no_dearer_than_the_smallest_gain_design(instance):
    a, b, f, allowed, base = instance
    rng = np.random.default_rng(5)
    cost = rng.uniform(0.1, 10.0, len(allowed))
    d = design_topology(a, b, f, allowed_edges=allowed, objective="cost", link_cost=cost)
    assert d.extras["improved"] and d.verification.converges
    assert recomputed_margin(a, b, d.gain, f, allowed) >= ALPHA * (1 - 1e-6)
    price = dict(zip(allowed, cost, strict=True))

    def weighted(F):
        F = dense(F)
        rows, cols = np.nonzero(F - np.diag(np.diag(F)))
        return sum(price[(int(j), int(i))] * abs(F[i, j]) for i, j in zip(rows, cols, strict=True))

    def used(F):
        F = dense(F)
        rows, cols = np.nonzero(F - np.diag(np.diag(F)))
        return sum(price[(int(j), int(i))] for i, j in zip(rows, cols, strict=True))

    # the smallest-gain design is feasible for the cost model (same start scaling)
    assert weighted(d.gain) <= weighted(base.gain) * (1 + 1e-5)
    assert d.extras["link_cost"] == pytest.approx(used(d.gain))
    # default costs: distances between the formation points
    near = design_topology(a, b, f, allowed_edges=allowed, objective="cost")
    assert near.verification.converges and near.extras["link_cost"] > 0


def test_objectives_are_validated_with_clear_errors(instance):
    a, b, f, allowed, _ = instance
    with pytest.raises(InvalidInputError, match="objective"):
        design_topology(a, b, f, allowed_edges=allowed, objective="fastest")
    with pytest.raises(InvalidInputError, match="one cost per allowed edge"):
        design_topology(a, b, f, allowed_edges=allowed, objective="cost", link_cost=[1.0, 2.0])
    with pytest.raises(InvalidInputError, match="nonnegative"):
        design_topology(a, b, f, allowed_edges=allowed, objective="cost",
                        link_cost=-np.ones(len(allowed)))  # fmt: skip
    with pytest.raises(InvalidInputError, match="objective 'cost' only"):
        design_topology(a, b, f, allowed_edges=allowed, link_cost=np.ones(len(allowed)))
    with pytest.raises(InvalidInputError, match="sparse_gershgorin"):
        design_topology(a, b, f, allowed_edges=allowed, objective="links", certificate="lyapunov")
    with pytest.raises(InvalidInputError, match="needs allowed_edges"):
        design_topology(a[:5], b[:5], f[:5], objective="cost", link_cost=np.ones(20))


def test_small_teams_get_the_sparse_objectives_too():
    a, b, f, allowed = geometric(12, 3, degree=5)
    d = design_topology(a, b, f, allowed_edges=allowed, objective="links")
    assert d.extras["certificate"]["kind"] == "sparse_gershgorin"
    assert d.verification.converges and d.extras["links"] >= 11
    assert recomputed_margin(a, b, d.gain, f, allowed) >= ALPHA * (1 - 1e-6)
