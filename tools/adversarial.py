"""Re-measure the adversarial table of issue 15: generated bad inputs over the public API
entry points and bad command-line invocations, each classified as

- ``ok``: finite results;
- ``clean``: a ValueError/TypeError in one line of at most 300 characters (CLI: exit 2 and
  one line on stderr);
- ``other``: any other exception, a longer or multi-line message (CLI: a traceback or
  another exit status);
- ``nan``: a result with a NaN or an infinity, without an error (CLI: exit 0 and
  ``nan``/``inf`` in the output);
- ``crash``: the process died (a signal, an abort) or hung.

API cases run in worker processes (a case that kills its worker is a crash; the next
worker goes on after it); every CLI case runs in its own process.

    python tools/adversarial.py [--api N] [--cli N] [--seed S]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

SPECIAL = ["0", "-0.0", "1e-300", "5e-324", "1e-200", "-1e-200", "1e300", "-1e300", "1e26", "4e25", "2**63",
           "10**400", "float('nan')", "float('inf')", "-float('inf')", "True", "None", "''", "'1.0'", "'x' * 400", "[]",
           "[[1.0]]", "{}", "(1, 2)", "complex(1, 1)", "b'1'", "object()", "1.5", "-1", "1e6", "1e7",
           "[1.0, float('nan')]"]  # fmt: skip

#: Entry point -> call template (``{}`` holes take a generated value's source text).
ENTRIES = {
    "Whipple.eigenvalues": "W.eigenvalues({})",
    "Whipple.eigenvalues threads": "W.eigenvalues([1.0], threads={})",
    "Extended.eigenvalues": "X.eigenvalues({})",
    "eigenvalues": "bs.eigenvalues({{'c': [{}]}}, [1.0])",
    "parse_speeds": "bs.parse_speeds({})",
    "speed_range": "bs.speed_range(0.0, {}, {})",
    "Bicycle.replace": "B.replace(c={})",
    "Bicycle.add_mass": "B.add_mass({}, m={})",
    "Tyre.replace": "bs.Tyre.nominal().replace(C_alpha={})",
    "Compliance.replace": "bs.Compliance.nominal().replace(k_beta={})",
    "Whipple.indexes": "W.indexes({}, {})",
    "Extended.indexes": "R.indexes({}, 10.0)",
    "Whipple.critical_speeds": "W.critical_speeds(0.0, {})",
    "simulate": "bs.simulate(W, {}, 0.01, speed={})",
    "frequency_response": "W.frequency_response({}, 'Tdelta', 'phi', {})",
    "Vehicle.load": "bs.Vehicle.load({})",
}

WORKER = r"""
import json, math, sys
import numpy as np
import bikestab as bs
B = bs.Bicycle.benchmark(); W = bs.Whipple(B); X = bs.Extended(B); R = bs.Extended(B, rigid_front=True)
def finite(x):
    if isinstance(x, np.ndarray):
        return x.dtype.kind not in "fc" or bool(np.all(np.isfinite(x)))
    if isinstance(x, (float, complex, np.floating, np.complexfloating)):
        return bool(np.isfinite(x))
    if isinstance(x, (list, tuple)):
        return all(finite(v) for v in x)
    if isinstance(x, dict):
        return all(finite(v) for v in x.values())
    for a in ("values", "frame", "response", "self_stability_range", "events"):
        if hasattr(x, a):
            v = getattr(x, a)
            return finite(v.to_numpy() if hasattr(v, "to_numpy") else v)
    return True
for line in sys.stdin:
    k, src = json.loads(line)
    try:
        r = eval(src)
        kind = "ok" if finite(r) else "nan"
        msg = ""
    except (ValueError, TypeError) as e:
        msg = str(e)
        kind = "clean" if len(msg) <= 300 and "\n" not in msg.strip() else "other"
    except BaseException as e:
        kind, msg = "other", f"{type(e).__name__}: {e}"
    print(json.dumps([k, kind, msg[:200]]), flush=True)
"""


def api_cases(n: int, rng: random.Random) -> list[tuple[str, str]]:
    def value() -> str:
        r = rng.random()
        if r < 0.6:
            return rng.choice(SPECIAL)
        if r < 0.8:
            return repr(rng.choice([-1, 1]) * 10 ** rng.uniform(-320, 308))
        return repr(rng.randint(-(2**70), 2**70))

    names = list(ENTRIES)
    out = []
    for _ in range(n):
        name = rng.choice(names)
        template = ENTRIES[name]
        out.append((name, template.format(*(value() for _ in range(template.count("{}"))))))
    return out


def run_api(cases: list[tuple[str, str]]) -> list[tuple[str, str, str]]:
    results: list[tuple[str, str, str]] = []
    todo = list(cases)
    while todo:
        lines = "".join(json.dumps(c) + "\n" for c in todo)
        p = subprocess.run([sys.executable, "-c", WORKER], input=lines, capture_output=True, text=True, timeout=3600)
        done = [json.loads(x) for x in p.stdout.splitlines() if x.startswith("[")]
        results += [tuple(d) for d in done]
        todo = todo[len(done):]
        if todo:  # the worker died on todo[0]
            results.append((todo[0][0], "crash", f"exit {p.returncode}: {p.stderr[-200:]}"))
            todo = todo[1:]
    return results


def cli_cases(n: int, rng: random.Random, tmp: Path) -> list[tuple[str, list[str]]]:
    fixed = [
        ["eig", "benchmark", "--speeds", "0:4e8:1"], ["eig", "benchmark", "--speeds", "1e26"],
        ["eig", "benchmark", "--speeds", "0:1e9:1e-9"], ["eig", "benchmark", "--speeds", "nan"],
        ["eig", "benchmark", "--model", "extended", "--speeds", "1e-200"],
        ["eig", "benchmark", "--out", "/nonexistent/x.csv"], ["eig", "benchmark", "--out", str(tmp)],
        ["eig", "benchmark", "--out", "/dev/full"], ["eig", "nope"], ["eig", "x" * 5000],
        ["simulate", "benchmark", "--speed", "5", "--t-end", "2000", "--dt", "0.01", "--out", str(tmp / "a.csv")],
        ["simulate", "benchmark", "--speed", "1e300", "--out", str(tmp / "b.csv")],
        ["simulate", "benchmark", "--speed", "13", "--t-end", "99999", "--dt", "0.001", "--out", str(tmp / "c.csv")],
        ["simulate", "benchmark", "--speed", "5", "--dt", "1e400"], ["simulate", "benchmark", "--t-end", "-1"],
        ["study", "motorcycle", "--vehicle", "benchmark"], ["serve", "--port", "70000"],
        ["eig", "benchmark", "--jobs", "100000000000000000000"],
    ]  # fmt: skip
    words = ["0", "-1", "1e300", "nan", "inf", "1e-200", "1e26", "0:10:0", "10:0:1", "a:b", "", "x" * 300, "2**63",
             "100000000000000000000", "--", "-h"]  # fmt: skip
    options = {"eig": ["--speeds", "--model", "--jobs"], "simulate": ["--speed", "--t-end", "--dt", "--model"]}
    out = [(" ".join(c)[:60], c) for c in fixed]
    while len(out) < n:
        cmd = rng.choice(list(options))
        args = [cmd, "benchmark"]
        for opt in rng.sample(options[cmd], rng.randint(1, 2)):
            args += [opt, rng.choice(words)]
        if cmd == "simulate":
            args += ["--out", str(tmp / f"s{len(out)}.csv")]
        out.append((" ".join(args)[:60], args))
    return out[:n]


def run_cli(case: list[str]) -> tuple[str, str]:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    cmd = " ".join(["ulimit -v 6000000;", "exec", sys.executable, "-m", "bikestab.cli", *map(_quote, case)])
    try:
        p = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=600, env=env)
    except subprocess.TimeoutExpired:
        return "crash", "timeout"
    err = p.stderr.strip()
    if p.returncode < 0 or p.returncode >= 128:
        return "crash", f"exit {p.returncode}"
    if "Traceback" in err:
        return "other", err.splitlines()[-1][:200]
    if p.returncode == 0:
        out = p.stdout.lower()
        return ("nan" if "nan" in out.split() or ",nan" in out or "inf" in out.split() else "ok"), ""
    one = len(err.splitlines()) == 1 and len(err) <= 300
    return ("clean" if p.returncode == 2 and one else "other"), err[:200]


def _quote(s: str) -> str:
    return "'" + s.replace("'", "'\\''") + "'"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--api", type=int, default=2000, help="generated API inputs (default 2000)")
    ap.add_argument("--cli", type=int, default=60, help="CLI invocations (default 60)")
    ap.add_argument("--seed", type=int, default=15)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    api = run_api(api_cases(args.api, rng))
    with tempfile.TemporaryDirectory() as d:
        cli = [(name, *run_cli(c)) for name, c in cli_cases(args.cli, rng, Path(d))]
    print("| face | inputs | finite results | clean errors | other exceptions | silent NaN | crashes |")
    print("|---|---|---|---|---|---|---|")
    for face, rows in (("API", api), ("CLI", cli)):
        c = Counter(r[1] for r in rows)
        print(f"| {face} | {len(rows)} | {c['ok']} | {c['clean']} | {c['other']} | {c['nan']} | {c['crash']} |")
    bad = [r for r in api + cli if r[1] not in ("ok", "clean")]
    for r in bad[:20]:
        print(f"  {r[1]:6} {r[0]}: {r[2]}")


if __name__ == "__main__":
    main()
