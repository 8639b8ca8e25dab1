#!/usr/bin/python3
"""A made-up `colony report` data.js (format 1), for testing the page in a
browser without running a sweep; and, from any data.js, the numbers of plots
and tables the page should show.

    fixture.py --jobs N [--sweeps K] [--failures] [--hostile] [--seed S] --out DIR
        writes DIR/data.js and DIR/render/*.png (the page's assets are not copied)
    fixture.py --expect DIR/data.js
        prints, as JSON, what the page should hold: {"plots": {kind: n},
        "tables": {kind: n}, "renders": n, "jobs": n, "profile_sets": [{"sweep", "frames",
        "default", "shown": [observables by frame], "all": [with the area-weighted]}]}

The page's rules that --expect follows (src/view/report/report.js):
  tables   sweeps: 1; jobs: 1; summaries: 1 when there are groups
  plots    timeline: 1 when the timeline has a row with a start; histogram: one per job
           metric (wall_s, cell_steps_per_s, peak_rss_mb) with a finite value;
           profile: per sweep, one per observable at the frame chosen at first (its last: frames
           are keyed by target_kind and target, coverage before time, each ascending), less
           the area-weighted "X_aw" of an "X" there (shown only when their toggle is on);
           summary: one per summary quantity with a finite value in a group
  renders  one picture per group whose render is a relative path inside the
           report folder (no scheme, no "..", not absolute)
Standard library only.
"""
import argparse
import datetime as dt
import json
import math
import os
import random
import re
import struct
import sys
import zlib

HOSTILE = {
    "error": '<img src=x onerror="window.__pwned=1">',
    "label": "<script>window.__pwned=2</script> l_d=6 um",
    "worker": 'node"><svg onload="window.__pwned=3">:17',
    "sweep": "hostile<b>sweep</b>",
    "version": "colony 0.9.0 (<script>window.__pwned=4</script>)",
    "path": '/data/"><iframe src="javascript:window.__pwned=5"></iframe>/colony.db',
    "observable": "S<svg/onload=window.__pwned=6>",
    "theory": "theory <a href='http://example.com/'>link</a>",
    "control": "tab\there, escape \x1b[31mred\x1b[0m, bell \x07, del \x7f, line\u2028sep",
    "unit": "<i>um</i>",
    "summary": "<img src=x onerror=alert(9)>",
    "target_kind": "coverage\u0000<u>",
    "doc": 'order <img src=x onerror="window.__pwned=8"> & more',
}
LONG_ERROR = "numerical failure: non-finite position at step 41237, cell 118: " + "x&<>\"'" * 820  # about 5,000 characters
OBSERVABLES = {  # name: (unit, what it is), as colony describes them
    "S": ("", "nematic order S = cos 2 alpha"),
    "theta_dot": ("1/h", "velocity along e1 (on a sphere theta_dot = v.theta-hat / R)"),
    "v_x": ("um/h", "velocity along e1"),
    "rho_local": ("", "local density: the area the cells cover over the slice's area"),
    "pressure": ("Pa", "pressure p = (sigma11 + sigma22)/2"),
    "G_tt": ("1/h", "growth strain element G11 = g/(l + d0) cos^2 alpha"),
    "G_pp": ("1/h", "growth strain element G22 = g/(l + d0) sin^2 alpha"),
    "sigma_xx": ("Pa", "virial stress along e1, -W11/a (compression positive)"),
    "sigma_yy": ("Pa", "virial stress along e2, -W22/a (compression positive)"),
}
METRICS = ("wall_s", "cell_steps_per_s", "peak_rss_mb")
SUMMARY_UNITS = {"k_g": "1/h", "rho_rate_bulk": "1/h", "rho_rate_paper": "1/h", "rho_rate_flux": "1/h", "gamma": ""}
JOB_COLUMNS = ["id", "sweep", "group", "seed", "status", "attempts", "resumes", "wall_s", "cell_steps",
               "cell_steps_per_s", "peak_rss_mb", "cells", "sim_time", "warnings", "error", "worker", "started", "finished"]


def iso(t):
    return dt.datetime.fromtimestamp(t, dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def sig(x, n=5):
    """x to n significant digits (what keeps data.js small)."""
    if x is None or x == 0 or not math.isfinite(x):
        return x
    return round(x, n - 1 - int(math.floor(math.log10(abs(x)))))


def png(path, rnd, w=192, h=192):
    """A small picture: a colony of coloured capsules on a sphere's disc, in an RGB PNG."""
    px = bytearray(b"\xff" * (w * h * 3))
    cx, cy, r = w / 2, h / 2, w * 0.42
    shade = [[0.0] * w for _ in range(h)]
    for y in range(h):
        for x in range(w):
            d2 = (x - cx) ** 2 + (y - cy) ** 2
            if d2 <= r * r:
                shade[y][x] = s = 0.55 + 0.45 * math.sqrt(1 - d2 / (r * r))
                px[(y * w + x) * 3:(y * w + x) * 3 + 3] = bytes((int(40 * s), int(46 * s), int(60 * s)))
    for _ in range(90):  # capsules: half-length 6 px, radius 3 px
        ax, ay = cx + rnd.uniform(-r, r) * 0.8, cy + rnd.uniform(-r, r) * 0.8
        ang, g = rnd.uniform(0, math.pi), rnd.random()
        for y in range(max(0, int(ay) - 10), min(h, int(ay) + 11)):
            for x in range(max(0, int(ax) - 10), min(w, int(ax) + 11)):
                s = shade[y][x]
                u, v = x - ax, y - ay
                a = max(0.0, abs(u * math.cos(ang) + v * math.sin(ang)) - 6)
                b = -u * math.sin(ang) + v * math.cos(ang)
                if s and a * a + b * b < 9:
                    px[(y * w + x) * 3:(y * w + x) * 3 + 3] = bytes((int((60 + 180 * g) * s), int((120 + 60 * (1 - g)) * s), int((200 - 150 * g) * s)))
    raw = b"".join(b"\0" + bytes(px[y * w * 3:(y + 1) * w * 3]) for y in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def make(n_jobs, n_sweeps, failures, hostile, seed, outdir, slurm=False):
    rnd = random.Random(seed)
    t0 = 1798509600.0  # 2026-12-29T02:00:00Z; the report is made when the last attempt has run a while
    n_sweeps = max(1, min(n_sweeps, n_jobs or 1))
    sweeps, groups, jobs, timeline, profiles = [], [], [], [], []
    os.makedirs(os.path.join(outdir, "render"), exist_ok=True)
    # split the jobs among the sweeps, then each sweep's among its groups (l_d x growth rate)
    per_sweep = [n_jobs // n_sweeps + (1 if k < n_jobs % n_sweeps else 0) for k in range(n_sweeps)]
    workers = max(2, min(48, int(round(math.sqrt(max(1, n_jobs)) / 2))))
    worker_names = ["node%d:%d" % (1 + k // 8, 20000 + 37 * k) for k in range(workers)]
    if hostile:
        worker_names[1] = HOSTILE["worker"]
    free = [t0 + rnd.uniform(0, 20) for _ in worker_names]  # when each worker is free
    # a worker's name: one per process of `colony run -j`, or (Slurm) one per array task, so per attempt
    wname = (lambda w: "cn%03d:%d" % (1 + w % 64, 40000 + len(timeline))) if slurm else (lambda w: worker_names[w])
    job_id = 0
    deferred = []  # (index in jobs, job id, index in timeline) of the running attempts
    for s in range(n_sweeps):
        name = ["sphere-paper", "flat-channel", "accuracy"][s % 3] + ("" if s < 3 else "-%d" % s)
        if hostile and s == 1:
            name = HOSTILE["sweep"]
        n = per_sweep[s]
        lds = [3, 6] if n < 200 else [3, 4, 5, 6, 8]
        rates = [1.5, 3.0] if n >= 12 else [3.0]
        combos = [(ld, g) for ld in lds for g in rates]
        combos = combos[:max(1, min(len(combos), n // 3 or 1))]
        seeds_per = [n // len(combos) + (1 if k < n % len(combos) else 0) for k in range(len(combos))]
        first_group = len(groups)
        counts = {"pending": 0, "running": 0, "interrupted": 0, "done": 0, "failed": 0}
        for gi, ((ld, g), ns) in enumerate(zip(combos, seeds_per)):
            label = "effects.division.length=%g um, effects.growth.rate=%g um/h" % (ld, g)
            if hostile and s == 0 and gi == 0:
                label = HOSTILE["label"]
            k_g = 2 * math.log(2) * g / (ld + 1.0) * 0.94
            grp = {"sweep": name, "index": gi, "label": label,
                   "params": {"effects.division.length": "%g um" % ld, "effects.growth.rate": "%g um/h" % g},
                   "jobs": ns, "done": 0, "render": None, "render_job": None, "summaries": {}}
            groups.append(grp)
            vals = {k: [] for k in SUMMARY_UNITS}
            for si in range(ns):
                job_id += 1
                status = "done"
                if failures:
                    u = rnd.random()
                    status = ("failed" if u < 0.06 else "interrupted" if u < 0.11 else
                              "running" if u < 0.15 else "pending" if u < 0.25 else "done")
                if job_id == 1:
                    status = "failed" if (failures or hostile) else "done"
                if status == "running" and len(deferred) >= workers - 1:  # no worker left to run it
                    status = "pending"
                size = 1.0 + 0.25 * (ld - 3)
                wall = sig(rnd.lognormvariate(math.log(40 * size * 3 / g), 0.25), 4)
                rate = sig(rnd.gauss(8.5e6, 0.8e6) / (1 + 0.05 * (ld - 3)), 4)
                rss = sig(30 + 12 * size + rnd.gauss(0, 2.5), 4)
                attempts, resumes, outcomes = 1, 0, []
                if status == "pending":
                    attempts, wall, rate, rss = 0, None, None, None
                elif status == "interrupted":
                    outcomes = ["interrupted"]
                elif status == "failed":
                    outcomes = ["failed"] if rnd.random() < 0.7 else ["interrupted", "failed"]
                elif status == "running":
                    outcomes = ["running"]
                else:
                    outcomes = ["done"] if rnd.random() < 0.92 else ["interrupted", "done"]
                attempts = len(outcomes)
                resumes = outcomes.count("interrupted") if status != "interrupted" else 0
                # the attempts on the timeline: each on the first free worker
                total = wall or 0
                started = finished = None
                worker = None
                for a, oc in enumerate(outcomes):
                    if oc == "running":  # started once everything else has: see below
                        deferred.append((len(jobs), job_id, len(timeline)))
                        timeline.append([job_id, None, None, None, oc])
                        continue
                    w = min(range(workers), key=lambda i: free[i])
                    dur = total * (0.4 if oc == "interrupted" else 1.0 if a == 0 else 0.6)
                    if oc == "failed":
                        dur *= rnd.uniform(0.05, 0.8)
                    st = free[w] + rnd.uniform(0.05, 0.6)
                    en = st + dur
                    free[w] = en
                    worker = wname(w)
                    timeline.append([job_id, worker, sig(st - t0, 7), sig(en - t0, 7), oc])
                    started = started or st
                    finished = en if oc in ("done", "failed") else None
                cells = None if status != "done" else int(200 * size * rnd.uniform(0.9, 1.1))
                err = None
                if status == "failed":
                    err = rnd.choice(["numerical failure: non-finite position at step %d, cell %d" % (rnd.randint(1e3, 9e4), rnd.randint(1, 400)),
                                      "guard: overlap 0.41 um past guards.max_overlap at step %d" % rnd.randint(1e3, 9e4)])
                if hostile and job_id == 1:
                    err = HOSTILE["error"]
                elif hostile and job_id == 2:
                    err = HOSTILE["control"]
                elif hostile and job_id == 3:
                    err = LONG_ERROR
                warnings = 0 if rnd.random() < 0.9 else rnd.randint(1, 3)
                jobs.append([job_id, name, first_group + gi, 1000 + si, status, attempts, resumes,
                             wall if status in ("done", "failed") else None if status == "pending" else sig(total * 0.5, 4),
                             None if wall is None else sig(wall * rate, 4), rate, None if (status == "done" and rnd.random() < 0.03) else rss,
                             cells, None if cells is None else sig(rnd.uniform(5.5, 6.5), 4), warnings, err, worker,
                             None if started is None else iso(started), None if finished is None else iso(finished)])
                counts[status] += 1
                if status == "done":
                    grp["done"] += 1
                    kg = k_g * rnd.gauss(1, 0.04)
                    rb = 0.55 * kg * rnd.gauss(1, 0.08)
                    vals["k_g"].append(sig(kg))
                    vals["rho_rate_bulk"].append(sig(rb))
                    vals["rho_rate_paper"].append(sig(rb * rnd.gauss(1.05, 0.05)))
                    if s != 1:  # the flat sweep has no flux estimator
                        vals["rho_rate_flux"].append(sig(rb * rnd.gauss(0.95, 0.06)))
                    vals["gamma"].append(sig(rb / (2 * kg)))
            for k, v in vals.items():
                m = len(v)
                if m == 0:
                    continue
                mean = sum(v) / m
                std = math.sqrt(sum((x - mean) ** 2 for x in v) / (m - 1)) if m > 1 else None
                grp["summaries"][k] = {"n": m, "mean": sig(mean), "std": sig(std), "sem": sig(std / math.sqrt(m)) if std is not None else None, "values": v}
            if grp["done"] and (gi % 3 != 2):
                rel = "render/%s-%d.png" % (re.sub(r"[^A-Za-z0-9_-]", "_", name), gi)
                png(os.path.join(outdir, rel), rnd)
                grp["render"] = rel
                grp["render_job"] = next(j[0] for j in jobs if j[2] == first_group + gi and j[4] == "done")
            # the profiles, in the order colony writes them (by name): a sphere's at three
            # coverages (the second group does not reach the last), a channel's at two times
            if grp["done"] == 0:
                continue
            if s != 1:
                frames = [(0, 0.5), (1, 0.75)] + ([] if gi == 1 else [(2, 1.0)])
                kind, obs = "coverage", ["G_pp", "G_tt", "S", "S_aw", "pressure", "rho_local", "theta_dot", "theta_dot_aw"]
            else:
                frames, kind, obs = [(0, 2.0), (1, 4.0)], "time", ["S", "sigma_xx", "sigma_yy", "v_x"]
            for frame, target in frames:
                for o in obs:
                    nsl = 36 if s != 1 else 24
                    if s == 1:
                        xs = [sig(2.0 * (i + 0.5), 4) for i in range(nsl)]
                        coord, unit = "x", HOSTILE["unit"] if hostile else "um"
                    else:
                        xs = [sig(math.pi * (i + 0.5) / nsl, 4) for i in range(nsl)]
                        coord, unit = "theta", "rad"
                    base = o[:-3] if o.endswith("_aw") else o
                    amp = {"S": 0.35 + 0.05 * ld, "pressure": 4e4, "rho_local": 0.2}.get(base, k_g * 0.6) * (1 + 0.3 * frame)
                    mean, sem, seeds = [], [], []
                    for i, x in enumerate(xs):
                        edge = (x / xs[-1]) * target / (1.0 if s != 1 else 4.0)
                        if edge > 0.97 and i > nsl * 0.8 and base == "theta_dot":
                            mean.append(None); sem.append(None); seeds.append(0)
                            continue
                        shape = math.sin(math.pi * edge) * (1 if base != "theta_dot" else math.tan(min(x, 3.0) / 2) * 0.3)
                        mean.append(sig(amp * shape * (0.97 if o != base else 1) + amp * rnd.gauss(0, 0.02), 4))
                        sem.append(sig(abs(amp) * (abs(rnd.gauss(0.03, 0.008)) + 0.01), 3))
                        seeds.append(grp["done"])
                    theory = None
                    if o == "S" and s != 1:
                        tx = [sig(math.pi * i / 90, 4) for i in range(91)]
                        theory = {"x": tx, "y": [sig(amp * 1.05 * math.sin(math.pi * (x / xs[-1]) * target), 4) for x in tx],
                                  "label": HOSTILE["theory"] if hostile else "strain-element prediction"}
                    unit_o, doc = OBSERVABLES[base]
                    if o != base:
                        doc += " (area-weighted mean)"
                    if hostile and o == "S" and s == 1:
                        doc = HOSTILE["doc"]
                    profiles.append({"sweep": name, "group": first_group + gi, "frame": frame, "target": target,
                                     "target_kind": HOSTILE["target_kind"] if (hostile and s == 1) else kind,
                                     "observable": HOSTILE["observable"] if (hostile and o == "theta_dot") else o,
                                     "unit": unit_o, "doc": doc,
                                     "coord": coord, "coord_unit": unit, "x": xs, "mean": mean, "sem": sem, "seeds": seeds,
                                     "theory": theory})
        sweeps.append({"name": name, "file": "jobs/%s.yaml" % name, "created": iso(t0 - 600), "counts": counts, "workers": workers})
    # the running attempts: each on a worker of its own once it is free, until now
    for k, (ji, jid, ti) in enumerate(sorted(deferred, key=lambda d: d[1])):
        w = min(range(workers), key=lambda i: free[i])
        st = free[w] + rnd.uniform(0.05, 0.6)
        free[w] = float("inf") if k < workers - 1 else free[w]
        name = wname(w)
        timeline[ti][1:4] = [name, sig(st - t0, 7), None]
        jobs[ji][15], jobs[ji][16] = name, iso(st)
    now = max([t0 + 60] + [t0 + r[3] for r in timeline if r[3] is not None] + [t0 + r[2] + 30 for r in timeline if r[2] is not None]) + 20
    for r in timeline:
        if r[4] == "running":
            r[3] = sig(now - t0, 7)
    sweep_of = {j[0]: j[1] for j in jobs}
    for sw in sweeps:
        mine = [r for r in timeline if sweep_of[r[0]] == sw["name"]]
        c = sw["counts"]
        left = c["pending"] + c["running"] + c["interrupted"]
        st, en = (min(r[2] for r in mine), max(r[3] for r in mine)) if mine else (None, None)
        sw.update({"started": iso(t0 + st) if mine else None, "finished": iso(t0 + en) if mine and left == 0 else None,
                   "span_s": sig(en - st, 6) if mine else None, "cpu_s": sig(sum(r[3] - r[2] for r in mine), 6),
                   "remaining_s": sig(left * 120.0 / workers, 4) if left else (None if c["done"] == 0 else 0.0)})
    report = {
        "format": 1,
        "colony": HOSTILE["version"] if hostile else "colony 0.9.0 (abc1234)",
        "generated": iso(now),
        "database": {"path": HOSTILE["path"] if hostile else "/home/lab/runs/colony.db", "modified": iso(now - 12), "age_s": 12.0},
        "sweeps": sweeps,
        "jobs": {"columns": JOB_COLUMNS, "rows": jobs},
        "timeline": {"t0": iso(t0), "columns": ["job", "worker", "start_s", "end_s", "outcome"], "rows": timeline},
        "groups": groups,
        "summary_units": SUMMARY_UNITS,
        "profiles": profiles,
    }
    if hostile:  # a summary of a name and unit made to look like markup, in two groups
        report["summary_units"] = dict(SUMMARY_UNITS, **{HOSTILE["summary"]: "1/h<b>"})
        for g in groups[:2]:
            g["summaries"][HOSTILE["summary"]] = {"n": 2, "mean": 0.5, "std": 0.1, "sem": 0.07, "values": [0.43, 0.57]}
    if hostile:  # renders the page must refuse: another scheme, an absolute path, a way out of the folder
        bad = ["http://example.com/x.png", "/etc/x.png", "../outside.png", "javascript:window.__pwned=7"]
        for g, b in zip([g for g in groups if g["render"] is None and g["done"]] + groups[1:], bad):
            g["render"] = b
    with open(os.path.join(outdir, "data.js"), "w", encoding="utf-8") as f:
        f.write("window.COLONY_REPORT = ")
        json.dump(report, f, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
        f.write(";\n")
    return report


def load(path):
    """The report object of a data.js."""
    text = open(path, encoding="utf-8").read()
    m = re.match(r"\s*window\.COLONY_REPORT\s*=\s*", text)
    if not m:
        raise SystemExit("%s: does not start with window.COLONY_REPORT =" % path)
    return json.loads(text[m.end():].rstrip().rstrip(";"))


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def render_ok(p):
    return (isinstance(p, str) and p != "" and not re.match(r"^[A-Za-z][A-Za-z0-9+.-]*:", p) and not p.startswith(("/", "\\"))
            and ".." not in re.split(r"[/\\]", p) and not re.search(r"[\x00-\x1f\\?#]", p))


def expect_table(r):
    """The jobs table: {"rows": [...], column name: its index}."""
    cols = r.get("jobs", {}).get("columns", [])
    t = {c: i for i, c in reversed(list(enumerate(cols)))}
    t["rows"] = r.get("jobs", {}).get("rows", [])
    return t


def expect(r):
    cols = r.get("jobs", {}).get("columns", [])
    rows = r.get("jobs", {}).get("rows", [])
    groups = r.get("groups") or []
    tl = r.get("timeline", {})
    start = (tl.get("columns") or []).index("start_s") if "start_s" in (tl.get("columns") or []) else None
    plots = {"timeline": 1 if start is not None and any(finite(row[start]) for row in tl.get("rows") or []) else 0}
    plots["histogram"] = sum(1 for m in METRICS if m in cols and any(finite(row[cols.index(m)]) for row in rows))
    sets = expect_profiles(r)
    plots["profile"] = sum(len(x["shown"][x["default"]]) for x in sets)
    keys = list(r.get("summary_units") or {})
    for g in groups:
        keys += [k for k in (g.get("summaries") or {}) if k not in keys]
    plots["summary"] = sum(1 for k in keys if any(finite(v) for g in groups for s in [(g.get("summaries") or {}).get(k) or {}]
                                                  for v in list(s.get("values") or []) + [s.get("mean")]))
    tables = {"sweeps": 1, "jobs": 1, "summaries": 1 if groups else 0}
    return {"plots": plots, "tables": tables, "renders": sum(1 for g in groups if render_ok(g.get("render"))),
            "jobs": len(rows), "profile_sets": sets}


VELOCITY = ("theta_dot", "v_r", "v_x")
E1 = {"theta": "tt", "r": "rr", "x": "xx"}  # the first component's suffix in each geometry


def observable_order(name, coord):
    """The page's sort key of an observable: S, the velocity, rho_local, pressure, G_*, A_*, sigma_*, the rest;
    an area-weighted X_aw right after its X."""
    aw = name.endswith("_aw")
    base = name[:-3] if aw else name
    m = re.match(r"^(G|A|sigma)_(.+)$", base, re.S)
    rank = (0 if base == "S" else 1 if base in VELOCITY else 2 if base == "rho_local" else 3 if base == "pressure"
            else {"G": 4, "A": 5, "sigma": 6}[m.group(1)] if m else 7)
    return (rank, 0 if m and m.group(2) == E1.get(coord) else 1, base.encode("utf-16-be"), 1 if aw else 0)


def expect_profiles(r):
    """Per sweep with profiles, in the page's order: its frames (keyed by target_kind and target:
    coverage, then time, then the others, each by target), the one chosen at first (the last), and
    at each frame the observables plotted without the area-weighted means ("shown", with their "units"
    and "docs") and with them ("all")."""
    profs = [p for p in r.get("profiles") or [] if isinstance(p, dict) and isinstance(p.get("x"), list)]
    names = [s.get("name") for s in r.get("sweeps") or []]
    by = {}
    for p in profs:
        by.setdefault(p.get("sweep"), []).append(p)
    out = []
    for sweep in sorted(by, key=lambda s: names.index(s) if s in names else len(names)):
        ps = by[sweep]
        coord = next((p["coord"] for p in ps if isinstance(p.get("coord"), str) and p["coord"]), "coordinate")
        frames = {}
        for p in ps:
            if finite(p.get("target")):
                k = (p.get("target_kind") if isinstance(p.get("target_kind"), str) and p.get("target_kind") else "target", p["target"])
            else:
                k = ("frame", p.get("frame") if finite(p.get("frame")) else None)
            frames.setdefault(k, []).append(p)
        kinds = []
        for k in frames:
            if k[0] not in kinds:
                kinds.append(k[0])
        krank = lambda k: ["coverage", "time"].index(k) if k in ("coverage", "time") else 2 + kinds.index(k)
        keys = sorted(frames, key=lambda k: (krank(k[0]), math.inf if k[1] is None else k[1]))
        shown, every, units, docs = [], [], [], []
        for k in keys:
            name = lambda p: "" if p.get("observable") is None else str(p["observable"])
            obs = list(dict.fromkeys(name(p) for p in frames[k]))
            obs.sort(key=lambda o: observable_order(o, coord))
            aw = lambda o: o.endswith("_aw") and o[:-3] in obs
            first = lambda o, f: next((p[f] for p in frames[k] if name(p) == o and isinstance(p.get(f), str) and p[f]), "")
            every.append(obs)
            shown.append([o for o in obs if not aw(o)])
            units.append([first(o, "unit") for o in shown[-1]])
            docs.append([first(o, "doc") for o in shown[-1]])
        out.append({"sweep": sweep, "frames": len(keys), "default": len(keys) - 1, "shown": shown, "all": every,
                    "units": units, "docs": docs})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=60)
    ap.add_argument("--sweeps", type=int, default=2)
    ap.add_argument("--failures", action="store_true", help="failed, interrupted, running and pending jobs too")
    ap.add_argument("--hostile", action="store_true", help="HTML, scripts, control characters and long texts in the strings")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--slurm", action="store_true", help="a worker of its own for every attempt, as Slurm array tasks are")
    ap.add_argument("--out", help="folder to write data.js and render/ into")
    ap.add_argument("--expect", metavar="DATA_JS", help="print what the page should hold for this data.js")
    ap.add_argument("--hostile-strings", action="store_true", help="print, as a JSON list, the hostile strings the page shows as text")
    a = ap.parse_args()
    if a.hostile_strings:
        # all but the worker's name, which only the timeline's axis (a canvas) and its hover tip show
        json.dump([v for k, v in HOSTILE.items() if k != "worker"] + [LONG_ERROR], sys.stdout)
    elif a.expect:
        json.dump(expect(load(a.expect)), sys.stdout)
    elif a.out:
        os.makedirs(a.out, exist_ok=True)
        make(a.jobs, a.sweeps, a.failures, a.hostile, a.seed, a.out, a.slurm)
        return
    else:
        ap.error("--out or --expect")
    print()


if __name__ == "__main__":
    main()
