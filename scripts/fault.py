"""``make fault``: scripted fault checks against a real uvicorn (issue 8, item 4).

Each check starts its own server on a free 127.0.0.1 port, injects one fault,
and says what it measured; a wrong behaviour fails the check.  Every wait is
bounded, so the whole run ends by itself (a few minutes on a loaded 2-core
machine).  Linux only (processes are read from ``/proc``).

1. ``sigkill-worker`` — 2 workers; SIGKILL the worker that is solving a
   request: that request fails fast (no hang), every request started after
   the kill is answered, the supervisor starts a new worker, nothing is
   orphaned.
2. ``client-disconnect`` — 1 worker; clients that hang up mid-upload,
   mid-computation and before reading a large answer: the server keeps
   serving and its open files, threads and decoder processes come back to
   where they were.
3. ``convex-time-limit`` — a convex repair (n = 24) on 1 worker, first with
   the default limit (200, certified; its time is the reference), then with
   ``FORMATION_CONVEX_TIME_LIMIT=0.001``: answered 422 problem+json with
   ``code: solver_failed`` and solver status ``user_limit`` in less than half
   the reference time (the limit stops the iterations, not cvxpy's set-up),
   ``/health`` answered within 0.5 s throughout, designs served right after.
4. ``responsive-during-large`` — 1 worker, a dense n = 1500 assignment sent
   as about 100 MB of JSON text: ``/health`` answers within 0.5 s throughout
   (issue 6's requirement, measured here rather than in the test suite), the
   body went to a decoder process, and the answer is right.
5. ``body-too-large`` — ``FORMATION_MAX_BODY_BYTES=1 MiB``: 413 problem+json
   while the client is still sending (declared and chunked bodies), i.e.
   before the body is read, let alone parsed; the server keeps serving.
6. ``graceful-shutdown`` — 2 workers; SIGTERM while large designs are in
   flight: they finish (200, correct answers), the server exits 0, nothing is
   left behind.

    python -m scripts.fault [--only NAME ...]
"""

from __future__ import annotations

import argparse
import os
import platform
import signal
import socket
import statistics
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import orjson

from scripts.server import ROOT, LiveServer, alive, binary, children, decode_array, write_result
from service.examples import EXAMPLES

HEADERS = {"content-type": "application/json"}
SQUARE = next(e for e in EXAMPLES if e.name == "square")


class CheckFailed(AssertionError):
    pass


def expect(condition: bool, message: str) -> None:
    if not condition:
        raise CheckFailed(message)


@dataclass
class Outcome:
    name: str
    passed: bool
    seconds: float
    facts: list[str] = field(default_factory=list)


# --------------------------------------------------------------------------- requests


def dense_request(n: int, seed: int = 5) -> tuple[bytes, dict[str, np.ndarray]]:
    """A dense assignment (binary form, parsed by the decoder process) and its inputs."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1.0, 1.0, n)
    V = np.eye(n, dtype=complex)
    for k in range(1, 4):
        V += np.diag(0.3 * (rng.standard_normal(n - k) + 1j * rng.standard_normal(n - k)), k)
    lam = -1.0 - np.arange(n) / n
    body = {
        "A": binary(np.diag(a)),
        "B": binary(np.eye(n)),
        "eigenvalues": binary(lam),
        "eigenvectors": binary(V),
        "encoding": "base64",
    }
    return orjson.dumps(body), {"a": a, "V": V, "lam": lam}


def dense_residual(answer: bytes, inputs: dict[str, np.ndarray]) -> float:
    F = decode_array(orjson.loads(answer)["gain"])
    a, V, lam = inputs["a"], inputs["V"], inputs["lam"]
    return float(np.linalg.norm((np.diag(a) + F) @ V - V * lam) / np.linalg.norm(V))


def convex_repair_body(n: int) -> dict[str, Any]:
    """A certified (convex) repair of a dense n-agent consensus gain: seconds of solver work."""
    rng = np.random.default_rng(3)
    lam = np.concatenate(([0.0], -1.0 - np.arange(n - 1) / n))
    V = np.eye(n) + 0.3 * np.triu(rng.standard_normal((n, n)), 1)
    V[:, 0] = 1.0
    M = V @ np.diag(lam) @ np.linalg.inv(V)
    forbidden = [
        {"source": j, "target": i}
        for i in range(1, n)
        for j in range(n)
        if i != j and (i + j) % 3 == 0
    ][:n]
    return {
        "agents": {"a": [0.0] * n, "b": [1.0] * n},
        "gain": M.tolist(),
        "forbidden": forbidden,
        "method": "convex",
        "formation": [1.0] * n,
        "eigenvalues": lam.tolist(),
        "eigenvectors": V.tolist(),
    }


def convex_repair_request(n: int) -> bytes:
    """:func:`convex_repair_body` as the bytes of a request body."""
    return orjson.dumps(convex_repair_body(n))


def small_design_ok(base_url: str, timeout: float = 30.0) -> bool:
    """A fresh connection, the paper's square: answered 200 with agent 3 as the root."""
    with httpx.Client(base_url=base_url, timeout=timeout) as c:
        r = c.post(SQUARE.endpoint, json=SQUARE.body)
    return r.status_code == 200 and r.json()["graph"]["roots"] == [3]


def health_time(base_url: str, timeout: float = 10.0) -> float:
    start = time.perf_counter()
    with httpx.Client(base_url=base_url, timeout=timeout) as c:
        r = c.get("/health")
    expect(r.status_code == 200, f"/health answered {r.status_code}")
    return time.perf_counter() - start


class Background:
    """Run ``fn`` in a thread; keep its result or exception."""

    def __init__(self, fn: Callable[[], Any]) -> None:
        self.started_at = time.perf_counter()
        self.result: Any = None
        self.error: BaseException | None = None
        self.finished_at: float | None = None
        self._thread = threading.Thread(target=self._run, args=(fn,), daemon=True)
        self._thread.start()

    def _run(self, fn: Callable[[], Any]) -> None:
        try:
            self.result = fn()
        except BaseException as err:  # noqa: BLE001 - reported by the check
            self.error = err
        self.finished_at = time.perf_counter()

    def join(self, timeout: float) -> bool:
        self._thread.join(timeout)
        return not self._thread.is_alive()


def post(base_url: str, path: str, body: bytes, timeout: float = 600.0) -> httpx.Response:
    with httpx.Client(base_url=base_url, timeout=timeout) as c:
        return c.post(path, content=body, headers=HEADERS)


# --------------------------------------------------------------------------- /proc


def cpu_seconds(pid: int) -> float:
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def open_files(pid: int) -> int:
    return len(os.listdir(f"/proc/{pid}/fd"))


def resident_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0


def thread_count(pid: int) -> int:
    return len(os.listdir(f"/proc/{pid}/task"))


def busiest(pids: list[int], window: float = 0.6) -> tuple[int, float]:
    """The pid that used the most CPU during ``window`` seconds, and how much."""
    before = {p: cpu_seconds(p) for p in pids}
    time.sleep(window)
    used = {p: cpu_seconds(p) - before[p] for p in pids}
    pid = max(used, key=lambda p: used[p])
    return pid, used[pid]


# --------------------------------------------------------------------------- checks


def check_sigkill_worker(facts: list[str]) -> None:
    with LiveServer(workers=2) as server:
        base = server.base_url
        workers = server.worker_pids()
        expect(len(workers) == 2, f"expected 2 workers, found {workers}")
        body = convex_repair_request(30)
        victim_request = Background(lambda: post(base, "/v1/repair", body))
        # the worker that burns CPU is the one solving it
        deadline = time.monotonic() + 20
        victim, used = busiest(workers)
        while used < 0.25 and time.monotonic() < deadline and victim_request.finished_at is None:
            victim, used = busiest(workers)
        expect(victim_request.finished_at is None, "the slow request finished before the kill")
        expect(used >= 0.25, f"no worker is busy (most CPU in 0.6 s: {used:.2f} s)")
        its_children = children(victim)  # e.g. its decoder process
        os.kill(victim, signal.SIGKILL)
        killed_at = time.perf_counter()
        facts.append(f"killed worker {victim} while it solved a convex repair (n = 30)")
        # requests started after the kill: all answered, on fresh connections
        answered = 0
        while time.perf_counter() - killed_at < 6.0:
            ok = small_design_ok(base) and health_time(base) < 5.0
            expect(ok, "a request started after the kill was not answered")
            answered += 1
        facts.append(f"{answered} design + health pairs started after the kill: all answered")
        expect(victim_request.join(30), "the killed worker's request hangs (> 30 s)")
        failed_after = victim_request.finished_at - killed_at  # type: ignore[operator]
        expect(
            isinstance(victim_request.error, httpx.TransportError),
            f"the killed request ended with {victim_request.error or victim_request.result}",
        )
        facts.append(
            f"its in-flight request failed after {failed_after:.2f} s with "
            f"{type(victim_request.error).__name__} (the client sees a broken connection)"
        )
        fresh = server.wait_for_workers(2, timeout=60, exclude={victim})
        facts.append(
            f"supervisor started worker {sorted(set(fresh) - set(workers))} "
            f"{time.perf_counter() - killed_at:.1f} s after the kill"
        )
        expect(not alive(victim), "the killed worker is still there")
        for _ in range(10):
            expect(small_design_ok(base), "a design failed after the restart")
        time.sleep(1.0)
        orphans = [p for p in its_children if alive(p)]
        expect(not orphans, f"children of the killed worker left running: {orphans}")
        facts.append("10 designs after the restart: all answered; no child of it left")


def _socket_to(base_url: str) -> socket.socket:
    host, port = base_url.removeprefix("http://").split(":")
    sock = socket.create_connection((host, int(port)), timeout=30)
    return sock


def _send(base_url: str, path: str, body: bytes, upto: int | None = None) -> socket.socket:
    """A raw POST of ``body`` (its first ``upto`` bytes only, when given) on a new socket."""
    sock = _socket_to(base_url)
    head = (
        f"POST {path} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(body)}\r\n\r\n"
    ).encode()
    sock.sendall(head + (body if upto is None else body[:upto]))
    return sock


def _hang_ups(base: str, dense: bytes, convex: bytes, rounds: int) -> None:
    """``rounds`` × three clients that hang up; a design must be answered after each round."""
    for _ in range(rounds):
        # (a) hang up mid-upload: headers and a quarter of the body
        sock = _send(base, "/v1/assign", dense, upto=len(dense) // 4)
        time.sleep(0.2)
        sock.close()
        # (b) hang up mid-computation
        sock = _send(base, "/v1/repair", convex)
        time.sleep(0.5)
        sock.close()
        # (c) hang up before reading a large answer
        sock = _send(base, "/v1/assign", dense)
        sock.recv(1024)  # the answer has started
        sock.close()
        expect(small_design_ok(base), "a design failed right after a client hung up")


def check_client_disconnect(facts: list[str]) -> None:
    # one malloc arena pool: freed memory of many worker threads would otherwise sit in
    # per-thread arenas and look like growth (a leak grows in every batch all the same)
    with LiveServer(workers=1, env={"MALLOC_ARENA_MAX": "2"}) as server:
        base, pid = server.base_url, server.pid
        dense, inputs = dense_request(500)
        convex = convex_repair_request(24)
        # warm up: decoder process started, thread pool grown, imports done
        r = post(base, "/v1/assign", dense)
        expect(r.status_code == 200, f"dense warm-up answered {r.status_code}")
        expect(small_design_ok(base), "small warm-up failed")
        time.sleep(1.0)
        files0, threads0, rss0 = open_files(pid), thread_count(pid), resident_mb(pid)
        decoders0 = len(server.decoder_pids())
        rounds, batches, rss = 3, 6, [rss0]
        for _ in range(batches):
            _hang_ups(base, dense, convex, rounds)
            # the abandoned work finishes in its threads; then everything is back
            deadline = time.monotonic() + 120
            while True:
                files, threads = open_files(pid), thread_count(pid)
                decoders = len(server.decoder_pids())
                if files <= files0 + 2 and decoders <= max(decoders0, 1):
                    break
                if time.monotonic() > deadline:
                    break
                time.sleep(1.0)
            idle_by = time.monotonic() + 60  # the convex solves of (b) run on in their threads
            while busiest([pid], 0.5)[1] > 0.05 and time.monotonic() < idle_by:
                pass
            rss.append(resident_mb(pid))
            expect(files <= files0 + 2, f"open files grew from {files0} to {files}")
            expect(decoders <= max(decoders0, 1), f"{decoders} decoder processes ({decoders0})")
            expect(threads <= max(threads0, 41) + 2, f"threads grew from {threads0} to {threads}")
        facts.append(
            f"{3 * rounds * batches} clients hung up (mid-upload, mid-computation, before reading "
            "an answer of about 12 MB); a design was answered after each round"
        )
        facts.append(
            f"open files {files0} → {files}, threads {threads0} → {threads} (the pool keeps idle "
            f"threads), decoder processes {decoders0} → {decoders}; resident memory after each "
            f"batch of {3 * rounds}: " + " → ".join(f"{m:.0f}" for m in rss) + " MB"
        )
        # allocator caches fill in the first batch, then resident memory wanders by ±30 MB
        # (10 batches measured 223 → 463 → 479 → 470 → 482 → 471 → 476 → 483 → 480 → 481 →
        # 469 MB); an answer kept per hang-up would add about 12 MB each, 36 MB a batch, so
        # the median of batches 4–6 would be about 108 MB above that of batches 1–3
        later = statistics.median(rss[-3:]) - statistics.median(rss[1:4])
        expect(
            later < 1.5 * 12 * rounds,
            f"resident memory grew {later:.0f} MB from batches 1–3 to batches 4–6 (medians)",
        )
        r = post(base, "/v1/assign", dense)
        expect(r.status_code == 200, f"dense design after the hang-ups: {r.status_code}")
        residual = dense_residual(r.content, inputs)
        expect(residual < 1e-8, f"dense design after the hang-ups: residual {residual:.2e}")
        facts.append(f"a dense n = 500 design afterwards: 200, residual {residual:.1e}")


def _with_health_probes(base: str, job: Background, limit: float) -> list[float]:
    """/health latencies, one probe every 50 ms on fresh connections, while ``job`` runs."""
    health = []
    start = time.perf_counter()
    while job.finished_at is None and time.perf_counter() - start < limit:
        health.append(health_time(base))
        time.sleep(0.05)
    expect(job.join(5), f"the request did not finish within {limit:.0f} s")
    expect(job.error is None, f"the request failed: {job.error!r}")
    return health


#: /health must answer within this while a long request runs on the same worker (issue 6)
HEALTH_BOUND = 0.5


def check_convex_time_limit(facts: list[str]) -> None:
    n, limit = 24, 0.001
    body = convex_repair_request(n)
    # the same request without the limit: a certified repair, and how long it takes
    with LiveServer(workers=1) as server:
        start = time.perf_counter()
        r = post(server.base_url, "/v1/repair", body, timeout=300)
        unlimited = time.perf_counter() - start
        expect(r.status_code == 200, f"without the limit: answered {r.status_code}, not 200")
        expect(r.json()["verification"]["converges"] is True, "without the limit: not certified")
    facts.append(f"convex repair (n = {n}) with the default limit: 200 in {unlimited:.2f} s")
    env = {"FORMATION_CONVEX_TIME_LIMIT": str(limit)}
    with LiveServer(workers=1, env=env) as server:
        base = server.base_url
        start = time.perf_counter()
        job = Background(lambda: post(base, "/v1/repair", body, timeout=300))
        health = _with_health_probes(base, job, 300)
        elapsed = job.finished_at - start  # type: ignore[operator]
        r: httpx.Response = job.result
        expect(r.status_code in (422, 503), f"answered {r.status_code}, not 422/503")
        expect(r.headers["content-type"] == "application/problem+json", "not problem+json")
        problem = r.json()
        expect(problem.get("code") == "solver_failed", f"code {problem.get('code')!r}")
        expect(
            problem.get("solver_status") == "user_limit",
            f"solver status {problem.get('solver_status')!r}, not the time limit",
        )
        facts.append(
            f"with a {1e3 * limit:g} ms limit: {r.status_code} {problem['code']} (solver status "
            f"'user_limit') after {elapsed:.2f} s, {elapsed / unlimited:.0%} of the unlimited time"
        )
        # the limit stops the iterations, not cvxpy's set-up: half the unlimited time is the bar
        expect(
            elapsed < 0.5 * unlimited,
            f"the limited request took {elapsed:.2f} s, not well below the {unlimited:.2f} s of "
            "the unlimited one: the limit did not stop the solver",
        )
        expect(bool(health), "no /health probe was answered during the request")
        facts.append(f"/health during it: {len(health)} answers, slowest {max(health):.3f} s")
        expect(
            max(health) < HEALTH_BOUND,
            f"/health took {max(health):.3f} s (bound {HEALTH_BOUND} s) during the request",
        )
        start = time.perf_counter()
        for _ in range(10):
            expect(small_design_ok(base), "a design failed after the time-limited request")
        facts.append(f"10 designs right after: all answered in {time.perf_counter() - start:.2f} s")


def dense_text_request(n: int, seed: int = 7) -> tuple[bytes, dict[str, np.ndarray]]:
    """A dense n×n assignment as JSON text (the slow case for a parser), whose answer is small.

    One repeated eigenvalue: M = V Λ V⁻¹ = −I whatever V, so the graph is empty and the
    answer (binary form) stays small while the request is a full dense problem.
    """
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1, 1, n)
    V = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    lam = -np.ones(n)
    body = {
        "A": np.diag(a).tolist(),
        "B": np.eye(n).tolist(),
        "eigenvalues": lam.tolist(),
        "eigenvectors": {"re": V.real.tolist(), "im": V.imag.tolist()},
        "encoding": "base64",
    }
    return orjson.dumps(body), {"a": a, "V": V, "lam": lam}


def check_responsive_during_large(facts: list[str]) -> None:
    n = 1500
    body, inputs = dense_text_request(n)
    with LiveServer(workers=1) as server:
        base = server.base_url
        expect(health_time(base) < 5.0, "/health before the request")
        job = Background(lambda: post(base, "/v1/assign", body, timeout=300))
        health = _with_health_probes(base, job, 300)
        r: httpx.Response = job.result
        expect(r.status_code == 200, f"the large request answered {r.status_code}")
        residual = dense_residual(r.content, inputs)
        expect(residual < 1e-8, f"the large answer has residual {residual:.2e}")
        took = job.finished_at - job.started_at  # type: ignore[operator]
        facts.append(
            f"dense n = {n} assignment ({len(body) / 1e6:.0f} MB of JSON text) on 1 worker: "
            f"200 in {took:.1f} s, residual {residual:.1e}"
        )
        expect(len(health) >= 10, f"only {len(health)} /health probes: too fast to observe")
        facts.append(
            f"/health during it: {len(health)} answers, median {np.median(health):.3f} s, "
            f"slowest {max(health):.3f} s (bound {HEALTH_BOUND} s)"
        )
        expect(max(health) < HEALTH_BOUND, f"/health took {max(health):.3f} s")
        decoders = server.decoder_pids()
        expect(bool(decoders), "no decoder process: the body was parsed in the worker")
        facts.append(f"parsed by a decoder process ({len(decoders)} running afterwards)")


def _read_response(sock: socket.socket, timeout: float) -> tuple[int, dict[str, str], bytes]:
    sock.settimeout(timeout)
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        expect(bool(chunk), "the server closed the connection without an answer")
        data += chunk
    head, _, rest = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    headers = {k.strip().lower(): v.strip() for k, v in (ln.split(":", 1) for ln in lines[1:])}
    length = int(headers.get("content-length", "0"))
    while len(rest) < length:
        chunk = sock.recv(65536)
        if not chunk:
            break
        rest += chunk
    return status, headers, rest[:length]


def check_body_too_large(facts: list[str]) -> None:
    limit = 1 << 20
    with LiveServer(workers=1, env={"FORMATION_MAX_BODY_BYTES": str(limit)}) as server:
        base = server.base_url
        # declared: 2 MiB announced, 1 KiB of garbage sent, the rest never
        sock = _socket_to(base)
        head = (
            "POST /v1/assign HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            f"Content-Length: {2 * limit}\r\n\r\n"
        ).encode()
        start = time.perf_counter()
        sock.sendall(head + b"\x00not json" * 100)
        status, headers, body = _read_response(sock, timeout=10)
        waited = time.perf_counter() - start
        sock.close()
        expect(status == 413, f"declared body: answered {status}")
        expect(headers.get("content-type") == "application/problem+json", "declared: no problem")
        expect(orjson.loads(body)["code"] == "body_too_large", "declared: wrong code")
        facts.append(
            f"Content-Length {2 * limit} (limit {limit}), 1 KiB sent: 413 body_too_large after "
            f"{waited:.3f} s, the rest of the body never sent"
        )
        # chunked: no length; the answer arrives while the client is still sending
        sock = _socket_to(base)
        sock.sendall(
            b"POST /v1/assign HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Transfer-Encoding: chunked\r\n\r\n"
        )
        piece = b"\x00" * 65536
        sent = 0
        status = 0
        sock.settimeout(0.05)
        answer = b""
        try:
            while sent < 4 * limit:
                sock.sendall(f"{len(piece):x}\r\n".encode() + piece + b"\r\n")
                sent += len(piece)
                try:
                    answer += sock.recv(65536)
                except TimeoutError:
                    continue
                if b"\r\n\r\n" in answer:
                    break
        except (BrokenPipeError, ConnectionResetError):
            pass  # the server stopped reading: fine, its answer is waiting
        if b"\r\n\r\n" not in answer:
            sock.settimeout(10)
            answer += sock.recv(65536)
        sock.close()
        status = int(answer.split(b"\r\n", 1)[0].split()[1])
        expect(status == 413, f"chunked body: answered {status}")
        expect(sent < 4 * limit, "chunked body: no answer while sending 4 MiB")
        facts.append(
            f"chunked body without a length: 413 after {sent // 1024} KiB sent "
            f"(limit {limit // 1024} KiB), before the final chunk"
        )
        expect(small_design_ok(base), "a design failed after the refused bodies")
        facts.append("a design right after: answered")


def check_graceful_shutdown(facts: list[str]) -> None:
    server = LiveServer(workers=2)
    server.start()
    try:
        base = server.base_url
        requests = [dense_request(1000, seed=s) for s in (1, 2)]
        jobs = [Background(lambda b=b: post(base, "/v1/assign", b)) for b, _ in requests]
        time.sleep(0.6)  # both uploaded (21 MB each over loopback), now parsed or solved
        expect(all(j.finished_at is None for j in jobs), "a request finished before SIGTERM")
        processes = [server.pid, *server.descendants()]
        decoders = len(server.decoder_pids())
        start = time.perf_counter()
        code = server.stop(signal.SIGTERM, timeout=180)
        exited = time.perf_counter() - start
        for job in jobs:
            expect(job.join(30), "an in-flight request hangs after the shutdown")
        expect(code == 0, f"the server exited with {code} (None: killed after 180 s)")
        for job, (_, inputs) in zip(jobs, requests, strict=True):
            expect(job.error is None, f"an in-flight request failed: {job.error!r}")
            r: httpx.Response = job.result
            expect(r.status_code == 200, f"an in-flight request answered {r.status_code}")
            residual = dense_residual(r.content, inputs)
            expect(residual < 1e-8, f"an in-flight answer has residual {residual:.2e}")
        facts.append(
            f"SIGTERM with 2 dense n = 1000 designs in flight: both answered 200 (residuals "
            f"< 1e-8), the server exited {code} {exited:.1f} s later"
        )
        time.sleep(0.5)
        left = [p for p in processes if alive(p)]
        expect(not left, f"processes left after the shutdown: {left}")
        facts.append(
            f"all {len(processes)} processes gone (supervisor, its resource tracker, 2 workers, "
            f"{decoders} decoder processes)"
        )
        try:
            httpx.get(f"{base}/health", timeout=2)
            expect(False, "the port still answers after the shutdown")
        except httpx.TransportError:
            facts.append("the port refuses connections afterwards")
    finally:
        server.kill()


CHECKS: dict[str, Callable[[list[str]], None]] = {
    "sigkill-worker": check_sigkill_worker,
    "client-disconnect": check_client_disconnect,
    "convex-time-limit": check_convex_time_limit,
    "responsive-during-large": check_responsive_during_large,
    "body-too-large": check_body_too_large,
    "graceful-shutdown": check_graceful_shutdown,
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", choices=sorted(CHECKS), default=None)
    args = parser.parse_args(argv)
    outcomes = []
    for name, check in CHECKS.items():
        if args.only and name not in args.only:
            continue
        facts: list[str] = []
        start = time.perf_counter()
        try:
            check(facts)
            passed = True
        except Exception as err:  # noqa: BLE001 - every failure is reported
            facts.append(f"FAILED: {type(err).__name__}: {err}")
            passed = False
        outcome = Outcome(name, passed, time.perf_counter() - start, facts)
        outcomes.append(outcome)
        print(f"{'PASS' if passed else 'FAIL'} {name} ({outcome.seconds:.0f} s)", flush=True)
        for fact in facts:
            print(f"     {fact}", flush=True)
    lines = [
        "## Faults (`make fault`)",
        "",
        f"Each check on its own uvicorn on 127.0.0.1 ({platform.machine()}, {os.cpu_count()} "
        f"cores, shared with other work: load average {os.getloadavg()[0]:.1f} at the end).",
        "",
        "| check | outcome | time (s) | what was measured |",
        "|---|---|---|---|",
    ]
    for o in outcomes:
        lines.append(
            f"| {o.name} | {'pass' if o.passed else '**FAIL**'} | {o.seconds:.0f} | "
            + "; ".join(o.facts).replace("|", "\\|")
            + " |"
        )
    text = "\n".join(lines) + "\n"
    print()
    print(text)
    if not args.only:
        path = write_result("fault", text)
        print(f"written to {path.relative_to(ROOT)}")
    return 0 if all(o.passed for o in outcomes) else 1


if __name__ == "__main__":
    raise SystemExit(main())
