#!/usr/bin/env bash
# Result files carry a Fletcher32 checksum on every dataset: flipping bytes
# inside a dataset of a real result makes inspect report the corruption
# (exit 1, naming the column) instead of printing wrong numbers; every
# dataset with data has the filter.
set -u
colony=$1 scenes=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
"$colony" simulate "$scenes/demo.yaml" --set stop.coverage=0.4 --set 'analysis.coverages=[0.2, 0.4]' --out "$tmp/s" --quiet >/dev/null || { echo "simulate failed"; exit 1; }
f=$tmp/s/result.h5
"$colony" inspect "$f" --frame 0.4 --format csv >"$tmp/good" || fail=1
check '[ $(grep -cE "^[0-9]+," "$tmp/good") -eq 20 ]' "the intact file reads: $(head -3 "$tmp/good")"
# every dataset with data is checksummed
h5dump -p -H "$f" >"$tmp/layout"
nds=$(grep -c 'STORAGE_LAYOUT' "$tmp/layout"); nfl=$(grep -c 'CHECKSUM FLETCHER32' "$tmp/layout")
nempty=$(grep -A2 'STORAGE_LAYOUT' "$tmp/layout" | grep -A1 CONTIGUOUS | grep -c 'SIZE 0 ')
check '[ "$nds" -gt 20 ] && [ $((nfl + nempty)) -eq "$nds" ]' "$nfl of $nds datasets have the Fletcher32 filter ($nempty empty, contiguous)"
# flip one byte in the middle of the column theta_dot of frame 1
col=/analysis/frames/001/slices/theta_dot
h5dump -d "$col" -b LE -o "$tmp/col.bin" "$f" >/dev/null || fail=1
cp "$f" "$tmp/bad.h5"
$py - "$tmp/bad.h5" "$tmp/col.bin" <<'PY' || fail=1
import sys
data = bytearray(open(sys.argv[1], "rb").read()); col = open(sys.argv[2], "rb").read()
at = data.find(col)
assert at >= 0 and len(col) >= 80, "column bytes not found in the file"
assert data.find(col, at + 1) < 0, "column bytes found twice"
data[at + len(col) // 2] ^= 0x5a
open(sys.argv[1], "wb").write(data)
PY
"$colony" inspect "$tmp/bad.h5" --frame 0.4 --format csv >"$tmp/out" 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ]' "corrupted file: exit 1 (got $rc)"
check 'grep -q "cannot read column $col" "$tmp/err" && grep -qi "checksum" "$tmp/err"' "corruption reported: $(cat "$tmp/err")"
check '! grep -qE "^[0-9]+," "$tmp/out"' "no rows printed from corrupted data"
exit $fail
