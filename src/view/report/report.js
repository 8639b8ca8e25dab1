/* report.js: the page of `colony report`, built from window.COLONY_REPORT
 * (data.js, format 1) with the DOM and uPlot; no framework, no build step.
 *
 * Every string of the data is shown as text: nodes are made with
 * createElement and filled with textContent (never innerHTML or the like),
 * attributes set from data are only title and alt, a picture's src is taken
 * only when it is a relative path inside the report's folder, and data never
 * names a class, a style or an event. Control characters are shown escaped
 * (\x1b, \n) as colony's own tables show them. Numbers may be null, arrays
 * empty; a part without data says so instead of drawing.
 *
 * What the page holds, for tests to count (tests/browser/fixture.py --expect):
 *   [data-table]  sweeps: 1; jobs: 1; summaries: 1 when there are groups
 *   [data-plot]   timeline: 1 when the timeline has a row with a start; histogram: one per job
 *                 metric (wall_s, cell_steps_per_s, peak_rss_mb) with a finite
 *                 value; profile: per sweep, one per observable at its chosen
 *                 frame (at first its last: frames are keyed by target_kind and
 *                 target, coverage before time, each ascending), less the
 *                 area-weighted "X_aw" beside an "X" until their toggle is on;
 *                 summary: one per summary quantity with a finite value in a group
 *   [data-profiles]  a sweep's profiles: its frame buttons (.frames button,
 *                 aria-pressed), its group keys (.keys button) and its plots
 *   [data-render] one per group whose render is a relative path in the folder
 * window.__reportReady (and __reportReadyMs, performance.now() at that point)
 * is set once the first plot has been drawn, window.__reportDone once every
 * plot has; window.__reportError holds the message of anything that failed.
 */
(function () {
  "use strict";
  window.__reportStartMs = performance.now(); // when the scripts before this one (uPlot, data.js) were in

  // ---------------------------------------------------------------- text and numbers
  const CTRL = /[\u0000-\u001f\u007f-\u009f\u2028\u2029]/g;
  const NAMED = { "\t": "\\t", "\n": "\\n", "\r": "\\r" };
  function text(v) { // any value as a string safe to look at: control characters escaped
    if (v === null || v === undefined) return "";
    const s = typeof v === "string" ? v : String(v);
    return s.replace(CTRL, (c) => NAMED[c] || (c.charCodeAt(0) < 256 ? "\\x" + c.charCodeAt(0).toString(16).padStart(2, "0")
      : "\\u" + c.charCodeAt(0).toString(16).padStart(4, "0")));
  }
  function clip(v, n) { const s = text(v); return s.length > n ? s.slice(0, n - 1) + "…" : s; }
  const isNum = (v) => typeof v === "number" && isFinite(v);
  const num = (v) => (isNum(v) ? v : null);
  const INT = new Intl.NumberFormat("en-US", { maximumFractionDigits: 0 });
  function fmt(v, p) { // p significant digits, exponent for the very large and small
    if (!isNum(v)) return "—";
    p = p || 3;
    const a = Math.abs(v);
    if (a === 0) return "0";
    if (a >= 1e6 || a < 1e-3) return v.toExponential(p - 1).replace("e+", "e");
    if (a >= 1000) return INT.format(v);
    return String(Number(v.toPrecision(p)));
  }
  function fmtInt(v) { return isNum(v) ? INT.format(v) : "—"; }
  function fmtSI(v, unit) { // 9.7e6 -> "9.70 M"
    if (!isNum(v)) return "—";
    const pre = ["", "k", "M", "G", "T", "P"];
    let k = 0, a = Math.abs(v);
    while (a >= 1000 && k < pre.length - 1) { a /= 1000; k++; }
    return (v < 0 ? "-" : "") + (a >= 100 ? a.toFixed(0) : a >= 10 ? a.toFixed(1) : a.toFixed(2)) + (pre[k] || unit ? " " + pre[k] + (unit || "") : "");
  }
  function fmtMB(v) { return !isNum(v) ? "—" : v >= 1024 ? (v / 1024).toFixed(2) + " GB" : fmt(v) + " MB"; }
  function fmtDur(s) {
    if (!isNum(s) || s < 0) return "—";
    if (s === 0) return "0 s";
    if (s < 1) return Math.round(s * 1000) + " ms";
    if (s < 60) return (s < 10 ? s.toFixed(1) : s.toFixed(0)) + " s";
    if (s < 3600) { const m = Math.floor(s / 60); return m + " min " + String(Math.round(s - 60 * m)).padStart(2, "0") + " s"; }
    if (s < 86400) { const h = Math.floor(s / 3600); return h + " h " + String(Math.round((s - 3600 * h) / 60)).padStart(2, "0") + " min"; }
    const d = Math.floor(s / 86400);
    return d + " d " + Math.round((s - 86400 * d) / 3600) + " h";
  }
  function fmtAgo(s) {
    if (!isNum(s)) return "—";
    if (s < 1) return "under a second";
    if (s < 90) return Math.round(s) + " s";
    if (s < 5400) return Math.round(s / 60) + " min";
    if (s < 2 * 86400) return Math.round(s / 3600) + " h";
    return Math.round(s / 86400) + " days";
  }
  function parseTime(v) { // an ISO time as epoch seconds, or null
    if (typeof v !== "string" || v.length > 64) return null;
    const t = Date.parse(v);
    return isNaN(t) ? null : t / 1000;
  }
  function fmtTime(v) { // "2026-12-22 07:00:00 UTC", or the text as given
    const t = parseTime(v);
    if (t === null) return v === null || v === undefined ? "—" : clip(v, 40);
    return new Date(t * 1000).toISOString().replace("T", " ").replace(/\.\d+Z$/, " UTC");
  }

  function fmtRange(a, b) { // "2026-12-22 07:00 → 07:42 UTC", the second date only when it differs
    const ta = parseTime(a), tb = parseTime(b);
    if (ta === null) return fmtTime(a) + " → " + (b ? fmtTime(b) : "…");
    const da = new Date(ta * 1000).toISOString();
    if (tb === null) return da.slice(0, 10) + " " + da.slice(11, 16) + " → " + (b ? clip(b, 40) : "…") + " UTC";
    const db = new Date(tb * 1000).toISOString();
    return da.slice(0, 10) + " " + da.slice(11, 16) + " → " + (db.slice(0, 10) === da.slice(0, 10) ? "" : db.slice(0, 10) + " ") + db.slice(11, 16) + " UTC";
  }

  // ---------------------------------------------------------------- the DOM
  function el(tag, props, kids) {
    const e = document.createElement(tag);
    if (props) {
      for (const k in props) {
        const v = props[k];
        if (v === null || v === undefined || v === false) continue;
        if (k === "class") e.className = v;
        else if (k === "text") e.textContent = text(v);
        else if (k === "on") for (const ev in v) e.addEventListener(ev, v[ev]);
        else e.setAttribute(k, k === "title" || k === "alt" ? text(v) : v);
      }
    }
    if (kids !== undefined) add(e, kids);
    return e;
  }
  function add(e, kids) {
    if (kids === null || kids === undefined || kids === false) return e;
    if (Array.isArray(kids)) { for (const k of kids) add(e, k); return e; }
    e.appendChild(kids instanceof Node ? kids : document.createTextNode(text(kids)));
    return e;
  }
  function clipped(v, n, cls) { // a span of at most n characters, the whole text in its title
    const s = text(v);
    return el("span", { class: cls || null, title: s.length > n ? s.slice(0, 2000) : null, text: clip(v, n) });
  }
  function note(msg, cls) { return el("p", { class: "note " + (cls || "") }, msg); }

  // ---------------------------------------------------------------- colours
  const PALETTE = ["#3b6fb6", "#e0803a", "#3f9b5a", "#c94a4a", "#8a63b3", "#8c6450", "#d46ea8", "#6e7781", "#b5a13a", "#2fa5b8"];
  const STATUS = ["done", "running", "interrupted", "pending", "failed"];
  const STATUS_COLOUR = { done: "#3f8f5a", running: "#3b6fb6", interrupted: "#d9a13b", pending: "#b8c0cc", failed: "#c94a4a", other: "#7d6a9c" };
  const statusKey = (s) => (Object.prototype.hasOwnProperty.call(STATUS_COLOUR, s) ? s : "other");
  function alpha(hex, a) {
    const n = parseInt(hex.slice(1), 16);
    return "rgba(" + (n >> 16) + "," + ((n >> 8) & 255) + "," + (n & 255) + "," + a + ")";
  }
  const AXIS = { stroke: "#3d4450", grid: { stroke: "#e9ecf0", width: 1 }, ticks: { stroke: "#cfd4db", width: 1 }, font: "11px system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif", labelFont: "600 12px system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif" };
  const axis = (o) => Object.assign({}, AXIS, o);

  // ---------------------------------------------------------------- the data
  const RAW = window.COLONY_REPORT;
  const R = RAW && typeof RAW === "object" && !Array.isArray(RAW) ? RAW : {};
  const main = document.getElementById("report");
  const failures = [];
  function failed(where, err) {
    const msg = where + ": " + (err && err.message ? err.message : String(err));
    failures.push(msg);
    window.__reportError = failures.join("; ");
    console.error("colony report: " + msg, err);
    if (main) main.insertBefore(el("p", { class: "banner error", text: "Part of the report could not be drawn: " + msg }), main.firstChild);
    return msg;
  }

  function obj(v) { return v && typeof v === "object" && !Array.isArray(v) ? v : {}; }
  function arr(v) { return Array.isArray(v) ? v : []; }
  function own(o, k) { return Object.prototype.hasOwnProperty.call(o, k); }

  function table(section) { // {columns, rows} -> {rows, get(row, name)}
    const t = obj(section), cols = arr(t.columns).map((c) => String(c));
    const idx = Object.create(null);
    cols.forEach((c, i) => { if (!(c in idx)) idx[c] = i; });
    return { rows: arr(t.rows).filter(Array.isArray), get: (row, c) => (c in idx ? row[idx[c]] : undefined), has: (c) => c in idx };
  }

  // ---------------------------------------------------------------- the work, in tasks of about 30 ms
  // The page is built and drawn by a queue of steps in the page's order: each part is a step,
  // and each plot a step of its own, run right after the part that made it. The first plot is
  // drawn as soon as the parts above it are built (the ready signal), the rest follow without
  // holding the browser for long.
  const plots = [];   // {u, body, height}
  const queue = [];   // the steps
  let next = 0;       // the step running; a plot's step goes in right after it
  let insertAt = 0;
  let firstDrawn = false, firstMade = false;
  function later(f) { queue.splice(insertAt++, 0, f); }
  function ready() {
    if (window.__reportReady) return;
    window.__reportReadyMs = performance.now();
    window.__reportReady = true;
  }
  function figure(kind, title, sub, parent, cls) {
    const body = el("div", { class: "plot-body pending" });
    const fig = el("figure", { class: "plot " + (cls || ""), "data-plot": kind }, [
      el("figcaption", null, [el("span", { class: "plot-title", text: title }), sub ? el("span", { class: "plot-sub", text: sub }) : null]),
      body]);
    parent.appendChild(fig);
    return body;
  }
  function plot(body, height, make, after, now) { // make(width) -> uPlot options and data; after(u, spec) once drawn; now: at once, not queued
    const step = () => {
      if (!body.isConnected) return null; // a plot taken off the page (another frame chosen) before its turn
      firstMade = true;
      const width = Math.max(260, body.clientWidth);
      let spec;
      try { spec = make(width); } catch (e) {
        body.classList.remove("pending");
        body.appendChild(note("This plot could not be drawn."));
        throw e;
      }
      spec.opts.width = width;
      spec.opts.height = height;
      spec.opts.hooks = spec.opts.hooks || {};
      (spec.opts.hooks.draw = spec.opts.hooks.draw || []).push(() => { if (!firstDrawn) { firstDrawn = true; ready(); } });
      body.classList.remove("pending");
      const u = new uPlot(spec.opts, spec.data, body);
      plots.push({ u: u, body: body, height: height });
      if (after) after(u, spec);
      return u;
    };
    if (!now) { later(step); return; }
    try { step(); } catch (e) { failed("plot", e); }
  }
  function drain() {
    const step = () => {
      const t = performance.now();
      while (next < queue.length) {
        insertAt = next + 1;
        try { queue[next++](); } catch (e) { failed("step " + next, e); }
        if ((firstMade && !firstDrawn) || performance.now() - t > 30) break; // let the first plot draw (a microtask), and the page paint
      }
      if (next < queue.length) setTimeout(step, 0);
      else { ready(); window.__reportDone = true; }
    };
    step();
  }
  function hoverTip(fn, own) { // a uPlot hook showing fn(u, left, top) (nodes, or null for none) next to the cursor;
    // own: only while the mouse is over this plot (not when a plot it is synced with moves its cursor)
    const tip = el("div", { class: "tip" });
    let over = !own;
    return {
      ready: (u) => {
        u.over.appendChild(tip);
        if (own) { u.over.addEventListener("mouseenter", () => { over = true; }); u.over.addEventListener("mouseleave", () => { over = false; tip.style.display = "none"; }); }
      },
      setCursor: (u) => {
        const { left, top } = u.cursor;
        const kids = !over || left === undefined || left === null || left < 0 || top < 0 ? null : fn(u, left, top);
        if (!kids) { tip.style.display = "none"; return; }
        tip.textContent = "";
        add(tip, kids);
        tip.style.display = "block";
        const w = u.over.clientWidth, tw = tip.offsetWidth;
        tip.style.left = (left + 14 + tw > w ? Math.max(0, left - 14 - tw) : left + 14) + "px";
        tip.style.top = Math.max(0, Math.min(top - 8, u.over.clientHeight - tip.offsetHeight)) + "px";
      },
    };
  }
  function utcTicks(u, splits) { // 24-hour UTC clock times, the date under the first and at each new day
    const span = splits.length > 1 ? splits[splits.length - 1] - splits[0] : 0;
    let day = null;
    return splits.map((v) => {
      const d = new Date(v * 1000).toISOString();
      const t = span < 600 ? d.slice(11, 19) : d.slice(11, 16);
      const nd = d.slice(0, 10);
      const out = nd !== day ? t + "\n" + nd : t;
      day = nd;
      return out;
    });
  }
  let resizeTimer = 0;
  window.addEventListener("resize", () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      for (const p of plots) { const w = Math.max(260, p.body.clientWidth); if (w !== p.u.width) p.u.setSize({ width: w, height: p.height }); }
    }, 120);
  });

  // ---------------------------------------------------------------- the header
  function header() {
    const sweeps = arr(R.sweeps);
    const names = sweeps.map((s) => clip(obj(s).name, 60));
    document.getElementById("title").textContent = names.length ? names.join(" · ") : "No sweeps";
    document.title = "colony report: " + (names.length ? names.join(", ") : "no sweeps");
    const meta = document.getElementById("meta");
    const gen = parseTime(R.generated), db = obj(R.database);
    const row = (k, v) => { meta.appendChild(el("dt", { text: k })); meta.appendChild(el("dd", null, v)); };
    const since = gen === null ? null : Date.now() / 1000 - gen; // by this computer's clock
    row("Generated", [fmtTime(R.generated), since !== null && since > -60 ? el("span", { class: "muted", text: " (" + fmtAgo(Math.max(0, since)) + " ago)" }) : null]);
    const age = num(db.age_s);
    row("Data", [db.modified !== undefined ? "database as of " + fmtTime(db.modified) : "database",
      age !== null ? el("span", { class: age > 3600 ? "warn" : "muted", text: ", " + fmtAgo(age) + " older than the report" }) : null]);
    row("Database", clipped(db.path, 120, "mono"));
    row("Program", clipped(R.colony, 120));
    if (R.format !== 1) main.appendChild(el("p", { class: "banner warn", text: "This page reads data format 1; data.js says format " + clip(R.format, 20) + ". Some parts may be missing." }));
  }

  // ---------------------------------------------------------------- the run
  function statusBar(counts, total) {
    const bar = el("div", { class: "statusbar", role: "img", title: STATUS.map((s) => s + " " + (num(counts[s]) || 0)).join(", ") });
    for (const s of STATUS) {
      const n = num(counts[s]) || 0;
      if (!n || !total) continue;
      const seg = el("span", { class: "seg st-" + s });
      seg.style.width = (100 * n / total).toFixed(3) + "%";
      bar.appendChild(seg);
    }
    return bar;
  }
  function sweepsTable(parent) {
    const sweeps = arr(R.sweeps).map(obj);
    const head = ["Sweep", "Jobs"].concat(STATUS.map((s) => s), ["Took", "Left", "CPU time", "Workers"]);
    const thead = el("thead", null, el("tr", null, head.map((h, i) => el("th", { class: i > 1 ? "num" : null },
      i > 1 && i < 2 + STATUS.length ? [el("span", { class: "dot st-" + h }), h] : h))));
    const tbody = el("tbody");
    for (const s of sweeps) {
      const c = obj(s.counts);
      const total = STATUS.reduce((a, k) => a + (num(c[k]) || 0), 0);
      const done = num(c.done) || 0;
      const span = [fmtDur(num(s.span_s)) + (s.finished || num(s.span_s) === null ? "" : " so far")];
      if (s.started) span.push(el("div", { class: "muted small", text: s.finished ? fmtRange(s.started, s.finished) : "since " + fmtTime(s.started).replace(/:\d\d UTC$/, " UTC") }));
      tbody.appendChild(el("tr", null, [
        el("td", null, [el("div", { class: "strong" }, clipped(s.name, 60)), el("div", { class: "muted small" }, clipped(s.file, 80, "mono")),
          s.created ? el("div", { class: "muted small", text: "submitted " + fmtTime(s.created).replace(/:\d\d UTC$/, " UTC") }) : null]),
        el("td", { class: "progress" }, [statusBar(c, total), el("div", { class: "small", text: fmtInt(done) + " of " + fmtInt(total) + " done" + (total ? " (" + Math.floor(100 * done / total) + "%)" : "") })]),
        STATUS.map((k) => el("td", { class: "num" + (k === "failed" && num(c[k]) ? " bad" : ""), text: fmtInt(num(c[k]) || 0) })),
        el("td", { class: "num" }, span),
        el("td", { class: "num", text: s.remaining_s === 0 ? "nothing" : fmtDur(num(s.remaining_s)) }),
        el("td", { class: "num", text: fmtDur(num(s.cpu_s)) }),
        el("td", { class: "num", text: fmtInt(num(s.workers)) }),
      ]));
    }
    if (!sweeps.length) tbody.appendChild(el("tr", null, el("td", { colspan: String(head.length), class: "muted", text: "No sweeps in this report." })));
    parent.appendChild(el("div", { class: "table-wrap" }, el("table", { class: "grid sweeps", "data-table": "sweeps" }, [thead, tbody])));
  }

  function timelinePlot(parent) {
    const tl = obj(R.timeline), t = table(tl);
    const t0 = parseTime(tl.t0), gen = parseTime(R.generated);
    const rows = [];
    for (const r of t.rows) {
      const st = num(t.get(r, "start_s"));
      if (st === null) continue;
      let en = num(t.get(r, "end_s"));
      const oc = String(t.get(r, "outcome"));
      if (en === null) en = gen !== null && t0 !== null ? Math.max(st, gen - t0) : st;
      rows.push({ job: t.get(r, "job"), worker: text(t.get(r, "worker")), st: st, en: Math.max(st, en), oc: statusKey(oc), ocText: oc });
    }
    if (!rows.length) { parent.appendChild(note("No attempt has started yet: the timeline is empty.")); return; }
    const workers = Array.from(new Set(rows.map((r) => r.worker))).sort((a, b) => a.localeCompare(b, "en", { numeric: true }));
    const attemptNo = new Map();
    rows.sort((a, b) => a.st - b.st);
    for (const r of rows) { const k = String(r.job); const n = (attemptNo.get(k) || 0) + 1; attemptNo.set(k, n); r.n = n; }
    // a lane per worker, the first at the top; past MAX_LANES workers (a Slurm array's tasks are
    // each a worker of their own) the attempts are packed into as few lanes as run at once
    const MAX_LANES = 150, packed = workers.length > MAX_LANES;
    let L;
    if (!packed) {
      const lane = new Map(workers.map((w, i) => [w, workers.length - 1 - i]));
      for (const r of rows) r.lane = lane.get(r.worker);
      L = workers.length;
    } else {
      const ends = [];
      for (const r of rows) { let k = ends.findIndex((e) => e <= r.st); if (k < 0) { k = ends.length; ends.push(0); } ends[k] = r.en; r.lane = k; }
      L = ends.length;
      for (const r of rows) r.lane = L - 1 - r.lane;
    }
    const byLane = Array.from({ length: L }, () => []);
    for (const r of rows) byLane[r.lane].push(r); // each lane sorted by start
    const kinds = ["done", "failed", "interrupted", "running", "pending", "other"].filter((k) => rows.some((r) => r.oc === k));
    let xmin = Infinity, xmax = -Infinity;
    for (const r of rows) { if (r.st < xmin) xmin = r.st; if (r.en > xmax) xmax = r.en; }
    const base = t0 !== null ? t0 : 0, time = t0 !== null;
    const laneH = Math.max(0.5, Math.min(22, 820 / L, Math.max(5, 420 / L)));
    const height = Math.round(Math.max(170, L * laneH + 70));
    const body = figure("timeline", "Workers", fmtInt(workers.length) + " worker" + (workers.length > 1 ? "s" : "") + (packed ? " in " + fmtInt(L) + " lanes, as many as ran at once" : "") + ", " + fmtInt(rows.length) + " attempts · bars are attempts, coloured by outcome; drag to zoom, double-click to reset", parent, "wide");
    let longest = 0;
    if (!packed) for (const w of workers) longest = Math.max(longest, clip(w, 28).length);
    const nameW = packed ? 50 : Math.min(200, 14 + 6.2 * longest);
    plot(body, height, () => {
      const rectsOf = (kind) => (u, si) => {
        const fill = new Path2D();
        const h = Math.max(1, Math.abs(u.valToPos(0, "y", true) - u.valToPos(1, "y", true)) * 0.72);
        const [x0, x1] = [u.scales.x.min, u.scales.x.max];
        for (const r of rows) {
          if (r.oc !== kind || base + r.en < x0 || base + r.st > x1) continue;
          const a = u.valToPos(base + r.st, "x", true), b = u.valToPos(base + r.en, "x", true);
          const y = u.valToPos(r.lane, "y", true);
          fill.rect(a, y - h / 2, Math.max(1, b - a), h);
        }
        return { stroke: null, fill: fill, clip: null, flags: 0 };
      };
      const count = (k) => rows.reduce((a, r) => a + (r.oc === k), 0);
      const series = [{ label: time ? "time (UTC)" : "time (s)" }];
      for (const k of kinds) series.push({ label: k + " (" + fmtInt(count(k)) + ")", fill: STATUS_COLOUR[k], stroke: STATUS_COLOUR[k], width: 0, paths: rectsOf(k), points: { show: false } });
      const data = [[base + xmin, base + xmax]].concat(kinds.map(() => [null, null]));
      return {
        data: data,
        opts: {
          tzDate: (ts) => uPlot.tzDate(new Date(ts * 1e3), "Etc/UTC"),
          scales: { x: { time: time, range: (u, a, b) => { const pad = Math.max(1, (b - a) * 0.01); return [a - pad, b + pad]; } }, y: { auto: false, range: [-0.6, L - 0.4] } },
          axes: [axis({ values: time ? utcTicks : (u, s) => s.map((v) => fmtDur(v)), size: 44 }),
            axis({ size: nameW, gap: 4, grid: { show: false }, ticks: { show: false },
              splits: () => { const k = Math.ceil(L / Math.max(1, Math.floor((height - 60) / 14))); const s = []; for (let i = 0; i < L; i += k) s.push(L - 1 - i); return s; },
              values: (u, s) => s.map((v) => (packed ? String(L - v) : clip(workers[L - 1 - v], 28))), label: packed ? "lane" : null })],
          series: series,
          cursor: { y: false, points: { show: false }, drag: { x: true, y: false } },
          legend: { show: true, live: false },
          hooks: (() => {
            const h = hoverTip((u, left, top) => {
              const x = u.posToVal(left, "x") - base, ln = Math.round(u.posToVal(top, "y"));
              const list = byLane[ln];
              if (!list) return null;
              const tol = u.posToVal(left + 3, "x") - u.posToVal(left, "x");
              let lo = 0, hi = list.length; // past the last attempt starting at or before x
              while (lo < hi) { const m = (lo + hi) >> 1; if (list[m].st <= x + tol) lo = m + 1; else hi = m; }
              let hit = null;
              for (let i = lo - 1; i >= 0 && i >= lo - 4; i--) if (list[i].en + tol >= x && u.series[kinds.indexOf(list[i].oc) + 1].show) { hit = list[i]; break; }
              if (!hit) return null;
              const j = jobIndex().get(String(hit.job)); // built at the first hover
              return [el("div", { class: "strong", text: "job " + clip(hit.job, 20) + ", attempt " + hit.n + ": " + clip(hit.ocText, 20) }),
                el("div", { text: clip(hit.worker, 60) }),
                el("div", { text: (time ? fmtTime(new Date((base + hit.st) * 1000).toISOString()).slice(11) : fmtDur(hit.st)) + ", for " + fmtDur(hit.en - hit.st) }),
                j ? el("div", { class: "muted", text: clip(j.label, 80) + (j.seed !== undefined && j.seed !== null ? ", seed " + clip(j.seed, 20) : "") }) : null];
            });
            return { ready: [h.ready], setCursor: [h.setCursor] };
          })(),
        },
      };
    });
  }

  // jobs: id -> {label, seed}; groups resolved by position in groups[] (or by sweep and index)
  const groups = arr(R.groups).map(obj);
  function groupOf(sweep, g) {
    if (isNum(g) && groups[g] && (sweep === undefined || groups[g].sweep === sweep)) return groups[g];
    for (const x of groups) if (x.sweep === sweep && x.index === g) return x;
    return null;
  }
  let jobIdx = null;
  function jobIndex() {
    if (jobIdx) return jobIdx;
    const t = table(R.jobs);
    jobIdx = new Map();
    for (const r of t.rows) {
      const g = groupOf(t.get(r, "sweep"), t.get(r, "group"));
      jobIdx.set(String(t.get(r, "id")), { label: g ? g.label : "", seed: t.get(r, "seed") });
    }
    return jobIdx;
  }

  const METRICS = [
    { key: "wall_s", title: "Wall time per job", fmt: fmtDur },
    { key: "cell_steps_per_s", title: "Speed", unit: "cell-steps/s", fmt: (v) => fmtSI(v) + "/s", tick: (v) => fmtSI(v) },
    { key: "peak_rss_mb", title: "Peak memory", unit: "MB", fmt: fmtMB },
  ];
  function durationUnit(max) { // seconds shown in s, min or h, after the largest
    return max >= 3 * 3600 ? { f: 3600, unit: "hours" } : max >= 300 ? { f: 60, unit: "minutes" } : { f: 1, unit: "seconds" };
  }
  function histograms(parent) {
    const t = table(R.jobs);
    const sweepNames = arr(R.sweeps).map((s) => obj(s).name);
    const grid = el("div", { class: "plots three" });
    let drawn = 0;
    for (const m of METRICS) {
      const vals = [];
      for (const r of t.rows) { const v = num(t.get(r, m.key)); if (v !== null) vals.push({ v: v, s: t.get(r, "sweep") }); }
      if (!vals.length) continue;
      drawn++;
      let lo = Infinity, hi = -Infinity;
      for (const x of vals) { if (x.v < lo) lo = x.v; if (x.v > hi) hi = x.v; }
      const du = m.key === "wall_s" ? durationUnit(hi) : { f: 1, unit: m.unit };
      if (hi === lo) { const d = Math.abs(lo) * 0.05 || 0.5; lo -= d; hi += d; }
      const nb = Math.max(5, Math.min(48, Math.ceil(Math.sqrt(vals.length) * 1.2)));
      const w = (hi - lo) / nb;
      const edges = Array.from({ length: nb + 1 }, (_, i) => (lo + i * w) / du.f);
      const names = sweepNames.filter((n) => vals.some((x) => x.s === n));
      if (vals.some((x) => !names.includes(x.s))) names.push(null); // jobs of a sweep the report does not list
      const counts = names.map(() => new Array(nb + 1).fill(0));
      for (const x of vals) {
        const b = Math.max(0, Math.min(nb - 1, Math.floor((x.v - lo) / w)));
        const k = names.indexOf(x.s);
        counts[k < 0 ? names.length - 1 : k][b]++;
      }
      for (const c of counts) c[nb] = c[nb - 1];
      const sorted = vals.map((x) => x.v).sort((a, b) => a - b);
      const med = sorted[sorted.length >> 1];
      const body = figure("histogram", m.title, fmtInt(vals.length) + " jobs · median " + m.fmt(med) + " · " + m.fmt(sorted[0]) + " to " + m.fmt(sorted[sorted.length - 1]), grid);
      const label = (n) => (n === null ? "other sweeps" : clip(n, 40));
      plot(body, names.length > 1 ? 230 : 210, () => {
        const h = hoverTip((u, left) => {
          const b = Math.floor((u.posToVal(left, "x") - edges[0]) / (edges[1] - edges[0]));
          if (b < 0 || b >= nb) return null;
          return [el("div", { class: "strong", text: m.fmt(edges[b] * du.f) + " – " + m.fmt(edges[b + 1] * du.f) }),
            names.map((n, k) => el("div", { text: (names.length > 1 ? label(n) + ": " : "") + fmtInt(counts[k][b]) + " job" + (counts[k][b] === 1 ? "" : "s") }))];
        });
        return {
          data: [edges].concat(counts),
          opts: {
            scales: { x: { time: false, range: [edges[0], edges[nb]] }, y: { range: (u, a, b) => [0, Math.max(1, b) * 1.08] } },
            axes: [axis({ label: du.unit, values: (u, s) => s.map((v) => (m.tick ? m.tick(v) : fmt(v))) }),
              axis({ label: "jobs", size: 46, values: (u, s) => s.map((v) => (Number.isInteger(v) ? fmtInt(v) : "")) })],
            series: [{ label: du.unit }].concat(names.map((n, k) => ({
              label: label(n), stroke: PALETTE[k % PALETTE.length], width: 1.5,
              fill: alpha(PALETTE[k % PALETTE.length], names.length > 1 ? 0.18 : 0.3),
              paths: uPlot.paths.stepped({ align: 1 }), points: { show: false } }))),
            cursor: { points: { show: false }, drag: { x: true, y: false } },
            legend: { show: names.length > 1, live: false },
            hooks: { ready: [h.ready], setCursor: [h.setCursor] },
          },
        };
      });
    }
    if (drawn) parent.appendChild(grid);
    else parent.appendChild(note("No job has reported its wall time, speed or memory yet."));
  }

  // ---------------------------------------------------------------- the jobs table
  function jobsTable(parent) {
    const t = table(R.jobs);
    const rows = t.rows;
    const sweeps = Array.from(new Set(rows.map((r) => text(t.get(r, "sweep")))));
    const many = sweeps.length > 1;
    const grp = (r) => groupOf(t.get(r, "sweep"), t.get(r, "group"));
    const label = (r) => { const g = grp(r); return g ? text(g.label) : t.get(r, "group") === null || t.get(r, "group") === undefined ? "" : "group " + text(t.get(r, "group")); };
    const cols = [
      { key: "id", label: "Job", num: true, get: (r) => t.get(r, "id"), show: (v) => clip(v, 20) },
      { key: "group", label: many ? "Sweep and group" : "Group", get: many ? (r) => text(t.get(r, "sweep")) + "\u0000" + label(r) : label,
        cell: (v, r) => {
          const sw = text(t.get(r, "sweep")), lb = label(r);
          const g = grp(r);
          return el("span", { class: "clamp", title: (many ? sw + ": " : "") + lb.slice(0, 2000) }, [g ? el("span", { class: "tag", text: groupNo(g) + " " }) : null,
            many ? el("span", { class: "muted", text: clip(sw, 40) + " · " }) : null, clip(shortLabel(lb), 200)]);
        } },
      { key: "seed", label: "Seed", num: true, get: (r) => t.get(r, "seed"), show: (v) => clip(v, 24) },
      { key: "status", label: "Status", get: (r) => text(t.get(r, "status")), cell: (v) => el("span", { class: "badge st-" + statusKey(v), text: clip(v, 20) }) },
      { key: "attempts", label: "Attempts", num: true, get: (r) => num(t.get(r, "attempts")), show: fmtInt },
      { key: "resumes", label: "Resumes", num: true, get: (r) => num(t.get(r, "resumes")), show: fmtInt },
      { key: "wall_s", label: "Wall time", num: true, get: (r) => num(t.get(r, "wall_s")), show: fmtDur },
      { key: "cell_steps_per_s", label: "Cell-steps/s", num: true, get: (r) => num(t.get(r, "cell_steps_per_s")), show: (v) => fmtSI(v) },
      { key: "peak_rss_mb", label: "Peak memory", num: true, get: (r) => num(t.get(r, "peak_rss_mb")), show: fmtMB },
      { key: "warnings", label: "Warnings", num: true, get: (r) => num(t.get(r, "warnings")), show: (v) => (v ? fmtInt(v) : v === 0 ? "" : "—") },
      { key: "error", label: "Error", get: (r) => { const e = t.get(r, "error"); return e === null || e === undefined ? "" : text(e); }, cell: (v) => (v ? el("span", { class: "err", title: v.length > 30 ? v.slice(0, 2000) : null, text: v, on: { click: (ev) => ev.currentTarget.classList.toggle("open") } }) : "") },
    ].filter(Boolean);
    const st = { sort: "id", dir: 1, page: 0, size: 50, status: "", sweep: "", q: "" };
    let order = null; // the indices shown, filtered and sorted
    const hay = new Array(rows.length);
    const cmpVal = (a, b) => {
      const an = a === null || a === undefined || a === "", bn = b === null || b === undefined || b === "";
      if (an || bn) return an && bn ? 0 : an ? 1 : -1; // empty last, whichever way
      if (typeof a === "number" && typeof b === "number") return st.dir * (a - b);
      return st.dir * String(a).localeCompare(String(b), "en", { numeric: true });
    };
    function compute() {
      const col = cols.find((c) => c.key === st.sort) || cols[0];
      const q = st.q.toLowerCase();
      const idx = [];
      for (let i = 0; i < rows.length; i++) {
        const r = rows[i];
        if (st.status && text(t.get(r, "status")) !== st.status) continue;
        if (st.sweep && text(t.get(r, "sweep")) !== st.sweep) continue;
        if (q) {
          if (hay[i] === undefined) hay[i] = [t.get(r, "id"), t.get(r, "sweep"), label(r), t.get(r, "seed"), t.get(r, "status"), t.get(r, "error"), t.get(r, "worker")].map(text).join("\u0001").toLowerCase();
          if (!hay[i].includes(q)) continue;
        }
        idx.push(i);
      }
      const keys = idx.map((i) => col.get(rows[i]));
      const pos = idx.map((_, k) => k);
      pos.sort((a, b) => cmpVal(keys[a], keys[b]) || (a - b));
      order = pos.map((k) => idx[k]);
    }
    const ths = cols.map((c) => {
      const th = el("th", { class: (c.num ? "num " : "") + "sortable", scope: "col", tabindex: "0", "aria-sort": "none" }, c.label);
      const go = () => { if (st.sort === c.key) st.dir = -st.dir; else { st.sort = c.key; st.dir = 1; } st.page = 0; order = null; draw(); };
      th.addEventListener("click", go);
      th.addEventListener("keydown", (e) => { if (e.key === "Enter" || e.key === " ") { e.preventDefault(); go(); } });
      return th;
    });
    const tbody = el("tbody");
    const info = el("span", { class: "muted" });
    const pageBox = el("input", { type: "number", min: "1", value: "1", class: "pageno", "aria-label": "page" });
    const pages = el("span", { class: "muted" });
    const btn = (label, f, title) => el("button", { type: "button", title: title, on: { click: f } }, label);
    const nPages = () => Math.max(1, Math.ceil(order.length / st.size));
    const goto = (p) => { st.page = Math.max(0, Math.min(nPages() - 1, p)); draw(); };
    const pager = el("div", { class: "pager" }, [info, el("span", { class: "spacer" }),
      btn("«", () => goto(0), "first page"), btn("‹", () => goto(st.page - 1), "previous page"),
      el("label", null, ["page ", pageBox, " ", pages]),
      btn("›", () => goto(st.page + 1), "next page"), btn("»", () => goto(nPages() - 1), "last page")]);
    pageBox.addEventListener("change", () => goto((parseInt(pageBox.value, 10) || 1) - 1));
    function draw() {
      if (!order) compute();
      ths.forEach((th, i) => th.setAttribute("aria-sort", cols[i].key === st.sort ? (st.dir > 0 ? "ascending" : "descending") : "none"));
      const from = st.page * st.size, to = Math.min(order.length, from + st.size);
      const frag = document.createDocumentFragment();
      for (let k = from; k < to; k++) {
        const r = rows[order[k]];
        frag.appendChild(el("tr", null, cols.map((c) => {
          const v = c.get(r);
          return el("td", { class: c.num ? "num" : c.key === "group" ? "label" : null }, c.cell ? c.cell(v, r) : c.show(v));
        })));
      }
      if (to === from) frag.appendChild(el("tr", null, el("td", { colspan: String(cols.length), class: "muted", text: rows.length ? "No job matches." : "No jobs in this report." })));
      tbody.textContent = "";
      tbody.appendChild(frag);
      info.textContent = order.length ? "jobs " + fmtInt(from + 1) + "–" + fmtInt(to) + " of " + fmtInt(order.length) + (order.length < rows.length ? " (of " + fmtInt(rows.length) + ")" : "") : "no jobs";
      pageBox.value = String(st.page + 1);
      pageBox.max = String(nPages());
      pages.textContent = "of " + fmtInt(nPages());
    }
    // the filters
    const sel = (label, options, key) => {
      const s = el("select", { "aria-label": label }, [el("option", { value: "" }, "all " + label)].concat(options.map((o) => { const op = el("option", null, clip(o, 50)); op.value = o; return op; })));
      s.addEventListener("change", () => { st[key] = s.value; st.page = 0; order = null; draw(); });
      return s;
    };
    const statuses = Array.from(new Set(rows.map((r) => text(t.get(r, "status"))))).sort((a, b) => (STATUS.indexOf(a) + 99 * (STATUS.indexOf(a) < 0)) - (STATUS.indexOf(b) + 99 * (STATUS.indexOf(b) < 0)));
    const search = el("input", { type: "search", placeholder: "filter: group, error, worker…", "aria-label": "filter jobs" });
    let qTimer = 0;
    search.addEventListener("input", () => { clearTimeout(qTimer); qTimer = setTimeout(() => { st.q = search.value; st.page = 0; order = null; draw(); }, 150); });
    const size = el("select", { "aria-label": "jobs per page" }, [25, 50, 100, 250].map((n) => { const o = el("option", null, n + " per page"); o.value = String(n); if (n === 50) o.selected = true; return o; }));
    size.addEventListener("change", () => { st.size = parseInt(size.value, 10); st.page = 0; draw(); });
    parent.appendChild(el("div", { class: "controls" }, [many ? sel("sweeps", sweeps, "sweep") : null, sel("statuses", statuses, "status"), search, el("span", { class: "spacer" }), size]));
    const colgroup = el("colgroup", null, cols.map((c) => el("col", { class: "c-" + c.key })));
    parent.appendChild(el("div", { class: "table-wrap" }, el("table", { class: "grid jobs", "data-table": "jobs" }, [colgroup, el("thead", null, el("tr", null, ths)), tbody])));
    parent.appendChild(pager);
    draw();
  }

  // ---------------------------------------------------------------- the science
  const SUMMARY_NAMES = { k_g: "k_g", rho_rate_bulk: "ρ̇/ρ bulk", rho_rate_paper: "ρ̇/ρ paper", rho_rate_flux: "ρ̇/ρ flux", gamma: "γ" };
  const SUMMARY_DOCS = {
    k_g: "growth constant: the slope of ln N(t)", rho_rate_bulk: "density rate: the slope of ln ρ in the bulk",
    rho_rate_paper: "density rate: the slope over the frames taken at a target, as the paper measures it",
    rho_rate_flux: "density rate from the velocity field (sphere only)", gamma: "γ = (ρ̇/2ρ)/k_g, with the bulk rate",
  };
  // a group's label for a narrow column: each dotted key cut to its last two parts
  // ("effects.division.length=6 um" -> "division.length=6 um"); the whole label goes in the title
  const shortLabel = (s) => s.replace(/(^|,\s*)(?:[A-Za-z_][\w-]*\.)+([A-Za-z_][\w-]*\.[A-Za-z_][\w-]*)=/g, "$1$2=");
  const groupNo = (g) => "G" + (groups.indexOf(g) + 1); // the tag that the summary plots' axes show
  const sweepOrder = () => arr(R.sweeps).map((s) => obj(s).name);
  function colourOf(g) { // a group's colour: its place among its sweep's groups
    const same = groups.filter((x) => x.sweep === g.sweep);
    const k = same.indexOf(g);
    return PALETTE[(k < 0 ? 0 : k) % PALETTE.length];
  }

  // ---------------------------------------------------------------- the profiles: a frame at a time
  // Per sweep: a chooser of the frames (the analysis targets: coverage 0.2, 0.4, … or t = … h;
  // the last at first), the groups (click to hide one in every plot of the sweep), and one plot
  // per observable at the chosen frame, the physics first (observableOrder). An area-weighted
  // mean ("S_aw", beside "S") is shown only when its toggle is on.
  const VELOCITY = ["theta_dot", "v_r", "v_x"];
  const E1 = { theta: "tt", r: "rr", x: "xx" }; // the first component's suffix in each geometry
  function observableOrder(name, coord) { // a sort key: S, the velocity, rho_local, pressure, G_*, A_*, sigma_*, the rest
    const aw = /_aw$/.test(name), base = aw ? name.slice(0, -3) : name;
    const m = /^(G|A|sigma)_(.+)$/.exec(base);
    const rank = base === "S" ? 0 : VELOCITY.includes(base) ? 1 : base === "rho_local" ? 2 : base === "pressure" ? 3
      : m ? { G: 4, A: 5, sigma: 6 }[m[1]] : 7;
    return [rank, m && m[2] === E1[coord] ? 0 : 1, base, aw ? 1 : 0];
  }
  function compareKeys(a, b) {
    for (let i = 0; i < a.length; i++) {
      if (a[i] === b[i]) continue;
      return typeof a[i] === "number" ? a[i] - b[i] : a[i] < b[i] ? -1 : 1;
    }
    return 0;
  }
  const KIND_ORDER = ["coverage", "time"];
  function framesOf(profs) { // the sweep's frames, in the chooser's order: [{kind, target, profs}]
    const frames = new Map();
    for (const p of profs) {
      const byTarget = isNum(p.target);
      const kind = byTarget ? (typeof p.target_kind === "string" && p.target_kind ? p.target_kind : "target") : "frame";
      const at = byTarget ? p.target : num(p.frame);
      const k = JSON.stringify([kind, at]);
      if (!frames.has(k)) frames.set(k, { kind: kind, target: at, profs: [] });
      frames.get(k).profs.push(p);
    }
    const kinds = [];
    for (const f of frames.values()) if (!kinds.includes(f.kind)) kinds.push(f.kind);
    const rank = (k) => { const i = KIND_ORDER.indexOf(k); return i < 0 ? KIND_ORDER.length + kinds.indexOf(k) : i; };
    return Array.from(frames.values()).sort((a, b) => (rank(a.kind) - rank(b.kind)) || ((a.target === null ? Infinity : a.target) - (b.target === null ? Infinity : b.target)));
  }
  function decimals(vs) { // the decimals that show every value of vs (at most 4): [0.2, 1] -> 1
    for (let d = 0; d < 4; d++) if (vs.every((v) => !isNum(v) || Math.abs(v * Math.pow(10, d) - Math.round(v * Math.pow(10, d))) < 1e-6 * Math.max(1, Math.abs(v * Math.pow(10, d))))) return d;
    return 4;
  }
  function frameWords(kind, target, d) { // ["coverage", "0.2"], ["t =", "2 h"]
    const v = isNum(target) ? (Math.abs(target) >= 1e5 || (target !== 0 && Math.abs(target) < 1e-3) ? fmt(target, 3) : target.toFixed(d)) : "—";
    if (kind === "time") return ["t =", v + " h"];
    return [clip(kind, 24), v];
  }
  function observablesAt(frame, coord) { // the frame's observables in order: [{name, list, aw}]
    const by = new Map();
    for (const p of frame.profs) { const k = text(p.observable); if (!by.has(k)) by.set(k, []); by.get(k).push(p); }
    const out = Array.from(by.keys()).map((k) => ({ name: k, list: by.get(k), aw: /_aw$/.test(k) && by.has(k.slice(0, -3)) }));
    return out.sort((a, b) => compareKeys(observableOrder(a.name, coord), observableOrder(b.name, coord)));
  }
  const firstText = (list, k) => { for (const p of list) if (typeof p[k] === "string" && p[k] !== "") return p[k]; return ""; };

  function profilePlots(parent) {
    const profs = arr(R.profiles).map(obj).filter((p) => Array.isArray(p.x));
    if (!profs.length) { parent.appendChild(note("No ensemble profiles in this report (none of its groups has finished jobs with analysed frames).")); return; }
    const bySweep = new Map();
    for (const p of profs) { const k = text(p.sweep); if (!bySweep.has(k)) bySweep.set(k, []); bySweep.get(k).push(p); }
    const order = sweepOrder().map(text);
    const rank = (s) => { const i = order.indexOf(s); return i < 0 ? order.length : i; };
    Array.from(bySweep.keys()).sort((a, b) => rank(a) - rank(b)).forEach((s, k) => profileSet(parent, bySweep.get(s), k));
  }
  function profileSet(parent, profs, setNo) {
    const sweep = profs[0].sweep;
    const frames = framesOf(profs);
    const coordName = firstText(profs, "coord") || "coordinate", coordUnit = firstText(profs, "coord_unit");
    const coord = clip(coordName, 24) + (coordUnit ? " (" + clip(coordUnit, 16) + ")" : "");
    // the groups: each a colour, and a key to hide it by
    const gkeys = new Map(); // String(p.group) -> {key, g, colour}
    for (const p of profs) {
      const key = text(p.group);
      if (gkeys.has(key)) continue;
      const g = groupOf(p.sweep, p.group) || { label: "group " + key, sweep: p.sweep };
      gkeys.set(key, { key: key, g: g, colour: colourOf(g), tag: groups.includes(g) ? groupNo(g) : "G?" });
    }
    const st = { frame: frames.length - 1, aw: false, hidden: new Set() };
    const live = []; // this set's plots: {u, body, height, groups: Map key -> [series]}
    const box = el("div", { class: "profile-set", "data-profiles": "" });
    parent.appendChild(box);
    box.appendChild(el("h3", { class: "sub" }, ["Profiles of ", clipped(sweep, 60)]));

    // the frame chooser: the targets of each kind, as buttons
    const bar = el("div", { class: "profile-bar" });
    const chooser = el("div", { class: "frames", role: "group", "aria-label": "frame" });
    const buttons = [];
    const kinds = [];
    for (const f of frames) if (!kinds.includes(f.kind)) kinds.push(f.kind);
    for (const kind of kinds) {
      const mine = frames.filter((f) => f.kind === kind);
      const d = decimals(mine.map((f) => f.target));
      const seg = el("span", { class: "seg-group" }, el("span", { class: "seg-label", text: frameWords(kind, 0, 0)[0] }));
      for (const f of mine) {
        const i = frames.indexOf(f), w = frameWords(kind, f.target, d);
        f.words = w.join(" ");
        const b = el("button", { type: "button", class: "seg", "aria-pressed": "false", title: "the frame at " + w.join(" "), on: { click: () => { if (st.frame !== i) { st.frame = i; draw(); } } } }, w[1]);
        buttons.push(b);
        seg.appendChild(b);
      }
      chooser.appendChild(seg);
    }
    bar.appendChild(chooser);
    const hasAw = frames.some((f) => observablesAt(f, coordName).some((o) => o.aw));
    if (hasAw) {
      const cb = el("input", { type: "checkbox" });
      cb.addEventListener("change", () => { st.aw = cb.checked; draw(); });
      bar.appendChild(el("label", { class: "toggle", title: "also the means weighted by the cells' areas (S_aw beside S, …)" }, [cb, " area-weighted means"]));
    }
    bar.appendChild(el("span", { class: "spacer" }));
    const status = el("span", { class: "muted small frame-note" });
    bar.appendChild(status);
    box.appendChild(bar);

    // the groups' keys: click to hide or show a group in every plot of the sweep
    const anyTheory = profs.some((p) => Array.isArray(obj(p.theory).x));
    const varying = varyingLabels(Array.from(gkeys.values()));
    const keys = el("div", { class: "keys" });
    for (const gk of gkeys.values()) {
      const b = el("button", { type: "button", class: "key", "aria-pressed": "true", title: text(gk.g.label).slice(0, 2000) + " (click to hide or show)" },
        [el("span", { class: "swatch" }), el("span", { class: "strong", text: gk.tag + " " }), clip(varying.get(gk.key) || shortLabel(text(gk.g.label)), 80)]);
      b.firstChild.style.background = gk.colour;
      b.addEventListener("click", () => {
        const show = st.hidden.has(gk.key);
        if (show) st.hidden.delete(gk.key); else st.hidden.add(gk.key);
        b.setAttribute("aria-pressed", show ? "true" : "false");
        for (const p of live) for (const si of p.groups.get(gk.key) || []) p.u.setSeries(si, { show: show });
      });
      keys.appendChild(b);
    }
    box.appendChild(keys);
    let theory = "";
    if (anyTheory) { // the theory's label by group: one when they are all the same
      const by = new Map();
      for (const p of profs) { const th = obj(p.theory); if (Array.isArray(th.x) && !by.has(text(p.group))) by.set(text(p.group), clip(th.label || "theory", 120)); }
      const labels = Array.from(new Set(by.values()));
      theory = "; dashed: " + (labels.length === 1 ? labels[0] : Array.from(gkeys.values()).filter((gk) => by.has(gk.key)).map((gk) => gk.tag + " " + by.get(gk.key)).join(", "));
    }
    box.appendChild(el("p", { class: "caption", text: "Against " + coord + ": each group's mean over its seeds, a band of ± 1 standard error" + theory +
      ". Hover for the values, drag to zoom, double-click to reset; click a group to hide it." }));
    const grid = el("div", { class: "plots three" });
    box.appendChild(grid);

    function draw() {
      for (const p of live.splice(0)) { p.u.destroy(); const i = plots.indexOf(p); if (i >= 0) plots.splice(i, 1); }
      grid.textContent = "";
      buttons.forEach((b, i) => { b.setAttribute("aria-pressed", i === st.frame ? "true" : "false"); b.classList.toggle("on", i === st.frame); });
      const f = frames[st.frame];
      const here = new Set(f.profs.map((p) => text(p.group)));
      const missing = Array.from(gkeys.values()).filter((gk) => !here.has(gk.key)).map((gk) => gk.tag);
      status.textContent = missing.length ? missing.join(", ") + (missing.length > 1 ? " have" : " has") + " no frame at " + f.words : "";
      const obs = observablesAt(f, coordName).filter((o) => st.aw || !o.aw);
      for (const o of obs) {
        const unit = firstText(o.list, "unit"), doc = firstText(o.list, "doc");
        const body = figure("profile", clip(o.name, 40), doc ? clip(doc, 200) : null, grid);
        const fig = body.parentNode, yLabel = clip(o.name, 40) + (unit ? " (" + clip(unit, 16) + ")" : "");
        fig.setAttribute("data-frame", String(st.frame));
        fig.querySelector(".plot-title").title = yLabel; // its unit, as the y axis (a canvas) shows it
        const th = o.list.filter((p) => Array.isArray(obj(p.theory).x));
        if (th.length) {
          const labels = Array.from(new Set(th.map((p) => text(obj(p.theory).label || "theory")))).join("; ");
          fig.firstChild.appendChild(el("span", { class: "theory-key", title: labels.slice(0, 2000), text: "theory" }));
        }
        plot(body, 230, () => profileSpec(o.list, coord, yLabel, gkeys, st.hidden, setNo), (u, spec) => {
          const rec = plots[plots.length - 1];
          rec.groups = spec.groups;
          live.push(rec);
        }, drawn);
      }
      if (!obs.length) grid.appendChild(note("No profile at this frame."));
      drawn = true;
    }
    let drawn = false; // the first draw goes through the page's queue, a redraw is at once
    draw();
  }
  function paramsOf(g) { // a group's swept parameters, {path: value}, or null
    let v = g.params;
    if (typeof v === "string") { try { v = JSON.parse(v); } catch (e) { return null; } }
    return v && typeof v === "object" && !Array.isArray(v) ? v : null;
  }
  function varyingLabels(gks) { // key -> "division.length=4 um": the parameters that differ among the groups (a sweep's set: keys are in every label)
    const out = new Map();
    const ps = gks.map((gk) => paramsOf(gk.g));
    if (gks.length < 2 || ps.some((p) => !p)) return out;
    const val = (v) => (typeof v === "string" ? v : JSON.stringify(v));
    const names = [];
    for (const p of ps) for (const k of Object.keys(p)) if (!names.includes(k)) names.push(k);
    const differ = names.filter((k) => new Set(ps.map((p) => (own(p, k) ? val(p[k]) : "\u0000none"))).size > 1);
    if (!differ.length) return out;
    gks.forEach((gk, i) => out.set(gk.key, shortLabel(differ.map((k) => k + "=" + (own(ps[i], k) ? val(ps[i][k]) : "—")).join(", "))));
    return out;
  }
  function tickValues(u, splits) { return splits.map((v) => (v === 0 ? "0" : Math.abs(v) >= 1e6 || Math.abs(v) < 1e-3 ? Number(v.toPrecision(3)).toExponential().replace("e+", "e") : Math.abs(v) >= 1000 ? INT.format(v) : String(Number(v.toPrecision(4))))); }
  const tickSize = (u, values) => (values ? 14 + 6.6 * Math.max(2, ...values.map((v) => String(v).length)) : 40);
  function profileSpec(list, coordLabel, yLabel, gkeys, hidden, setNo) {
    // x: the union of the groups' (and theories') coordinates; a value a curve lacks is
    // undefined (spanned), a null of its own is a gap
    const xs = new Set();
    for (const p of list) {
      arr(p.x).forEach((v) => isNum(v) && xs.add(v));
      arr(obj(p.theory).x).forEach((v) => isNum(v) && xs.add(v));
    }
    const X = Array.from(xs).sort((a, b) => a - b);
    const at = new Map(X.map((v, i) => [v, i]));
    const data = [X], series = [{ label: coordLabel }];
    const byGroup = new Map(), lines = [];
    const align = (x, y) => { const out = new Array(X.length); arr(x).forEach((v, i) => { if (isNum(v)) out[at.get(v)] = isNum(arr(y)[i]) ? y[i] : null; }); return out; };
    list.forEach((p) => {
      const gk = gkeys.get(text(p.group));
      const c = gk.colour, show = !hidden.has(gk.key);
      const mean = align(p.x, p.mean), sem = align(p.x, p.sem), seeds = Array.isArray(p.seeds) ? align(p.x, p.seeds) : null;
      const line = { gk: gk, si: data.length, sem: sem, seeds: seeds, n: isNum(p.seeds) ? p.seeds : null, th: null, thLabel: null };
      data.push(mean);
      series.push({ label: gk.tag, stroke: c, width: 1.8, fill: alpha(c, 0.16), spanGaps: false, show: show, paths: bandPaths(sem), points: { size: 4, fill: c } });
      const th = obj(p.theory);
      if (Array.isArray(th.x) && arr(th.y).length) {
        data.push(align(th.x, th.y));
        line.th = data.length - 1;
        line.thLabel = clip(th.label || "theory", 80);
        series.push({ label: "theory " + gk.tag, stroke: c, width: 1.4, dash: [6, 4], spanGaps: false, show: show, points: { show: false } });
      }
      byGroup.set(gk.key, (byGroup.get(gk.key) || []).concat(line.th === null ? [line.si] : [line.si, line.th]));
      lines.push(line);
    });
    const own = (si) => { const o = []; data[si].forEach((v, j) => { if (v !== undefined) o.push(j); }); return o; };
    const nearest = (idx, x) => { // of a curve's own points (idx, ascending), the nearest to x
      let lo = 0, hi = idx.length - 1;
      if (hi < 0) return -1;
      while (lo < hi) { const m = (lo + hi) >> 1; if (X[idx[m]] < x) lo = m + 1; else hi = m; }
      return lo > 0 && Math.abs(X[idx[lo - 1]] - x) <= Math.abs(X[idx[lo]] - x) ? idx[lo - 1] : idx[lo];
    };
    for (const ln of lines) { ln.own = own(ln.si); ln.thOwn = ln.th === null ? [] : own(ln.th); }
    const tip = hoverTip((u) => {
      const c = u.cursor.idx;
      if (c === null || c === undefined) return null;
      const rows = [el("div", { class: "strong", text: coordLabel + " = " + fmt(X[c], 4) })];
      for (const ln of lines) {
        if (!u.series[ln.si].show) continue;
        const i = nearest(ln.own, X[c]);
        const v = i < 0 ? null : data[ln.si][i], n = i < 0 ? null : ln.seeds ? ln.seeds[i] : ln.n;
        const sw = el("span", { class: "swatch" });
        sw.style.background = ln.gk.colour;
        rows.push(el("div", null, [sw, ln.gk.tag + " ", isNum(v) ? fmt(v, 3) + " ± " + fmt(ln.sem[i], 2) : "—",
          isNum(v) && isNum(n) ? el("span", { class: "muted", text: " (" + fmtInt(n) + " seed" + (n === 1 ? "" : "s") + ")" }) : null]));
        const j = nearest(ln.thOwn, X[c]);
        if (j >= 0 && isNum(data[ln.th][j])) rows.push(el("div", { class: "muted", title: ln.thLabel, text: "   theory " + fmt(data[ln.th][j], 3) }));
      }
      return rows;
    }, true);
    return {
      data: data,
      groups: byGroup,
      opts: {
        scales: { x: { time: false } },
        axes: [axis({ label: coordLabel, size: 36, labelSize: 20, values: tickValues }), axis({ label: yLabel, size: tickSize, labelSize: 22, values: tickValues })],
        series: series,
        cursor: { drag: { x: true, y: false }, points: { size: 6 }, sync: { key: "colony-profiles-" + setNo } },
        legend: { show: false },
        hooks: { ready: [tip.ready], setCursor: [tip.setCursor] },
      },
    };
  }
  const linear = () => uPlot.paths.linear();
  function bandPaths(sem) { // the mean's line, and a fill of mean ± sem made of its runs without a gap
    const line = linear();
    return (u, si, i0, i1) => {
      const p = line(u, si, i0, i1);
      const xs = u.data[0], ys = u.data[si];
      const band = new Path2D();
      let run = [];
      const flush = () => {
        if (run.length > 1) {
          run.forEach((i, k) => { const x = u.valToPos(xs[i], "x", true), y = u.valToPos(ys[i] + sem[i], "y", true); k ? band.lineTo(x, y) : band.moveTo(x, y); });
          for (let k = run.length - 1; k >= 0; k--) { const i = run[k]; band.lineTo(u.valToPos(xs[i], "x", true), u.valToPos(ys[i] - sem[i], "y", true)); }
          band.closePath();
        }
        run = [];
      };
      for (let i = i0; i <= i1; i++) {
        const y = ys[i];
        if (y === undefined) continue;
        if (y === null || !isNum(sem[i])) { flush(); continue; }
        run.push(i);
      }
      flush();
      p.fill = band;
      return p;
    };
  }

  function summaryKeys() {
    const keys = Object.keys(obj(R.summary_units));
    for (const g of groups) for (const k of Object.keys(obj(g.summaries))) if (!keys.includes(k)) keys.push(k);
    return keys;
  }
  const unitOf = (k) => { const u = obj(R.summary_units); return own(u, k) && u[k] ? text(u[k]) : ""; };
  function summariesTable(parent) {
    if (!groups.length) { parent.appendChild(note("No groups in this report.")); return; }
    const keys = summaryKeys();
    const many = new Set(groups.map((g) => g.sweep)).size > 1;
    const head = ["", many ? "Sweep" : null, "Group", "Done"].filter((h) => h !== null).map((h) => el("th", { class: h === "Done" ? "num" : null, text: h }))
      .concat(keys.map((k) => el("th", { class: "num", title: SUMMARY_DOCS[k] || k }, [clip(SUMMARY_NAMES[k] || k, 30), unitOf(k) ? el("span", { class: "unit", text: " (" + clip(unitOf(k), 12) + ")" }) : null])));
    const tbody = el("tbody");
    for (const g of groups) {
      const s = obj(g.summaries);
      tbody.appendChild(el("tr", null, [
        el("td", { class: "tag" }, [el("span", { class: "swatch" }), groupNo(g)]),
        many ? el("td", null, clipped(g.sweep, 30)) : null,
        el("td", null, clipped(g.label, 90)),
        el("td", { class: "num", text: fmtInt(num(g.done)) + " / " + fmtInt(num(g.jobs)) }),
      ].concat(keys.map((k) => {
        const x = obj(s[k]);
        if (!isNum(x.mean)) return el("td", { class: "num muted", text: "—" });
        return el("td", { class: "num", title: "sd " + fmt(num(x.std), 3) + ", n " + fmtInt(num(x.n)) }, [
          el("div", null, [fmt(x.mean, 3), el("span", { class: "pm", text: " ± " + fmt(num(x.sem), 2) })]),
          el("div", { class: "spread", text: "(" + fmtInt(num(x.n)) + ") sd " + fmt(num(x.std), 2) })]);
      }))));
      const sw = tbody.lastChild.querySelector(".swatch");
      sw.style.background = colourOf(g);
    }
    parent.appendChild(el("p", { class: "caption", text: "Mean ± standard error over the group's finished jobs (n); sd: their standard deviation. Hover a header for its definition; the plots below show each job's value by group (G1, G2, …) with the mean ± 1 SE." }));
    parent.appendChild(el("div", { class: "table-wrap" }, el("table", { class: "grid summaries", "data-table": "summaries" }, [el("thead", null, el("tr", null, head)), tbody])));
  }

  function summaryPlots(parent) {
    const keys = summaryKeys();
    const grid = el("div", { class: "plots three" });
    const order = sweepOrder();
    let drawn = 0;
    for (const k of keys) {
      const gs = groups.filter((g) => { const s = obj(obj(g.summaries)[k]); return isNum(s.mean) || arr(s.values).some(isNum); });
      if (!gs.length) continue;
      drawn++;
      const sw = Array.from(new Set(gs.map((g) => g.sweep))).sort((a, b) => order.indexOf(a) - order.indexOf(b));
      const body = figure("summary", (SUMMARY_NAMES[k] || clip(k, 30)) + (unitOf(k) ? " (" + clip(unitOf(k), 12) + ")" : ""), SUMMARY_DOCS[k] || "per group: each job, and the mean ± 1 SE", grid);
      plot(body, 240, () => summarySpec(k, gs, sw));
    }
    if (drawn) parent.appendChild(grid);
  }
  function summarySpec(k, gs, sw) {
    const pts = []; // [x, y, series]
    gs.forEach((g, gi) => {
      const s = obj(obj(g.summaries)[k]);
      const vals = arr(s.values).filter(isNum);
      vals.forEach((v, j) => pts.push([gi + (vals.length > 1 ? ((j * 0.6180339887) % 1 - 0.5) * 0.44 : 0) + 1e-9 * j, v, 1 + sw.indexOf(g.sweep)]));
      if (isNum(s.mean)) pts.push([gi, s.mean, 0, num(s.sem), g]);
    });
    pts.sort((a, b) => a[0] - b[0]);
    const n = sw.length;
    const X = pts.map((p) => p[0]);
    const data = [X];
    for (let s = 1; s <= n; s++) data.push(pts.map((p) => (p[2] === s ? p[1] : null)));
    const meanY = pts.map((p) => (p[2] === 0 ? p[1] : null)), semY = pts.map((p) => (p[2] === 0 ? p[3] : null));
    data.push(meanY);
    const G = gs.length;
    const whiskers = (u, si, i0, i1) => {
      const path = new Path2D();
      const half = Math.min(14, Math.abs(u.valToPos(0.22, "x", true) - u.valToPos(0, "x", true)));
      for (let i = i0; i <= i1; i++) {
        if (meanY[i] === null) continue;
        const x = u.valToPos(X[i], "x", true), y = u.valToPos(meanY[i], "y", true);
        path.moveTo(x - half, y); path.lineTo(x + half, y);
        if (isNum(semY[i])) {
          const a = u.valToPos(meanY[i] + semY[i], "y", true), b = u.valToPos(meanY[i] - semY[i], "y", true);
          path.moveTo(x, a); path.lineTo(x, b); path.moveTo(x - half / 2, a); path.lineTo(x + half / 2, a); path.moveTo(x - half / 2, b); path.lineTo(x + half / 2, b);
        }
      }
      return { stroke: path, fill: null, clip: null, flags: 0 };
    };
    const groupAt = (v) => gs[Math.max(0, Math.min(G - 1, Math.round(v)))];
    const series = [{ label: "group", value: (u, v) => (v === null || v === undefined ? "—" : groupNo(groupAt(v)) + " " + clip(groupAt(v).label, 60)) }];
    sw.forEach((s, i) => series.push({ label: n > 1 ? clip(s, 30) + ": jobs" : "jobs", stroke: alpha(PALETTE[i % PALETTE.length], 0.85), fill: alpha(PALETTE[i % PALETTE.length], 0.45), width: 1, paths: () => null, points: { show: true, size: 6, width: 1 }, value: (u, v) => fmt(v, 3) }));
    series.push({ label: "mean ± SE", stroke: "#1f2430", width: 1.6, paths: whiskers, points: { show: false }, value: (u, v, si, i) => (v === null || v === undefined ? "—" : fmt(v, 3) + " ± " + fmt(semY[i], 2)) });
    const every = Math.max(1, Math.ceil(G / 10));
    return {
      data: data,
      opts: {
        scales: { x: { time: false, range: [-0.6, G - 0.4] } },
        axes: [axis({ splits: () => { const s = []; for (let i = 0; i < G; i += every) s.push(i); return s; }, values: (u, s) => s.map((v) => groupNo(gs[v])), grid: { show: false } }),
          axis({ size: 54 })],
        series: series,
        cursor: { drag: { x: false, y: false }, points: { size: 8 } },
        legend: { show: true, live: true },
      },
    };
  }

  function renders(parent) {
    const ok = (p) => typeof p === "string" && p !== "" && !/^[A-Za-z][A-Za-z0-9+.-]*:/.test(p) && !/^[/\\]/.test(p) && !p.split(/[/\\]/).includes("..") && !/[\u0000-\u001f\\?#]/.test(p);
    const gs = groups.filter((g) => g.render !== null && g.render !== undefined);
    const good = gs.filter((g) => ok(g.render));
    if (!good.length) { parent.appendChild(note(gs.length ? "No picture could be shown." : "No rendered pictures in this report.")); }
    else {
      const gal = el("div", { class: "gallery" });
      for (const g of good) {
        const img = el("img", { alt: "rendered colony: " + clip(g.label, 200), decoding: "async", width: "240", height: "240" });
        img.src = g.render.split("/").map(encodeURIComponent).join("/");
        gal.appendChild(el("figure", { class: "render", "data-render": "" }, [img,
          el("figcaption", null, [el("div", null, clipped(g.label, 90)), el("div", { class: "muted small", text: clip(g.sweep, 40) + (g.render_job !== null && g.render_job !== undefined ? " · job " + clip(g.render_job, 20) : "") })])]));
      }
      parent.appendChild(gal);
    }
    if (gs.length > good.length) parent.appendChild(note((gs.length - good.length) + " picture path" + (gs.length - good.length > 1 ? "s were" : " was") + " not inside the report's folder and " + (gs.length - good.length > 1 ? "were" : "was") + " left out.", "warn"));
  }

  // ---------------------------------------------------------------- the page
  function section(id, title, intro) {
    const s = el("section", { id: id, class: "section" }, [el("h2", { text: title }), intro ? el("p", { class: "intro", text: intro }) : null]);
    main.appendChild(s);
    return s;
  }
  function build() {
    document.getElementById("loading").remove();
    header();
    const run = section("run", "The run", "How the sweeps ran: jobs by status, the time each took and what is left, every worker's attempts, and how long, fast and large the jobs were.");
    const sci = section("science", "The science", "Each sweep's slice profiles at the frame you choose, then each group's summaries and, where rendered, a picture of one of its colonies.");
    const jobs = section("jobs", "Jobs", "Every job of the sweeps. Click a column to sort by it, an error to read it whole.");
    const part = (name, f) => queue.push(() => { try { f(); } catch (e) { failed(name, e); } });
    part("sweeps", () => sweepsTable(run));
    part("timeline", () => timelinePlot(run));
    part("histograms", () => histograms(run));
    part("profiles", () => profilePlots(sci));
    part("summaries", () => { sci.appendChild(el("h3", { class: "sub", text: "Per-group summaries" })); summariesTable(sci); });
    part("summary plots", () => summaryPlots(sci));
    part("pictures", () => { sci.appendChild(el("h3", { class: "sub", text: "Pictures" })); renders(sci); });
    part("jobs", () => jobsTable(jobs));
  }

  if (R !== RAW) {
    const l = document.getElementById("loading");
    l.className = "banner error";
    l.textContent = "No report data: data.js is missing next to this page or did not set window.COLONY_REPORT.";
    window.__reportError = "data: window.COLONY_REPORT is not set";
    console.error("colony report: " + window.__reportError);
    ready();
    window.__reportDone = true;
    return;
  }
  if (typeof uPlot !== "function") failed("uPlot", "vendor/uPlot.iife.min.js did not load");
  try { build(); } catch (e) { failed("page", e); }
  drain();
})();
