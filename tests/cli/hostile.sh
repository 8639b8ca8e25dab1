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
exit $fail
