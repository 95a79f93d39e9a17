"""CPU cost of the main job's figures, drawn in one process (issue 19, target 3).

Run: ``python benches/study_figures.py [--repeat 3] [--calls] [--bikes benchmark,pista_rider]``.

Computes the factorial study of ``bikestab study factorial`` once (the bundled Doria & Roa
factors, 0-25 m/s), then calls ``bikestab.studies.factorial.write_figures`` ``--repeat``
times into a temporary folder after one untimed call (imports, caches) and prints the
CPU time of each figure (its build and ``savefig``, ``time.process_time``) and of the
whole call, median and minimum over the repeats; ``--calls`` also counts the Python
function calls of one call (``cProfile``), which the machine's load does not change. It
uses only the public API, so ``PYTHONPATH=OTHER/python python benches/study_figures.py``
times another version's figures the same way (the study's data are the same).

CPU time on a shared machine spreads by 15-30% from round to round; instructions do not.
``--study FILE`` keeps the computed study in FILE (pickled; computed once, then read), and
``--bare K`` only calls ``write_figures`` K times, untimed, for a counter such as
callgrind: the instructions of one call are those of ``--bare 2`` minus ``--bare 1``::

    python benches/study_figures.py --study /tmp/study.pkl --bare 0   # compute and keep it
    valgrind --tool=callgrind --callgrind-out-file=/dev/null \
        python benches/study_figures.py --study /tmp/study.pkl --bare 1   # "Collected : N1"
    ... --bare 2                                                          # N2; N2 - N1 per call

(``python`` the interpreter itself, not a shell shim such as pyenv's, which valgrind would
count instead.)
"""

from __future__ import annotations

import argparse
import os
import pickle
import statistics
import tempfile
import time
from importlib import resources
from pathlib import Path


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--calls", action="store_true", help="count the Python calls of one call (cProfile)")
    p.add_argument("--bikes", default="benchmark,pista_rider")
    p.add_argument("--study", default=None, help="pickle of the study: read if it exists, else computed and written")
    p.add_argument("--bare", type=int, default=None, metavar="K", help="only call write_figures K times, untimed")
    args = p.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.figure

    from bikestab.studies import factorial
    from bikestab.studies.doe import FactorialDesign
    from bikestab.vehicle import Vehicle

    bikes = [Vehicle.load(b) for b in args.bikes.split(",")]
    if args.study is not None and Path(args.study).exists():
        with open(args.study, "rb") as fh:
            study = pickle.load(fh)
    else:
        design = FactorialDesign.from_file(str(resources.files("bikestab") / "data" / "factors" / "doria2017.toml"))
        study = factorial.run_factorial(bikes, design, (0.0, 25.0), model="extended")
        if args.study is not None:
            with open(args.study, "wb") as fh:
                pickle.dump(study, fh)
    if args.bare is not None:
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(args.bare):
                factorial.write_figures(study, Path(tmp), bikes, "extended")
        return

    per: dict[str, list[float]] = {}
    mark = [0.0]
    inside_png = [False]
    save = matplotlib.figure.Figure.savefig

    def record(fname) -> None:  # the CPU since the previous figure: its build and its save
        now = time.process_time()
        per.setdefault(Path(fname).name, []).append(now - mark[0])
        mark[0] = now

    def timed_save(self, fname, *a, **kw):  # versions that save with savefig(path)
        out = save(self, fname, *a, **kw)
        if isinstance(fname, (str, os.PathLike)) and not inside_png[0]:
            record(fname)
        return out

    import bikestab._mpl

    png = getattr(bikestab._mpl, "save_png", None)  # versions that save through save_png

    def timed_png(fig, path, dpi):
        inside_png[0] = True
        try:
            png(fig, path, dpi)
        finally:
            inside_png[0] = False
        record(path)

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        factorial.write_figures(study, out, bikes, "extended")  # untimed: imports, font cache
        matplotlib.figure.Figure.savefig = timed_save
        if png is not None:
            bikestab._mpl.save_png = timed_png
        totals = []
        for _ in range(args.repeat):
            mark[0] = c0 = time.process_time()
            factorial.write_figures(study, out, bikes, "extended")
            totals.append(time.process_time() - c0)
        matplotlib.figure.Figure.savefig = save
        if png is not None:
            bikestab._mpl.save_png = png
        calls = None
        if args.calls:
            import cProfile
            import pstats

            prof = cProfile.Profile()
            prof.enable()
            factorial.write_figures(study, out, bikes, "extended")
            prof.disable()
            calls = pstats.Stats(prof).total_calls
    print(f"write_figures, {len(bikes)} bicycle(s), CPU [s] over {args.repeat} repeats (median, min):")
    for name, v in per.items():
        print(f"  {name:<32} {statistics.median(v):6.3f} {min(v):6.3f}")
    print(f"  {'all figures':<32} {statistics.median(totals):6.3f} {min(totals):6.3f}")
    if calls is not None:
        print(f"  Python calls of one write_figures: {calls / 1e6:.2f} million")


if __name__ == "__main__":
    main()
