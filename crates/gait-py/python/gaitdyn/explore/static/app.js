// gaitdyn explorer: plain JavaScript + SVG, no build step, no network access beyond this server.
"use strict";

(function () {
  const SVGNS = "http://www.w3.org/2000/svg";
  const JOINT_LABEL = {
    right_ankle: "R ankle", right_knee: "R knee", right_hip: "R hip",
    left_hip: "L hip", left_knee: "L knee", left_ankle: "L ankle",
  };
  const JOINT_COLORS = ["#1f5fbf", "#3f8fe0", "#7db8f0", "#f0a060", "#e07020", "#b04a00"];
  const GRF_LABELS = ["right Fx", "right Fy", "left Fx", "left Fy"];
  const GRF_COLORS = ["#7db8f0", "#1f5fbf", "#f0a060", "#b04a00"];
  const PHASE_COLORS = { 1: "#cfe3c8", 2: "#f5e3b0", 3: "#c9d9ef", 4: "#efcfe0" };
  const EVENT_COLORS = { LTO: "#2a7a2a", RFF: "#1f5fbf", RHO: "#8a3ab9", LHS: "#b04a00", FALL: "#c0132b" };
  const DEBOUNCE_MS = 120;

  const S = {
    meta: null,
    def: null,        // default payload
    cur: null,        // current payload
    time: 0,
    playing: false,
    lastTick: 0,
    seq: 0,
    abort: null,
    timer: null,
    fieldMap: {},     // API error path → control id
    view: null,       // stick-figure world box
  };

  const $ = (id) => document.getElementById(id);
  function el(tag, attrs, parent) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "text") e.textContent = v; else e.setAttribute(k, v);
    }
    if (parent) parent.appendChild(e);
    return e;
  }
  function sv(tag, attrs, parent) {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "text") e.textContent = v; else e.setAttribute(k, v);
    }
    if (parent) parent.appendChild(e);
    return e;
  }
  const fmt = (v, d = 3) => (v === null || v === undefined || !isFinite(v) ? "–" : Number(v).toFixed(d));

  // ------------------------------------------------------------------ controls
  function sliderNumber(parent, id, opts) {
    // A slider (id) + number field (id + "-num") kept in sync; `onchange` fires on either.
    const wrap = el("span", { class: "sn" }, parent);
    if (opts.label) el("span", { class: "sn-label", text: opts.label }, wrap);
    const r = el("input", {
      type: "range", id, min: opts.min, max: opts.max, step: opts.step, value: opts.value,
      "aria-label": opts.aria || id,
    }, wrap);
    const n = el("input", {
      type: "number", id: id + "-num", min: opts.nmin ?? opts.min, max: opts.nmax ?? opts.max,
      step: opts.step, value: opts.value, "aria-label": (opts.aria || id) + " value",
    }, wrap);
    if (opts.unit) el("span", { class: "unit", text: opts.unit }, wrap);
    el("span", { class: "err", id: "err-" + id }, wrap);
    r.addEventListener("input", () => { n.value = r.value; changed(); });
    r.addEventListener("change", () => { n.value = r.value; changed(); });
    n.addEventListener("input", () => {
      const v = parseFloat(n.value);
      if (isFinite(v)) r.value = Math.max(opts.min, Math.min(opts.max, v));
      changed();
    });
    return { r, n };
  }
  function setSN(id, v) {
    const r = $(id), n = $(id + "-num");
    if (!r) return;
    r.value = v; n.value = v;
  }
  function readNum(id) {
    const n = $(id + "-num") || $(id);
    const raw = n.value.trim();
    if (raw === "") return 0;
    const v = Number(raw);
    return isFinite(v) ? v : raw;   // the server names a bad value
  }

  function buildControls(meta) {
    // moment grid: rows = joints, columns = phases
    const g = $("grid");
    g.innerHTML = "";
    el("div", { class: "gh" }, g);
    for (const ph of meta.phases) el("div", { class: "gh", text: `P${ph.number} ${ph.name}` }, g);
    meta.joints.forEach((j) => {
      el("div", { class: "gj", text: JOINT_LABEL[j] || j }, g);
      for (const ph of meta.phases) {
        const c = el("div", { class: "cell", id: `cell-${j}-${ph.number}` }, g);
        sliderNumber(c, `scale-${j}-${ph.number}`, {
          min: -100, max: 100, step: 1, value: 0, nmin: -meta.bounds.scale, nmax: meta.bounds.scale,
          label: "%", aria: `${j} phase ${ph.number} scale`,
        });
        sliderNumber(c, `offset-${j}-${ph.number}`, {
          min: -50, max: 50, step: 0.5, value: 0, nmin: -meta.bounds.offset, nmax: meta.bounds.offset,
          label: "Nm", aria: `${j} phase ${ph.number} offset`,
        });
      }
    });

    const ini = $("initial");
    ini.innerHTML = "";
    for (let i = 0; i < 7; i++) {
      const row = el("div", { class: "row" }, ini);
      el("span", { class: "lbl", text: `Δθ${i + 1} (θ${i + 1}₀ = ${fmt(meta.theta0_deg[i], 1)}°)` }, row);
      sliderNumber(row, `dtheta-${i + 1}`, {
        min: -10, max: 10, step: 0.1, value: 0, nmin: -meta.bounds.dtheta, nmax: meta.bounds.dtheta,
        unit: "°", aria: `delta theta ${i + 1}`,
      });
    }
    const row = el("div", { class: "row" }, ini);
    el("span", { class: "lbl", text: "θ̇ scale" }, row);
    sliderNumber(row, "omega_scale", {
      min: -50, max: 50, step: 1, value: 0, nmin: -meta.bounds.omega_scale, nmax: meta.bounds.omega_scale,
      unit: "%", aria: "initial angular velocity scale",
    });
    el("div", { class: "small muted", id: "projection-note" }, ini);

    const pr = $("params");
    pr.innerHTML = "";
    for (const p of meta.params) {
      const row = el("div", { class: "row" }, pr);
      el("span", { class: "lbl", text: p.label }, row);
      sliderNumber(row, `param-${p.symbol}`, {
        min: p.min, max: p.max, step: p.step, value: p.default, nmin: 0, nmax: 1e4, aria: p.symbol,
      });
    }

    const ig = $("integrator");
    ig.innerHTML = "";
    const d = meta.integrator;
    const sel = (name, options, value) => {
      const row = el("div", { class: "row" }, ig);
      el("label", { class: "lbl", for: `int-${name}`, text: name }, row);
      const s = el("select", { id: `int-${name}` }, row);
      for (const o of options) el("option", { value: o, text: o }, s);
      s.value = value;
      s.addEventListener("change", changed);
      el("span", { class: "err", id: `err-int-${name}` }, row);
    };
    const num = (name, value, hint) => {
      const row = el("div", { class: "row" }, ig);
      el("label", { class: "lbl", for: `int-${name}`, text: name }, row);
      const n = el("input", { type: "number", id: `int-${name}`, value, step: "any" }, row);
      n.addEventListener("input", changed);
      el("span", { class: "unit", text: hint }, row);
      el("span", { class: "err", id: `err-int-${name}` }, row);
    };
    sel("integrator", meta.integrators, d.integrator);
    num("rtol", d.rtol, "adaptive");
    num("atol", d.atol, "adaptive");
    num("h", d.h, "s, fixed step");
    num("t_max", d.t_max, "s");
    sel("impact", meta.impacts, d.impact);
  }

  function controlsToRequest() {
    const m = S.meta;
    const req = { perturbations: [], initial: { dtheta: [], omega_scale: 0 }, params: {}, integrator: {} };
    const map = {};
    for (const j of m.joints) {
      for (const ph of m.phases) {
        const s = readNum(`scale-${j}-${ph.number}`), o = readNum(`offset-${j}-${ph.number}`);
        if (s === 0 && o === 0) continue;
        const i = req.perturbations.length;
        req.perturbations.push({ joint: j, phase: ph.number, scale: s, offset: o });
        map[`perturbations[${i}].scale`] = `scale-${j}-${ph.number}`;
        map[`perturbations[${i}].offset`] = `offset-${j}-${ph.number}`;
        map[`perturbations[${i}]`] = `scale-${j}-${ph.number}`;
      }
    }
    for (let i = 0; i < 7; i++) {
      req.initial.dtheta.push(readNum(`dtheta-${i + 1}`));
      map[`initial.dtheta[${i}]`] = `dtheta-${i + 1}`;
    }
    req.initial.omega_scale = readNum("omega_scale");
    map["initial.omega_scale"] = "omega_scale";
    map["initial"] = "omega_scale";
    for (const p of m.params) {
      const v = readNum(`param-${p.symbol}`);
      if (v !== p.default) req.params[p.symbol] = v;
      map[`params.${p.symbol}`] = `param-${p.symbol}`;
    }
    for (const k of ["integrator", "impact"]) {
      req.integrator[k] = $(`int-${k}`).value;
      map[`integrator.${k}`] = `int-${k}`;
    }
    for (const k of ["rtol", "atol", "h", "t_max"]) {
      const raw = $(`int-${k}`).value.trim();
      const v = Number(raw);
      req.integrator[k] = raw === "" ? m.integrator[k] : (isFinite(v) ? v : raw);
      map[`integrator.${k}`] = `int-${k}`;
    }
    map["integrator"] = "int-integrator";
    S.fieldMap = map;
    return req;
  }

  function requestToControls(r) {
    // r: the server's normalized `request` (perturbation dicts merged per joint and phase)
    const m = S.meta;
    for (const j of m.joints) for (const ph of m.phases) {
      setSN(`scale-${j}-${ph.number}`, 0);
      setSN(`offset-${j}-${ph.number}`, 0);
    }
    for (const p of r.perturbations) {
      setSN(`scale-${p.joint}-${p.phase}`, p.scale);
      setSN(`offset-${p.joint}-${p.phase}`, p.offset);
    }
    for (let i = 0; i < 7; i++) setSN(`dtheta-${i + 1}`, r.initial.dtheta[i]);
    setSN("omega_scale", r.initial.omega_scale);
    for (const p of m.params) setSN(`param-${p.symbol}`, p.symbol in r.params ? r.params[p.symbol] : p.default);
    for (const [k, v] of Object.entries(r.integrator)) {
      const e = $(`int-${k}`);
      if (e) e.value = v;
    }
    markCells();
  }

  function markCells() {
    for (const c of document.querySelectorAll(".cell")) {
      const [s, o] = c.querySelectorAll("input[type=number]");
      c.classList.toggle("active", Number(s.value) !== 0 || Number(o.value) !== 0);
    }
  }

  // ------------------------------------------------------------------ errors
  function clearErrors() {
    for (const e of document.querySelectorAll(".err")) e.textContent = "";
    for (const e of document.querySelectorAll(".invalid")) e.classList.remove("invalid");
    const g = $("global-errors");
    g.hidden = true; g.textContent = "";
  }
  function showErrors(errors) {
    clearErrors();
    const rest = [];
    for (const [field, msg] of Object.entries(errors)) {
      const id = S.fieldMap[field];
      const spot = id && $("err-" + id);
      if (spot) {
        spot.textContent = msg;
        spot.title = msg;
        const input = $(id + "-num") || $(id);
        if (input) input.classList.add("invalid");
        const cell = input && input.closest(".cell");
        if (cell) cell.classList.add("invalid");
      } else rest.push(`${field}: ${msg}`);
    }
    if (rest.length) {
      const g = $("global-errors");
      g.hidden = false;
      g.textContent = rest.join(" · ");
    }
  }

  // ------------------------------------------------------------------ simulation requests
  function changed() {
    markCells();
    clearTimeout(S.timer);
    S.timer = setTimeout(simulate, DEBOUNCE_MS);
    document.body.dataset.state = "pending";
  }

  async function fetchJSON(url, opts) {
    const resp = await fetch(url, opts);
    let body = null;
    try { body = await resp.json(); } catch (e) { body = { errors: { server: `HTTP ${resp.status}` } }; }
    return { ok: resp.ok, status: resp.status, body };
  }

  async function simulate() {
    const req = controlsToRequest();
    const seq = ++S.seq;
    if (S.abort) S.abort.abort();
    S.abort = new AbortController();
    setBusy(true);
    try {
      const { ok, body } = await fetchJSON("/api/simulate", {
        method: "POST", headers: { "Content-Type": "application/json" },
        body: JSON.stringify(req), signal: S.abort.signal,
      });
      if (seq !== S.seq) return;
      if (!ok) { showErrors(body.errors || { server: "error" }); setBusy(false, "error"); return; }
      clearErrors();
      setCurrent(body);
      setBusy(false, "ready");
    } catch (e) {
      if (e.name === "AbortError") return;
      if (seq === S.seq) { showErrors({ server: String(e) }); setBusy(false, "error"); }
    }
  }

  function setBusy(b, state) {
    $("busy").hidden = !b;
    if (state) document.body.dataset.state = state;
    else if (b) document.body.dataset.state = "busy";
  }

  function setCurrent(p) {
    const tFrac = S.cur && S.cur.summary.t_end ? S.time / S.cur.summary.t_end : 0;
    S.cur = p;
    document.body.dataset.seq = String(S.seq);
    const q = p.request.query;
    history.replaceState(null, "", q ? "?" + q : location.pathname);
    $("dl-csv").href = "/api/csv" + (q ? "?" + q : "");
    $("dl-scenario").href = "/api/scenario" + (q ? "?" + q : "");
    $("elapsed").textContent = `server ${fmt(p.elapsed_ms, 1)} ms`;
    const pj = p.initial.projection_deg;
    $("projection-note").textContent = pj ? `projected onto double support: max |Δθ| = ${fmt(pj, 3)}°` : "";
    computeView();
    renderSummary();
    renderTimeline();
    renderPlots();
    const tEnd = p.summary.t_end || 0;
    S.time = Math.min(tEnd, tFrac * tEnd);
    if (!S.playing) S.time = tEnd;   // show where the step ends
    drawAt(S.time);
  }

  // ------------------------------------------------------------------ summary & events
  function keyTimes(p) {
    const s = p.summary;
    return {
      status: s.status, step_time: s.step_time, step_length: s.step_length,
      lto: s.t_LTO, rff: s.t_RFF, rho: s.t_RHO, lhs: s.t_LHS, fall: s.t_FALL,
      peak_grf: s.peak_vertical_grf,
    };
  }
  function renderSummary() {
    const c = keyTimes(S.cur), d = keyTimes(S.def);
    const units = { step_time: [" s", 4], step_length: [" m", 4], lto: [" s", 4], rff: [" s", 4],
      rho: [" s", 4], lhs: [" s", 4], fall: [" s", 4], peak_grf: [" N", 1] };
    const st = $("sum-status");
    st.textContent = c.status;
    st.className = "status-" + c.status;
    $("def-status").textContent = d.status;
    for (const [k, [u, dig]] of Object.entries(units)) {
      const e = $("sum-" + k);
      e.textContent = c[k] === null || c[k] === undefined ? "–" : fmt(c[k], dig) + u;
      e.dataset.value = c[k] === null || c[k] === undefined ? "" : String(c[k]);
      const de = $("def-" + k);
      de.textContent = d[k] === null || d[k] === undefined ? "–" : fmt(d[k], dig) + u;
      de.dataset.value = d[k] === null || d[k] === undefined ? "" : String(d[k]);
      const dd = $("d-" + k);
      if (dd) {
        const ok = c[k] !== null && d[k] !== null && c[k] !== undefined && d[k] !== undefined;
        const delta = ok ? c[k] - d[k] : null;
        dd.textContent = ok ? (delta >= 0 ? "+" : "") + fmt(delta, dig) : "";
        dd.className = "cmp mono " + (ok && Math.abs(delta) > 1e-9 ? (delta < 0 ? "neg" : "pos") : "");
      }
    }
    const reason = S.cur.summary.reason;
    $("status-reason").textContent = reason ? `reason: ${reason}` : "";
    const ol = $("event-list");
    ol.innerHTML = "";
    const diag = {};
    for (const e of S.cur.events) {
      const key = KEY(e.name);
      if (key) el("li", { class: "key", text: `${e.name} ${fmt(e.t, 4)} s${e.percent !== null ? ` · ${fmt(e.percent, 1)} %` : ""}` }, ol);
      else (diag[e.name] = diag[e.name] || []).push(e.t);
    }
    for (const [name, ts] of Object.entries(diag)) {
      const li = el("li", { class: "diag", text: `${name.toLowerCase().replace(/_/g, " ")} ×${ts.length} (first ${fmt(ts[0], 4)} s)` }, ol);
      li.title = ts.map((t) => fmt(t, 4)).join(", ");
    }
  }
  function KEY(name) {
    if (["LTO", "RFF", "RHO", "LHS"].includes(name)) return name;
    if (name.startsWith("FALL")) return "FALL";
    return null;
  }

  // ------------------------------------------------------------------ timeline
  function tSpan() {
    const a = (S.cur && S.cur.summary.t_end) || 0, b = (S.def && S.def.summary.t_end) || 0;
    return Math.max(a, compareOn() ? b : 0, 1e-3);
  }
  function compareOn() { return $("compare").checked && S.def; }

  function renderTimeline() {
    const svg = $("timeline");
    svg.innerHTML = "";
    const W = 640, L = 40, R = 10, span = tSpan();
    const X = (t) => L + (W - L - R) * (t / span);
    const band = (p, y, h, label) => {
      const f = p.frames;
      sv("text", { x: 2, y: y + h - 3, class: "tl-lbl", text: label }, svg);
      let i0 = 0;
      for (let i = 1; i <= f.t.length; i++) {
        if (i === f.t.length || f.phase[i] !== f.phase[i0]) {
          const t0 = f.t[i0], t1 = i === f.t.length ? f.t[i - 1] : f.t[i];
          const r = sv("rect", { x: X(t0), y, width: Math.max(0.5, X(t1) - X(t0)), height: h, fill: PHASE_COLORS[f.phase[i0]] || "#ddd" }, svg);
          sv("title", { text: `phase ${f.phase[i0]}: ${fmt(t0, 4)}–${fmt(t1, 4)} s` }, r);
          if (X(t1) - X(t0) > 18) sv("text", { x: (X(t0) + X(t1)) / 2, y: y + h - 4, class: "tl-phase", text: "P" + f.phase[i0] }, svg);
          i0 = i;
        }
      }
    };
    band(S.cur, 22, 18, "this");
    if (compareOn()) band(S.def, 44, 10, "default");
    // events
    const evs = S.cur.events.filter((e) => KEY(e.name));
    let lastX = -1e9, level = 0;
    for (const e of evs) {
      const k = KEY(e.name), x = X(e.t);
      level = x - lastX < 26 ? level + 1 : 0;
      lastX = x;
      sv("line", { x1: x, x2: x, y1: 14, y2: 40, stroke: EVENT_COLORS[k], "stroke-width": 2 }, svg);
      const nearEnd = x > W - R - 30;
      sv("text", { x: nearEnd ? x - 2 : x + 2, y: 11, class: "tl-ev" + (nearEnd ? " end" : ""), fill: EVENT_COLORS[k], text: e.name, dx: (nearEnd ? -1 : 1) * level * 26 }, svg);
    }
    if (compareOn()) {
      for (const e of S.def.events.filter((e) => KEY(e.name))) {
        const x = X(e.t);
        sv("line", { x1: x, x2: x, y1: 44, y2: 58, stroke: EVENT_COLORS[KEY(e.name)], "stroke-width": 1.5, "stroke-dasharray": "2 2" }, svg);
      }
    }
    // axis
    const ay = 66;
    sv("line", { x1: L, x2: W - R, y1: ay, y2: ay, class: "axis" }, svg);
    const step = niceStep(span / 6);
    for (let t = 0; t <= span + 1e-12; t += step) {
      sv("line", { x1: X(t), x2: X(t), y1: ay, y2: ay + 3, class: "axis" }, svg);
      sv("text", { x: X(t), y: ay + 11, class: "tick mid", text: t.toFixed(step < 0.01 ? 3 : 2) }, svg);
    }
    sv("text", { x: W - R, y: ay - 3, class: "tick end", text: "t (s)" }, svg);
    S.tlCursor = sv("line", { x1: L, x2: L, y1: 12, y2: ay, class: "cursor" }, svg);
    S.tlX = X;
    svg.onclick = (ev) => {
      const pt = svgPoint(svg, ev);
      seek(Math.max(0, Math.min(span, ((pt.x - L) / (W - L - R)) * span)));
    };
  }
  function svgPoint(svg, ev) {
    const r = svg.getBoundingClientRect(), vb = svg.viewBox.baseVal;
    return { x: vb.x + ((ev.clientX - r.left) / r.width) * vb.width, y: vb.y + ((ev.clientY - r.top) / r.height) * vb.height };
  }
  function niceStep(x) {
    const p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }

  // ------------------------------------------------------------------ plots
  function renderPlots() {
    const c = S.cur.curves, d = compareOn() ? S.def.curves : null;
    S.plotCursors = [];
    plot($("plot-angles"), c.t, c.joint_angles, d && d.t, d && d.joint_angles, S.meta.joints.map((j) => JOINT_LABEL[j]), JOINT_COLORS, 180);
    plot($("plot-moments"), c.t, c.moments, d && d.t, d && d.moments, S.meta.joints.map((j) => JOINT_LABEL[j]), JOINT_COLORS);
    plot($("plot-grf"), c.t, c.grf, d && d.t, d && d.grf, GRF_LABELS, GRF_COLORS);
  }

  function plot(svg, t, Y, tg, Yg, labels, colors, wrapJump) {
    svg.innerHTML = "";
    const W = 420, H = 190, L = 44, R = 8, T = 8, B = 34;
    const span = tSpan();
    let lo = Infinity, hi = -Infinity;
    const scan = (rows) => { for (const row of rows || []) for (const v of row) if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } };
    scan(Y); if (Yg) scan(Yg);
    if (!isFinite(lo)) { lo = -1; hi = 1; }
    const lim = 5e4;   // a divergence would flatten every curve
    lo = Math.max(lo, -lim); hi = Math.min(hi, lim);
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    const pad = (hi - lo) * 0.05; lo -= pad; hi += pad;
    const X = (x) => L + (W - L - R) * (x / span);
    const Yp = (y) => T + (H - T - B) * (1 - (Math.max(lo, Math.min(hi, y)) - lo) / (hi - lo));
    // grid & axes
    const ys = niceStep((hi - lo) / 4);
    for (let v = Math.ceil(lo / ys) * ys; v <= hi; v += ys) {
      sv("line", { x1: L, x2: W - R, y1: Yp(v), y2: Yp(v), class: Math.abs(v) < ys * 1e-6 ? "zero" : "gridline" }, svg);
      sv("text", { x: L - 3, y: Yp(v) + 3, class: "tick end", text: Math.abs(v) < ys * 1e-6 ? "0" : +v.toPrecision(3) }, svg);
    }
    const xs = niceStep(span / 5);
    for (let x = 0; x <= span + 1e-12; x += xs) {
      sv("line", { x1: X(x), x2: X(x), y1: H - B, y2: H - B + 3, class: "axis" }, svg);
      sv("text", { x: X(x), y: H - B + 12, class: "tick mid", text: x.toFixed(xs < 0.01 ? 3 : 2) }, svg);
    }
    sv("rect", { x: L, y: T, width: W - L - R, height: H - T - B, class: "frame" }, svg);
    const path = (tt, rows, k) => {
      let d = "", pen = false, prev = null;
      for (let i = 0; i < tt.length; i++) {
        const v = rows[i][k];
        if (v === null || !isFinite(v)) { pen = false; continue; }
        if (wrapJump && prev !== null && Math.abs(v - prev) > wrapJump) pen = false;  // wrapped angle
        prev = v;
        d += (pen ? "L" : "M") + X(tt[i]).toFixed(1) + "," + Yp(v).toFixed(1);
        pen = true;
      }
      return d;
    };
    const n = labels.length;
    if (Yg) for (let k = 0; k < n; k++) sv("path", { d: path(tg, Yg, k), stroke: colors[k], class: "ghost-line" }, svg);
    for (let k = 0; k < n; k++) sv("path", { d: path(t, Y, k), stroke: colors[k], class: "line" }, svg);
    // legend
    let lx = L;
    for (let k = 0; k < n; k++) {
      sv("line", { x1: lx, x2: lx + 12, y1: H - 7, y2: H - 7, stroke: colors[k], "stroke-width": 2.5 }, svg);
      sv("text", { x: lx + 15, y: H - 3.5, class: "legend", text: labels[k] }, svg);
      lx += 15 + labels[k].length * 5.0 + 6;
    }
    if (Yg) {
      sv("line", { x1: lx, x2: lx + 12, y1: H - 7, y2: H - 7, class: "ghost-line", stroke: "#555" }, svg);
      sv("text", { x: lx + 15, y: H - 3.5, class: "legend", text: "default" }, svg);
    }
    const cur = sv("line", { x1: L, x2: L, y1: T, y2: H - B, class: "cursor" }, svg);
    S.plotCursors.push([cur, X]);
  }

  // ------------------------------------------------------------------ stick figure
  function computeView() {
    // world box from the default and the current step (a runaway trajectory is clipped)
    let x0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const scan = (p, clip) => {
      for (const pts of Object.values(p.frames.points)) for (const q of pts) {
        if (!q || q[0] === null || q[1] === null) continue;
        let [x, y] = q;
        if (clip) { x = Math.max(clip[0], Math.min(clip[1], x)); y = Math.min(clip[2], y); }
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
      }
    };
    scan(S.def);
    const clip = [x0 - 0.6, x1 + 0.6, y1 + 0.5];
    scan(S.cur, clip);
    y1 = Math.max(y1 + 0.35, 1.2);  // room for the head
    const W = 640, H = 360, m = 0.08;
    const yLo = -0.08;
    const k = Math.min((W) / (x1 - x0 + 2 * m), H / (y1 - yLo));
    const cx = (x0 + x1) / 2;
    S.view = { k, X: (x) => W / 2 + (x - cx) * k, Y: (y) => H - (y - yLo) * k };
  }

  function frameAt(p, t) {
    const tt = p.frames.t;
    if (!tt.length) return -1;
    let lo = 0, hi = tt.length - 1;
    if (t >= tt[hi]) return hi;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (tt[mid] <= t) lo = mid; else hi = mid; }
    return lo;
  }

  function drawFigure(g, p, i, ghost) {
    const P = p.frames.points, V = S.view;
    const pt = (name) => {
      const q = P[name] && P[name][i];
      return q && q[0] !== null && q[1] !== null ? [V.X(q[0]), V.Y(q[1])] : null;
    };
    const poly = (names, cls) => {
      const q = names.map(pt);
      if (q.some((v) => !v)) return;
      sv("polyline", { points: q.map((v) => v.join(",")).join(" "), class: cls + (ghost ? " ghost" : "") }, g);
    };
    const hip = P.right_hip && P.right_hip[i], cg = P.hat_cg && P.hat_cg[i];
    poly(["left_hip", "left_knee", "left_ankle"], "seg left");
    poly(["left_heel", "left_ankle", "left_toe", "left_heel"], "foot left");
    if (hip && cg && hip[0] !== null && cg[0] !== null) {
      const top = [hip[0] + 2.0 * (cg[0] - hip[0]), hip[1] + 2.0 * (cg[1] - hip[1])];
      const ux = (cg[0] - hip[0]), uy = (cg[1] - hip[1]), l = Math.hypot(ux, uy) || 1;
      const head = [top[0] + (ux / l) * 0.12, top[1] + (uy / l) * 0.12];
      sv("line", { x1: V.X(hip[0]), y1: V.Y(hip[1]), x2: V.X(top[0]), y2: V.Y(top[1]), class: "seg hat" + (ghost ? " ghost" : "") }, g);
      sv("circle", { cx: V.X(head[0]), cy: V.Y(head[1]), r: 0.1 * V.k, class: "head" + (ghost ? " ghost" : "") }, g);
    }
    poly(["right_hip", "right_knee", "right_ankle"], "seg right");
    poly(["right_heel", "right_ankle", "right_toe", "right_heel"], "foot right");
    if (!ghost) {
      for (const n of ["right_foot_cg", "right_shank_cg", "right_thigh_cg", "hat_cg", "left_thigh_cg", "left_shank_cg", "left_foot_cg"]) {
        const q = pt(n);
        if (q) sv("circle", { cx: q[0], cy: q[1], r: 3, class: "cg" }, g);
      }
      for (const n of ["right_knee", "left_knee", "right_hip", "right_ankle", "left_ankle"]) {
        const q = pt(n);
        if (q) sv("circle", { cx: q[0], cy: q[1], r: 3.5, class: "joint" }, g);
      }
    }
  }

  function drawAt(t) {
    S.time = t;
    const svg = $("figure");
    svg.innerHTML = "";
    if (!S.cur || !S.view) return;
    const V = S.view;
    // floor
    sv("rect", { x: 0, y: V.Y(0), width: 640, height: Math.max(0, 360 - V.Y(0)), class: "floor" }, svg);
    sv("line", { x1: 0, x2: 640, y1: V.Y(0), y2: V.Y(0), class: "floor-line" }, svg);
    for (let x = -2; x <= 2; x += 0.1) {
      const X = V.X(x);
      if (X > 0 && X < 640) sv("line", { x1: X, x2: X - 6, y1: V.Y(0), y2: V.Y(0) + 6, class: "hatch" }, svg);
    }
    if (compareOn()) {
      const j = frameAt(S.def, t);
      if (j >= 0) drawFigure(sv("g", {}, svg), S.def, j, true);
    }
    const i = frameAt(S.cur, t);
    if (i >= 0) {
      drawFigure(sv("g", {}, svg), S.cur, i, false);
      const ph = S.cur.frames.phase[i];
      const name = S.meta.phases[ph - 1] ? S.meta.phases[ph - 1].name : "";
      sv("text", { x: 10, y: 20, class: "fig-text", text: `t = ${fmt(S.cur.frames.t[i], 3)} s · phase ${ph} (${name})` }, svg);
    }
    const st = S.cur.summary.status;
    sv("text", { x: 630, y: 20, class: "fig-text end status-" + st, text: st }, svg);
    // cursors & readouts
    const span = tSpan();
    $("time-readout").textContent = `t = ${t.toFixed(3)} s`;
    $("scrub").value = String(Math.round((t / span) * 1000));
    if (S.tlCursor) { const x = S.tlX(t); S.tlCursor.setAttribute("x1", x); S.tlCursor.setAttribute("x2", x); }
    for (const [c, X] of S.plotCursors || []) { c.setAttribute("x1", X(t)); c.setAttribute("x2", X(t)); }
  }

  function seek(t) { drawAt(t); }

  // ------------------------------------------------------------------ playback
  function setPlaying(on) {
    S.playing = on;
    $("play").textContent = on ? "❚❚ pause" : "▶ play";
    if (on) {
      if (S.time >= tSpan() - 1e-9) S.time = 0;
      S.lastTick = performance.now();
      requestAnimationFrame(tick);
    }
  }
  function tick(now) {
    if (!S.playing) return;
    const dt = (now - S.lastTick) / 1000;
    S.lastTick = now;
    let t = S.time + dt * Number($("speed").value);
    const span = tSpan();
    if (t > span) t = 0;  // loop
    drawAt(t);
    requestAnimationFrame(tick);
  }

  // ------------------------------------------------------------------ actions
  function reset() {
    requestToControls(S.def.request);
    clearErrors();
    clearTimeout(S.timer);
    S.seq++;
    if (S.abort) S.abort.abort();
    setCurrent(S.def);
    setBusy(false, "ready");
  }

  async function loadFile(file) {
    let obj;
    try { obj = JSON.parse(await file.text()); } catch (e) { showErrors({ file: `not JSON: ${e.message}` }); return; }
    if (Array.isArray(obj)) obj = { perturbations: obj };
    const body = {};
    if (obj.perturbations) body.perturbations = obj.perturbations;
    if (obj.initial) body.initial = obj.initial;
    const po = obj.param_overrides || obj.params;
    if (po) body.params = po;
    if (obj.integrator) body.integrator = obj.integrator;
    S.fieldMap = {};
    setBusy(true);
    const { ok, body: resp } = await fetchJSON("/api/simulate", {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
    });
    if (!ok) { showErrors(Object.fromEntries(Object.entries(resp.errors).map(([k, v]) => [`file ${k}`, v]))); setBusy(false, "error"); return; }
    requestToControls(resp.request);
    clearErrors();
    setCurrent(resp);
    setBusy(false, "ready");
  }

  async function init() {
    const { ok, body } = await fetchJSON("/api/default");
    if (!ok) { showErrors(body.errors || {}); return; }
    S.def = body;
    S.meta = body.meta;
    $("scenario-label").textContent = body.scenario.label;
    $("scenario-note").textContent = body.scenario.note ||
      "Default: gaitdyn.Scenario.normal_walking() (Winter's gait-lab initial state and joint moments).";
    $("scenario-note").className = body.scenario.fallback ? "fallback" : "";
    $("version").textContent = S.meta.version;
    buildControls(S.meta);

    $("play").addEventListener("click", () => setPlaying(!S.playing));
    $("scrub").addEventListener("input", () => { setPlaying(false); seek((Number($("scrub").value) / 1000) * tSpan()); });
    $("compare").addEventListener("change", () => { computeView(); renderTimeline(); renderPlots(); drawAt(S.time); });
    $("reset").addEventListener("click", reset);
    $("share").addEventListener("click", async () => {
      const note = $("share-note");
      note.hidden = false;
      note.textContent = location.href;
      try { await navigator.clipboard.writeText(location.href); note.textContent = "copied: " + location.href; } catch (e) { /* shown instead */ }
    });
    $("load-file").addEventListener("change", (ev) => { if (ev.target.files[0]) loadFile(ev.target.files[0]); ev.target.value = ""; });
    document.addEventListener("keydown", (ev) => {
      if (ev.code === "Space" && !["INPUT", "SELECT", "TEXTAREA"].includes(document.activeElement.tagName)) {
        ev.preventDefault(); setPlaying(!S.playing);
      }
    });

    if (location.search.length > 1) {   // a shared link: the server parses the query
      S.fieldMap = {};
      const { ok: ok2, body: b2 } = await fetchJSON("/api/simulate" + location.search);
      if (ok2) {
        requestToControls(b2.request);
        setCurrent(b2);
        setBusy(false, "ready");
        return;
      }
      showErrors(Object.fromEntries(Object.entries(b2.errors || {}).map(([k, v]) => [`link ${k}`, v])));
      setCurrent(S.def);
      setBusy(false, "error");
      return;
    }
    setCurrent(S.def);
    setBusy(false, "ready");
  }

  window.gaitdynExplorer = { state: S, simulate, reset };
  document.addEventListener("DOMContentLoaded", init);
})();
