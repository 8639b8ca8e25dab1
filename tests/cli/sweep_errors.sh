#!/usr/bin/env bash
# sweep_errors.sh COLONY ROOT: a value that the scene refuses is reported
# where it was given: a sweep's value at the sweep file's line and column,
# with the job's parameters; a --set value at the option, --set key=value.
colony=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
root=$2
. "$(dirname "$0")/lib.sh"
mkdir -p "$tmp/scenes"
cp "$root/jobs/scenes/demo.yaml" "$tmp/scenes/"
cd "$tmp" || exit 1

refused() { # name, expected text, command...: exit 1 and the text on stderr
    local name=$1 want=$2
    shift 2
    "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    check '[ $rc -eq 1 ]' "$name: exit 1 (got $rc)"
    check 'grep -qF -- "$want" "$tmp/err"' "$name: expected '$want', got: $(cat "$tmp/err")"
}

# a swept radius too small for the cells: at the sweep's `7 um`, not the base's `radius: 9 um`
cat >radius.yaml <<'YAML'
# a sweep over the sphere's radius with one value the scene refuses
sweep: radius
scene: scenes/demo.yaml
axes:
  seed: {from: 3, to: 3}
  surface.radius: [9 um, 7 um]
YAML
refused swept_radius "radius.yaml:6:26: job seed=3, surface.radius=7 um: sphere radius 7 um is too small" \
    "$colony" submit radius.yaml --dry-run --db "$tmp/x.db"
check 'grep -qF "  surface.radius: [9 um, 7 um]" "$tmp/err"' "the sweep's line is shown: $(cat "$tmp/err")"
check '[ ! -e "$tmp/x.db" ]' "nothing written"

# a value of a range axis, and a set value
cat >range.yaml <<'YAML'
sweep: range
scene: scenes/demo.yaml
set: {stop.coverage: 0.5}
cases:
  - {axes: {seed: {from: 1, to: 2}}, set: {initial.kind: ring}}
YAML
refused case_set "range.yaml:5:58: job initial.kind=ring, seed=1, stop.coverage=0.5: initial kind 'ring' needs count and radius" \
    "$colony" submit range.yaml --dry-run --db "$tmp/x.db"

# a swept key the base does not have (a map made on the way): at the sweep's value
cat >wall.yaml <<'YAML'
sweep: wall
scene: scenes/demo.yaml
axes:
  effects.wall.radius: [20 um]
YAML
refused new_map "wall.yaml:4:25: job effects.wall.radius=20 um: a circular wall needs surface.kind: plane" \
    "$colony" submit wall.yaml --dry-run --db "$tmp/x.db"

# a swept value that makes the base's own key wrong: at the base's key, with the job
cat >length.yaml <<'YAML'
sweep: length
scene: scenes/demo.yaml
axes:
  effects.division.length: [6 um, 12 um]
YAML
refused base_key "scenes/demo.yaml:6:25: job effects.division.length=12 um: sphere radius 9 um is too small" \
    "$colony" submit length.yaml --dry-run --db "$tmp/x.db"

# a value's own mistake: at the value, with the job
cat >unit.yaml <<'YAML'
sweep: unit
scene: scenes/demo.yaml
axes:
  effects.division.length: [4]
YAML
refused value "unit.yaml:4:29: job effects.division.length=4: length: missing unit" \
    "$colony" submit unit.yaml --dry-run --db "$tmp/x.db"

# --set: at the option, written as given
refused set_radius "colony: error: --set surface.radius=7um: sphere radius 7 um is too small" \
    "$colony" simulate scenes/demo.yaml --set surface.radius=7um --no-output --quiet
refused set_range "colony: error: --set surface.radius=-7um: radius = -7um is out of range" \
    "$colony" simulate scenes/demo.yaml --set surface.radius=-7um --no-output --quiet
refused set_new_map "colony: error: --set effects.wall.radius=30 um: a circular wall needs surface.kind: plane" \
    "$colony" simulate scenes/demo.yaml --set 'effects.wall.radius=30 um' --no-output --quiet
refused set_unknown "colony: error: --set surface.radiuss=7um: unknown key 'radiuss' in surface (did you mean 'radius'?)" \
    "$colony" scene scenes/demo.yaml --set surface.radiuss=7um
refused set_syntax "colony: error: --set initial.position=[1 um, 2: YAML syntax error" \
    "$colony" scene scenes/demo.yaml --set 'initial.position=[1 um, 2'
refused set_no_equals "colony: error: --set: 'foo' is not key.path=value" "$colony" scene scenes/demo.yaml --set foo
# a mistake in the scene file itself is still placed there
refused scene_key "scenes/demo.yaml:6:25: surface.radius is only for a sphere" \
    "$colony" scene scenes/demo.yaml --set surface.kind=plane
exit $fail
