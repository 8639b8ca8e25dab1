#!/usr/bin/env bash
# Exact resume: a job stopped by SIGTERM, and another by SIGKILL, at several
# points (including in the middle of a checkpoint write, and a disk that
# fills during one), then resumed, ends with the same final-state digest as
# the same job run uninterrupted, and a job's wall time counts each attempt
# once. A corrupted checkpoint falls back to the previous one.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
export COLONY_LEASE_S=1
sweep=$root/tests/sweeps/resume.yaml
q() { "$colony" query --db "$1" --format csv "$2" | tail -n +2; }
# a path the database stores (relative to its folder), as a path here
at() { echo "$(dirname "$1")/$(q "$1" "$2")"; }
# each database in a folder of its own: runs/ beside it is that database's
mkdir -p "$tmp"/{ref,vref,s1,s2,s3,s4,s5,s6,k,f,c,v}

# the reference: uninterrupted
"$colony" submit "$sweep" --db "$tmp/ref/c.db" >/dev/null
"$colony" run --db "$tmp/ref/c.db" --quiet || { echo "reference run failed"; exit 1; }
ref=$(q "$tmp/ref/c.db" "SELECT digest FROM jobs")
check '[ ${#ref} -eq 64 ]' "reference digest: $ref"
# bytes of an HDF5 file that no object uses (h5stat's "unaccounted space")
unaccounted() { h5stat -S "$1" | sed -n 's/.*Unaccounted space: *\([0-9]*\) bytes.*/\1/p'; }
ref_dead=$(unaccounted "$(at "$tmp/ref/c.db" "SELECT result FROM jobs")")
# the same scene through colony simulate gives the same digest
sim=$("$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.6 --no-output --quiet | sed 's/.*digest=//')
check '[ "$sim" = "$ref" ]' "simulate and run agree: $sim vs $ref"

finish() { # db: run until done (resuming), at most 6 times
  local i now
  for i in 1 2 3 4 5 6; do
    now=$(q "$1" "SELECT status FROM jobs")
    [ "$now" = done ] && return 0
    sleep 1.1 # let a dead worker's lease expire
    "$colony" run --db "$1" --quiet
  done
}

n=0
for sig in TERM KILL; do
  for delay in 0.3 0.7 1.2; do
    n=$((n + 1)); db=$tmp/s$n/c.db
    "$colony" submit "$sweep" --db "$db" >/dev/null
    "$colony" run --db "$db" --quiet & pid=$!
    sleep $delay
    kill -$sig $pid 2>/dev/null
    wait $pid 2>/dev/null
    st=$(q "$db" "SELECT status FROM jobs")
    if [ "$sig" = TERM ]; then
      check '[ "$st" = interrupted ] || [ "$st" = done ]' "SIGTERM after ${delay}s leaves the job interrupted (got $st)"
      [ "$st" = interrupted ] && check '[ -n "$(q "$db" "SELECT checkpoint FROM jobs")" ]' "SIGTERM writes a checkpoint"
    fi
    finish "$db"
    d=$(q "$db" "SELECT digest FROM jobs")
    check '[ "$d" = "$ref" ]' "SIG$sig after ${delay}s, resumed: digest $d vs $ref"
    resumed=$(q "$db" "SELECT count(*) FROM events WHERE kind = 'resumed'")
    # the resumed result holds no more dead space than the uninterrupted one
    # (the checkpoint's state, dropped on resume, must not stay in the file)
    dead=$(unaccounted "$(at "$db" "SELECT result FROM jobs")")
    check '[ -n "$dead" ] && [ "$dead" -le $((ref_dead + 8192)) ]' "SIG$sig after ${delay}s, resumed: result.h5 holds $dead bytes of unused space, the uninterrupted one $ref_dead"
    [ "$st" != done ] && check '[ "$resumed" -ge 1 ] || [ "$sig" = KILL ]' "resume logged (SIG$sig after ${delay}s)"
    # stopped cleanly, the job's wall time (each attempt once) is the result's
    # (the runs that made its state): not the first attempt counted twice
    if [ "$sig" = TERM ] && [ "$st" = interrupted ]; then
      rw=$(h5dump -m %.6f -a /colony/wall_s "$(at "$db" "SELECT result FROM jobs")" | sed -n 's/.*(0): *//p')
      for tab in jobs summaries; do
        w=$(q "$db" "SELECT wall_s FROM $tab")
        check 'awk -v a="$w" -v b="$rw" "BEGIN { exit !(b > 0 && a < b + 0.2 && a > b - 0.2) }"' "SIGTERM after ${delay}s, resumed: $tab.wall_s $w s, the result's wall_s $rw s"
      done
    fi
  done
done

# killed in the middle of writing checkpoint 3: the previous one is intact
db=$tmp/k/c.db
"$colony" submit "$sweep" --db "$db" >/dev/null
( COLONY_FAULT=ckpt-kill=3 "$colony" run --db "$db" --quiet 2>/dev/null ) 2>/dev/null
check '[ "$(q "$db" "SELECT status FROM jobs")" = running ]' "killed during a checkpoint write: job still marked running"
check 'ls "$(at "$db" "SELECT dir FROM jobs")"/checkpoint.h5.tmp.* >/dev/null 2>&1' "the half-written checkpoint is left under its working name"
# no checkpoint falls due in the attempt that resumes it (the cadence turned
# off in the database), so none is written over the half-written one
sqlite3 "$db" "UPDATE sweeps SET ckpt_every_steps = 0, ckpt_every_seconds = 0"
finish "$db"
check '[ "$(q "$db" "SELECT digest FROM jobs")" = "$ref" ]' "killed during a checkpoint write, resumed: same digest"
check '! ls "$(at "$db" "SELECT dir FROM jobs")"/*.tmp* >/dev/null 2>&1' "the half-written checkpoint goes when the job is taken up again: $(ls "$(at "$db" "SELECT dir FROM jobs")")"
check '[ "$(q "$db" "SELECT count(*) FROM events WHERE kind = '"'"'resumed'"'"'")" -ge 1 ]' "resumed from the previous checkpoint"

# the disk fills during checkpoint 2: the job is interrupted, resumable
db=$tmp/f/c.db
"$colony" submit "$sweep" --db "$db" >/dev/null
COLONY_FAULT=ckpt-enospc=2 "$colony" run --db "$db" --quiet 2>/dev/null
check '[ "$(q "$db" "SELECT status FROM jobs")" = interrupted ]' "disk full: job interrupted"
check 'q "$db" "SELECT error FROM jobs" | grep -q "No space left"' "disk full: the error says so: $(q "$db" "SELECT error FROM jobs")"
finish "$db"
check '[ "$(q "$db" "SELECT digest FROM jobs")" = "$ref" ]' "disk full, resumed: same digest"

# a corrupted checkpoint: the previous one is used, and the event says why
db=$tmp/c/c.db
"$colony" submit "$sweep" --db "$db" >/dev/null
"$colony" run --db "$db" --quiet & pid=$!
sleep 1.0; kill -TERM $pid; wait $pid 2>/dev/null
if [ "$(q "$db" "SELECT status FROM jobs")" = interrupted ]; then
  ck=$(at "$db" "SELECT checkpoint FROM jobs")
  check '[ -f "$ck.prev" ]' "the previous checkpoint is kept beside the last"
  truncate -s 1000 "$ck"
  "$colony" run --db "$db" --quiet
  check '[ "$(q "$db" "SELECT count(*) FROM events WHERE kind = '"'"'checkpoint-fallback'"'"'")" -ge 1 ]' "corrupted checkpoint detected and logged: $(q "$db" "SELECT kind || ': ' || message FROM events WHERE kind LIKE 'checkpoint-%'")"
  finish "$db"
  check '[ "$(q "$db" "SELECT digest FROM jobs")" = "$ref" ]' "resumed from the previous checkpoint: same digest"
else
  echo "note: job finished before SIGTERM; corrupted-checkpoint case not exercised"; fail=1
fi

# adaptive, euler_stable and implicit steps: stopped twice by SIGTERM on one
# worker, then resumed, each job ends in its uninterrupted digest
vs=$root/tests/sweeps/resume-variable.yaml
"$colony" submit "$vs" --db "$tmp/vref/c.db" >/dev/null
"$colony" run -j 2 --db "$tmp/vref/c.db" --quiet
db=$tmp/v/c.db
"$colony" submit "$vs" --db "$db" >/dev/null
for delay in 0.4 0.8; do
  "$colony" run --db "$db" --quiet & pid=$!
  sleep $delay; kill -TERM $pid 2>/dev/null; wait $pid 2>/dev/null
done
check '[ "$(q "$db" "SELECT count(*) FROM events WHERE kind = '"'"'interrupted'"'"'")" -ge 1 ]' "variable steps: interrupted at least once"
finish "$db"
got=$(q "$db" "SELECT params || digest FROM jobs ORDER BY key")
want=$(q "$tmp/vref/c.db" "SELECT params || digest FROM jobs ORDER BY key")
check '[ -n "$want" ] && [ "$got" = "$want" ]' "variable steps resumed: same digests (got $got, want $want)"
exit $fail
