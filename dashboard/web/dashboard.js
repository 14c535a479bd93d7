// SPDX-License-Identifier: Apache-2.0
// hk-monitor's live dashboard. Reads the /live WebSocket stream (one JSON frame per robot and
// tick, live_robot.hpp) and draws each robot's panels with uPlot. Keeps the last WINDOW_S seconds
// of simulated time (and at most MAX_POINTS per series). Text from the stream is only ever set as
// textContent. window.hkDashboard holds what the browser test reads.
"use strict";

const WINDOW_S = 60;
const MAX_POINTS = 4000;
// The path keeps fewer: uPlot decimates a line of 4 or more points per pixel column, assuming x
// sorted, and a path that turns back was drawn as vertical strokes. Below 4 x its width, never.
const MAX_PATH_POINTS = 1000;
const REDRAW_MS = 250;  // a robot's panels are redrawn at most this often
const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b"];

// latency_ms: per frame drawn, wall clock now minus the publication stamps of its first and
// last sensor frame (the same machine's clock), and when it was drawn (at_s, seconds since the
// page's start), for the benchmark; the newest MAX_POINTS.
// robots: keyed by robot name, without a prototype (a robot may be called "constructor").
// terrain: from the hello, {basin_curvature, rim_radius_m} of hk-monitor --basin-curvature, or null.
const state = { robots: Object.create(null), frames: 0, droppedForUs: 0, errors: [], control: false, socket: null,
                terrain: null, refused: [],
                latency_ms: { first: [], last: [], at_s: [] }, busy_ms: { read: 0, draw: 0 } };
window.hkDashboard = state;

function fmt(v) {
  if (v === null || v === undefined || Number.isNaN(v)) return "-";
  return Number(v).toPrecision(6);
}

// Draws every parameter change at its time as a dashed vertical line, named.
function markChanges(u, marks) {
  const ctx = u.ctx;
  ctx.save();
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
  ctx.strokeStyle = "#e08000";
  ctx.fillStyle = "#b06000";
  ctx.setLineDash([4, 3]);
  ctx.font = `${Math.round(10 * devicePixelRatio)}px sans-serif`;
  for (const m of marks) {
    const x = u.valToPos(m.t, "x", true);
    if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.fillText(m.label, x + 3, u.bbox.top + 12 * devicePixelRatio);
  }
  ctx.restore();
}

function chart(el, labels, opts = {}) {
  const series = [{ label: opts.xLabel || "t (s)" }].concat(
    labels.map((label, i) => ({ label, stroke: PALETTE[i % PALETTE.length], width: 1.5,
                                points: { show: false } })));
  const width = Math.max(380, el.clientWidth || 420);
  const data = [[]].concat(labels.map(() => []));
  const hooks = opts.marks ? { draw: [(u) => markChanges(u, opts.marks)] } : {};
  return new uPlot({ width, height: 180, series, scales: { x: { time: false } },
                     legend: { live: false }, hooks }, data, el);
}

// The basin's contours on the path: the bowl z = k r^2 at every fifth of its rim height (circles
// about the bottom, at r = R sqrt(i / 5)), dotted; the rim solid. el.dataset.contours: how many.
function drawContours(u, el) {
  const t = state.terrain;
  if (!t || !(t.basin_curvature > 0)) return;
  const ctx = u.ctx;
  const cx = u.valToPos(0, "x", true), cy = u.valToPos(0, "y", true);
  ctx.save();
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
  ctx.strokeStyle = "#888";
  ctx.lineWidth = 1;
  let drawn = 0;
  for (let i = 1; i <= 5; i++) {
    const r = t.rim_radius_m * Math.sqrt(i / 5);
    const rx = Math.abs(u.valToPos(r, "x", true) - cx), ry = Math.abs(u.valToPos(r, "y", true) - cy);
    if (!Number.isFinite(rx) || !Number.isFinite(ry)) continue;
    ctx.setLineDash(i === 5 ? [] : [2, 4]);
    ctx.beginPath();
    ctx.ellipse(cx, cy, rx, ry, 0, 0, 2 * Math.PI);
    ctx.stroke();
    drawn++;
  }
  ctx.restore();
  el.dataset.contours = String(drawn);
}

function pathChart(el) {
  const width = Math.max(380, el.clientWidth || 420);
  return new uPlot({
    mode: 2, width, height: 260,
    scales: { x: { time: false, auto: true }, y: { auto: true } },
    axes: [{ label: "x (m)" }, { label: "y (m)" }],
    legend: { show: false },
    hooks: { draw: [(u) => drawContours(u, el)] },
    series: [{}, { label: "path", stroke: PALETTE[0], width: 1.5, points: { show: false },
                   facets: [{ scale: "x", auto: true }, { scale: "y", auto: true }] }],
  }, [null, [[], []]], el);
}

// A spectrogram of one channel: uPlot's axes and scales, the columns drawn as cells in its
// draw hook (uPlot has no heatmap series). Colour: log10 power from the window's lowest to its
// highest value in that channel.
const RAMP = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
function ramp(a) {
  const x = Math.max(0, Math.min(1, a)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(x));
  const f = x - i;
  const c = RAMP[i].map((v, k) => Math.round(v + f * (RAMP[i + 1][k] - v)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

function drawSpectrogram(u, s, channel) {
  const cols = s.power[channel];
  if (!cols || cols.length === 0) return;
  let lo = Infinity, hi = -Infinity;
  const logs = cols.map((col) => col.map((p) => Math.log10(p + 1e-12)));
  for (const col of logs) for (const v of col) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  const span = Math.max(1e-9, hi - lo);
  const ctx = u.ctx;
  ctx.save();
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
  for (let k = 0; k < logs.length; k++) {
    const dt = k > 0 ? s.t[k] - s.t[k - 1] : (s.t[1] - s.t[0]) || 0.5;
    const x0 = u.valToPos(s.t[k] - dt, "x", true), x1 = u.valToPos(s.t[k], "x", true);
    for (let b = 0; b < logs[k].length; b++) {
      const y0 = u.valToPos((b + 0.5) * s.bin_hz, "y", true);
      const y1 = u.valToPos((b - 0.5) * s.bin_hz, "y", true);
      ctx.fillStyle = ramp((logs[k][b] - lo) / span);
      ctx.fillRect(x0, y0, Math.max(1, x1 - x0 + 0.5), Math.max(1, y1 - y0 + 0.5));
    }
  }
  ctx.restore();
}

function spectrogramChart(el, label, s, channel) {
  const width = Math.max(380, el.clientWidth || 420);
  return new uPlot({
    width, height: 110, legend: { show: false },
    title: label,
    series: [{}, { label, stroke: "transparent", points: { show: false } }],
    scales: { x: { time: false }, y: { range: () => [0, Math.max(1e-9, s.bins * s.bin_hz)] } },
    axes: [{}, { label: "Hz", size: 50 }],
    hooks: { draw: [(u) => drawSpectrogram(u, s, channel)] },
  }, [[], []], el);
}

const visibility = new IntersectionObserver((entries) => {
  for (const e of entries) {
    const r = state.robots[e.target.dataset.robot];
    if (r) r.visible = e.isIntersecting;
  }
});

function makeRobot(frame) {
  const waiting = document.getElementById("waiting");
  if (waiting) waiting.remove();
  const node = document.getElementById("robot-template").content.firstElementChild.cloneNode(true);
  node.dataset.robot = frame.robot;
  node.querySelector(".name").textContent = frame.robot;
  document.getElementById("robots").appendChild(node);
  const panel = (name) => node.querySelector(`[data-panel="${name}"]`);
  const xs = Array.from({ length: frame.n }, (_, i) => `x${i}`);
  const ys = Array.from({ length: frame.m }, (_, j) => `y${j}`);
  const marks = [];
  const r = {
    marks, answers: [], inForce: {},
    node, n: frame.n, m: frame.m, frames: 0, step: null, t: null, det_A: null,
    model: { t: [], det_A: [], sigma_min: [], sigma_max: [], E: [], xi: [] },
    sensors: { t: [], x: xs.map(() => []) },
    motors: { t: [], y: ys.map(() => []) },
    path: { x: [], y: [] }, pathCount: 0, pathEvery: 1,
    seqTime: new Map(),
    spectra: { sensors: { t: [], power: xs.map(() => []), bin_hz: 0, bins: 0 },
               motors: { t: [], power: ys.map(() => []), bin_hz: 0, bins: 0 } },
    charts: {
      model: chart(panel("model"), ["|det A|", "sigma_min", "sigma_max"], { marks }),
      error: chart(panel("error"), ["E", "|xi|"], { marks }),
      sensors: chart(panel("sensors"), xs, { marks }),
      motors: chart(panel("motors"), ys, { marks }),
      path: pathChart(panel("path")),
    },
    dirty: true,
  };
  xs.forEach((name, i) => {
    r.charts[`spectrum_${name}`] = spectrogramChart(panel("sensor-spectra"), name, r.spectra.sensors, i);
  });
  ys.forEach((name, j) => {
    r.charts[`spectrum_${name}`] = spectrogramChart(panel("motor-spectra"), name, r.spectra.motors, j);
  });
  const form = node.querySelector(".param-form");
  form.hidden = !state.control;
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const name = form.elements.name.value, value = Number(form.elements.value.value);
    if (!state.socket || !Number.isFinite(value)) return;
    state.socket.send(JSON.stringify({ type: "set", robot: frame.robot, name, value }));
    form.querySelector(".form-status").textContent = `${name} = ${value} sent; waiting for the controller`;
    r.awaiting = name;
  });
  r.visible = true;
  visibility.observe(node);
  state.robots[frame.robot] = r;
  return r;
}

// Appends `values` to `list`, keeping at most MAX_POINTS.
function append(list, values) {
  for (const v of values) list.push(v);
  if (list.length > MAX_POINTS) list.splice(0, list.length - MAX_POINTS);
}

// Drops what lies more than WINDOW_S before the newest time of `series` (columns aligned to t).
function trim(series, columns) {
  const t = series.t;
  if (t.length === 0) return;
  const newest = t[t.length - 1];
  let k = 0;
  while (k < t.length && t[k] < newest - WINDOW_S) k++;
  if (k > 0) for (const c of columns) c.splice(0, k);
}

function onRobotFrame(f) {
  const r = state.robots[f.robot] || makeRobot(f);
  r.frames++;
  if (f.sensors.seq.length > 0 && f.sensors.stamp_last_ns > 0) {
    r.pendingStamps = [f.sensors.stamp_first_ns / 1e6, f.sensors.stamp_last_ns / 1e6];
  }
  f.sensors.seq.forEach((seq, i) => r.seqTime.set(seq, f.sensors.t[i]));
  while (r.seqTime.size > 4 * MAX_POINTS) r.seqTime.delete(r.seqTime.keys().next().value);
  append(r.sensors.t, f.sensors.t);
  f.sensors.x.forEach((col, i) => append(r.sensors.x[i], col));
  trim(r.sensors, [r.sensors.t, ...r.sensors.x]);
  const motorTimes = f.motors.seq.map((seq) => r.seqTime.get(seq));
  motorTimes.forEach((t, k) => {
    if (t === undefined) return;
    append(r.motors.t, [t]);
    f.motors.y.forEach((col, j) => append(r.motors.y[j], [col[k]]));
  });
  trim(r.motors, [r.motors.t, ...r.motors.y]);
  const m = f.model;
  append(r.model.t, m.t);
  append(r.model.det_A, m.det_A.map((v) => (v === null ? null : Math.abs(v))));
  // E is sent as -1 where it is undefined (L L^T singular): a gap, not a value.
  append(r.model.E, m.E.map((v) => (v === null || v < 0 ? null : v)));
  for (const key of ["sigma_min", "sigma_max", "xi"]) append(r.model[key], m[key]);
  trim(r.model, Object.values(r.model));
  if (m.step.length > 0) {
    const last = m.step.length - 1;
    r.step = m.step[last];
    r.t = m.t[last];
    r.det_A = m.det_A[last];
  }
  for (const kind of ["sensors", "motors"]) {
    const incoming = f.spectra[kind], s = r.spectra[kind];
    if (incoming.t.length === 0) continue;
    if (incoming.bins !== s.bins || incoming.bin_hz !== s.bin_hz) {  // a new sample rate
      s.t.length = 0;
      s.power.forEach((p) => { p.length = 0; });
      s.bins = incoming.bins;
      s.bin_hz = incoming.bin_hz;
    }
    append(s.t, incoming.t);
    incoming.power.forEach((cols, c) => append(s.power[c], cols));
    trim(s, [s.t, ...s.power]);
    s.dirty = true;
  }
  for (const a of f.params.answers) {
    r.answers.push(a);
    if (a.change) r.marks.push({ t: a.t, label: `${a.name} = ${a.value}` });
    if (r.awaiting === a.name && !a.listing) {
      r.node.querySelector(".form-status").textContent = `${a.name}: ${a.result} at step ${a.step}`;
      r.awaiting = null;
    }
  }
  if (r.answers.length > 50) r.answers.splice(0, r.answers.length - 50);
  if (r.marks.length > 100) r.marks.splice(0, r.marks.length - 100);
  r.inForce = f.params.in_force;
  // The whole path: past MAX_PATH_POINTS every other point is dropped (it keeps its shape).
  for (let k = 0; k < f.path.x.length; k++) {
    if (++r.pathCount % r.pathEvery !== 0) continue;
    r.path.x.push(f.path.x[k]);
    r.path.y.push(f.path.y[k]);
  }
  if (r.path.x.length > MAX_PATH_POINTS) {
    r.path.x = r.path.x.filter((_, i) => i % 2 === 0);
    r.path.y = r.path.y.filter((_, i) => i % 2 === 0);
    r.pathEvery *= 2;
  }
  if (f.matrices) r.matrices = f.matrices;
  r.learning = f.learning;
  if (f.health) r.health = f.health;
  r.dropped = f.dropped;
  r.dirty = true;
}

// Red for positive, blue for negative, white for 0; |v| = scale is full colour.
function colour(v, scale) {
  const a = Math.min(1, Math.abs(v) / scale);
  const fade = Math.round(255 * (1 - a));
  return v >= 0 ? `rgb(255,${fade},${fade})` : `rgb(${fade},${fade},255)`;
}

function drawMatrix(table, values, rows, cols) {
  const scale = Math.max(1e-9, ...values.filter(Number.isFinite).map(Math.abs));
  table.replaceChildren();
  for (let i = 0; i < rows; i++) {
    const tr = table.insertRow();
    for (let j = 0; j < cols; j++) {
      const td = tr.insertCell();
      const v = values[i * cols + j];
      td.textContent = Number.isFinite(v) ? v.toFixed(2) : "-";
      td.style.background = colour(v, scale);
      td.style.color = Math.abs(v) > 0.6 * scale ? "#fff" : "#222";
    }
  }
}

function drawHealth(table, health) {
  table.replaceChildren();
  const head = table.insertRow();
  for (const h of ["", "rate (Hz)", "deadline misses", "overruns", "wake-up p99 (us)", "rejected", "note"]) {
    const th = document.createElement("th");
    th.textContent = h;
    head.appendChild(th);
  }
  for (const [daemon, h] of Object.entries(health)) {
    const tr = table.insertRow();
    tr.dataset.daemon = daemon;
    const fixed = (v, digits) => (Number.isFinite(v) ? v.toFixed(digits) : "-");
    const cells = [daemon, fixed(h.rate_hz, 1), h.deadline_misses, h.overruns,
                   fixed(h.wakeup_p99_us, 0), h.rejected_frames, h.note];
    cells.forEach((v, k) => {
      const td = tr.insertCell();
      td.textContent = String(v);
      if (k === 6) td.className = "note";
    });
  }
}

function drawParams(r) {
  const table = r.node.querySelector("table.in-force");
  table.replaceChildren();
  for (const [name, value] of Object.entries(r.inForce)) {
    const tr = table.insertRow();
    tr.dataset.param = name;
    tr.insertCell().textContent = name;
    tr.insertCell().textContent = String(value);
  }
  const list = r.node.querySelector("ol.answers");
  list.replaceChildren();
  for (const a of r.answers.filter((x) => !x.listing || !x.applied).slice(-12)) {
    const li = document.createElement("li");
    li.dataset.applied = String(a.applied);
    li.textContent = `step ${a.step}: ${a.name} = ${a.value}: ${a.result}${a.reason ? " (" + a.reason + ")" : ""}`;
    list.appendChild(li);
  }
}

function draw() {
  // One robot per animation frame, the one longest undrawn, and only robots on screen: the page
  // stays responsive with many robots (the stream is read between frames).
  const now = performance.now();
  const due = Object.values(state.robots)
    .filter((x) => x.dirty && x.visible && now - (x.drawnAt || 0) >= REDRAW_MS)
    .sort((a, b) => (a.drawnAt || 0) - (b.drawnAt || 0));
  for (const r of due.slice(0, 1)) {
    try {
      drawRobot(r);
    } catch (e) {  // one robot's bad data must not stop the page
      state.errors.push(String(e));
    }
  }
  requestAnimationFrame(draw);
}

function drawRobot(r) {
  const began = performance.now();
  r.dirty = false;
  r.drawnAt = began;
  r.charts.model.setData([r.model.t, r.model.det_A, r.model.sigma_min, r.model.sigma_max]);
  r.charts.error.setData([r.model.t, r.model.E, r.model.xi]);
  r.charts.sensors.setData([r.sensors.t, ...r.sensors.x]);
  r.charts.motors.setData([r.motors.t, ...r.motors.y]);
  r.charts.path.setData([null, [r.path.x, r.path.y]]);
  for (const [kind, names] of [["sensors", "x"], ["motors", "y"]]) {
    const s = r.spectra[kind];
    if (!s.dirty) continue;  // new columns come once a hop: the cells are drawn only then
    s.dirty = false;
    s.power.forEach((_, c) => {
      r.charts[`spectrum_${names}${c}`].setData([s.t, s.t.map(() => null)]);
    });
  }
  const field = (name) => r.node.querySelector(`[data-field="${name}"]`);
  field("step").textContent = r.step === null ? "-" : String(r.step);
  field("t").textContent = r.t === null ? "-" : r.t.toFixed(2);
  field("det_A").textContent = fmt(r.det_A);
  field("det_A").dataset.step = r.step === null ? "" : String(r.step);
  const learning = !r.learning ? "-" : r.learning.frozen ? "frozen"
                 : r.learning.controller || r.learning.model ? "on" : "off";
  field("learning").textContent = !r.learning ? "-" : learning === "on"
    ? `learning on (C ${r.learning.controller ? "on" : "off"}, A ${r.learning.model ? "on" : "off"})`
    : `learning ${learning}`;
  field("learning").dataset.state = learning;
  if (r.matrices) {
    drawMatrix(r.node.querySelector('[data-matrix="A"]'), r.matrices.A, r.n, r.m);
    drawMatrix(r.node.querySelector('[data-matrix="C"]'), r.matrices.C, r.m, r.n);
  }
  if (r.health) drawHealth(r.node.querySelector("table.health"), r.health);
  drawParams(r);
  if (r.pendingStamps) {
    const now = Date.now();
    append(state.latency_ms.first, [now - r.pendingStamps[0]]);
    append(state.latency_ms.last, [now - r.pendingStamps[1]]);
    append(state.latency_ms.at_s, [performance.now() / 1000]);  // since the page's start
    r.pendingStamps = null;
  }
  // After uPlot's own redraws, which run as microtasks queued by setData.
  queueMicrotask(() => { state.busy_ms.draw += performance.now() - began; });
}

function connect(delay_ms) {
  const conn = document.getElementById("connection");
  // The page's own URL carries the token when the monitor asks for one (--http-token).
  const token = new URLSearchParams(location.search).get("token");
  const ws = new WebSocket(`ws://${location.host}/live${token ? "?token=" + encodeURIComponent(token) : ""}`);
  state.socket = ws;
  ws.onopen = () => { conn.textContent = "live"; conn.dataset.state = "open"; delay_ms = 500; };
  ws.onmessage = (event) => {
    const began = performance.now();
    const f = JSON.parse(event.data);
    state.frames++;
    if (f.type === "robot") onRobotFrame(f);
    if (f.type === "hello") {
      state.control = f.control;
      state.terrain = f.terrain && typeof f.terrain === "object" ? f.terrain : null;
      for (const r of Object.values(state.robots)) r.node.querySelector(".param-form").hidden = !f.control;
    }
    if (f.type === "refused") {  // a command of this page the monitor did not send on
      const r = typeof f.robot === "string" ? state.robots[f.robot] : undefined;
      const text = `refused: ${f.reason}`;
      state.refused.push(text);
      if (r) r.node.querySelector(".form-status").textContent = text;
      const n = document.getElementById("refused");
      n.hidden = false;
      n.textContent = text;
    }
    if (f.type === "client") {
      state.droppedForUs = f.dropped;
      const d = document.getElementById("dropped");
      d.hidden = false;
      d.textContent = `${f.dropped} frames dropped: this page fell behind the stream`;
    }
    state.busy_ms.read += performance.now() - began;
  };
  ws.onclose = () => {
    conn.textContent = "disconnected: retrying";
    conn.dataset.state = "closed";
    setTimeout(() => connect(Math.min(10000, delay_ms * 2)), delay_ms);
  };
}

window.addEventListener("error", (e) => state.errors.push(String(e.message)));
connect(500);
requestAnimationFrame(draw);
