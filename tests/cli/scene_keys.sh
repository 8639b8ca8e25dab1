#!/usr/bin/env bash
# docs/scenes.md documents every scene key the decoder accepts, in exactly
# the table tools/scene-keys generates from the schema (so from the keys'
# own tables: input/scene_schema.c and each effect's file).
set -u
colony=$1 root=$2
fail=0
for k in $("$colony" schema scene | /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)
def walk(n, p):
    for k, v in n.get("properties", {}).items():
        print(p + k)
        for a in v.get("anyOf", []):
            if a.get("type") == "object": walk(a, p + k + ".")
        it = v.get("items")
        if isinstance(it, dict) and it.get("type") == "object": walk(it, p + k + "[].")
walk(s["allOf"][0], "")'); do
  grep -qF "| \`$k\` |" "$root/docs/scenes.md" || { echo "docs/scenes.md does not document scene key $k"; fail=1; }
done
if ! "$root/tools/scene-keys" --colony "$colony" | /usr/bin/python3 -c '
import sys
sys.exit(0 if sys.stdin.read() in open(sys.argv[1]).read() else 1)' "$root/docs/scenes.md"; then
  echo "docs/scenes.md: the table of scene keys is stale:" \
       "regenerate with 'tools/scene-keys --colony $colony --write'"
  fail=1
fi
exit $fail
