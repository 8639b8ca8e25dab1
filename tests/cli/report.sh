#!/usr/bin/env bash
# colony report: the page's data is what the database holds (jobs, groups,
# profiles with the theory, pictures), valid JSON whatever the database's
# strings are (HTML, script, control bytes, bytes that are not UTF-8), and
# written without changing the database (read-only: no collect, no
# migration, not blocked by a writer); a bad request writes nothing; a link
# planted at a file's name is replaced, never written through.
# usage: report.sh COLONY ROOT
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
T="timeout 120"
py=/usr/bin/python3
db=$tmp/r.db
sql() { $py -c 'import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.execute(sys.argv[2]); c.commit()' "$db" "$1"; }
# the data of a report folder, as JSON (data.js less its assignment), checked by Python's strict parser
data() { $py - "$1" <<'PY'
import json, sys
t = open(sys.argv[1] + "/data.js", encoding="utf-8").read()
p = "window.COLONY_REPORT = "
assert t.startswith(p) and t.rstrip().endswith(";"), "not an assignment"
json.dump(json.loads(t[len(p):t.rstrip().rindex(";")], parse_constant=lambda c: 1 / 0), sys.stdout)
PY
}

# a real sweep: two groups, two seeds each, on the demo sphere to coverage 0.4
cat >"$tmp/s.yaml" <<YAML
sweep: rep
scene: $root/jobs/scenes/demo.yaml
set: {stop.coverage: 0.4}
axes:
  effects.division.length: [4 um, 5 um]
  seed: {from: 1, to: 2}
YAML
$T "$colony" submit "$tmp/s.yaml" --db "$db" >/dev/null 2>&1 && $T "$colony" run -j 2 --quiet --db "$db" >/dev/null 2>&1
check '[ "$(sqlite3 "$db" "SELECT count(*) FROM jobs WHERE status = '"'done'"'")" = 4 ]' "setup: four jobs done"

# ---- what the page shows is what the database holds ----
$T "$colony" report --out "$tmp/page" --db "$db" >"$tmp/out" 2>"$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && grep -q "open $tmp/page/index.html" "$tmp/out"' "report written (rc $rc): $(cat "$tmp/out" "$tmp/err")"
for f in index.html report.js report.css data.js vendor/uPlot.iife.min.js vendor/uPlot.min.css vendor/LICENSE; do
  check '[ -f "$tmp/page/$f" ]' "the page's $f"
done
data "$tmp/page" >"$tmp/d.json" 2>"$tmp/err"
check '[ -s "$tmp/d.json" ]' "data.js is strict JSON: $(tail -2 "$tmp/err")"
$py - "$tmp/d.json" "$db" >"$tmp/facts" 2>&1 <<'PY'
import json, sqlite3, sys
d = json.load(open(sys.argv[1]))
db = sqlite3.connect(sys.argv[2])
jobs = d["jobs"]["rows"]; cols = d["jobs"]["columns"]
row = {c: i for i, c in enumerate(cols)}
assert len(jobs) == db.execute("SELECT count(*) FROM jobs").fetchone()[0], "job count"
assert len(d["groups"]) == 2 and all(g["jobs"] == 2 and g["done"] == 2 for g in d["groups"]), "groups"
for j in jobs:
    w, peak, per_s = j[row["wall_s"]], j[row["peak_rss_mb"]], j[row["cell_steps_per_s"]]
    assert w > 0 and peak > 1 and per_s > 1e5, ("cost", j)
    assert j[row["worker"]] and ":" in j[row["worker"]], ("worker", j)
assert d["sweeps"][0]["counts"]["done"] == 4 and d["sweeps"][0]["remaining_s"] == 0, d["sweeps"]
assert len(d["timeline"]["rows"]) == 4 and {r[4] for r in d["timeline"]["rows"]} == {"done"}, "timeline"
k = {g["label"]: g["summaries"]["k_g"] for g in d["groups"]}
got = sorted(db.execute("SELECT j.grp, avg(s.k_g) FROM jobs j JOIN summaries s ON s.job = j.id GROUP BY j.grp"))
close = lambda a, b: abs(a - b) <= 1e-6 * max(1, abs(b))  # the page's 7 significant digits
assert all(close(v["mean"], m) for (_, v), (_, m) in zip(sorted(k.items()), got)), (k, got)
S = [p for p in d["profiles"] if p["observable"] == "S"]
assert S and all(p["theory"] and len(p["theory"]["y"]) == len(p["x"]) for p in S), "S with the theory"
p = [p for p in S if p["frame"] == 0 and p["group"] == 0][0]
grp = db.execute("SELECT grp FROM jobs ORDER BY grp LIMIT 1").fetchone()[0]
want = db.execute("SELECT avg(s.coord), avg(s.value), count(*) FROM slice_stats s JOIN jobs j ON j.id = s.job "
                  "WHERE s.observable = 'S' AND s.n > 0 AND s.frame = 0 AND j.grp = ? GROUP BY s.slice "
                  "ORDER BY s.slice", (grp,)).fetchall()
assert len(want) == len(p["x"]), (len(want), len(p["x"]))
for x, m, n, w in zip(p["x"], p["mean"], p["seeds"], want):
    assert close(x, w[0]) and close(m, w[1]) and n == w[2], (x, m, n, w)
assert all(g["render"] for g in d["groups"]), "a picture per group"
print("facts ok", len(jobs), "jobs", len(d["profiles"]), "profiles")
PY
check 'grep -q "facts ok" "$tmp/facts"' "the data are the database's: $(tail -4 "$tmp/facts" | tr "\n" " ")"
check '[ -s "$tmp/page/render/group-0.png" ] && [ "$(head -c 4 "$tmp/page/render/group-0.png" | od -An -c | tr -d " ")" = "211PNG" ]' "a picture of a group's job"

# ---- the database is only read ----
sum_before=$(sha256sum "$db" | cut -c1-64)
cp "$db" "$tmp/v5.db"
sqlite3 "$tmp/v5.db" "ALTER TABLE summaries DROP COLUMN cell_steps; ALTER TABLE summaries DROP COLUMN attempt_s; ALTER TABLE summaries DROP COLUMN peak_memory_mib; PRAGMA user_version = 5"
$T "$colony" report --out "$tmp/old" --db "$tmp/v5.db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && [ "$(sqlite3 "$tmp/v5.db" "PRAGMA user_version")" = 5 ] && data "$tmp/old" | grep -q "\"peak_rss_mb\"" ' \
  "an older database is read as it is, not migrated (rc $rc): $(cat "$tmp/err")"
# a writer holding the database does not block the report (WAL: readers go on)
(sqlite3 "$db" "BEGIN IMMEDIATE; INSERT INTO events(time, kind) VALUES ('x', 'lock'); SELECT 1;" ".shell touch '$tmp/held'; sleep 4" "ROLLBACK;" >/dev/null) &
for _ in $(seq 100); do [ -e "$tmp/held" ] && break; sleep 0.05; done
start=$(date +%s%N)
COLONY_BUSY_TIMEOUT_MS=100 $T "$colony" report --out "$tmp/page2" --db "$db" --renders 0 >/dev/null 2>"$tmp/err"
rc=$? ms=$((($(date +%s%N) - start) / 1000000))
check '[ $rc -eq 0 ] && [ $ms -lt 3000 ]' "a write transaction does not block the report (rc $rc, $ms ms): $(cat "$tmp/err")"
wait
check '[ "$(sha256sum "$db" | cut -c1-64)" = "$sum_before" ] && [ "$(sqlite3 "$db" "SELECT count(*) FROM events WHERE kind = '"'lock'"'")" = 0 ]' \
  "the report changed nothing in the database"
# a database in a read-only folder
mkdir "$tmp/ro" && cp "$db" "$tmp/ro/r.db" && chmod a-w "$tmp/ro"
if [ "$(id -u)" -ne 0 ]; then
  $T "$colony" report --out "$tmp/page3" --db "$tmp/ro/r.db" --renders 0 >/dev/null 2>"$tmp/err"
  rc=$?
  check '[ $rc -eq 0 ] && [ ! -e "$tmp/ro/r.db-wal" ]' "a database in a read-only folder: $(cat "$tmp/err")"
fi
chmod u+w "$tmp/ro"

# ---- hostile strings become text ----
sql "UPDATE jobs SET status = 'failed', error = '</script><img src=x onerror=\"window.__pwned=1\">' || char(27) || '[2J' || char(10) || 'fake line & more' WHERE id = 1"
sql "UPDATE jobs SET status = 'interrupted', error = CAST(X'626164ff20c3a920e280a8' AS TEXT) WHERE id = 2"
sql "UPDATE sweeps SET file = '<script>window.__pwned=2</script>'"
$T "$colony" report --out "$tmp/bad" --db "$db" --renders 0 >/dev/null 2>"$tmp/err"
rc=$?
data "$tmp/bad" >"$tmp/bad.json" 2>"$tmp/err2"
check '[ $rc -eq 0 ] && [ -s "$tmp/bad.json" ]' "hostile strings: still strict JSON (rc $rc): $(cat "$tmp/err" "$tmp/err2" | tail -3)"
check '! grep -q "<" "$tmp/bad/data.js"' "no '<' reaches data.js raw"
$py - "$tmp/bad.json" >"$tmp/hostile" 2>&1 <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = {n: i for i, n in enumerate(d["jobs"]["columns"])}
err = {r[c["id"]]: r[c["error"]] for r in d["jobs"]["rows"]}
assert err[1] == '</script><img src=x onerror="window.__pwned=1">\x1b[2J\nfake line & more', repr(err[1])
assert err[2] == "bad\ufffd \u00e9 \u2028", repr(err[2])
assert d["sweeps"][0]["file"] == "<script>window.__pwned=2</script>"
assert d["sweeps"][0]["counts"]["failed"] == 1 and d["sweeps"][0]["counts"]["interrupted"] == 1
print("text ok")
PY
check 'grep -q "text ok" "$tmp/hostile"' "the strings read back as the same text: $(tail -2 "$tmp/hostile")"

# ---- a path read back is checked: a result outside the database's runs/ is not read ----
first=$(sqlite3 "$db" "SELECT id FROM jobs WHERE status = 'done' ORDER BY grp, seed, id LIMIT 1")
sql "UPDATE jobs SET result = '$tmp/elsewhere/result.h5' WHERE id = $first"
mkdir -p "$tmp/elsewhere" && cp "$(dirname "$db")/$(sqlite3 "$db" "SELECT result FROM jobs WHERE status = 'done' AND id != $first LIMIT 1")" "$tmp/elsewhere/result.h5"
$T "$colony" report --out "$tmp/paths" --db "$db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && grep -q "no picture of job $first: .*refused" "$tmp/err" && [ ! -e "$tmp/paths/render/group-1.png" ] && [ -s "$tmp/paths/data.js" ]' \
  "a result path outside runs/ is refused, the page written without its picture (rc $rc): $(cat "$tmp/err")"

# ---- a bad request writes nothing ----
$T "$colony" report nosuch --out "$tmp/none1" --db "$db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -q "no sweep named '"'nosuch'"'" "$tmp/err" && [ ! -e "$tmp/none1" ]' "an unknown sweep: rc $rc, $(cat "$tmp/err")"
$T "$colony" report --out "$tmp/none2" --db "$tmp/missing.db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -q "no such database" "$tmp/err" && [ ! -e "$tmp/none2" ] && [ ! -e "$tmp/missing.db" ]' "a missing database: rc $rc, $(cat "$tmp/err")"
$T "$colony" report --db "$db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 2 ] && grep -q "missing --out" "$tmp/err"' "--out is required: $(cat "$tmp/err")"
echo "not a folder" >"$tmp/file"
$T "$colony" report --out "$tmp/file" --db "$db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(cat "$tmp/file")" = "not a folder" ]' "--out naming a file: refused, the file kept: $(cat "$tmp/err")"

# ---- a link planted at a name is replaced, not written through ----
echo "victim" >"$tmp/victim"
mkdir -p "$tmp/planted" && ln -s "$tmp/victim" "$tmp/planted/data.js" && ln -s "$tmp/victim" "$tmp/planted/index.html"
$T "$colony" report --out "$tmp/planted" --db "$db" --renders 0 >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && [ "$(cat "$tmp/victim")" = victim ] && [ ! -L "$tmp/planted/data.js" ] && [ ! -L "$tmp/planted/index.html" ]' \
  "links at the page's names replaced, their target untouched: $(cat "$tmp/err")"
exit $fail
