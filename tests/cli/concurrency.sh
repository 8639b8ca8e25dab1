#!/usr/bin/env bash
# Three `colony run` processes started at once on one database do every job
# exactly once: no job lost, none run twice, result rows unique.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
cat >"$tmp/many.yaml" <<YAML
sweep: many
scene: $root/jobs/scenes/demo.yaml
checkpoint: {every_steps: 30000}
axes:
  stop.coverage: [0.2]
  seed: {from: 1, to: 12}
YAML
db=$tmp/c.db
"$colony" submit "$tmp/many.yaml" --db "$db" >/dev/null
q() { "$colony" query --db "$db" --format csv "$1" | tail -n +2; }
"$colony" run --db "$db" --quiet & a=$!
"$colony" run --db "$db" --quiet & b=$!
"$colony" run --db "$db" --quiet & c=$!
wait $a $b $c
check '[ "$(q "SELECT count(*) FROM jobs WHERE status = '"'"'done'"'"'")" = 12 ]' "all 12 jobs done: $(q "SELECT status, count(*) FROM jobs GROUP BY status")"
check '[ "$(q "SELECT max(attempts) FROM jobs")" = 1 ]' "no job claimed twice (max attempts $(q "SELECT max(attempts) FROM jobs"))"
check '[ "$(q "SELECT count(*) FROM events WHERE kind = '"'"'claimed'"'"'")" = 12 ]' "12 claims in the event log"
check '[ "$(q "SELECT count(*) FROM summaries")" = 12 ]' "one summary per job"
check '[ "$(q "SELECT count(*) FROM slice_stats")" -gt 0 ]' "slice rows recorded"
check '[ "$(q "SELECT count(*) FROM (SELECT job, frame, slice, observable, count(*) c FROM slice_stats GROUP BY 1, 2, 3, 4 HAVING c > 1)")" = 0 ]' "slice rows unique"
check '[ -z "$(ls "$tmp"/runs/*/result.h5.tmp.* 2>/dev/null)" ]' "no temporary result files left"
check '[ "$(ls "$tmp"/runs/*/result.h5 | wc -l)" = 12 ]' "12 result files"
exit $fail
