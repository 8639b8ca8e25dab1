#!/usr/bin/env bash
# A bad scene is refused with file:line:column and the expected message,
# a non-zero exit, and nothing written.
# usage: bad_scene.sh COLONY SCENE.yaml
set -u
colony=$1 scene=$2
expect=$(sed -n '1s/^# expect: //p' "$scene")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$colony" simulate "$scene" --out "$tmp/out" --quiet >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
fail=0
if [ "$rc" -ne 1 ]; then echo "exit code $rc, expected 1"; fail=1; fi
loc=${expect%%: *}
msg=${expect#*: }
if ! grep -qF -- "$scene:$loc: $msg" "$tmp/stderr"; then
  echo "expected on stderr: $scene:$loc: $msg"; echo "got:"; cat "$tmp/stderr"; fail=1
fi
if [ -e "$tmp/out" ]; then echo "output directory was created"; fail=1; fi
if [ -s "$tmp/stdout" ]; then echo "unexpected stdout:"; cat "$tmp/stdout"; fail=1; fi
exit $fail
