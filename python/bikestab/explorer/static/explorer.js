// bikestab explorer: builds its controls from /api/defaults, posts the form to
// /api/compute, draws the answer. One request in flight at a time; a change made
// meanwhile is sent when it returns (the latest state always wins, nothing queues up).
// Mode colours and line styles come from the server (bikestab.style), never from here.
"use strict";

let CONTROLS = [], STYLES = {}, bikeSource = { name: "benchmark" }, leanAvailable = false;
let inFlight = false, dirty = false, seq = 0;
const GROUP_OF_STATE = { tyre: "tyre", compliance: "compliance", battery: "battery", hubs: "hubs", lean: "lean" };
const OPTION_SELECTS = ["lag_front", "lag_rear", "aero", "rider_lean"];

const $ = (id) => document.getElementById(id);
// A value as shown: 6 significant digits, no float noise (0.13614400000000002 -> 0.136144).
const shown = (x) => (x === null || x === undefined || x === "" ? "" : String(Number(Number(x).toPrecision(6))));

function buildControls(table) {
  const box = $("groups");
  for (const [gid, title] of table.groups) {
    const det = document.createElement("details");
    det.id = "g-" + gid;
    det.open = gid === "geometry";
    det.innerHTML = `<summary>${title}</summary><span class="err" id="e-${gid}"></span>`;
    box.appendChild(det);
  }
  for (const c of table.controls) {
    const div = document.createElement("div");
    div.className = "field";
    const unit = c.unit ? ` [${c.unit}]` : "";
    div.innerHTML = `<label for="f-${c.key}">${c.label}${unit} <span class="hint" id="h-${c.key}"></span></label>` +
      `<div class="ctl"><input type="range" id="s-${c.key}" aria-label="${c.key} slider">` +
      `<input type="number" step="any" id="f-${c.key}" name="${c.key}"></div><span class="err" id="e-${c.key}"></span>`;
    $("g-" + c.group).appendChild(div);
  }
  // the hinge's fields sit under the rider-lean choice, with the note on where they come from
  $("g-options").appendChild($("g-lean"));
  $("g-lean").querySelector("summary").insertAdjacentHTML("afterend", '<span class="note" id="n-lean"></span>');
  $("e-hub_rear") || $("g-hubs").insertAdjacentHTML("beforeend", '<span class="err" id="e-hub_rear"></span><span class="err" id="e-hub_front"></span>');
}

// The number field shows a rounded value and keeps the exact one: an untouched field sends
// the exact value, so the benchmark stays the benchmark.
function setValue(key, v) {
  const el = $("f-" + key);
  if (!el) return;
  el.value = shown(v);
  el.dataset.exact = v === null || v === undefined ? "" : String(v);
  el.dataset.shown = el.value;
  const s = $("s-" + key);
  if (s && el.value !== "") s.value = el.value;
}

function setRanges(ranges) {
  for (const [key, [lo, hi, step]] of Object.entries(ranges || {})) {
    const s = $("s-" + key);
    if (!s) continue;
    s.min = lo; s.max = hi; s.step = step;
    if ($("f-" + key).value !== "") s.value = $("f-" + key).value;
  }
}

function read(key) {
  const el = $("f-" + key);
  return el.value === el.dataset.shown ? el.dataset.exact : el.value;
}

function lamHint() {
  const lam = parseFloat(read("lam"));
  $("h-lam").textContent = Number.isFinite(lam) ? `= ${(lam * 180 / Math.PI).toFixed(2)}°` : "";
}

function state() {
  const out = { bike: bikeSource, model: $("f-model").value, v_min: read("v_min"), v_max: read("v_max"),
                params: {}, battery: {}, hubs: {}, tyre: {}, compliance: {}, lean: {},
                lag: { front: $("f-lag_front").value, rear: $("f-lag_rear").value },
                aero: $("f-aero").value, rider_lean: $("f-rider_lean").value };
  for (const c of CONTROLS) {
    if (c.key === "c_delta") out.c_delta = read("c_delta");
    else (out[GROUP_OF_STATE[c.group]] || out.params)[c.key] = read(c.key);
  }
  return out;
}

function showErrors(errors) {
  for (const el of document.querySelectorAll(".err")) el.textContent = "";
  for (const el of document.querySelectorAll("input.invalid")) el.classList.remove("invalid");
  for (const [key, msg] of Object.entries(errors || {})) {
    const el = $("e-" + key) || $("e-form");
    el.textContent = msg;
    const input = $("f-" + key);
    if (input) {
      input.classList.add("invalid");
      const det = input.closest("details");
      if (det) det.open = true;
    }
  }
}

// What the model uses is enabled, the rest greyed: the tyres and options in the extended
// models, the relaxation lengths only while a tyre has lag, the hinge only when hinged.
function modelVisibility() {
  const m = $("f-model").value, ext = m !== "whipple";
  const hinged = ext && $("f-rider_lean").value === "hinged";
  for (const [gid, on] of [["tyre", ext], ["steering", ext], ["compliance", m === "extended"], ["lean", hinged]]) {
    $("g-" + gid).classList.toggle("off", !on);
    for (const el of $("g-" + gid).querySelectorAll("input")) el.disabled = !on;
  }
  $("g-options").classList.toggle("off", !ext);
  $("f-lag_front").disabled = $("f-lag_rear").disabled = !ext;
  $("f-aero").disabled = !ext || $("f-aero").options.length < 2;
  $("f-rider_lean").disabled = !ext || !leanAvailable;
  const sigma = ext && ($("f-lag_front").value === "relaxation" || $("f-lag_rear").value === "relaxation");
  for (const key of ["sigma_alpha", "sigma_gamma"]) {
    $("f-" + key).disabled = $("s-" + key).disabled = !sigma;
    $("f-" + key).closest(".field").classList.toggle("off", ext && !sigma);
  }
  $("h-sigma_alpha").textContent = ext && !sigma ? "(not used: no tyre has lag)" : "";
}

function f64(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Float64Array(bytes.buffer);
}

function rgba(hex, a) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${n >> 16},${(n >> 8) & 255},${n & 255},${a})`;
}

const modeColour = (mode) => (STYLES[String(mode).split("_")[0]] || STYLES.other).colour;

// One line per tracked curve of the Sweep in its mode's colour and dash (r.styles), one
// legend entry per mode (below the plot, off the data); the frequency of a complex pair is
// drawn once (its +Im member).
function draw(r) {
  const v = f64(r.speeds), re = f64(r.real), fr = f64(r.frequency);
  const n = r.n_speeds, k = r.n_eigenvalues;
  const reTraces = [], frTraces = [], seen = new Set(), seenF = new Set();
  let fmax = 1;
  for (let j = 0; j < k; j++) {
    const reCol = new Float64Array(n), frCol = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      reCol[i] = re[i * k + j];
      frCol[i] = fr[i * k + j];
      if (Number.isFinite(frCol[i]) && frCol[i] > fmax) fmax = frCol[i];
    }
    const label = r.labels[j], st = r.styles[j];
    const line = { width: 1.8, color: st.colour, dash: st.dash };
    reTraces.push({ x: v, y: reCol, type: "scatter", mode: "lines", name: label, legendgroup: label,
      showlegend: !seen.has(label), line,
      hovertemplate: `${label}<br>v = %{x:.3f} m/s<br>Re λ = %{y:.4f} 1/s<extra></extra>` });
    seen.add(label);
    if (frCol.some(Number.isFinite)) {
      frTraces.push({ x: v, y: frCol, type: "scatter", mode: "lines", connectgaps: false, name: label,
        legendgroup: label, showlegend: !seenF.has(label), line,
        hovertemplate: `${label}<br>v = %{x:.3f} m/s<br>f = %{y:.3f} Hz<extra></extra>` });
      seenF.add(label);
    }
  }
  const band = rgba(STYLES.self_stable.colour, 0.16);
  const shapes = r.stable_intervals.map(([a, b]) => ({
    type: "rect", xref: "x", yref: "paper", x0: a, x1: b, y0: 0, y1: 1, fillcolor: band, line: { width: 0 }, layer: "below",
  }));
  const notes = [];
    for (const c of r.changes) {
    const colour = modeColour(c.mode);
    shapes.push({ type: "line", xref: "x", yref: "paper", x0: c.speed, x1: c.speed, y0: 0, y1: 1,
                  line: { dash: "dot", width: 1.2, color: colour } });
    const right = c.speed > v[0] + 0.6 * (v[n - 1] - v[0]);
    notes.push({ x: c.speed, y: 1, xref: "x", yref: "paper", yanchor: "bottom", xanchor: right ? "right" : "left", showarrow: false,
                 text: `${c.mode} ${c.speed.toFixed(2)} m/s`, font: { size: 11, color: colour } });
  }
  const span = [v[0], v[n - 1]];
  const legend = { orientation: "h", x: 0, y: -0.2, yanchor: "top", font: { size: 11 } };
  const common = { margin: { l: 55, r: 10, t: 22, b: 80 }, showlegend: true, legend, shapes, annotations: notes,
                   uirevision: "keep-zoom", hovermode: "closest" };
  const cfg = { responsive: true, displaylogo: false };
  $("t-real").textContent = `${r.bike_name}, ${r.model} model: real parts of the eigenvalues (self-stable speeds shaded)`;
  $("t-freq").textContent = "damped natural frequencies |Im λ|/2π (modes as in the legend above)";
  Plotly.react("plot-real", reTraces, {
    ...common, xaxis: { range: span, title: { text: "speed v [m/s]", standoff: 4 } },
    yaxis: { range: [-30, 10], title: { text: "Re λ [1/s]" }, zeroline: true },
  }, cfg);
  Plotly.react("plot-freq", frTraces, {
    ...common, showlegend: false, margin: { ...common.margin, b: 40 }, xaxis: { range: span, title: { text: "speed v [m/s]", standoff: 4 } },
    yaxis: { range: [0, Math.min(fmax, 60) * 1.05], title: { text: "frequency [Hz]" } },
  }, cfg);
}

// The side view (r.outline: circles, polylines, mass points, inertia ellipses and added
// masses in m, y up; bikestab.geometry.geometry_data reshaped) as SVG.
function drawOutline(o) {
  const svg = $("drawing"), xs = [], ys = [];
  for (const c of o.circles) { xs.push(c.x - c.r, c.x + c.r); ys.push(c.y + c.r); }
  for (const l of o.lines) for (const [x, y] of l.points) { xs.push(x); ys.push(y); }
  for (const m of o.masses) { xs.push(m.x); ys.push(m.y); }
  for (const e of o.ellipses) { const a = Math.max(e.width, e.height) / 2; xs.push(e.x - a, e.x + a); ys.push(e.y + a); }
  for (const m of o.marks) { xs.push(m.x); ys.push(m.y); }
  const x0 = Math.min(...xs) - 0.05, x1 = Math.max(...xs) + 0.05, y1 = Math.max(...ys) + 0.12;
  svg.setAttribute("viewBox", `${x0} ${-y1} ${x1 - x0} ${y1 + 0.05}`);
  const sw = 0.012 * (x1 - x0) / 1.6, mmax = Math.max(...o.masses.map((m) => m.m));
  const style = { ground: `stroke="#999" stroke-width="${sw}"`,
                  "steer axis": `stroke="#555" stroke-width="${sw * 0.7}" stroke-dasharray="${4 * sw} ${2 * sw}"` };
  let html = "";
  for (const e of o.ellipses) {
    html += `<ellipse class="inertia" data-body="${e.name}" cx="${e.x}" cy="${-e.y}" rx="${e.width / 2}" ry="${e.height / 2}" ` +
      `transform="rotate(${-e.angle} ${e.x} ${-e.y})" fill="${e.colour}" fill-opacity="0.12" stroke="${e.colour}" ` +
      `stroke-width="${sw * 0.8}"><title>${e.name}: equimomental inertia ellipse, ${shown(e.width)} m x ` +
      `${shown(e.height)} m at ${shown(e.angle)} deg (${shown(e.m)} kg)</title></ellipse>`;
  }
  for (const c of o.circles) html += `<circle cx="${c.x}" cy="${-c.y}" r="${c.r}" fill="none" stroke="#333" stroke-width="${sw * 1.5}"><title>${c.name}</title></circle>`;
  for (const l of o.lines) {
    const pts = l.points.map(([x, y]) => `${x},${-y}`).join(" ");
    html += `<polyline points="${pts}" fill="none" ${style[l.name] || `stroke="#333" stroke-width="${sw * 1.3}"`}><title>${l.name}</title></polyline>`;
  }
  for (const m of o.masses) {
    const rad = 0.09 * Math.sqrt(m.m / mmax) * (x1 - x0) / 1.6 + sw;
    html += `<circle cx="${m.x}" cy="${-m.y}" r="${rad}" fill="#555" fill-opacity="0.55"><title>${m.name}: ${shown(m.m)} kg at x = ${shown(m.x)} m, height ${shown(m.y)} m</title></circle>`;
  }
  for (const m of o.marks) {  // as plots.geometry: an added mass a square, a hub motor a diamond
    const h = 2.5 * sw, cx = m.x, cy = -m.y;
    const pts = m.kind === "mass" ? [[cx - h, cy - h], [cx + h, cy - h], [cx + h, cy + h], [cx - h, cy + h]]
      : [[cx, cy - 1.3 * h], [cx + 1.3 * h, cy], [cx, cy + 1.3 * h], [cx - 1.3 * h, cy]];
    html += `<polygon class="mark" data-kind="${m.kind}" points="${pts.map((p) => p.join(",")).join(" ")}" fill="${m.colour}" ` +
      `stroke="#000" stroke-width="${sw * 0.5}"><title>${m.name}: ${shown(m.m)} kg at x = ${shown(m.x)} m, height ${shown(m.y)} m</title></polygon>`;
  }
  svg.innerHTML = html;
}

function showNotes(notes) {
  for (const key of ["v_min", "v_max"]) $("n-" + key).textContent = (notes || {})[key] || "";
}

function showNumbers(r) {
  $("r-weave").textContent = r.text.weave_speed;
  $("r-capsize").textContent = r.text.capsize_speed;
  $("r-stable-interval").textContent = r.text.stable_interval;
  $("r-changes").textContent = r.changes.length ? r.changes.map((c) => c.text).join("; ") : "none in range";
  $("r-vehicle").textContent = r.text.vehicle;
  for (const [key, text] of Object.entries(r.text.indexes)) $("i-" + key).textContent = text;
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
      drawOutline(r.outline);
      showNumbers(r);
      showNotes(r.notes);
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

// The vehicle's own options: its tyres' lag, the aerodynamics it has (or the Calspan data)
// and its rider-lean body, each with a note saying where the values come from.
function fillOptions(r) {
  $("f-lag_front").value = r.lag.front;
  $("f-lag_rear").value = r.lag.rear;
  const aero = $("f-aero");
  aero.innerHTML = "";
  for (const [value, label] of r.aero.choices) aero.add(new Option(label, value));
  aero.value = r.aero.value;
  $("n-aero").textContent = r.aero.note;
  leanAvailable = r.rider_lean.available;
  $("f-rider_lean").value = r.rider_lean.value;
  if (r.rider_lean.value === "hinged") $("g-lean").open = true;
  $("n-rider_lean").textContent = leanAvailable ? "" : r.rider_lean.note;
  $("n-lean").textContent = leanAvailable ? r.rider_lean.note : "";
  for (const [k, v] of Object.entries(r.lean)) {
    setValue(k, v);
    $("h-" + k).textContent = r.rider_lean.assumed ? "(assumed: not in the data)" : "";
  }
}

function fill(r) {
  for (const [k, v] of Object.entries({ ...r.params, ...r.tyre, ...r.compliance, c_delta: r.c_delta })) setValue(k, v);
  fillOptions(r);
  setRanges(r.ranges);
  lamHint();
  modelVisibility();
}

async function loadBike(source) {
  const resp = await fetch("/api/bike", {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify({ bike: source }),
  });
  const r = await resp.json();
  if (!r.ok) { showErrors(r.errors); return false; }
  bikeSource = source;
  fill(r);  // the vehicle's own tyre, compliance and damper become the controls' values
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
  const d = await (await fetch("/api/defaults")).json();
  CONTROLS = d.controls.controls;
  STYLES = d.styles;
  buildControls(d.controls);
  const sel = $("f-bike");
  for (const name of d.bikes) sel.add(new Option(name, name, name === d.bike, name === d.bike));
  fill(d);
  for (const [k, v] of Object.entries({ ...d.battery, ...d.hubs, v_min: d.v_min, v_max: d.v_max })) setValue(k, v);
  setRanges(d.ranges);
  $("f-model").value = d.model;
  modelVisibility();
  for (const c of CONTROLS) {
    const f = $("f-" + c.key), s = $("s-" + c.key);
    f.addEventListener("input", () => { if (f.value !== "" && Number.isFinite(+f.value)) s.value = f.value; if (c.key === "lam") lamHint(); recompute(); });
    s.addEventListener("input", () => { f.value = shown(s.value); if (c.key === "lam") lamHint(); recompute(); });
  }
  for (const key of ["v_min", "v_max"]) $("f-" + key).addEventListener("input", recompute);
  $("f-model").addEventListener("change", () => { modelVisibility(); recompute(); });
  for (const key of OPTION_SELECTS) {
    $("f-" + key).addEventListener("change", () => {
      if (key === "rider_lean" && $("f-rider_lean").value === "hinged") $("g-lean").open = true;
      modelVisibility();
      recompute();
    });
  }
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
