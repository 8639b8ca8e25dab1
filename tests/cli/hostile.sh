#!/usr/bin/env bash
# Hostile input: every case is refused with file:line:column and a clear
# message, exit 1, nothing written, and no crash or hang (each command runs
# under a timeout; a signal or 124 fails the check).
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
db=$tmp/h.db
scene=$root/jobs/scenes/demo.yaml
T="timeout 60"
write() { printf '%s\n' "$2" >"$tmp/$1.yaml"; }
refused() { # name, expected "line:col: message" (after the file name), command...
  local name=$1 want=$2; shift 2
  $T "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  check '[ $rc -eq 1 ]' "$name: exit 1 (got $rc: $(head -c 300 "$tmp/err"))"
  check 'grep -qF -- "$want" "$tmp/err"' "$name: expected '$want', got: $(head -c 300 "$tmp/err")"
}
sweep() { # name, expected, yaml
  write "$1" "$3"
  refused "$1" "$tmp/$1.yaml:$2" "$colony" submit "$tmp/$1.yaml" --db "$db"
  check '[ ! -e "$db" ]' "$1: no database written"
}

# ranges whose size overflows, and bounds beyond a long long
sweep range_overflow "3:47: a range from -9223372036854775808 to 9223372036854775807 is too long (at most 1000000 values)" "sweep: x
scene: $scene
axes: {seed: {from: -9223372036854775808, to: 9223372036854775807}}"
sweep range_beyond_long "3:21: from must be a whole number between" "sweep: x
scene: $scene
axes: {seed: {from: -99999999999999999999, to: 1}}"
# 32 top-level sets + 32 case sets + 64 zips + 64 axes: more assignments than the old fixed array
/usr/bin/python3 - "$tmp/many.yaml" "$scene" <<'PY'
import sys
paths = ["seed", "stop.steps", "stop.time", "stop.cells", "surface.kind", "cells.diameter", "cells.drag", "effects.growth.rate",
         "effects.growth.spread", "effects.division.length", "effects.contact.stiffness", "integrator.dt", "neighbours.skin",
         "output.frame_every", "output.series_every", "analysis.slices", "analysis.bin_width", "analysis.velocity_window",
         "analysis.bulk_min_coverage", "guards.stability", "guards.max_overlap", "name", "initial.kind", "initial.length",
         "initial.angle", "effects.noise.amplitude", "effects.noise.form", "effects.noise.reference_dt", "output.stress",
         "output.analysis_frames", "analysis.every", "integrator.method"]
vals = {"surface.kind": "plane", "name": "n", "initial.kind": "single", "effects.noise.form": "white", "output.stress": "false",
        "output.analysis_frames": "false", "integrator.method": "euler", "effects.growth.spread": "0.5", "analysis.slices": "20",
        "analysis.bulk_min_coverage": "0.6", "guards.stability": "2", "seed": "1", "stop.steps": "10", "stop.cells": "100"}
units = {"stop.time": "1 h", "cells.diameter": "1 um", "cells.drag": "200 Pa*h", "effects.growth.rate": "3 um/h",
         "effects.division.length": "6 um", "effects.contact.stiffness": "4 MPa", "integrator.dt": "0.072 s", "neighbours.skin": "0.5 um",
         "output.frame_every": "1 h", "output.series_every": "0.01 h", "analysis.bin_width": "2 um", "analysis.velocity_window": "0.05 h",
         "guards.max_overlap": "0 um", "initial.length": "2 um", "initial.angle": "0 deg", "effects.noise.amplitude": "1000 pN",
         "effects.noise.reference_dt": "0.072 s", "analysis.every": "1 h"}
v = lambda p: vals.get(p) or units[p]
m = lambda d: "{" + ", ".join(f"{p}: {x}" for p, x in d) + "}"
s = [(p, v(p)) for p in paths]
lst = [(p, "[" + v(p) + "]") for p in paths]
lst2 = lst + [(p.replace("stop.", "stop.") , x) for p, x in []]
with open(sys.argv[1], "w") as f:
    f.write("sweep: many\nscene:\n  surface: {kind: plane}\n  effects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
            "  initial: {kind: single}\n  stop: {steps: 10}\n  analysis: {}\n")
    f.write("set: " + m(s) + "\nzip: " + m(lst) + "\naxes: " + m(lst) + "\n")
    f.write("cases:\n  - {set: " + m(s) + ", zip: " + m(lst) + ", axes: " + m(lst) + "}\n")
PY
$T "$colony" submit "$tmp/many.yaml" --db "$tmp/many.db" --dry-run >"$tmp/out" 2>"$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && grep -q "sweep many: 1 jobs" "$tmp/out"' "192 assignments in one job expand (rc $rc): $(head -c 300 "$tmp/err") $(cat "$tmp/out")"
# checkpoint cadences out of range
sweep every_steps_huge "3:27: checkpoint.every_steps must be a positive whole number" "sweep: x
scene: $scene
checkpoint: {every_steps: 1e19}
axes: {seed: [1]}"
sweep every_seconds_inf "3:29: checkpoint.every_seconds must be a positive finite number" "sweep: x
scene: $scene
checkpoint: {every_seconds: inf}
axes: {seed: [1]}"
long=$(printf 'n%.0s' $(seq 200))
sweep long_name "1:8: sweep name is 200 characters long (at most 127)" "sweep: $long
scene: $scene
axes: {seed: [1]}"
sweep dot_name "1:8: sweep name '..' may hold" "sweep: ..
scene: $scene
axes: {seed: [1]}"
# the total size, before anything is expanded
sweep too_many_jobs "5:3: the sweep expands to more than 100000 jobs (over 100000 in this case)" "sweep: x
scene: $scene
axes:
  seed: {from: 1, to: 999999}
  stop.coverage: [0.1, 0.2]"
sweep too_many_in_all "5:13: the sweep expands to more than 100000 jobs (60000 in this case)" "sweep: x
scene: $scene
cases:
  - {axes: {seed: {from: 1, to: 60000}}}
  - {axes: {seed: {from: 1, to: 60000}}}"
# the case past the limit has neither axes nor zip: the error points at the case itself
sweep past_limit_without_axes "5:5: the sweep expands to more than 100000 jobs (1 in this case)" "sweep: x
scene: $scene
cases:
  - {axes: {seed: {from: 1, to: 100000}}}
  - {set: {stop.coverage: 0.2}}"
# a sweep within the limit, with duplicates across cases, expands and counts each job once
write dups "sweep: d
scene: $scene
cases:
  - {axes: {seed: {from: 1, to: 3000}}}
  - {axes: {seed: {from: 2001, to: 5000}}}"
$T "$colony" submit "$tmp/dups.yaml" --db "$tmp/d.db" --dry-run >"$tmp/out" 2>"$tmp/err"
check 'grep -q "sweep d: 5000 jobs" "$tmp/out"' "overlapping cases count each job once: $(cat "$tmp/out" "$tmp/err" | head -c 300)"

# --set: names are one path component, never a way out of the output directory
refused set_name_path "--set name=../../x: name '../../x' must be one path component" "$colony" simulate "$scene" --set name=../../x --quiet
check '[ ! -e "$tmp/../x" ] && [ ! -e out/../../x ]' "nothing written outside"
# a 50,000-deep flow sequence: refused at the depth limit, no stack overflow
/usr/bin/python3 -c 'import sys; sys.stdout.write("surface: " + "[" * 50000 + "]" * 50000 + "\n")' >"$tmp/deep.yaml"
refused deep "$tmp/deep.yaml:1:73: lists and maps nested deeper than 64 levels" "$colony" scene "$tmp/deep.yaml"
# deep nesting through --set too
refused deep_set "lists and maps nested deeper than 64 levels" "$colony" scene "$scene" --set "name=$(printf '[%.0s' $(seq 100))"

# an error in a scene read from a named pipe: reported with its line, no hang
mkfifo "$tmp/pipe.yaml"
printf 'surface: {kind: plane}\neffects: {growth: {}}\ninitial: {kind: single}\nstop: {cels: 10}\n' >"$tmp/pipe.yaml" &
refused pipe "$tmp/pipe.yaml:4:8: unknown key 'cels' in stop" "$colony" scene "$tmp/pipe.yaml"
check 'grep -qF "| stop: {cels: 10}" "$tmp/err"' "pipe: the line is shown from the text read: $(cat "$tmp/err")"
wait

# a damaged database row (a job with no directory, or no scene, as a hand
# edit might leave it): colony run refuses the job and changes nothing
write small "sweep: e
scene: $scene
set: {stop.coverage: 0.05}
axes: {seed: [1]}"
"$colony" submit "$tmp/small.yaml" --db "$tmp/e0.db" >/dev/null || fail=1
for col in dir scene; do
  cp "$tmp/e0.db" "$tmp/e.db"
  sqlite3 "$tmp/e.db" "UPDATE jobs SET $col = ''"
  before=$(sqlite3 "$tmp/e.db" "SELECT status, attempts FROM jobs; SELECT count(*) FROM events")
  refused "empty jobs.$col" "the database is damaged: job" "$colony" run --db "$tmp/e.db" --quiet
  check 'grep -qF "has no $([ $col = dir ] && echo directory || echo scene)" "$tmp/err"' "empty jobs.$col: named: $(cat "$tmp/err")"
  check '[ "$(sqlite3 "$tmp/e.db" "SELECT status, attempts FROM jobs; SELECT count(*) FROM events")" = "$before" ]' "empty jobs.$col: the row and the events unchanged"
  check '[ ! -e "$tmp/runs" ]' "empty jobs.$col: no job directory made"
done

# paths the database stores are relative to its folder (runs/<key>) and must
# stay under its runs/ with no symbolic link on the way; runs/ belongs to one
# database. A job stopped deterministically: killed while writing its second
# checkpoint (the first is the one to resume from).
write ck "sweep: p
scene: $scene
set: {stop.steps: 40000}
checkpoint: {every_steps: 10000}
axes: {seed: [1]}"
sha_tree() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
killed_run() { # folder: the sweep submitted there, its job killed in its second checkpoint
  mkdir -p "$1" && "$colony" submit "$tmp/ck.yaml" --db "$1/c.db" >/dev/null || fail=1
  local k=$1/c.db
  ( COLONY_LEASE_S=1 COLONY_FAULT=ckpt-kill=2 $T "$colony" run --db "$k" --quiet 2>/dev/null; : ) 2>/dev/null
  check '[ "$(sqlite3 "$k" "SELECT status, step FROM jobs")" = "running|10240" ]' "$1: killed in its second checkpoint, the first recorded: $(sqlite3 "$k" "SELECT status, step FROM jobs")"
}
mkdir -p "$tmp/ref" && "$colony" submit "$tmp/ck.yaml" --db "$tmp/ref/c.db" >/dev/null &&
  "$colony" run --db "$tmp/ref/c.db" --quiet || fail=1
ref=$(sqlite3 "$tmp/ref/c.db" "SELECT digest FROM jobs")
check '[ "$(sqlite3 "$tmp/ref/c.db" "SELECT dir FROM jobs")" = "runs/$(sqlite3 "$tmp/ref/c.db" "SELECT substr(key, 1, 16) FROM jobs")" ]' "a job's directory is stored as runs/<key>"
# a project moved, and one copied, resume from the checkpoint that travelled with them
killed_run "$tmp/proj"
mv "$tmp/proj" "$tmp/moved" && cp -a "$tmp/moved" "$tmp/copy" && sleep 1.1 # the dead worker's lease runs out
moved_before=$(sha_tree "$tmp/moved/runs")
for p in copy moved; do
  $T "$colony" run --db "$tmp/$p/c.db" --quiet 2>"$tmp/err"
  check '[ "$(sqlite3 "$tmp/$p/c.db" "SELECT status, digest FROM jobs")" = "done|$ref" ]' "$p project: done with the uninterrupted digest: $(sqlite3 "$tmp/$p/c.db" "SELECT status, digest FROM jobs") $(cat "$tmp/err")"
  check '[ "$(sqlite3 "$tmp/$p/c.db" "SELECT message FROM events WHERE kind = '"'"'resumed'"'"'")" = "resumed from step 10240" ] && [ -z "$(sqlite3 "$tmp/$p/c.db" "SELECT 1 FROM events WHERE kind LIKE '"'"'checkpoint-%'"'"'")" ]' "$p project: resumed from its checkpoint: $(sqlite3 "$tmp/$p/c.db" "SELECT kind, message FROM events")"
  [ $p = copy ] && check '[ "$(sha_tree "$tmp/moved/runs")" = "$moved_before" ]' "the copy ran in its own folder: the original's files untouched"
done
check '[ ! -e "$tmp/proj" ]' "nothing made where the project was"
# an old (version 6) database with absolute paths under its folder migrates and resumes
killed_run "$tmp/old"
f=$(realpath "$tmp/old")
sqlite3 "$tmp/old/c.db" "DROP TABLE identity; UPDATE jobs SET dir = '$f/' || dir, checkpoint = '$f/' || checkpoint; PRAGMA user_version = 6" && rm "$tmp/old/runs/.colony-db" || fail=1
cp "$tmp/old/c.db" "$tmp/v6.db" # with the paths of another folder, once moved
sleep 1.1
$T "$colony" run --db "$tmp/old/c.db" --quiet 2>"$tmp/err"
check '[ "$(sqlite3 "$tmp/old/c.db" "PRAGMA user_version; SELECT dir, checkpoint, status, digest FROM jobs")" = "$(printf "9\n%s|%s/checkpoint.h5|done|%s" "$(sqlite3 "$tmp/ref/c.db" "SELECT dir FROM jobs")" "$(sqlite3 "$tmp/ref/c.db" "SELECT dir FROM jobs")" "$ref")" ] && grep -q "resumed from step 10240" <<<"$(sqlite3 "$tmp/old/c.db" "SELECT message FROM events")"' "a version-6 database migrates its paths and resumes: $(sqlite3 "$tmp/old/c.db" "PRAGMA user_version; SELECT dir, checkpoint, status, digest FROM jobs") $(cat "$tmp/err")"
mkdir "$tmp/v6" && mv "$tmp/v6.db" "$tmp/v6/c.db"
before=$(sqlite3 "$tmp/v6/c.db" .dump | md5sum)
refused "version 6, paths elsewhere" "cannot migrate to schema version 7: 1 job names a path outside" "$colony" run --db "$tmp/v6/c.db" --quiet
check 'grep -qF "job 1 (" "$tmp/err" && grep -qF "$f/runs/" "$tmp/err"' "the migration names the row and its path: $(cat "$tmp/err")"
check '[ "$(sqlite3 "$tmp/v6/c.db" .dump | md5sum)" = "$before" ] && [ ! -e "$tmp/v6/runs" ]' "a refused migration changes nothing"
# rows pointing outside runs/: refused, the row and a victim's files as they were
mkdir -p "$tmp/victim" && echo precious >"$tmp/victim/result.h5" && echo precious >"$tmp/victim/checkpoint.h5"
victim=$(sha_tree "$tmp/victim")
for way in absolute dotdot symlink; do
  rm -rf "$tmp/t" && mkdir "$tmp/t" && "$colony" submit "$tmp/ck.yaml" --db "$tmp/t/c.db" >/dev/null || fail=1
  d=$(sqlite3 "$tmp/t/c.db" "SELECT dir FROM jobs")
  case $way in
    absolute) sqlite3 "$tmp/t/c.db" "UPDATE jobs SET dir = '$tmp/victim'"; want="path '$tmp/victim' is refused" ;;
    dotdot) sqlite3 "$tmp/t/c.db" "UPDATE jobs SET dir = 'runs/../../victim'"; want="path 'runs/../../victim' is refused" ;;
    symlink) mkdir "$tmp/t/runs" && ln -s "$tmp/victim" "$tmp/t/$d"; want="$tmp/t/$d is on the way and it is a symbolic link" ;;
  esac
  before=$(sqlite3 "$tmp/t/c.db" "SELECT status, attempts, dir FROM jobs; SELECT count(*) FROM events")
  refused "dir $way" "$want" "$colony" run --db "$tmp/t/c.db" --quiet
  check 'grep -qF "c.db: job 1 (" "$tmp/err"' "dir $way: the row is named: $(cat "$tmp/err")"
  check '[ "$(sqlite3 "$tmp/t/c.db" "SELECT status, attempts, dir FROM jobs; SELECT count(*) FROM events")" = "$before" ]' "dir $way: the row and its events as they were"
  check '[ "$(sha_tree "$tmp/victim")" = "$victim" ]' "dir $way: the files outside are byte for byte as they were"
done
# two databases on one runs/: the second is refused, the first's files (its
# job killed mid-run, its working files left) are as they were
killed_run "$tmp/two"
"$colony" submit "$tmp/ck.yaml" --db "$tmp/two/b.db" >/dev/null || fail=1
first=$(sha_tree "$tmp/two/runs")
sleep 1.1
refused "a second database on runs/" "$tmp/two/runs belongs to another database ($(realpath "$tmp/two")/c.db" "$colony" run --db "$tmp/two/b.db" --quiet
check 'grep -qF "not to $tmp/two/b.db" "$tmp/err"' "both databases named: $(cat "$tmp/err")"
check '[ "$(sha_tree "$tmp/two/runs")" = "$first" ] && ls "$tmp/two/runs/"*/result.h5.tmp.* >/dev/null' "the first database's files, its working file among them, as they were"
check '[ "$(sqlite3 "$tmp/two/b.db" "SELECT status, attempts FROM jobs")" = "pending|0" ]' "the second database's job left pending"
# The Slurm batch script: values from the database re-checked, paths quoted, '%' doubled
slurm_sweep=$root/tests/sweeps/slurm.yaml
set_row() { # db, SQL with one ? for the value, value
  /usr/bin/python3 -c 'import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.execute(sys.argv[2], (sys.argv[3],)); c.commit()' "$@"
}
rename_sweep() { # db, name: the sweep and its jobs renamed behind colony's back
  /usr/bin/python3 -c 'import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.execute("UPDATE sweeps SET name = ?", (sys.argv[2],)); c.execute("UPDATE jobs SET sweep = ?", (sys.argv[2],)); c.commit()' "$1" "$2"
}
mkdir -p "$tmp/ss"
"$colony" submit "$slurm_sweep" --db "$tmp/ss/c.db" >/dev/null || fail=1
for name in "x'\$(touch $tmp/pwned)'" '../../../escape' "$(printf 'a\n#SBATCH --uid=0')"; do
  rename_sweep "$tmp/ss/c.db" "$name"
  refused "sweep name from the database ($name)" "is refused: its sweep's name is not a name" "$colony" slurm submit --dry-run --db "$tmp/ss/c.db"
  check 'grep -qF "$tmp/ss/c.db: job 1 (key" "$tmp/err" && ! grep -q "^#SBATCH" "$tmp/out"' "sweep name '$name': the row named, no script: $(head -c 300 "$tmp/err")"
done
check '[ ! -e "$tmp/pwned" ] && [ ! -e "$tmp/escape" ] && [ ! -e "$tmp/ss/runs" ]' "no name from the database ran or wrote anything"
rename_sweep "$tmp/ss/c.db" slurmtest
set_row "$tmp/ss/c.db" "UPDATE jobs SET key = ? WHERE id = 2" "$(printf '%062d\nab' 0)"
refused "a key with a newline from the database" "its key is not 64 hex digits" "$colony" slurm submit --dry-run --db "$tmp/ss/c.db"
# a project whose path holds '%' or '$(...)': the script names it literally
for p in "p%A%%j" 'q$(touch${IFS}pwned)'; do
  mkdir -p "$tmp/$p"
  "$colony" submit "$slurm_sweep" --db "$tmp/$p/c.db" >/dev/null || fail=1
  $T "$colony" slurm submit --dry-run --db "$tmp/$p/c.db" >"$tmp/out" 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 0 ]' "project '$p': a dry run (rc $rc: $(head -c 300 "$tmp/err"))"
  check 'grep -qxF "#SBATCH --output=${tmp//%/%%}/${p//%/%%}/runs/slurm/logs/%A_%a.out" "$tmp/out"' "project '$p': '%' doubled in --output: $(grep output "$tmp/out")"
  sed -n '/^#!\/bin\/bash/,$p' "$tmp/out" >"$tmp/script.sh"
  (cd "$tmp" && SLURM_ARRAY_TASK_ID=0 timeout 20 bash "$tmp/script.sh" >"$tmp/script.out" 2>&1)
  check 'grep -qF -- "$tmp/$p/runs/slurm/" "$tmp/script.out" && [ ! -e "$tmp/pwned" ]' "project '$p': the script passes the path as it is and runs nothing in it: $(head -c 300 "$tmp/script.out")"
done
# an array id from the database is never an option of scancel
mkdir -p "$tmp/bin"
printf '#!/bin/sh\necho "$@" >>%s/scancel.args\n' "$tmp" >"$tmp/bin/scancel"; chmod +x "$tmp/bin/scancel"
set_row "$tmp/ss/c.db" "UPDATE jobs SET slurm_job = ?" "--user=root_0"
PATH=$tmp/bin:$PATH $T "$colony" slurm cancel --db "$tmp/ss/c.db" >"$tmp/out" 2>&1
check '! grep -q -- "--user" "$tmp/scancel.args" 2>/dev/null' "slurm_job '--user=root_0' never reaches scancel: $(cat "$tmp/scancel.args" 2>/dev/null)"
# Outcome files collect does not own: a job never given to Slurm, and one whose outcome
# (checksum valid) holds a duplicate slice row or an infinite figure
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
mkdir -p "$tmp/own"
"$colony" submit "$tmp/ck.yaml" --db "$tmp/own/c.db" >/dev/null || fail=1
key=$(sqlite3 "$tmp/own/c.db" "SELECT key FROM jobs") d=$tmp/own/runs/${key:0:16}
mkdir -p "$d" "$tmp/own/runs/slurm/inbox" && : >"$d/result.h5" && echo forged >"$d/result.h5"
"$colony" collect --db "$tmp/own/c.db" >/dev/null 2>&1 # runs/ claimed by this database
outcome "$d/outcome.txt" "$key" done "$(printf '%064d' 7)" "1 1 1 1 1 1 1 1 1 1 1 0" "slice 0 0.1 0 0 S 3 0.5"
: >"$tmp/own/runs/slurm/inbox/${key:0:16}"
$T "$colony" status --db "$tmp/own/c.db" >"$tmp/out" 2>"$tmp/err"
check '[ "$(sqlite3 "$tmp/own/c.db" "SELECT status, digest IS NULL FROM jobs")" = "pending|1" ]' "a planted outcome does not finish a job never given to Slurm: $(sqlite3 "$tmp/own/c.db" "SELECT status, digest FROM jobs")"
check 'grep -qF "never given to Slurm" "$tmp/err" && grep -qF "refused outcome files" "$tmp/out"' "the refusal is said and shown by status: $(cat "$tmp/err" "$tmp/out" | head -c 400)"
sqlite3 "$tmp/own/c.db" "UPDATE jobs SET slurm_job = '4711_0'"
for bad in dup inf; do
  case $bad in
    dup) outcome "$d/outcome.txt" "$key" done "$(printf '%064d' 7)" "1 1 1 1 1 1 1 1 1 1 1 0" "slice 0 0.1 0 0 S 3 0.5" "slice 0 0.1 0 0 S 3 0.5"; want="two slice rows" ;;
    inf) outcome "$d/outcome.txt" "$key" done "$(printf '%064d' 7)" "1 inf 1 1 1 1 1 1 1 1 1 0" "slice 0 0.1 0 0 S 3 1e308"; want="out of range or not finite" ;;
  esac
  $T "$colony" collect --db "$tmp/own/c.db" >"$tmp/out" 2>&1; rc=$?
  check '[ $rc -eq 1 ] && grep -qF "$d/outcome.txt" "$tmp/out" && grep -qF "$want" "$tmp/out"' "$bad outcome refused by name (rc $rc): $(head -c 400 "$tmp/out")"
  check '[ "$(sqlite3 "$tmp/own/c.db" "SELECT status FROM jobs; SELECT count(*) FROM slice_stats")" = "$(printf "pending\n0")" ]' "$bad outcome: nothing imported"
done
exit $fail
