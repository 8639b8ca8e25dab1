#!/usr/bin/env bash
# Bounded jobs: a run that makes no progress towards its stop fails with
# the reason (guards.no_progress, docs/robustness.md), and a job keeps the
# checkpoint of where it stood; resuming it fails at the same step. A run
# with no cell left stops at once. Scenes that progress are unaffected.
set -u
colony=$(realpath "$1") root=$2
. "$(dirname "$0")/lib.sh"
export COLONY_LEASE_S=5
scenes=$root/tests/scenes/stall
q() { "$colony" query --db "$1" --format csv "$2" | tail -n +2; }

# outlets remove the cells as fast as they are made: stopped near t = 2.4 h
timeout 60 "$colony" simulate "$scenes/outlets.yaml" --no-output --quiet >"$tmp/out" 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ]' "a stalled run exits 1 (got $rc; 124: it ran on)"
check 'grep -q "no progress towards stop.cells = 10 at step [0-9]* (t = 2.4[0-9]* h): since t = [0-9.]* h the colony has held at most 2 cells" "$tmp/err"' \
  "the reason names the stop, the step and the count: $(cat "$tmp/err")"
check 'grep -q "past guards.no_progress = 10 lifetimes of the slowest newborn (0.233 h each)" "$tmp/err"' \
  "the reason names the bound: $(cat "$tmp/err")"
check '[ ! -s "$tmp/out" ]' "no summary line for a failed run"
step10=$(sed -n 's/.* at step \([0-9]*\) .*/\1/p' "$tmp/err")

# the bound is a scene key: twice the lifetimes, a later stop
timeout 60 "$colony" simulate "$scenes/outlets.yaml" --set guards.no_progress=20 --no-output --quiet 2>"$tmp/err20"
step20=$(sed -n 's/.* at step \([0-9]*\) .*/\1/p' "$tmp/err20")
check '[ -n "$step10" ] && [ -n "$step20" ] && [ "$step20" -gt "$step10" ]' \
  "guards.no_progress = 20 stops later: step ${step20:-none} vs ${step10:-none}"
check 'grep -q "guards.no_progress = 20 lifetimes" "$tmp/err20"' "the key's value is named: $(cat "$tmp/err20")"

# no cell left: stopped at once
timeout 60 "$colony" simulate "$scenes/emptied.yaml" --no-output --quiet 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ]' "an emptied colony exits 1 (got $rc)"
check 'grep -q "no progress is possible at step [0-9]* (t = [0-9.]* h): no cell is left (0 cells, coverage 0, 2 removed at the outlets), so stop.cells = 3 cannot be reached" "$tmp/err"' \
  "the reason says no cell is left: $(cat "$tmp/err")"

# a job: failed with the reason, its checkpoint kept
db=$tmp/stall.db
"$colony" submit "$root/tests/sweeps/stall.yaml" --db "$db" >/dev/null
(cd "$tmp" && timeout 120 "$colony" run --db "$db" --quiet)
check '[ "$(q "$db" "SELECT status FROM jobs")" = failed ]' "the job is failed: $(q "$db" "SELECT status FROM jobs")"
err=$(q "$db" "SELECT error FROM jobs")
check '[[ "$err" == *"no progress towards stop.cells = 10 at step $step10 "* ]]' "the job's error is the reason: $err"
ckpt=$tmp/$(q "$db" "SELECT checkpoint FROM jobs")  # stored relative to the database's folder
check '[ "$ckpt" != "$tmp/" ] && [ -f "$ckpt" ]' "the job's checkpoint is kept: '$ckpt'"
check '[ "$(h5dump -a /checkpoint/step "$ckpt" 2>/dev/null | sed -n "s/.*(0): \([0-9]*\).*/\1/p")" = "$step10" ]' \
  "the checkpoint holds the step it stopped at ($step10)"
check '[ "$(h5dump -a /checkpoint/stall_cells "$ckpt" 2>/dev/null | sed -n "s/.*(0): \([0-9]*\).*/\1/p")" = 2 ]' \
  "the checkpoint holds the last progress (2 cells)"
# resumed (one attempt), it stops where it stood: the last progress is part of the checkpoint
(cd "$tmp" && timeout 120 "$colony" run --db "$db" --retry-failed --limit 1 2>"$tmp/resume.err")
check 'grep -q "(resuming)" "$tmp/resume.err"' "the failed job resumes from its checkpoint: $(cat "$tmp/resume.err")"
err2=$(q "$db" "SELECT error FROM jobs")
check '[ "$err2" = "$err" ]' "resumed, the same reason at the same step: $err2"

# scenes that progress: unaffected, and their canonical JSON has no new key
check '"$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.2 --no-output --quiet >/dev/null' \
  "a normal scene runs to its stop"
for s in "$root"/jobs/scenes/*.yaml; do
  check '! "$colony" scene "$s" | grep -q no_progress' "$(basename "$s")'s canonical JSON names no guards.no_progress"
done
exit $fail
