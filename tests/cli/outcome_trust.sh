#!/usr/bin/env bash
# What collect trusts of an outcome file with a valid checksum: its slice
# rows must be ones the job's own scene makes (observables, targets, slice
# indices, frames, row count), a done outcome's result file must hold its
# digest, and an outcome planted for a job that a local worker runs under a
# live lease is refused while that worker finishes the job itself. Each
# refusal names the file and what was wrong, and imports nothing.
# usage: outcome_trust.sh COLONY ROOT
set -u
colony=$1 root=$(cd "$2" && pwd)
. "$(dirname "$0")/lib.sh"
T="timeout 120"
demo=$root/jobs/scenes/demo.yaml
outcome() { # file, key, status, digest, summary, slice lines...
  /usr/bin/python3 - "$@" <<'PY'
import hashlib, sys
f, key, status, digest, summary = sys.argv[1:6]
t = (f"colony-outcome 3\nkey {key}\nstatus {status}\ndigest {digest}\nerror -\nprogress 10 0.01 0.1 3\n"
     f"timing 1 1700000000 1700000001\nwhere node1 4711_0\nsummary {summary}\nrates nan nan nan\ncost 30 1 nan\n")
t += "".join(s + "\n" for s in sys.argv[6:])
open(f, "w").write(t + "end " + hashlib.sha256(t.encode()).hexdigest() + "\n")
PY
}
# project FOLDER SCENE STEPS: a one-job sweep of SCENE submitted there and given to Slurm (by
# hand), its run directory made; sets key and d
project() {
  mkdir -p "$1"
  printf 'sweep: p\nscene: %s\nset: {stop.steps: %s}\naxes: {seed: [1]}\n' "$2" "$3" >"$1/p.yaml"
  "$colony" submit "$1/p.yaml" --db "$1/c.db" >/dev/null || fail=1
  key=$(sqlite3 "$1/c.db" "SELECT key FROM jobs") d=$1/runs/${key:0:16}
  mkdir -p "$d" "$1/runs/slurm/inbox"
  "$colony" collect --db "$1/c.db" >/dev/null 2>&1 # runs/ claimed by this database
  sqlite3 "$1/c.db" "UPDATE jobs SET slurm_job = '4711_0'"
}
q() { sqlite3 "$1/c.db" "$2"; } # folder, SQL
untouched() { # folder, case: the job still pending, no slice row, nothing collected
  local got
  got=$(q "$1" "SELECT status, digest IS NULL, (SELECT count(*) FROM slice_stats), (SELECT count(*) FROM events WHERE kind = 'collected') FROM jobs")
  check '[ "$got" = "pending|1|0|0" ]' "$2: nothing imported: $got"
}

# a real result file and its digest: the demo scene's first 2000 steps
$T "$colony" simulate "$demo" --set stop.steps=2000 --out "$tmp/real" --quiet >"$tmp/sim.out" || fail=1
digest=$(sed -n 's/.*digest=\([0-9a-f]*\).*/\1/p' "$tmp/sim.out")
check '[ ${#digest} -eq 64 ] && [ -s "$tmp/real/result.h5" ]' "a result file and its digest: $(cat "$tmp/sim.out")"

# The demo scene analyses 5 coverages (0.2 to 1.0) in 20 slices; its observables do not
# include defects. Each row below is well formed, but not one this scene makes; each case
# has a project of its own.
sum1="1 1 1 1 1 1 1 1 1 1 1 0"
good="slice 0 0.2 0 0.1 S 3 0.5"
for bad in observable target slice frames digest; do
  project "$tmp/$bad" "$demo" 2000
  cp "$tmp/real/result.h5" "$d/result.h5"
  case $bad in
    observable) outcome "$d/outcome.txt" "$key" done "$digest" "$sum1" "$good" "slice 0 0.2 1 0.3 defects_plus 3 0.5"
      want="slice row 2 (frame 0, target 0.20000000000000001, slice 1, defects_plus): the job's scene does not analyse defects_plus" ;;
    target) outcome "$d/outcome.txt" "$key" done "$digest" "$sum1" "slice 0 0.3 0 0.1 S 3 0.5"
      want="its target is none of the scene's 5 coverage targets" ;;
    slice) outcome "$d/outcome.txt" "$key" done "$digest" "$sum1" "$good" "slice 0 0.2 20 0.3 S 3 0.5"
      want="its slice index is not below the scene's 20 slices" ;;
    frames) outcome "$d/outcome.txt" "$key" done "$digest" "6 1 1 1 1 1 1 1 1 1 1 0" "$good"
      want="6 analysed frames, but the job's scene takes at most 5" ;;
    digest) outcome "$d/outcome.txt" "$key" done "$(printf '%064d' 7)" "$sum1" "$good"
      want="$d/outcome.txt: refused: $d/result.h5: the outcome says done with digest 0000000000000000, but the job's result file holds digest ${digest:0:16}" ;;
  esac
  $T "$colony" collect --db "$tmp/$bad/c.db" >"$tmp/out" 2>&1; rc=$?
  check '[ $rc -eq 1 ] && grep -qF "$d/outcome.txt" "$tmp/out" && grep -qF -- "$want" "$tmp/out"' \
    "$bad: refused by name with '$want' (rc $rc): $(head -c 600 "$tmp/out")"
  untouched "$tmp/$bad" "$bad"
  got=$(q "$tmp/$bad" "SELECT count(*) FROM events WHERE kind = 'refused' AND message LIKE '%outcome.txt: refused: %'")
  check '[ "$got" = 1 ]' "$bad: a refused event: $got"
done
# rows the scene makes, with the result file's digest: imported
project "$tmp/a" "$demo" 2000
cp "$tmp/real/result.h5" "$d/result.h5"
outcome "$d/outcome.txt" "$key" done "$digest" "2 1 1 1 1 1 1 1 1 1 1 0" "$good" "slice 0 0.2 19 3 rho_rate_cap 3 0.5" "slice 1 0.40000000000000002 0 0.1 S_aw 3 0.5"
$T "$colony" collect --db "$tmp/a/c.db" >"$tmp/out" 2>&1; rc=$?
got=$(q "$tmp/a" "SELECT status, digest, (SELECT count(*) FROM slice_stats) FROM jobs")
check '[ $rc -eq 0 ] && [ "$got" = "done|$digest|3" ]' \
  "an outcome the scene can make, its result holding its digest: imported (rc $rc, $got): $(head -c 400 "$tmp/out")"

# a scene without analysis makes no slice row
sed '/^analysis:/d' "$demo" >"$tmp/plain.yaml"
project "$tmp/b" "$tmp/plain.yaml" 2000
echo forged >"$d/result.h5"
outcome "$d/outcome.txt" "$key" done "$digest" "$sum1" "$good" "slice 0 0.2 1 0.3 S 3 0.5" "slice 0 0.2 2 0.5 S 3 0.5"
: >"$tmp/b/runs/slurm/inbox/${key:0:16}"
$T "$colony" status --db "$tmp/b/c.db" >"$tmp/out" 2>"$tmp/err"
want="$d/outcome.txt: refused: 1 analysed frames and 3 slice rows, but the job's scene has no analysis"
check 'grep -qF -- "$want" "$tmp/err" && grep -qF "refused outcome files" "$tmp/out"' \
  "no analysis: refused by status, and listed: $(head -c 400 "$tmp/err") $(grep -A2 refused "$tmp/out")"
untouched "$tmp/b" "no analysis"

# An outcome and inbox marker planted for a job a local worker runs under a live lease: the
# worker is caught running and stopped (between its database writes), the planted files are
# refused by status, and the worker, let go on, finishes the job with the digest of the scene.
project "$tmp/c" "$demo" 300000
COLONY_LEASE_S=120 "$colony" run --db "$tmp/c/c.db" --quiet >"$tmp/run.out" 2>&1 &
run=$!
wpid=$(/usr/bin/python3 - "$tmp/c/c.db" <<'PY'
import os, signal, sqlite3, sys, time
db = sqlite3.connect(sys.argv[1], timeout=0.2, isolation_level=None)
end = time.time() + 60
while time.time() < end:
    row = db.execute("SELECT status, lease_owner FROM jobs WHERE lease_expires > ?1", (time.time(),)).fetchone()
    if row and row[0] == "running" and row[1]:
        pid = int(row[1].rsplit(":", 1)[1])
        for _ in range(100):
            os.kill(pid, signal.SIGSTOP)
            try:  # the stopped worker must hold no write lock, or status could not collect
                db.execute("BEGIN IMMEDIATE")
                db.execute("ROLLBACK")
                print(pid)
                sys.exit(0)
            except sqlite3.OperationalError:
                os.kill(pid, signal.SIGCONT)
                time.sleep(0.01)
        break
    if (db.execute("SELECT status FROM jobs").fetchone() or ("",))[0] in ("done", "failed"):
        break
    time.sleep(0.005)
print("-")
PY
)
check '[ "$wpid" != "-" ]' "the worker caught running under its lease: $(sqlite3 "$tmp/c/c.db" "SELECT status, lease_owner FROM jobs")"
if [ "$wpid" != "-" ]; then
  outcome "$d/outcome.txt" "$key" done "$(printf '%064d' 7)" "0 1 1 1 1 1 1 1 1 1 1 0"
  : >"$tmp/c/runs/slurm/inbox/${key:0:16}"
  $T "$colony" status --db "$tmp/c/c.db" >"$tmp/out" 2>"$tmp/err"
  check 'grep -qF "$d/outcome.txt: the job is running under a live lease of a local worker" "$tmp/err"' "the planted outcome refused: $(head -c 400 "$tmp/err")"
  got=$(q "$tmp/c" "SELECT count(*) FROM events WHERE kind = 'refused' AND message LIKE '%live lease%'; SELECT status, digest IS NULL FROM jobs")
  check '[ "$got" = "$(printf "1\nrunning|1")" ]' "a refused event, the job still running: $got"
  kill -CONT "$wpid"
fi
wait "$run"; rc=$?
want=$($T "$colony" simulate "$demo" --set stop.steps=300000 --no-output --quiet | sed -n 's/.*digest=\([0-9a-f]*\).*/\1/p')
got=$(q "$tmp/c" "SELECT status, digest, steps FROM summaries JOIN jobs ON jobs.id = job")
check '[ $rc -eq 0 ] && [ ${#want} -eq 64 ] && [ "$got" = "done|$want|300000" ]' \
  "the worker finished the job with its own digest (rc $rc, want ${want:0:16}): $got $(cat "$tmp/run.out")"
$T "$colony" status --db "$tmp/c/c.db" >/dev/null 2>"$tmp/err"
got=$(q "$tmp/c" "SELECT count(*) FROM events WHERE kind = 'collected'")
check '[ ! -e "$tmp/c/runs/slurm/inbox/${key:0:16}" ] && [ "$got" = 0 ]' \
  "the marker goes once the job is done, and the planted outcome is never imported: $(cat "$tmp/err")"
exit $fail
