// Strider dashboard: polls the JSON API (docs/dashboard.md) and draws the
// progress curve (SVG) and the best gait (canvas). Plain JavaScript, no
// libraries. Text from the database is only ever set with textContent.
"use strict";

const REFRESH_MS = 2000;
const GAIT_REFRESH_MS = 10000;  // a new best is re-simulated at most this often
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

const state = {
  token: sessionStorage.getItem("strider-token") || "",
  overview: null,
  selected: null,         // {kind: "run", run} or {kind: "round", campaign, round}
  openCampaign: null,
  gait: null,             // the API's gait object
  gaitKey: "",            // what the loaded gait is of
  gaitFetchedMs: 0,
  gaitPending: false,
  gaitMessage: "",        // why there is no gait to draw
  playing: true,
  speedIndex: 3,
  clock_s: 0,
  lastFrameMs: 0,
};

const $ = (id) => document.getElementById(id);

// The address's fragment: token=... logs in once (and is removed from the
// address bar); run=N, or campaign=C&round=R, selects what to show.
(function readHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  const int = (k) => (/^\d+$/.test(params.get(k) || "") ? Number(params.get(k)) : null);
  if (int("campaign") !== null && int("round") !== null) {
    state.selected = { kind: "round", campaign: int("campaign"), round: int("round"), run: null };
    state.openCampaign = int("campaign");
  } else if (int("run") !== null) {
    state.selected = { kind: "run", run: int("run") };
  }
  // Not params.get: that would turn a base64 token's "+" into a space.
  const m = /(?:^#|&)token=([^&]*)/.exec(location.hash);
  if (!m) return;
  state.token = decodeURIComponent(m[1]);
  sessionStorage.setItem("strider-token", state.token);
  params.delete("token");
  const rest = params.toString();
  history.replaceState(null, "", location.pathname + location.search + (rest ? "#" + rest : ""));
})();

class Unauthorized extends Error {}

async function api(path) {
  const headers = state.token ? { Authorization: "Bearer " + state.token } : {};
  const r = await fetch("/api" + path, { headers, cache: "no-store" });
  if (r.status === 401) throw new Unauthorized();
  const body = await r.json();
  return { status: r.status, body };
}

function el(tag, attrs, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function svg(tag, attrs) {
  const e = document.createElementNS("http://www.w3.org/2000/svg", tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  return e;
}

function fmt(x, digits) {
  if (x === null || x === undefined || !isFinite(x)) return "–";
  const d = digits === undefined ? 3 : digits;
  return Math.abs(x) >= 1000 ? x.toFixed(0) : Number(x.toPrecision(d)).toString();
}

function badge(text) { return el("span", { class: "badge " + text }, text); }

function row(cells, classes) {
  const tr = el("tr", classes ? { class: classes } : {});
  for (const c of cells) {
    const td = el("td", c.cls ? { class: c.cls } : {});
    if (c.node) td.appendChild(c.node); else td.textContent = c.text;
    tr.appendChild(td);
  }
  return tr;
}

function showLogin(message) {
  $("main").hidden = true;
  $("logout").hidden = true;
  $("login").hidden = false;
  $("server-line").textContent = "locked";
  const err = $("login-error");
  err.hidden = !message;
  err.textContent = message || "";
}

$("login-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  state.token = $("token").value.trim();
  sessionStorage.setItem("strider-token", state.token);
  refresh(true);
});

$("logout").addEventListener("click", () => {
  state.token = "";
  sessionStorage.removeItem("strider-token");
  showLogin("");
});

// ---------------------------------------------------------------- tables

function renderRuns(runs) {
  const tbody = $("runs").tBodies[0];
  tbody.replaceChildren();
  $("runs-empty").hidden = runs.length > 0;
  for (const r of runs) {
    const selected = state.selected && state.selected.kind === "run" && state.selected.run === r.id;
    const gen = r.max_generations ? r.generation + "/" + r.max_generations : String(r.generation);
    const tr = row([
      { text: String(r.id) }, { text: r.name, cls: "name" }, { text: r.species }, { node: badge(r.state) },
      { text: gen, cls: "num" }, { text: String(r.evaluations), cls: "num" },
      { text: fmt(r.best_fitness, 4), cls: "num" }, { text: fmt(r.evaluations_per_s, 3), cls: "num" },
    ], "clickable" + (selected ? " selected" : ""));
    tr.dataset.run = r.id;
    tr.addEventListener("click", () => select({ kind: "run", run: r.id }));
    tbody.appendChild(tr);
  }
}

function renderCampaigns(campaigns) {
  const tbody = $("campaigns").tBodies[0];
  tbody.replaceChildren();
  $("campaigns-empty").hidden = campaigns.length > 0;
  for (const c of campaigns) {
    const tr = row([
      { text: String(c.id) }, { text: c.name }, { node: badge(c.state) }, { text: String(c.phase), cls: "num" },
      { text: String(c.rounds.length), cls: "num" },
      { text: c.top_speed_m_s === null ? "–" : fmt(c.top_speed_m_s, 3) + " m/s", cls: "num" },
      { text: c.outcome || "", cls: "wrap" },
    ], "clickable" + (state.openCampaign === c.id ? " selected" : ""));
    tr.addEventListener("click", () => { state.openCampaign = c.id; renderCampaigns(campaigns); });
    tbody.appendChild(tr);
  }
  const open = campaigns.find((c) => c.id === state.openCampaign);
  $("rounds").hidden = !open;
  if (!open) return;
  $("rounds-title").textContent = "Rounds of campaign " + open.id + " (" + open.name + ")";
  const rb = $("rounds").querySelector("tbody");
  rb.replaceChildren();
  for (const r of open.rounds) {
    const button = el("button", { type: "button" }, "gait");
    button.addEventListener("click", () => select({ kind: "round", campaign: open.id, round: r.round, run: r.run }));
    const selected = state.selected && state.selected.kind === "round" && state.selected.campaign === open.id &&
      state.selected.round === r.round;
    rb.appendChild(row([
      { text: String(r.round), cls: "num" }, { text: String(r.phase), cls: "num" },
      { text: r.run === null ? "imported" : String(r.run), cls: "num" }, { text: fmt(r.best_fitness, 4), cls: "num" },
      { text: r.best_speed_m_s === null ? "–" : fmt(r.best_speed_m_s, 3) + " m/s", cls: "num" },
      { text: (r.good_quality === null ? "–" : (r.good_quality ? "good" : "not good")) + (r.bridging ? " (bridging)" : "") },
      { node: button },
    ], selected ? "selected" : ""));
  }
}

function renderClients(c) {
  const tbody = $("clients").tBodies[0];
  tbody.replaceChildren();
  $("clients-empty").hidden = c.clients.length > 0;
  for (const k of c.clients)
    tbody.appendChild(row([
      { text: String(k.id) }, { text: k.name }, { text: k.peer, cls: "mono" },
      { text: String(k.connections), cls: "num" }, { text: String(k.results), cls: "num" },
      { text: fmt(k.evaluations_per_s, 3), cls: "num" },
    ]));
}

function renderServer(o) {
  const c = o.clients;
  const listen = o.server.listen ? "serving " + o.server.listen : "server";
  $("server-line").textContent = listen + " · pid " + o.server.pid + " · " + c.clients_connected + " client(s) · " +
    fmt(c.evaluations_per_s, 3) + " evaluations/s · updated " + new Date(o.now_ms).toLocaleTimeString();
}

// ---------------------------------------------------------------- chart

// `points`: [{generation, best_fitness, mean_fitness}]; a campaign's
// rounds come as such points too (x = round, no mean).
function renderChart(title, points, xLabel, emptyText) {
  const chart = $("chart");
  chart.replaceChildren();
  $("chart-title").textContent = title;
  $("legend-mean").hidden = !points.some((p) => p.mean_fitness !== null);
  const W = 640, H = 250, L = 56, R = 14, T = 12, B = 34;
  const usable = points.filter((p) => p.best_fitness !== null);
  if (usable.length === 0) {
    chart.appendChild(svg("text", { x: W / 2, y: H / 2, "text-anchor": "middle", class: "empty" })).textContent =
      emptyText;
    return;
  }
  const xs = usable.map((p) => p.generation);
  const ys = usable.flatMap((p) => [p.best_fitness, p.mean_fitness]).filter((v) => v !== null && isFinite(v));
  let x0 = Math.min(...xs), x1 = Math.max(...xs);
  if (x0 === x1) { x0 -= 1; x1 += 1; }
  let y0 = Math.min(...ys), y1 = Math.max(...ys);
  if (y0 === y1) { y0 -= 1; y1 += 1; }
  const pad = (y1 - y0) * 0.08;
  y0 -= pad; y1 += pad;
  const sx = (x) => L + (x - x0) / (x1 - x0) * (W - L - R);
  const sy = (y) => T + (y1 - y) / (y1 - y0) * (H - T - B);

  for (const t of ticks(y0, y1, 5)) {
    chart.appendChild(svg("line", { x1: L, x2: W - R, y1: sy(t), y2: sy(t), class: "gridline" }));
    chart.appendChild(svg("text", { x: L - 8, y: sy(t) + 4, "text-anchor": "end", class: "tick" })).textContent = fmt(t, 3);
  }
  for (const t of ticks(x0, x1, 6).filter((v) => Number.isInteger(v))) {
    chart.appendChild(svg("line", { x1: sx(t), x2: sx(t), y1: H - B, y2: H - B + 4, class: "axis" }));
    chart.appendChild(svg("text", { x: sx(t), y: H - B + 17, "text-anchor": "middle", class: "tick" })).textContent = String(t);
  }
  chart.appendChild(svg("line", { x1: L, x2: W - R, y1: H - B, y2: H - B, class: "axis" }));
  chart.appendChild(svg("line", { x1: L, x2: L, y1: T, y2: H - B, class: "axis" }));
  chart.appendChild(svg("text", { x: (L + W - R) / 2, y: H - 4, "text-anchor": "middle", class: "tick" })).textContent = xLabel;

  for (const [key, cls] of [["mean_fitness", "mean"], ["best_fitness", "best"]]) {
    const pts = usable.filter((p) => p[key] !== null).map((p) => [sx(p.generation), sy(p[key])]);
    chart.appendChild(svg("polyline", {
      id: "curve-" + cls, class: "curve " + cls, "data-points": pts.length,
      points: pts.map(([x, y]) => x.toFixed(1) + "," + y.toFixed(1)).join(" "),
    }));
    if (pts.length <= 60)
      for (const [x, y] of pts) chart.appendChild(svg("circle", { cx: x, cy: y, r: 3, class: "dot " + cls }));
  }
}

// Round numbers covering [lo, hi], about n of them.
function ticks(lo, hi, n) {
  const raw = (hi - lo) / n;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push(Number(t.toPrecision(12)));
  return out;
}

// ---------------------------------------------------------------- gait

function gaitPath(sel) {
  return sel.kind === "run" ? "/runs/" + sel.run + "/gait" : "/campaigns/" + sel.campaign + "/rounds/" + sel.round + "/gait";
}

async function loadGait(force) {
  const sel = state.selected;
  if (!sel || state.gaitPending) return;
  const key = JSON.stringify(sel);
  const now = Date.now();
  if (!force && key === state.gaitKey && now - state.gaitFetchedMs < GAIT_REFRESH_MS) return;
  state.gaitPending = true;
  try {
    const { status, body } = await api(gaitPath(sel));
    if (key !== JSON.stringify(state.selected)) return;  // selection changed meanwhile
    if (status === 202) {
      $("gait-info").textContent = "simulating the best genome…";
      setTimeout(() => loadGait(true), body.retry_after_ms || 500);
      return;
    }
    state.gaitFetchedMs = Date.now();
    if (status !== 200) {
      state.gait = null;
      state.gaitKey = key;
      $("gait-canvas").dataset.frames = 0;
      state.gaitMessage = body.error || "no gait";
      $("gait-info").textContent = "";
      $("gait-title").textContent = "Best gait";
      drawGait();
      return;
    }
    const sameGait = state.gait && key === state.gaitKey && state.gait.source.fitness === body.source.fitness;
    state.gaitMessage = "";
    state.gait = { source: body.source, ...body.gait };
    state.gaitKey = key;
    prepareGait(state.gait);
    if (!sameGait) state.clock_s = 0;
    const g = state.gait, s = g.source;
    $("gait-canvas").dataset.frames = g.frames.length;
    $("gait-title").textContent = "Best gait · " + g.model_name +
      (s.kind === "run" ? " · run " + s.run : " · campaign " + s.campaign + " round " + s.round);
    const which = s.status === "imported" ? "the round's best" : "generation " + s.generation + " #" + s.index;
    $("gait-info").textContent = which + " · " + fmt(g.distance_m, 4) +
      " m · " + fmt(g.speed_m_s, 3) + " m/s" + (g.fell ? " · falls at " + fmt(g.fall_time_s, 3) + " s" : " · stays up");
  } catch (e) {
    if (e instanceof Unauthorized) showLogin("the token was refused");
  } finally {
    state.gaitPending = false;
  }
}

// Column indices of each point and the figure's extent over all frames.
function prepareGait(g) {
  g.index = {};
  g.columns.forEach((c, i) => { g.index[c] = i + 1; });  // frames are [t, ...values]
  let top = 0.1;
  for (const f of g.frames)
    for (let i = 2; i < f.length; i += 2) top = Math.max(top, f[i]);
  g.top_m = top;
  g.point = (frame, name) => {
    const i = g.index[name + "_x"];
    return i === undefined ? null : [frame[i], frame[i + 1]];
  };
}

function frameAt(g, t) {
  const i = Math.min(g.frames.length - 1, Math.max(0, Math.round(t / g.frame_interval_s)));
  return g.frames[i];
}

function drawGait() {
  const canvas = $("gait-canvas");
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  const g = state.gait;
  if (!g || g.frames.length === 0) {
    ctx.fillStyle = "#6b7385";
    ctx.font = "14px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.fillText(!state.selected ? "select a run" : state.gaitMessage || "loading the best gait…", W / 2, H / 2);
    return;
  }
  const f = frameAt(g, state.clock_s);
  const com = g.point(f, "trunk_com") || [f[1], f[2]];
  const ground = H - 40;
  const scale = (ground - 24) / (g.top_m * 1.15);  // px per m
  const cx = W * 0.42;
  const X = (x) => cx + (x - com[0]) * scale;
  const Y = (y) => ground - y * scale;

  // Ground, with a mark every metre moving past (the camera follows the trunk).
  ctx.strokeStyle = "#9aa2b1";
  ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(0, ground); ctx.lineTo(W, ground); ctx.stroke();
  ctx.fillStyle = "#6b7385";
  ctx.font = "11px system-ui, sans-serif";
  ctx.textAlign = "center";
  const first = Math.floor(com[0] - cx / scale), last = Math.ceil(com[0] + (W - cx) / scale);
  for (let m = first; m <= last; ++m) {
    ctx.beginPath(); ctx.moveTo(X(m), ground); ctx.lineTo(X(m), ground + 6); ctx.stroke();
    ctx.fillText(m + " m", X(m), ground + 19);
  }
  // The trunk's path so far.
  ctx.strokeStyle = "rgba(35, 100, 210, 0.18)";
  ctx.lineWidth = 2;
  ctx.beginPath();
  const upto = Math.round(state.clock_s / g.frame_interval_s);
  for (let i = Math.max(0, upto - 150); i <= Math.min(upto, g.frames.length - 1); ++i) {
    const p = g.point(g.frames[i], "trunk_com");
    if (!p) break;
    if (i === Math.max(0, upto - 150)) ctx.moveTo(X(p[0]), Y(p[1])); else ctx.lineTo(X(p[0]), Y(p[1]));
  }
  ctx.stroke();

  // Far leg first, then trunk, then near leg.
  const side = (b) =>
    b[0].startsWith("trunk") ? "trunk" : b[1].includes("left") ? "left" : b[1].includes("right") ? "right" : "trunk";
  const order = { right: 0, trunk: 1, left: 2 };
  const colour = { left: "#2364d2", right: "#d2452f", trunk: "#1d2430" };
  const bones = [...g.bones].sort((a, b) => order[side(a)] - order[side(b)]);
  ctx.lineCap = "round";
  for (const b of bones) {
    const p = g.point(f, b[0]), q = g.point(f, b[1]);
    if (!p || !q) continue;
    const s = side(b);
    ctx.strokeStyle = colour[s];
    ctx.lineWidth = s === "trunk" ? 9 : 5;
    ctx.beginPath(); ctx.moveTo(X(p[0]), Y(p[1])); ctx.lineTo(X(q[0]), Y(q[1])); ctx.stroke();
  }
  ctx.fillStyle = "#ffffff";
  ctx.strokeStyle = "#1d2430";
  ctx.lineWidth = 1.5;
  for (const c of g.columns) {
    if (!c.endsWith("_x") || c.startsWith("trunk_")) continue;
    const p = g.point(f, c.slice(0, -2));
    ctx.beginPath(); ctx.arc(X(p[0]), Y(p[1]), 3.5, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  }
  ctx.fillStyle = "#1d2430";
  ctx.beginPath(); ctx.arc(X(com[0]), Y(com[1]), 4.5, 0, 2 * Math.PI); ctx.fill();
  $("gait-time").textContent = "t = " + f[0].toFixed(2) + " s / " + g.frames[g.frames.length - 1][0].toFixed(2) +
    " s · " + speedText() + (state.playing ? "" : " · paused");
}

function speedText() { return SPEEDS[state.speedIndex] + "×"; }

function animate(nowMs) {
  const g = state.gait;
  if (g && g.frames.length > 0 && state.playing && state.lastFrameMs) {
    const end = g.frames[g.frames.length - 1][0];
    state.clock_s += (nowMs - state.lastFrameMs) / 1000 * SPEEDS[state.speedIndex];
    if (state.clock_s > end) state.clock_s = 0;  // loop
  }
  state.lastFrameMs = nowMs;
  drawGait();
  requestAnimationFrame(animate);
}

$("play").addEventListener("click", () => {
  state.playing = !state.playing;
  $("play").textContent = state.playing ? "pause" : "play";
});
function setSpeed(i) {
  state.speedIndex = Math.max(0, Math.min(SPEEDS.length - 1, i));
  $("speed").textContent = speedText();
}
$("slower").addEventListener("click", () => setSpeed(state.speedIndex - 1));
$("faster").addEventListener("click", () => setSpeed(state.speedIndex + 1));

// ---------------------------------------------------------------- refresh

function select(sel) {
  state.selected = sel;
  state.gait = null;
  state.gaitMessage = "";
  $("gait-canvas").dataset.frames = 0;
  $("gait-info").textContent = "";
  if (state.overview) render(state.overview);
  refreshCurve();
  loadGait(true);
}

function selectedRun(o) {
  const s = state.selected;
  return s && s.kind === "run" ? o.runs.find((r) => r.id === s.run) || null : null;
}

async function refreshCurve() {
  const o = state.overview;
  const s = state.selected;
  if (o && s && s.kind === "round") {
    // A round: the campaign's best of each round so far.
    const c = o.campaigns.find((k) => k.id === s.campaign);
    const points = c ? c.rounds.map((r) => ({ generation: r.round, best_fitness: r.best_fitness, mean_fitness: null })) : [];
    renderChart(c ? "Campaign " + c.id + " (" + c.name + "): best of each round" : "Progress", points, "round",
      "no round has finished yet");
    $("chart-note").textContent = "Fitness (m) of each round's best; a fall scores below its distance.";
    return;
  }
  $("chart-note").textContent = "Fitness (m) per completed generation.";
  const run = o ? selectedRun(o) : null;
  if (!run) { renderChart("Progress", [], "generation", "select a run"); return; }
  try {
    const { status, body } = await api("/runs/" + run.id + "/generations");
    renderChart("Progress of run " + run.id + " (" + run.name + ")", status === 200 ? body.generations : [],
      "generation", "no completed generation yet");
  } catch (e) {
    if (e instanceof Unauthorized) showLogin("the token was refused");
  }
}

function render(o) {
  renderServer(o);
  renderRuns(o.runs);
  renderCampaigns(o.campaigns);
  renderClients(o.clients);
}

async function refresh(fromLogin) {
  try {
    const { status, body } = await api("/overview");
    if (status !== 200) throw new Error(body.error || "HTTP " + status);
    state.overview = body;
    $("login").hidden = true;
    $("main").hidden = false;
    $("logout").hidden = !state.token;
    if (!state.selected && body.runs.length > 0) {
      // The first running run with a body, else the newest with a body, else the newest.
      const running = body.runs.find((r) => r.state === "running" && r.has_body);
      const withBody = body.runs.filter((r) => r.has_body);
      const pick = running || withBody[withBody.length - 1] || body.runs[body.runs.length - 1];
      state.selected = { kind: "run", run: pick.id };
    }
    render(body);
    await refreshCurve();
    await loadGait(false);
  } catch (e) {
    if (e instanceof Unauthorized) showLogin(fromLogin || state.token ? "the token was refused" : "");
    else $("server-line").textContent = "cannot reach the server: " + e.message;
  }
}

refresh(false);
setInterval(() => refresh(false), REFRESH_MS);
requestAnimationFrame(animate);
