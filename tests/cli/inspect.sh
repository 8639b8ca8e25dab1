#!/usr/bin/env bash
# colony inspect and colony theory: frames listed, per-slice tables in every
# format with the documented columns, no NaN anywhere, flat geometries' names.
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
check '[ "$(head -1 "$tmp/csv")" = "slice,theta,n,S,theta_dot,rho_local,pressure,G_tt,G_pp,A_tt,A_pp,S_aw,theta_dot_aw,G_tt_aw,G_pp_aw,A_tt_aw,A_pp_aw,rho_rate_cap" ]' "csv header: $(head -1 "$tmp/csv")"
check '[ $(grep -cE "^[0-9]+," "$tmp/csv") -eq 20 ]' "20 slices"
"$colony" inspect "$f" --frame 0.6 --format json >"$tmp/json" || fail=1
check '$py -c "import json,sys; d=json.load(open(sys.argv[1])); assert len(d[\"rows\"]) == 20 and d[\"frame\"][\"target_coverage\"] == 0.6 and \"k_g\" in d[\"derived\"]" "$tmp/json"' "json frame"
"$colony" inspect "$f" --frame 0.2 >"$tmp/table" || fail=1
check '! grep -qi "nan\|inf" "$tmp/csv" "$tmp/json" "$tmp/table" "$tmp/list"' "no NaN or inf in any output"
"$colony" inspect "$f" --format json | $py -c 'import json,sys; d=json.load(sys.stdin); assert len(d["frames"]) == 5' || { echo "FAILED: json frame list"; fail=1; }
# the three estimates of rho_dot/rho, named in every format, and colony theory takes each by name
check 'grep -q "bulk = .*paper = .*flux = " "$tmp/list"' "three rho_dot/rho listed: $(grep three "$tmp/list")"
"$colony" inspect "$f" --format json | $py -c '
import json, sys
d = json.load(sys.stdin)["derived"]
assert d["rho_rate_bulk"] == d["rho_rate"] and d["rho_frames_paper"] == 5 and d["rho_rate_paper"] > 0 and d["rho_frames_flux"] == 3, d' \
  || { echo "FAILED: json derived names the three rates"; fail=1; }
"$colony" inspect "$f" --format csv | grep -q "rho_rate_paper=.*rho_rate_flux=" || { echo "FAILED: csv derived names the three rates"; fail=1; }
paper=$("$colony" inspect "$f" --format json | $py -c 'import json,sys; print(json.load(sys.stdin)["derived"]["rho_rate_paper"])')
"$colony" theory sphere --from "$f" --rho-rate paper --slices 20 --format json | $py -c '
import json, sys
d = json.load(sys.stdin); assert abs(d["rho_rate"] - float(sys.argv[1])) < 1e-5 * abs(float(sys.argv[1])), d["rho_rate"]' "$paper" \
  || { echo "FAILED: theory --rho-rate paper --from reads the run's rate"; fail=1; }
"$colony" theory sphere --rho-rate flux 2>"$tmp/err" && fail=1
check 'grep -q "from RESULT.h5" "$tmp/err"' "a named rate without --from: $(cat "$tmp/err")"
"$colony" theory sphere --rho-rate fast 2>"$tmp/err" && fail=1
check 'grep -q "bulk, paper or flux" "$tmp/err"' "an unknown rate name: $(cat "$tmp/err")"

# flat scenes: radial and channel names, frames on a time cadence
"$colony" simulate "$scenes/flat.yaml" --set stop.cells=60 --set 'analysis={coverages: [], every: 2 h}' --out "$tmp/f" --quiet >/dev/null || fail=1
"$colony" inspect "$tmp/f/result.h5" --index 1 --format csv >"$tmp/fcsv" || fail=1
check '[ "$(head -1 "$tmp/fcsv")" = "slice,r,n,S,v_r,rho_local,pressure,G_rr,G_tt,A_rr,A_tt,S_aw,v_r_aw,G_rr_aw,G_tt_aw,A_rr_aw,A_tt_aw" ]' "radial header: $(head -1 "$tmp/fcsv")"
"$colony" simulate "$scenes/channel.yaml" --set stop.time=3h --set 'analysis={coverages: [0.1], observables: [order, velocity]}' --out "$tmp/c" --quiet >/dev/null || fail=1
"$colony" inspect "$tmp/c/result.h5" --frame 0.1 --format csv >"$tmp/ccsv" || fail=1
check '[ "$(head -1 "$tmp/ccsv")" = "slice,x,n,S,v_x,S_aw,v_x_aw" ]' "channel header, only the observables asked for: $(head -1 "$tmp/ccsv")"
check '! grep -qi "nan" "$tmp/fcsv" "$tmp/ccsv"' "no NaN on flat scenes"
"$colony" inspect "$tmp/f/result.h5" --format json | $py -c 'import json,sys; d=json.load(sys.stdin)["derived"]; assert d["rho_rate_flux"] is None, d' \
  || { echo "FAILED: no flux rate off a sphere (null in json)"; fail=1; }
"$colony" inspect "$tmp/f/result.h5" --format csv >"$tmp/fl" && check '! grep -qi "nan" "$tmp/fl"' "no NaN in a flat scene's list"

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
