#!/usr/bin/env bash
# The defects observable: a small sphere grown past coverage 1 with defects
# on writes defects and defects_local at every analysed frame with the
# documented columns and checks, the charges of every fully defined mesh sum
# to +2, the slices carry the defect densities into the database's slice rows
# and ensembles, colony inspect --defects prints them, the analysis does not
# depend on the number of threads, and scenes without defects keep their
# canonical JSON and digests; colony render marks the defects (their glyphs'
# colours at their positions, none with --no-defects), and colony export
# writes them as a second point set that ParaView's default reader and
# MDAnalysis read with every frame's defect count.
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
scenes=$root/jobs/scenes

# defects on, a low cover threshold so that the covered sphere's mesh is fully defined
an='analysis={coverages: [0.4, 1.0, 1.1], observables: [order, density, defects], defects: {cover: 0.15}}'
for t in 1 2; do
  "$colony" simulate "$scenes/demo.yaml" --set "$an" --set stop.coverage=1.1 --set output.analysis_frames=true --threads $t \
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

# colony render and export: the view that sees the most defects of the last frame (analysed at
# coverage 1.1), and the reference: the particle frames whose step is an analysed frame's, with
# that frame's defect count
$py - "$f" "$tmp/eref" >"$tmp/view" <<'PY' || fail=1
import sys, h5py, numpy as np
with h5py.File(sys.argv[1]) as h:
    d = h["/analysis/frames/002/defects"]; x = np.stack([d[c][()] for c in "xyz"], 1)
    steps = list(h["/particles/cells/position/step"][()]); fr = h["/analysis/frames"]; a = {}
    for k in sorted(fr):
        a.setdefault(int(fr[k]["slices"].attrs["step"]), len(fr[k]["defects"]["q"]))
views = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0), "+z": (0, 0, 1), "-z": (0, 0, -1)}
print(max(views, key=lambda v: (x @ np.array(views[v]) > 0).sum()))
with open(sys.argv[2], "w") as o:
    for k, s in enumerate(steps):
        if int(s) in a: print(k, a[int(s)], file=o)
PY
view=$(cat "$tmp/view") nd=$(wc -l <"$tmp/eref")
"$colony" render "$f" --view "$view" --size 400 --out "$tmp/g.png" >"$tmp/rg" || fail=1
"$colony" render "$f" --view "$view" --size 400 --out "$tmp/n.png" --no-defects >"$tmp/rn" || fail=1
"$colony" render "$f" --frame 0 --size 200 --out "$tmp/f0.png" >"$tmp/r0" || fail=1
check 'grep -q "^defects: [0-9]* marked" "$tmp/rg" && ! grep -q "^defects" "$tmp/rn"' "render says how many defects it marked: $(cat "$tmp/rg" "$tmp/rn")"
check 'grep -q "^defects: none marked: frame 0.s state was not analysed" "$tmp/r0"' "a frame not analysed: $(cat "$tmp/r0")"
mkdir -p "$tmp/e"
"$colony" export "$f" --out "$tmp/e/cells.pvd" >"$tmp/eo" || fail=1
check '[ "$nd" -ge 3 ] && grep -q "defects of $nd analysed frames: .*e/cells-defects.pvd$" "$tmp/eo" && [ "$(grep -c "<DataSet " "$tmp/e/cells-defects.pvd")" -eq "$nd" ] && [ "$(ls "$tmp/e/cells-defects" | wc -l)" -eq "$nd" ]' "export: cells-defects.pvd over $nd frames: $(cat "$tmp/eo")"
"$colony" export "$f" --format xyz --out "$tmp/e/c-%04d.xyz" >"$tmp/xo" || fail=1
check 'grep -q "defects of [0-9]* analysed frames: .*c-defects-%04d.xyz$" "$tmp/xo"' "xyz: $(cat "$tmp/xo")"
"$colony" export "$f" --format lammps --frames -1 --out "$tmp/e/l.lammpstrj" >"$tmp/lo" || fail=1
check 'grep -q "^defects: not written: --format vtk and xyz export them" "$tmp/lo" && ! ls "$tmp/e" | grep -q "^l-defects"' "lammps says it carries no defects: $(cat "$tmp/lo")"
$py -W ignore - "$f" "$view" "$tmp/g.png" "$tmp/n.png" "$(grep -o '[0-9]* marked' "$tmp/rg")" "$tmp/e" "$tmp/eref" <<'PY' || fail=1
# the renderer's projection (view +x: right = y-hat, up = z-hat; along z: right = x-hat, up = +-y-hat),
# R = 9 um, d0 = 1 um, 400 pixels: every defect in front of the sphere's limb has its glyph's
# colour at its centre, and the picture without defects has no glyph colour anywhere
import sys, os, h5py, numpy as np, matplotlib.image as mi, MDAnalysis as mda
f, view, g, n, said, e, eref = sys.argv[1:8]
with h5py.File(f) as h:
    d = h["/analysis/frames/002/defects"]; x = np.stack([d[c][()] for c in "xyz"], 1); q = d["q"][()]
dv = np.zeros(3); dv["xyz".index(view[1])] = 1 if view[0] == "+" else -1
up = np.array([0, 0, 1.0]) if abs(dv[2]) < 0.5 else np.array([0, np.sign(dv[2]), 0])
right = np.cross(up, dv)
H, R = 400, 9.0
scale = (H - 0.12 * H) / (2 * (R + 1)); ox, oy = H / 2, H / 2 + 0.02 * H
colour = {0.5: (0.95, 0.10, 0.85), -0.5: (0.0, 0.85, 0.95), 1.0: (1.0, 0.6, 0.0)}
ig, im = mi.imread(g)[..., :3], mi.imread(n)[..., :3]
depth = x @ dv
assert said == "%d marked" % (depth > 0).sum(), (said, depth)
seen = 0
for i in np.flatnonzero(depth > 0.3 * R):
    c = np.array(colour.get(q[i], colour[1.0] if q[i] > 0 else colour[-0.5]))
    px, py = int(ox + scale * (x[i] @ right)), int(oy - scale * (x[i] @ up))
    assert np.abs(ig[py, px] - c).max() < 0.02, ("glyph colour", i, q[i], ig[py, px])
    assert np.abs(im[py, px] - c).max() > 0.1, ("no glyph", i, q[i], im[py, px])
    seen += 1
assert seen >= 1, depth
glyph = lambda a: sum((np.abs(a - np.array(c)).max(axis=2) < 0.02).sum() for c in colour.values())
assert glyph(ig) > 50 and glyph(im) == 0, (glyph(ig), glyph(im))
# MDAnalysis (its default guess) reads each frame's xyz defects file with the table's count
for k, m in (map(int, l.split()) for l in open(eref)):
    path = "%s/c-defects-%04d.xyz" % (e, k)
    assert os.path.exists(path) == (m > 0), (path, m)
    if m:
        u = mda.Universe(path)
        assert u.atoms.n_atoms == m and len(u.trajectory) == 1, (path, u.atoms.n_atoms, m)
PY
cat >"$tmp/dpv.py" <<'PY'
import sys
from paraview.simple import OpenDataFile
from paraview import servermanager
from vtkmodules.numpy_interface import dataset_adapter as dsa
reader = OpenDataFile(sys.argv[1])
print("reader", reader.GetXMLName())
times = list(reader.TimestepValues)
for t in times:
    reader.UpdatePipeline(t)
    d = dsa.WrapDataObject(servermanager.Fetch(reader))
    n = reader.GetDataInformation().GetNumberOfPoints()
    names = " ".join(sorted(d.PointData.keys())) if n else "-"
    print("%d %d %s" % (int(d.FieldData["FRAME"][0]), n, names))
print("frames %d" % len(times))
PY
for attempt in 1 2 3; do  # pvbatch may abort on exit, now and then before it under load: try again
  (cd "$tmp" && timeout 300 xvfb-run -a pvbatch "$tmp/dpv.py" e/cells-defects.pvd >"$tmp/dpv.log" 2>&1)
  grep -q "^frames " "$tmp/dpv.log" && break
done
grep -E '^[0-9]+ [0-9]+ ' "$tmp/dpv.log" | cut -d' ' -f1,2 >"$tmp/dpv.n"
check 'grep -q "^reader PVDReader$" "$tmp/dpv.log" && [ "$(wc -l <"$tmp/dpv.n")" -ge 2 ] && [ -z "$(grep -vxFf "$tmp/eref" "$tmp/dpv.n")" ]' "ParaView's default reader gets every analysed frame's defect count (frame, points; reference $(tr '\n' ' ' <"$tmp/eref")): $(grep -v '^ ' "$tmp/dpv.log" | tail -6)"
check 'grep -qE "^[0-9]+ [1-9][0-9]* S charge kind members orientation$" "$tmp/dpv.log"' "the defects' point arrays: $(grep -E '^[0-9]+ [1-9]' "$tmp/dpv.log" | head -1)"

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
check '[ "$(q "SELECT defect_check_failed FROM summaries")" = 0 ]' "the summary counts the frames whose defects failed their check: none"
"$colony" aggregate d --db "$db" >/dev/null || fail=1
check '[ "$(q "SELECT count(*) FROM ensembles WHERE sweep = '"'"'d'"'"' AND observable = '"'"'defects_charge'"'"'")" -gt 0 ]' "defects_charge in ensembles"

# a scene without defects: the summary's count is NULL, not 0 (nothing was checked)
cat >"$tmp/sw2.yaml" <<EOF
sweep: n
scene: $scenes/demo.yaml
set: {analysis: {coverages: [0.3]}, stop.coverage: 0.3}
EOF
"$colony" submit "$tmp/sw2.yaml" --db "$db" >/dev/null && "$colony" run --db "$db" --sweep n -j 1 --quiet || fail=1
check '[ "$(q "SELECT count(*) FROM summaries s JOIN jobs j ON j.id = s.job WHERE j.sweep = '"'"'n'"'"' AND s.defect_check_failed IS NULL")" = 1 ]' "no defects analysed: the count is NULL"

# scenes without defects keep their canonical JSON and digests
check '[ "$("$colony" scene "$scenes/demo.yaml" | sha256sum | cut -c1-16)" = 5e655e35e4e5eca5 ]' "demo's canonical JSON unchanged"
check '[ "$("$colony" scene "$scenes/convergence.yaml" | sha256sum | cut -c1-16)" = be4ec6937c977ceb ]' "convergence's canonical JSON unchanged"
for s in demo:c49f15fedab58d57 convergence:a51900bcc2fb1f5f; do
  "$colony" simulate "$scenes/${s%%:*}.yaml" --no-output --quiet >"$tmp/ds" || fail=1
  check 'grep -q "digest=${s#*:}" "$tmp/ds"' "${s%%:*} keeps its digest: $(grep -o "digest=[0-9a-f]*" "$tmp/ds")"
done
exit $fail
