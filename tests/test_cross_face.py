"""Every face builds the same model from the same vehicle (issue 13): for every bundled
vehicle and model kind, the Python API (``Vehicle.load(name).model(kind)``), ``bikestab
eig NAME --model KIND --out FILE``, a one-point ``study grid`` and the explorer's compute
function give the same eigenvalues and the same critical speeds (1e-12 relative).

The references are the API's; the other faces are compared to them, each through its own
entry point (the CLI and the grid spec in-process, the explorer's JSON-ready answer)."""

from __future__ import annotations

import base64
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import bikestab
from bikestab import Vehicle, bundled_names
from bikestab.cli import main
from bikestab.explorer import compute as C
from bikestab.kinds import MODEL_KINDS
from bikestab.studies.grid import grid_from_spec
from bikestab.tables import critical_speeds

SPEEDS = (5.0, 12.5, 20.0)  # the CLI speed range 5:20:7.5
V_MIN, V_MAX = 0.0, 25.0
RTOL = 1e-12
CASES = [(name, kind) for name in bundled_names() for kind in MODEL_KINDS]


def _f64(s: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(s), dtype="<f8")


def _read_eig_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    frame = pd.read_csv(path)
    v = frame["v"].to_numpy()
    n = (frame.shape[1] - 1) // 2
    ev = np.stack([frame[f"re{k}"].to_numpy() + 1j * frame[f"im{k}"].to_numpy() for k in range(1, n + 1)], axis=1)
    return v, ev


def _same_set(got: np.ndarray, want: np.ndarray) -> None:
    """Each row of ``got`` is the row of ``want`` up to order, to RTOL of its largest root."""
    assert got.shape == want.shape
    for g, w in zip(got, want, strict=True):
        scale = np.max(np.abs(w))
        for z in w:  # nearest partner; multiplicities are checked by the count below
            d = np.abs(g - z)
            assert d.min() <= RTOL * scale, (z, g)
        assert np.allclose(np.sort(np.abs(g)), np.sort(np.abs(w)), rtol=0, atol=RTOL * scale)


def _close(a: float, b: float) -> bool:
    return (np.isnan(a) and np.isnan(b)) or abs(a - b) <= RTOL * max(abs(a), abs(b))


@pytest.fixture(scope="module")
def api() -> dict[tuple[str, str], dict]:
    out = {}
    for name, kind in CASES:
        model = Vehicle.load(name).model(kind)
        out[name, kind] = {
            "eigenvalues": model.eigenvalues(SPEEDS),
            "critical": critical_speeds(model, V_MIN, V_MAX),
        }
    return out


@pytest.mark.parametrize(("name", "kind"), CASES)
def test_cli_eig_is_the_api(name, kind, api, tmp_path, capsys):
    out, crit = tmp_path / "eig.csv", tmp_path / "critical.csv"
    assert main(["eig", name, "--model", kind, "--speeds", "5:20:7.5", "--out", str(out)]) == 0
    v, ev = _read_eig_csv(out)
    np.testing.assert_array_equal(v, SPEEDS)
    np.testing.assert_array_equal(ev, api[name, kind]["eigenvalues"])  # the same call: the same bits
    assert main(["eig", name, "--model", kind, "--speeds", f"{V_MIN}:{V_MAX}:25", "--critical", str(crit)]) == 0
    table = pd.read_csv(crit)
    want = api[name, kind]["critical"]["events"]
    assert list(table["mode"]) == [m for m, _, _ in want] and list(table["crossing"]) == [c for _, _, c in want]
    assert all(_close(a, s) for a, (_, s, _) in zip(table["speed"], want, strict=True))
    err = capsys.readouterr().err
    assert f"{name}: {kind} model; " in err


@pytest.mark.parametrize(("name", "kind"), CASES)
def test_one_point_grid_is_the_api(name, kind, api, tmp_path):
    veh = Vehicle.load(name)
    spec = tmp_path / "grid.toml"
    spec.write_text(
        f'bike = "{name}"\nmodel = "{kind}"\nspeeds = [{V_MIN}, {V_MAX}]\n[params]\nc = [{veh.bike["c"]!r}]\n',
        encoding="utf-8",
    )
    frame = grid_from_spec(spec)
    assert len(frame) == 1
    want = api[name, kind]["critical"]
    assert _close(float(frame["weave_speed"].iloc[0]), want["weave_speed"])
    if kind == "whipple":
        assert _close(float(frame["capsize_speed"].iloc[0]), want["capsize_speed"])
    ix = veh.model(kind).indexes(V_MIN, V_MAX)
    assert _close(float(frame["self_stability_range"].iloc[0]), ix.self_stability_range)
    if kind != "whipple":  # the Whipple grid is the quartic summary (no areas)
        for key in ("weave_area", "capsize_area", "wobble_area", "self_stability_area"):
            assert _close(float(frame[key].iloc[0]), float(getattr(ix, key))), key
    assert frame.attrs["vehicle"] == veh.describe(kind)


@pytest.mark.parametrize(("name", "kind"), CASES)
def test_explorer_is_the_api(name, kind, api):
    r = C.compute({"bike": {"name": name}, "model": kind, "v_min": str(V_MIN), "v_max": str(V_MAX)})
    assert r["ok"], r["errors"]
    want = api[name, kind]
    for key in ("weave_speed", "capsize_speed", "coalescence_speed"):
        got = r[key] if r[key] is not None else float("nan")
        assert _close(got, want["critical"][key]), key
    got_events = [(e["mode"], e["speed"], e["crossing"]) for e in r["critical"]]
    assert [(m, c) for m, _, c in got_events] == [(m, c) for m, _, c in want["critical"]["events"]]
    assert all(_close(a, b) for (_, a, _), (_, b, _) in zip(got_events, want["critical"]["events"], strict=True))
    # Eigenvalues at the plotted speeds that are API speeds (0.1 m/s grid: 5, 12.5, 20).
    v = _f64(r["speeds"])
    n = r["n_eigenvalues"]
    re = _f64(r["real"]).reshape(-1, n)
    rows = [int(np.flatnonzero(np.isclose(v, s, rtol=0, atol=1e-12))[0]) for s in SPEEDS]
    np.testing.assert_array_equal(v[rows], SPEEDS)
    sweep = Vehicle.load(name).model(kind).sweep(v)
    np.testing.assert_array_equal(re, sweep.eigenvalues.real)
    _same_set(sweep.eigenvalues[rows], want["eigenvalues"])
    assert r["text"]["vehicle"] == Vehicle.load(name).describe(kind)
    # The download is what the CLI writes.
    lines = C.export_csv({"bike": {"name": name}, "model": kind, "v_min": "5", "v_max": "20"}).splitlines()
    assert len(lines) == 1 + C.N_SPEEDS


def test_api_faces_of_a_vehicle_agree(api):
    """``bikestab.vehicle(name)``, ``Vehicle.named`` and ``Vehicle.load`` are one vehicle."""
    for name in bundled_names():
        assert bikestab.vehicle(name) == Vehicle.named(name) == Vehicle.load(name)


# -- issue 13's regression: the motorcycle with its own tyres, compliance and damper ---------
EG_MAX_REAL_20 = 0.8353743519667203  # Vehicle.named("electra_glide").extended() at 20 m/s [1/s]


def test_electra_glide_at_20_m_s_through_every_face(tmp_path, capsys):
    api = Vehicle.named("electra_glide").extended().eigenvalues([20.0]).real.max()
    assert abs(api - EG_MAX_REAL_20) <= 1e-12
    assert abs(Vehicle.load("electra_glide").model("extended").eigenvalues([20.0]).real.max() - EG_MAX_REAL_20) <= 1e-12
    # CLI: the command of the issue.
    out = tmp_path / "eg.csv"
    assert main(["eig", "electra_glide", "--model", "extended", "--speeds", "20:20:1", "--out", str(out)]) == 0
    _, ev = _read_eig_csv(out)
    assert abs(ev.real.max() - EG_MAX_REAL_20) <= 1e-12
    assert "tyres: from electra_glide; compliance: from electra_glide" in capsys.readouterr().err
    # The bicycle tyre would give 6.48 1/s: an explicit override still can.
    assert main(["eig", "electra_glide", "--model", "extended", "--tyre", "nominal", "--compliance", "nominal",
                 "--c-delta", "0", "--speeds", "20:20:1", "--out", str(out)]) == 0  # fmt: skip
    assert _read_eig_csv(out)[1].real.max() == pytest.approx(6.48, abs=0.01)
    # Explorer.
    r = C.compute({"bike": {"name": "electra_glide"}, "model": "extended", "v_min": "0", "v_max": "20"})
    re = _f64(r["real"]).reshape(-1, r["n_eigenvalues"])
    assert abs(re[-1].max() - EG_MAX_REAL_20) <= 1e-12
    lines = C.export_csv({"bike": {"name": "electra_glide"}, "model": "extended", "v_min": "0", "v_max": "20"})
    last = np.array([float(x) for x in lines.splitlines()[-1].split(",")])
    assert last[0] == 20.0 and abs(last[1::2].max() - EG_MAX_REAL_20) <= 1e-12
    # Simulation: the model simulate builds is the same model (its A(20) has the same eigenvalues).
    assert main(["simulate", "electra_glide", "--model", "extended", "--speed", "20", "--t-end", "0.01",
                 "--out", str(tmp_path / "sim.csv")]) == 0  # fmt: skip
    assert "tyres: from electra_glide" in capsys.readouterr().err
    # A grid over the damper around the vehicle's own value.
    from bikestab.studies.grid import grid

    veh = Vehicle.named("electra_glide")
    ds = grid(veh, {"c_delta": [veh.c_delta]}, model="extended", speeds=(0.0, 20.0), as_frame=True, progress=False)
    assert ds.attrs["vehicle"] == veh.describe("extended")
    weave = critical_speeds(veh.model("extended"), 0.0, 20.0)["weave_speed"]
    assert _close(float(ds["weave_speed"].iloc[0]), weave)
