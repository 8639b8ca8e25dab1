#!/usr/bin/env bash
# Checksummed HDF5: a result and a job's checkpoint have superblock version
# 3, every object a version-2 object header (checksummed), and none of the
# older, unchecked structures (version-1 B-trees, local and global heaps,
# symbol table nodes); both read back. A result in HDF5's older format is
# refused with a message that says how to rewrite it, and the rewritten file
# reads as the original did. A changed byte in the superblock or in an object
# header is refused (exit 1, the file named), never a crash or a hang; so
# are the files in tests/fuzz/hdf5/ that crashed HDF5 itself. A
# job whose checkpoint is in the older format stays interrupted with the
# reason, its checkpoint and its database row as they were; rewritten by
# h5repack it resumes to the digest of the job run through.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
T="timeout 60"
q() { "$colony" query --db "$1" --format csv "$2" | tail -n +2; }
checksummed() { # file: prints the number of objects, fails when one is not checksummed
  $py - "$1" <<'PY'
import sys, h5py
fn = sys.argv[1]
data = open(fn, "rb").read()
assert data[:8] == b"\x89HDF\r\n\x1a\n" and data[8] == 3, "superblock version %d" % data[8]
for sig in (b"TREE", b"HEAP", b"SNOD", b"GCOL"):
    assert sig not in data, "an unchecked structure (%s) at %d" % (sig.decode(), data.find(sig))
with h5py.File(fn, "r") as h:
    addrs = {h5py.h5o.get_info(h["/"].id).addr}
    h.visititems(lambda name, o: addrs.add(h5py.h5o.get_info(o.id).addr))
old = [a for a in addrs if data[a:a + 4] != b"OHDR"]
assert not old, "object headers of version 1 at %s" % old[:5]
print(len(addrs))
PY
}
set_sha() { # db, file: the database takes file's SHA-256 as its job's checkpoint's
  $py -c 'import sqlite3, sys; c = sqlite3.connect(sys.argv[1])
c.execute("UPDATE jobs SET checkpoint_sha256 = ?", (sys.argv[2],)); c.commit()' \
    "$1" "$(sha256sum "$2" | cut -d' ' -f1)"
}
"$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.05 \
  --set 'analysis.coverages=[0.02, 0.04]' --out "$tmp/s" --quiet >/dev/null ||
  { echo "simulate failed"; exit 1; }
f=$tmp/s/result.h5
n=$(checksummed "$f") || fail=1
check '[ "${n:-0}" -gt 50 ]' "the result: $n objects, every one checksummed"
"$colony" inspect "$f" --format csv >"$tmp/good" || fail=1
check 'grep -qE "^1,0.04," "$tmp/good"' "the result reads back: $(head -3 "$tmp/good")"

# a job's checkpoint
cat >"$tmp/sweep.yaml" <<EOF
sweep: h5
scene: $root/jobs/scenes/demo.yaml
set: {stop.steps: 4000}
checkpoint: {every_steps: 1500}
axes: {seed: [1]}
EOF
"$colony" submit "$tmp/sweep.yaml" --db "$tmp/j.db" >/dev/null &&
  "$colony" run --db "$tmp/j.db" --quiet || fail=1
ck=$tmp/$(q "$tmp/j.db" "SELECT checkpoint FROM jobs") # stored relative to the database's folder
n=$(checksummed "$ck") || fail=1
check '[ "${n:-0}" -gt 50 ]' "the checkpoint $ck: $n objects, every one checksummed"

# the older format (superblock version 0): refused, and how to rewrite it said
h5repack "$f" "$tmp/old.h5" || fail=1
check '[ "$(head -c 9 "$tmp/old.h5" | tail -c 1 | od -An -tu1 | tr -d " ")" = 0 ]' \
  "h5repack writes superblock version 0"
$T "$colony" inspect "$tmp/old.h5" --format csv >"$tmp/out" 2>"$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && [ ! -s "$tmp/out" ]' "older format: exit 1, nothing printed (got $rc)"
want="old.h5: not a checksummed HDF5 file (superblock version 0; colony writes version 3"
check 'grep -qF "$want" "$tmp/err"' "older format refused: $(cat "$tmp/err")"
check 'grep -qF "h5repack -L -m 2 -f FLET $tmp/old.h5 NEW.h5" "$tmp/err"' \
  "the message says how to rewrite it"
h5repack -L -m 2 -f FLET "$tmp/old.h5" "$tmp/new.h5" || fail=1
n=$(checksummed "$tmp/new.h5") || fail=1
"$colony" inspect "$tmp/new.h5" --format csv >"$tmp/new" || fail=1
check 'cmp -s "$tmp/good" "$tmp/new"' \
  "rewritten by h5repack -L -m 2 -f FLET ($n objects, every one checksummed): reads as the original"

# one changed byte: in the superblock (the extension's address, the end of
# file), in the root group's object header, in the object header of a group
# or dataset each command reads, and the first byte of one made a version-1
# header's ("OHDR" -> 0x01 "HDR")
flip() { # offset, xor
  $py -c 'import sys; d = bytearray(open(sys.argv[1], "rb").read())
d[int(sys.argv[2])] ^= int(sys.argv[3]); open(sys.argv[4], "wb").write(d)' \
    "$f" "$1" "$2" "$tmp/bad.h5"
}
at() { # the address of the object header of $f's object $1
  $py -c 'import sys, h5py
print(h5py.h5o.get_info(h5py.File(sys.argv[1], "r")[sys.argv[2]].id).addr)' "$f" "$1"
}
refused() { # what, expected message after the file name, colony arguments...
  local what=$1 want=$2; shift 2
  $T "$colony" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  check '[ $rc -eq 1 ] && grep -qF "bad.h5: $want" "$tmp/err"' \
    "$what: exit 1 (got $rc), '$want': $(head -c 300 "$tmp/err")"
}
analysis=$(at /analysis) position=$(at /particles/cells/position/value)
sb="damaged superblock: its checksum"
for case in "20 1 $sb" "30 2 $sb" "$((48 + 40)) 8 HDF5: cannot" \
            "$((analysis + 30)) 16 HDF5: cannot" "$analysis 78 HDF5: cannot"; do
  set -- $case; b=$1 x=$2; shift 2
  flip "$b" "$x"
  refused "byte $b ^ $x, inspect" "$*" inspect "$tmp/bad.h5" --format csv
  refused "byte $b ^ $x, theory" "$*" theory sphere --from "$tmp/bad.h5"
  check '[ ! -s "$tmp/out" ]' "byte $b ^ $x: nothing printed"
done
for case in "20 1 $sb" "$((48 + 40)) 8 HDF5: cannot" "$((position + 30)) 16 HDF5: cannot" \
            "$position 78 HDF5: cannot"; do
  set -- $case; b=$1 x=$2; shift 2
  flip "$b" "$x"
  refused "byte $b ^ $x, render" "$*" render "$tmp/bad.h5" --out "$tmp/bad.png"
  refused "byte $b ^ $x, export" "$*" export "$tmp/bad.h5" --format xyz --out "$tmp/bad.xyz"
  check '[ ! -e "$tmp/bad.png" ] && [ ! -e "$tmp/bad.xyz" ]' \
    "byte $b ^ $x: nothing rendered or exported"
done

# the files that crashed HDF5 1.10 itself under the fuzzer (older format
# files): refused before HDF5 reads them
for h in "$root"/tests/fuzz/hdf5/*.h5; do
  $T "$colony" inspect "$h" >"$tmp/out" 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 1 ] && grep -qF "$(basename "$h"): not a checksummed HDF5 file" "$tmp/err"' \
    "$(basename "$h"): refused (rc $rc): $(head -c 200 "$tmp/err")"
done

# a job's checkpoint in the older format (as an older colony wrote it and
# recorded its checksum): the job stays interrupted, nothing else changes
mkdir "$tmp/o"
db=$tmp/o/o.db # its jobs beside it, apart from the finished job's above
"$colony" submit "$tmp/sweep.yaml" --db "$db" >/dev/null || fail=1
COLONY_FAULT=ckpt-enospc=2 "$colony" run --db "$db" --quiet 2>/dev/null
ck=$tmp/o/$(q "$db" "SELECT checkpoint FROM jobs")
check '[ "$(q "$db" "SELECT status FROM jobs")" = interrupted ] && [ -f "$ck" ]' \
  "a job interrupted with a checkpoint"
h5repack "$ck" "$tmp/ck0.h5" && mv "$tmp/ck0.h5" "$ck" || fail=1
sha=$(sha256sum "$ck" | cut -d' ' -f1)
set_sha "$db" "$ck"
row="SELECT status, step, checkpoint, checkpoint_sha256, checkpoint_prev_sha256, digest FROM jobs"
before=$(q "$db" "$row")
$T "$colony" run --db "$db" --quiet 2>"$tmp/err"; rc=$?
check '[ $rc -ne 124 ] && [ $rc -lt 128 ]' "colony run ends (rc $rc): $(head -c 300 "$tmp/err")"
check '[ "$(q "$db" "$row")" = "$before" ]' \
  "the job's row is as it was: $before / $(q "$db" "$row")"
err=$(q "$db" "SELECT error FROM jobs")
want="checkpoint.h5: not a checksummed HDF5 file (superblock version 0"
check 'echo "$err" | grep -qF "$want" && echo "$err" | grep -qF "cannot resume from it"' \
  "the reason is recorded: $err"
check '[ "$(sha256sum "$ck" | cut -d" " -f1)" = "$sha" ] && [ ! -e "$(dirname "$ck")/result.h5" ]' \
  "the checkpoint is kept, no result written"
# rewritten by h5repack (its new checksum put in the database by hand), it
# resumes to the digest of the job run through
h5repack -L -m 2 -f FLET "$ck" "$tmp/ck3.h5" && mv "$tmp/ck3.h5" "$ck" || fail=1
n=$(checksummed "$ck") || fail=1
set_sha "$db" "$ck"
$T "$colony" run --db "$db" --quiet 2>"$tmp/err"
want=$(q "$tmp/j.db" "SELECT digest FROM jobs")
got=$(q "$db" "SELECT status || ' ' || digest FROM jobs")
resumed=$(q "$db" "SELECT count(*) FROM events WHERE kind = 'resumed'")
check '[ "$got" = "done $want" ] && [ "$resumed" = 1 ]' \
  "the rewritten checkpoint ($n objects, all checksummed) resumes: $got vs $want $(cat "$tmp/err")"
exit $fail
