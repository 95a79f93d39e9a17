"""The explorer under load (issue 15, item 8): bodies size-checked while they stream,
slow uploads off the event loop, disconnects without a traceback. Loopback only, every
loop bounded."""

from __future__ import annotations

import json
import os
import select
import socket
import threading
import time
import urllib.request

import pytest

if os.environ.get("BIKESTAB_REQUIRE_BROWSER") != "1":
    pytest.importorskip("starlette", reason="the explorer needs the 'serve' extra")
    pytest.importorskip("uvicorn", reason="the explorer needs the 'serve' extra")

from explorer_server import post, running_server  # noqa: E402

MB = 2**20


@pytest.fixture(scope="module")
def server():
    with running_server() as url:
        yield url


def _port(url: str) -> int:
    return int(url.rsplit(":", 1)[1])


def _peak_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmHWM")) / 1024


def _push(port: int, header: bytes, chunk: bytes, total: int) -> tuple[bytes, int]:
    """Send ``header`` then ``chunk`` until the server answers or ``total`` bytes went out;
    return the start of the answer and the bytes sent."""
    with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
        s.sendall(header)
        sent, deadline = 0, time.monotonic() + 60
        while sent < total and time.monotonic() < deadline:
            readable, _, _ = select.select([s], [], [], 0.02)
            if readable:
                break
            try:
                s.sendall(chunk)
            except OSError:  # the server closed after its answer
                break
            sent += len(chunk)
        answer = b""
        while time.monotonic() < deadline:  # the server closes after its answer
            try:
                part = s.recv(4096)
            except OSError:
                break
            if not part:
                break
            answer += part
        return answer, sent


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs /proc")
def test_a_200_mb_body_is_refused_early(server):
    """The answer (413) comes before the body is read, and the server's memory stays low:
    with the old whole-body read a 200 MB body took its memory to 481 MB."""
    port, before = _port(server), _peak_mb(server.proc.pid)
    head = b"POST /api/compute HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
    answer, sent = _push(port, head + b"Content-Length: %d\r\n\r\n" % (200 * MB), b" " * MB, 200 * MB)
    assert answer.startswith(b"HTTP/1.1 413 ") and b"request larger than 2000000 bytes" in answer
    assert sent < 50 * MB
    # No Content-Length (chunked): counted while it streams, refused past the limit.
    chunk = b" " * MB
    framed = b"%x\r\n%s\r\n" % (len(chunk), chunk)
    answer, sent = _push(port, head + b"Transfer-Encoding: chunked\r\n\r\n", framed, 200 * MB)
    assert answer.startswith(b"HTTP/1.1 413 ")
    assert sent < 50 * MB
    assert _peak_mb(server.proc.pid) - before < 40
    with urllib.request.urlopen(server + "/healthz", timeout=10) as r:
        assert r.read() == b"ok"


def test_slow_work_does_not_block_healthz(server):
    """Five deeply nested YAML uploads (seconds of parsing each before the YAML depth limit;
    refused at once now) and 40 extended-model computations (about 50 ms each) run in the
    worker pool; /healthz answers meanwhile (it waited 6.6 s behind the uploads before)."""
    text = "w: " + "[" * 5000 + "]" * 5000 + "\n"
    deep = {"bike": {"filename": "deep.yml", "text": text}}
    answers: list[dict] = []
    computed: list[dict] = []

    def upload() -> None:
        answers.append(json.loads(post(server + "/api/compute", deep)[2]))

    def compute(k: int) -> None:
        body = {"model": "extended", "params": {"c": 0.06 + 1e-4 * k}}
        computed.append(json.loads(post(server + "/api/compute", body)[2]))

    threads = [threading.Thread(target=upload) for _ in range(5)]
    threads += [threading.Thread(target=compute, args=(k,)) for k in range(40)]
    t0 = time.monotonic()
    for t in threads:
        t.start()
    waits = []
    while any(t.is_alive() for t in threads) and time.monotonic() - t0 < 120:
        t1 = time.monotonic()
        with urllib.request.urlopen(server + "/healthz", timeout=30) as r:
            assert r.read() == b"ok"
        waits.append(time.monotonic() - t1)
        time.sleep(0.02)
    for t in threads:
        t.join(60)
    assert len(answers) == 5
    assert all(not a["ok"] and "deep.yml" in a["errors"]["bike"] for a in answers), answers[0]
    assert len(computed) == 40 and all(a["ok"] for a in computed)
    assert len(waits) >= 3, f"the work ended before /healthz could be polled 3 times ({waits})"
    assert max(waits) < 0.5, waits


def test_disconnects_leave_no_traceback(server):
    """A client that goes away mid-body, or before its answer, costs nothing but its
    request: no traceback in the log, the server answers the next one."""
    port = _port(server)
    body = json.dumps({"model": "extended"}).encode()
    with socket.create_connection(("127.0.0.1", port)) as s:  # mid-body
        s.sendall(b'POST /api/compute HTTP/1.1\r\nHost: x\r\nContent-Length: 1000\r\n\r\n{"model"')
    for _ in range(4):  # before the answer
        with socket.create_connection(("127.0.0.1", port)) as s:
            s.sendall(b"POST /api/compute HTTP/1.1\r\nHost: x\r\nContent-Length: %d\r\n\r\n%s" % (len(body), body))
    time.sleep(1.0)
    status, _, answer = post(server + "/api/compute", {"model": "rigid"})
    assert status == 200 and json.loads(answer)["ok"]
    log = server.output()
    assert "Traceback" not in log and "Exception" not in log, log


def test_a_full_pool_says_busy(monkeypatch):
    """At most WORKERS run at once; past MAX_WAITING waiting, a request gets 503 with a
    message at once (never an unbounded queue)."""
    import anyio

    from bikestab.explorer import app

    monkeypatch.setattr(app, "WORKERS", 2)
    monkeypatch.setattr(app, "MAX_WAITING", 3)
    pool, running, peak, statuses = app._Pool(), [0], [0], []

    def work():
        running[0] += 1
        peak[0] = max(peak[0], running[0])
        time.sleep(0.2)
        running[0] -= 1
        return app.PlainTextResponse("ok")

    async def main():
        async with anyio.create_task_group() as tg:
            for _ in range(5):
                tg.start_soon(lambda: _status(pool.run(work)))

    async def _status(coro):
        statuses.append((await coro).status_code)

    # In a thread of its own: the browser tests' Playwright keeps an event loop in this one.
    runner = threading.Thread(target=anyio.run, args=(main,))
    runner.start()
    runner.join(30)
    assert sorted(statuses) == [200, 200, 200, 503, 503] and peak[0] == 2
