#!/usr/bin/env bash
# colony simulate end to end: the summary line, the H5MD layout of the
# result, the digest stored in the file, reruns, --set overrides, and
# errors in --set values.
# usage: simulate.sh COLONY SCENE_DIR
set -u
colony=$1 scenes=$2
. "$(dirname "$0")/lib.sh"

sim() { "$colony" simulate "$scenes/sphere.yaml" --set stop.coverage=0.05 --set output.frame_every=0.5h --quiet "$@"; }
line1=$(sim --out "$tmp/a") || { echo "simulate failed"; exit 1; }
line2=$(sim --out "$tmp/b")
line3=$(sim --out "$tmp/c" --set seed=2)
d1=$(sed -n 's/.*digest=\([0-9a-f]*\)$/\1/p' <<<"$line1")
d2=$(sed -n 's/.*digest=\([0-9a-f]*\)$/\1/p' <<<"$line2")
d3=$(sed -n 's/.*digest=\([0-9a-f]*\)$/\1/p' <<<"$line3")
check '[ ${#d1} -eq 64 ]' "summary ends with digest=<64 hex>: $line1"
check '[ "$d1" = "$d2" ]' "same scene and seed give the same digest"
check '[ "$d1" != "$d3" ]' "--set seed=2 gives another digest"
check 'grep -q "coverage=0.05" <<<"$line1"' "coverage reached in the summary: $line1"

f=$tmp/a/result.h5
check '[ -f "$f" ] && ! ls "$tmp"/a/*.tmp.* >/dev/null 2>&1' "result.h5 in place, no temporary left"
stored=$(h5dump -a /colony/digest "$f" | sed -n 's/.*"\([0-9a-f]\{64\}\)".*/\1/p')
check '[ "$stored" = "$d1" ]' "digest stored in the file ($stored)"
check 'h5dump -a /h5md/version "$f" | grep -q "1, 1"' "h5md version 1.1"
check 'h5dump -a /h5md/creator/name "$f" | grep -q colony' "h5md creator"
check 'h5dump -a /h5md/author/name "$f" | grep -q "DATA"' "h5md author"
for e in position axis length growth_rate id parent birth_time velocity; do
  check 'h5dump -H -d /particles/cells/$e/value "$f" >/dev/null 2>&1' "element $e/value"
  check 'h5dump -H -d /particles/cells/$e/step "$f" >/dev/null 2>&1 && h5dump -H -d /particles/cells/$e/time "$f" >/dev/null 2>&1' "element $e step and time"
done
check 'h5dump -H -d /particles/cells/position/value "$f" | grep -q "SIMPLE { ( [0-9]*, [0-9]*, 3 )"' "position is (frames, N, 3)"
check 'h5dump -d /observables/coverage/value "$f" >/dev/null && h5dump -d /observables/cells/time "$f" >/dev/null' "time series of N and coverage"
check 'h5dump -a /particles/cells/box/boundary "$f" | grep -q none' "box boundary"
check '! h5dump -H -d /particles/cells/virial/value "$f" >/dev/null 2>&1' "no virial unless asked for"
sim --out "$tmp/v" --set output.stress=true >/dev/null
check 'h5dump -H -d /particles/cells/virial/value "$tmp/v/result.h5" | grep -q "9 )"' "virial written when output.stress is on"

# an error in a --set value points at the --set argument and writes nothing
"$colony" simulate "$scenes/sphere.yaml" --set stop.coverage=lots --out "$tmp/bad" --quiet 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ]' "bad --set exits 1"
check 'grep -qF -- "--set stop.coverage=lots: coverage must be a plain number" "$tmp/err"' "bad --set message: $(cat "$tmp/err")"
check '[ ! -e "$tmp/bad" ]' "bad --set writes nothing"
"$colony" simulate "$scenes/sphere.yaml" --set surface.radus=3um --out "$tmp/bad" --quiet 2>"$tmp/err"
check 'grep -qF "did you mean '"'"'radius'"'"'" "$tmp/err"' "unknown --set key suggests: $(cat "$tmp/err")"

# threads are an execution choice: same digest; bad counts are refused, naming their source
line4=$(sim --no-output --threads 3)
check '[ "$(sed -n "s/.*digest=\([0-9a-f]*\)$/\1/p" <<<"$line4")" = "$d1" ]' "--threads 3 gives the same digest: $line4"
"$colony" simulate "$scenes/sphere.yaml" --threads 0 --no-output --quiet 2>"$tmp/err"; rc=$?
check '[ $rc -eq 2 ] && grep -qF -- "--threads: '"'"'0'"'"' is not a thread count" "$tmp/err"' "--threads 0 refused: $(cat "$tmp/err")"
COLONY_THREADS=many "$colony" simulate "$scenes/sphere.yaml" --no-output --quiet 2>"$tmp/err"; rc=$?
check '[ $rc -eq 2 ] && grep -qF "COLONY_THREADS" "$tmp/err"' "bad COLONY_THREADS refused: $(cat "$tmp/err")"
# the size from which loops split: a machine's own measurement may replace the built-in one
for bad in 0 -5 2k 1e3 99999999999; do
  COLONY_THREADS_MIN_CELLS=$bad "$colony" simulate "$scenes/sphere.yaml" --no-output --quiet 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 2 ] && grep -qF "COLONY_THREADS_MIN_CELLS: '"'"'$bad'"'"' is not a cell count" "$tmp/err"' \
    "COLONY_THREADS_MIN_CELLS=$bad refused: $(cat "$tmp/err")"
done
# threads from one cell on: the same digest (few steps, and waiting threads asleep, so that a busy
# machine does not make two spinning threads crawl)
short=(--set stop.steps=20000)  # 36 cells, some touching
dshort=$("$colony" simulate "$scenes/inward.yaml" "${short[@]}" --no-output --quiet | sed -n 's/.*digest=\([0-9a-f]*\)$/\1/p')
line5=$(OMP_WAIT_POLICY=passive COLONY_THREADS_MIN_CELLS=1 "$colony" simulate "$scenes/inward.yaml" "${short[@]}" --no-output --quiet --threads 2)
check '[ -n "$dshort" ] && [ "$(sed -n "s/.*digest=\([0-9a-f]*\)$/\1/p" <<<"$line5")" = "$dshort" ]' \
  "threads split from one cell give the same digest: $line5"
exit $fail
