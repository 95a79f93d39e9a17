"""The ``bikestab`` command line, in-process (``bikestab.cli.main``) and as a process."""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import bikestab
from bikestab import Bicycle, Whipple
from bikestab.cli import build_parser, main
from bikestab.cli.commands import HelpFormatter

from refdata import read_eigenvalue_csv, rel_err

DATA = Path(__file__).parent / "data"


def read_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    lines = path.read_text().splitlines()
    assert lines[0] == "v,re1,im1,re2,im2,re3,im3,re4,im4"
    return read_eigenvalue_csv(path)


def check_against_reference(csv: Path, refdir: Path) -> None:
    v, ev = read_csv(csv)
    np.testing.assert_allclose(v, np.arange(21) * 0.5, rtol=0, atol=1e-12)
    assert v[-1] == 10.0  # the range includes its stop
    ref_v, ref_ev = read_eigenvalue_csv(refdir / "benchmark_eigenvalues.csv")
    common = [k for k, x in enumerate(ref_v) if np.any(v == x)]
    assert len(common) == 21  # every reference speed on the 0.5 m/s grid
    rows = [int(np.flatnonzero(v == ref_v[k])[0]) for k in common]
    assert rel_err(ev[rows], ref_ev[common]).max() <= 1e-12


def check_png(path: Path) -> None:
    import matplotlib.image

    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 20_000
    img = matplotlib.image.imread(path)
    assert img.shape[0] > 300 and img.shape[1] > 500
    assert len(np.unique(img.reshape(-1, img.shape[2]), axis=0)) > 20  # not a blank canvas


def test_eig_in_process(tmp_path, refdir, capsys):
    out, png = tmp_path / "X.csv", tmp_path / "X.png"
    rc = main(["eig", "benchmark", "--speeds", "0:10:0.5", "--out", str(out), "--plot", str(png)])
    assert rc == 0
    check_against_reference(out, refdir)
    check_png(png)
    err = capsys.readouterr().err
    assert "weave speed 4.2923825363 m/s" in err
    assert "capsize speed 6.0242620154 m/s" in err


def test_eig_closes_its_figure(tmp_path):
    import matplotlib.pyplot as plt

    before = set(plt.get_fignums())
    assert main(["eig", "benchmark", "--speeds", "0:2:1", "--plot", str(tmp_path / "p.png")]) == 0
    assert set(plt.get_fignums()) == before


def test_eig_subprocess(tmp_path, refdir):
    out, png = tmp_path / "X.csv", tmp_path / "X.png"
    cmd = [sys.executable, "-m", "bikestab.cli", "eig", "benchmark", "--speeds", "0:10:0.5"]
    proc = subprocess.run([*cmd, "--out", str(out), "--plot", str(png)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "wrote 21 speeds x 4 eigenvalues" in proc.stdout
    check_against_reference(out, refdir)
    check_png(png)


def test_eig_to_stdout_and_threads(capsys):
    assert main(["eig", "benchmark", "--speeds", "0:1:0.5", "--jobs", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("v,re1,im1")
    assert [float(x.split(",")[0]) for x in lines[1:]] == [0.0, 0.5, 1.0]
    row = np.array([float(x) for x in lines[-1].split(",")[1:]])
    ev = Whipple(Bicycle.benchmark()).eigenvalues([1.0])[0]
    np.testing.assert_array_equal(row[0::2] + 1j * row[1::2], ev)


def test_eig_reads_parameter_files(tmp_path, capsys):
    for f in ("benchmarkBenchmark.txt", "benchmark.yml"):
        out = tmp_path / f"{f}.csv"
        assert main(["eig", str(DATA / f), "--speeds", "5", "--out", str(out)]) == 0
        _, ev = read_csv(out)
        np.testing.assert_array_equal(ev, Whipple(Bicycle.benchmark()).eigenvalues([5.0]))
    err = capsys.readouterr().err  # one speed: no range to search, and no NaN printed
    assert "weave speed none in [5, 5] m/s, capsize speed none in [5, 5] m/s" in err and "nan" not in err


def test_list(capsys):
    assert main(["list"]) == 0
    assert {"benchmark", "browser_jason", "pista_rider"} <= set(capsys.readouterr().out.split())


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["eig", "nosuchbike"], "neither a bundled bicycle"),
        (["eig", "benchmark", "--speeds", "0:10:x"], "start:stop:step"),
        (["eig", "benchmark", "--speeds", "5:1:1"], "must be >= start"),
        (["eig", "benchmark", "--speeds", "nan"], "finite"),
        (["eig", str(DATA / "benchmark.yml") + ".missing"], "neither a bundled bicycle"),
    ],
)
def test_bad_input_exits_2(argv, match, capsys):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("bikestab: error: ")
    assert match in err


def test_bad_parameter_file_exits_2(tmp_path, capsys):
    p = tmp_path / "neg.toml"
    p.write_text(Bicycle.benchmark().to_toml().replace("r = 0.3", "r = -0.3"))
    assert main(["eig", str(p)]) == 2
    assert "rR" in capsys.readouterr().err


def test_argparse_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as e:
        main(["eig"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["eig", "benchmark", "--model", "lagrange"])
    assert e.value.code == 2
    assert "invalid choice" in capsys.readouterr().err


def test_extended_model_cli_writes_all_modes(tmp_path):
    out, png = tmp_path / "ext.csv", tmp_path / "ext.png"
    code = main(["eig", "pista_rider", "--model", "extended", "--speeds", "0:25:0.5", "--out", str(out),
                 "--plot", str(png)])  # fmt: skip
    assert code == 0
    speeds, ev = read_eigenvalue_csv(out)
    assert speeds[-1] == 25.0 and ev.shape == (51, 12)
    from bikestab import Bicycle, Extended

    want = Extended(Bicycle.named("pista_rider")).eigenvalues(speeds)
    assert rel_err(ev, want).max() < 1e-15
    assert png.stat().st_size > 10_000
    assert main(["eig", "pista_rider", "--model", "extended", "--rigid-front", "--speeds", "5",
                 "--out", str(out)]) == 0  # fmt: skip
    assert read_eigenvalue_csv(out)[1].shape == (1, 10)


def test_vehicle_options_are_overrides(tmp_path, capsys):
    """--model rigid is --rigid-front; --tyres/--compliance/--c-delta replace the vehicle's own
    parts (left out: its own), and stderr names what was used."""
    from bikestab import Compliance, Tyre, Vehicle

    a, b, c = (tmp_path / f"{k}.csv" for k in "abc")
    assert main(["eig", "electra_glide", "--model", "rigid", "--speeds", "10:30:10", "--out", str(a)]) == 0
    assert main(["eig", "electra_glide", "--rigid-front", "--speeds", "10:30:10", "--out", str(b)]) == 0
    assert a.read_text() == b.read_text()
    eg = Vehicle.named("electra_glide")
    np.testing.assert_array_equal(read_eigenvalue_csv(a)[1], eg.model("rigid").eigenvalues([10.0, 20.0, 30.0]))
    assert "electra_glide: rigid model; tyres: from electra_glide; compliance: none (rigid front)" in \
        capsys.readouterr().err  # fmt: skip
    assert main(["eig", "electra_glide", "--model", "extended", "--tyres", "low", "--compliance", "high",
                 "--c-delta", "1.5", "--speeds", "10:30:10", "--out", str(c)]) == 0  # fmt: skip
    want = eg.with_tyre(Tyre.level("low")).with_compliance(Compliance.level("high")).with_c_delta(1.5)
    np.testing.assert_array_equal(read_eigenvalue_csv(c)[1], want.model("extended").eigenvalues([10.0, 20.0, 30.0]))
    err = capsys.readouterr().err
    assert "tyres: Doria & Roa 2017 low (--tyres); compliance: Doria & Roa 2017 high (--compliance); " \
        "c_delta: 1.5 N m s/rad (--c-delta)" in err  # fmt: skip
    assert main(["eig", "benchmark", "--model", "whipple", "--rigid-front"]) == 2
    assert "--rigid-front: the Whipple model has no front frame" in capsys.readouterr().err


def test_bad_input_subprocess_exits_2():
    proc = subprocess.run(
        [sys.executable, "-m", "bikestab.cli", "eig", "benchmark", "--speeds", "1:0"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("bikestab: error: speed range stop")
    assert proc.stdout == ""


# -- the command's exit (issue 19): at once, its output flushed --------------------------
def test_the_command_exits_with_its_output_whole(capsys):
    """``python -m bikestab.cli`` (:func:`bikestab.cli.run`) skips the interpreter's teardown:
    its piped output (1 MB, beyond any buffer) is that of the in-process ``main``, byte for
    byte, and so is its status."""
    argv = ["eig", "benchmark", "--speeds", "0:10:0.001"]
    assert main(argv) == 0
    expected = capsys.readouterr().out
    assert len(expected) > 1_000_000
    proc = subprocess.run([sys.executable, "-m", "bikestab.cli", *argv], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == expected


def test_the_command_flushes_what_a_failing_command_printed():
    """``main`` flushes stdout only when the command succeeds: output printed before an
    error is flushed by :func:`bikestab.cli.run` itself before the process exits."""
    script = (
        "import sys\n"
        "import bikestab.cli.commands as c\n"
        "c.main = lambda argv=None: (sys.stdout.write('a table row\\n'), 2)[1]\n"
        "c.run([])\n"
    )
    buffered = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # as a user's shell has it
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=buffered)
    assert proc.returncode == 2
    assert proc.stdout == "a table row\n"  # a pipe's stdout is block-buffered: still in the buffer


def test_the_command_waits_for_a_thread_still_running(tmp_path):
    """A (non-daemon) thread still running at the end: the interpreter exits as usual, after
    the thread, whose file is written."""
    done = tmp_path / "done.txt"
    script = (
        "import pathlib, threading, time\n"
        "from bikestab.cli import run\n"
        f"late = lambda: (time.sleep(0.5), pathlib.Path({str(done)!r}).write_text('written'))\n"
        "threading.Thread(target=late).start()\n"
        "run(['eig', 'benchmark', '--speeds', '1:0'])\n"
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2  # main's status: the bad range
    assert proc.stderr.startswith("bikestab: error: speed range stop")
    assert done.read_text() == "written"


# -- the basics of a command line (issue 14): --version, plain --help, defaults -----------
REPO = Path(__file__).resolve().parent.parent


def all_parsers() -> list[tuple[str, argparse.ArgumentParser]]:
    """``(command, parser)`` of ``bikestab`` and of every subcommand, nested ones included."""
    out, todo = [], [("bikestab", build_parser())]
    while todo:
        name, p = todo.pop(0)
        out.append((name, p))
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                todo += [(f"{name} {sub}", sp) for sub, sp in a.choices.items()]
    return out


def subcommands(p: argparse.ArgumentParser) -> argparse._SubParsersAction:
    return next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert out == f"bikestab {bikestab.__version__}\n"
    assert re.fullmatch(r"bikestab \d+\.\d+\.\d+\n", out)
    proc = subprocess.run([sys.executable, "-m", "bikestab.cli", "--version"], capture_output=True, text=True,
                          timeout=120, check=True)  # fmt: skip
    assert proc.stdout == out


def test_walk_finds_every_command():
    names = {n for n, _ in all_parsers()}
    assert {"bikestab", "bikestab eig", "bikestab simulate", "bikestab list", "bikestab study",
            "bikestab study factorial", "bikestab study grid", "bikestab study sobol", "bikestab study ebike",
            "bikestab study motorcycle",
            "bikestab serve", "bikestab docs", "bikestab docs build"} == names  # fmt: skip


@pytest.mark.parametrize(("name", "parser"), all_parsers(), ids=[n for n, _ in all_parsers()])
def test_help_is_plain_text(name, parser):
    """No reStructuredText in what users read: no double backticks, no ``::``, no roles."""
    text = parser.format_help()
    assert parser.description, f"{name}: no description"
    for markup in ("``", "::", ":mod:", ":func:", ":meth:", ":class:", ":data:"):
        assert markup not in text, f"{name} --help shows {markup!r}"


@pytest.mark.parametrize(("name", "parser"), [(n, p) for n, p in all_parsers() if n.count(" ") < 2 and
                                               n not in ("bikestab eig", "bikestab simulate", "bikestab list",
                                                         "bikestab serve")])  # fmt: skip
def test_help_describes_every_subcommand_in_one_line(name, parser, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")  # argparse wraps at the terminal's width
    sub = subcommands(parser)
    helps = {a.dest: a.help for a in sub._choices_actions}
    assert set(helps) == set(sub.choices)
    lines = parser.format_help().splitlines()
    for cmd, summary in helps.items():
        assert summary and "\n" not in summary
        # the name and its whole summary on one line
        assert any(re.fullmatch(rf"\s+{re.escape(cmd)}\s+{re.escape(summary)}", ln) for ln in lines), (cmd, lines)


@pytest.mark.parametrize(("name", "parser"), all_parsers(), ids=[n for n, _ in all_parsers()])
def test_every_option_has_help_and_shows_its_default(name, parser, monkeypatch):
    monkeypatch.setenv("COLUMNS", "1000")  # no wrapping (which may break at a hyphen)
    flat = " ".join(parser.format_help().split())
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            continue
        assert a.help and a.help != argparse.SUPPRESS, f"{name} {a.option_strings or a.dest}: no help"
        if not a.option_strings or a.required or isinstance(a, (argparse._HelpAction, argparse._VersionAction)):
            continue
        shown = HelpFormatter.help_with_default(a)
        assert "default" in shown, f"{name} {a.option_strings}: its default is not shown"
        if a.default not in (None, False):
            assert f"(default: {a.default})" in flat, f"{name} {a.option_strings}"
        elif a.default is False:
            assert f"{' '.join(a.help.split())} (default: off)" in flat


def test_docs_build_says_first_that_it_needs_the_docs_extra(monkeypatch, capsys):
    from bikestab.cli import docs

    monkeypatch.setattr(docs, "DOCS_MODULES", ("mkdocs", "bikestab_no_such_module.sub"))

    def must_not_run(root):  # pragma: no cover - the failure this test is for
        raise AssertionError("the examples ran before the missing docs extra was reported")

    monkeypatch.setattr(docs, "run_examples", must_not_run)
    assert main(["docs", "build", "--root", str(REPO)]) == 2
    err = capsys.readouterr().err
    assert err == ("bikestab: error: bikestab docs build needs the docs extra: pip install 'bikestab[docs]' "
                   "(not importable: bikestab_no_such_module.sub)\n")  # fmt: skip


def test_gallery_entries_name_the_command_that_regenerates_each(tmp_path):
    """The gallery page gives, under each figure, the command that makes it again; the
    issue-16 figures (rider, geometry, comparison, Bode) are examples of the repository."""
    import shutil

    from bikestab.cli import docs

    for name in ("rider_on_rigid", "bicycle_geometry", "compare_bicycles", "bode_steer_torque"):
        assert (REPO / "examples" / f"{name}.py").is_file(), name
    (tmp_path / "mkdocs.yml").write_text("site_name: x\n")
    (tmp_path / "examples").mkdir()
    shutil.copy(REPO / "examples" / "bode_steer_torque.py", tmp_path / "examples")
    [(name, title, _)] = docs.run_examples(tmp_path)
    page = (tmp_path / "docs" / "gallery" / "index.md").read_text()
    assert (name, title) == ("bode_steer_torque", "Bode plot: steer torque to roll and steer angle")
    assert f"![{title}](bode_steer_torque.png)\n\nRegenerate: `python examples/bode_steer_torque.py " in page
    assert "docs/gallery/bode_steer_torque.png`" in page
    assert (tmp_path / "docs" / "gallery" / "bode_steer_torque.png").stat().st_size > 10_000


def test_docs_build_needs_a_checkout(tmp_path, capsys):
    assert main(["docs", "build", "--root", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path.resolve()}: not a source checkout of bikestab (needs mkdocs.yml and examples/)" in err


# -- every error is one line (issue 15, item 5) ---------------------------------------------
def one_line_error(argv, capsys) -> str:
    """Run ``main(argv)``: a non-zero status (returned or argparse's SystemExit) and stderr
    one line ``bikestab: error: ...`` without a traceback; returns that line. A full device
    (/dev/full) is found only when written, after the summary lines: there the error is the
    one last line."""
    try:
        code = main(argv)
    except SystemExit as e:
        code = e.code
    captured = capsys.readouterr()
    assert code not in (0, None), captured
    err = captured.err
    assert "Traceback" not in err
    if "/dev/full" in argv:
        assert err.count("bikestab: error: ") == 1, err
        err = err.splitlines(keepends=True)[-1]
    assert err.startswith("bikestab: error: "), err
    assert err.endswith("\n") and err.count("\n") == 1, err
    return err


GRID_OK = 'bike = "benchmark"\n[params]\nc = [0.05, 0.06]\n'
BAD_SPECS = {
    "params5": "params = 5\n",
    "levels_str": '[params]\nc = "x"\n',
    "levels_mixed": "[params]\nc = [0.05, true]\n",
    "num_float": "[params]\nc = { start = 0.05, stop = 0.06, num = 2.5 }\n",
    "num_zero": "[params]\nc = { start = 0.05, stop = 0.06, num = 0 }\n",
    "bike_int": "bike = 5\n[params]\nc = [0.05]\n",
    "model_list": 'model = ["x"]\n[params]\nc = [0.05]\n',
    "speeds_str": 'speeds = "fast"\n[params]\nc = [0.05]\n',
    "rtol_str": 'rtol = "x"\n[params]\nc = [0.05]\n',
    "chunk_float": "chunk_size = 1.5\n[params]\nc = [0.05]\n",
    "not_toml": "[params\n",
}
EIG = ["eig", "benchmark", "--speeds", "0:2:1"]
SIM = ["simulate", "benchmark", "--speed", "5", "--t-end", "0.1"]
GRID = ["study", "grid", "{tmp}/ok.toml"]
RO = "{ro}"
#: (argv, text the error line contains); {tmp} is the test's folder, RO a read-only folder in it.
BAD_CLI = [
    ([*EIG, "--out", "/nonexistent/x.csv"], "/nonexistent"),
    ([*EIG, "--out", "{tmp}"], "is a folder"),
    ([*EIG, "--out", f"{RO}/x.csv"], "not writable"),
    ([*EIG, "--out", "/dev/full"], "No space left"),
    ([*EIG, "--plot", "{tmp}"], "is a folder"),
    ([*EIG, "--plot", "/nonexistent/p.png"], "--plot"),
    ([*EIG, "--critical", f"{RO}/c.csv"], "--critical"),
    ([*EIG, "--jobs", "100000000000000000000"], "--jobs"),
    ([*EIG, "--jobs", "0"], "--jobs"),
    ([*EIG, "--jobs", "-3"], "--jobs"),
    ([*EIG, "--jobs", "two"], "--jobs"),
    ([*EIG, "--c-delta", "x"], "--c-delta"),
    ([*EIG, "--c-delta", "nan"], "--c-delta: 'nan' is not a finite number"),
    ([*SIM, "--amplitude", "inf"], "amplitude = inf"),
    ([*SIM, "--dt", "1e400"], "dt_out = inf"),
    (["simulate", "benchmark", "--speed", "nan"], "speed"),
    ([*EIG, "--model", "lagrange"], "invalid choice"),
    (["eig"], "required"),
    ([], "required"),
    (["nosuchcommand"], "invalid choice"),
    ([*EIG, "--bogus"], "unrecognized"),
    ([*SIM, "--out", "/nonexistent/x.csv"], "/nonexistent"),
    ([*SIM, "--out", "{tmp}"], "is a folder"),
    ([*SIM, "--plot", f"{RO}/p.png"], "not writable"),
    ([*SIM, "--out", "/dev/full"], "No space left"),
    (["simulate", "benchmark"], "--speed"),
    ([*SIM, "--dt", "x"], "--dt"),
    (["serve", "--port", "70000"], "--port"),
    (["serve", "--port", "0"], "--port"),
    (["serve", "--port", "http"], "--port"),
    (["serve", "--host", "no such host.invalid"], "--host|serve extra"),
    ([*GRID, "--jobs", "100000000000000000000"], "--jobs"),
    ([*GRID, "--out", "/nonexistent/g.csv"], "/nonexistent"),
    ([*GRID, "--out", "{tmp}"], "is a folder"),
    ([*GRID, "--out", f"{RO}/g.csv"], "not writable"),
    ([*GRID, "--out", "/dev/full"], "No space left"),
    ([*GRID, "--checkpoint", "{tmp}/afile"], "not a folder"),
    ([*GRID, "--checkpoint", f"{RO}/ck"], "not writable"),
    (["study", "grid", "{tmp}/missing.toml", "--out", "{tmp}/g.csv"], "missing.toml"),
    *[(["study", "grid", f"{{tmp}}/{n}.toml", "--out", "{tmp}/g.csv"], f"{n}.toml") for n in BAD_SPECS],
    (["study", "factorial", "--jobs", "5000"], "--jobs"),
    (["study", "factorial", "--out", "{tmp}/afile"], "not a folder"),
    (["study", "factorial", "--out", f"{RO}/sub"], "not writable"),
    (["study", "ebike", "--out", "{tmp}/afile"], "not a folder"),
    (["study", "ebike", "--out", RO], "not writable"),
    (["study", "motorcycle", "--out", RO], "not writable"),
    (["study", "motorcycle", "--vehicle", "nosuchbike", "--out", "{tmp}/m"], "nosuchbike"),
    (["study", "nosuch"], "invalid choice"),
    (["docs"], "required"),
]


@pytest.mark.parametrize(("argv", "needle"), BAD_CLI, ids=[" ".join(a) or "<none>" for a, _ in BAD_CLI])
def test_every_cli_error_is_one_line(argv, needle, tmp_path, capsys):
    import os

    ro = tmp_path / "readonly"
    ro.mkdir()
    (tmp_path / "ok.toml").write_text(GRID_OK)
    (tmp_path / "afile").write_text("x")
    for name, text in BAD_SPECS.items():
        (tmp_path / f"{name}.toml").write_text(text)
    ro.chmod(0o555)
    try:
        # root writes into any folder it owns: /sys refuses new files even to root
        ro_path = "/sys" if os.geteuid() == 0 else str(ro)
        err = one_line_error([a.replace("{tmp}", str(tmp_path)).replace("{ro}", ro_path) for a in argv], capsys)
    finally:
        ro.chmod(0o755)
    assert re.search(needle, err), err
    assert not (tmp_path / "g.csv").exists()


def test_serve_on_a_busy_port_is_one_line(capsys):
    import socket

    pytest.importorskip("uvicorn")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        err = one_line_error(["serve", "--port", str(s.getsockname()[1])], capsys)
    assert "cannot listen there" in err


def test_output_checks_run_before_the_computation(tmp_path, capsys, monkeypatch):
    """A bad --out fails before any eigenvalue is computed (not after the whole run)."""
    import bikestab.studies.grid as g

    monkeypatch.setattr(g, "grid", lambda *a, **k: pytest.fail("computed before checking --out"))
    spec = tmp_path / "ok.toml"
    spec.write_text(GRID_OK)
    one_line_error(["study", "grid", str(spec), "--out", str(tmp_path)], capsys)


def test_plot_writes_exactly_the_path_given(tmp_path, capsys):
    target = tmp_path / "plot_without_suffix"
    assert main(["eig", "benchmark", "--speeds", "0:2:1", "--plot", str(target)]) == 0
    assert f"wrote {target}\n" in capsys.readouterr().err
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plot_without_suffix"]
    pdf = tmp_path / "p.pdf"
    assert main(["simulate", "benchmark", "--speed", "5", "--t-end", "0.2", "--plot", str(pdf)]) == 0
    assert pdf.read_bytes()[:5] == b"%PDF-"


@pytest.mark.parametrize(
    "argv",
    [
        ["eig", "benchmark", "--speeds", "0:2:1", "--out", "/nonexistent/x.csv"],
        ["serve", "--port", "70000"],
        ["eig", "benchmark", "--jobs", "100000000000000000000"],
    ],
)
def test_cli_errors_are_one_line_in_a_process(argv):
    proc = subprocess.run([sys.executable, "-m", "bikestab.cli", *argv], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.startswith("bikestab: error: ") and proc.stderr.count("\n") == 1, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


# -- one vocabulary (issue 18, item 5) -------------------------------------------------------


def test_tyres_is_the_one_spelling_and_tyre_a_warned_alias(tmp_path, capsys):
    new, old = tmp_path / "new.csv", tmp_path / "old.csv"
    eig = ["eig", "benchmark", "--model", "extended", "--speeds", "1:3:1", "--out"]
    assert main([*eig, str(new), "--tyres", "high"]) == 0
    assert "warning" not in capsys.readouterr().err
    assert main([*eig, str(old), "--tyre", "high"]) == 0
    err = capsys.readouterr().err
    assert new.read_text() == old.read_text()
    warned = [ln for ln in err.splitlines() if "warning" in ln]
    assert warned == ["bikestab: warning: --tyre is deprecated: use --tyres"]
    # a level and a force law in one option (simulate); a law is rejected where there is no time domain
    assert main(["simulate", "benchmark", "--model", "extended", "--tyres", "low,saturating", "--speed", "5",
                 "--t-end", "0.2"]) == 0  # fmt: skip
    assert "saturating tyres" in capsys.readouterr().err
    assert main(["eig", "benchmark", "--tyres", "saturating"]) == 2
    assert "time domain only" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["eig", "benchmark", "--tyres", "soft"])
    assert e.value.code == 2 and "--tyres = 'soft': expected a level" in capsys.readouterr().err


def test_model_names_are_the_same_for_every_command():
    from bikestab.kinds import MODEL_KINDS

    p = build_parser()
    for argv in (["eig", "benchmark"], ["simulate", "benchmark", "--speed", "5"], ["study", "factorial"]):
        sub = p._subparsers._group_actions[0].choices[argv[0]]
        if argv[0] == "study":
            sub = sub._subparsers._group_actions[0].choices["factorial"]
        (model,) = [a for a in sub._actions if "--model" in a.option_strings]
        assert tuple(model.choices) == MODEL_KINDS, argv


def test_a_step_is_honoured_or_rejected(tmp_path, capsys):
    out = tmp_path / "e.csv"
    assert main(["eig", "benchmark", "--speeds", "0:1:0.25", "--out", str(out)]) == 0
    assert read_eigenvalue_csv(out)[0].tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]
    capsys.readouterr()
    assert main(["study", "factorial", "--speeds", "0:25:0.1", "--out", str(tmp_path / "f")]) == 2
    err = capsys.readouterr().err
    assert "--speeds = '0:25:0.1'" in err and "give start:stop" in err
    assert not (tmp_path / "f" / "runs.csv").exists()


def test_simulate_prints_no_table_unless_out_dash(capsys):
    assert main(["simulate", "benchmark", "--speed", "5", "--t-end", "0.1"]) == 0
    assert capsys.readouterr().out == ""
    assert main(["simulate", "benchmark", "--speed", "5", "--t-end", "0.1", "--out", "-"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("t,phi,delta") and len(out) == 102


def test_simulate_reports_the_issue_case_truthfully(capsys):
    assert main(["simulate", "benchmark", "--model", "extended", "--speed", "13", "--disturbance", "steer-impulse",
                 "--t-end", "6"]) == 0  # fmt: skip
    err = capsys.readouterr().err
    assert "extended model (twist-compliant front), linear tyres" in err and "Whipple" not in err
    line = next(ln for ln in err.splitlines() if "phi: weave mode (dominant)" in ln)
    assert "frequency 1.9873 Hz" in line and "T_1/2 0.3093 s" in line and "nan Hz" not in line
    assert main(["simulate", "benchmark", "--model", "extended", "--speed", "13", "--state", "delta",
                 "--mode", "wobble", "--t-end", "3"]) == 0  # fmt: skip
    assert "delta: wobble mode (asked for), frequency 8.602" in capsys.readouterr().err


def test_strict_option_loads_bp_browser(tmp_path, capsys):
    """BicycleParameters' BrowserBenchmark.txt (rear frame 5.2 standard uncertainties out) is
    refused with a message naming the option, and --strict false loads it with the warning:
    the eigenvalues are the API's with strict=False."""
    import warnings

    import pandas as pd

    bp = pytest.importorskip("bicycleparameters")
    from bikestab.cli.vocabulary import parse_strict
    from bikestab.errors import ParameterFileWarning

    path = Path(bp.__file__).parent / "app-data/bicycles/Browser/Parameters/BrowserBenchmark.txt"
    assert main(["eig", str(path), "--speeds", "0:2:1"]) != 0
    assert "(CLI: --strict) loads it" in capsys.readouterr().err
    out = tmp_path / "browser.csv"
    with pytest.warns(ParameterFileWarning, match="rear frame .* not a rigid body's"):
        assert main(["eig", str(path), "--speeds", "0:2:1", "--strict", "false", "--out", str(out)]) == 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterFileWarning)
        want = Whipple(Bicycle.from_file(path, strict=False)).eigenvalues([0.0, 1.0, 2.0])
    table = pd.read_csv(out)
    got = np.stack([table[f"re{k}"] + 1j * table[f"im{k}"] for k in range(1, 5)], axis=1)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert (parse_strict("5.3"), parse_strict("TRUE"), parse_strict(" false ")) == (5.3, True, False)
    for bad in ("0", "-1", "inf", "nan", "yes"):
        with pytest.raises(argparse.ArgumentTypeError, match="--strict"):
            parse_strict(bad)


def _not_rigid(tmp_path, name: str, iyy: str, bad: str) -> Path:
    """``name``'s vehicle file with its rear frame's ``Iyy`` set to ``bad``: no rigid body's
    inertia (Iyy > Ixx + Izz, no uncertainty given)."""
    text = bikestab.Vehicle.named(name).to_toml()
    assert text.count(f"Iyy = {iyy}") == 1
    path = tmp_path / f"{name}_not_rigid.toml"
    path.write_text(text.replace(f"Iyy = {iyy}", f"Iyy = {bad}"))
    return path


@pytest.mark.parametrize("command", ["factorial", "motorcycle", "grid", "sobol"])
def test_studies_read_a_vehicle_file_under_strict(tmp_path, capsys, command):
    # refused by default with the remedy named; with --strict false the study runs, the
    # factorial's and the grid's batches of runs included (the inertias' tolerance goes
    # with the parameters)
    if command == "motorcycle":
        bike = _not_rigid(tmp_path, "electra_glide", "98.67851808779557", "500.0")
        args = ["study", "motorcycle", "--vehicle", str(bike), "--quick", "--out", str(tmp_path / "m")]
    elif command == "sobol":  # a Morris screen of 2 trajectories: 4 runs
        bike = _not_rigid(tmp_path, "benchmark", "11.0", "30.0")
        spec = tmp_path / "morris.toml"
        spec.write_text(f'bike = {str(bike)!r}\nmethod = "morris"\nn = 2\noutputs = ["weave_speed"]\n'
                        "speeds = [1.0, 10.0]\n[factors]\nc = { low = 0.07, high = 0.09 }\n")  # fmt: skip
        args = ["study", "sobol", str(spec), "--out", str(tmp_path / "s"), "--checkpoint", str(tmp_path / "ck")]
    elif command == "grid":
        bike = _not_rigid(tmp_path, "benchmark", "11.0", "30.0")
        spec = tmp_path / "grid.toml"
        spec.write_text(f"bike = {str(bike)!r}\nspeeds = [1.0, 10.0]\n[params]\nc = [0.06, 0.08]\n")
        args = ["study", "grid", str(spec), "--out", str(tmp_path / "g.csv"),
                "--checkpoint", str(tmp_path / "ck")]  # fmt: skip
    else:
        bike = _not_rigid(tmp_path, "benchmark", "11.0", "30.0")
        factors = tmp_path / "two.toml"
        factors.write_text("[factors.C_alpha]\nlow = 10.0\nhigh = 14.0\n"
                           "[factors.k_beta]\nlow = 2100.0\nhigh = 3500.0\n")
        args = ["study", "factorial", "--bikes", str(bike), "--factors", str(factors), "--out", str(tmp_path / "f")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "not_rigid.toml: rear_frame" in err and "--strict false" in err and "Traceback" not in err
    with pytest.warns(bikestab.errors.ParameterFileWarning, match="rear"):
        assert main([*args, "--strict", "false"]) == 0
    if command == "factorial":  # every run evaluated (the core refused each one before)
        lines = (tmp_path / "f" / "runs.csv").read_text().splitlines()
        header = lines[0].split(",")
        areas = [float(r.split(",")[header.index("weave_area")]) for r in lines[1:]]
        assert len(areas) == 4 and all(np.isfinite(areas)) and min(areas) > 0
    if command == "sobol":  # every run evaluated, and the base vehicle rebuilt without a second warning
        samples = pd.read_csv(tmp_path / "s" / "samples.csv")
        assert len(samples) == 4 and samples["weave_speed"].between(1.0, 10.0).all()
        from bikestab.studies.samples import base_vehicle, sample_spec

        with pytest.warns(bikestab.errors.ParameterFileWarning):
            loaded = bikestab.Vehicle.load(bike, strict=False)
        spec_of = sample_spec(loaded, ["c"], np.array([[0.08]]))
        assert dict(spec_of.extra)["triangle_tolerance"] == loaded.bike.triangle_tolerance
        assert base_vehicle(spec_of).bike.to_dict() == loaded.bike.to_dict()
    if command == "grid":  # both points evaluated, and the tolerance is part of the checkpoint's identity
        frame = pd.read_csv(tmp_path / "g.csv")
        assert len(frame) == 2 and frame["weave_speed"].between(1.0, 10.0).all()
        from bikestab.studies.grid import make_spec

        with pytest.warns(bikestab.errors.ParameterFileWarning):
            loaded = bikestab.Vehicle.load(bike, strict=False)
        spec_of = make_spec(loaded, {"c": [0.06, 0.08]}, speeds=(1.0, 10.0))
        assert dict(spec_of.extra)["triangle_tolerance"] == loaded.bike.triangle_tolerance > 0
        assert make_spec(bikestab.Vehicle.load("benchmark"), {"c": [0.06]}).extra == ()


def test_a_parameter_file_warning_is_one_line(tmp_path):
    bike = _not_rigid(tmp_path, "benchmark", "11.0", "30.0")
    r = subprocess.run([sys.executable, "-m", "bikestab.cli", "eig", str(bike), "--strict", "false", "--speeds", "5"],
                       capture_output=True, text=True, check=True)  # fmt: skip
    first = r.stderr.splitlines()[0]
    assert first.startswith("bikestab: warning: benchmark: rear frame (IBxx, IByy, IBzz, IBxz)")
    assert "not a rigid body's inertia" in first and "from_dict" not in r.stderr
