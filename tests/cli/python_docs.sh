#!/usr/bin/env bash
# Every ```python snippet of docs/python.md and the README runs, with /usr/bin/python3, from
# the folder of a real small sweep (the demo scene, two seeds, aggregated),
# and prints what it says it prints.
# usage: python_docs.sh COLONY ROOT
set -u
colony=$(realpath "$1") root=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
cat >"$tmp/demo.yaml" <<YAML
sweep: demo
scene: $root/jobs/scenes/demo.yaml
axes:
  effects.division.length: [6 um]
  seed: {from: 1, to: 2}
YAML
cd "$tmp" || exit 1
"$colony" submit demo.yaml --db colony.db >/dev/null || { echo "submit failed"; exit 1; }
"$colony" run -j 2 --db colony.db --quiet || { echo "run failed"; exit 1; }
"$colony" aggregate demo --db colony.db >/dev/null || { echo "aggregate failed"; exit 1; }

# the snippets, one file each; the README's figure snippet last
$py - "$root/docs/python.md" "$tmp" "$root/README.md" <<'PY'
import re, sys
blocks = re.findall(r"```python\n(.*?)```", open(sys.argv[1]).read(), re.S)
readme = re.findall(r"```python\n(.*?)```", open(sys.argv[3]).read(), re.S)
assert len(readme) == 1, "the README has one Python snippet"
for k, b in enumerate(blocks + readme):
    open("%s/snippet-%d.py" % (sys.argv[2], k), "w").write(b)
print(len(blocks))
PY
n=$(ls "$tmp"/snippet-*.py | wc -l)
check '[ "$n" -ge 6 ]' "docs/python.md and the README have their snippets ($n)"
for k in $(seq 0 $((n - 1))); do
  $py -W ignore "snippet-$k.py" >"out-$k" 2>&1 || { echo "FAILED: snippet $k of docs/python.md:"; cat "snippet-$k.py"; cat "out-$k"; fail=1; }
done
check 'grep -q "^[0-9]* frames, t = .* h, [0-9]* cells, mean length" out-0 && grep -qE "^digest [0-9a-f]{64}$" out-0' "h5py snippet: $(cat out-0)"
check 'grep -q "^004 coverage 1.00" out-1 && [ $(grep -c "^theta " out-1) -eq 20 ] && grep -q "^k_g " out-1' "analysis snippet: $(tail -3 out-1)"
check 'grep -q "k_g" out-2 && grep -q "done *2" out-2' "pandas snippet: $(cat out-2)"
check '[ -s S-profile.png ] && grep -q "6 um *20" out-3' "ensemble profile: $(cat out-3)"
check 'grep -q "theta" out-4 && grep -q "seeds" out-4 && [ $(grep -cE "^6 um +[0-9]+ " out-4) -ge 1 ]' "slice_stats profile: $(cat out-4)"
rm -f S-profile.png
$py -W ignore "snippet-$((n - 1)).py" >/dev/null 2>&1 || fail=1
check '[ -s S-profile.png ]' "the README's figure snippet draws S-profile.png"
exit $fail
