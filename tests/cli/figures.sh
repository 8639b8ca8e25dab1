#!/usr/bin/env bash
# tools/figures (the colony_tools package) on a small database made by
# tiny real runs of the reproduction's sweeps (a small sphere, two seeds per
# division length, and small flat scenes): every figure is drawn, every
# panel has data, the report is written and links to the notes written by
# hand (not a copy of them), and a database without the sweeps is refused
# by name.
set -u
colony=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") root=$2
. "$(dirname "$0")/lib.sh"
db=$tmp/fig.db
mkdir -p "$tmp/scenes"
cat > "$tmp/scenes/sphere.yaml" <<'YAML'
name: sphere
surface: {kind: sphere, radius: 9 um}
effects: {growth: {}, division: {length: 6 um}, contact: {}, noise: {}}
initial: {kind: single}
stop: {coverage: 1.0}
output: {frame_every: 4 h, analysis_frames: true}
analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
YAML
cat > "$tmp/t-sphere-paper.yaml" <<'YAML'
sweep: t-sphere-paper
scene: scenes/sphere.yaml
cases:
  - {set: {effects.division.length: 6 um}, axes: {seed: [1, 2]}}
  - {set: {effects.division.length: 3 um}, axes: {seed: [1, 2]}}
YAML
cat > "$tmp/t-flat-unconfined.yaml" <<'YAML'
sweep: t-flat-unconfined
scene: {surface: {kind: plane}, effects: {growth: {}, division: {}, contact: {}, noise: {}}, initial: {kind: single},
        stop: {cells: 120}, analysis: {every: 2 h, observables: [order, velocity, density, strain]}}
axes: {seed: [1, 2]}
YAML
cat > "$tmp/t-flat-channel.yaml" <<'YAML'
sweep: t-flat-channel
scene: {surface: {kind: plane}, effects: {growth: {}, division: {}, contact: {}, noise: {}, channel: {width: 16 um, outlet: 12 um}},
        initial: {kind: random, count: 6, radius: 5 um}, stop: {time: 9 h},
        analysis: {every: 1 h, coverages: [], slices: 8, observables: [order, velocity, density, strain]}}
axes: {seed: [1, 2]}
YAML
cat > "$tmp/t-flat-inward.yaml" <<'YAML'
sweep: t-flat-inward
scene: {surface: {kind: plane}, effects: {growth: {}, division: {}, contact: {}, noise: {}, wall: {radius: 10 um}},
        initial: {kind: ring, count: 10, radius: 9 um}, stop: {coverage: 1.0},
        analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0], slices: 8, observables: [order, velocity, density, strain]}}
axes: {seed: [1, 2]}
YAML
for s in sphere-paper flat-unconfined flat-channel flat-inward; do
  "$colony" submit "$tmp/t-$s.yaml" --db "$db" >/dev/null || { echo "FAILED: submit t-$s"; fail=1; }
done
(cd "$tmp" && "$colony" run -j 2 --db "$db" --quiet) || { echo "FAILED: colony run"; fail=1; }
for s in sphere-paper flat-unconfined flat-channel flat-inward; do "$colony" aggregate "t-$s" --db "$db" >/dev/null; done
out=$tmp/figs
/usr/bin/python3 "$root/tools/figures" all --db "$db" --out "$out" --colony "$colony" --prefix t- > "$tmp/panels.txt" 2> "$tmp/figures.err"
rc=$?
check '[ $rc -eq 0 ]' "every figure drawn, every panel with data: $(cat "$tmp/figures.err")"
check '[ "$(grep -c "^panel " "$tmp/panels.txt")" -ge 40 ]' "panels listed: $(grep -c "^panel " "$tmp/panels.txt")"
check '! grep -q ": 0 points" "$tmp/panels.txt"' "no empty panel: $(grep ": 0 points" "$tmp/panels.txt" | head -3)"
for f in fig2ab-sphere-pictures fig2cf-profiles-6um fig2cf-profiles-3um fig3-theta-dot fig4-strain flat-velocity-order; do
  check '[ -s "$out/$f.png" ] && head -c 8 "$out/$f.png" | grep -q PNG' "$f.png written"
done
check 'grep -q "2a coverage 0.2 from x: [1-9]" "$tmp/panels.txt"' "pictures hold cells: $(grep '^panel 2a' "$tmp/panels.txt" | head -1)"
/usr/bin/python3 "$root/tools/figures" report --db "$db" --out "$out" --colony "$colony" --prefix t- --doc "$tmp/repro.md" --jobs 2 \
  --command test > /dev/null 2> "$tmp/report.err"
check '[ $? -eq 0 ] && grep -q "k_g measured" "$tmp/repro.md" && grep -q "| 6 um | 2 |" "$tmp/repro.md"' "report written: $(cat "$tmp/report.err")"
check 'grep -q "fig4-strain.png" "$tmp/repro.md"' "report shows the figures"
printf '# Notes of the run\n\nA sentence only the notes hold.\n' > "$tmp/notes.md"
/usr/bin/python3 "$root/tools/figures" report --db "$db" --out "$out" --colony "$colony" --prefix t- --doc "$tmp/repro.md" --jobs 2 \
  --command test --notes "$tmp/notes.md" > /dev/null 2> "$tmp/report.err"
check '[ $? -eq 0 ] && tail -3 "$tmp/repro.md" | grep -qxF "Written by hand after the run: [notes.md](notes.md)." && grep -qx "## Notes of the run" "$tmp/repro.md"' \
  "report links to the notes: $(tail -3 "$tmp/repro.md") $(cat "$tmp/report.err")"
check '! grep -q "only the notes hold" "$tmp/repro.md"' "report does not copy the notes"
# the wrong database: every panel is reported empty, and the exit status says so
"$colony" submit "$tmp/t-flat-inward.yaml" --db "$tmp/other.db" > /dev/null
/usr/bin/python3 "$root/tools/figures" theta-dot --db "$tmp/other.db" --out "$tmp/o" --colony "$colony" --prefix t- > /dev/null 2>&1
check '[ $? -eq 1 ]' "a database without the sphere sweep is refused"
/usr/bin/python3 "$root/tools/figures" all --db "$tmp/missing.db" --out "$tmp/o" > /dev/null 2>&1
check '[ $? -eq 2 ]' "a missing database is refused"
exit $fail
