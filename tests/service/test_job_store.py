"""service.jobs.store: states move only forward, under concurrent writers from several processes."""

from __future__ import annotations

import multiprocessing
import os

import pytest

from service.jobs.store import IdempotencyConflict, JobStore, open_store


@pytest.fixture
def store(tmp_path) -> JobStore:
    return open_store(None, tmp_path)


def test_sqlite_file_in_data_dir_in_wal_mode(tmp_path, store):
    import sqlite3

    path = tmp_path / "jobs.sqlite3"
    assert path.exists()
    with sqlite3.connect(path) as db:
        assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert store.kind == "sqlite"
    with pytest.raises(ValueError, match="postgresql"):
        open_store("mysql://x", tmp_path)


def test_lifecycle_and_compact_storage(store):
    body = b'{"formation": [' + b"1.0, " * 5000 + b"1.0]}"
    job, created = store.submit("/v1/formations", body, time_limit=60, now=100.0)
    assert created and job.status == "queued" and job.attempt == 0
    assert store.body(job.id) == body
    claimed = store.claim("owner-a", now=101.0)
    assert claimed is not None and claimed.id == job.id and claimed.attempt == 1
    assert store.claim("owner-b") is None  # nothing else queued
    assert store.progress(job.id, 1, 0.5, "running")
    assert store.progress(job.id, 1, 0.2, "running")  # never backwards
    assert store.get(job.id).fraction == 0.5
    assert not store.progress(job.id, 2, 0.9, "running")  # not this attempt
    answer = b'{"x": [' + b"0.25, " * 20000 + b"0.5]}"
    assert store.finish(job.id, 1, status=200, media_type="application/json", answer=answer)
    assert not store.finish(job.id, 1, status=200, media_type="application/json", answer=b"{}")
    done = store.get(job.id)
    assert done.status == "succeeded" and done.fraction == 1.0 and done.result_size == len(answer)
    assert store.result(job.id) == (200, "application/json", answer)
    # compressed, not JSON text
    with store.backend.connect() as db:
        stored = db.execute("SELECT length(result), length(body) FROM jobs").fetchone()
    assert stored[0] < len(answer) / 10 and stored[1] < len(body) / 10


def test_idempotency(store):
    a, created_a = store.submit("/v1/assign", b"{}", time_limit=60, idempotency_key="k1")
    b, created_b = store.submit("/v1/assign", b"{}", time_limit=60, idempotency_key="k1")
    assert created_a and not created_b and a.id == b.id
    with pytest.raises(IdempotencyConflict):
        store.submit("/v1/assign", b'{"x": 1}', time_limit=60, idempotency_key="k1")
    assert len(store.page(limit=10)) == 1


def test_recover_requeues_then_fails_and_never_leaves_running(store):
    job, _ = store.submit("/v1/assign", b"{}", time_limit=60, max_attempts=2, now=0.0)
    store.claim("dead-server", now=1.0)
    assert store.recover(stale_after=10, now=5.0) == []  # still beating recently
    assert store.recover(stale_after=10, now=20.0) == [(job.id, "queued")]
    again = store.claim("new-server", now=21.0)
    assert again.attempt == 2
    # the first attempt's late answer is not taken
    assert not store.finish(job.id, 1, status=200, media_type="application/json", answer=b"{}")
    assert store.recover(stale_after=10, now=40.0) == [(job.id, "failed")]
    failed = store.get(job.id)
    assert failed.status == "failed" and "worker_lost" in failed.error


def test_cancel_release_expire_and_pages(store):
    ids = [store.submit("/v1/assign", b"{}", time_limit=60, now=float(i))[0].id for i in range(5)]
    assert store.request_cancel(ids[0]).status == "cancelled"
    running = store.claim("me")
    assert running.id == ids[1]  # the cancelled one is skipped, oldest first
    assert store.request_cancel(ids[1]).cancel_requested
    assert store.cancelled(ids[1], running.attempt)
    third = store.claim("me")
    assert store.release(third.id, third.attempt)
    assert store.get(third.id).status == "queued" and store.get(third.id).attempt == 0
    first = store.page(limit=2)
    assert [j.id for j in first] == [ids[4], ids[3]]
    second = store.page(limit=2, before=(first[-1].created, first[-1].id))
    assert [j.id for j in second] == [ids[2], ids[1]]
    assert [j.id for j in store.page(limit=10, status="cancelled")] == [ids[1], ids[0]]
    # finished jobs (cancelled at "now" = wall clock) expire after the ttl
    assert store.expire(ttl=1e9) == 0
    assert store.expire(ttl=-1.0) == 2
    assert store.get(ids[0]) is None and store.get(ids[2]) is not None


def _submit_many(path: str, worker: int, count: int, queue) -> None:
    store = open_store(None, path)
    ids = []
    for i in range(count):
        job, _ = store.submit("/v1/assign", f'{{"w": {worker}, "i": {i}}}'.encode(), time_limit=9)
        ids.append(job.id)
        # the same key from every process: one job only
        shared, _ = store.submit("/v1/assign", b"{}", time_limit=9, idempotency_key=f"same-{i}")
        ids.append("shared:" + shared.id)
    queue.put(ids)


def _claim_all(path: str, owner: str, queue) -> None:
    store = open_store(None, path)
    claimed = []
    while (job := store.claim(owner)) is not None:
        claimed.append(job.id)
        store.progress(job.id, job.attempt, 0.5, "running")
        store.finish(job.id, job.attempt, status=200, media_type="application/json", answer=b"{}")
    queue.put(claimed)


@pytest.mark.slow
def test_concurrent_writers_from_several_processes(tmp_path):
    open_store(None, tmp_path)
    ctx = multiprocessing.get_context("spawn")
    queue = ctx.Queue()
    procs = [ctx.Process(target=_submit_many, args=(str(tmp_path), w, 15, queue)) for w in range(4)]
    for p in procs:
        p.start()
    results = [queue.get(timeout=120) for _ in procs]
    for p in procs:
        p.join(timeout=60)
        assert p.exitcode == 0
    own = [i for ids in results for i in ids if not i.startswith("shared:")]
    shared = {tuple(i for i in ids if i.startswith("shared:")) for ids in results}
    assert len(set(own)) == 60
    assert len(shared) == 1  # every process got the same job for each key
    store = open_store(None, tmp_path)
    assert len(store.page(limit=200)) == 75
    # four processes claim at once: every job is run exactly once
    procs = [
        ctx.Process(target=_claim_all, args=(str(tmp_path), f"owner-{w}", queue)) for w in range(4)
    ]
    for p in procs:
        p.start()
    claimed = [queue.get(timeout=120) for _ in procs]
    for p in procs:
        p.join(timeout=60)
        assert p.exitcode == 0
    everything = [i for ids in claimed for i in ids]
    assert len(everything) == len(set(everything)) == 75
    assert all(j.status == "succeeded" and j.attempt == 1 for j in store.page(limit=200))


def test_postgres_through_the_same_interface():
    url = os.environ.get("FORMATION_TEST_DATABASE_URL", "")
    if not url.startswith("postgresql://"):
        pytest.skip("set FORMATION_TEST_DATABASE_URL=postgresql://… to test the Postgres store")
    pytest.importorskip("psycopg")
    store = open_store(url, ".")
    assert store.kind == "postgres"
    job, created = store.submit(
        "/v1/assign", b"{}", time_limit=60, idempotency_key=os.urandom(8).hex()
    )
    assert created
    claimed = store.claim("pg-owner")
    assert claimed is not None
    assert store.progress(claimed.id, claimed.attempt, 0.5, "running")
    assert store.finish(
        claimed.id, claimed.attempt, status=200, media_type="application/json", answer=b"{}"
    )
    assert store.result(claimed.id) == (200, "application/json", b"{}")
