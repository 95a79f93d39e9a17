"""The ``bikestab`` command line, in-process (``bikestab.cli.main``) and as a process."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bikestab import Bicycle, Whipple
from bikestab.cli import main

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
    assert "weave speed nan" in capsys.readouterr().err  # one speed: no range to search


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
        (["eig", "benchmark", "--jobs", "0"], "threads = 0: must be >= 1"),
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
    """--model rigid is --rigid-front; --tyre/--compliance/--c-delta replace the vehicle's own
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
    assert main(["eig", "electra_glide", "--model", "extended", "--tyre", "low", "--compliance", "high",
                 "--c-delta", "1.5", "--speeds", "10:30:10", "--out", str(c)]) == 0  # fmt: skip
    want = eg.with_tyre(Tyre.level("low")).with_compliance(Compliance.level("high")).with_c_delta(1.5)
    np.testing.assert_array_equal(read_eigenvalue_csv(c)[1], want.model("extended").eigenvalues([10.0, 20.0, 30.0]))
    err = capsys.readouterr().err
    assert "tyres: Doria & Roa 2017 low (--tyre); compliance: Doria & Roa 2017 high (--compliance); " \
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
