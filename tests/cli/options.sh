#!/usr/bin/env bash
# Every command's options come from one table (src/cli/options.c): each
# option its --help lists is one the command accepts, and the messages for a
# bad value, a missing value and an unknown option name the command. Nothing
# here runs a command's work: each line ends in an unknown option, refused
# before anything is done.
set -u
colony=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
. "$(dirname "$0")/lib.sh"
cd "$tmp"
cmds=(simulate submit run collect status query aggregate inspect theory scene schema export render growth calibrate
      "slurm submit" "slurm status" "slurm cancel" "slurm task")
for c in "${cmds[@]}"; do
  "$colony" $c --help > help.txt 2>&1
  rc=$?
  check '[ $rc -eq 0 ] && grep -q "^usage: colony $c" help.txt && grep -q "^  -h, --help" help.txt' "$c --help: $(head -3 help.txt)"
  sed -n '/^options:/,/^$/p' help.txt | grep -oE -- '^ +(-[a-z], )?--[a-z][a-z-]*( \[?[^ ]+)?' > opts.txt
  check '[ -s opts.txt ]' "$c --help lists its options"
  while read -r line <&3; do
    o=$(grep -oE -- '--[a-z][a-z-]*' <<<"$line" | head -1)
    [ "$o" = --help ] && continue
    if [ "$(wc -w <<<"$line")" -gt 1 ] && ! grep -q -- "-., " <<<"$line" || [ "$(wc -w <<<"$line")" -gt 2 ]; then
      arg="$o=1"; else arg="$o"; fi
    "$colony" $c "$arg" --zz-not-an-option < /dev/null > out.txt 2>&1
    rc=$?
    check '[ $rc -eq 2 ] && ! grep -q "unknown option .$o" out.txt' "$c: $arg, listed by --help, is accepted (rc $rc): $(head -1 out.txt)"
  done 3< opts.txt
  "$colony" $c --zz-not-an-option > out.txt 2>&1
  rc=$?
  check '[ $rc -eq 2 ] && grep -qx "colony $c: unknown option .--zz-not-an-option. (see colony $c --help)" out.txt' "$c: unknown option: $(cat out.txt)"
done
refused() { # expected message, arguments...
  local want=$1; shift
  "$colony" "$@" > out.txt 2>&1
  local rc=$?
  check '[ $rc -eq 2 ] && grep -qF -- "$want" out.txt' "colony $*: expected '$want' (exit 2), got rc $rc: $(cat out.txt)"
}
refused "colony run: --jobs expects an integer from 1 to 256, got 'x'" run --jobs x
refused "colony run: -j expects an integer from 1 to 256, got '0'" run -j0
refused "colony slurm submit: --chunk expects a positive integer, got '2.5'" slurm submit --chunk=2.5
refused "colony status: --sweep needs a value: --sweep NAME" status --sweep
refused "colony query: --format expects table, csv or json, got 'xml'" query --format xml 'SELECT 1'
refused "colony growth: --rate got '3': missing unit" growth --rate 3
refused "colony run: unknown option '--jbos': did you mean --jobs? (see colony run --help)" run --jbos 2
refused "colony run: --quiet takes no value, got '--quiet=yes'" run --quiet=yes
refused "colony aggregate: missing SWEEP (see colony aggregate --help)" aggregate
refused "colony aggregate: unexpected argument 'b' (see colony aggregate --help)" aggregate a b
refused "colony: unknown command 'smiulate': did you mean 'simulate'? (see colony --help)" smiulate
refused "colony slurm: unknown command 'sbumit': did you mean 'submit'?" slurm sbumit
check '[ ! -e colony.db ] && [ -z "$(ls)" -o "$(ls | grep -v -e out.txt -e help.txt -e opts.txt)" = "" ]' "nothing was written: $(ls)"
exit $fail
