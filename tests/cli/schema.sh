#!/usr/bin/env bash
# schemas/scene.schema.json is exactly what the decoder's table generates,
# and every shipped scene decodes (the schema and the decoder agree on them).
set -u
colony=$1 root=$2
fail=0
if ! diff <("$colony" schema scene) "$root/schemas/scene.schema.json" >/dev/null; then
  echo "schemas/scene.schema.json is stale: regenerate with 'colony schema scene > schemas/scene.schema.json'"; fail=1
fi
if [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$root/schemas/scene.schema.json" || { echo "schema is not valid JSON"; fail=1; }
fi
# the sweep schema names exactly the keys the sweep decoder accepts
if [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 - "$root" <<'PY' || fail=1
import json, re, sys
root = sys.argv[1]
schema = json.load(open(root + "/schemas/sweep.schema.json"))
src = open(root + "/src/input/sweep.c").read()
top = re.search(r'top_keys\[\] = \{([^}]*)\}', src).group(1)
case = re.search(r'case_keys\[\] = \{([^}]*)\}', src).group(1)
names = lambda s: sorted(re.findall(r'"([a-z_]+)"', s))
ck = sorted(re.findall(r'"(every_[a-z]+)"', src))
ok = names(top) == sorted(schema["properties"]) and names(case) == sorted(schema["properties"]["cases"]["items"]["properties"]) \
     and sorted(set(ck)) == sorted(schema["properties"]["checkpoint"]["properties"])
if not ok:
    sys.exit("schemas/sweep.schema.json and src/input/sweep.c disagree on the sweep's keys")
PY
fi
# the canonical JSON of every shipped scene decodes to the same scene (job keys are stable)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in "$root"/jobs/scenes/*.yaml "$root"/tests/sweeps/*.yaml; do
  case $s in */sweeps/*) continue ;; esac
  "$colony" scene "$s" >"$tmp/a.json" || { echo "colony scene $s failed"; fail=1; continue; }
  "$colony" scene "$tmp/a.json" >"$tmp/b.json" || { echo "canonical JSON of $s does not decode"; fail=1; continue; }
  cmp -s "$tmp/a.json" "$tmp/b.json" || { echo "canonical JSON of $s is not stable under a round trip"; fail=1; }
done
for s in "$root"/jobs/scenes/*.yaml; do
  "$colony" simulate "$s" --set stop.steps=1 --no-output --quiet >/dev/null || { echo "shipped scene $s does not run"; fail=1; }
done
exit $fail
