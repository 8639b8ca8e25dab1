# lib.sh: what the CLI test scripts share. Source it after reading the
# script's arguments: a scratch directory removed on exit (with any
# background jobs), and check EXPR MESSAGE, which records a failure and
# goes on; the script ends with `exit $fail`.
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAILED: $2"; fail=1; fi; }
