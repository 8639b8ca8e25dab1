#!/usr/bin/env bash
# A fault at every write: one small job is run with its N-th write or sync
# failing (COLONY_FAULT_IO=N: the database's writes and syncs through a
# SQLite VFS shim, the result and checkpoint files' frame, table, series and
# checkpoint writes, flushes, copies, fsyncs and renames), for every N up to
# the count of an uninterrupted run, and then run again without the fault.
# After each: PRAGMA integrity_check is ok, the job is done exactly once,
# with the uninterrupted digest, and no temporary file is left behind.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
q() { "$colony" query --db "$1" --format csv "$2" | tail -n +2; }
sweep() { printf 'sweep: f\nscene: %s/jobs/scenes/demo.yaml\nset: {stop.coverage: 0.1, output.frame_every: 2 h, analysis.coverages: [0.1]}\ncheckpoint: {every_steps: 100000, every_seconds: 100000}\naxes: {seed: [1]}\n' "$root" >"$1"; }

mkdir -p "$tmp/ref"
sweep "$tmp/s.yaml"
"$colony" submit "$tmp/s.yaml" --db "$tmp/ref/c.db" >/dev/null || exit 1
COLONY_FAULT_IO_TRACE=$tmp/trace "$colony" run --db "$tmp/ref/c.db" --quiet || { echo "reference run failed"; exit 1; }
ref=$(q "$tmp/ref/c.db" "SELECT digest FROM jobs")
count=$(wc -l <"$tmp/trace")
check '[ ${#ref} -eq 64 ] && [ "$count" -gt 20 ]' "reference: digest $ref, $count writes and syncs"
for kind in "sqlite write" "sqlite sync" "h5 frame write" "h5 table write" "h5 checkpoint write" "h5 flush" "fsync" "rename"; do
  check 'grep -q " $kind" "$tmp/trace"' "the reference run counts '$kind'"
done
faulted=0
for n in $(seq 1 "$count"); do
  d=$tmp/n$n; mkdir -p "$d"
  "$colony" submit "$tmp/s.yaml" --db "$d/c.db" >/dev/null || { echo "FAILED: submit $n"; fail=1; continue; }
  COLONY_FAULT_IO=$n COLONY_FAULT_IO_TRACE=$d/trace "$colony" run --db "$d/c.db" --quiet >/dev/null 2>"$d/err"
  grep -q "(fails)" "$d/trace" && faulted=$((faulted + 1))
  # the faulted worker is gone: its lease counts as expired
  sqlite3 "$d/c.db" "UPDATE jobs SET lease_expires = '0' WHERE status = 'running'" 2>>"$d/err"
  "$colony" run --db "$d/c.db" --quiet >/dev/null 2>>"$d/err"
  what=$(sed -n "${n}p" "$tmp/trace" | cut -d' ' -f2-)
  ok=$(sqlite3 "$d/c.db" "PRAGMA integrity_check")
  check '[ "$ok" = ok ]' "fault $n ($what): integrity_check: $ok"
  row=$(q "$d/c.db" "SELECT count(*), min(status), min(digest) FROM jobs")
  check '[ "$row" = "1,done,$ref" ]' "fault $n ($what): one job, done, uninterrupted digest (got $row; $(tail -c 300 "$d/err"))"
  dones=$(q "$d/c.db" "SELECT count(*) FROM events WHERE kind = 'done'")
  check '[ "$dones" = 1 ]' "fault $n ($what): done once (got $dones)"
  left=$(find "$d/runs" -name '*.tmp*' | head -3)
  check '[ -z "$left" ]' "fault $n ($what): temporary files left: $left"
  [ $fail -eq 0 ] && rm -rf "$d"
done
check '[ "$faulted" -eq "$count" ]' "every one of the $count faults fired ($faulted did)"
echo "faults: $count writes and syncs, each failed in turn and recovered"
exit $fail
