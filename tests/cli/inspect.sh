#!/usr/bin/env bash
# colony inspect and colony theory: frames listed, per-slice tables in every
# format with the issue's columns, no NaN anywhere, flat geometries' names.
set -u
colony=$1 scenes=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3

"$colony" simulate "$scenes/demo.yaml" --out "$tmp/s" --quiet >"$tmp/sum" || { echo "simulate failed"; exit 1; }
check 'grep -q "frames=5 " "$tmp/sum"' "five coverage frames: $(cat "$tmp/sum")"
f=$tmp/s/result.h5
"$colony" inspect "$f" >"$tmp/list" || fail=1
check '[ $(grep -cE "^ +[0-4] +(0.2|0.4|0.6|0.8|1) " "$tmp/list") -eq 5 ]' "frame list: $(cat "$tmp/list")"
check 'grep -q "k_g = " "$tmp/list" && grep -q "rho_dot/rho = " "$tmp/list" && grep -q "gamma = " "$tmp/list"' "derived quantities listed"
"$colony" inspect "$f" --frame 1.0 --format csv >"$tmp/csv" || fail=1
check '[ "$(head -1 "$tmp/csv")" = "slice,theta,n,S,theta_dot,rho_local,pressure,G_tt,G_pp,A_tt,A_pp" ]' "csv header: $(head -1 "$tmp/csv")"
check '[ $(grep -cE "^[0-9]+," "$tmp/csv") -eq 20 ]' "20 slices"
"$colony" inspect "$f" --frame 0.6 --format json >"$tmp/json" || fail=1
check '$py -c "import json,sys; d=json.load(open(sys.argv[1])); assert len(d[\"rows\"]) == 20 and d[\"frame\"][\"target_coverage\"] == 0.6 and \"k_g\" in d[\"derived\"]" "$tmp/json"' "json frame"
"$colony" inspect "$f" --frame 0.2 >"$tmp/table" || fail=1
check '! grep -qi "nan\|inf" "$tmp/csv" "$tmp/json" "$tmp/table" "$tmp/list"' "no NaN or inf in any output"
"$colony" inspect "$f" --format json | $py -c 'import json,sys; d=json.load(sys.stdin); assert len(d["frames"]) == 5' || { echo "FAILED: json frame list"; fail=1; }

# flat scenes: radial and channel names, frames on a time cadence
"$colony" simulate "$scenes/flat.yaml" --set stop.cells=60 --set 'analysis={coverages: [], every: 2 h}' --out "$tmp/f" --quiet >/dev/null || fail=1
"$colony" inspect "$tmp/f/result.h5" --index 1 --format csv >"$tmp/fcsv" || fail=1
check '[ "$(head -1 "$tmp/fcsv")" = "slice,r,n,S,v_r,rho_local,pressure,G_rr,G_tt,A_rr,A_tt" ]' "radial header: $(head -1 "$tmp/fcsv")"
"$colony" simulate "$scenes/channel.yaml" --set stop.time=3h --set 'analysis={coverages: [0.1], observables: [order, velocity]}' --out "$tmp/c" --quiet >/dev/null || fail=1
"$colony" inspect "$tmp/c/result.h5" --frame 0.1 --format csv >"$tmp/ccsv" || fail=1
check '[ "$(head -1 "$tmp/ccsv")" = "slice,x,n,S,v_x" ]' "channel header, only the observables asked for: $(head -1 "$tmp/ccsv")"
check '! grep -qi "nan" "$tmp/fcsv" "$tmp/ccsv"' "no NaN on flat scenes"

# errors
"$colony" inspect "$tmp/nope.h5" 2>"$tmp/err" && fail=1
check 'grep -q "nope.h5" "$tmp/err"' "missing file named"
"$colony" simulate "$scenes/sphere.yaml" --set stop.coverage=0.01 --out "$tmp/n" --quiet >/dev/null
"$colony" inspect "$tmp/n/result.h5" 2>"$tmp/err" && fail=1
check 'grep -q "no analysed frames" "$tmp/err"' "file without analysis: $(cat "$tmp/err")"

# theory
"$colony" theory sphere --k-g 0.59 --rho-rate 0.34 --slices 20 --format csv >"$tmp/th" || fail=1
check '[ "$(head -1 "$tmp/th")" = "theta,theta_dot,E_tt,E_pp,E_sum,S_pred,valid" ] && [ $(wc -l <"$tmp/th") -eq 21 ]' "theory csv"
check '$py -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); assert all(abs(float(x[\"E_sum\"]) - 0.25) < 1e-9 for x in r); assert [x[\"valid\"] for x in r] == [\"1\"]*10 + [\"0\"]*10" "$tmp/th"' "E sums to k_eff; valid on the upper half only"
for g in unconfined channel inward; do
  "$colony" theory $g --radius 30um --format json | $py -c 'import json,sys; d=json.load(sys.stdin); assert len(d["rows"]) == 21' || { echo "FAILED: theory $g json"; fail=1; }
done
"$colony" theory torus 2>/dev/null && { echo "FAILED: unknown geometry accepted"; fail=1; }
exit $fail
