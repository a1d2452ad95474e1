// The live page of `foresight detect --follow --serve HOST:PORT`: reads the run's records from
// /events (Server-Sent Events, one JSON record an event: the page's `settings` first, then the
// windows, lost/found and the summary, as the command's JSON Lines) and draws the arena, each
// robot's track, its last window's predicted 90 % ellipse and observed endpoint, and a strip of
// its scores against the threshold. Records only change the state; drawing happens once a
// display frame (requestAnimationFrame), whatever the rate of records. On each (re)connection
// the server sends the whole history again, so the state is rebuilt from nothing.
//
// The contract scripts and tests read (../shared/spec/cli.md): each robot's marker is an element
// with data-body="NAME", data-alarm ("true" once the robot has been flagged in the run, latched;
// "false" until then) and data-p-value (the p-value of its latest scored window; "" before its
// first; a skipped window has none).
"use strict";

/// Recent track: how many window ends each robot's line keeps.
const TRACK_POINTS = 60;
/// The 90 % quantile of the chi-square distribution with 2 degrees of freedom: the predicted
/// 90 % ellipse is {d : d' C^-1 d <= CHI2_90}.
const CHI2_90 = 4.605170185988091;

const state = {
  settings: null,
  summary: null,
  bodies: new Map(), // name -> robot state
  alarms: [], // {body, t0_s, t1_s, score}
  trackingEvents: [], // {body, event, last_frame_s, stream_s}
  connectedAt: 0,
};

/// What the browser test reads: counts, and the delay from each record's decided_at_s to its
/// arrival (records made after the page connected; before, they are history).
window.liveStats = { records: 0, windows: 0, delaysMs: [], firstRecordMs: null };

let dirty = true;
let layoutDirty = true;

function reset() {
  state.settings = null;
  state.summary = null;
  state.bodies.clear();
  state.alarms = [];
  state.trackingEvents = [];
  document.getElementById("markers").replaceChildren();
  document.getElementById("robots").replaceChildren();
  window.liveStats.records = 0;
  window.liveStats.windows = 0;
  dirty = layoutDirty = true;
}

function robot(name) {
  let r = state.bodies.get(name);
  if (r) return r;
  r = {
    name,
    track: [], // [x_m, y_m] window ends
    scores: [], // {t_s, score, fault}
    last: null, // the latest scored window
    pValue: null,
    alarm: false,
    lost: false,
  };
  state.bodies.set(name, r);
  layoutDirty = true;
  return r;
}

function pushTrack(r, p) {
  const last = r.track[r.track.length - 1];
  if (!last || last[0] !== p[0] || last[1] !== p[1]) r.track.push(p);
  if (r.track.length > TRACK_POINTS) r.track.splice(0, r.track.length - TRACK_POINTS);
}

function onRecord(rec) {
  window.liveStats.records += 1;
  if (typeof rec.decided_at_s === "number" && rec.decided_at_s * 1000 >= state.connectedAt) {
    window.liveStats.delaysMs.push(Date.now() - rec.decided_at_s * 1000);
  }
  switch (rec.event) {
    case "settings":
      state.settings = rec;
      for (const name of rec.bodies || []) robot(name);
      break;
    case "window": {
      window.liveStats.windows += 1;
      const r = robot(rec.body);
      if (!rec.skipped) {
        pushTrack(r, [rec.start[0], rec.start[1]]);
        pushTrack(r, rec.observed_m);
        r.last = rec;
        r.pValue = rec.p_value;
        r.scores.push({ t_s: rec.t1_s, score: rec.score, fault: rec.fault });
      }
      if (rec.fault) {
        r.alarm = true;
        state.alarms.push({ body: rec.body, t0_s: rec.t0_s, t1_s: rec.t1_s, score: rec.score });
      }
      break;
    }
    case "lost":
    case "found":
      robot(rec.body).lost = rec.event === "lost";
      state.trackingEvents.push(rec);
      break;
    case "summary":
      state.summary = rec;
      break;
    default:
      break; // a record this page does not know: ignored
  }
  dirty = true;
}

// ---- colours and numbers -------------------------------------------------------------------

/// A p-value's colour: red at p <= 1e-3, through yellow, to green at p >= 0.1 (log scale).
function pValueColour(p) {
  if (p === null || p === undefined) return "#9aa0a6";
  const t = Math.min(1, Math.max(0, (Math.log10(Math.max(p, 1e-12)) + 3) / 2));
  return `hsl(${Math.round(120 * t)}, 75%, 42%)`;
}

function fmt(v, digits = 3) {
  if (v === null || v === undefined) return "none";
  if (typeof v !== "number") return String(v);
  return Number(v.toPrecision(digits)).toString();
}

/// The half axes (m) and angle (rad) of the 90 % ellipse of the 2x2 covariance `c` (m^2).
function ellipse90(c) {
  const a = c[0][0], b = c[0][1], d = c[1][1];
  const mean = (a + d) / 2;
  const diff = Math.sqrt(((a - d) / 2) ** 2 + b * b);
  const l1 = Math.max(mean + diff, 0), l2 = Math.max(mean - diff, 0);
  const angle = 0.5 * Math.atan2(2 * b, a - d);
  return { rx: Math.sqrt(CHI2_90 * l1), ry: Math.sqrt(CHI2_90 * l2), angle };
}

// ---- layout (DOM: rebuilt when the set of robots changes) ------------------------------------

function layout() {
  const markers = document.getElementById("markers");
  const rows = document.getElementById("robots");
  for (const r of state.bodies.values()) {
    if (r.marker) continue;
    const m = document.createElement("div");
    m.className = "marker";
    m.dataset.body = r.name;
    m.dataset.alarm = "false";
    m.dataset.pValue = "";
    const label = document.createElement("span");
    label.textContent = r.name;
    m.appendChild(label);
    markers.appendChild(m);
    r.marker = m;

    const row = document.createElement("div");
    row.className = "robot-row";
    row.dataset.body = r.name;
    const name = document.createElement("div");
    name.className = "robot-name";
    const info = document.createElement("div");
    info.className = "robot-info";
    name.append(document.createElement("b"), info);
    name.firstChild.textContent = r.name;
    const strip = document.createElement("canvas");
    strip.className = "strip";
    const inset = document.createElement("canvas");
    inset.className = "inset";
    row.append(name, strip, inset);
    rows.appendChild(row);
    r.row = { info, strip, inset };
  }
  layoutDirty = false;
}

function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  return { ctx, w, h };
}

// ---- drawing (once a display frame, when something changed) ---------------------------------

/// The arena's scale: world (m, y up, origin at the centre) to the canvas' pixels.
function arenaView(w, h) {
  let radius = state.settings ? state.settings.arena_radius_m : 0;
  if (!(radius > 0)) {
    radius = 0.1; // no settings yet: fit the robots seen
    for (const r of state.bodies.values())
      for (const p of r.track) radius = Math.max(radius, Math.abs(p[0]), Math.abs(p[1]));
  }
  const scale = (Math.min(w, h) / 2 - 12) / radius;
  return { radius, scale, x: (xm) => w / 2 + xm * scale, y: (ym) => h / 2 - ym * scale };
}

function drawArena() {
  const { ctx, w, h } = fitCanvas(document.getElementById("arena-canvas"));
  const v = arenaView(w, h);
  ctx.fillStyle = "#fbfbf8";
  ctx.strokeStyle = "#555";
  ctx.lineWidth = 3;
  ctx.beginPath();
  ctx.arc(v.x(0), v.y(0), v.radius * v.scale, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  // A 10 cm scale bar.
  ctx.strokeStyle = "#333";
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(10, h - 10);
  ctx.lineTo(10 + 0.1 * v.scale, h - 10);
  ctx.stroke();
  ctx.fillStyle = "#333";
  ctx.font = "12px sans-serif";
  ctx.fillText("10 cm", 12, h - 14);

  for (const r of state.bodies.values()) {
    const colour = pValueColour(r.pValue);
    if (r.track.length > 1) {
      ctx.strokeStyle = colour;
      ctx.globalAlpha = 0.6;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      r.track.forEach((p, i) => (i ? ctx.lineTo(v.x(p[0]), v.y(p[1])) : ctx.moveTo(v.x(p[0]), v.y(p[1]))));
      ctx.stroke();
      ctx.globalAlpha = 1;
    }
    if (r.last) drawWindow(ctx, r.last, v.scale, v.x, v.y, colour, 1);
    placeMarker(r, v);
  }
}

/// A window's predicted 90 % ellipse about its predicted mean and its observed endpoint.
function drawWindow(ctx, win, scale, x, y, colour, minRadiusPx) {
  const e = ellipse90(win.predicted_cov_m2);
  const m = win.predicted_mean_m;
  ctx.strokeStyle = colour;
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  ctx.ellipse(x(m[0]), y(m[1]), Math.max(e.rx * scale, minRadiusPx),
              Math.max(e.ry * scale, minRadiusPx), -e.angle, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.fillStyle = "#111";
  ctx.beginPath();
  ctx.arc(x(win.observed_m[0]), y(win.observed_m[1]), 2, 0, 2 * Math.PI);
  ctx.fill();
}

function placeMarker(r, v) {
  const m = r.marker;
  if (!m) return;
  const p = r.track[r.track.length - 1];
  m.style.display = p ? "" : "none";
  if (p) {
    m.style.left = `${v.x(p[0])}px`;
    m.style.top = `${v.y(p[1])}px`;
  }
  m.style.background = pValueColour(r.pValue);
  m.dataset.alarm = r.alarm ? "true" : "false";
  m.dataset.pValue = r.pValue === null || r.pValue === undefined ? "" : String(r.pValue);
  m.classList.toggle("lost", r.lost);
  m.title = `${r.name}: p = ${fmt(r.pValue)}${r.alarm ? ", flagged" : ""}${r.lost ? ", lost" : ""}`;
}

function drawStrip(r) {
  const { ctx, w, h } = fitCanvas(r.row.strip);
  const s = state.settings;
  const threshold = s ? s.threshold : null;
  let tMax = s && s.period_s ? s.period_s : 1;
  let top = threshold ? threshold * 2 : 1;
  for (const p of r.scores) {
    tMax = Math.max(tMax, p.t_s);
    if (Number.isFinite(p.score)) top = Math.max(top, Math.min(p.score, (threshold || 1) * 10));
  }
  const x = (t) => 2 + (t / tMax) * (w - 4);
  const y = (v) => h - 2 - (Math.min(v, top) / top) * (h - 4);
  ctx.fillStyle = "#f4f4f0";
  ctx.fillRect(0, 0, w, h);
  if (threshold) {
    ctx.strokeStyle = "#c0392b";
    ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.moveTo(0, y(threshold));
    ctx.lineTo(w, y(threshold));
    ctx.stroke();
    ctx.setLineDash([]);
  }
  if (s && s.onset_s !== null && s.onset_s !== undefined) {
    ctx.strokeStyle = "#888";
    ctx.beginPath();
    ctx.moveTo(x(s.onset_s), 0);
    ctx.lineTo(x(s.onset_s), h);
    ctx.stroke();
  }
  ctx.strokeStyle = "#2c3e50";
  ctx.beginPath();
  r.scores.forEach((p, i) => (i ? ctx.lineTo(x(p.t_s), y(p.score)) : ctx.moveTo(x(p.t_s), y(p.score))));
  ctx.stroke();
  for (const p of r.scores) {
    ctx.fillStyle = p.fault ? "#c0392b" : "#2c3e50";
    ctx.beginPath();
    ctx.arc(x(p.t_s), y(p.score), p.fault ? 3 : 1.5, 0, 2 * Math.PI);
    ctx.fill();
  }
}

/// The last window enlarged: the ellipse and the observed endpoint fill the inset, with its
/// scale written.
function drawInset(r) {
  const { ctx, w, h } = fitCanvas(r.row.inset);
  ctx.fillStyle = "#f4f4f0";
  ctx.fillRect(0, 0, w, h);
  if (!r.last) return;
  const win = r.last;
  const e = ellipse90(win.predicted_cov_m2);
  const m = win.predicted_mean_m, o = win.observed_m;
  const reach = Math.max(e.rx, e.ry, Math.abs(o[0] - m[0]), Math.abs(o[1] - m[1]), 1e-6) * 1.2;
  const scale = (Math.min(w, h) / 2) / reach;
  drawWindow(ctx, win, scale, (xm) => w / 2 + (xm - m[0]) * scale,
             (ym) => h / 2 - (ym - m[1]) * scale, pValueColour(r.pValue), 0.5);
  ctx.fillStyle = "#333";
  ctx.font = "10px sans-serif";
  ctx.fillText(`±${fmt(reach * 1000, 2)} mm`, 3, h - 4);
}

function drawLists() {
  const alarms = document.getElementById("alarms");
  if (alarms.childElementCount !== state.alarms.length) {
    alarms.replaceChildren(...state.alarms.map((a) => {
      const li = document.createElement("li");
      li.textContent = `${a.body}: t = ${fmt(a.t0_s)} to ${fmt(a.t1_s)} s, score ${fmt(a.score)}`;
      return li;
    }));
  }
  const events = document.getElementById("tracking-events");
  if (events.childElementCount !== state.trackingEvents.length) {
    events.replaceChildren(...state.trackingEvents.map((e) => {
      const li = document.createElement("li");
      li.className = e.event;
      li.textContent = `${e.body} ${e.event === "lost" ? "lost" : "tracked again"} (last frame ` +
        `t = ${fmt(e.last_frame_s)} s, stream at ${fmt(e.stream_s)} s)`;
      return li;
    }));
  }
  const s = state.settings;
  const dl = document.getElementById("settings");
  if (s && !dl.dataset.filled) {
    const items = [
      ["tracking", s.tracking], ["bodies", (s.bodies || []).join(", ")],
      ["swarm", s.swarm ? `yes (neighbours ${s.neighbours})` : "no"],
      ["window", `${fmt(s.period_s)} s, ${s.samples} rollouts`],
      ["score", `${s.score_name} >= ${fmt(s.threshold, 4)}`],
      ["fidelity", s.fidelity_settings ? s.fidelity_settings.name : ""],
      ["controller", s.controller], ["seed", s.seed], ["onset", fmt(s.onset_s)],
      ["arena radius", `${fmt(s.arena_radius_m)} m`],
    ];
    dl.replaceChildren(...items.flatMap(([k, v]) => {
      const dt = document.createElement("dt");
      dt.textContent = k;
      const dd = document.createElement("dd");
      dd.textContent = v === undefined ? "" : String(v);
      return [dt, dd];
    }));
    dl.dataset.filled = "true";
  } else if (!s) {
    dl.replaceChildren();
    delete dl.dataset.filled;
  }
}

function draw() {
  if (dirty) {
    if (layoutDirty) layout();
    drawArena();
    for (const r of state.bodies.values()) {
      drawStrip(r);
      drawInset(r);
      const p = r.pValue === null ? "no window yet" : `p = ${fmt(r.pValue)}`;
      r.row.info.textContent = `${p}${r.alarm ? ", FLAGGED" : ""}${r.lost ? ", lost" : ""}`;
      r.row.info.classList.toggle("flagged", r.alarm);
    }
    drawLists();
    let latest = 0;
    for (const r of state.bodies.values()) if (r.last) latest = Math.max(latest, r.last.t1_s);
    document.getElementById("clock").textContent = state.bodies.size ? `run time ${fmt(latest, 4)} s` : "";
    dirty = false;
  }
  requestAnimationFrame(draw);
}

// ---- the stream ------------------------------------------------------------------------------

function setStatus(text, s) {
  const el = document.getElementById("status");
  el.textContent = text;
  el.dataset.state = s;
}

function connect() {
  const source = new EventSource("events");
  source.onopen = () => {
    reset(); // the server sends the whole history again
    state.connectedAt = Date.now();
    setStatus("live", "live");
  };
  source.onmessage = (m) => {
    if (window.liveStats.firstRecordMs === null) window.liveStats.firstRecordMs = performance.now();
    onRecord(JSON.parse(m.data));
    if (state.summary) {
      source.close(); // the run has ended: nothing more will come
      setStatus(`run ended (${state.summary.ended_by})`, "ended");
    }
  };
  source.onerror = () => {
    if (!state.summary) setStatus("disconnected: retrying", "retrying");
  };
}

window.addEventListener("resize", () => { dirty = true; });
connect();
requestAnimationFrame(draw);
