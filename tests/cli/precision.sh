#!/usr/bin/env bash
# Precision targets: a sweep that asks for a standard error instead of a seed
# range. Targets that cannot mean anything are refused at submit with the
# sweep file's line and column and nothing written; the pilot runs, then the
# rule picks each group's seeds; one worker, two workers and waves of any
# size give the same jobs, digests and ensembles, and so does a run
# interrupted and resumed; a synthetic observable of known spread injected
# into the pilot's slice rows gets the seeds the rule predicts, a target
# beyond the maximum stops there and says so, a sparse slice is named; a
# damaged held seed is refused by name.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
q() { sqlite3 "$1" "$2"; }
# sweep FILE [PRECISION_LINES...]: two groups of a small fast sphere
sweep() {
  local f=$1; shift
  { printf 'sweep: prec\nscene: %s\n' "$root/jobs/scenes/demo.yaml"
    printf 'set:\n  stop.coverage: 0.5\n  effects.division.length: 3 um\n  surface.radius: 5 um\n'
    printf '  integrator.dt: 0.1 s\n  analysis: {coverages: [0.25, 0.5], slices: 6, observables: [order, density]}\n'
    printf 'axes:\n  effects.growth.spread: [0.3, 0.5]\nprecision:\n'
    for l in "$@"; do printf '  %s\n' "$l"; done; } >"$f"
}
good=("observable: S" "frame: {coverage: 0.5}" "slices: upper-half" "standard_error: 0.08" "seeds: {pilot: 4, max: 12}")
sweep "$tmp/p.yaml" "${good[@]}"

# ---- refused at submit, at the line and column, nothing written ----
refuse() { # WHAT WANT LINES...: refused, no database made
  local what=$1 want=$2; shift 2
  sweep "$tmp/bad.yaml" "$@"
  "$colony" submit "$tmp/bad.yaml" --db "$tmp/none/c.db" >"$tmp/out" 2>&1; local rc=$?
  check '[ $rc -ne 0 ] && grep -q -- "$want" "$tmp/out" && [ -z "$(ls -A "$tmp/none")" ]' "$what: $(cat "$tmp/out")"
}
mkdir -p "$tmp/none" "$tmp/a" "$tmp/b" "$tmp/c" "$tmp/d" "$tmp/e" "$tmp/f" "$tmp/dry"
refuse "an observable the scene does not analyse" "bad.yaml:12:15: 'theta_dot' is not a column of this scene's slice tables" \
  "observable: theta_dot" "${good[@]:1}"
refuse "a frame it never takes" "bad.yaml:13:21: the scene analyses no frame at coverage 0.75" \
  "observable: S" "frame: {coverage: 0.75}" "${good[@]:2}"
refuse "slices out of range" "bad.yaml:14:11: slice 9 is out of range: the scene's frames have 6 slices" \
  "observable: S" "frame: {coverage: 0.5}" "slices: {from: 2, to: 9}" "${good[@]:3}"
refuse "a standard error of 0" "bad.yaml:15:19: precision.standard_error must be a number above 0" \
  "${good[@]:0:3}" "standard_error: 0" "${good[@]:4}"
refuse "a maximum below the pilot" "bad.yaml:16:26: precision.seeds.max (3) is below the pilot (4)" \
  "${good[@]:0:4}" "seeds: {pilot: 4, max: 3}"
sweep "$tmp/bad.yaml" "${good[@]}"
sed -i 's/slices: 6, observables/slices: 6, every: 0.25 h, observables/' "$tmp/bad.yaml"
"$colony" submit "$tmp/bad.yaml" --db "$tmp/none/c.db" >"$tmp/out" 2>&1; rc=$?
check '[ $rc -ne 0 ] && grep -q "analyses both at coverage 0.5 and at time 0.5 h" "$tmp/out" && [ -z "$(ls -A "$tmp/none")" ]' \
  "a coverage frame that a time frame shares is refused (its rows would mix): $(cat "$tmp/out")"
"$colony" submit "$tmp/p.yaml" --db "$tmp/a/c.db" >/dev/null || fail=1
before=$(q "$tmp/a/c.db" .dump | md5sum)
refuse "a time frame without a cadence" "the scene analyses no frames by time" \
  "observable: S" "frame: {time: 2 h}" "${good[@]:2}"
"$colony" submit "$tmp/bad.yaml" --db "$tmp/a/c.db" >/dev/null 2>&1
check '[ "$(q "$tmp/a/c.db" .dump | md5sum)" = "$before" ]' "a refused sweep leaves an existing database as it was"

# ---- the dry run and the pilot ----
"$colony" submit "$tmp/p.yaml" --dry-run --db "$tmp/dry/c.db" >"$tmp/out" 2>&1
check 'grep -q "24 jobs; would add 8; 16 seeds held back until the pilot of their precision target decides" "$tmp/out"' \
  "the dry run names the pilot and the held seeds: $(cat "$tmp/out")"

# ---- one worker, two workers, waves, an interruption: one job set ----
state() { # the jobs, their digests, the decisions and the ensembles
  "$colony" aggregate prec --db "$1" >/dev/null 2>&1
  q "$1" "SELECT key, status, digest FROM jobs ORDER BY key; SELECT grp, seeds, reason FROM precision_groups ORDER BY grp;
          SELECT grp, target, slice, observable, seeds, mean, sem FROM ensembles ORDER BY 1, 2, 3, 4"
}
"$colony" run -j 1 --db "$tmp/a/c.db" --quiet 2>"$tmp/err.a" || fail=1
ref=$(state "$tmp/a/c.db")
check '[ "$(q "$tmp/a/c.db" "SELECT group_concat(seeds) FROM precision_groups")" != "" ] && [ "$(q "$tmp/a/c.db" "SELECT count(*) FROM precision_groups WHERE seeds IS NULL")" = 0 ] && [ "$(q "$tmp/a/c.db" "SELECT count(*) FROM precision_seeds")" = 0 ] && [ "$(q "$tmp/a/c.db" "SELECT count(*) FROM jobs")" = "$(q "$tmp/a/c.db" "SELECT sum(seeds) FROM precision_groups")" ]' \
  "one worker runs the pilot, decides both groups and runs what they take: $(q "$tmp/a/c.db" "SELECT grp, seeds, reason FROM precision_groups")"
"$colony" submit "$tmp/p.yaml" --db "$tmp/b/c.db" >/dev/null && "$colony" run -j 2 --db "$tmp/b/c.db" --quiet || fail=1
check '[ "$(state "$tmp/b/c.db")" = "$ref" ]' "two workers give the same jobs, decisions and ensembles"
"$colony" submit "$tmp/p.yaml" --db "$tmp/c/c.db" >/dev/null || fail=1
waves=0
while [ $waves -lt 30 ] && [ "$(q "$tmp/c/c.db" "SELECT (SELECT count(*) FROM jobs WHERE status != 'done') + (SELECT count(*) FROM precision_groups WHERE seeds IS NULL)")" != 0 ]; do
  "$colony" run -j 2 --limit 3 --db "$tmp/c/c.db" --quiet || fail=1; waves=$((waves + 1))
done
check '[ "$(state "$tmp/c/c.db")" = "$ref" ] && [ $waves -gt 2 ]' "waves of 3 jobs a worker ($waves runs) give the same"
"$colony" submit "$tmp/p.yaml" --db "$tmp/d/c.db" >/dev/null || fail=1
"$colony" run -j 2 --db "$tmp/d/c.db" --quiet & pid=$!
for i in $(seq 1 100); do [ "$(q "$tmp/d/c.db" "SELECT count(*) FROM jobs WHERE status = 'done'" 2>/dev/null)" -ge 10 ] && break; sleep 0.1; done
kill -TERM $pid; wait $pid
mid=$(q "$tmp/d/c.db" "SELECT count(*) FROM jobs WHERE status = 'done'")
"$colony" run -j 2 --db "$tmp/d/c.db" --quiet || fail=1
check '[ "$(state "$tmp/d/c.db")" = "$ref" ]' "a sweep stopped after $mid jobs and resumed ends the same"
"$colony" submit "$tmp/p.yaml" --db "$tmp/a/c.db" >"$tmp/out" || fail=1
check 'grep -q "24 jobs; added 0, .* already existed" "$tmp/out" && [ "$(state "$tmp/a/c.db")" = "$ref" ]' \
  "submitting again after the decision adds nothing: $(cat "$tmp/out")"
sweep "$tmp/other.yaml" "${good[@]:0:3}" "standard_error: 0.05" "${good[@]:4}"
"$colony" submit "$tmp/other.yaml" --db "$tmp/a/c.db" >"$tmp/out" 2>&1; rc=$?
check '[ $rc -ne 0 ] && grep -q "was submitted with the precision target .*standard_error.:0.0800.*not .*0.05" "$tmp/out" && [ "$(state "$tmp/a/c.db")" = "$ref" ]' \
  "another target for the same sweep is refused: $(cat "$tmp/out")"

# the same sweep name over a changed base scene: its seeds are other scenes now
sed "s|$root/jobs/scenes/demo.yaml|$tmp/demo2.yaml|" "$tmp/p.yaml" >"$tmp/p2.yaml"
sed 's/drag: 200 Pa\*h/drag: 210 Pa*h/' "$root/jobs/scenes/demo.yaml" >"$tmp/demo2.yaml"
"$colony" submit "$tmp/p2.yaml" --db "$tmp/a/c.db" >"$tmp/out" 2>&1; rc=$?
check '[ $rc -ne 0 ] && grep -q "seed 1 of group .* in sweep prec was submitted with another scene (job [0-9a-f]*): the sweep.s base scene or a fixed value changed since" "$tmp/out" && [ "$(state "$tmp/a/c.db")" = "$ref" ]' \
  "a changed base scene under the same sweep name is refused, nothing changed: $(cat "$tmp/out")"

# ---- a synthetic observable of known spread in the pilot: the seeds the rule predicts ----
"$colony" submit "$tmp/p.yaml" --db "$tmp/e/c.db" >/dev/null || fail=1
"$colony" run -j 1 --limit 8 --db "$tmp/e/c.db" --quiet || fail=1
check '[ "$(q "$tmp/e/c.db" "SELECT count(*) FROM jobs WHERE status = '"'"'done'"'"'")" = 8 ] && [ "$(q "$tmp/e/c.db" "SELECT count(*) FROM precision_groups WHERE seeds IS NULL")" = 2 ]' \
  "--limit 8: the pilot ran, nothing decided yet"
"$colony" status --db "$tmp/e/c.db" >"$tmp/out" || fail=1
check 'grep -Eq "effects.growth.spread=0.3 +4 of 4 pilot" "$tmp/out"' "status shows the pilot: $(cat "$tmp/out")"
# group spread 0.3: S = 0.1, 0.3, 0.5, 0.7 over its four pilot seeds in every upper slice
# (s^2 = 0.2/3, so n = ceil(s^2 / 0.08^2) = ceil(10.42) = 11); slice 2 of its first seed
# removed: too sparse, named. Group 0.5: 0, 0.4, 0.8, 1.2 (s^2 = 0.8/3: 42 > 12, unmet).
inject() { # SPREAD V1 V2 V3 V4
  local spread=$1; shift
  local ids=($(q "$tmp/e/c.db" "SELECT j.id FROM jobs j WHERE j.grp LIKE '%\"effects.growth.spread\":$spread,%' ORDER BY j.seed"))
  for k in 0 1 2 3; do
    q "$tmp/e/c.db" "UPDATE slice_stats SET value = ${@:$((k+1)):1}, n = 5 WHERE job = ${ids[$k]} AND observable = 'S' AND abs(target - 0.5) < 1e-9 AND slice <= 2"
  done
  echo "${ids[0]}"
}
first=$(inject 0.3 0.1 0.3 0.5 0.7)
inject 0.5 0 0.4 0.8 1.2 >/dev/null
q "$tmp/e/c.db" "DELETE FROM slice_stats WHERE job = $first AND observable = 'S' AND abs(target - 0.5) < 1e-9 AND slice = 2"
predicted=$(awk 'BEGIN { m = 0.4; v = ((0.1-m)^2 + (0.3-m)^2 + (0.5-m)^2 + (0.7-m)^2) / 3; n = v / 0.0064; print (n == int(n)) ? n : int(n) + 1 }')
"$colony" run -j 1 --db "$tmp/e/c.db" 2>"$tmp/err" >/dev/null || fail=1
g03=$(q "$tmp/e/c.db" "SELECT seeds || '|' || reason FROM precision_groups WHERE grp LIKE '%spread\":0.3,%'")
g05=$(q "$tmp/e/c.db" "SELECT seeds || '|' || reason FROM precision_groups WHERE grp LIKE '%spread\":0.5,%'")
check '[ "$predicted" = 11 ] && [ "${g03%%|*}" = "$predicted" ] && [ "$(q "$tmp/e/c.db" "SELECT count(*) FROM sweep_jobs WHERE grp LIKE '"'"'%spread\":0.3,%'"'"'")" = 11 ]' \
  "the synthetic spread gets the predicted $predicted seeds: $g03"
check 'grep -q "1 slice too sparse to estimate left out (first: S slice 2)" <<<"$g03" && grep -q "group effects.growth.spread=0.3: 11 seeds, 7 more jobs" "$tmp/err"' \
  "the sparse slice is named, and run says what it decided: $g03 $(cat "$tmp/err" | grep spread)"
check '[ "${g05%%|*}" = 12 ] && grep -q "cannot be met within 12 seeds: S slice [0-2] needs 42" <<<"$g05"' \
  "a target beyond the maximum stops there and says so: $g05"
"$colony" status --db "$tmp/e/c.db" >"$tmp/out" || fail=1
check 'grep -q "decided: cannot be met within 12 seeds" "$tmp/out" && grep -Eq "spread=0.5 +12 of 12" "$tmp/out"' \
  "status shows each group against its target: $(cat "$tmp/out")"
"$colony" aggregate prec --db "$tmp/e/c.db" >"$tmp/out" || fail=1
check 'grep -q "precision targets" "$tmp/out" && grep -Eq "spread=0.3 +11 of 11" "$tmp/out"' \
  "aggregate shows them too: $(cat "$tmp/out")"

# ---- a damaged held seed is refused by name, the group left undecided ----
"$colony" submit "$tmp/p.yaml" --db "$tmp/f/c.db" >/dev/null || fail=1
"$colony" run -j 1 --limit 8 --db "$tmp/f/c.db" --quiet || fail=1
q "$tmp/f/c.db" "UPDATE precision_seeds SET scene = replace(scene, '\"seed\":9', '\"seed\":99') WHERE seed = 9"
"$colony" run -j 1 --db "$tmp/f/c.db" 2>"$tmp/err" >/dev/null
check 'grep -q "the held seed 9 of group .* is damaged (its key is not the SHA-256 of its scene): nothing was changed" "$tmp/err" && [ "$(q "$tmp/f/c.db" "SELECT count(*) FROM precision_groups WHERE seeds IS NULL")" = 2 ] && [ "$(q "$tmp/f/c.db" "SELECT count(*) FROM jobs")" = 8 ]' \
  "a planted held seed is refused and nothing is added: $(cat "$tmp/err")"
q "$tmp/f/c.db" "UPDATE precision_seeds SET scene = replace(scene, '\"seed\":99', '\"seed\":9') WHERE seed = 9; UPDATE precision_seeds SET params = replace(params, '\"seed\":10', '\"seed\":11') WHERE seed = 10"
"$colony" run -j 1 --db "$tmp/f/c.db" 2>"$tmp/err" >/dev/null
check 'grep -q "the held seed 10 of group .* is damaged (its parameters are not the group.s with its seed)" "$tmp/err" && [ "$(q "$tmp/f/c.db" "SELECT count(*) FROM jobs")" = 8 ] && [ "$(grep -c "is damaged" "$tmp/err")" -le 2 ]' \
  "held parameters of another seed are refused, named once per worker: $(cat "$tmp/err")"
q "$tmp/f/c.db" "UPDATE precision_groups SET target = '{\"observable\": \"S\", \"frame\": {\"coverage\": 0.9}, \"standard_error\": 0.1, \"seeds\": {\"pilot\": 4, \"max\": 12}}' WHERE grp LIKE '%spread\":0.3,%'"
"$colony" status --db "$tmp/f/c.db" >"$tmp/out" 2>&1; rc=$?
check '[ $rc -eq 0 ] && grep -q "its target cannot be read: .*precision_groups.target of sweep prec.*no frame at coverage 0.9" "$tmp/out"' \
  "a target edited in the database into one its scene cannot have is named by status: $(cat "$tmp/out")"
exit $fail
