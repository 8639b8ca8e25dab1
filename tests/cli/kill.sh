#!/usr/bin/env bash
# SIGKILL at random points: `colony run -j 2` on a small sweep is killed
# (the whole process group, workers too) at KILLS random moments (default
# 25; seeded by SEED, default 1, so a failure can be replayed), resumed each
# time, then run to the end. Every job is done exactly once, and every
# digest equals that of an uninterrupted run. tools/soak runs it with more.
# usage: kill.sh COLONY ROOT [KILLS] [SEED]
set -u
colony=$1 root=$2 kills=${3:-25} seed=${4:-1}
. "$(dirname "$0")/lib.sh"
export COLONY_LEASE_S=1
q() { "$colony" query --db "$1" --format csv "$2" | tail -n +2; }
printf 'sweep: k\nscene: %s/jobs/scenes/demo.yaml\nset: {stop.coverage: 0.5, output.frame_every: 2 h, analysis.coverages: [0.1, 0.5]}\ncheckpoint: {every_steps: 20000, every_seconds: 0.2}\naxes: {seed: {from: 1, to: 6}}\n' "$root" >"$tmp/k.yaml"
mkdir -p "$tmp/ref" "$tmp/kill"
t0=$(date +%s%N)
"$colony" submit "$tmp/k.yaml" --db "$tmp/ref/c.db" >/dev/null && "$colony" run --db "$tmp/ref/c.db" -j 2 --quiet || { echo "reference run failed"; exit 1; }
# the kills' moments scale with this machine's time for the whole sweep, and
# with fewer kills each, the more there are, so that most rounds start with
# work left on a fast machine and a slow one alike, and with 25 kills or 100
# (not under 0.25 s: a run killed before its first checkpoint saves nothing)
span=$((($(date +%s%N) - t0) / 1000000 * 25 / (8 * kills)))
[ "$span" -lt 250 ] && span=250
[ "$span" -gt 30000 ] && span=30000
q "$tmp/ref/c.db" "SELECT key, digest FROM jobs ORDER BY key" >"$tmp/ref.txt"
check '[ "$(grep -c ",[0-9a-f]\{64\}$" "$tmp/ref.txt")" = 6 ]' "reference: 6 digests"
db=$tmp/kill/c.db
"$colony" submit "$tmp/k.yaml" --db "$db" >/dev/null || exit 1
RANDOM=$seed
hit=0 live=0
for i in $(seq 1 "$kills"); do
  # a kill can only hit a run that has work: count the rounds that start with jobs left
  [ "$(q "$db" "SELECT count(*) FROM jobs WHERE status != 'done'")" != 0 ] && live=$((live + 1))
  setsid "$colony" run --db "$db" -j 2 --quiet 2>/dev/null & pid=$!
  # a moment from 0.05 s to 0.05 s + span into the run
  ms=$((50 + RANDOM % span)); sleep "$((ms / 1000)).$(printf '%03d' $((ms % 1000)))"
  if kill -0 $pid 2>/dev/null; then kill -KILL -- -$pid 2>/dev/null; hit=$((hit + 1)); fi
  wait $pid 2>/dev/null
  sleep 1.1 # the killed workers' leases expire
done
for i in 1 2 3; do "$colony" run --db "$db" -j 2 --quiet 2>/dev/null && break; sleep 1.1; done
q "$db" "SELECT key, digest FROM jobs ORDER BY key" >"$tmp/got.txt"
check 'cmp -s "$tmp/ref.txt" "$tmp/got.txt"' "digests after $kills kills equal the uninterrupted run's: $(diff "$tmp/ref.txt" "$tmp/got.txt" | head -5)"
check '[ "$(q "$db" "SELECT count(*) FROM jobs WHERE status = '"'"'done'"'"'")" = 6 ]' "every job done"
check '[ "$(q "$db" "SELECT count(*) FROM events WHERE kind = '"'"'done'"'"'")" = 6 ]' "every job done once"
check '[ "$(sqlite3 "$db" "PRAGMA integrity_check")" = ok ]' "integrity_check ok"
# a killed attempt's working files go when the job is next taken up
stale=$(find "$tmp/kill" -name '*.tmp*' | head -3)
check '[ -z "$stale" ]' "no working file of a killed attempt is left behind: $stale"
attempts=$(q "$db" "SELECT sum(attempts) FROM jobs")
check '[ "$live" -ge 8 ] && [ "$hit" -ge $((live * 2 / 3)) ]' "most kills hit a running colony run ($hit of the $live rounds that started with jobs left; at least 8 such rounds)"
echo "kill: $kills kills (seed $seed), $live with jobs left, $hit while running, $attempts attempts for 6 jobs, all digests equal"
exit $fail
