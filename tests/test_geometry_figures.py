"""Pictures BicycleParameters users expect (issue 16, item 5): the geometry's numbers
against BP's own geometry functions and against a solid ellipsoid built by hand; the
comparison figure's curves against numpy's eigenvalues; the Bode figure's curves against
``|G(i w)|`` computed from the state matrices with numpy."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import bicycleparameters as bp
import matplotlib.pyplot as plt
import numpy as np
import pytest
from bicycleparameters.bicycle import trail as bp_trail
from bicycleparameters.geometry import distance_to_steer_axis, fundamental_geometry_plot_data

from bikestab import Bicycle, Vehicle, Whipple, plots
from bikestab.errors import ParameterFileWarning
from bikestab.geometry import geometry_data

APP_DATA = Path(bp.__file__).parent / "app-data" / "bicycles"
BIKES = ["Benchmark", "Crescendo", "Fisher", "Pista", "Rigid", "Yellow"]


def _bike(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterFileWarning)
        return Bicycle.from_file(APP_DATA / name / "Parameters" / f"{name}Benchmark.txt")


@pytest.mark.parametrize("name", BIKES)
def test_geometry_matches_bicycleparameters(name):
    bike = _bike(name)
    g = geometry_data(bike)
    par = bike.to_dict()
    # The frames are BP's fundamental geometry (rear hub, the two feet on the steer axis, front hub).
    x, z = fundamental_geometry_plot_data(par)
    pts = g["frames"]["rear frame"] + g["frames"]["fork"][1:]
    assert np.array(pts) == pytest.approx(np.column_stack([x.astype(float), -z.astype(float)]), abs=1e-12)
    # The trail: BP's trail of the fork offset, and where the drawn steer axis meets the ground.
    c, _ = bp_trail(par["rF"], par["lam"], g["trail"]["fork_offset"])
    assert c == pytest.approx(par["c"], rel=1e-12) and g["trail"]["c"] == par["c"]
    (x0, h0), (x1, h1) = g["steer_axis"]
    assert h0 == 0.0 and x0 == pytest.approx(par["w"] + par["c"], rel=1e-14)
    assert math.atan2(x0 - x1, h1 - h0) == pytest.approx(par["lam"], rel=1e-12)
    # The fork offset is the front hub's distance to the steer axis (BP's distance function).
    hub = np.array([par["w"], 0.0, -par["rF"]])
    assert g["trail"]["fork_offset"] == pytest.approx(
        distance_to_steer_axis(par["w"], par["c"], par["lam"], hub), rel=1e-10
    )
    # The whole bicycle's centre of mass: the mass-weighted mean of the bodies'.
    m = {b: par[f"m{b}"] for b in "RBHF"}
    mean = sum(np.array(g["centres"][b]) * m[b] for b in "RBHF") / sum(m.values())
    assert g["centres"]["total"] == pytest.approx(tuple(mean), rel=1e-12)


def test_equimomental_ellipse_of_a_solid_ellipsoid_is_the_ellipsoid():
    # A uniform ellipsoid, semi-axes a (in plane, tilted theta nose-down... up from +x), b (y), c.
    mass, a, b, c, theta = 60.0, 0.35, 0.2, 0.15, math.radians(62.0)
    i_own = mass / 5 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    # The body's x' axis points at theta above +x (height up = -z): in (x, y, z) (cos, 0, -sin).
    rot = np.array([[math.cos(theta), 0, math.sin(theta)], [0, 1, 0], [-math.sin(theta), 0, math.cos(theta)]])
    i = rot @ i_own @ rot.T
    bike = Bicycle.benchmark().replace(mB=mass, IBxx=i[0, 0], IByy=i[1, 1], IBzz=i[2, 2], IBxz=i[0, 2])
    e = geometry_data(bike)["ellipses"]["B"]
    assert (e["width"], e["height"]) == pytest.approx((2 * a, 2 * c), rel=1e-12)
    assert e["angle"] == pytest.approx(62.0, abs=1e-9)
    assert e["centre"] == (0.3, 0.9) and e["mass"] == mass
    bp_style = geometry_data(bike, ellipse="bicycleparameters")["ellipses"]["B"]
    i_min, i_max = np.linalg.eigvalsh(i[np.ix_([0, 2], [0, 2])])
    assert (bp_style["width"], bp_style["height"]) == pytest.approx(
        (i_max / 2, math.sqrt(i_min * i_max) / 2), rel=1e-12
    )
    with pytest.raises(ValueError, match="ellipse must be one of"):
        geometry_data(bike, ellipse="round")


def test_geometry_figure_is_to_scale_with_masses_and_motors():
    bike = Bicycle.benchmark().add_mass("rear_frame", m=4.0, x=0.6, z=-0.5)
    fig = plots.geometry(
        bike, masses=[{"name": "battery", "m": 4.0, "x": 0.6, "z": -0.5}], motors=[{"wheel": "front", "m": 2.0}]
    )
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0 and ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "height [m]"
    circles = sorted(p.get_radius() for p in ax.patches if type(p).__name__ == "Circle")
    assert circles == [0.3, 0.35]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "battery 4 kg" in labels and "front hub motor 2 kg" in labels and "trail c = 80.0 mm" in labels
    battery = next(ln for ln in ax.lines if ln.get_label() == "battery 4 kg")
    assert (battery.get_xdata()[0], battery.get_ydata()[0]) == (0.6, 0.5)
    plt.close(fig)


def test_compare_draws_each_mode_of_each_vehicle():
    bikes = [Bicycle.benchmark(), Vehicle.named("browser_jason")]
    v = np.linspace(0.0, 10.0, 41)
    fig = plots.compare(bikes, v, labels=["bench", "bj"])
    ax_re, ax_f = fig.axes
    weave = next(ln for ln in ax_re.lines if ln.get_label() == "bench: weave")
    k = 24  # 6 m/s: the weave is an oscillation, the + Im member of numpy's eigenvalues
    ev = np.linalg.eigvals(Whipple(Bicycle.benchmark()).state_matrix(v[k]))
    top = ev[np.argmax(ev.imag)]
    assert weave.get_ydata()[k] == pytest.approx(top.real, rel=1e-9)
    freq = ax_f.lines[0]
    assert freq.get_ydata()[k] == pytest.approx(top.imag / (2 * np.pi), rel=1e-9)
    assert weave.get_color() == "#0072B2"  # bikestab.style: weave
    styles = {ln.get_label().split(":")[0]: ln.get_linestyle() for ln in ax_re.lines if ":" in ln.get_label()}
    assert styles == {"bench": "-", "bj": "--"}
    plt.close(fig)
    with pytest.raises(TypeError, match="expected a Bicycle, a Vehicle or a model"):
        plots.compare([{"w": 1.0}], v)


def test_bode_is_the_frequency_response_of_the_state_matrices():
    bike = Bicycle.benchmark()
    model = Whipple(bike)
    speeds, f = [3.0, 5.0], np.array([0.05, 0.3, 1.0, 4.0])
    fig = plots.bode(bike, speeds, freqs=f)
    mag_phi, mag_delta, ph_phi, ph_delta = fig.axes
    b = model.input_matrix()[:, 1]  # steer torque
    for k, v in enumerate(speeds):
        a = model.state_matrix(v)
        g = np.array([np.linalg.solve(2j * np.pi * fi * np.eye(4) - a, b) for fi in f])
        for out, mag, ph in ((0, mag_phi, ph_phi), (1, mag_delta, ph_delta)):
            assert mag.lines[k].get_ydata() == pytest.approx(20 * np.log10(np.abs(g[:, out])), abs=1e-9)
            wrapped = (ph.lines[k].get_ydata() - np.degrees(np.angle(g[:, out])) + 180) % 360 - 180
            assert wrapped == pytest.approx(np.zeros(len(f)), abs=1e-9)
    assert mag_phi.get_title() == "Tdelta -> phi" and mag_phi.get_xscale() == "log"
    plt.close(fig)
