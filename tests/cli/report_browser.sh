#!/usr/bin/env bash
# colony report's page in a real browser: headless Chromium (Debian's
# chromium) driven over its DevTools pipe by tests/browser/cdp.py opens the
# report folder from disk (file://) and the page must draw every plot and
# table its data calls for, log no error, request nothing outside its folder,
# show every hostile string as text (HTML, scripts, control characters, a
# 5,000-character error) with no markup or script from the data taking
# effect, look like something (a screenshot not blank), sort, page, filter
# and hover right, and at 10,000 jobs draw its first plot within 3 s of
# navigation with a data.js of at most 5 MB. Also a report with no jobs, and
# a folder whose data.js is missing, and the page `colony report` writes
# for a small real sweep with a failed and an interrupted job. The profiles
# show one frame at a time (the last at first, redrawn when another is
# chosen), the physics first, the area-weighted means on request.
# usage: report_browser.sh COLONY ROOT   (REPORT_SHOTS=DIR keeps screenshots of the whole pages there)
set -u
colony=$1 root=$(cd "$2" && pwd)
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
br=$root/tests/browser
[ -x /usr/bin/chromium ] || { echo "FAILED: /usr/bin/chromium is missing (Debian's chromium package; tools/setup installs it)"; exit 1; }
shots=${REPORT_SHOTS:-$tmp} full=${REPORT_SHOTS:+--full}

# make_report DIR FIXTURE_OPTIONS...: a report folder to open. The page's
# assets (src/view/report/) with a data.js and pictures made up by
# tests/browser/fixture.py. (With `colony report`: a database holding such
# sweeps, then "$colony" report SWEEP... --out DIR.)
make_report() {
  local dir=$1; shift
  rm -rf "$dir"
  mkdir -p "$dir"
  cp -R "$root/src/view/report/." "$dir/" || return 1
  $py "$br/fixture.py" "$@" --out "$dir"
}
# q JSON EXPR: a Python expression over the inspection d
q() { $py -c 'import json, sys; d = json.load(open(sys.argv[1])); print(eval(sys.argv[2], {"d": d}))' "$1" "$2" 2>&1; }
# inspect NAME DIR OPTIONS...: $tmp/NAME.json, what the browser found (tests/browser/inspect_report.py)
inspect() {
  local name=$1 dir=$2; shift 2
  timeout 240 $py "$br/inspect_report.py" "$dir" --screenshot "$shots/report-$name.png" $full "$@" >"$tmp/$name.json" 2>"$tmp/$name.err" ||
    { echo "FAILED: $name: the browser did not inspect the page: $(tail -5 "$tmp/$name.err")"; fail=1; return 1; }
}
# the checks every page passes
page_ok() {
  local name=$1 f=$tmp/$1.json
  check '[ "$(q "$f" "d[\"ready_ms\"] is not None and d[\"done_ms\"] is not None")" = True ]' "$name: the page got ready and drew everything: $(q "$f" "d.get(\"ready_ms\"), d.get(\"done_ms\"), d.get(\"report_error\")")"
  check '[ "$(q "$f" "d[\"errors\"]")" = "[]" ]' "$name: no console error or exception: $(q "$f" "d[\"errors\"]" | head -c 1500)"
  check '[ "$(q "$f" "d[\"offsite\"]")" = "[]" ]' "$name: no request outside the report's folder: $(q "$f" "d[\"offsite\"]")"
  check '[ "$(q "$f" "d[\"report_error\"]")" = None ]' "$name: no part failed: $(q "$f" "d[\"report_error\"]")"
  check '[ "$(q "$f" "{k: v for k, v in d[\"expected\"][\"plots\"].items() if v} == d[\"plots\"] == d[\"drawn\"]")" = True ]' "$name: plots by kind $(q "$f" "d[\"plots\"]"), drawn $(q "$f" "d[\"drawn\"]"), expected $(q "$f" "d[\"expected\"][\"plots\"]")"
  check '[ "$(q "$f" "{k: v for k, v in d[\"expected\"][\"tables\"].items() if v} == d[\"tables\"]")" = True ]' "$name: tables $(q "$f" "d[\"tables\"]"), expected $(q "$f" "d[\"expected\"][\"tables\"]")"
  check '[ "$(q "$f" "d[\"expected\"][\"renders\"] == d[\"renders\"] == d[\"images\"]")" = True ]' "$name: pictures $(q "$f" "d[\"renders\"], d[\"images\"]"), expected $(q "$f" "d[\"expected\"][\"renders\"]")"
  check '[ "$(q "$f" "d[\"markup\"]")" = "[]" ] && [ "$(q "$f" "d[\"pwned\"]")" = None ]' "$name: no markup from the data took effect: $(q "$f" "d[\"markup\"], d[\"pwned\"]")"
  check '[ "$(q "$f" "\"connect-src '"'none'"'\" in (d[\"csp\"] or \"\") and \"default-src '"'none'"'\" in d[\"csp\"]")" = True ]' "$name: a Content-Security-Policy that forbids the network: $(q "$f" "d[\"csp\"]")"
  check '[ "$(q "$f" "d[\"profile_problems\"]")" = "[]" ]' "$name: the profiles: a frame at a time, the physics first, the area-weighted on request, redrawn for another frame, groups hidden on a click: $(q "$f" "d[\"profile_problems\"]" | head -c 1500)"
}

# --- the real program's page: a small sweep run by colony (the demo sphere to coverage 0.3, frames
# at 0.1, 0.2 and 0.3), one job then marked failed and one interrupted with hostile errors
db=$tmp/real.db
cat >"$tmp/real.yaml" <<YAML
sweep: page-real
scene: $root/jobs/scenes/demo.yaml
set: {stop.coverage: 0.3, analysis.coverages: [0.1, 0.2, 0.3]}
axes:
  effects.division.length: [4 um, 6 um]
  seed: {from: 1, to: 2}
YAML
{ timeout 120 "$colony" submit "$tmp/real.yaml" --db "$db" && timeout 120 "$colony" run -j 2 --quiet --db "$db"; } >"$tmp/real.out" 2>&1 &
real_pid=$!

# --- 60 jobs in two sweeps, with failures, interruptions and hostile strings everywhere
make_report "$tmp/r60" --jobs 60 --failures --hostile || { echo "FAILED: fixture"; exit 1; }
$py "$br/fixture.py" --hostile-strings >"$tmp/texts.json"
if inspect hostile "$tmp/r60" --texts "$tmp/texts.json" --interact; then
  f=$tmp/hostile.json
  page_ok hostile
  check '[ "$(q "$f" "d[\"texts_missing\"]")" = "[]" ]' "hostile strings shown as text; missing: $(q "$f" "d[\"texts_missing\"]" | head -c 600)"
  check '[ "$(q "$f" "d[\"raw_controls\"]")" = "[]" ]' "control characters shown escaped, none raw: $(q "$f" "d[\"raw_controls\"]")"
  check '[ "$(q "$f" "d[\"nonblank\"] > 0.1 and d[\"coloured\"] > 0.005")" = True ]' "a screenshot that is not blank: $(q "$f" "d[\"nonblank\"], d[\"coloured\"]")"
  for s in sort_asc sort_desc page_2; do
    check '[ "$(q "$f" "d[\"interact\"][\"$s\"][\"shown\"] == d[\"interact\"][\"$s\"][\"expected\"]")" = True ]' "jobs table, $s: shown $(q "$f" "d[\"interact\"][\"$s\"][\"shown\"][:12]"), expected $(q "$f" "d[\"interact\"][\"$s\"][\"expected\"][:12]")"
  done
  check '[ "$(q "$f" "d[\"interact\"][\"failed_filter\"][\"shown\"].startswith(\"jobs 1–%d of %d (of 60)\" % ((d[\"interact\"][\"failed_filter\"][\"expected_count\"],) * 2))")" = True ]' "jobs table, only the failed: $(q "$f" "d[\"interact\"][\"failed_filter\"]")"
  check '[ "$(q "$f" "(d[\"interact\"][\"timeline_tip\"] or \"\").startswith(\"job \")")" = True ]' "the timeline names the attempt under the mouse: $(q "$f" "d[\"interact\"][\"timeline_tip\"]")"
fi

# --- the real program's page: the sweep (run while the fixtures' pages are inspected), then the checks
wait $real_pid
check '[ "$(sqlite3 "$db" "SELECT count(*) FROM jobs WHERE status = '"'done'"'")" = 4 ]' "real: four jobs done: $(tail -3 "$tmp/real.out")"
$py - "$db" "$tmp/real-texts.json" <<'PY'
import json, sqlite3, sys
failed = ('</script><script>window.__pwned=21</script><b>bold</b> <img src=x onerror="window.__pwned=22">'
          ' \x1b[31mred\x1b[0m \x1b]0;title\x07 and\non a new line')
interrupted = "interrupted: " + "<i>x</i> & \x1b[2J " * 312 + "end"  # about 5,000 characters
assert len(interrupted) >= 5000
db = sqlite3.connect(sys.argv[1])
db.execute("UPDATE jobs SET status = 'failed', error = ? WHERE id = 1", (failed,))
db.execute("UPDATE jobs SET status = 'interrupted', error = ?, finished = NULL WHERE id = 4", (interrupted,))
db.commit()
json.dump([failed, interrupted], open(sys.argv[2], "w"))
PY
timeout 60 "$colony" report --out "$tmp/real" --db "$db" >"$tmp/real.out" 2>&1
check '[ -s "$tmp/real/data.js" ] && [ -s "$tmp/real/index.html" ]' "real: colony report wrote the page: $(tail -3 "$tmp/real.out")"
if inspect real "$tmp/real" --texts "$tmp/real-texts.json"; then
  f=$tmp/real.json
  page_ok real
  check '[ "$(q "$f" "d[\"texts_missing\"]")" = "[]" ]' "real: the hostile errors shown as text; missing: $(q "$f" "[s[:80] for s in d[\"texts_missing\"]]")"
  check '[ "$(q "$f" "d[\"raw_controls\"]")" = "[]" ]' "real: control characters shown escaped, none raw: $(q "$f" "d[\"raw_controls\"]")"
  check '[ "$(q "$f" "d[\"nonblank\"] > 0.1 and d[\"coloured\"] > 0.005")" = True ]' "real: a screenshot that is not blank: $(q "$f" "d[\"nonblank\"], d[\"coloured\"]")"
  check '[ "$(q "$f" "[(s[\"frames\"], s[\"default\"], len(s[\"shown\"][s[\"default\"]])) for s in d[\"expected\"][\"profile_sets\"]]")" = "[(3, 2, 12)]" ]' \
    "real: one sweep's profiles at three frames, twelve plots at the last: $(q "$f" "[(s[\"frames\"], s[\"default\"], s[\"shown\"][-1]) for s in d[\"expected\"][\"profile_sets\"]]")"
  echo "report_browser: the real page: first plot at $(q "$f" "d[\"ready_ms\"]") ms, every plot at $(q "$f" "d[\"done_ms\"]") ms, another frame drawn in $(q "$f" "d[\"profiles\"].get(\"switch\", {}).get(\"ms\")") ms"
fi

# --- nothing to show: a sweep with no jobs (no timeline, profiles, summaries or pictures)
make_report "$tmp/r0" --jobs 0 --sweeps 1 || fail=1
inspect empty "$tmp/r0" && page_ok empty

# --- no data.js: the page says so and requests nothing else
make_report "$tmp/rnone" --jobs 1 --sweeps 1 && rm "$tmp/rnone/data.js"
timeout 120 $py "$br/cdp.py" "$tmp/rnone/index.html" --after 'window.__reportDone' --eval 'banner=document.querySelector(".banner.error") && document.querySelector(".banner.error").textContent' >"$tmp/none.json" 2>"$tmp/none.err"
check '[ "$(q "$tmp/none.json" "\"No report data\" in (d[\"evals\"][\"banner\"] or \"\") and d[\"offsite\"] == []")" = True ]' "without data.js: a banner saying so: $(q "$tmp/none.json" "d[\"evals\"], d[\"offsite\"]") $(tail -3 "$tmp/none.err")"

# --- size: 1,000 and 10,000 jobs (with failures); the first plot within 3 s, data.js at most 5 MB
# (the 1,000 as from Slurm, a worker per attempt: the timeline packs them into lanes)
for n in 1000 10000; do
  make_report "$tmp/r$n" --jobs $n --failures --sweeps 2 $([ $n = 1000 ] && echo --slurm) || { fail=1; continue; }
  inspect "jobs$n" "$tmp/r$n" || continue
  f=$tmp/jobs$n.json
  page_ok "jobs$n"
  echo "report_browser: $n jobs: data.js $(q "$f" "d[\"data_js_bytes\"]") bytes; scripts in at $(q "$f" "d[\"start_ms\"]") ms, first plot at $(q "$f" "d[\"ready_ms\"]") ms (driver: $(q "$f" "d[\"ready_wall_ms\"]") ms), every plot at $(q "$f" "d[\"done_ms\"]") ms after navigation"
done
if [ -f "$tmp/jobs10000.json" ]; then
  f=$tmp/jobs10000.json
  check '[ "$(q "$f" "d[\"ready_ms\"] is not None and d[\"ready_ms\"] <= 3000")" = True ]' "10,000 jobs: the first plot within 3 s of navigation: $(q "$f" "d[\"ready_ms\"]") ms"
  check '[ "$(q "$f" "d[\"data_js_bytes\"] <= 5 * 2**20")" = True ]' "10,000 jobs: data.js at most 5 MB: $(q "$f" "d[\"data_js_bytes\"]") bytes"
fi
exit $fail
