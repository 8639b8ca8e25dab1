#!/usr/bin/env bash
# docs/benchmarks.md and README.md's block between <!-- bench:begin --> and
# <!-- bench:end --> are what `tools/bench --summary` writes from
# docs/benchmarks.tsv; and, on copies of those files, that the check fails when
# the block or the page is edited by hand, when a row is added without
# regenerating, or when the markers are gone, and that --summary then makes
# it pass again, changing nothing outside the block. Nothing here is timed.
# usage: bench_summary.sh COLONY ROOT
set -u
root=$(cd "$2" && pwd)
. "$(dirname "$0")/lib.sh"

"$root/tools/bench" --summary --check > "$tmp/check.txt" 2>&1
rc=$?
check '[ $rc -eq 0 ]' "docs/benchmarks.md or README.md's bench block differs from docs/benchmarks.tsv (run tools/bench --summary): $(head -40 "$tmp/check.txt")"

# copy TREE: the files the summary reads and writes, in a scratch tree
copy() {
  rm -rf "$tmp/$1"; mkdir -p "$tmp/$1/tools" "$tmp/$1/docs"
  cp "$root/tools/bench" "$root/tools/bench_store.py" "$tmp/$1/tools/"
  cp "$root/docs/benchmarks.tsv" "$root/docs/benchmarks.md" "$tmp/$1/docs/"
  cp "$root/README.md" "$tmp/$1/"
}
outside() { sed '/<!-- bench:begin -->/,/<!-- bench:end -->/d' "$1"; }

copy t
"$tmp/t/tools/bench" --summary --check > /dev/null 2>&1
rc=$?
check '[ $rc -eq 0 ]' "a copy of the files passes the check"

# a figure of the README block edited by hand
copy t
/usr/bin/python3 - "$tmp/t/README.md" <<'PY'
import re, sys
p = sys.argv[1]
s = open(p, encoding="utf-8").read()
i, j = s.index("<!-- bench:begin -->"), s.index("<!-- bench:end -->")
block = s[i:j]
rows = [l for l in block.splitlines() if l.startswith("| ") and not l.startswith("| what")]
if rows:  # a figure typed over
    cells = rows[0].split(" | ")
    cells[1] = "1.00 s (by hand)"
    old, edited = rows[0], " | ".join(cells)
else:     # nothing recorded yet: the line under the table
    old = [l for l in block.splitlines() if l and not l.startswith(("<", "|"))][0]
    edited = old + " (by hand)"
open(p, "w", encoding="utf-8").write(s[:i] + block.replace(old, edited, 1) + s[j:])
PY
"$tmp/t/tools/bench" --summary --check > "$tmp/out.txt" 2>&1
rc=$?
check '[ $rc -ne 0 ] && grep -q "by hand" "$tmp/out.txt" && grep -q "README.md differs" "$tmp/out.txt"' \
  "a hand-edited README block fails the check with a diff (rc $rc): $(head -20 "$tmp/out.txt")"
"$tmp/t/tools/bench" --summary 2>/dev/null
"$tmp/t/tools/bench" --summary --check > /dev/null 2>&1
rc=$?
check '[ $rc -eq 0 ] && ! grep -q "by hand" "$tmp/t/README.md"' "--summary rewrites the hand-edited block"
check 'diff <(outside "$root/README.md") <(outside "$tmp/t/README.md") > /dev/null' "--summary changes nothing outside the block"

# a line of the page edited by hand
copy t
echo "| extra | a figure typed in by hand |" >> "$tmp/t/docs/benchmarks.md"
"$tmp/t/tools/bench" --summary --check > "$tmp/out.txt" 2>&1
rc=$?
check '[ $rc -ne 0 ] && grep -q "docs/benchmarks.md differs" "$tmp/out.txt"' "a hand-edited page fails the check: $(head -5 "$tmp/out.txt")"

# a new row: the check fails until the summary is written; the newest row of a claim is its figure
copy t
/usr/bin/python3 "$tmp/t/tools/bench_store.py" record --root "$tmp/t" --claim sphere --what "the paper's sphere, test row" \
  --figure 123.45 --unit s --commit 0123456789 --date "2999-01-01 00:00" --command "colony simulate jobs/scenes/sphere.yaml" 2>/dev/null
/usr/bin/python3 "$tmp/t/tools/bench_store.py" record --root "$tmp/t" --claim sphere --what "the paper's sphere, an older row" \
  --figure 999.99 --unit s --commit 0123456789 --date "2000-01-01 00:00" --command "colony simulate jobs/scenes/sphere.yaml" 2>/dev/null
"$tmp/t/tools/bench" --summary --check > /dev/null 2>&1
rc=$?
check '[ $rc -ne 0 ]' "a row added without tools/bench --summary fails the check"
"$tmp/t/tools/bench" --summary 2>/dev/null
"$tmp/t/tools/bench" --summary --check > /dev/null 2>&1
rc=$?
check '[ $rc -eq 0 ]' "after tools/bench --summary the check passes"
check 'sed -n "/<!-- bench:begin -->/,/<!-- bench:end -->/p" "$tmp/t/README.md" | grep -q "123.45 s"' "the README block shows the newest row of a claim"
check '! grep -q "999.99" "$tmp/t/README.md" "$tmp/t/docs/benchmarks.md"' "an older row of a claim is not shown"
check '[ "$(grep -c "^| sphere |" "$tmp/t/docs/benchmarks.md")" -eq 1 ]' "the page shows one figure per claim"
n=$(sed -n '/<!-- bench:begin -->/,/<!-- bench:end -->/p' "$tmp/t/README.md" | grep -c '^| ' )
check '[ "$n" -le 6 ]' "the README block has at most five rows (and its header): $n"
check 'diff <(outside "$root/README.md") <(outside "$tmp/t/README.md") > /dev/null' "--summary changes nothing outside the block"

# no markers: the check and the summary refuse
copy t
sed -i '/<!-- bench:end -->/d' "$tmp/t/README.md"
"$tmp/t/tools/bench" --summary --check > "$tmp/out.txt" 2>&1
rc=$?
check '[ $rc -ne 0 ] && grep -q "bench:end" "$tmp/out.txt"' "a README without the end marker fails: $(cat "$tmp/out.txt")"
cp "$tmp/t/README.md" "$tmp/readme.before"
"$tmp/t/tools/bench" --summary > /dev/null 2>&1
rc=$?
check '[ $rc -ne 0 ] && cmp -s "$tmp/readme.before" "$tmp/t/README.md"' "--summary refuses, and leaves README.md alone, without the markers"

exit $fail
