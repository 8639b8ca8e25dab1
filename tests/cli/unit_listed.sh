#!/usr/bin/env bash
# Every tests/unit/test_*.c is one the build knows (tests/meson.build finds
# them when the build is configured; a file added later needs a reconfigure).
# usage: unit_listed.sh UNIT_DIR "KNOWN NAMES..."
set -u
dir=$1 known=" $2 " bad=0
for f in "$dir"/test_*.c; do
  n=$(basename "$f" .c)
  case $known in
    *" $n "*) ;;
    *) echo "tests/unit/$n.c is not built by this build directory: run meson setup --reconfigure on it" >&2; bad=1 ;;
  esac
done
for n in $2; do
  [ -f "$dir/$n.c" ] || { echo "the build runs $n, which tests/unit no longer has: run meson setup --reconfigure" >&2; bad=1; }
done
[ $bad -eq 0 ] && echo "ok: $(echo $2 | wc -w) unit tests, all built"
exit $bad
