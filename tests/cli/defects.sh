#!/usr/bin/env bash
# The defects observable: a small sphere grown past coverage 1 with defects
# on writes defects and defects_local at every analysed frame with the
# documented columns and checks, the charges of every fully defined mesh sum
# to +2, the slices carry the defect densities into the database's slice rows
# and ensembles, colony inspect --defects prints them, the analysis does not
# depend on the number of threads, and scenes without defects keep their
# canonical JSON and digests.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
scenes=$root/jobs/scenes

# defects on, a low cover threshold so that the covered sphere's mesh is fully defined
an='analysis={coverages: [0.4, 1.0, 1.1], observables: [order, density, defects], defects: {cover: 0.15}}'
for t in 1 2; do
  "$colony" simulate "$scenes/demo.yaml" --set "$an" --set stop.coverage=1.1 --threads $t \
    --out "$tmp/t$t" --quiet >"$tmp/sum$t" || { echo "FAILED: simulate with defects, $t threads"; exit 1; }
done
d1=$(grep -o 'digest=[0-9a-f]*' "$tmp/sum1") d2=$(grep -o 'digest=[0-9a-f]*' "$tmp/sum2")
check '[ -n "$d1" ] && [ "$d1" = "$d2" ]' "same digest with 1 and 2 threads: $d1 $d2"
f=$tmp/t1/result.h5

$py - "$f" "$tmp/t2/result.h5" <<'PY' || fail=1
import sys, h5py, numpy as np
cols = "x,y,z,q,S,psi,px,py,pz,spiral,kind,members"
checks = ["noff", "max_dev", "total", "boundary", "nannihilated", "complete", "ok",
          "r_c", "h", "cover_min", "d_merge", "r_ring", "nodes", "defined", "ncharged"]
with h5py.File(sys.argv[1]) as a, h5py.File(sys.argv[2]) as b:
    assert "defects" in a["/analysis"].attrs["observables"].decode().split(","), "observables attr"
    assert a["/analysis"].attrs["defect_check_failed"] == 0, "no frame failed its check"
    frames = sorted(a["/analysis/frames"])
    assert len(frames) == 3, frames
    complete = 0
    for k in frames:
        g = a["/analysis/frames"][k]
        for t in ("defects", "defects_local"):
            assert t in g, (k, t)
            assert g[t].attrs["columns"].decode() == cols, (k, t, g[t].attrs["columns"])
            for c in checks:
                assert c in g[t].attrs, (k, t, c)
            assert "warning" not in g[t].attrs, (k, t)
            assert g[t].attrs["cover_min"] == 0.15, "analysis.defects.cover reaches the analysis"
            # the analysis is the same bit for bit with 2 threads
            for c in cols.split(","):
                assert np.array_equal(g[t][c][()], b["/analysis/frames"][k][t][c][()], equal_nan=True), (k, t, c)
        d, l, s = g["defects"], g["defects_local"], g["slices"]
        assert d.attrs["ok"] == 1, (k, dict(d.attrs))
        assert abs(d.attrs["total"] - l["q"][()].sum()) < 1e-9, k
        if d.attrs["complete"] == 1:
            complete += 1
            assert d.attrs["defined"] == d.attrs["nodes"], k
            assert abs(d.attrs["total"] - 2) < 1e-6, (k, d.attrs["total"])
            assert l["q"][()].sum() == 2 and d["q"][()].sum() == 2, (k, l["q"][()], d["q"][()])
        # every +1/2 has its comet direction, a unit vector; nothing else has one
        half = d["q"][()] == 0.5
        assert np.all(np.isfinite(d["psi"][()][half])) and np.all(np.isnan(d["psi"][()][~half])), k
        p = np.stack([d["px"][()], d["py"][()], d["pz"][()]])[:, half]
        assert np.allclose((p * p).sum(0), 1), k
        # the slices' densities count the local defects
        names = s.attrs["columns"].decode().split(",")
        for c in ("defects_plus", "defects_minus", "defects_charge"):
            assert c in names and s[c].attrs["unit"].decode() == "1/um^2", (k, c)
        area, q = s["area"][()], l["q"][()]
        assert abs((s["defects_charge"][()] * area).sum() - q.sum()) < 1e-9, k
        assert round((s["defects_plus"][()] * area).sum()) == (q == 0.5).sum(), k
        assert round((s["defects_minus"][()] * area).sum()) == (q == -0.5).sum(), k
    assert complete >= 1, "no frame with a fully defined mesh"
PY

# colony inspect --defects: every frame's checks and defects, in each format
"$colony" inspect "$f" --defects >"$tmp/dl" || fail=1
check '[ $(grep -cE "^frame [0-2]: [0-9]+ defects .*total charge .*, ok, max deviation" "$tmp/dl") -eq 3 ]' "inspect --defects lists three frames: $(cat "$tmp/dl")"
check 'grep -q "492 of 492 nodes defined (complete)" "$tmp/dl"' "a complete frame shown"
check 'grep -qE "^ +-?[0-9.]+ +-?[0-9.]+ +-?[0-9.]+ +\+0\.5 +[0-9.]+ +-?[0-9.]+" "$tmp/dl"' "a +1/2 row with its psi"
"$colony" inspect "$f" --defects --index 2 --format csv >"$tmp/dc" || fail=1
check '[ "$(head -1 "$tmp/dc")" = "frame,x,y,z,q,S,psi,kind" ] && grep -q "^# frame 2: local=.* total=2 ok=1 " "$tmp/dc"' "csv: $(head -2 "$tmp/dc")"
"$colony" inspect "$f" --defects --frame 1.0 --format json | $py -c '
import json, sys
d = json.load(sys.stdin)["frames"]
assert len(d) == 1 and d[0]["index"] == 1 and d[0]["ok"] == 1 and d[0]["warning"] is None, d
assert sum(x["q"] for x in d[0]["defects"]) == d[0]["total"] or d[0]["complete"] != 1, d' \
  || { echo "FAILED: inspect --defects json"; fail=1; }
"$colony" simulate "$scenes/demo.yaml" --set stop.coverage=0.3 --set 'analysis.coverages=[0.2]' --out "$tmp/n" --quiet >/dev/null || fail=1
"$colony" inspect "$tmp/n/result.h5" --defects 2>"$tmp/err" && fail=1
check 'grep -q "has no defects" "$tmp/err"' "inspect --defects without the observable: $(cat "$tmp/err")"
$py -c 'import h5py,sys; g=h5py.File(sys.argv[1])["/analysis/frames/000"]; assert "defects" not in g and "defects_plus" not in g["slices"] and "defect_check_failed" not in g.file["/analysis"].attrs' "$tmp/n/result.h5" \
  || { echo "FAILED: no defect tables or columns without the observable"; fail=1; }

# a sweep of one job: the densities are slice rows in the database, and ensembles
cat >"$tmp/sw.yaml" <<EOF
sweep: d
scene: $scenes/demo.yaml
set:
  analysis: {coverages: [0.6], observables: [order, defects]}
  stop.coverage: 0.6
EOF
db=$tmp/jobs.db
"$colony" submit "$tmp/sw.yaml" --db "$db" >"$tmp/out" || fail=1
check 'grep -q "added 1," "$tmp/out"' "one job: $(cat "$tmp/out")"
"$colony" run --db "$db" --sweep d -j 1 --quiet || fail=1
q() { "$colony" query --db "$db" --format csv "$1" | tail -n +2; }
for c in defects_plus defects_minus defects_charge; do
  check '[ "$(q "SELECT count(*) FROM slice_stats WHERE observable = '"'"$c"'"'")" = 20 ]' "$c in slice_stats"
done
"$colony" aggregate d --db "$db" >/dev/null || fail=1
check '[ "$(q "SELECT count(*) FROM ensembles WHERE sweep = '"'"'d'"'"' AND observable = '"'"'defects_charge'"'"'")" -gt 0 ]' "defects_charge in ensembles"

# scenes without defects keep their canonical JSON and digests
check '[ "$("$colony" scene "$scenes/demo.yaml" | sha256sum | cut -c1-16)" = 5e655e35e4e5eca5 ]' "demo's canonical JSON unchanged"
check '[ "$("$colony" scene "$scenes/convergence.yaml" | sha256sum | cut -c1-16)" = be4ec6937c977ceb ]' "convergence's canonical JSON unchanged"
for s in demo:c49f15fedab58d57 convergence:a51900bcc2fb1f5f; do
  "$colony" simulate "$scenes/${s%%:*}.yaml" --no-output --quiet >"$tmp/ds" || fail=1
  check 'grep -q "digest=${s#*:}" "$tmp/ds"' "${s%%:*} keeps its digest: $(grep -o "digest=[0-9a-f]*" "$tmp/ds")"
done
exit $fail
