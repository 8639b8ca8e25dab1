#!/usr/bin/env bash
# Links planted in a run directory, before and during a run, never redirect
# a write: a victim file outside stays byte for byte as it was, nothing is
# written outside the run directory that was checked, and the job still
# ends with the digest of an undisturbed run. The mid-run plantings happen
# at fixed moments: COLONY_FAULT_STOP_AT stops the process there (SIGSTOP),
# the files are changed, SIGCONT continues it. No race decides anything.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
export COLONY_LEASE_S=1
sweep=$root/tests/sweeps/resume.yaml
q() { "$colony" query --db "$1" --format csv "$2" | tail -n +2; }
sha_tree() { (cd "$1" && find . -print0 | sort -z | xargs -0 -I{} sh -c 'if [ -f "{}" ]; then sha256sum "{}"; else echo "{}"; fi'); }
echo precious >"$tmp/victim"
mkdir -p "$tmp/outside" && echo precious >"$tmp/outside/keep"
victim=$(sha256sum <"$tmp/victim") outside=$(sha_tree "$tmp/outside")
untouched() { # what: the victim and the folder outside as they were
  check '[ "$(sha256sum <"$tmp/victim")" = "$victim" ]' "$1: the victim file is as it was"
  check '[ "$(sha_tree "$tmp/outside")" = "$outside" ]' "$1: nothing written in the folder outside"
}
ref=$("$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.6 --no-output --quiet | sed 's/.*digest=//')

# starts "$@" in the background, its output to $tmp/out.$1 and $tmp/err.$1 (the first
# word names the case); waits until a process of it stopped itself and sets pid to it
start_stopped() {
  local name=$1 i
  shift
  pid=""
  "$@" >"$tmp/out.$name" 2>"$tmp/err.$name" &
  for i in $(seq 1 600); do
    pid=$(sed -n 's/^colony: process \([0-9]*\) stopped at.*/\1/p' "$tmp/err.$name" | head -1)
    if [ -n "$pid" ] && [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" = T ]; then return 0; fi
    sleep 0.05
  done
  pid=""
}
finish() { # db: run until the job is done (resuming), at most 4 times
  local i
  for i in 1 2 3 4; do
    [ "$(q "$1" "SELECT status FROM jobs")" = done ] && return 0
    sleep 1.1
    "$colony" run --db "$1" --quiet 2>>"$tmp/err.finish"
  done
}
project() { # folder: the sweep submitted there; prints the job's run directory
  mkdir -p "$1" && "$colony" submit "$sweep" --db "$1/c.db" >/dev/null || fail=1
  echo "$1/$(q "$1/c.db" "SELECT dir FROM jobs")"
}

# 1. before the run: links at the working names an older colony used (and the pid's);
#    the run writes none of them through
d=$(project "$tmp/p1")
mkdir -p "$d"
for n in checkpoint.h5.tmp result.h5.tmp.1 outcome.txt.tmp checkpoint.sums.tmp; do ln -s "$tmp/victim" "$d/$n"; done
for n in $(seq $$ $(($$ + 40))); do ln -s "$tmp/victim" "$d/result.h5.tmp.$n"; done
"$colony" run --db "$tmp/p1/c.db" --quiet 2>"$tmp/err.p1"
check '[ "$(q "$tmp/p1/c.db" "SELECT status || digest FROM jobs")" = "done$ref" ]' \
  "links planted before: the job is done with the undisturbed digest ($(head -c 300 "$tmp/err.p1"))"
check '[ -f "$d/result.h5" ] && [ ! -L "$d/result.h5" ]' "result.h5 is a file"
untouched "links planted at working names before"
# a link at a final name the worker reads or replaces: the job is refused, left as it is
d=$(project "$tmp/p1b")
mkdir -p "$d" && ln -s "$tmp/victim" "$d/result.h5"
"$colony" run --db "$tmp/p1b/c.db" --quiet 2>"$tmp/err.p1b"
check 'grep -q "result.h5 is on the way and it is a symbolic link" "$tmp/err.p1b" && [ "$(q "$tmp/p1b/c.db" "SELECT status FROM jobs")" = pending ]' \
  "a link at result.h5: refused, the job left pending ($(head -c 300 "$tmp/err.p1b"))"
untouched "link at result.h5 before"

# 2. during a checkpoint: every working file in the directory swapped for a link, and
#    links at result.h5 and outcome.txt; the checkpoint is refused, not published
d=$(project "$tmp/p2")
COLONY_FAULT_STOP_AT=checkpoint-written:3 start_stopped p2 "$colony" run --db "$tmp/p2/c.db" --quiet
check '[ -n "$pid" ]' "the run stopped in its third checkpoint: $(head -c 300 "$tmp/err.p2")"
check '[ -n "$pid" ] && [ ! -d "/proc/$pid/fd/0" ]' "the worker's standard input is still its own, not the held run directory"
swapped=0
for f in "$d"/*.tmp.*; do
  [ -f "$f" ] || continue
  rm -f "$f" && ln -s "$tmp/victim" "$f" && swapped=$((swapped + 1))
done
ln -s "$tmp/victim" "$d/result.h5"
ln -s "$tmp/victim" "$d/outcome.txt"
check '[ $swapped -ge 1 ]' "a working file was there to swap: $(ls "$d")"
kill -CONT "$pid"
wait
why=$(q "$tmp/p2/c.db" "SELECT status || ': ' || error FROM jobs")
check 'case "$why" in *"interrupted: "*"checkpoint.h5.tmp."*"the working file was replaced while it was written"*) true ;; *) false ;; esac' \
  "the swapped working file is refused, the job left resumable: $why"
check '[ -f "$d/checkpoint.h5" ] && [ ! -L "$d/checkpoint.h5" ]' "the previous checkpoint is left where it was"
untouched "working files swapped for links mid-checkpoint"
"$colony" run --db "$tmp/p2/c.db" --quiet 2>"$tmp/err.p2b"
check 'grep -q "result.h5 is on the way and it is a symbolic link" "$tmp/err.p2b"' "the planted result.h5 stops the next run: $(head -c 300 "$tmp/err.p2b")"
rm -f "$d"/*.tmp.* "$d/result.h5" # the planted links: a user removes what someone planted
finish "$tmp/p2/c.db"
check '[ "$(q "$tmp/p2/c.db" "SELECT status || digest FROM jobs")" = "done$ref" ]' \
  "resumed after the refusal: done with the undisturbed digest ($(tail -c 300 "$tmp/err.finish"))"
check '[ -f "$d/result.h5" ] && [ ! -L "$d/result.h5" ]' "result.h5 is the result, not the planted link"
untouched "after the resumed run"

# 3. during a checkpoint: the run directory itself swapped for a link to a folder
#    outside; the job goes on in the directory it checked and opened
d=$(project "$tmp/p3")
COLONY_FAULT_STOP_AT=checkpoint-written:2 start_stopped p3 "$colony" run --db "$tmp/p3/c.db" --quiet
check '[ -n "$pid" ]' "the run stopped in its second checkpoint: $(head -c 300 "$tmp/err.p3")"
mv "$d" "$d.moved" && ln -s "$tmp/outside" "$d"
kill -CONT "$pid"
wait
untouched "run directory swapped for a link mid-run"
check '[ -f "$d.moved/result.h5" ] && [ -f "$d.moved/checkpoint.h5" ]' "the job's files are in the directory it opened: $(ls "$d.moved")"
check '[ "$(q "$tmp/p3/c.db" "SELECT digest FROM jobs")" = "$ref" ]' "and its digest is the undisturbed one ($(tail -c 300 "$tmp/err.p3"))"

# 4. while a result is published: a link at result.h5 is replaced, not followed
d=$(project "$tmp/p4")
COLONY_FAULT_STOP_AT=result-written start_stopped p4 "$colony" run --db "$tmp/p4/c.db" --quiet
check '[ -n "$pid" ]' "the run stopped before publishing its result: $(head -c 300 "$tmp/err.p4")"
rm -f "$d/result.h5" && ln -s "$tmp/victim" "$d/result.h5"
kill -CONT "$pid"
wait
check '[ "$(q "$tmp/p4/c.db" "SELECT status || digest FROM jobs")" = "done$ref" ] && [ -f "$d/result.h5" ] && [ ! -L "$d/result.h5" ]' \
  "result published over the planted link: $(tail -c 300 "$tmp/err.p4")"
untouched "link at the result's name mid-run"

# 5. colony simulate --out: its directory swapped mid-run, and a link at result.h5 before
mkdir -p "$tmp/sim"
ln -s "$tmp/victim" "$tmp/sim/result.h5"
"$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.6 --out "$tmp/sim" --quiet >/dev/null 2>"$tmp/err.sim"
check '[ -f "$tmp/sim/result.h5" ] && [ ! -L "$tmp/sim/result.h5" ]' "simulate --out replaces a link at result.h5: $(head -c 300 "$tmp/err.sim")"
untouched "simulate --out over a link"
COLONY_FAULT_STOP_AT=result-written start_stopped sim2 "$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.6 --out "$tmp/sim2" --quiet
check '[ -n "$pid" ]' "simulate stopped before publishing: $(head -c 300 "$tmp/err.sim2")"
mv "$tmp/sim2" "$tmp/sim2.moved" && ln -s "$tmp/outside" "$tmp/sim2"
kill -CONT "$pid"
wait
check '[ -f "$tmp/sim2.moved/result.h5" ]' "simulate's result is in the directory it opened"
check '! grep -q /proc/ "$tmp/err.sim2"' "messages name the directory, not a /proc path"
untouched "simulate's directory swapped mid-run"

# 6. colony slurm task (Slurm replaced by stubs that only take the submission): a
#    checkpoint's working file swapped for a link and links at outcome.txt and
#    checkpoint.sums mid-run; the outcome replaces its link, the sums too
mkdir -p "$tmp/bin"
printf '#!/bin/sh\necho 4242\n' >"$tmp/bin/sbatch"
printf '#!/bin/sh\n[ "$1 $2" = "show config" ] && { echo "MaxArraySize = 1001"; exit 0; }\nexit 1\n' >"$tmp/bin/scontrol"
chmod +x "$tmp/bin/sbatch" "$tmp/bin/scontrol"
d=$(project "$tmp/p6")
PATH=$tmp/bin:$PATH "$colony" slurm submit resume --db "$tmp/p6/c.db" >"$tmp/out.p6" 2>&1 || fail=1
list=$(ls "$tmp"/p6/runs/slurm/*.list 2>/dev/null | head -1)
check '[ -n "$list" ] && [ -f "$d/task.txt" ]' "the task list and the job's task file: $(head -c 300 "$tmp/out.p6")"
COLONY_FAULT_STOP_AT=checkpoint-written:2 start_stopped p6 "$colony" slurm task --list "$list" --index 0
check '[ -n "$pid" ]' "the task stopped in its second checkpoint: $(head -c 300 "$tmp/err.p6")"
for f in "$d"/checkpoint.h5.tmp.*; do rm -f "$f" && ln -s "$tmp/victim" "$f"; done
rm -f "$d/checkpoint.sums" && ln -s "$tmp/victim" "$d/checkpoint.sums"
ln -s "$tmp/victim" "$d/outcome.txt"
kill -CONT "$pid"
wait
check '[ -f "$d/outcome.txt" ] && [ ! -L "$d/outcome.txt" ] && grep -q "^status interrupted" "$d/outcome.txt" && grep -q "replaced while it was written" "$d/outcome.txt"' \
  "the task's outcome replaced the planted link and says why it stopped: $(head -c 300 "$d/outcome.txt" 2>&1)"
untouched "slurm task: working files and outcome swapped for links mid-run"
rm -f "$d"/checkpoint.h5.tmp.* "$d/checkpoint.sums"
"$colony" slurm task --list "$list" --index 0 2>"$tmp/err.p6b"
check 'grep -q "^status done" "$d/outcome.txt" && grep -q "^digest $ref" "$d/outcome.txt"' "the task run again: done with the undisturbed digest ($(tail -c 300 "$tmp/err.p6b"))"
untouched "slurm task run again"
exit $fail
