"""design_topology by groups (docs/convex.md, issue 12 item 7): every claim of the returned
design recomputed here — ``M f = 0``, the allowed pattern, the spectrum by a dense
eigen-solve — and the same answer on every engine (serial, process pool, Dask)."""

from __future__ import annotations

import numpy as np
import pytest

from designer import InfeasibleDesignError, InvalidInputError, design_topology
from tests.designer.test_optimize_sparse import dense, geometric, recomputed_margin

ALPHA = 0.5


@pytest.fixture(scope="module")
def team():
    return geometric(240, 31)


@pytest.fixture(scope="module")
def serial(team):
    a, b, f, allowed = team
    return design_topology(a, b, f, allowed_edges=allowed, group_size=60, engine="serial")


def test_design_by_groups_holds_on_the_returned_numbers(team, serial):
    a, b, f, allowed = team
    d = serial
    groups = d.extras["groups"]
    assert len(groups) >= 3 and sum(g["size"] for g in groups) == 240
    assert all(g["optimised"] and g["status"] == "optimal" for g in groups)
    assert d.extras["improved"] and d.verification.converges
    cert = d.extras["certificate"]
    assert cert["kind"] == "sparse_gershgorin" and cert["certified_rate"] >= ALPHA * (1 - 1e-6)
    # independent: M f = 0, pattern ⊆ allowed, dense eigenvalues right of nothing above −rate
    assert recomputed_margin(a, b, d.gain, f, allowed) >= cert["certified_rate"] * (1 - 1e-6)
    # the leader level: a leader listens to one agent, of its parent group
    F = dense(d.gain)
    member = np.empty(240, dtype=int)
    for g in groups:
        member[np.flatnonzero(_group_mask(d, g["group"]))] = g["group"]
    for g in groups[1:]:
        ell = g["leader"]
        sources = [j for j in np.flatnonzero(F[ell]) if j != ell]
        assert sources == [g["source"]] and member[g["source"]] == g["parent_group"]
    # every other link stays inside its group
    rows, cols = np.nonzero(F - np.diag(np.diag(F)))
    leaders = {g["leader"] for g in groups[1:]}
    assert all(member[i] == member[j] or i in leaders for i, j in zip(rows, cols, strict=True))
    assert d.extras["gain_norm"] < d.extras["start"]["gain_norm"]


def _group_mask(d, k):
    """Agents of group k, recomputed from the returned gain: the leader and whoever reaches
    it through links inside the group (followers only listen inside their group)."""
    groups = d.extras["groups"]
    F = dense(d.gain)
    n = F.shape[0]
    leaders = {g["leader"]: g["group"] for g in groups}
    label = np.full(n, -1)
    for ell, g in leaders.items():
        label[ell] = g
    changed = True
    while changed:
        changed = False
        for i in range(n):
            if label[i] >= 0:
                continue
            heard = [label[j] for j in np.flatnonzero(F[i]) if j != i and label[j] >= 0]
            if heard:
                label[i] = heard[0]
                changed = True
    return label == k


def test_process_pool_and_dask_give_the_serial_answer(team, serial):
    distributed = pytest.importorskip("distributed")
    a, b, f, allowed = team
    pooled = design_topology(a, b, f, allowed_edges=allowed, group_size=60)  # process pool
    np.testing.assert_allclose(dense(pooled.gain), dense(serial.gain), rtol=0, atol=1e-9)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None,
            scheduler_kwargs={"dashboard_address": ":0"},
        ) as cluster,
        distributed.Client(cluster) as client,
    ):  # fmt: skip
        on_dask = design_topology(a, b, f, allowed_edges=allowed, group_size=60, engine=client)
    np.testing.assert_allclose(dense(on_dask.gain), dense(serial.gain), rtol=0, atol=1e-9)
    assert on_dask.verification.converges and pooled.verification.converges


def test_caller_groups_and_their_errors():
    a, b, f, allowed = geometric(90, 8)
    root = 0
    # three groups by the first coordinate, each led by its agent nearest the root's side
    x = f.real
    cuts = np.quantile(x, [1 / 3, 2 / 3])
    label = np.searchsorted(cuts, x)
    groups = []
    for k in range(3):
        members = np.flatnonzero(label == k)
        groups.append(members[np.argsort(x[members])].tolist())
    root = groups[0][0]
    try:
        d = design_topology(a, b, f, allowed_edges=allowed, groups=groups, engine="serial")
    except InfeasibleDesignError as err:  # a random slab may be cut apart: then it says so
        assert err.details.get("nodes") or err.details.get("groups")
    else:
        assert d.extras["certificate"]["root"] == root
        assert d.verification.converges
        assert recomputed_margin(a, b, d.gain, f, allowed) >= ALPHA * (1 - 1e-6)
    with pytest.raises(InvalidInputError, match="not both"):
        design_topology(a, b, f, allowed_edges=allowed, groups=groups, group_size=30)
    with pytest.raises(InvalidInputError, match="objective 'gain'"):
        design_topology(a, b, f, allowed_edges=allowed, group_size=30, objective="links")
    with pytest.raises(InvalidInputError, match="partition"):
        design_topology(a, b, f, allowed_edges=allowed, groups=[list(range(80))])
    # a group whose leader hears only its own group: nothing to follow
    x = next(s_ for s_, t_ in allowed if t_ == 89)
    cut = [(s_, t_) for s_, t_ in allowed if t_ != 89 or s_ == x]
    rest = [0] + [i for i in range(1, 89) if i != x]
    with pytest.raises(InfeasibleDesignError, match="cannot follow|reaches no"):
        design_topology(a, b, f, allowed_edges=cut, groups=[rest, [89, x]])


def test_a_stopped_group_keeps_its_certified_start_and_says_so(team):
    a, b, f, allowed = team
    d = design_topology(a, b, f, allowed_edges=allowed, group_size=60, engine="serial",
                        time_limit=1e-6)  # fmt: skip
    assert d.extras["improved"] is False
    assert any(not g["optimised"] and g["status"] != "optimal" for g in d.extras["groups"])
    assert any("spanning-tree start" in note for note in d.verification.notes)
    assert d.verification.converges  # the starts are certified by the same discs
    assert recomputed_margin(a, b, d.gain, f, allowed) >= ALPHA * (1 - 1e-6)
