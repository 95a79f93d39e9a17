#!/usr/bin/env python3
"""The explorer under a bounded burst: 200 compute requests, 20 at a time, on loopback.

    python benches/explorer_burst.py [--requests 200] [--concurrency 20] [--model extended]

Starts ``bikestab serve`` on a free loopback port (127.0.0.1 only), sends ``--requests``
POST /api/compute requests (each a different trail, so nothing is cached) from
``--concurrency`` client threads, one keep-alive connection each, and while the burst runs
asks ``/healthz`` every 50 ms from one more connection. Prints p50/p95/max of the compute
requests (send to full answer) and of ``/healthz``, then stops the server. Bounded in count
(requests) and time (30 s per request); nothing but 127.0.0.1 is contacted.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import http.client
import json
import socket
import statistics
import subprocess
import sys
import threading
import time


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def quantiles(ms: list[float]) -> str:
    q = statistics.quantiles(ms, n=20) if len(ms) > 1 else ms * 19
    return f"p50 {statistics.median(ms):7.1f} ms   p95 {q[18]:7.1f} ms   max {max(ms):7.1f} ms   (n={len(ms)})"


def wait_up(port: int, proc: subprocess.Popen, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while True:
        try:
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=2)
            conn.request("GET", "/healthz")
            if conn.getresponse().read() == b"ok":
                conn.close()
                return
        except OSError:
            pass
        if time.monotonic() > deadline or proc.poll() is not None:
            raise RuntimeError("bikestab serve did not start")
        time.sleep(0.1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=200)
    ap.add_argument("--concurrency", type=int, default=20)
    ap.add_argument("--model", default="extended", choices=("whipple", "extended", "rigid"))
    args = ap.parse_args()
    if not (1 <= args.requests <= 10_000 and 1 <= args.concurrency <= 100):
        ap.error("--requests must be in [1, 10000] and --concurrency in [1, 100]")
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "bikestab.cli", "serve", "--host", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    local = threading.local()
    done = threading.Event()

    def one(k: int) -> float:
        conn = getattr(local, "conn", None)
        if conn is None:
            conn = local.conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        body = json.dumps({"model": args.model, "params": {"c": 0.06 + 1e-4 * k}}).encode()
        t0 = time.perf_counter()
        conn.request("POST", "/api/compute", body, {"Content-Type": "application/json"})
        data = conn.getresponse().read()
        dt = 1e3 * (time.perf_counter() - t0)
        if not json.loads(data)["ok"]:
            raise RuntimeError(data[:200])
        return dt

    health: list[float] = []

    def probe() -> None:
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        while not done.is_set():
            t0 = time.perf_counter()
            conn.request("GET", "/healthz")
            conn.getresponse().read()
            health.append(1e3 * (time.perf_counter() - t0))
            time.sleep(0.05)
        conn.close()

    try:
        wait_up(port, proc)
        one_off = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        one_off.request("POST", "/api/compute", json.dumps({"model": args.model}).encode())
        one_off.getresponse().read()  # warm up
        one_off.close()
        prober = threading.Thread(target=probe)
        prober.start()
        t0 = time.perf_counter()
        with cf.ThreadPoolExecutor(args.concurrency) as pool:
            ms = list(pool.map(one, range(args.requests)))
        wall = time.perf_counter() - t0
        done.set()
        prober.join()
    finally:
        done.set()
        proc.terminate()
        proc.wait(timeout=10)
    print(f"explorer burst: {args.requests} POST /api/compute ({args.model}, 0-25 m/s), {args.concurrency} concurrent")
    print(f"  compute   {quantiles(ms)}")
    print(f"  /healthz  {quantiles(health)}")
    print(f"  wall {wall:.2f} s, {args.requests / wall:.1f} requests/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
