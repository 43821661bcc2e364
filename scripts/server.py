"""A real ``uvicorn`` for the reliability scripts, on a free loopback port.

Linux only: worker processes and their children are read from ``/proc``.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

import httpx

# the wire forms as the project's own client writes and reads them
from formation_client._wire import decode_array, decode_matrix, encode_matrix
from service.connections import PROTOCOL

__all__ = [
    "ROOT",
    "LiveServer",
    "free_port",
    "children",
    "cmdline",
    "cpu_seconds",
    "RESULTS",
    "write_result",
    "binary",
    "decode_array",
    "decode_matrix",
]

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "scripts" / "results"
HOST = "127.0.0.1"


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((HOST, 0))
        return int(sock.getsockname()[1])


def children(pid: int) -> list[int]:
    """Direct children of ``pid`` (from ``/proc``), empty when it is gone."""
    found: list[int] = []
    try:
        tasks = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return found
    for task in tasks:
        try:
            text = Path(f"/proc/{pid}/task/{task}/children").read_text()
        except OSError:
            continue
        found += [int(c) for c in text.split()]
    return sorted(set(found))


def cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def cpu_seconds(pids: list[int]) -> float:
    """User and system CPU seconds the processes ``pids`` have used (from ``/proc``)."""
    total = 0.0
    for pid in pids:
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    return total


def alive(pid: int) -> bool:
    """True while ``pid`` exists and is not a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def binary(value: Any) -> dict[str, Any]:
    """An array, or a scipy.sparse matrix as coo, in the service's binary (base64) wire form."""
    return encode_matrix(value, threshold=0)  # type: ignore[no-any-return]


def write_result(name: str, text: str) -> Path:
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}.md"
    path.write_text(text, encoding="utf-8")
    return path


class LiveServer:
    """``python -m uvicorn service.main:app`` on 127.0.0.1 with ``workers`` processes.

    ``env`` adds ``FORMATION_*`` settings (others from the caller's
    environment are dropped, so that a stray variable cannot change a run).
    The server's output goes to ``log_path`` (or is discarded).
    """

    def __init__(
        self,
        *,
        workers: int = 1,
        env: Mapping[str, str] | None = None,
        log_path: Path | None = None,
        startup_timeout: float = 90.0,
        extra_args: tuple[str, ...] = (),
    ) -> None:
        self.workers = workers
        self.port = free_port()
        self.base_url = f"http://{HOST}:{self.port}"
        self._env = {k: v for k, v in os.environ.items() if not k.startswith("FORMATION_")}
        self._env.update(env or {})
        self._log_path = log_path
        self._startup_timeout = startup_timeout
        self._extra = extra_args
        self.process: subprocess.Popen[bytes] | None = None
        self._log = None

    # -- lifetime
    def start(self) -> LiveServer:
        # the service's own protocol: read deadlines, keep-alive timeout and caps from the
        # FORMATION_* settings of the environment (service.connections)
        args = [sys.executable, "-m", "uvicorn", "service.main:app", "--host", HOST]
        args += ["--http", PROTOCOL]
        args += ["--port", str(self.port), "--log-level", "warning", "--no-access-log"]
        if self.workers > 1:
            args += ["--workers", str(self.workers)]
        args += list(self._extra)
        self._log = open(self._log_path, "wb") if self._log_path else subprocess.DEVNULL  # noqa: SIM115
        self.process = subprocess.Popen(
            args, cwd=ROOT, env=self._env, stdout=self._log, stderr=subprocess.STDOUT
        )
        deadline = time.monotonic() + self._startup_timeout
        while True:
            if self.process.poll() is not None:
                raise RuntimeError(f"uvicorn exited during start-up ({self.process.returncode})")
            try:
                if httpx.get(f"{self.base_url}/health", timeout=2).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            if time.monotonic() > deadline:
                self.kill()
                raise RuntimeError("uvicorn did not answer /health in time")
            time.sleep(0.1)
        if self.workers > 1:
            self.wait_for_workers(self.workers, timeout=self._startup_timeout)
        return self

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 60.0) -> int | None:
        """Send ``sig`` and wait; SIGKILL (and ``None``) when it does not exit in time."""
        if self.process is None:
            return None
        code: int | None = self.process.poll()
        if code is None:
            self.process.send_signal(sig)
            try:
                code = self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.kill()
                code = None
        if self._log not in (None, subprocess.DEVNULL):
            self._log.close()  # type: ignore[union-attr]
        return code

    def kill(self) -> None:
        if self.process is not None and self.process.poll() is None:
            for pid in self.descendants():
                try:
                    os.kill(pid, signal.SIGKILL)
                except OSError:
                    pass
            self.process.kill()
            self.process.wait()

    def __enter__(self) -> LiveServer:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        leftovers = self.descendants()
        self.stop()
        for pid in leftovers:  # nothing may outlive the server
            if alive(pid):
                try:
                    os.kill(pid, signal.SIGKILL)
                except OSError:
                    pass

    # -- processes
    @property
    def pid(self) -> int:
        assert self.process is not None
        return self.process.pid

    def descendants(self) -> list[int]:
        if self.process is None:
            return []
        out, todo = [], [self.pid]
        while todo:
            for child in children(todo.pop()):
                out.append(child)
                todo.append(child)
        return out

    def worker_pids(self) -> list[int]:
        """The processes that serve requests: the uvicorn workers, or the server itself."""
        if self.workers == 1:
            return [self.pid]
        return [
            p
            for p in children(self.pid)
            if "multiprocessing" in cmdline(p) and "resource_tracker" not in cmdline(p) and alive(p)
        ]

    def decoder_pids(self) -> list[int]:
        """Decoder subprocesses (``python -m service.decoding``) of every worker."""
        return [p for p in self.descendants() if "service.decoding" in cmdline(p) and alive(p)]

    def wait_for_workers(
        self, count: int, timeout: float = 60.0, exclude: frozenset[int] | set[int] = frozenset()
    ) -> list[int]:
        """Wait until ``count`` workers (none of ``exclude``) serve; their pids."""
        deadline = time.monotonic() + timeout
        while True:
            pids = [p for p in self.worker_pids() if p not in exclude]
            if len(pids) >= count:
                return pids
            if time.monotonic() > deadline:
                raise RuntimeError(f"{len(pids)} of {count} workers after {timeout:.0f} s")
            time.sleep(0.2)
