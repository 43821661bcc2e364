"""Bodies parsed in a decoder process give exactly what the thread path gives."""

from __future__ import annotations

import json
import threading
import time

import anyio
import numpy as np
import pytest

from service.body import BodyDecoder, _DecoderProcess
from service.decoding import JsonBodyError, parse, parse_and_pack
from service.examples import EXAMPLES
from service.settings import Settings

from .helpers import as_binary, decode

SQUARE = next(e for e in EXAMPLES if e.name == "square").body


def test_pack_turns_long_lists_and_binary_into_arrays():
    values = list(range(100))
    status, doc = parse_and_pack(
        b'{"x": %s, "short": [1, 2], "y": %s, "ragged": %s}'
        % (
            str(values).encode(),
            str(as_binary(np.arange(3.0), "float64")).replace("'", '"').encode(),
            str([[1, 2]] * 40 + [[1]] * 40).encode(),
        )
    )
    assert status == "ok"
    assert isinstance(doc["x"], np.ndarray) and doc["x"].tolist() == values
    assert doc["short"] == [1, 2]
    assert isinstance(doc["y"], np.ndarray) and doc["y"].tolist() == [0.0, 1.0, 2.0]
    assert isinstance(doc["ragged"], list)  # left for the validators to reject
    assert parse_and_pack(b'{"x": [1,') == ("json_error", ("unexpected end of data", 9))


def test_decoder_process_parses_and_stops():
    decoder = BodyDecoder(Settings(process_decode_bytes=10))

    async def run():
        doc = await decoder.parse(b'{"a": [' + b"1.5," * 99 + b"2.5]}")
        with pytest.raises(JsonBodyError) as info:
            await decoder.parse(b'{"a": [1, 2, 3, 4, 5, 6]]}')
        return doc, info.value.position

    try:
        doc, position = anyio.run(run)
        assert doc["a"].shape == (100,) and doc["a"][-1] == 2.5
        assert position == 24
        workers = list(decoder._all)
        assert len(workers) == 1 and workers[0].is_alive()
    finally:
        decoder.close()
    assert not workers[0].is_alive()


N = 70  # above the packing threshold (64 entries) of the decoder process


def _bodies() -> dict[str, tuple[str, dict]]:
    """One body per kind of array the decoder packs, each with arrays of N ≥ 64 entries."""
    rng = np.random.default_rng(4)
    a = rng.uniform(-1.0, 1.0, N)
    b = rng.uniform(0.5, 2.0, N)
    V = np.eye(N) + np.diag(0.3 * rng.standard_normal(N - 1), 1)
    Vc = V + 1j * np.diag(0.2 * rng.standard_normal(N - 1), 1)
    lam = -1.0 - np.arange(N) / N
    theta = 2 * np.pi * np.arange(N) / N
    f = {"re": np.cos(theta).tolist(), "im": np.sin(theta).tolist()}
    agents = {"a": a.tolist(), "b": b.tolist()}
    idx = list(range(N))
    return {
        "float lists": (
            "/v1/assign",
            {"A": np.diag(a).tolist(), "B": np.eye(N).tolist(), "eigenvalues": lam.tolist(),
             "eigenvectors": V.tolist()},
        ),
        "int lists and block_sizes": (
            "/v1/assign",
            {"A": np.zeros((N, N), int).tolist(), "B": np.eye(N, dtype=int).tolist(),
             "eigenvalues": list(range(-1, -N - 1, -1)),
             "eigenvectors": (np.eye(N, dtype=int) + np.eye(N, k=1, dtype=int)).tolist(),
             "block_sizes": [1] * N},
        ),
        "re/im": (
            "/v1/assign",
            {"A": np.diag(a).tolist(), "B": np.eye(N).tolist(),
             "eigenvalues": {"re": lam.tolist(), "im": [0.0] * N},
             "eigenvectors": {"re": Vc.real.tolist(), "im": Vc.imag.tolist()}},
        ),
        "binary": (
            "/v1/assign",
            {"A": as_binary(np.diag(a), "float64"), "B": as_binary(np.eye(N), "float64"),
             "eigenvalues": as_binary(lam, "float64"), "eigenvectors": as_binary(Vc),
             "encoding": "base64"},
        ),
        "coo row/col": (
            "/v1/assign",
            {"A": {"format": "coo", "shape": [N, N], "row": idx, "col": idx, "re": a.tolist()},
             "B": {"format": "coo", "shape": [N, N], "row": idx, "col": idx, "re": [1.0] * N},
             "eigenvalues": lam.tolist(), "eigenvectors": V.tolist()},
        ),
        "formation re/im": ("/v1/formations", {"agents": agents, "formation": f}),
        "tree parent": (
            "/v1/formations",
            {"agents": agents, "formation": f, "topology": "tree",
             "parent": [-1] + [(i - 1) // 2 for i in range(1, N)]},
        ),
        "custom block_sizes": (
            "/v1/formations",
            {"agents": agents, "formation": np.ones(N).tolist(), "topology": "custom",
             "eigenvalues": np.concatenate(([0.0], lam[1:])).tolist(),
             "eigenvectors": np.column_stack((np.ones(N), np.eye(N)[:, 1:])).tolist(),
             "block_sizes": [1] * N},
        ),
        "hierarchical groups": (
            "/v1/hierarchical",
            {"agents": {"a": np.tile(a, 2).tolist(), "b": np.tile(b, 2).tolist()},
             "formation": {"re": np.tile(f["re"], 2).tolist(),
                           "im": (np.tile(f["im"], 2) + 2.0).tolist()},
             "groups": [list(range(N)), list(range(N, 2 * N))]},
        ),
        "simulate design.body": (
            "/v1/simulate",
            {"design": {"endpoint": "/v1/formations", "body": {"agents": agents, "formation": f}},
             "x0": {"re": rng.standard_normal(N).tolist(), "im": rng.standard_normal(N).tolist()},
             "t_final": 2.0, "samples": 5},
        ),
    }  # fmt: skip


BODIES = _bodies()


@pytest.fixture(scope="module")
def paths():
    """Two apps, started once: every body above 100 bytes through a decoder process, or none."""
    from fastapi.testclient import TestClient

    from service.main import create_app

    with (
        TestClient(create_app(Settings(process_decode_bytes=100))) as via_process,
        TestClient(create_app(Settings(process_decode_bytes=0))) as via_thread,
    ):
        yield via_process, via_thread


@pytest.mark.parametrize("kind", sorted(BODIES))
def test_endpoint_answers_the_same_through_the_decoder_process(paths, kind):
    via_process, via_thread = paths
    endpoint, body = BODIES[kind]
    content = json.dumps(body).encode()
    assert len(content) > 100
    headers = {"content-type": "application/json"}
    reference = via_thread.post(endpoint, content=content, headers=headers)
    assert reference.status_code == 200, reference.text
    r = via_process.post(endpoint, content=content, headers=headers)
    assert r.status_code == 200, r.text
    assert r.json() == reference.json()
    (decoder,) = via_process.app.state.decoder._all  # the process path was taken, and lives
    assert decoder.is_alive() and via_thread.app.state.decoder._all == set()


def _coo(row: list, col: list) -> dict:
    return {"format": "coo", "shape": [N, N], "row": row, "col": col, "re": [1.0] * len(row)}


#: kind: (body, status) — the same status and the same answer through both paths
ODD = {
    "not JSON": (b'{"A": ' + b"[0," * 60, 422),
    "ragged": (dict(SQUARE, A=[[0.0] * 4] * 3 + [[0.0] * 3] * 70), 422),
    "a boolean among numbers": (dict(SQUARE, eigenvalues=[0.0] * 70 + [True]), 422),
    "a boolean row": (dict(SQUARE, A=[[0.0] * 70] * 69 + [[False] * 70]), 422),
    "index 2**63": ({**BODIES["coo row/col"][1], "A": _coo([0] * 69 + [2**63], [0] * 70)}, 422),
    "index 2**64": ({**BODIES["coo row/col"][1], "A": _coo([0] * 69 + [2**64], [0] * 70)}, 422),
    "negative index": ({**BODIES["coo row/col"][1], "A": _coo([0] * 69 + [-1], [0] * 70)}, 422),
    "integral float index": ({**BODIES["coo row/col"][1], "A": _coo(list(range(69)) + [69.0],
                                                                    list(range(N)))}, 200),
    "strings": (dict(SQUARE, eigenvalues=["0"] * 70), 422),
}  # fmt: skip


@pytest.mark.parametrize("kind", sorted(ODD))
def test_odd_bodies_are_answered_the_same_through_the_decoder_process(paths, kind):
    via_process, via_thread = paths
    body, status = ODD[kind]
    content = body if isinstance(body, bytes) else json.dumps(body).encode()
    headers = {"content-type": "application/json"}
    expected = via_thread.post("/v1/assign", content=content, headers=headers)
    assert expected.status_code == status, expected.text
    r = via_process.post("/v1/assign", content=content, headers=headers)
    assert r.status_code == status
    assert r.json() == expected.json()


def test_a_fraction_among_integers_is_refused_through_both_paths(paths):
    """numpy makes one float array of ``[1, …, 1, 1.5]``: refused too, though the decoder path
    may report every entry (its list arrived as floats) where the thread path names the last.
    (``1.0`` is an integer in JSON Schema, and accepted.)"""
    endpoint, body = BODIES["int lists and block_sizes"]
    content = json.dumps({**body, "block_sizes": [1] * (N - 1) + [1.5]}).encode()
    headers = {"content-type": "application/json"}
    for c in paths:
        r = c.post(endpoint, content=content, headers=headers)
        assert r.status_code == 422
        locs = [tuple(e["loc"]) for e in r.json()["detail"]]
        assert ("body", "block_sizes", N - 1) in locs
        assert all(loc[:2] == ("body", "block_sizes") for loc in locs)


def test_decoder_module_stays_light():
    """The decoder process imports service.decoding: numpy and orjson only."""
    import subprocess
    import sys

    code = (
        "import sys, service.decoding; "
        "bad = [m for m in ('fastapi', 'starlette', 'pydantic', 'designer', 'scipy') "
        "if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_lists_of_index_lists_survive_the_decoder_process(make_client):
    """Rectangular integer lists arrive as 2-D arrays from the decoder; groups still validate."""
    n = 130
    body = {
        "agents": {"a": [0.0] * n, "b": [1.0] * n},
        "formation": {"re": [float(k + 1) for k in range(n)], "im": [0.0] * n},
        "groups": [[2 * k, 2 * k + 1] for k in range(n // 2)],
    }
    via_process = make_client(process_decode_bytes=100)
    r = via_process.post("/v1/hierarchical", json=body)
    assert r.status_code == 200, r.text
    assert r.json()["structure"]["groups"] == body["groups"]


# --------------------------------------------------------------------------- robustness


def _deep(depth: int) -> bytes:
    return b'{"pad": "' + b"x" * 200 + b'", "A": ' + b"[" * depth + b"]" * depth + b"}"


def _same(a: object, b: object) -> bool:
    """``a == b`` for documents deeper than Python's recursion limit (== recurses)."""
    stack = [(a, b)]
    while stack:
        x, y = stack.pop()
        if isinstance(x, dict) and isinstance(y, dict):
            if x.keys() != y.keys():
                return False
            stack += [(x[k], y[k]) for k in x]
        elif isinstance(x, list) and isinstance(y, list):
            if len(x) != len(y):
                return False
            stack += list(zip(x, y, strict=True))
        elif type(x) is not type(y) or x != y:
            return False
    return True


def test_deep_nesting_leaves_the_decoder_process_alive_and_answers_as_the_thread():
    """orjson accepts 1024 levels; packing and pickling them back must not kill the process."""
    decoder = BodyDecoder(Settings(process_decode_bytes=100))
    try:
        for depth in (999, 1023):  # 1024 levels with the outer object
            doc = anyio.run(decoder.parse, _deep(depth))
            assert _same(doc, parse(_deep(depth)))
            (worker,) = decoder._all  # the same process answered both: none was discarded
            assert worker.is_alive()
        with pytest.raises(JsonBodyError, match="depth"):  # orjson's own limit, as in a thread
            anyio.run(decoder.parse, _deep(1024))
        assert decoder._all == {worker} and worker.is_alive()
    finally:
        decoder.close()


def test_the_decoder_process_logs_no_traceback():
    """Run ``python -m service.decoding`` on deep bodies: one answer each, nothing on stderr."""
    import pickle
    import subprocess
    import sys

    from service.decoding import HEADER

    bodies = [_deep(1023), b'{"x": [1,', _deep(3)]
    stream = b"".join(HEADER.pack(len(b)) + b for b in bodies)
    result = subprocess.run(
        [sys.executable, "-m", "service.decoding"], input=stream, capture_output=True, timeout=60
    )
    assert result.returncode == 0 and result.stderr == b""
    out, replies = result.stdout, []
    while out:
        (size,) = HEADER.unpack(out[: HEADER.size])
        replies.append(pickle.loads(out[HEADER.size : HEADER.size + size]))
        out = out[HEADER.size + size :]
    assert [status for status, _ in replies] == ["ok", "json_error", "ok"]
    assert _same(replies[0][1], parse(bodies[0]))


def test_a_failure_inside_the_decoder_is_one_log_line_and_the_process_goes_on(monkeypatch, capsys):
    """Any exception on one body: a ``failed`` reply (parsed in a thread instead), no traceback."""
    import io
    import pickle

    import service.decoding as decoding

    def broken(raw: bytes) -> tuple[str, object]:
        if b"boom" in raw:
            raise MemoryError("no room for /secret/path")
        return "ok", parse(raw)

    monkeypatch.setattr(decoding, "parse_and_pack", broken)
    bodies = [b'{"boom": 1}', b'{"a": 1}']
    stdin = io.BytesIO(b"".join(decoding.HEADER.pack(len(b)) + b for b in bodies))
    stdout = io.BytesIO()
    decoding.serve(stdin, stdout)
    out, replies = stdout.getvalue(), []
    while out:
        (size,) = decoding.HEADER.unpack(out[: decoding.HEADER.size])
        replies.append(pickle.loads(out[decoding.HEADER.size : decoding.HEADER.size + size]))
        out = out[decoding.HEADER.size + size :]
    assert replies == [("failed", "MemoryError"), ("ok", {"a": 1})]
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and "/secret" not in err
    assert "MemoryError" in err and "11 bytes" in err


def test_a_failed_decoder_reply_is_parsed_in_a_thread(monkeypatch, caplog):
    decoder = BodyDecoder(Settings(process_decode_bytes=10))
    monkeypatch.setattr(
        "service.body._DecoderProcess.call", lambda self, chunks: ("failed", "MemoryError")
    )
    try:
        with caplog.at_level("WARNING", logger="service.requests"):
            doc = anyio.run(decoder.parse, b'{"a": [1, 2, 3]}')
        assert doc == {"a": [1, 2, 3]}
        assert len(decoder._all) == 1  # the process is kept: it failed on this body only
        (record,) = [r for r in caplog.records if "decoder" in r.getMessage()]
        assert "MemoryError" in record.getMessage() and "parsed in a thread" in record.getMessage()
    finally:
        decoder.close()


def _waiter(decoder: BodyDecoder, chunks: list[bytes]) -> tuple[threading.Thread, dict]:
    out: dict = {}

    def run() -> None:
        try:
            out["result"] = decoder._in_process(chunks)
        except BaseException as err:  # noqa: BLE001 - reported by the test
            out["error"] = err

    thread = threading.Thread(target=run, daemon=True)  # daemon: a hang must not block exit
    thread.start()
    return thread, out


def test_a_request_waiting_for_a_decoder_that_dies_is_answered():
    decoder = BodyDecoder(Settings(process_decode_bytes=10, decode_workers=1))
    try:
        busy = decoder._acquire()  # the only decoder, taken by a first request
        assert busy is not None
        thread, out = _waiter(decoder, [b'{"a": [1.5, 2.5]}'])
        thread.join(0.3)
        assert thread.is_alive()  # waiting for the only decoder
        busy._process.kill()
        with pytest.raises((EOFError, OSError)):
            busy.call([b"{}"])
        decoder._discard(busy)  # what _in_process does with a dead decoder
        thread.join(10)
        assert not thread.is_alive(), "the waiting request was never woken"
        assert out == {"result": ("ok", {"a": [1.5, 2.5]})}  # a fresh decoder took it
    finally:
        decoder.close()


def test_a_request_waiting_for_a_decoder_at_shutdown_is_parsed_in_a_thread():
    decoder = BodyDecoder(Settings(process_decode_bytes=10, decode_workers=1))
    busy = decoder._acquire()
    assert busy is not None
    thread, out = _waiter(decoder, [b'{"a": 1}'])
    thread.join(0.3)
    assert thread.is_alive()
    decoder.close()
    thread.join(10)
    assert not thread.is_alive(), "close() did not wake the waiting request"
    assert out == {"result": None}  # None: the caller parses in a thread
    decoder._release(busy)  # the first request ends after the shutdown: its decoder stops
    assert not busy.is_alive()


def test_after_close_no_decoder_is_handed_out():
    decoder = BodyDecoder(Settings(process_decode_bytes=10))
    anyio.run(decoder.parse, b'{"a": [1, 2, 3]}')  # one decoder, now idle
    (worker,) = decoder._all
    decoder.close()
    assert not worker.is_alive()
    assert anyio.run(decoder.parse, b'{"a": [1, 2, 4]}') == {"a": [1, 2, 4]}  # in a thread
    assert decoder._all == set()  # and no decoder was started after the shutdown


def test_a_decoder_pipe_closed_under_a_request_is_not_a_server_error(monkeypatch):
    decoder = BodyDecoder(Settings(process_decode_bytes=10))

    def closed(self, chunks):
        raise ValueError("write to closed file")

    monkeypatch.setattr("service.body._DecoderProcess.call", closed)
    try:
        assert anyio.run(decoder.parse, b'{"a": [1, 2, 3]}') == {"a": [1, 2, 3]}
        assert decoder._all == set()  # discarded
    finally:
        decoder.close()


def test_a_request_behind_a_deep_body_is_answered(make_client, monkeypatch):
    """The review's scenario: one decoder, a large deeply nested body, then a normal one."""
    c = make_client(process_decode_bytes=1024, decode_workers=1)
    bad = b'{"pad": %s, "A": %s}' % (json.dumps([0.5] * 3000).encode(), b"[" * 999 + b"]" * 999)
    good = json.dumps(SQUARE, indent=64).encode()  # over 1024 bytes: through the decoder too
    assert len(good) > 1024
    in_decoder = threading.Event()
    call = _DecoderProcess.call

    def slow_call(self, chunks):
        if sum(map(len, chunks)) == len(bad):
            in_decoder.set()
            time.sleep(0.5)  # not a bound: lets the second request queue for the decoder
        return call(self, chunks)

    monkeypatch.setattr(_DecoderProcess, "call", slow_call)
    results: dict[str, object] = {}

    def send(name: str, body: bytes) -> None:
        r = c.post("/v1/assign", content=body, headers={"content-type": "application/json"})
        results[name] = (r.status_code, r.json())

    first = threading.Thread(target=send, args=("bad", bad), daemon=True)
    second = threading.Thread(target=send, args=("good", good), daemon=True)
    first.start()
    assert in_decoder.wait(30)
    second.start()
    first.join(60)
    second.join(60)
    assert not first.is_alive() and not second.is_alive(), "a request hangs"
    status, answer = results["bad"]
    assert status == 422 and "rectangular" in str(answer)
    status, answer = results["good"]
    assert status == 200, answer
    reference = c.post("/v1/assign", json=SQUARE).json()
    np.testing.assert_array_equal(decode(answer["gain"]), decode(reference["gain"]))


@pytest.mark.parametrize("threshold", [1000, 0], ids=["decoder process", "thread"])
def test_the_event_loop_serves_other_requests_while_a_large_body_is_parsed_and_solved(
    make_client, monkeypatch, threshold
):
    """Causal, not timed: the large request's parse and its validation + design each wait
    until a /health request has been answered.  Were either done on the event loop, /health
    could not be served meanwhile and the wait would run out (recorded as a failure)."""
    import service.body as body_module
    from service.body import ParsedBody

    c = make_client(process_decode_bytes=threshold)
    endpoint, body = BODIES["float lists"]
    content = json.dumps(body).encode()
    assert len(content) > max(threshold, body_module.LOOP_PARSE_BYTES)
    stages = ("parse", "solve")
    started = {s: threading.Event() for s in stages}
    served = {s: threading.Event() for s in stages}
    waited: dict[str, bool] = {}

    def hold(stage: str) -> None:
        started[stage].set()
        waited[stage] = served[stage].wait(10)  # False: /health was not answered meanwhile

    def wrap(stage: str, function):
        def wrapper(*args, **kwargs):
            hold(stage)
            return function(*args, **kwargs)

        return wrapper

    if threshold:
        monkeypatch.setattr(_DecoderProcess, "call", wrap("parse", _DecoderProcess.call))
    else:
        monkeypatch.setattr(body_module, "parse", wrap("parse", body_module.parse))
    monkeypatch.setattr(ParsedBody, "validate", wrap("solve", ParsedBody.validate))
    result: dict[str, object] = {}

    def send() -> None:
        r = c.post(endpoint, content=content, headers={"content-type": "application/json"})
        result["status"] = r.status_code

    large = threading.Thread(target=send, daemon=True)
    large.start()
    for stage in stages:
        assert started[stage].wait(30), f"the large request never reached its {stage}"
        assert c.get("/health").status_code == 200
        served[stage].set()
    large.join(30)
    assert not large.is_alive() and result["status"] == 200
    assert waited == {"parse": True, "solve": True}
