#!/usr/bin/env bash
# A job in several sweeps: the same scenes submitted as sweeps alpha and beta
# (beta with one seed more) are one job each, run once and counted in both:
# status, aggregate, run --sweep, report and slurm submit see each sweep's own
# jobs; submitting again changes nothing; a version-7 database (one sweep per
# job) migrates with its memberships, and one whose job names no sweep is
# refused and left as it was.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
db=$tmp/c.db
q() { sqlite3 "$1" "$2"; }
# sweep NAME SEEDS: the demo sphere to coverage 0.2, seeds 1 to SEEDS
sweep() {
  printf 'sweep: %s\nscene: %s\naxes: {stop.coverage: [0.2], seed: {from: 1, to: %s}}\n' \
    "$1" "$root/jobs/scenes/demo.yaml" "$2" >"$tmp/$1.yaml"
}
sweep alpha 2
sweep beta 3
members() { q "$1" "SELECT group_concat(sweep || job, ' ') FROM (SELECT * FROM sweep_jobs ORDER BY sweep, job)"; }
state() { q "$db" "SELECT * FROM jobs; SELECT * FROM sweep_jobs; SELECT count(*) FROM events" | md5sum; }

# ---- submitting ----
"$colony" submit "$tmp/alpha.yaml" --db "$db" >/dev/null || fail=1
"$colony" submit "$tmp/beta.yaml" --db "$db" --dry-run >"$tmp/out" || fail=1
check 'grep -q "would add 1, 2 already existed; 2 of those are another sweep.s and would be this one.s too" "$tmp/out" && [ "$(members "$db")" = "alpha1 alpha2" ]' \
  "a dry run says which jobs would join and writes nothing: $(cat "$tmp/out"), $(members "$db")"
"$colony" submit "$tmp/beta.yaml" --db "$db" >"$tmp/out" || fail=1
check 'grep -q "added 1, 2 already existed; 2 of those were another sweep.s and are now this one.s too" "$tmp/out"' \
  "beta adds its one new job and takes the two it shares: $(cat "$tmp/out")"
check '[ "$(q "$db" "SELECT count(*) FROM jobs")" = 3 ] && [ "$(members "$db")" = "alpha1 alpha2 beta1 beta2 beta3" ] && [ "$(q "$db" "SELECT group_concat(DISTINCT sweep) FROM jobs WHERE id < 3")" = alpha ]' \
  "three jobs, two of both sweeps, each still first alpha's: $(members "$db")"
check '[ "$(q "$db" "SELECT count(*) FROM events WHERE kind = '"'submitted'"' AND message LIKE '"'also in sweep beta: %'"'")" = 2 ]' \
  "an event for each job that joined beta"
before=$(state)
"$colony" submit "$tmp/alpha.yaml" --db "$db" >/dev/null && "$colony" submit "$tmp/beta.yaml" --db "$db" >"$tmp/out" || fail=1
check 'grep -q "added 0, 3 already existed (" "$tmp/out" && [ "$(state)" = "$before" ]' \
  "submitting either sweep again changes nothing: $(cat "$tmp/out")"

# ---- Slurm: each job given once, never twice ----
"$colony" slurm submit alpha beta --dry-run --db "$db" >"$tmp/out" 2>&1 || fail=1
check 'grep -q "^# alpha: 2 jobs in" "$tmp/out" && grep -q "^# beta: 1 jobs in" "$tmp/out"' \
  "slurm submit alpha beta gives the shared jobs once, in alpha's array: $(grep "^# " "$tmp/out")"
cp "$db" "$tmp/s.db"
q "$tmp/s.db" "UPDATE jobs SET slurm_job = '99_' || (id - 1) WHERE id IN (SELECT job FROM sweep_jobs WHERE sweep = 'alpha')"
"$colony" slurm submit beta --dry-run --db "$tmp/s.db" >"$tmp/out" 2>&1 || fail=1
check 'grep -q "^2 unfinished jobs were given to Slurm already" "$tmp/out" && grep -q "^# beta: 1 jobs in" "$tmp/out"' \
  "slurm submit beta leaves alone the jobs alpha gave: $(grep -v "^#SBATCH" "$tmp/out" | head -3)"
rm -f "$tmp"/s.db*

# ---- running: run --sweep takes the sweep's jobs; a shared job runs once ----
"$colony" run --sweep alpha --db "$db" --quiet || fail=1
"$colony" status --sweep beta --db "$db" >"$tmp/out" || fail=1
check 'grep -Eq "^beta +3 +1 +0 +0 +2 +0 " "$tmp/out" && ! grep -q "^alpha" "$tmp/out"' \
  "once alpha ran, beta has 2 done and 1 pending: $(cat "$tmp/out")"
"$colony" run --sweep beta --db "$db" --quiet || fail=1
check '[ "$(q "$db" "SELECT group_concat(status || attempts, '"' '"') FROM jobs")" = "done1 done1 done1" ] && [ "$(q "$db" "SELECT count(*) FROM events WHERE kind = '"'done'"'")" = 3 ]' \
  "each job ran once: $(q "$db" "SELECT id, status, attempts FROM jobs")"
"$colony" status --db "$db" >"$tmp/out" || fail=1
check 'grep -Eq "^alpha +2 +0 +0 +0 +2 +0 " "$tmp/out" && grep -Eq "^beta +3 +0 +0 +0 +3 +0 " "$tmp/out"' \
  "status counts the shared jobs in both sweeps: $(cat "$tmp/out")"

# ---- aggregate and report: each sweep's ensembles over its own seeds ----
for s in alpha beta; do "$colony" aggregate "$s" --db "$db" >"$tmp/agg-$s" || fail=1; done
check 'grep -q "aggregated alpha: 2 of 2 jobs done, 1 groups" "$tmp/agg-alpha" && grep -q "aggregated beta: 3 of 3 jobs done, 1 groups" "$tmp/agg-beta"' \
  "aggregate sees each sweep's jobs: $(tail -1 "$tmp/agg-alpha"); $(tail -1 "$tmp/agg-beta")"
check '[ "$(q "$db" "SELECT group_concat(sweep || max, '"' '"') FROM (SELECT sweep, max(seeds) AS max FROM ensembles GROUP BY sweep ORDER BY sweep)")" = "alpha2 beta3" ]' \
  "alpha's ensembles are over 2 seeds, beta's over 3: $(q "$db" "SELECT sweep, max(seeds) FROM ensembles GROUP BY sweep")"
"$colony" report --out "$tmp/page" --renders 0 --db "$db" >/dev/null 2>"$tmp/err" || fail=1
seen=$(/usr/bin/python3 - "$tmp/page/data.js" <<'PY'
import json, sys
t = open(sys.argv[1], encoding="utf-8").read()
d = json.loads(t[t.index("{"):t.rstrip().rindex(";")])
sweeps = " ".join("%s:%d" % (s["name"], s["counts"]["done"]) for s in d["sweeps"])
seeds = " ".join(sorted({"%s:%d" % (p["sweep"], max(p["seeds"])) for p in d["profiles"]}))
print(sweeps, seeds, "attempts:%d" % len(d["timeline"]["rows"]))
PY
)
check '[ "$seen" = "alpha:2 beta:3 alpha:2 beta:3 attempts:3" ]' \
  "the report counts each sweep's jobs and seeds, and each attempt once: $seen $(cat "$tmp/err")"

# ---- a version-7 database: each job in the sweep that submitted it ----
mkdir "$tmp/v7"
cp "$db" "$tmp/v7/c.db"
q "$tmp/v7/c.db" "DROP TABLE sweep_jobs; PRAGMA user_version = 7"
cp "$tmp/v7/c.db" "$tmp/v7/bad.db"
"$colony" report --out "$tmp/v7page" --renders 0 --db "$tmp/v7/c.db" >/dev/null 2>"$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && [ "$(q "$tmp/v7/c.db" "PRAGMA user_version")" = 7 ] && grep -q "\"name\":\"beta\",[^}]*\"done\":1" "$tmp/v7page/data.js"' \
  "a read-only command reads a version-7 database as it is: $(cat "$tmp/err")"
"$colony" status --db "$tmp/v7/c.db" >"$tmp/out" 2>"$tmp/err" || fail=1
check '[ "$(q "$tmp/v7/c.db" "PRAGMA user_version")" = 9 ] && [ "$(members "$tmp/v7/c.db")" = "alpha1 alpha2 beta3" ] && grep -Eq "^beta +1 " "$tmp/out"' \
  "a version-7 database migrates, each job in its sweep: $(members "$tmp/v7/c.db") $(cat "$tmp/err")"
"$colony" submit "$tmp/beta.yaml" --db "$tmp/v7/c.db" >"$tmp/out" || fail=1
check 'grep -q "added 0, 3 already existed; 2 of those were" "$tmp/out" && [ "$(members "$tmp/v7/c.db")" = "alpha1 alpha2 beta1 beta2 beta3" ]' \
  "then beta submitted again takes the jobs it shares: $(cat "$tmp/out")"
q "$tmp/v7/bad.db" "UPDATE jobs SET sweep = 'gone' WHERE id = 2"
dump=$(q "$tmp/v7/bad.db" .dump | md5sum)
"$colony" run --db "$tmp/v7/bad.db" --quiet 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -q "cannot migrate to schema version 9: job 2 ([0-9a-f]*) names sweep .gone., which has no row in the sweeps table" "$tmp/err" && [ "$(q "$tmp/v7/bad.db" .dump | md5sum)" = "$dump" ]' \
  "a job naming a missing sweep is refused, named, and nothing changed: $(cat "$tmp/err")"
exit $fail
