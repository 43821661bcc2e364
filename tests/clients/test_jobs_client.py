"""Jobs from the clients: submit → Job, status, wait(progress=True), cancel, result (typed)."""

from __future__ import annotations

import asyncio
import io

import httpx
import numpy as np
import pytest

import formation_client as fc

AGENTS = (np.zeros(4), np.ones(4))
F = np.array([1.0, 2.0, 3.0, 4.0])


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.fixture
def jobs_client(client_for, tmp_path):
    return client_for(data_dir=str(tmp_path))


def _assert_same_design(a, b):
    assert type(a) is type(b)
    np.testing.assert_array_equal(np.asarray(a.eigenvalues), np.asarray(b.eigenvalues))
    assert a.raw.keys() == b.raw.keys()
    assert a.verification.converges == b.verification.converges


@pytest.mark.slow
def test_a_jobs_result_is_the_synchronous_methods_typed_answer(jobs_client):
    sync = jobs_client.formation(AGENTS, F)
    job = jobs_client.submit("formation", AGENTS, F)
    assert isinstance(job, fc.Job) and job.endpoint == "/v1/formations"
    screen = _Terminal()
    got = job.wait(progress=True, stream=screen)
    _assert_same_design(got, sync)
    gain = got.gain.toarray() if hasattr(got.gain, "toarray") else got.gain
    want = sync.gain.toarray() if hasattr(sync.gain, "toarray") else sync.gain
    np.testing.assert_array_equal(gain, want)
    status = job.status()
    assert status.status == "succeeded" and status.fraction == 1.0 and status.done
    drawn = screen.getvalue()
    assert "\r" in drawn and "100%" in drawn and drawn.endswith("\n")
    # found again by id, from another client: the same typed answer
    again = jobs_client.job(job.id)
    _assert_same_design(again.result(), sync)
    # and the job's id is a design id
    x0 = np.array([1.0, 0.0, -1.0, 2.0])
    by_id = jobs_client.simulate(job.id, x0, 4.0, samples=9)
    by_request = jobs_client.simulate(("/v1/formations", {"agents": {"a": [0.0] * 4,
                                       "b": [1.0] * 4}, "formation": F.tolist()}), x0, 4.0,
                                      samples=9)  # fmt: skip
    np.testing.assert_array_equal(by_id.trajectory.states, by_request.trajectory.states)


@pytest.mark.slow
def test_a_failed_job_raises_what_the_synchronous_call_raises(jobs_client):
    with pytest.raises(fc.FormationClientError) as sync:
        jobs_client.formation(AGENTS, F[:3])
    job = jobs_client.submit("formation", AGENTS, F[:3])
    with pytest.raises(type(sync.value)) as failed:
        job.wait()
    assert failed.value.status_code == sync.value.status_code
    assert job.status().status == "failed"


@pytest.mark.slow
def test_cancel_and_idempotent_submit(jobs_client):
    # a study of every set of up to 3 failed links of a 60-agent line: long enough to cancel
    request = ("/v1/formations", {"agents": {"a": [0.0] * 60, "b": [1.0] * 60},
               "formation": list(range(1, 61)), "topology": "line"})  # fmt: skip
    job = jobs_client.submit("link_failures", request, k=3, idempotency_key="study-1")
    again = jobs_client.submit("link_failures", request, k=3, idempotency_key="study-1")
    assert again.id == job.id
    with pytest.raises(fc.ConflictError):
        jobs_client.submit("link_failures", request, k=2, idempotency_key="study-1")
    job.cancel()
    for _ in range(200):
        if job.status().status == "cancelled":
            break
        asyncio.run(asyncio.sleep(0.1))
    assert job.last.status == "cancelled"
    with pytest.raises(fc.ConflictError) as err:
        job.result()
    assert err.value.code == "job_cancelled"
    slow = jobs_client.submit("link_failures", request, k=3)
    with pytest.raises(TimeoutError):  # not finished yet: wait gives up, the job goes on
        slow.wait(timeout=0.0)
    assert slow.cancel().status in ("cancelled", "running")


def test_submit_refuses_what_is_not_a_request(jobs_client):
    with pytest.raises(ValueError, match="not a client method"):
        jobs_client.submit("health")
    with pytest.raises(ValueError, match="not a client method"):
        jobs_client.submit("no_such_method", 1)


@pytest.mark.slow
def test_the_async_client_submits_and_waits(tmp_path):
    from service.main import create_app
    from service.settings import Settings

    app = create_app(Settings(data_dir=str(tmp_path)))

    async def main():
        async with fc.AsyncDesignerClient.local(app) as client:
            sync = await client.formation(AGENTS, F)
            job = await client.submit("/v1/formations", {"agents": {"a": [0.0] * 4,
                                      "b": [1.0] * 4}, "formation": F.tolist()})  # fmt: skip
            assert isinstance(job, fc.AsyncJob)
            return sync, await job.wait(), (await job.status()).status

    sync, got, status = asyncio.run(main())
    _assert_same_design(got, sync)
    assert status == "succeeded"


@pytest.mark.slow
def test_jobs_against_a_live_server(live_server):
    with fc.DesignerClient(live_server) as client:
        job = client.submit("formation", AGENTS, F)
        got = job.wait(timeout=120)
        _assert_same_design(got, client.formation(AGENTS, F))
        assert httpx.get(f"{live_server}/v1/jobs/{job.id}").json()["status"] == "succeeded"
