"""Command line: ``bikestab eig BIKE [--speeds 0:10:0.01] [--out eig.csv] [--plot eig.png]``.

``bikestab simulate BIKE --model extended --speed 13 --disturbance steer-impulse
[--tyres saturating] [--plot out.png] [--out out.csv]``: a time response, its roll
metrics on stderr.

``BIKE`` is a bundled name (``bikestab list``) or a parameter file (.toml, .yml,
BicycleParameters ``*Benchmark.txt``), loaded by :meth:`bikestab.Vehicle.load`; the
model is built by :meth:`bikestab.Vehicle.model`. ``--model``, ``--tyre``, ``--compliance``,
``--rigid-front`` (= ``--model rigid``) and ``--c-delta`` override the vehicle's own parts;
the first line on stderr says which tyres, compliance and damper were used. Speed ranges
``start:stop:step`` include stop.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from bikestab.bicycle import Bicycle, bundled_names
from bikestab.extended import Extended
from bikestab.kinds import MODEL_KINDS, check_kind
from bikestab.speeds import parse_speeds
from bikestab.tables import critical_speeds, critical_table, eigen_table
from bikestab.vehicle import Vehicle


def load_bike(spec: str) -> Bicycle:
    """The bicycle of a bundled vehicle or a file (``Vehicle.load(spec).bike``)."""
    return Vehicle.load(spec).bike


#: Tyre and compliance levels of the Doria & Roa (2017) table the options accept.
LEVELS = ("nominal", "low", "high")


def vehicle_from_args(args: argparse.Namespace) -> tuple[Vehicle, str]:
    """The vehicle of ``args.bike`` with the options as overrides (an option left out keeps
    the vehicle's own part), and the model kind (``--rigid-front``: ``rigid``)."""
    from bikestab.tyres import Compliance, Tyre

    veh = Vehicle.load(args.bike)
    kind = check_kind(args.model if args.model is not None else veh.kind, "--model")
    if args.rigid_front:
        if kind == "whipple" and args.model is not None:
            raise ValueError("--rigid-front: the Whipple model has no front frame compliance; use --model rigid")
        kind = "rigid"
    if args.tyre is not None:
        veh = veh.with_tyre(Tyre.level(args.tyre), source=f"Doria & Roa 2017 {args.tyre} (--tyre)")
    if args.compliance is not None:
        veh = veh.with_compliance(Compliance.level(args.compliance),
                                  source=f"Doria & Roa 2017 {args.compliance} (--compliance)")  # fmt: skip
    if args.c_delta is not None:
        veh = veh.with_c_delta(args.c_delta, source="--c-delta")
    return veh.with_kind(kind), kind


def _cmd_eig(args: argparse.Namespace) -> int:
    veh, kind = vehicle_from_args(args)
    bike = veh.bike
    speeds = parse_speeds(args.speeds)
    model = veh.model(kind)
    ev = model.eigenvalues(speeds, threads=args.jobs)
    crit = critical_speeds(model, float(np.min(speeds)), float(np.max(speeds)))
    print(f"{bike.name}: {kind} model; {veh.describe(kind)}", file=sys.stderr)
    print(
        f"{bike.name}: weave speed {crit['weave_speed']:.10f} m/s, capsize speed "
        f"{crit['capsize_speed']:.10f} m/s, coalescence {crit['coalescence_speed']:.10f} m/s",
        file=sys.stderr,
    )
    table = eigen_table(speeds, ev)
    if args.out:
        Path(args.out).write_text(table, encoding="utf-8")
        print(f"wrote {len(speeds)} speeds x {ev.shape[1]} eigenvalues to {args.out}")
    elif not args.plot:
        sys.stdout.write(table)
    if args.critical:
        Path(args.critical).write_text(critical_table(crit), encoding="utf-8")
        print(f"wrote {len(crit['events'])} critical speeds to {args.critical}", file=sys.stderr)
    if args.plot:
        import matplotlib.pyplot as plt

        from bikestab.plots import plot_eigenvalues, plot_real_and_frequency

        if kind == "whipple":
            marks = {"weave": crit["weave_speed"], "capsize": crit["capsize_speed"]}
            fig = plot_eigenvalues(speeds, ev, marks, title=f"{bike.name}: Whipple model")
        else:
            front = "rigid" if isinstance(model, Extended) and model.rigid_front else "compliant"
            fig = plot_real_and_frequency(speeds, ev, title=f"{bike.name}: extended model ({front} front)")
        fig.savefig(args.plot, dpi=150)
        plt.close(fig)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from bikestab.sim import Disturbance

    veh, kind = vehicle_from_args(args)
    model = veh.model(kind)
    print(f"{veh.bike.name}: {kind} model; {veh.describe(kind)}", file=sys.stderr)
    d = Disturbance.named(args.disturbance)
    if args.amplitude is not None:
        d = Disturbance(**{**d.__dict__, "amplitude": args.amplitude})
    speed: object = args.speed
    if args.speed_end is not None:
        speed = ([0.0, args.t_end], [args.speed, args.speed_end])
    r = model.simulate(args.t_end, args.dt, speed=speed, disturbance=d, tyres=args.tyres)
    m = r.metrics("phi")
    print(
        f"{r.title}: roll frequency {m.frequency:.4f} Hz, exponent {m.exponent:.4f} 1/s, "
        f"T_1/2 {m.t_half:.4f} s, T_2 {m.t_double:.4f} s ({m.peaks} peaks)",
        file=sys.stderr,
    )
    if args.out:
        r.frame.to_csv(args.out, float_format="%.17g")
        print(f"wrote {len(r.frame)} samples to {args.out}", file=sys.stderr)
    elif not args.plot:
        sys.stdout.write(r.frame.to_csv(float_format="%.17g"))
    if args.plot:
        import matplotlib.pyplot as plt

        fig = r.plot()
        fig.savefig(args.plot, dpi=150)
        plt.close(fig)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def _vehicle_options(p: argparse.ArgumentParser) -> None:
    """``--model``, ``--tyre``, ``--compliance``, ``--rigid-front``, ``--c-delta``: overrides
    of the vehicle's own parts (left out: the vehicle's own)."""
    p.add_argument("--model", default=None, choices=MODEL_KINDS,
                   help="model kind (default: the vehicle's own, whipple for the bundled ones)")  # fmt: skip
    p.add_argument("--tyre", default=None, choices=LEVELS,
                   help="both tyres at this Doria & Roa (2017) level (default: the vehicle's own)")  # fmt: skip
    p.add_argument("--compliance", default=None, choices=LEVELS,
                   help="twist compliance at this level of the same table (default: the vehicle's own)")  # fmt: skip
    p.add_argument("--rigid-front", action="store_true", help="the same as --model rigid")
    p.add_argument("--c-delta", type=float, default=None,
                   help="steering damper [N m s/rad] (default: the vehicle's own)")  # fmt: skip


def _cmd_list(args: argparse.Namespace) -> int:
    for name in bundled_names():
        print(name)
    return 0


def _cmd_serve(args: argparse.Namespace) -> int:
    try:
        from bikestab.explorer.app import serve
    except ImportError as e:
        raise ValueError(f"the explorer needs the serve extra: pip install 'bikestab[serve]' ({e})") from None
    serve(host=args.host, port=args.port)
    return 0


def _cmd_docs(args: argparse.Namespace) -> int:
    from bikestab.cli.docs import build

    return build(root=args.root, examples_only=args.examples_only, strict=not args.no_strict)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``bikestab`` command."""
    p = argparse.ArgumentParser(prog="bikestab", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    e = sub.add_parser("eig", help="eigenvalues against speed")
    e.add_argument("bike", help="bundled name or parameter file")
    e.add_argument("--speeds", default="0:10:0.01", help="start:stop:step in m/s, stop included")
    _vehicle_options(e)
    e.add_argument("--out", help="CSV file for the eigenvalues")
    e.add_argument("--plot", help="PNG file for the eigenvalue plot")
    e.add_argument("--critical", help="CSV file for the critical speeds (mode, speed, crossing)")
    e.add_argument("--jobs", type=int, default=None, help="threads (default: all cores)")
    e.set_defaults(func=_cmd_eig)
    s = sub.add_parser("simulate", help="time response to a disturbance")
    s.add_argument("bike", help="bundled name or parameter file")
    _vehicle_options(s)
    s.add_argument("--speed", type=float, required=True, help="forward speed [m/s] (start of a ramp)")
    s.add_argument("--speed-end", type=float, default=None, help="ramp linearly to this speed at t-end")
    s.add_argument(
        "--disturbance",
        default="steer-impulse",
        choices=["steer-impulse", "steer-pulse", "saddle-sine", "roll-impulse", "none"],
    )
    s.add_argument(
        "--amplitude",
        type=float,
        default=None,
        help="disturbance amplitude (impulse N m s, pulse N m, force N); default per kind",
    )
    s.add_argument("--tyres", default="linear", choices=["linear", "saturating"])
    s.add_argument("--t-end", type=float, default=10.0, help="duration [s]")
    s.add_argument("--dt", type=float, default=0.001, help="output interval [s]")
    s.add_argument("--out", help="CSV file of the response")
    s.add_argument("--plot", help="PNG file of roll, steer, twist and yaw rate")
    s.set_defaults(func=_cmd_simulate)
    ls = sub.add_parser("list", help="bundled vehicles")
    ls.set_defaults(func=_cmd_list)
    from bikestab.cli.study import register as register_study

    register_study(sub)
    sv = sub.add_parser("serve", help="the live design explorer in the browser")
    sv.add_argument("--port", type=int, default=8050, help="TCP port (default 8050)")
    sv.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    sv.set_defaults(func=_cmd_serve)
    dc = sub.add_parser("docs", help="build the documentation site")
    dc_sub = dc.add_subparsers(dest="docs_command", required=True)
    db = dc_sub.add_parser("build", help="run the examples, then mkdocs build into site/")
    db.add_argument("--root", default=".", help="the repository (holds mkdocs.yml; default .)")
    db.add_argument("--examples-only", action="store_true", help="only regenerate the gallery")
    db.add_argument("--no-strict", action="store_true", help="do not fail on mkdocs warnings")
    db.set_defaults(func=_cmd_docs)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point; bad input exits with status 2 and a one-line message."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, TypeError) as e:
        print(f"bikestab: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
