#!/usr/bin/env bash
# theory_from.sh COLONY ROOT: `colony theory GEOMETRY --from RESULT` takes
# the profile's length from the run (the channel's outlets, the wall's or the
# sphere's radius, a free colony's reach) unless --radius is given, and
# refuses a run of another geometry without --radius.
colony=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
root=$2
scenes=$root/jobs/scenes
. "$(dirname "$0")/lib.sh"

# the first and last coordinate of a table's rows, and the header's radius
span() { awk '/^#/ { for (i = 1; i < NF; i++) if ($i == "radius") r = $(i + 1); next }
              $1 ~ /^-?[0-9]/ { if (first == "") first = $1; last = $1 }
              END { printf "%s %s %s", first, last, r }'; }

# a channel with outlets at x = +-40 um: the profile spans -40 .. 40
"$colony" simulate "$scenes/channel.yaml" --set stop.time=2h \
    --set 'analysis={coverages: [0.1], observables: [order, velocity]}' --out "$tmp/c" --quiet >/dev/null ||
    { echo "FAILED: channel run"; exit 1; }
got=$("$colony" theory channel --from "$tmp/c/result.h5" --points 5 | span)
check '[ "$got" = "-40.0000 40.0000 40" ]' "channel --from: x from -40 to 40 um (got $got)"
got=$("$colony" theory channel --from "$tmp/c/result.h5" --points 3 --radius 10um | span)
check '[ "$got" = "-10.0000 10.0000 10" ]' "channel --from with --radius 10um: x from -10 to 10 (got $got)"
got=$("$colony" theory channel --from "$tmp/c/result.h5" --points 3 --format csv | tail -1 | cut -d, -f1)
check '[ "$got" = 40 ]' "csv: the last x is the outlet (got $got)"
got=$("$colony" theory channel --points 3 | span)
check '[ "$got" = "-14.0000 14.0000 14" ]' "channel without --from: 14 um (got $got)"

# a run of another geometry: its length is not this one's
"$colony" theory sphere --from "$tmp/c/result.h5" >"$tmp/out" 2>"$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ ! -s "$tmp/out" ]' "sphere --from a channel run refused (exit $rc)"
check 'grep -qF "is a run of the channel geometry, not sphere: give --radius" "$tmp/err"' "says why: $(cat "$tmp/err")"
"$colony" theory sphere --from "$tmp/c/result.h5" --radius 14um >/dev/null
check '[ $? -eq 0 ]' "with --radius it prints the sphere's profile"

# inward growth in a wall of radius 30 um: r up to 30
"$colony" simulate "$scenes/inward.yaml" --set stop.time=1h --set 'analysis={coverages: [], every: 0.5 h}' \
    --out "$tmp/i" --quiet >/dev/null || { echo "FAILED: inward run"; exit 1; }
got=$("$colony" theory inward --from "$tmp/i/result.h5" --points 4 | span)
check '[ "$got" = "7.5000 30.0000 30" ]' "inward --from: r from 7.5 to 30 um (got $got)"

# the small sphere of radius 9 um
"$colony" simulate "$scenes/demo.yaml" --set stop.coverage=0.3 --set 'analysis.coverages=[0.1, 0.2, 0.3]' \
    --out "$tmp/s" --quiet >/dev/null || { echo "FAILED: sphere run"; exit 1; }
got=$("$colony" theory sphere --from "$tmp/s/result.h5" --slices 4 | span)
check '[ "${got##* }" = 9 ]' "sphere --from: radius 9 um (got $got)"

# a free colony: out to its last analysed frame's outermost ring with cells
"$colony" simulate "$scenes/flat.yaml" --set stop.cells=60 --set 'analysis={coverages: [], every: 2 h}' \
    --out "$tmp/f" --quiet >/dev/null || { echo "FAILED: flat run"; exit 1; }
last=$("$colony" inspect "$tmp/f/result.h5" --index 3 --format csv | awk -F, 'NR > 1 && $3 > 0 && $1 ~ /^[0-9]/ { r = $2 } END { print r + 1 }')
got=$("$colony" theory unconfined --from "$tmp/f/result.h5" --points 3 | span)
check '[ "$got" = "0.0000 $last.0000 $last" ]' "unconfined --from: r from 0 to the outer ring's edge, $last um (got $got)"
exit $fail
