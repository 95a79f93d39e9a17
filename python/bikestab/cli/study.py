"""``bikestab study ebike [--bike benchmark] [--out DIR]`` and ``bikestab study motorcycle
[--out DIR] [--variations [--only NAMES] [--laws LAWS]]``: the design studies of issues 7 and
17 (CSV tables and PNG figures in DIR)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

import bikestab.cli.checks as checks
from bikestab.cli.vocabulary import speed_range, strict_option
from bikestab.kinds import MODEL_KINDS, check_kind


def _ebike(args: argparse.Namespace) -> int:
    from bikestab.studies import ebike
    from bikestab.vehicle import Vehicle

    checks.output_dir(args.out, "--out")
    veh = Vehicle.load(args.bike, strict=args.strict)
    bike = veh.bike
    print(f"{bike.name}: whipple model; {veh.describe('whipple')}", file=sys.stderr)
    tables = ebike.run(bike, args.out, quick=args.quick)
    print(ebike.summary(tables, bike))
    print(f"wrote ebike_*.csv, ebike_bands.png, ebike_battery_map.png to {args.out}", file=sys.stderr)
    return 0


def _variations(args: argparse.Namespace) -> int:
    from bikestab.studies import calspan_variations as cv

    if args.vehicle != "electra_glide":
        raise ValueError(f"--variations: the variations edit the Calspan data sheet of electra_glide; "
                         f"--vehicle {args.vehicle!r} is not allowed with it")  # fmt: skip
    only = [x.strip() for x in args.only.split(",") if x.strip()] if args.only else None
    laws = [x.strip() for x in args.laws.split(",") if x.strip()]
    from bikestab.sim import TYRE_MODES

    for law in laws:
        if law not in TYRE_MODES:
            raise ValueError(f"--laws: {law!r} is not a time-domain tyre law; allowed: {', '.join(TYRE_MODES)}")
    from bikestab.studies import calspan_models

    if args.config not in calspan_models.CONFIGURATIONS:
        raise ValueError(f"--config: {args.config!r} is not a model configuration; allowed: "
                         f"{', '.join(calspan_models.CONFIGURATIONS)}")  # fmt: skip
    print(f"electra_glide from the Calspan data sheet, rigid model, {args.config}; every variation converted as the "
          "bundled vehicle", file=sys.stderr)  # fmt: skip
    df = cv.run(args.out, only=only, laws=laws, build=calspan_models.builder(args.config),
                label=calspan_models.LABELS[args.config])  # fmt: skip
    print(cv.summary(df))
    print(f"{len(df)} rows in {df.attrs['seconds']:.1f} s; wrote calspan_variations.csv, calspan_variations.png "
          f"to {args.out}", file=sys.stderr)  # fmt: skip
    return 0


def _motorcycle(args: argparse.Namespace) -> int:
    from bikestab.studies import motorcycle
    from bikestab.vehicle import Vehicle

    checks.output_dir(args.out, "--out")
    if args.variations:
        return _variations(args)
    if args.only is not None:
        raise ValueError("--only needs --variations")
    if args.config != "relaxation":
        raise ValueError("--config needs --variations")
    veh = Vehicle.load(args.vehicle, strict=args.strict)
    for kind in ("rigid", "extended"):
        print(f"{veh.bike.name}: {kind} model; {veh.describe(kind)}", file=sys.stderr)
    tables = motorcycle.run(args.out, name=veh, quick=args.quick)
    print(motorcycle.summary(tables))
    from bikestab.studies import calspan_models

    if args.vehicle == "electra_glide":  # the model comparison is of the Calspan vehicle
        models = calspan_models.compare(veh)
        calspan_models.write(args.out, models)
        print(calspan_models.summary(models))
    print(f"wrote motorcycle_*.csv, calspan_models.csv, motorcycle_modes.png to {args.out}", file=sys.stderr)
    return 0


def _factorial(args: argparse.Namespace) -> int:
    import os
    import time
    from importlib import resources
    from pathlib import Path

    from bikestab.studies import factorial
    from bikestab.studies.doe import FactorialDesign
    from bikestab.studies.render import FigureRenderer
    from bikestab.vehicle import Vehicle

    checks.output_dir(args.out, "--out")
    check_kind(args.model, "--model", factorial.FACTORIAL_KINDS)
    v_min, v_max = speed_range(args.speeds)
    bikes = [Vehicle.load(b, strict=args.strict) for b in args.bikes.split(",")]
    for v in bikes:
        print(f"{v.bike.name}: {args.model} model; {v.describe(args.model)}", file=sys.stderr)
    factors = args.factors or str(resources.files("bikestab") / "data" / "factors" / "doria2017.toml")
    design = FactorialDesign.from_file(factors)
    out = Path(args.out)
    # two figure processes (none with --jobs 1), forked before the core starts its threads; they
    # draw while this process writes the tables and the report
    t_start = time.perf_counter()
    with FigureRenderer(workers=min(2, args.jobs or os.cpu_count() or 1)) as renderer:
        t0 = time.perf_counter()
        study = factorial.run_factorial(bikes, design, (v_min, v_max),
                                        model=args.model, threads=args.jobs)  # fmt: skip
        t1 = time.perf_counter()
        figures = factorial.write_figures(study, out, bikes, args.model, renderer=renderer)
        t_submit = time.perf_counter()
        source = f"the factor file {args.factors}" if args.factors else None
        written = factorial.write_outputs(study, out, factor_source=source)
        t2 = time.perf_counter()
        command = f"bikestab study factorial --bikes {args.bikes} --speeds {args.speeds} --model {args.model}"
        command += f" --strict {str(args.strict).lower()}" if args.strict != 3.0 else ""
        if args.factors:
            command += f" --factors {args.factors}"
        report = factorial.write_report(study, out, study.meta["seconds_runs"], command, factor_source=source)
        t3 = time.perf_counter()
        renderer.wait()
        t4 = time.perf_counter()
    written += [*figures, report]
    m = study.meta
    where = (f"in {renderer.workers} processes beside the tables, started in {t0 - t_start:.2f} s before the compute"
             if renderer.workers else "in this process")  # fmt: skip
    print(f"{len(bikes)} x {len(design.runs())} runs: compute {t1 - t0:.2f} s (indexes {m['seconds_runs']:.2f} s, "
          f"one-factor curves {m['seconds_ofat']:.2f} s, analysis {m['seconds_analysis']:.2f} s); "
          f"writing {t4 - t1:.2f} s (tables {t2 - t_submit:.2f} s, figures {t4 - t1:.2f} s, report {t3 - t2:.2f} s; "
          f"figures {where}); {len(written)} files in {out}")  # fmt: skip
    return 0


def _grid(args: argparse.Namespace) -> int:
    from bikestab.studies.grid import grid_from_spec

    checks.output_file(args.out, "--out")
    checks.output_dir(args.checkpoint, "--checkpoint")
    import warnings

    from bikestab.studies.grid import CheckpointWarning

    def one_line(message: Any, category: type, *rest: Any, **kw: Any) -> None:
        if issubclass(category, CheckpointWarning):
            print(f"bikestab: warning: {message}", file=sys.stderr)
        else:
            shown(message, category, *rest, **kw)

    shown = warnings.showwarning
    with warnings.catch_warnings():
        warnings.simplefilter("always", CheckpointWarning)  # shown, never an error: the chunk is recomputed
        warnings.showwarning = one_line  # a recomputed chunk is one line on stderr
        frame = grid_from_spec(args.spec, checkpoint=args.checkpoint, threads=args.jobs, strict=args.strict)
    print(f"{frame.attrs['model']} model; {frame.attrs['vehicle']}", file=sys.stderr)
    checks.write_text(args.out, frame.to_csv(float_format="%.12g"))
    print(f"{len(frame)} grid points -> {args.out}")
    return 0


def register(sub: Any) -> None:
    """Add the ``study`` subcommand to the ``bikestab`` parser's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``bikestab`` parser.

    Examples
    --------
    >>> from bikestab.cli import build_parser
    >>> args = build_parser().parse_args(["study", "ebike", "--quick"])
    >>> args.study, args.bike, args.quick
    ('ebike', 'benchmark', True)
    """
    st = sub.add_parser("study", help="design studies: factorial, grid, sobol, ebike, motorcycle",
                        description="Design studies; each writes its tables and figures to a folder.")  # fmt: skip
    kinds = st.add_subparsers(dest="study", required=True, title="studies", metavar="STUDY")
    f = kinds.add_parser("factorial", help="2^k factorial of tyre and compliance factors (the main job)",
                         description="The 2^k factorial study of tyre and compliance factors (Doria & Roa\n"
                         "2017): every index of every run, effects, ANOVA, correlations, one-factor\n"
                         "curves and report.md.")  # fmt: skip
    f.add_argument("--bikes", default="benchmark,pista_rider", help="comma-separated bundled names or files")
    f.add_argument("--factors", default=None, help="factor file (default: the bundled Doria & Roa 2017 table)")
    f.add_argument("--speeds", default="0:25",
                   help="speed range start:stop [m/s] of the indexes (integrated adaptively: no step)")  # fmt: skip
    f.add_argument("--model", default="extended", choices=MODEL_KINDS,
                   help="model kind; the tyre and compliance factors need extended or rigid")  # fmt: skip
    f.add_argument("--out", default="study_factorial", help="output directory")
    strict_option(f)
    f.add_argument("--jobs", type=checks.jobs, default=None,
                   help=f"threads, 1..{checks.MAX_JOBS} (default: all cores)")  # fmt: skip
    f.set_defaults(func=_factorial)
    g = kinds.add_parser("grid", help="dense parameter grid from a TOML specification",
                         description="Indexes and critical speeds over a dense grid of parameter levels\n"
                         "(a TOML specification: bike, model, speeds, [params]); one CSV row per point.")  # fmt: skip
    g.add_argument("spec", help="grid specification (TOML)")
    g.add_argument("--out", default="grid.csv", help="CSV output (one row per point)")
    g.add_argument("--checkpoint", default=None, help="folder for resumable chunks (default: none, not resumable)")
    strict_option(g)
    g.add_argument("--jobs", type=checks.jobs, default=None,
                   help=f"threads, 1..{checks.MAX_JOBS} (default: all cores)")  # fmt: skip
    g.set_defaults(func=_grid)
    from bikestab.cli import sensitivity

    sensitivity.register(kinds)
    e = kinds.add_parser("ebike", help="trail, tilt, hub motor, battery position and mass (Whipple)",
                         description="The e-bike design study: trail, head tube tilt, hub motor, battery position\n"
                         "and mass against the self-stable speed range (Whipple model).")  # fmt: skip
    e.add_argument("--bike", default="benchmark", help="bundled name or parameter file")
    e.add_argument("--out", default="study_ebike", help="output directory")
    strict_option(e)
    e.add_argument("--quick", action="store_true", help="coarse levels (seconds)")
    e.set_defaults(func=_ebike)
    m = kinds.add_parser("motorcycle", help="Electra-Glide weave and wobble (extended model)",
                         description="The motorcycle study: weave and wobble of the Electra-Glide against speed\n"
                         "(rigid front and extended model), with the saddle-force responses.")  # fmt: skip
    m.add_argument("--vehicle", default="electra_glide", help="bundled vehicle or vehicle file with a [tyre] table")
    m.add_argument("--out", default="study_motorcycle", help="output directory")
    m.add_argument("--quick", action="store_true", help="coarse speed grid")
    strict_option(m)
    m.add_argument("--variations", action="store_true",
                   help="the Calspan variation study instead (calspan_variations.csv, .png)")  # fmt: skip
    m.add_argument("--only", default=None,
                   help="with --variations: keys, key prefixes or groups, comma-separated")  # fmt: skip
    m.add_argument("--laws", default="linear,saturating,cubic",
                   help="with --variations: time-domain tyre laws, comma-separated")  # fmt: skip
    m.add_argument("--config", default="relaxation",
                   help="with --variations: the model's tyre lag and aerodynamics, 'relaxation' (the bundled "
                        "vehicle's), 'relaxation + aero', 'no lag' or 'no lag + aero'")  # fmt: skip
    m.set_defaults(func=_motorcycle)
