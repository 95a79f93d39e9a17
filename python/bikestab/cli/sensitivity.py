"""``bikestab study sobol SPEC.toml [--out DIR] [--checkpoint DIR] [--strict K] [--jobs N] [--workers N]``:
a Sobol' or Morris study (:mod:`bikestab.studies.sensitivity_spec`), tables and figures in DIR."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

import bikestab.cli.checks as checks
from bikestab.cli.vocabulary import strict_option


def _sobol(args: argparse.Namespace) -> int:
    from bikestab.studies import sensitivity_spec

    checks.output_dir(args.out, "--out")
    checks.output_dir(args.checkpoint, "--checkpoint")
    spec = sensitivity_spec.load_spec(args.spec, strict=args.strict)  # every value checked before any work
    client = cluster = None
    if args.workers is not None:
        from distributed import Client, LocalCluster

        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True)
        client = Client(cluster)
    try:
        t0 = time.perf_counter()
        result = sensitivity_spec.run_spec(spec, checkpoint=args.checkpoint, client=client, threads=args.jobs)
        seconds = time.perf_counter() - t0
    finally:
        if client is not None:
            client.close()
            cluster.close()
    written = sensitivity_spec.write_outputs(result, args.out)
    m = result.meta
    where = f"{args.workers}-worker LocalCluster" if args.workers else "local threads"
    print(f"{spec['vehicle']}: {m['model']} model; {result.method}: {m['runs']} runs in {m['seconds']:.1f} s "
          f"(total {seconds:.1f} s, {where}); {len(written)} files in {args.out}")  # fmt: skip
    if result.skipped:
        print(f"bikestab: warning: not analysed (a run had no value): {', '.join(result.skipped)}", file=sys.stderr)
    return 0


def register(kinds: Any) -> None:
    """Add ``sobol`` to the subparsers of ``bikestab study``.

    Parameters
    ----------
    kinds : argparse._SubParsersAction
        The subparsers of ``bikestab study``.

    Examples
    --------
    >>> from bikestab.cli import build_parser
    >>> args = build_parser().parse_args(["study", "sobol", "s.toml", "--workers", "2"])
    >>> args.study, args.spec, args.workers
    ('sobol', 's.toml', 2)
    """
    s = kinds.add_parser("sobol", help="Sobol' or Morris sensitivity from a TOML specification",
                         description="Sobol' indices (S1, ST with bootstrap intervals) or Morris screening of\n"
                         "any bicycle, tyre or compliance parameters (a TOML specification: bike, model,\n"
                         "method, n, [factors]); indices.csv, samples.csv and figures in --out.")  # fmt: skip
    s.add_argument("spec", help="sensitivity specification (TOML)")
    s.add_argument("--out", default="study_sobol", help="output directory")
    s.add_argument("--checkpoint", default=None, help="folder for resumable chunks (default: none)")
    strict_option(s)
    s.add_argument("--jobs", type=checks.jobs, default=None,
                   help=f"threads, 1..{checks.MAX_JOBS} (default: all cores)")  # fmt: skip
    s.add_argument("--workers", type=checks.jobs, default=None,
                   help="evaluate on a dask LocalCluster of this many single-thread workers")  # fmt: skip
    s.set_defaults(func=_sobol)
