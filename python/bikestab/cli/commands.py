"""Command line: ``bikestab eig BIKE [--speeds 0:10:0.01] [--out eig.csv] [--plot eig.png]``.

``bikestab simulate BIKE --model extended --speed 13 --disturbance steer-impulse
[--tyres saturating] [--state phi] [--mode weave] [--plot out.png] [--out out.csv]``: a
time response, the metrics of one mode of one state on stderr (the CSV on stdout only
with ``--out -``).

``BIKE`` is a bundled name (``bikestab list``) or a parameter file (.toml, .yml,
BicycleParameters ``*Benchmark.txt``), loaded by :meth:`bikestab.Vehicle.load`; the
model is built by :meth:`bikestab.Vehicle.model`. ``--model``, ``--tyres``, ``--compliance``,
``--rigid-front`` (= ``--model rigid``) and ``--c-delta`` override the vehicle's own parts;
``--strict true|false|K`` says how a file's inertias that are not a rigid body's load;
the first line on stderr says which tyres, compliance and damper were used. Speed ranges
``start:stop:step`` include stop.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

import bikestab.cli.checks as checks
from bikestab import __version__
from bikestab._mpl import save_png
from bikestab.bicycle import bundled_names
from bikestab.cli.vocabulary import LEVELS, strict_option, tyre_options
from bikestab.extended import Extended
from bikestab.kinds import MODEL_KINDS, check_kind
from bikestab.sim import DISTURBANCE_NAMES
from bikestab.speeds import parse_speeds
from bikestab.tables import critical_speeds, critical_table, eigen_table
from bikestab.vehicle import Vehicle

__all__ = ["LEVELS", "build_parser", "main", "save_figure", "vehicle_from_args"]


def vehicle_from_args(args: argparse.Namespace) -> tuple[Vehicle, str]:
    """The vehicle of ``args.bike`` with the options as overrides (an option left out keeps
    the vehicle's own part), and the model kind (``--rigid-front``: ``rigid``)."""
    from bikestab.tyres import Compliance, Tyre

    veh = Vehicle.load(args.bike, strict=getattr(args, "strict", 3.0))
    kind = check_kind(args.model if args.model is not None else veh.kind, "--model")
    if args.rigid_front:
        if kind == "whipple" and args.model is not None:
            raise ValueError("--rigid-front: the Whipple model has no front frame compliance; use --model rigid")
        kind = "rigid"
    level, law = getattr(args, "tyres", None) or (None, None)
    if law is not None and getattr(args, "command", None) != "simulate":
        raise ValueError(f"--tyres {law}: a tyre force law acts in the time domain only (bikestab simulate); "
                         "eigenvalues are those of the linear tyres")  # fmt: skip
    if level is not None:
        veh = veh.with_tyre(Tyre.level(level), source=f"Doria & Roa 2017 {level} (--tyres)")
    lag = getattr(args, "tyre_lag", None)
    if lag is not None:
        veh = veh.with_tyre(veh.front_tyre.replace(lag=lag), veh.rear_tyre.replace(lag=lag),
                            source=f"{veh.sources.get('tyres', 'given')} with --tyre-lag")  # fmt: skip
    if args.compliance is not None:
        veh = veh.with_compliance(Compliance.level(args.compliance),
                                  source=f"Doria & Roa 2017 {args.compliance} (--compliance)")  # fmt: skip
    if args.c_delta is not None:
        veh = veh.with_c_delta(args.c_delta, source="--c-delta")
    return veh.with_kind(kind), kind


def save_figure(fig: Any, path: str) -> None:
    """Save ``fig`` to exactly ``path``: in the format its suffix names (``.pdf``, ``.svg``,
    ...), PNG for any other or no suffix (matplotlib would append ``.png`` to the name);
    then close it and say so on stderr.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (closed here, also when saving fails).
    path : str
        The file to write.

    Returns
    -------
    None

    Examples
    --------
    >>> import matplotlib.figure, os, tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_figure(matplotlib.figure.Figure(), os.path.join(d, "plot"))
    ...     os.listdir(d)
    ['plot']
    """
    import matplotlib.pyplot as plt

    try:
        suffix = Path(path).suffix.lower().lstrip(".")
        fmt = suffix if suffix in fig.canvas.get_supported_filetypes() else "png"
        if fmt == "png":
            save_png(fig, path, dpi=150)
        else:
            fig.savefig(path, dpi=150, format=fmt)
    finally:
        plt.close(fig)
    print(f"wrote {path}", file=sys.stderr)


def _speed_or_none(v: float, lo: float, hi: float) -> str:
    """A critical speed for the terminal: ``"4.2923825363 m/s"``, or ``"none in [lo, hi] m/s"``
    when the search found none (NaN; one speed is no range to search)."""
    return f"{v:.10f} m/s" if np.isfinite(v) else f"none in [{lo:g}, {hi:g}] m/s"


def _cmd_eig(args: argparse.Namespace) -> int:
    for option in ("out", "plot", "critical"):
        checks.output_file(getattr(args, option), f"--{option}")
    veh, kind = vehicle_from_args(args)
    bike = veh.bike
    speeds = parse_speeds(args.speeds)
    model = veh.model(kind)
    ev = model.eigenvalues(speeds, threads=args.jobs)
    lo, hi = float(np.min(speeds)), float(np.max(speeds))
    crit = critical_speeds(model, lo, hi)  # NaN: none in the range
    print(f"{bike.name}: {kind} model; {veh.describe(kind)}", file=sys.stderr)
    found = [f"{what} {_speed_or_none(crit[key], lo, hi)}" for what, key in
             (("weave speed", "weave_speed"), ("capsize speed", "capsize_speed"),
              ("coalescence", "coalescence_speed"))]  # fmt: skip
    print(f"{bike.name}: {', '.join(found)}", file=sys.stderr)
    table = eigen_table(speeds, ev)
    if args.out:
        checks.write_text(args.out, table)
        print(f"wrote {len(speeds)} speeds x {ev.shape[1]} eigenvalues to {args.out}")
    elif not args.plot:
        sys.stdout.write(table)
    if args.critical:
        checks.write_text(args.critical, critical_table(crit))
        print(f"wrote {len(crit['events'])} critical speeds to {args.critical}", file=sys.stderr)
    if args.plot:
        from bikestab.plots import plot_eigenvalues, plot_real_and_frequency

        if kind == "whipple":
            marks = {"weave": crit["weave_speed"], "capsize": crit["capsize_speed"]}
            fig = plot_eigenvalues(speeds, ev, marks, title=f"{bike.name}: Whipple model")
        else:
            front = "rigid" if isinstance(model, Extended) and model.rigid_front else "compliant"
            fig = plot_real_and_frequency(speeds, ev, title=f"{bike.name}: extended model ({front} front)")
        save_figure(fig, args.plot)
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from bikestab.sim import Disturbance

    for option in ("out", "plot"):
        checks.output_file(getattr(args, option), f"--{option}")
    veh, kind = vehicle_from_args(args)
    model = veh.model(kind)
    d = Disturbance.named(args.disturbance)
    if args.amplitude is not None:
        d = Disturbance(**{**d.__dict__, "amplitude": args.amplitude})
    speed: object = args.speed
    if args.speed_end is not None:
        speed = ([0.0, args.t_end], [args.speed, args.speed_end])
    tyres = (args.tyres or (None, None))[1] or "linear"
    if args.state not in model.state_names:
        raise ValueError(f"--state {args.state!r}: the {kind} model's states are {', '.join(model.state_names)}")
    r = model.simulate(args.t_end, args.dt, speed=speed, disturbance=d, tyres=tyres)
    # said after the simulation's own checks, so that a bad value is one line on stderr
    print(f"{veh.bike.name}: {kind} model; {veh.describe(kind)}", file=sys.stderr)
    m = r.metrics(args.state, mode=args.mode)
    which = "" if not m.mode else f"{m.mode} mode ({'asked for' if args.mode else 'dominant'}), "
    print(
        f"{r.title}: {args.state}: {which}frequency {m.frequency:.4f} Hz, exponent {m.exponent:.4f} 1/s, "
        f"T_1/2 {m.t_half:.4f} s, T_2 {m.t_double:.4f} s, damping ratio {m.damping_ratio:.4f} ({m.peaks} peaks)",
        file=sys.stderr,
    )
    if m.mode:
        modes = ", ".join(f"{n} {e.real:.3f}{e.imag:+.3f}i 1/s" for n, e in _oscillatory(r, float(args.speed)))
        print(f"{veh.bike.name}: oscillatory modes of the linear model at {args.speed:g} m/s: {modes} "
              "(--mode NAME measures another)", file=sys.stderr)  # fmt: skip
    if args.out == "-":
        sys.stdout.write(r.frame.to_csv(float_format="%.17g"))
    elif args.out:
        checks.write_text(args.out, r.frame.to_csv(float_format="%.17g"))
        print(f"wrote {len(r.frame)} samples to {args.out}", file=sys.stderr)
    if args.plot:
        save_figure(r.plot(), args.plot)
    return 0


def _oscillatory(r: Any, speed: float) -> list[tuple[str, complex]]:
    """The ``+Im`` eigenvalue of each oscillatory mode of the response's model, by name."""
    seen: dict[str, complex] = {}
    for name, e in r._labelled(speed):
        if e.imag > 0 and name not in seen:
            seen[name] = e
    return sorted(seen.items(), key=lambda kv: kv[1].imag)


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """``--help`` of every ``bikestab`` command: descriptions keep their line breaks, and
    every option's help ends with its default (:meth:`help_with_default`)."""

    @staticmethod
    def help_with_default(action: argparse.Action) -> str:
        """The help of ``action`` with ``(default: ...)`` appended, unless the help already
        says its default (a default of None has to: "default: the vehicle's own"), the
        option is required, or it is a positional argument or ``--help``/``--version``.

        Parameters
        ----------
        action : argparse.Action
            An action of a parser.

        Returns
        -------
        str
            Help text (``%``-formatted by argparse).

        Examples
        --------
        >>> p = argparse.ArgumentParser()
        >>> HelpFormatter.help_with_default(p.add_argument("--dt", type=float, default=0.001, help="step [s]"))
        'step [s] (default: %(default)s)'
        >>> HelpFormatter.help_with_default(p.add_argument("--quick", action="store_true", help="coarse levels"))
        'coarse levels (default: off)'
        """
        text = action.help or ""
        if "default" in text or action.required or not action.option_strings or action.default is argparse.SUPPRESS:
            return text
        if isinstance(action, argparse._StoreTrueAction):
            return f"{text} (default: off)"
        return f"{text} (default: %(default)s)"

    def _get_help_string(self, action: argparse.Action) -> str:
        return self.help_with_default(action)

    def add_argument(self, action: argparse.Action) -> None:
        super().add_argument(action)
        if isinstance(action, argparse._SubParsersAction) and action.choices:
            # argparse measures the subcommand names at the section's indent but prints
            # them one level deeper: without this a long name wraps its summary onto a
            # line of its own.
            longest = max(map(len, action.choices)) + self._current_indent + 2 * self._indent_increment
            self._action_max_length = max(self._action_max_length, longest)


class Parser(argparse.ArgumentParser):
    """An argument parser with :class:`HelpFormatter` (its subcommands' parsers too) whose
    errors are one line, ``bikestab: error: COMMAND: ...``, and exit status 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> Any:  # noqa: D102 - argparse's hook
        command = self.prog.removeprefix("bikestab").strip()
        where = f"{command}: " if command else ""
        self.exit(2, f"bikestab: error: {where}{checks.one_line(ValueError(message))} (see {self.prog} --help)\n")


def _vehicle_options(p: argparse.ArgumentParser, laws: bool = False) -> None:
    """``--model``, ``--tyres``, ``--compliance``, ``--rigid-front``, ``--c-delta``: overrides
    of the vehicle's own parts (left out: the vehicle's own); ``laws``: ``--tyres`` takes a
    force law too (``simulate``)."""
    p.add_argument("--model", default=None, choices=MODEL_KINDS,
                   help="model kind (default: the vehicle's own, whipple for the bundled ones)")  # fmt: skip
    tyre_options(p, laws)
    p.add_argument("--compliance", default=None, choices=LEVELS,
                   help="twist compliance at this level of the same table (default: the vehicle's own)")  # fmt: skip
    p.add_argument("--rigid-front", action="store_true", help="rigid front frame: the same as --model rigid")
    p.add_argument("--c-delta", type=checks.finite, default=None,
                   help="steering damper [N m s/rad] (default: the vehicle's own)")  # fmt: skip
    strict_option(p)


def _cmd_list(args: argparse.Namespace) -> int:
    for name in bundled_names():
        print(name)
    return 0


def _cmd_serve(args: argparse.Namespace) -> int:
    try:
        from bikestab.explorer.app import serve
    except ImportError as e:
        raise ValueError(f"the explorer needs the serve extra: pip install 'bikestab[serve]' ({e})") from None
    checks.listen_address(args.host, args.port)
    serve(host=args.host, port=args.port, strict=args.strict)
    return 0


def _cmd_docs(args: argparse.Namespace) -> int:
    from bikestab.cli.docs import build

    return build(root=args.root, examples_only=args.examples_only, strict=not args.no_strict)


#: What ``bikestab --help`` says above the list of commands (plain text, no markup).
DESCRIPTION = """\
Exact and fast linear stability analysis of bicycles and motorcycles.

BIKE is a bundled vehicle (see bikestab list) or a vehicle or parameter file (.toml,
.yml, or a BicycleParameters *Benchmark.txt). The vehicle's own tyres, compliance and
steering damper are used unless --model, --tyres, --compliance, --rigid-front or
--c-delta override them; the first line on stderr says which were used. Speed ranges
are start:stop:step in m/s, stop included."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``bikestab`` command.

    Returns
    -------
    argparse.ArgumentParser
        With the subcommands ``eig``, ``simulate``, ``list``, ``study``, ``serve`` and
        ``docs``; every parser formats its help with :class:`HelpFormatter`.

    Examples
    --------
    >>> args = build_parser().parse_args(["eig", "benchmark", "--speeds", "0:5:1"])
    >>> args.command, args.bike, args.speeds, args.model
    ('eig', 'benchmark', '0:5:1', None)
    """
    p = Parser(prog="bikestab", description=DESCRIPTION,
               epilog="Run bikestab COMMAND --help for the options of a command.")  # fmt: skip
    p.add_argument("--version", action="version", version=f"bikestab {__version__}",
                   help="print the version (bikestab X.Y.Z) and exit")  # fmt: skip
    sub = p.add_subparsers(dest="command", required=True, title="commands", metavar="COMMAND")
    e = _command(sub, "eig", "eigenvalues against speed, the critical speeds, a plot",
                 "Eigenvalues of the vehicle's model at every speed (a CSV table on stdout or\n"
                 "in --out), its weave, capsize and coalescence speeds on stderr, and optionally\n"
                 "a plot and the table of every critical speed.")  # fmt: skip
    e.add_argument("bike", help="bundled name or parameter file")
    e.add_argument("--speeds", default="0:10:0.01", help="start:stop:step in m/s, stop included")
    _vehicle_options(e)
    e.add_argument("--out", help="CSV file for the eigenvalues (default: the table on stdout)")
    e.add_argument("--plot", help="PNG file for the eigenvalue plot (default: no plot)")
    e.add_argument("--critical", help="CSV file for the critical speeds: mode, speed, crossing (default: none)")
    e.add_argument("--jobs", type=checks.jobs, default=None,
                   help=f"threads, 1..{checks.MAX_JOBS} (default: all cores)")  # fmt: skip
    e.set_defaults(func=_cmd_eig)
    s = _command(sub, "simulate", "time response to a disturbance, its roll metrics",
                 "Time response of the vehicle's model to a disturbance (a CSV table in --out,\n"
                 "on stdout with --out -; optionally a plot); on stderr the frequency, exponent,\n"
                 "T_1/2 and T_2 of one mode of one state: the dominant mode (named), or --mode.")  # fmt: skip
    s.add_argument("bike", help="bundled name or parameter file")
    _vehicle_options(s, laws=True)
    s.add_argument("--speed", type=float, required=True,
                   help="forward speed [m/s], required; the start of a ramp with --speed-end")  # fmt: skip
    s.add_argument("--speed-end", type=float, default=None,
                   help="ramp linearly to this speed [m/s] at --t-end (default: constant speed)")  # fmt: skip
    s.add_argument("--disturbance", default="steer-impulse", choices=list(DISTURBANCE_NAMES),
                   help="what disturbs the vehicle: steer or roll torque, lateral force at the saddle")  # fmt: skip
    s.add_argument(
        "--amplitude",
        type=float,
        default=None,
        help="disturbance amplitude: impulse N m s, pulse N m, force N (default: the named disturbance's)",
    )
    s.add_argument("--t-end", type=float, default=10.0, help="duration [s]")
    s.add_argument("--dt", type=float, default=0.001, help="output interval [s]")
    s.add_argument("--state", default="phi", help="the state whose metrics are reported (phi roll, delta steer, ...)")
    s.add_argument("--mode", default=None,
                   help="the mode measured: weave, wobble, capsize, ... (default: the dominant, named)")  # fmt: skip
    s.add_argument("--out", help="CSV file of the response, - for stdout (default: none)")
    s.add_argument("--plot", help="PNG file of roll, steer, twist and yaw rate (default: no plot)")
    s.set_defaults(func=_cmd_simulate)
    ls = _command(sub, "list", "the bundled vehicles, one name a line", "The names of the bundled vehicles.")
    ls.set_defaults(func=_cmd_list)
    from bikestab.cli.study import register as register_study

    register_study(sub)
    sv = _command(sub, "serve", "the live design explorer in the browser",
                  "The live design explorer: a local web server (needs the serve extra).")  # fmt: skip
    sv.add_argument("--port", type=checks.port, default=8050, help="TCP port, 1..65535")
    sv.add_argument("--host", default="127.0.0.1", help="address to listen on")
    strict_option(sv)  # of the files uploaded in the page
    sv.set_defaults(func=_cmd_serve)
    dc = _command(sub, "docs", "build the documentation site (in a source checkout)",
                  "The documentation site, built from a source checkout of bikestab.")  # fmt: skip
    dc_sub = dc.add_subparsers(dest="docs_command", required=True, title="commands", metavar="COMMAND")
    db = _command(dc_sub, "build", "run the examples, then mkdocs build into site/",
                  "Run every script in examples/ (the gallery), then mkdocs build --strict into\n"
                  "site/. Needs a source checkout and the docs extra: pip install 'bikestab[docs]'.")  # fmt: skip
    db.add_argument("--root", default=".", help="the repository checkout (holds mkdocs.yml and examples/)")
    db.add_argument("--examples-only", action="store_true", help="only regenerate the gallery")
    db.add_argument("--no-strict", action="store_true", help="do not fail on mkdocs warnings")
    db.set_defaults(func=_cmd_docs)
    return p


def _command(sub: Any, name: str, summary: str, description: str) -> argparse.ArgumentParser:
    """A subcommand: ``summary`` is its line in the parent's list, ``description`` heads its
    own ``--help``."""
    return sub.add_parser(name, help=summary, description=description)


@contextlib.contextmanager
def _one_line_warnings() -> Iterator[None]:
    """Print a warning of a parameter file as ``bikestab: warning: ...`` on stderr, without
    the source line Python shows (``warnings.formatwarning``: a warning that is recorded,
    e.g. by a test, is still recorded)."""
    import warnings

    from bikestab.errors import ParameterFileWarning

    default = warnings.formatwarning

    def one_line(message: Any, category: type[Warning], *rest: Any, **kw: Any) -> str:
        if issubclass(category, ParameterFileWarning):
            return f"bikestab: warning: {checks.one_line(message)}\n"
        return default(message, category, *rest, **kw)

    warnings.formatwarning = one_line  # type: ignore[assignment]
    try:
        yield
    finally:
        warnings.formatwarning = default


def main(argv: list[str] | None = None) -> int:
    """Entry point: any error is the one line ``bikestab: error: ...`` on stderr and exit
    status 2 (argparse's own errors too, through :meth:`Parser.error`), never a traceback:
    bad values (ValueError, TypeError), files that cannot be read or written (OSError),
    memory exhausted (MemoryError); Ctrl-C exits with status 130, and any other exception
    (a bug) is one line with status 1 (``BIKESTAB_TRACEBACK=1`` re-raises it)."""
    args = build_parser().parse_args(argv)
    try:
        with _one_line_warnings():
            code = int(args.func(args))
        sys.stdout.flush()
        return code
    except BrokenPipeError:  # the reader went away (bikestab eig benchmark | head): not an error of ours
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except (ValueError, TypeError, OSError) as e:
        print(f"bikestab: error: {checks.one_line(e)}", file=sys.stderr)
        return 2
    except MemoryError:
        print("bikestab: error: out of memory (use a smaller range or grid)", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("bikestab: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # a bug of ours: still one line; BIKESTAB_TRACEBACK=1 shows where
        if os.environ.get("BIKESTAB_TRACEBACK"):
            raise
        print(f"bikestab: error: internal error {type(e).__name__}: {checks.one_line(e)} (please report it; "
              "BIKESTAB_TRACEBACK=1 shows the traceback)", file=sys.stderr)  # fmt: skip
        return 1


def _nothing_left_running() -> bool:
    """Whether only the main thread is left and no child process (multiprocessing's) alive:
    then nothing needs the interpreter's cleanup at exit."""
    import threading

    if any(t is not threading.main_thread() and not t.daemon and t.is_alive() for t in threading.enumerate()):
        return False
    mp = sys.modules.get("multiprocessing")
    return mp is None or not mp.active_children()


def run(argv: list[str] | None = None) -> NoReturn:
    """The ``bikestab`` command: :func:`main`, then exit with its status.

    The interpreter's teardown at exit frees every object of numpy, pandas, matplotlib and
    scipy one by one, a noticeable part of a short command's time (docs/performance.md).
    Once the output is flushed and nothing else runs (no thread but the main one, no
    child process), the process exits at once instead (``os._exit``; mypy's ``hard_exit``
    does the same). The files the commands write are closed by then; if a thread or a
    child process is still alive, the interpreter exits as usual.

    Parameters
    ----------
    argv : list of str or None, default None
        The arguments (None: ``sys.argv[1:]``).

    Returns
    -------
    NoReturn
        It exits with :func:`main`'s status (0 success, 1 internal error, 2 bad input, 130
        interrupted).

    Examples
    --------
    >>> import subprocess, sys
    >>> subprocess.run([sys.executable, "-c", "from bikestab.cli import run; run(['list'])"],
    ...                capture_output=True).returncode
    0
    """
    code = main(argv)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (BrokenPipeError, ValueError):  # the reader went away, or the stream was closed
        sys.exit(code)
    if _nothing_left_running():
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    run()
