// bikestab explorer: collects the form, posts it to /api/compute, draws the answer.
// One request in flight at a time; a change made meanwhile is sent when it returns
// (the latest state always wins, nothing queues up).
"use strict";

const FIELDS = {
  speeds: [["v_min", "v_min [m/s]"], ["v_max", "v_max [m/s]"]],
  geometry: [["w", "wheelbase w [m]"], ["c", "trail c [m]"], ["lam", "steer tilt lam [rad]"]],
  masses: [["mR", "rear wheel mR [kg]"], ["mB", "rear frame + rider mB [kg]"],
           ["mH", "front frame mH [kg]"], ["mF", "front wheel mF [kg]"]],
  battery: [["battery_m", "mass [kg]"], ["battery_x", "x [m] (forward)"], ["battery_z", "z [m] (down)"]],
  hubs: [["hub_rear_m", "rear: mass [kg]"], ["hub_front_m", "front: mass [kg]"],
         ["hub_rear_Ixx", "rear: Ixx [kg m²]"], ["hub_front_Ixx", "front: Ixx [kg m²]"],
         ["hub_rear_Iyy", "rear: Iyy [kg m²]"], ["hub_front_Iyy", "front: Iyy [kg m²]"]],
  tyre: [["C_alpha", "C_alpha [1/rad]"], ["C_gamma", "C_gamma [1/rad]"],
         ["C_Malpha", "C_Malpha [m/rad]"], ["C_Mgamma", "C_Mgamma [m/rad]"],
         ["C_Mx", "C_Mx [m/rad]"], ["sigma_alpha", "sigma_alpha [m]"],
         ["sigma_gamma", "sigma_gamma [m] (blank: 0.1 sigma_alpha)"], ["c_delta", "steer damper c_delta [N m s/rad]"]],
  compliance: [["k_beta", "k_beta [N m/rad]"], ["c_beta", "c_beta [N m s/rad]"], ["h_beta", "h_beta [m]"]],
};

let bikeSource = { name: "benchmark" };
let inFlight = false, dirty = false, seq = 0;

const $ = (id) => document.getElementById(id);
const val = (key) => $("f-" + key).value;

function buildControls() {
  for (const [group, fields] of Object.entries(FIELDS)) {
    const box = $(group);
    for (const [key, label] of fields) {
      const div = document.createElement("div");
      div.className = "field";
      div.innerHTML = `<label for="f-${key}">${label}</label>` +
        `<input id="f-${key}" name="${key}" inputmode="decimal">` +
        `<span class="hint" id="h-${key}"></span><span class="err" id="e-${key}"></span>`;
      box.appendChild(div);
    }
  }
}

function setValues(values) {
  for (const [k, v] of Object.entries(values)) {
    const el = $("f-" + k);
    if (el) el.value = v === null || v === undefined ? "" : String(v);
  }
  lamHint();
}

function lamHint() {
  const lam = parseFloat(val("lam"));
  $("h-lam").textContent = Number.isFinite(lam) ? `= ${(lam * 180 / Math.PI).toFixed(2)}°` : "";
}

function group(fields) {
  const out = {};
  for (const [k] of fields) out[k] = val(k);
  return out;
}

function state() {
  const tyre = group(FIELDS.tyre);
  const c_delta = tyre.c_delta;
  delete tyre.c_delta;
  return {
    bike: bikeSource,
    model: val("model"),
    v_min: val("v_min"), v_max: val("v_max"),
    params: { ...group(FIELDS.geometry), ...group(FIELDS.masses) },
    battery: group(FIELDS.battery),
    hubs: group(FIELDS.hubs),
    tyre, c_delta,
    compliance: group(FIELDS.compliance),
  };
}

function showErrors(errors) {
  for (const el of document.querySelectorAll(".err")) el.textContent = "";
  for (const el of document.querySelectorAll("input.invalid")) el.classList.remove("invalid");
  for (const [key, msg] of Object.entries(errors || {})) {
    const el = $("e-" + key) || $("e-form");
    el.textContent = msg;
    const input = $("f-" + key);
    if (input) input.classList.add("invalid");
  }
}

function modelVisibility() {
  const m = val("model");
  $("g-tyre").classList.toggle("off", m === "whipple");
  $("g-compliance").classList.toggle("off", m !== "extended");
  for (const el of document.querySelectorAll("#g-tyre input")) el.disabled = m === "whipple";
  for (const el of document.querySelectorAll("#g-compliance input")) el.disabled = m !== "extended";
}

function f64(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Float64Array(bytes.buffer);
}

// One line per tracked curve of the Sweep, coloured by its mode label (r.labels); the
// frequency of a complex pair is drawn once (its +Im member). Lines with fixed axis
// ranges draw several times faster than thousands of SVG markers.
const MODE_COLOURS = { weave: "#1f77b4", capsize: "#d62728", castering: "#7f7f7f", wobble: "#9467bd" };

function modeColour(label) {
  return MODE_COLOURS[label] || "#2ca02c";
}

function draw(r) {
  const v = f64(r.speeds), re = f64(r.real), fr = f64(r.frequency);
  const n = r.n_speeds, k = r.n_eigenvalues;
  const labels = r.labels || [];
  const reTraces = [], frTraces = [];
  let fmax = 1;
  for (let j = 0; j < k; j++) {
    const reCol = new Float64Array(n), frCol = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      reCol[i] = re[i * k + j];
      frCol[i] = fr[i * k + j];
      if (Number.isFinite(frCol[i]) && frCol[i] > fmax) fmax = frCol[i];
    }
    const label = labels[j] || "";
    const colour = modeColour(label);
    reTraces.push({ x: v, y: reCol, type: "scatter", mode: "lines", name: label, line: { width: 1.6, color: colour },
      hovertemplate: `${label}<br>v=%{x:.3f} m/s<br>Re=%{y:.4f} 1/s<extra></extra>` });
    if (frCol.some(Number.isFinite)) {
      frTraces.push({ x: v, y: frCol, type: "scatter", mode: "lines", connectgaps: false, name: label,
        line: { width: 1.6, color: colour }, hovertemplate: `${label}<br>v=%{x:.3f} m/s<br>f=%{y:.3f} Hz<extra></extra>` });
    }
  }
  const bands = r.stable_intervals.map(([a, b]) => ({
    type: "rect", xref: "x", yref: "paper", x0: a, x1: b, y0: 0, y1: 1,
    fillcolor: "rgba(40,160,60,0.15)", line: { width: 0 }, layer: "below",
  }));
  const lines = r.changes.map((c) => ({
    type: "line", xref: "x", yref: "paper", x0: c.speed, x1: c.speed, y0: 0, y1: 1,
    line: { dash: "dash", width: 1, color: c.crossing === "stabilises" ? "#1a7f37" : "#c00" },
  }));
  const span = [v[0], v[n - 1]];
  const common = { margin: { l: 60, r: 10, t: 30, b: 40 }, showlegend: false, shapes: [...bands, ...lines],
                   uirevision: "keep-zoom" };
  Plotly.react("plot-real", reTraces, {
    ...common, title: { text: `${r.bike_name}, ${r.model}: real parts (stable bands shaded)`, font: { size: 13 } },
    xaxis: { range: span, title: { text: "speed v [m/s]" } },
    yaxis: { range: [-30, 10], title: { text: "Re λ [1/s]" }, zeroline: true },
  }, { responsive: true, displaylogo: false });
  Plotly.react("plot-freq", frTraces, {
    ...common, title: { text: "damped natural frequencies |Im λ|/2π", font: { size: 13 } },
    xaxis: { range: span, title: { text: "speed v [m/s]" } },
    yaxis: { range: [0, Math.min(fmax, 60) * 1.05], title: { text: "frequency [Hz]" } },
  }, { responsive: true, displaylogo: false });
}

function showNumbers(r) {
  $("r-weave").textContent = r.text.weave_speed;
  $("r-capsize").textContent = r.text.capsize_speed;
  $("r-changes").textContent = r.changes.length
    ? r.changes.map((c) => `${c.text} (${c.kind}${c.kind === "oscillatory" ? ", " + c.frequency_hz.toFixed(3) + " Hz" : ""})`).join("; ")
    : "none in range";
  $("r-stable-range").textContent = r.text.stable_range;
  $("r-vehicle").textContent = r.text.vehicle;
  for (const key of ["weave_area", "capsize_area", "wobble_area", "self_stability_area", "self_stability_range"]) {
    const x = r.indexes[key];
    $("i-" + key).textContent = x === null || x === undefined ? "no such mode" : x.toPrecision(8);
  }
}

async function recompute() {
  if (inFlight) { dirty = true; return; }
  inFlight = true; dirty = false;
  const my = ++seq, t0 = performance.now();
  try {
    const resp = await fetch("/api/compute", {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(state()),
    });
    const r = await resp.json();
    const t1 = performance.now();
    showErrors(r.errors);
    if (r.ok) {
      draw(r);
      showNumbers(r);
      $("status").textContent = `server ${r.compute_ms.toFixed(1)} ms, ` +
        `answer after ${(t1 - t0).toFixed(0)} ms, drawn after ${(performance.now() - t0).toFixed(0)} ms`;
    } else {
      $("status").textContent = "not recomputed: fix the marked value";
    }
    document.body.dataset.seq = String(my);
    document.body.dataset.ok = String(r.ok);
  } catch (e) {
    $("status").textContent = "server not reachable: " + e;
  } finally {
    inFlight = false;
    if (dirty) recompute();
  }
}

async function loadBike(source) {
  const resp = await fetch("/api/bike", {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify({ bike: source }),
  });
  const r = await resp.json();
  if (!r.ok) { showErrors(r.errors); return false; }
  bikeSource = source;
  // The vehicle's own tyre, compliance and damper become the controls' values.
  setValues({ ...r.params, ...r.tyre, ...r.compliance, c_delta: r.c_delta });
  return r;
}

async function download(kind) {
  $("e-download").textContent = "";
  const resp = await fetch(`/api/export.${kind}`, {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(state()),
  });
  if (!resp.ok) {
    const r = await resp.json();
    showErrors(r.errors);
    $("e-download").textContent = "no download: fix the marked value";
    return;
  }
  const cd = resp.headers.get("Content-Disposition") || "";
  const m = /filename="([^"]+)"/.exec(cd);
  const blob = await resp.blob();
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = m ? m[1] : `bikestab.${kind}`;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

async function init() {
  buildControls();
  const d = await (await fetch("/api/defaults")).json();
  const sel = $("f-bike");
  for (const name of d.bikes) sel.add(new Option(name, name, name === d.bike, name === d.bike));
  setValues({ ...d.params, ...d.tyre, ...d.compliance, ...d.battery, ...d.hubs,
              c_delta: d.c_delta, v_min: d.v_min, v_max: d.v_max });
  $("f-model").value = d.model;
  modelVisibility();
  for (const el of document.querySelectorAll("#controls input:not([type=file])")) {
    el.addEventListener("input", () => { if (el.id === "f-lam") lamHint(); recompute(); });
  }
  $("f-model").addEventListener("change", () => { modelVisibility(); recompute(); });
  sel.addEventListener("change", async () => {
    for (const o of [...sel.options]) if (o.value === "__upload__") o.remove();
    $("f-upload").value = "";
    if (await loadBike({ name: sel.value })) recompute();
  });
  $("f-upload").addEventListener("change", () => {
    const file = $("f-upload").files[0];
    if (!file) return;
    const reader = new FileReader();
    reader.onload = async () => {
      const r = await loadBike({ filename: file.name, text: String(reader.result) });
      if (r) {
        for (const o of [...sel.options]) if (o.value === "__upload__") o.remove();
        sel.add(new Option(`${r.name} (uploaded)`, "__upload__", true, true));
        recompute();
      }
    };
    reader.readAsText(file);
  });
  $("dl-toml").addEventListener("click", () => download("toml"));
  $("dl-csv").addEventListener("click", () => download("csv"));
  await recompute();
}

init();
