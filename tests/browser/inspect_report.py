#!/usr/bin/python3
"""Opens a `colony report` folder in headless Chromium (cdp.py) and prints,
as one JSON object, what a test checks against the data it was made from:

  ready_ms, ready_wall_ms   navigation to window.__reportReady (the first plot
                            drawn): the page's own clock, and the driver's
  done_ms                   navigation to window.__reportDone (every plot drawn)
  start_ms                  when report.js began (uPlot and data.js were in)
  data_js_bytes             the size of data.js
  errors, offsite           console errors and exceptions; requests outside the folder
  expected                  fixture.expect(data.js): the plots, tables and pictures it should hold
  plots, drawn, tables      [data-plot] by kind, those with a canvas, [data-table] by kind
  renders, images           [data-render] figures; <img> elements
  texts_missing             of --texts (a JSON list), those not in the page's text
  raw_controls              control characters found raw in the page's text
  markup                    elements or attributes that only markup in the data could have made
  pwned, report_error       window.__pwned, window.__reportError
  csp                       the page's Content-Security-Policy
  nonblank, coloured        of the screenshot: the share of pixels not the commonest colour,
                            and of coloured ones (what the plots draw)
  interact                  with --interact: sorting, paging, filtering and hovering, each
                            with what the page showed and what the data says it should
  profiles, profile_problems  each sweep's profiles as shown (frame buttons, plots), then with
                            the area-weighted means, another frame chosen (its plots redrawn
                            with its data) and a group hidden; what was not as the data says

usage: inspect_report.py DIR [--screenshot PNG [--full | --clip-to SELECTOR]] [--texts JSON] [--interact]
                         [--timeout S] [--size WxH]
"""
import argparse
import json
import math
import os
import sys
import time

sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402
import fixture  # noqa: E402

MARKUP = r"""(() => {
  const out = [];
  const n = (sel) => document.querySelectorAll(sel).length;
  if (n("script") !== 3) out.push(n("script") + " script elements");
  for (const tag of ["iframe", "svg", "object", "embed", "b", "form", "base", "meta[http-equiv=refresh]", "link[rel=import]"])
    if (n(tag)) out.push(n(tag) + " " + tag);
  const links = Array.from(document.querySelectorAll("a")).filter((a) => !/^#/.test(a.getAttribute("href") || ""));
  if (links.length) out.push(links.length + " links out of the page");
  for (const e of document.querySelectorAll("*"))
    for (const a of e.attributes)
      if (/^on/i.test(a.name) || /^\s*javascript:/i.test(a.value)) out.push(e.tagName.toLowerCase() + " " + a.name + "=" + a.value.slice(0, 60));
  for (const img of document.querySelectorAll("img")) {
    const src = img.getAttribute("src") || "";
    if (/^[a-z]+:/i.test(src) || src.startsWith("/") || src.split("/").includes("..")) out.push("img src " + src.slice(0, 80));
  }
  return out;
})()"""

COUNTS = r"""(() => {
  const by = (sel, attr) => { const o = {}; for (const e of document.querySelectorAll(sel)) { const k = e.getAttribute(attr); o[k] = (o[k] || 0) + 1; } return o; };
  const drawn = {};
  for (const e of document.querySelectorAll("[data-plot]")) if (e.querySelector("canvas")) drawn[e.dataset.plot] = (drawn[e.dataset.plot] || 0) + 1;
  return {plots: by("[data-plot]", "data-plot"), drawn: drawn, tables: by("[data-table]", "data-table"),
          renders: document.querySelectorAll("[data-render]").length, images: document.querySelectorAll("img").length};
})()"""


def shown(s):
    """A string as the page shows it: control characters escaped as report.js's text() does."""
    out = []
    for c in s:
        o = ord(c)
        if c in "\t\n\r":
            out.append({"\t": "\\t", "\n": "\\n", "\r": "\\r"}[c])
        elif o < 0x20 or 0x7f <= o <= 0x9f:
            out.append("\\x%02x" % o)
        elif o in (0x2028, 0x2029):
            out.append("\\u%04x" % o)
        else:
            out.append(c)
    return "".join(out)


def pixels(png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mi
    import numpy as np
    im = mi.imread(png)[..., :3]
    q = np.rint(im * 255).astype(np.int64)
    packed = (q[..., 0] << 16 | q[..., 1] << 8 | q[..., 2]).ravel()
    c = int(np.bincount(packed, minlength=1 << 24).argmax())
    common = np.array([c >> 16, (c >> 8) & 255, c & 255], dtype=float) / 255
    nonblank = float((abs(im - common).sum(axis=2) > 0.05).mean())
    coloured = float(((im.max(axis=2) - im.min(axis=2)) > 0.15).mean())
    return round(nonblank, 4), round(coloured, 4)


def js(s):
    return json.dumps(s)


def interact(page, report):
    """Sorts, pages, filters and hovers as a person would; returns what the page showed and what it should."""
    out = {}
    t = fixture.expect_table(report)
    ids = lambda: page.evaluate("Array.from(document.querySelectorAll('table[data-table=jobs] tbody tr')).map(r => r.cells[0].textContent)")
    header = "Array.from(document.querySelectorAll('table[data-table=jobs] thead th')).find(h => h.textContent.startsWith(%s))"
    wall = [(r[t["id"]], r[t["wall_s"]]) for r in t["rows"]]
    asc = [str(i) for i, w in sorted(wall, key=lambda x: (not fixture.finite(x[1]), x[1] if fixture.finite(x[1]) else 0))]
    desc = [str(i) for i, w in sorted([x for x in wall if fixture.finite(x[1])], key=lambda x: -x[1])] + \
           [str(i) for i, w in wall if not fixture.finite(w)]
    ms = page.evaluate("(() => { const t = performance.now(); %s.click(); return performance.now() - t; })()" % (header % js("Wall time")))
    out["sort_ms"] = round(ms, 1)
    out["sort_asc"] = {"shown": ids()[:50], "expected": asc[:50]}
    page.evaluate("%s.click()" % (header % js("Wall time")))
    out["sort_desc"] = {"shown": ids()[:50], "expected": desc[:50]}
    page.evaluate("Array.from(document.querySelectorAll('.pager button')).find(b => b.textContent === '\u203a').click()")
    out["page_2"] = {"shown": ids()[:50], "expected": desc[50:100]}
    out["page_info"] = page.evaluate("document.querySelector('.pager span').textContent")
    n_failed = sum(1 for r in t["rows"] if r[t["status"]] == "failed")
    page.evaluate("(() => { const s = Array.from(document.querySelectorAll('.controls select')).find(s => s.getAttribute('aria-label') === 'statuses');"
                  " s.value = 'failed'; s.dispatchEvent(new Event('change')); })()")
    out["failed_filter"] = {"shown": page.evaluate("document.querySelector('.pager span').textContent"), "expected_count": n_failed}

    def rect(sel):
        return page.evaluate("(() => { const e = document.querySelector(%s); if (!e) return null; e.scrollIntoView({block: 'center'});"
                             " const r = e.getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()" % js(sel))
    # the timeline: a tip with the attempt under the mouse somewhere along the top lane
    r = rect("[data-plot=timeline] .u-over")
    out["timeline_tip"] = None
    if r:
        lanes = len({row[1] for row in report.get("timeline", {}).get("rows", [])}) or 1
        y = r[1] + r[3] / (lanes * 2 + 1.2)  # about the middle of the top lane (the scale pads 0.6 lane at each end)
        for k in range(1, 40):
            page.mouse_move(r[0] + r[2] * k / 40, y)
            tip = page.evaluate("(() => { const t = document.querySelector('[data-plot=timeline] .tip'); return t && t.style.display === 'block' ? t.textContent : null; })()")
            if tip:
                out["timeline_tip"] = tip
                break
    return out


SETS = r"""(() => Array.from(document.querySelectorAll("[data-profiles]")).map((b) => {
  const buttons = Array.from(b.querySelectorAll(".frames button")), figs = Array.from(b.querySelectorAll("[data-plot=profile]"));
  const digest = (c) => { if (!c) return null; const s = c.toDataURL(); let h = 5381; for (let i = 0; i < s.length; i++) h = (h * 33 + s.charCodeAt(i)) | 0; return h; };
  return {buttons: buttons.length, pressed: buttons.map((x, i) => (x.getAttribute("aria-pressed") === "true" ? i : -1)).filter((i) => i >= 0),
          titles: figs.map((f) => f.querySelector(".plot-title").textContent), labels: figs.map((f) => f.querySelector(".plot-title").title),
          subs: figs.map((f) => (f.querySelector(".plot-sub") || {}).textContent || ""), frames: figs.map((f) => f.getAttribute("data-frame")),
          drawn: figs.filter((f) => f.querySelector("canvas")).length, digests: figs.map((f) => digest(f.querySelector("canvas"))),
          aw: !!b.querySelector(".profile-bar input[type=checkbox]"), keys: Array.from(b.querySelectorAll(".keys button")).map((k) => k.textContent)};
}))()"""


def clip(s, n):
    return s if len(s) <= n else s[:n - 1] + "\u2026"


def profiles(page, report):
    """The profiles as the page shows them at first, and after choosing another frame, the
    area-weighted means and hiding a group; returns (what it saw, what was wrong)."""
    want = fixture.expect_profiles(report)
    titles = lambda names: [clip(shown(o), 40) for o in names]
    got = page.evaluate(SETS)
    seen = {"sets": got}
    bad = []
    if len(got) != len(want):
        return seen, ["%d sweeps with profiles shown, %d expected" % (len(got), len(want))]
    for k, (g, w) in enumerate(zip(got, want)):
        name = "profiles of %s" % clip(shown(str(w["sweep"])), 40)
        if g["buttons"] != w["frames"] or g["pressed"] != [w["default"]]:
            bad.append("%s: %d frame buttons, pressed %s; expected %d, the last pressed" % (name, g["buttons"], g["pressed"], w["frames"]))
        if g["titles"] != titles(w["shown"][w["default"]]):
            bad.append("%s: plots %s, expected %s" % (name, g["titles"], titles(w["shown"][w["default"]])))
        d = w["default"]
        labels = [clip(shown(o), 40) + (" (%s)" % clip(shown(u), 16) if u else "") for o, u in zip(w["shown"][d], w["units"][d])]
        if g["labels"] != labels or g["subs"] != [clip(shown(doc), 200) for doc in w["docs"][d]]:
            bad.append("%s: y axes %s and subtitles %s; expected %s and %s" % (name, g["labels"], g["subs"], labels, w["docs"][d]))
        if g["drawn"] != len(g["titles"]) or set(g["frames"]) - {str(w["default"])}:
            bad.append("%s: %d of %d plots drawn, of frames %s" % (name, g["drawn"], len(g["titles"]), sorted(set(g["frames"]))))
        if g["aw"] != any(a != b for a, b in zip(w["all"], w["shown"])):
            bad.append("%s: an area-weighted toggle %s" % (name, "shown where there is none" if g["aw"] else "missing"))

    def box(k, js):
        return page.evaluate("(() => { const b = document.querySelectorAll('[data-profiles]')[%d]; %s })()" % (k, js))
    # the area-weighted means: on, then off again
    k = next((k for k, w in enumerate(want) if w["all"][w["default"]] != w["shown"][w["default"]]), None)
    if k is not None:
        flip = "const c = b.querySelector('.profile-bar input[type=checkbox]'); c.click(); return Array.from(b.querySelectorAll('[data-plot=profile] .plot-title')).map((t) => t.textContent);"
        on, off = box(k, flip), box(k, flip)
        w = want[k]
        seen["aw"] = {"on": on, "off": off}
        if on != titles(w["all"][w["default"]]) or off != titles(w["shown"][w["default"]]):
            bad.append("area-weighted means: with them %s, expected %s; without %s" % (on, titles(w["all"][w["default"]]), off))
    # another frame: the first; every plot redrawn with that frame's data
    k = next((k for k, w in enumerate(want) if w["frames"] > 1), None)
    if k is not None:
        w, before = want[k], got[k]
        t = box(k, "const t = performance.now(); b.querySelector('.frames button').click(); return performance.now() - t;")
        after = page.evaluate(SETS)[k]
        seen["switch"] = {"ms": round(t, 1), "after": after}
        if after["pressed"] != [0] or after["titles"] != titles(w["shown"][0]) or set(after["frames"]) != {"0"} or after["drawn"] != len(after["titles"]):
            bad.append("the first frame chosen: pressed %s, plots %s of frames %s (%d drawn); expected %s" % (
                after["pressed"], after["titles"], sorted(set(after["frames"])), after["drawn"], titles(w["shown"][0])))
        old = dict(zip(before["titles"], before["digests"]))
        same = [t for t, d in zip(after["titles"], after["digests"]) if t in old and old[t] == d]
        if same or not set(old) & set(after["titles"]):
            bad.append("the first frame chosen: plots not redrawn with its data: %s" % same)
    # a group hidden by its key: gone from the values under the mouse
    k = next((k for k, g in enumerate(got) if g["keys"] and g["titles"]), None)
    if k is not None:
        def tip():
            r = box(k, "const o = b.querySelector('[data-plot=profile] .u-over'); o.scrollIntoView({block: 'center'}); const r = o.getBoundingClientRect(); return [r.left, r.top, r.width, r.height];")
            page.mouse_move(1, 1)
            page.mouse_move(r[0] + r[2] * 0.5, r[1] + r[3] * 0.5)
            time.sleep(0.05)
            return box(k, "const t = b.querySelector('[data-plot=profile] .tip'); return t && t.style.display === 'block' ? t.textContent : null;")
        tag = box(k, "return b.querySelector('.keys button .strong').textContent;")
        t1 = tip()
        pressed = box(k, "const x = b.querySelector('.keys button'); x.click(); return x.getAttribute('aria-pressed');")
        t2 = tip()
        box(k, "b.querySelector('.keys button').click();")
        page.mouse_move(1, 1)
        seen["hide"] = {"tag": tag, "before": t1, "after": t2, "pressed": pressed}
        if not t1 or "\u00b1" not in t1 or tag not in t1:
            bad.append("the values under the mouse: %r, expected %r with a mean \u00b1 SE" % (t1, tag))
        if pressed != "false" or t2 is None or tag in t2:
            bad.append("%r hidden (its key pressed %s): the values under the mouse still show it: %r" % (tag, pressed, t2))
    return seen, bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--screenshot", help="save a PNG of the page's top (the header, the run, its plots) here")
    ap.add_argument("--full", action="store_true", help="the screenshot of the whole page (slower)")
    ap.add_argument("--clip-to", metavar="SELECTOR", help="the screenshot down to the first element SELECTOR matches (a README's picture)")
    ap.add_argument("--texts", help="a JSON file: a list of strings the page must show as text")
    ap.add_argument("--interact", action="store_true")
    ap.add_argument("--timeout", type=float, default=90)
    ap.add_argument("--size", default="1280x900")
    a = ap.parse_args()
    folder = os.path.abspath(a.dir)
    data_js = os.path.join(folder, "data.js")
    report = fixture.load(data_js)
    out = {"data_js_bytes": os.path.getsize(data_js), "expected": fixture.expect(report)}
    w, h = (int(v) for v in a.size.split("x"))
    with cdp.Browser(size=(w, h)) as b:
        page = b.open(os.path.join(folder, "index.html"), a.timeout)
        t = page.wait_for("window.__reportReady === true", a.timeout)
        out["ready_wall_ms"] = None if t is None else round(t * 1000, 1)
        out["ready_ms"] = page.evaluate("window.__reportReadyMs === undefined ? null : Math.round(window.__reportReadyMs)")
        out["start_ms"] = page.evaluate("window.__reportStartMs === undefined ? null : Math.round(window.__reportStartMs)")
        done = page.wait_for("window.__reportDone === true", a.timeout) is not None
        out["done_ms"] = page.evaluate("Math.round(performance.now())") if done else None
        out.update(page.evaluate(COUNTS))
        texts = json.load(open(a.texts)) if a.texts else []
        body = page.evaluate("document.body.textContent")
        out["texts_missing"] = [s for s in texts if shown(s) not in body]
        out["raw_controls"] = sorted({"U+%04X" % ord(c) for c in body if (ord(c) < 0x20 and c not in "\t\n\r") or 0x7f <= ord(c) <= 0x9f})
        out["markup"] = page.evaluate(MARKUP)
        out["pwned"] = page.evaluate("window.__pwned === undefined ? null : String(window.__pwned)")
        out["report_error"] = page.evaluate("window.__reportError === undefined ? null : window.__reportError")
        out["csp"] = page.evaluate("(document.querySelector('meta[http-equiv=\"Content-Security-Policy\"]') || {}).content || null")
        if a.screenshot:
            page.evaluate("window.scrollTo(0, 0)")
            until = a.clip_to and page.evaluate("(() => { const e = document.querySelector(%s); return e ? Math.ceil(e.getBoundingClientRect().bottom + window.scrollY) + 14 : null; })()" % js(a.clip_to))
            page.screenshot(a.screenshot, max_height=until or (16000 if a.full else 2400))
            out["nonblank"], out["coloured"] = pixels(a.screenshot)
        if a.interact:
            out["interact"] = interact(page, report)
        out["profiles"], out["profile_problems"] = profiles(page, report)
        out["errors"] = page.errors()
        out["offsite"] = page.offsite(folder)
        out["requests"] = len(page.requests)
    json.dump(out, sys.stdout, indent=1, ensure_ascii=False)
    print()


if __name__ == "__main__":
    main()
