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
for s in "$root"/jobs/scenes/*.yaml; do
  "$colony" simulate "$s" --set stop.steps=1 --no-output --quiet >/dev/null || { echo "shipped scene $s does not run"; fail=1; }
done
exit $fail
