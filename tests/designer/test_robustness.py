"""designer.robustness: link failures checked against an independent dense computation."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

import designer
from designer import robustness
from designer.errors import InvalidInputError
from designer.robustness import STATUSES, failure_sets, link_failures, sweep


def _formation(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.exp(2j * np.pi * np.arange(n) / n) * (1 + 0.3 * rng.random(n)) + 0.1j


def _dense_loop(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """M = V diag(0, λ) V⁻¹ with V[:, 0] = f: a dense (one component) Problem 1 loop."""
    rng = np.random.default_rng(seed)
    f = _formation(n, seed)
    V = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    V[:, 0] = f
    lam = np.concatenate([[0.0], -1 - 2 * rng.random(n - 1) + 1j * rng.standard_normal(n - 1)])
    return V @ np.diag(lam) @ np.linalg.inv(V), f


def _independent(M, f, A, failed, tol=1e-9):
    """Status, distance and margin of one failure set by a dense eigen-solve and null_space."""
    Mp = np.array(M, dtype=complex)
    for s, t in failed:
        Mp[t, s] = 0.0 if A is None else A[t, s]
    values = np.linalg.eigvals(Mp)
    zero = tol * max(1.0, np.abs(M).max())
    is_zero = np.abs(values) <= 1e-7 * max(1.0, np.abs(M).max())
    rest = values[~is_zero]
    margin = -rest.real.max()
    if is_zero.sum() == 0:
        return ("to_origin" if margin > zero else "not_stable"), None, margin
    if is_zero.sum() > 1:
        return "zero_not_simple", None, margin
    if margin <= zero:
        return "not_stable", None, margin
    r = sla.null_space(Mp, rcond=1e-10)
    assert r.shape[1] == 1
    r = r[:, 0]
    distance = np.linalg.norm(f - r * np.vdot(r, f)) / np.linalg.norm(f)
    return "converges", distance, margin


def _check_against_dense(study, M, f, A=None):
    for index in range(study.sets.shape[0]):
        case = study.case(index)
        status, distance, margin = _independent(M, f, A, case["links"])
        assert case["status"] == status, case
        if status == "converges":
            assert case["distance"] == pytest.approx(distance, abs=1e-7)
            assert case["margin"] == pytest.approx(margin, rel=1e-6)
            assert case["residual"] < 1e-10


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_dense_loop_matches_independent_eigen_solve(seed):
    M, f = _dense_loop(6, seed)
    study = link_failures(M, f, k=2)
    assert study.nominal["status"] == "converges"
    assert study.nominal["distance"] < 1e-10
    assert study.links.shape == (30, 2)
    assert study.sets.shape == (30 + 435, 2)
    _check_against_dense(study, M, f)
    # a dense loop loses its zero eigenvalue when a link fails: the statuses are mixed
    assert study.counts()["converges"] < study.sets.shape[0]


def test_physical_coupling_stays_when_a_link_fails():
    rng = np.random.default_rng(5)
    n = 5
    M, f = _dense_loop(n, 5)
    A = np.where(rng.random((n, n)) < 0.3, rng.standard_normal((n, n)), 0.0)
    study = link_failures(M, f, A=A, k=1)
    # links are where the feedback M − A is nonzero
    assert study.links.shape[0] == int(np.count_nonzero(~np.eye(n, dtype=bool)))
    _check_against_dense(study, M, f, A)


def test_star_failures_drop_the_agents_off_the_root():
    n = 12
    f = _formation(n, 3)
    d = designer.formation(np.zeros(n), np.ones(n), f, topology="star")
    study = link_failures(d, k=2)
    assert study.counts() == {"converges": study.sets.shape[0], **dict.fromkeys(STATUSES[1:], 0)}
    for index in range(study.sets.shape[0]):
        lost = [t for s, t in study.failed_links(index)]
        assert all(s == 0 for s, _ in study.failed_links(index))
        # the new limit is f with the cut agents at 0: distance ‖f_lost‖ / ‖f‖
        expected = np.linalg.norm(f[lost]) / np.linalg.norm(f)
        assert study.distance[index] == pytest.approx(expected, rel=1e-12, abs=1e-15)
        assert study.margin[index] == pytest.approx(1.0)


def test_line_failure_cuts_the_tail_and_cycle_failure_loses_the_zero():
    n = 9
    f = _formation(n, 4)
    line = link_failures(designer.formation(np.zeros(n), np.ones(n), f, topology="line"))
    for index in range(n - 1):
        ((s, t),) = line.failed_links(index)
        assert s == t - 1
        expected = np.linalg.norm(f[t:]) / np.linalg.norm(f)
        assert line.distance[index] == pytest.approx(expected, rel=1e-9)
    cycle = link_failures(designer.formation(np.zeros(n), np.ones(n), f, topology="cycle"))
    assert cycle.counts()["to_origin"] == n
    M = designer.formation(np.zeros(n), np.ones(n), f, topology="cycle").closed_loop
    _check_against_dense(cycle, M.toarray(), f)


def test_dense_and_sparse_paths_agree(monkeypatch):
    n = 15
    rng = np.random.default_rng(7)
    f = _formation(n, 7)
    parent = np.array([-1] + [int(rng.integers(0, i)) for i in range(1, n)])
    tree = designer.formation(
        np.zeros(n),
        np.ones(n),
        f,
        topology="tree",
        parent=parent,
        eigenvalues=-1 - rng.random(n - 1),
    )
    M, g = _dense_loop(7, 9)
    dense = [link_failures(tree, k=2), link_failures(M, g, k=2)]
    monkeypatch.setattr(robustness, "DENSE_N", 0)
    sparse = [link_failures(tree, k=2), link_failures(M, g, k=2)]
    for a, b in zip(dense, sparse, strict=True):
        assert np.array_equal(a.status, b.status)
        np.testing.assert_allclose(a.distance, b.distance, atol=1e-9)
        np.testing.assert_allclose(a.margin, b.margin, rtol=1e-9)
    _check_against_dense(sparse[0], tree.closed_loop.toarray(), f)


def test_sample_and_progress():
    sets, total = failure_sets(30, 3, sample=200, seed=1)
    assert total == 30 + 435 + 4060
    assert sets.shape == (200, 3)
    assert len({tuple(row) for row in sets.tolist()}) == 200
    again, _ = failure_sets(30, 3, sample=200, seed=1)
    assert np.array_equal(sets, again)
    for row in sets:
        used = row[row >= 0]
        assert used.size >= 1 and len(set(used.tolist())) == used.size
    n = 31
    d = designer.formation(np.zeros(n), np.ones(n), _formation(n), topology="star")
    calls = []
    study = link_failures(
        d, k=3, sample=200, seed=1, chunk_size=16, progress=lambda a, b: calls.append((a, b))
    )
    assert study.sampled and study.total_sets == total
    assert [a for a, _ in calls] == sorted(a for a, _ in calls)
    assert calls[0] == (0, 200) and calls[-1] == (200, 200)


def test_summary_and_worst():
    M, f = _dense_loop(6, 0)
    study = link_failures(M, f, k=2)
    summary = study.summary()
    assert sum(summary["counts"].values()) == study.sets.shape[0]
    assert set(summary["by_size"]) == {1, 2}
    worst = study.worst(5)
    assert len(worst) == 5
    converging = study.status == 0
    if (~converging).any():
        assert worst[0]["status"] != "converges"
    else:
        assert worst[0]["distance"] == pytest.approx(np.nanmax(study.distance))


def test_bad_input():
    n = 6
    f = _formation(n)
    with pytest.raises(InvalidInputError, match="f"):
        link_failures(np.zeros((n, n)))
    with pytest.raises(InvalidInputError, match="no links"):
        link_failures(np.diag(-np.arange(n, dtype=float)), f)
    with pytest.raises(InvalidInputError, match="sample"):
        failure_sets(1000, 3)
    with pytest.raises(InvalidInputError, match="k must"):
        failure_sets(10, 0)
    rigid = designer.rigid_formation(np.zeros(n), np.ones(n), f, 1.0)
    with pytest.raises(InvalidInputError, match="scalable"):
        link_failures(rigid)


def test_sweep_over_topologies_and_margins():
    n = 8
    f = _formation(n)
    rows = sweep(
        np.zeros(n), np.ones(n), f, {"topology": ["star", "line", "cycle"], "margin": [0.5, 2.0]}
    )
    assert [r.parameters for r in rows][:2] == [
        {"topology": "star", "margin": 0.5},
        {"topology": "star", "margin": 2.0},
    ]
    by_topology = {}
    for row in rows:
        assert row.error is None
        by_topology.setdefault(row.parameters["topology"], []).append(row.summary)
    assert all(s["converging_fraction"] == 1.0 for s in by_topology["star"])
    assert all(s["converging_fraction"] == 0.0 for s in by_topology["cycle"])
    assert by_topology["star"][1]["margin"]["min"] == pytest.approx(2.0)
    # unstable eigenvalues are designed as asked, and no failure set converges
    unstable = sweep(
        np.zeros(n), np.ones(n), f, [{"topology": "star", "eigenvalues": [1.0] * (n - 1)}]
    )
    assert unstable[0].summary["counts"]["not_stable"] == n - 1
    # a design that cannot be built is a row with its error, not a stopped sweep
    g = f.copy()
    g[0] = 0
    bad = sweep(np.zeros(n), np.ones(n), g, [{"topology": "star"}, {"topology": "line"}])
    assert bad[0].summary is None and bad[0].error


def test_robustness_picture(tmp_path):
    from designer import plot

    M, f = _dense_loop(6, 1)
    study = link_failures(M, f, k=2)
    out = tmp_path / "robustness.png"
    fig = plot.robustness(study, f, path=out)
    assert out.stat().st_size > 10_000
    # one arrow per link on the left panel
    assert len(fig.axes[0].texts) == study.links.shape[0]
    with pytest.raises(InvalidInputError, match="points"):
        plot.robustness(study, f[:3])
