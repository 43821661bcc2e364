"""A 200-agent study over every single and double link failure: Dask and the process pool agree."""

from __future__ import annotations

import numpy as np
import pytest

import designer
from designer.robustness import link_failures

distributed = pytest.importorskip("distributed")


@pytest.mark.slow
def test_every_double_failure_of_200_agents_same_on_dask_and_process_pool():
    n = 200
    rng = np.random.default_rng(11)
    f = np.exp(2j * np.pi * np.arange(n) / n) * (1 + 0.3 * rng.random(n))
    design = designer.formation(
        np.zeros(n), np.ones(n), f, topology="star", eigenvalues=-0.5 - rng.random(n - 1)
    )
    pool_progress: list[int] = []
    pool = link_failures(
        design, k=2, engine=None, workers=2, progress=lambda done, _: pool_progress.append(done)
    )
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=False,
            dashboard_address=None,
            # the scheduler's HTTP server (health, metrics) binds 8787 even without a
            # dashboard, and warns (an error here) when another run holds it
            scheduler_kwargs={"dashboard_address": ":0"},
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        dask_progress: list[int] = []
        on_dask = link_failures(
            design, k=2, engine=client, progress=lambda done, _: dask_progress.append(done)
        )
    total = 199 + 199 * 198 // 2
    assert pool.sets.shape == (total, 2) and on_dask.same_as(pool)
    for progress in (pool_progress, dask_progress):
        assert progress == sorted(progress) and progress[-1] == total
    # every cut agent drops to 0 and the rest keep their places: distance ‖f_cut‖ / ‖f‖
    cut = np.where(pool.sets >= 0, pool.links[pool.sets, 1], 0)
    expected = np.sqrt((np.abs(f[cut]) ** 2 * (pool.sets >= 0)).sum(axis=1)) / np.linalg.norm(f)
    assert pool.counts()["converges"] == total
    np.testing.assert_allclose(pool.distance, expected, rtol=1e-12)
    # a failure changes no eigenvalue of a star: the margin stays the design's
    np.testing.assert_allclose(pool.margin, design_margin(design), rtol=1e-12)


def design_margin(design) -> float:
    values = np.asarray(design.eigenvalues)
    return float(-values[np.abs(values) > 0].real.max())
