"""A rider on the bicycle (issue 16, item 4): a lumped rider against the parallel-axis
theorem by hand, and a yeadon rider against BicycleParameters' own rider addition."""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path

import bicycleparameters as bp
import numpy as np
import pytest
from bicycleparameters.io import remove_uncertainties
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
from bicycleparameters.rider import configure_rider

from bikestab import Bicycle, Whipple
from bikestab.rider import Rider, add_rider

DATA = Path(__file__).parent / "reference" / "bp_rider"
APP_DATA = Path(bp.__file__).parent / "app-data"
SPEEDS = np.linspace(0.0, 10.0, 51)


def test_lumped_rider_is_the_parallel_axis_theorem_by_hand():
    bike = Bicycle.benchmark()
    m, x, z, (ixx, iyy, izz, ixz) = 70.0, 0.4, -1.2, (6.0, 7.0, 2.0, 0.5)
    out = bike.add_rider(Rider(m, x, z, (ixx, iyy, izz, ixz), name="lumped"))
    mb, xb, zb = 85.0, 0.3, -0.9
    mt = mb + m
    xt, zt = (mb * xb + m * x) / mt, (mb * zb + m * z) / mt
    # Tensor entries about the new centre: I_xx gains m dz^2, I_yy m (dx^2 + dz^2),
    # I_zz m dx^2 and the tensor's xz entry -m dx dz, for each of the two bodies.
    want = {
        "mB": mt,
        "xB": xt,
        "zB": zt,
        "IBxx": 9.2 + mb * (zb - zt) ** 2 + ixx + m * (z - zt) ** 2,
        "IByy": 11.0 + mb * ((xb - xt) ** 2 + (zb - zt) ** 2) + iyy + m * ((x - xt) ** 2 + (z - zt) ** 2),
        "IBzz": 2.8 + mb * (xb - xt) ** 2 + izz + m * (x - xt) ** 2,
        "IBxz": 2.4 - mb * (xb - xt) * (zb - zt) + ixz - m * (x - xt) * (z - zt),
    }
    for k, v in want.items():
        assert out[k] == pytest.approx(v, rel=1e-13, abs=0), k
    unchanged = [k for k in bike.to_dict() if k not in want]
    assert all(out[k] == bike[k] for k in unchanged)
    assert out.name == "benchmark + lumped"
    assert add_rider(bike, Rider(m, x, z, (ixx, iyy, izz, ixz))) == out


def test_rider_input_is_checked():
    with pytest.raises(ValueError, match="mass m must be > 0"):
        Rider(0.0, 0.3, -1.0, (1.0, 1.0, 1.0, 0.0))
    with pytest.raises(ValueError, match=r"\(Ixx, Iyy, Izz, Ixz\)"):
        Rider(70.0, 0.3, -1.0, (1.0, 1.0, 1.0))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="rider must be"):
        Bicycle.benchmark().add_rider({"m": 70.0})
    with pytest.raises(ValueError, match="missing lsp, lamst, hbb, lcs, whb, LhbR, LhbF$"):
        Rider.seated(DATA / "JasonYeadonMeas.txt", DATA / "JasonRigidYeadonCFG.txt", Bicycle.benchmark(), {"lst": 0.5})


@pytest.fixture(scope="module")
def rigid_and_jason(tmp_path_factory):
    """bikestab's Rigid + Jason and BicycleParameters' (configure_rider on the same files)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # BP's ufloat and "already got parameters" messages
        bp_rigid = bp.Bicycle("Rigid", pathToData=str(APP_DATA))
        rigid = Bicycle.from_bicycleparameters(bp_rigid)
    measured = tomllib.loads((DATA / "rigid_measured.toml").read_text())
    raw = tmp_path_factory.mktemp("riders") / "Jason" / "RawData"
    raw.mkdir(parents=True)
    for f in ("JasonYeadonMeas.txt", "JasonRigidYeadonCFG.txt"):
        (raw / f).write_text((DATA / f).read_text())
    bench = remove_uncertainties(bp_rigid.parameters["Benchmark"])
    rider_par, _, bp_ridden = configure_rider(str(raw.parent), "Rigid", bench, measured, False)
    jason = Rider.seated(DATA / "JasonYeadonMeas.txt", DATA / "JasonRigidYeadonCFG.txt", rigid, measured)
    return rigid, jason, rider_par, {k: float(v) for k, v in bp_ridden.items()}


def test_yeadon_rider_matches_bicycleparameters(rigid_and_jason):
    rigid, jason, rider_par, bp_ridden = rigid_and_jason
    assert jason.name == "Jason"
    assert jason.m == pytest.approx(rider_par["mB"], rel=1e-12)
    assert (jason.x, jason.z) == pytest.approx((rider_par["xB"], rider_par["zB"]), rel=1e-12)
    assert jason.inertia == pytest.approx([rider_par[k] for k in ("IBxx", "IByy", "IBzz", "IBxz")], rel=1e-12)
    ridden = rigid.add_rider(jason)
    for k in ridden.to_dict():
        assert ridden[k] == pytest.approx(bp_ridden[k], rel=1e-10, abs=1e-14), k
    assert ridden["mB"] == pytest.approx(rigid["mB"] + 80.14572327535318, rel=1e-12)


def test_yeadon_rider_eigenvalues_match_bicycleparameters(rigid_and_jason):
    rigid, jason, _, bp_ridden = rigid_and_jason
    ridden = rigid.add_rider(jason)
    pset = Meijaard2007ParameterSet({**bp_ridden, "v": 0.0}, True)
    want, _ = Meijaard2007Model(pset).calc_eigen(v=SPEEDS)
    got = Whipple(ridden).eigenvalues(SPEEDS)
    for g, w in zip(got, np.atleast_2d(want), strict=True):
        assert np.sort_complex(g) == pytest.approx(np.sort_complex(w), rel=1e-8, abs=1e-8)
    # The weave speed is where BP's largest real part of the weave pair crosses zero.
    v_w = Whipple(ridden).critical_speeds().weave_speed
    re_max = [
        max(e.real for e in ev if abs(e.imag) > 1e-9)
        for ev in Meijaard2007Model(pset).calc_eigen(v=[v_w - 1e-4, v_w + 1e-4])[0]
    ]
    assert re_max[0] > 0 > re_max[1]
