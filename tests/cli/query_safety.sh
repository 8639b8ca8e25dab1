#!/usr/bin/env bash
# The database as input: colony query only reads (one statement; VACUUM INTO,
# ATTACH and pragma writes refused, nothing written), its JSON is JSON, a
# database in a read-only folder can be read by query and status, and text
# from the database (a job's error, names) reaches the terminal escaped, never
# as control characters.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
T="timeout 60"
py=/usr/bin/python3
db=$tmp/q.db
sql() { $py -c 'import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.execute(sys.argv[2]); c.commit()' "$db" "$1"; }
q() { $T "$colony" query --db "$db" "$@" >"$tmp/out" 2>"$tmp/err"; }

$T "$colony" submit "$root/jobs/demo.yaml" --db "$db" >/dev/null 2>&1
check '[ -s "$db" ]' "setup: colony submit made a database"

# ---- colony query only reads ----
q "VACUUM INTO '$tmp/copy.db'"
rc=$?
check '[ $rc -eq 1 ] && grep -q "statement 1 (VACUUM) is refused: it writes" "$tmp/err" && [ ! -e "$tmp/copy.db" ]' \
  "VACUUM INTO refused and no copy written (rc $rc: $(head -c 300 "$tmp/err"))"
cp "$db" "$tmp/other.db"
q "ATTACH '$tmp/other.db' AS o"
rc=$?
check '[ $rc -eq 1 ] && grep -q "statement 1 (ATTACH) is refused" "$tmp/err"' \
  "ATTACH of an existing file refused (rc $rc: $(head -c 300 "$tmp/err"))"
q "PRAGMA user_version = 99"
rc=$?
check '[ $rc -eq 1 ] && grep -q "PRAGMA user_version = 99 sets" "$tmp/err"' \
  "a pragma that sets refused (rc $rc: $(head -c 300 "$tmp/err"))"
# more than one statement: the whole text refused up front, naming statement 2; a
# trailing ';' and comment are not a statement
q "SELECT 'first'; SELECT 'second'"
rc=$?
cp "$tmp/out" "$tmp/out2"; cp "$tmp/err" "$tmp/err2"
q "SELECT 'only'; -- a comment"
rc2=$?
check '[ $rc -eq 1 ] && [ ! -s "$tmp/out2" ] && grep -q "statement 2 (SELECT" "$tmp/err2" && [ $rc2 -eq 0 ] && grep -qx only "$tmp/out"' \
  "two statements refused, nothing printed; one with a trailing comment runs (rc $rc, $rc2: $(head -c 300 "$tmp/err2"))"
q "SELECT 1; VACUUM INTO '$tmp/copy2.db'"
rc=$?
check '[ $rc -eq 1 ] && [ ! -e "$tmp/copy2.db" ] && [ ! -s "$tmp/out" ]' \
  "VACUUM INTO as a second statement refused, nothing run or written (rc $rc)"

# ---- JSON that is JSON ----
q --format json "SELECT 1e999 AS inf, -1e999 AS ninf, 0.5 AS half, x'00ff' AS b,
  'a' || char(27) || '[2J' || char(10) || char(155) || char(9) || '\"\\' AS s, CAST(x'ff41' AS TEXT) AS bad"
rc=$?
check '[ $rc -eq 0 ] && $py -c "import json,sys; json.load(sys.stdin)" <"$tmp/out" 2>/dev/null' \
  "JSON with Inf, a blob, control characters and bad UTF-8 parses (rc $rc: $(head -c 300 "$tmp/out" | cat -v))"
cat >"$tmp/json_values.py" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))[0]
assert r["inf"] is None and r["ninf"] is None and r["half"] == 0.5, r
assert r["b"] == "00ff", r
assert r["s"] == 'a\x1b[2J\n\x9b\t"\\', r
assert r["bad"] == "\ufffdA", r
PY
$py "$tmp/json_values.py" "$tmp/out" 2>"$tmp/perr"
prc=$?
check '[ $prc -eq 0 ]' \
  "JSON values: Inf as null, blob as hex, strings escaped ($(tail -1 "$tmp/perr"))"

# ---- text from the database cannot drive the terminal ----
sql "UPDATE jobs SET status = 'failed', error = 'boom' || char(27) || '[2J' || char(27) || ']0;owned' || char(7)
  || char(13) || 'overwritten' || char(10) || 'fake line' || char(155) || '2J' || CAST(x'ff' AS TEXT) WHERE id = 1"
sql "UPDATE jobs SET status = 'running', lease_owner = 'host' || char(27) || '[31m', lease_expires = 0 WHERE id = 2"
$T "$colony" status --db "$db" >"$tmp/status" 2>&1
rc=$?
check '[ $rc -eq 0 ] && [ "$(grep -c $'"'"'\x1b'"'"' "$tmp/status")" = 0 ] && ! grep -q $'"'"'\r'"'"' "$tmp/status"' \
  "colony status prints no raw ESC or CR (rc $rc)"
check 'grep -qF '"'"'boom\x1b[2J\x1b]0;owned\x07\roverwritten\nfake line\u009b2J\xff'"'"' "$tmp/status"' \
  "the job error shown escaped on one line: $(grep -a boom "$tmp/status" | head -c 200 | cat -v)"
check 'grep -qF '"'"'host\x1b[31m'"'"' "$tmp/status" && ! grep -q "^fake line" "$tmp/status"' \
  "the running job's owner escaped, no faked line"
q "SELECT error FROM jobs WHERE id = 1"
check '[ "$(grep -c $'"'"'\x1b'"'"' "$tmp/out")" = 0 ] && grep -qF '"'"'boom\x1b[2J'"'"' "$tmp/out" && [ "$(wc -l <"$tmp/out")" = 2 ]' \
  "colony query --format table escapes the error (one row line): $(head -c 200 "$tmp/out" | cat -v)"
# colony slurm status, with stand-ins for scontrol and sacct: a sweep name from the database
mkdir -p "$tmp/bin"
printf '#!/bin/sh\n[ "$1 $2" = "show config" ] || exit 1\necho "MaxArraySize = 1001"\necho "AccountingStorageType = accounting_storage/slurmdbd"\n' >"$tmp/bin/scontrol"
printf '#!/bin/sh\nprintf "4242_1|FAILED|None\\n"\n' >"$tmp/bin/sacct"
chmod +x "$tmp/bin/scontrol" "$tmp/bin/sacct"
sql "UPDATE jobs SET slurm_job = '4242_1', sweep = 'demo' || char(27) || ']0;owned' || char(7) WHERE id = 3"
PATH="$tmp/bin:$PATH" $T "$colony" slurm status --db "$db" --all >"$tmp/slurm" 2>&1
rc=$?
check '[ $rc -eq 0 ] && [ "$(grep -c $'"'"'\x1b'"'"' "$tmp/slurm")" = 0 ] && grep -qF '"'"'demo\x1b]0;owned\x07'"'"' "$tmp/slurm"' \
  "colony slurm status shows the sweep name escaped (rc $rc: $(head -c 300 "$tmp/slurm" | cat -v))"

# ---- a database in a read-only folder ----
# tests may run as root, where chmod does not stop writes: a read-only bind mount
# in a private mount namespace (unshare -m as root, -rm otherwise), or else
# another user (nobody) reading a root-owned folder it cannot write
ro=$tmp/ro src=$tmp/src
mkdir -p "$ro" "$src/runs/slurm/inbox"
$T "$colony" submit "$root/jobs/demo.yaml" --db "$src/c.db" >/dev/null 2>&1
ns="unshare -m"; [ "$(id -u)" -eq 0 ] || ns="unshare -rm"
in_ro() { # command... run with $src mounted read-only at $ro
  $ns sh -c 'mount --bind -o ro "$1" "$2" && shift 2 && exec "$@"' sh "$src" "$ro" "$@"; }
how=""
if in_ro sh -c "! touch '$ro/probe'" 2>/dev/null; then how=mount; rodb=$ro/c.db
elif [ "$(id -u)" -eq 0 ] && command -v runuser >/dev/null && runuser -u nobody -- true 2>/dev/null; then
  how=nobody; rodb=$src/c.db
  chmod 755 "$tmp" "$src"; chmod 444 "$src/c.db"
  in_ro() { runuser -u nobody -- "$@"; }
fi
if [ -z "$how" ]; then
  echo "SKIPPED: read-only folder: neither a read-only bind mount nor another user is available here"
else
  echo "read-only folder by: $how"
  in_ro $T "$colony" query --db "$rodb" "SELECT count(*) FROM jobs" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  check '[ $rc -eq 0 ] && grep -qx 6 "$tmp/out"' "query in a read-only folder ($how; rc $rc: $(head -c 300 "$tmp/err"))"
  check 'grep -q "cannot be written here, so the outcomes in .* were not collected first" "$tmp/err" && ! grep -q error "$tmp/err"' \
    "query in a read-only folder: the collection skipped with a note, no error ($(head -c 300 "$tmp/err"))"
  in_ro $T "$colony" status --db "$rodb" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  check '[ $rc -eq 0 ] && grep -q "^demo  *6  *6 " "$tmp/out"' "status in a read-only folder ($how; rc $rc: $(head -c 300 "$tmp/err"))"
fi
exit $fail
