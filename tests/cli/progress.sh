#!/usr/bin/env bash
# Sweep progress: colony run on a terminal (a pseudo-terminal from script)
# shows one line for the sweep and the workers are quiet; piped, it shows no
# progress line; colony status --watch prints the line and ends when the
# sweep is done.
# usage: progress.sh COLONY ROOT
set -u
colony=$(realpath "$1") root=$(realpath "$2")
. "$(dirname "$0")/lib.sh"
cat >"$tmp/tiny.yaml" <<YAML
sweep: tiny
scene: $root/jobs/scenes/demo.yaml
set: {stop.coverage: 0.3}
axes:
  seed: {from: 1, to: 3}
YAML
cd "$tmp" || exit 1
mkdir b # a database of its own folder: runs/ is one database's
"$colony" submit tiny.yaml --db a.db >/dev/null && "$colony" submit tiny.yaml --db b/b.db >/dev/null || { echo "submit failed"; exit 1; }
script -qec "$colony run -j 2 --db a.db" /dev/null >tty.out 2>&1 || fail=1
tr '\r' '\n' <tty.out | sed 's/\x1b\[K//g' >tty.lines
check 'grep -qE "^colony run: 3/3 done, 0 running, 0 left, 0 failed \| [0-9.e+]+ cell-steps/s \| ETA finished" tty.lines' "final progress line on a terminal: $(tail -2 tty.lines)"
check 'grep -qE "^colony run: [0-2]/3 done, [1-2] running, [0-2] left, 0 failed" tty.lines' "progress lines while it runs, with jobs running: $(head -3 tty.lines)"
check '! grep -q "colony run: job \|colony run: worker" tty.lines' "workers quiet on a terminal"
"$colony" run -j 2 --db b/b.db >pipe.out 2>&1 || fail=1
check '! grep -q "cell-steps/s |" pipe.out && grep -q "colony run: job .* done" pipe.out' "piped: one line per job, no progress line: $(head -2 pipe.out)"
timeout 20 "$colony" status --db a.db --watch 1 >watch.out 2>&1
check '[ $? -eq 0 ] && grep -q "^3/3 done, 0 running, 0 left, 0 failed | .* | ETA finished$" watch.out' "status --watch ends at a finished sweep: $(tail -1 watch.out)"
"$colony" status --db a.db --watch x 2>/dev/null >/dev/null; check '[ $? -eq 2 ]' "status --watch x: a bad argument"
# a redraw reads the whole database: not hundreds of times a second
timeout 5 "$colony" status --db a.db --watch 1e-9 >/dev/null 2>watch.err; rc=$?
check '[ $rc -eq 2 ] && grep -q "from 0.1 to 86400" watch.err' "status --watch 1e-9 is refused: $(cat watch.err)"
exit $fail
