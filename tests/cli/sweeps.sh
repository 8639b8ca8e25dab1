#!/usr/bin/env bash
# Sweep files and the database: bad input changes nothing and says where;
# resubmitting adds nothing, an edited parameter adds exactly the new jobs;
# a newer schema and a locked database are refused clearly; aggregates
# equal a direct computation from the per-job rows; query's formats.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
db=$tmp/c.db
scene=$root/jobs/scenes/demo.yaml
q() { "$colony" query --db "$db" --format csv "$1" | tail -n +2; }
dump() { sqlite3 "$db" .dump | md5sum; }

write() { printf '%s\n' "$2" >"$tmp/$1.yaml"; }
write good "sweep: t
scene: $scene
axes:
  effects.division.length: [4 um, 6 um]
  seed: {from: 1, to: 2}
  stop.coverage: [0.2]"
"$colony" submit "$tmp/good.yaml" --db "$db" >"$tmp/out" || fail=1
check 'grep -q "added 4, 0 already existed" "$tmp/out"' "first submit adds 4: $(cat "$tmp/out")"
"$colony" submit "$tmp/good.yaml" --db "$db" >"$tmp/out"
check 'grep -q "added 0, 4 already existed" "$tmp/out"' "second submit adds nothing: $(cat "$tmp/out")"
# the same values spelled differently are the same jobs
write respelled "sweep: t
scene: $scene
axes:
  effects.division.length: [4um, 0.006 mm]
  seed: [1, 2]
  stop.coverage: [0.20]"
"$colony" submit "$tmp/respelled.yaml" --db "$db" >"$tmp/out"
check 'grep -q "added 0, 4 already existed" "$tmp/out"' "respelled values are the same jobs: $(cat "$tmp/out")"
# editing one parameter adds exactly the new jobs
write edited "sweep: t
scene: $scene
axes:
  effects.division.length: [4 um, 5 um]
  seed: {from: 1, to: 2}
  stop.coverage: [0.2]"
"$colony" submit "$tmp/edited.yaml" --db "$db" >"$tmp/out"
check 'grep -q "added 2, 2 already existed" "$tmp/out"' "edited axis adds 2: $(cat "$tmp/out")"
check '[ "$(q "SELECT count(*) FROM jobs")" = 6 ]' "6 jobs in all"
# cases: a union of sub-sweeps, and zip
write cases "sweep: c
scene: $scene
set: {stop.coverage: 0.2}
cases:
  - {set: {effects.division.length: 6 um}, axes: {seed: {from: 1, to: 3}}}
  - {set: {effects.division.length: 3 um}, axes: {seed: [1]}}
zip:
  output.series_every: [0.05 h]"
"$colony" submit "$tmp/cases.yaml" --db "$db" --dry-run >"$tmp/out" || fail=1
# (the case jobs with l_d = 6 um and seeds 1, 2 are sweep t's: the same scene is the same job)
check 'grep -q "sweep c: 4 jobs; would add 2, 2 already existed" "$tmp/out"' "cases: 3 + 1 jobs, 2 shared with sweep t: $(cat "$tmp/out")"
check '[ "$(q "SELECT count(*) FROM jobs")" = 6 ]' "a dry run writes nothing"

# bad sweeps: file:line:column, exit 1, and the database unchanged
before=$(dump)
bad() { # name, expected "line:col: message", yaml
  local name=$1 want=$2
  write "$name" "$3"
  "$colony" submit "$tmp/$name.yaml" --db "$db" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  check '[ $rc -eq 1 ]' "$name: exit 1 (got $rc)"
  check 'grep -qF -- "$tmp/$name.yaml:$want" "$tmp/err"' "$name: expected $tmp/$name.yaml:$want, got: $(head -1 "$tmp/err")"
  check '[ "$(dump)" = "$before" ]' "$name: database unchanged"
}
bad syntax "3:16: YAML syntax error" "sweep: x
scene: $scene
axes: {a: [1, 2}"
bad unknown_path "4:3: unknown parameter path 'effects.divison.length' (no key 'divison' in effects: did you mean 'division'?)" "sweep: x
scene: $scene
axes:
  effects.divison.length: [4 um]"
bad empty_axis "4:3: axis 'seed' is empty" "sweep: x
scene: $scene
axes:
  seed: []"
bad not_a_list "3:7: axes must be a map of parameter paths" "sweep: x
scene: $scene
axes: [seed, 1]"
bad bad_value "4:29: job effects.division.length=4: length: missing unit" "sweep: x
scene: $scene
axes:
  effects.division.length: [4]"
bad bad_range "4:23: axis 'seed' is empty: to (1) is below from (5)" "sweep: x
scene: $scene
axes:
  seed: {from: 5, to: 1}"
bad unknown_key "3:1: unknown key 'axis' in the sweep" "sweep: x
scene: $scene
axis: {seed: [1]}"
bad zip_lengths "5:3: zipped axis 'stop.coverage' has 1 values, but 'seed' has 2" "sweep: x
scene: $scene
zip:
  seed: [1, 2]
  stop.coverage: [0.2]"
bad no_name "1:1: the sweep needs a name" "scene: $scene"

# a database of a newer schema version is refused
cp "$db" "$tmp/new.db"
sqlite3 "$tmp/new.db" "PRAGMA user_version = 99"
"$colony" submit "$tmp/good.yaml" --db "$tmp/new.db" 2>"$tmp/err" && fail=1
check 'grep -q "schema version 99 is newer" "$tmp/err"' "newer schema refused: $(cat "$tmp/err")"
"$colony" run --db "$tmp/new.db" 2>"$tmp/err" && fail=1
check 'grep -q "schema version 99 is newer" "$tmp/err"' "run refuses it too"
# a version-5 database (no cost columns) migrates on the first command that may write it
# (status collects first), keeping its rows
cp "$db" "$tmp/v5.db"
sqlite3 "$tmp/v5.db" "ALTER TABLE summaries DROP COLUMN cell_steps; ALTER TABLE summaries DROP COLUMN attempt_s; ALTER TABLE summaries DROP COLUMN peak_memory_mib; PRAGMA user_version = 5" || fail=1
jobs5=$(sqlite3 "$tmp/v5.db" "SELECT count(*) FROM jobs")
"$colony" status --db "$tmp/v5.db" >/dev/null 2>"$tmp/err" || fail=1
check '[ "$(sqlite3 "$tmp/v5.db" "PRAGMA user_version")" = 9 ] && sqlite3 "$tmp/v5.db" "SELECT peak_memory_mib, cell_steps, attempt_s FROM summaries" >/dev/null && [ "$(sqlite3 "$tmp/v5.db" "SELECT count(*) FROM jobs")" = "$jobs5" ] && [ "$jobs5" -gt 0 ]' "a version-5 database migrates to 9 with its $jobs5 jobs: $(cat "$tmp/err")"
# not a colony database
echo "hello" >"$tmp/junk.db"
"$colony" status --db "$tmp/junk.db" 2>"$tmp/err" && fail=1
check 'grep -q "not a colony database" "$tmp/err"' "junk file refused: $(cat "$tmp/err")"

# a database locked past the busy timeout: a clear error, nothing written
# (the submit starts once the lock is held, however slowly sqlite3 starts)
(sqlite3 "$db" "BEGIN IMMEDIATE; INSERT INTO events(time, kind) VALUES ('x', 'lock'); SELECT 1;" ".shell touch '$tmp/held'; sleep 3" "ROLLBACK;" >/dev/null) &
for _ in $(seq 100); do [ -e "$tmp/held" ] && break; sleep 0.05; done
write locked "sweep: l
scene: $scene
axes: {seed: [77], stop.coverage: [0.1]}"
COLONY_BUSY_TIMEOUT_MS=300 "$colony" submit "$tmp/locked.yaml" --db "$db" 2>"$tmp/err" && fail=1
check 'grep -q "database is locked: waited 300 ms" "$tmp/err"' "locked database: $(cat "$tmp/err")"
wait
check '[ "$(q "SELECT count(*) FROM jobs WHERE sweep = '"'"'l'"'"'")" = 0 ]' "locked: nothing written"

# run the small sweep, then aggregate it and compare with a direct computation
"$colony" run --db "$db" --sweep t -j 2 --quiet || fail=1
check '[ "$(q "SELECT count(*) FROM jobs WHERE status = '"'"'done'"'"'")" = 6 ]' "sweep t done"
"$colony" aggregate t --db "$db" --csv "$tmp/ens.csv" >"$tmp/agg" || fail=1
check 'grep -q "6 of 6 jobs done, 3 groups" "$tmp/agg"' "aggregate summary: $(tail -1 "$tmp/agg")"
check 'grep -qE "\{\"effects.division.length\":\"4 um\",\"stop.coverage\":0.2\} +2 +2 +[0-9.]+" "$tmp/agg"' "seeds per group reported: $(cat "$tmp/agg")"
/usr/bin/python3 - "$db" "$tmp/ens.csv" <<'PY' || fail=1
import csv, math, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("SELECT j.grp, s.target, s.slice, s.observable, s.n, s.value FROM slice_stats s JOIN jobs j ON j.id = s.job WHERE j.sweep = 't' AND j.status = 'done'").fetchall()
groups = {}
for g, t, sl, ob, n, v in rows:
    if n > 0 or ob == 'rho_local':
        groups.setdefault((g, t, sl, ob), []).append(v)
ens = {(g, t, sl, ob): (k, m, sd, se) for g, t, sl, ob, k, m, sd, se in db.execute("SELECT grp, target, slice, observable, seeds, mean, std, sem FROM ensembles WHERE sweep = 't'")}
assert len(ens) == len(groups), (len(ens), len(groups))
bad = 0
for key, vals in groups.items():
    k, m, sd, se = ens[key]
    n = len(vals); mean = sum(vals) / n
    std = math.sqrt(sum((x - mean) ** 2 for x in vals) / (n - 1)) if n > 1 else 0.0
    if k != n or abs(m - mean) > 1e-9 * (1 + abs(mean)) or abs(sd - std) > 1e-9 * (1 + std) or abs(se - (std / math.sqrt(n) if n > 1 else 0)) > 1e-9 * (1 + std):
        bad += 1
assert bad == 0, f"{bad} ensemble rows differ from the direct computation"
assert sum(1 for _ in csv.DictReader(open(sys.argv[2]))) == len(ens), "CSV rows"
assert len(ens) > 100, "too few ensemble rows to test"
print(f"aggregates match a direct computation: {len(ens)} rows")
PY
# a job that goes numerically wrong is marked failed with the reason and the
# step, and writes no result
cat >"$tmp/blow.yaml" <<'YAML'
sweep: blow
scene:
  surface: {kind: plane}
  effects: {contact: {}, wall: {radius: 5 um}}
  integrator: {dt: 0.01 h}
  initial: {kind: ring, count: 12, radius: 4.2 um, length: 2.5 um}
  stop: {steps: 100000}
axes: {seed: [1]}
YAML
"$colony" submit "$tmp/blow.yaml" --db "$db" >/dev/null
"$colony" run --db "$db" --sweep blow --quiet
check '[ "$(q "SELECT status FROM jobs WHERE sweep = '"'"'blow'"'"'")" = failed ]' "unstable job marked failed"
check 'q "SELECT error FROM jobs WHERE sweep = '"'"'blow'"'"'" | grep -q "unstable at step [0-9]"' "failure names the step: $(q "SELECT error FROM jobs WHERE sweep = 'blow'")"
check '[ -z "$(q "SELECT result FROM jobs WHERE sweep = '"'"'blow'"'"'")" ] && [ ! -e "$tmp/$(q "SELECT dir FROM jobs WHERE sweep = '"'"'blow'"'"'")/result.h5" ]' "no result written for a failed job"
"$colony" status --db "$db" --sweep blow | grep -q "unstable at step" || { echo "FAILED: status shows the last error"; fail=1; }

# query formats
"$colony" query --db "$db" --format json "SELECT key, status, digest FROM jobs WHERE sweep = 't'" | /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); assert len(d) == 6 and all(len(r["digest"]) == 64 for r in d)' || { echo "FAILED: query json"; fail=1; }
check '[ "$("$colony" query --db "$db" --format csv "SELECT key, sweep, status, params, digest, error FROM jobs" | head -1)" = "key,sweep,status,params,digest,error" ]' "query csv header and the README's stable columns"
"$colony" query --db "$db" "DELETE FROM jobs" 2>"$tmp/err" && fail=1
check 'grep -qi "readonly\|read-only" "$tmp/err"' "query is read-only: $(cat "$tmp/err")"
"$colony" status --db "$db" --sweep t >"$tmp/st" || fail=1
check 'grep -qE "^t +6 +0 +0 +0 +6 +0 +finished" "$tmp/st"' "status counts: $(cat "$tmp/st")"
exit $fail
