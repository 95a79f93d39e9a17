"""Start ``bikestab serve`` on a free loopback port in a subprocess (test helper)."""

from __future__ import annotations

import contextlib
import json
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from typing import Any


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Server(str):
    """The base URL of a running explorer, with its process (``proc``) and the file its
    output goes to (``log``; read it with :meth:`output`)."""

    proc: subprocess.Popen
    log: Any

    def output(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read().decode(errors="replace")


@contextlib.contextmanager
def running_server(timeout: float = 30.0, args: tuple[str, ...] = ()) -> Iterator[Server]:
    """Yield the base URL of a fresh explorer (``bikestab serve`` with ``args`` too); stop it
    afterwards (SIGTERM, then kill).

    Its output goes to a temporary file (a pipe nobody reads would fill and stall it)."""
    port = free_port()
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen(
        [sys.executable, "-m", "bikestab.cli", "serve", "--host", "127.0.0.1", "--port", str(port), *args],
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    url = Server(f"http://127.0.0.1:{port}")
    url.proc, url.log = proc, log
    try:
        deadline = time.monotonic() + timeout
        while True:
            if proc.poll() is not None:
                out = url.output()
                raise RuntimeError(f"bikestab serve exited with {proc.returncode}:\n{out}")
            try:
                with urllib.request.urlopen(url + "/healthz", timeout=1) as r:
                    if r.read() == b"ok":
                        break
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"bikestab serve did not answer on {url} within {timeout} s")
            time.sleep(0.1)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()


def post(url: str, body: Any, raw: bytes | None = None) -> tuple[int, dict[str, str], bytes]:
    """POST JSON (or ``raw`` bytes); return status, headers and body, also for 4xx/5xx."""
    data = raw if raw is not None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        with e:
            return e.code, dict(e.headers), e.read()
