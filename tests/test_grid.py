"""Dense grids: values equal the single-bicycle API, a run killed with SIGKILL resumes to
the same bits, the dask path equals the local one, and bad grids raise ValueError."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from bikestab import Bicycle, Whipple
from bikestab.studies.grid import grid

AXES = {"c": np.linspace(0.02, 0.12, 6), "lam": np.deg2rad([12.0, 18.0, 24.0]), "mB": [70.0, 85.0, 100.0]}


def test_grid_values_equal_the_whipple_api() -> None:
    ds = grid(Bicycle.benchmark(), AXES, chunk_size=7, progress=False)
    assert dict(ds.sizes) == {"c": 6, "lam": 3, "mB": 3}
    for c in AXES["c"][::2]:
        for lam in AXES["lam"]:
            bike = Bicycle.benchmark().replace(c=float(c), lam=float(lam), mB=85.0)
            crit = Whipple(bike).critical_speeds(0.0, 25.0)
            point = ds.sel(c=c, lam=lam, mB=85.0)
            np.testing.assert_equal(float(point["weave_speed"]), crit.weave_speed)
            np.testing.assert_equal(float(point["capsize_speed"]), crit.capsize_speed)
            if np.isfinite(crit.weave_speed) and np.isfinite(crit.capsize_speed):
                assert float(point["self_stability_range"]) == pytest.approx(
                    crit.capsize_speed - crit.weave_speed, abs=1e-12
                )


def test_chunking_and_threads_do_not_change_results() -> None:
    a = grid(Bicycle.benchmark(), AXES, chunk_size=5, progress=False, as_frame=True, threads=1)
    b = grid(Bicycle.benchmark(), AXES, chunk_size=1000, progress=False, as_frame=True, threads=2)
    assert a.equals(b)


KILLER = textwrap.dedent(
    """
    import os, signal, sys
    import numpy as np
    from bikestab import Bicycle
    from bikestab.studies.grid import grid
    axes = {"c": np.linspace(0.02, 0.12, 6), "lam": np.deg2rad([12.0, 18.0, 24.0]), "mB": [70.0, 85.0, 100.0]}
    def die(i):
        if i == 3:
            os.kill(os.getpid(), signal.SIGKILL)
    grid(Bicycle.benchmark(), axes, chunk_size=7, checkpoint=sys.argv[1], progress=False, _on_chunk=die)
    """
)


def test_sigkill_mid_run_then_resume_gives_identical_results(tmp_path) -> None:
    ck = tmp_path / "ck"
    proc = subprocess.run([sys.executable, "-c", KILLER, str(ck)], capture_output=True, text=True)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    done = sorted(p.name for p in ck.glob("chunk_*.npz"))
    assert done == [f"chunk_{i:06d}.npz" for i in range(4)]  # chunks 0-3 were finished
    assert not list(ck.glob("*.tmp"))
    resumed = grid(Bicycle.benchmark(), AXES, chunk_size=7, checkpoint=ck, progress=False, as_frame=True)
    fresh = grid(Bicycle.benchmark(), AXES, chunk_size=7, progress=False, as_frame=True)
    assert resumed.equals(fresh)
    assert len(list(ck.glob("chunk_*.npz"))) == -(-54 // 7)


def test_checkpoint_of_another_grid_is_refused(tmp_path) -> None:
    grid(Bicycle.benchmark(), {"c": [0.05, 0.06]}, checkpoint=tmp_path, progress=False)
    with pytest.raises(ValueError, match="another grid: params.c = "):
        grid(Bicycle.benchmark(), {"c": [0.05, 0.07]}, checkpoint=tmp_path, progress=False)


def test_dask_local_cluster_equals_local_run() -> None:
    distributed = pytest.importorskip("distributed")
    local = grid(Bicycle.benchmark(), AXES, chunk_size=9, progress=False, as_frame=True)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        with distributed.Client(cl) as client:
            remote = grid(Bicycle.benchmark(), AXES, chunk_size=9, progress=False, as_frame=True, client=client)
    assert remote.equals(local)


def _bits(df):
    """Every column's values as raw bits (floats as int64 views), NaN-exact."""
    out = {}
    for name in df.columns:
        col = df[name].to_numpy()
        out[name] = col.view(np.int64) if col.dtype == np.float64 else col
    return out


def test_dask_extended_grid_is_bit_identical_to_the_serial_run() -> None:
    """Extended-model grid (tyre and compliance axes): two worker processes of a
    LocalCluster give the bits of the serial run, whatever chunk lands on which worker."""
    distributed = pytest.importorskip("distributed")
    axes = {"C_alpha": [10.0, 14.0, 18.0], "k_beta": [1500.0, 3000.0], "sigma_alpha": [0.02, 0.05]}
    serial = grid(Bicycle.benchmark(), axes, model="extended", chunk_size=5, progress=False, as_frame=True, threads=1)
    assert len(serial) == 12 and (serial["error"] == "").all()
    assert np.isfinite(serial["self_stability_area"]).all() and (serial["n_solves"] > 100).all()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        with distributed.Client(cl) as client:
            remote = grid(Bicycle.benchmark(), axes, model="extended", chunk_size=5, progress=False, as_frame=True,
                          client=client)  # fmt: skip
    assert list(remote.index) == list(serial.index)
    a, b = _bits(remote), _bits(serial)
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.mark.parametrize(
    ("params", "kwargs", "match"),
    [
        ({"grip": [1.0]}, {}, "grip"),
        ({"C_alpha": [10.0]}, {}, "C_alpha.*whipple"),
        ({"c": []}, {}, "no levels"),
        ({"c": [0.05, np.nan]}, {}, "finite"),
        ({"c": [0.05]}, {"speeds": (5.0, 5.0)}, "speeds"),
        ({"c": [0.05]}, {"model": "lagrange"}, "lagrange"),
        ({"c": [0.05]}, {"chunk_size": 0}, "chunk_size"),
        ({"mB": [-1.0]}, {}, "mB"),
    ],
)
def test_bad_grids_raise_value_error(params, kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        grid(Bicycle.benchmark(), params, progress=False, **kwargs)
