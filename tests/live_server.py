"""A real uvicorn serving ``service.main:app`` for the live tests (clients, page, service)."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]


@contextlib.contextmanager
def uvicorn_on_free_port(
    env_overrides: dict[str, str] | None = None, *, start_timeout: float = 90.0
) -> Iterator[tuple[str, int]]:
    """Serve the app on a loopback port the kernel picks; yields its base URL and the pid.

    The server sees none of this process's ``FORMATION_*`` variables, only
    ``env_overrides``, and keeps its jobs in a temporary folder, never in the work tree.
    """
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.bind(("127.0.0.1", 0))
    sock.listen(64)
    port = sock.getsockname()[1]
    env = {k: v for k, v in os.environ.items() if not k.startswith("FORMATION_")}
    data = tempfile.TemporaryDirectory()
    env["FORMATION_DATA_DIR"] = data.name
    env.update(env_overrides or {})
    cmd = [sys.executable, "-m", "uvicorn", "service.main:app", "--fd", str(sock.fileno())]
    proc = subprocess.Popen(
        [*cmd, "--log-level", "warning"], cwd=ROOT, env=env, pass_fds=[sock.fileno()]
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + start_timeout
        while True:
            try:
                if httpx.get(f"{base}/health", timeout=2).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            assert proc.poll() is None, "uvicorn exited during start-up"
            assert time.monotonic() < deadline, f"uvicorn did not come up within {start_timeout} s"
            time.sleep(0.1)
        yield base, proc.pid
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        sock.close()
        data.cleanup()
