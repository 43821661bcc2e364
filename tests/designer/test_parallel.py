"""designer.parallel.run_tasks: the same answers, in order, on every engine."""

from __future__ import annotations

import concurrent.futures as cf
import os

import pytest

from designer.errors import InvalidInputError
from designer.parallel import default_workers, run_tasks
from tests.designer import _tasks


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("distributed")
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
        yield client


def _recorder():
    calls: list[tuple[int, int]] = []
    return calls, lambda done, total: calls.append((done, total))


def _check_progress(calls, total):
    assert calls[0] == (0, total)
    dones = [d for d, _ in calls]
    assert dones == sorted(dones)
    assert calls[-1] == (total, total)
    assert all(t == total for _, t in calls)


def test_serial_in_order_with_progress():
    calls, progress = _recorder()
    assert run_tasks(_tasks.square, range(7), engine="serial", progress=progress) == [
        i * i for i in range(7)
    ]
    _check_progress(calls, 7)


def test_process_pool_in_order_in_other_processes():
    calls, progress = _recorder()
    out = run_tasks(_tasks.pid_and_square, list(range(9)), workers=2, progress=progress)
    assert [sq for _, sq in out] == [i * i for i in range(9)]
    assert os.getpid() not in {pid for pid, _ in out}
    _check_progress(calls, 9)


def test_given_executor_is_used_and_left_open():
    with cf.ThreadPoolExecutor(2) as pool:
        assert run_tasks(_tasks.square, [3, 1, 2], engine=pool) == [9, 1, 4]
        assert pool.submit(_tasks.square, 5).result() == 25


def test_weights_count_progress():
    calls, progress = _recorder()
    run_tasks(_tasks.square, [1, 2, 3], engine="serial", progress=progress, weights=[5, 0, 2])
    _check_progress(calls, 7)


@pytest.mark.parametrize("engine", ["serial", None], ids=["serial", "process-pool"])
def test_exception_keeps_class_and_names_item(engine):
    with pytest.raises(InvalidInputError, match="three") as info:
        run_tasks(_tasks.fail_on_three, range(6), engine=engine, workers=2)
    assert info.value.task_index == 3
    assert any("task 3 of 6" in note for note in info.value.__notes__)


def test_dask_client_same_as_process_pool(dask_client):
    items = list(range(20))
    calls, progress = _recorder()
    assert run_tasks(_tasks.square, items, engine=dask_client, progress=progress) == run_tasks(
        _tasks.square, items, workers=2
    )
    _check_progress(calls, 20)
    # equal items are separate tasks (pure=False), results still in order
    assert run_tasks(_tasks.square, [2, 2, 2], engine=dask_client) == [4, 4, 4]


def test_dask_scheduler_address(dask_client):
    address = dask_client.scheduler.address
    assert run_tasks(_tasks.square, [4, 5], engine=address) == [16, 25]


def test_dask_exception_names_item(dask_client):
    with pytest.raises(InvalidInputError) as info:
        run_tasks(_tasks.fail_on_three, range(6), engine=dask_client)
    assert info.value.task_index == 3


def test_bad_arguments():
    assert run_tasks(_tasks.square, [], engine="serial") == []
    with pytest.raises(InvalidInputError, match="unknown engine"):
        run_tasks(_tasks.square, [1], engine=42)
    with pytest.raises(InvalidInputError, match="workers"):
        run_tasks(_tasks.square, [1], workers=0)
    with pytest.raises(InvalidInputError, match="weights"):
        run_tasks(_tasks.square, [1, 2], weights=[1])
    assert 1 <= default_workers() <= 2


def test_dask_imported_only_when_used():
    import subprocess
    import sys

    code = (
        "import sys, designer; "
        "from designer.parallel import run_tasks; run_tasks(abs, [-1], engine='serial'); "
        "sys.exit(1 if 'distributed' in sys.modules or 'dask' in sys.modules else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
