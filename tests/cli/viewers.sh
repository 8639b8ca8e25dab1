#!/usr/bin/env bash
# The results in other tools' own readers, with their default choices:
# ParaView (pvbatch under xvfb-run) opens the default export, cells.pvd, with
# OpenDataFile (no reader named) and finds every cell of the first and last
# frames and every time step, and the capsule recipe draws a non-blank picture
# of it; the XDMF export still reads with the XDMF Reader; MDAnalysis and ASE
# read the xyz and lammps exports (one file per frame when the cell count
# varies, or one file padded with dummy cells) with every frame's cell count;
# a frame selected twice is written once; colony render writes a picture that
# is not all background, and a movie; bad input writes nothing.
# usage: viewers.sh COLONY ROOT
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3

"$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.5 --set output.frame_every=0.5h --set output.stress=true --out "$tmp/s" --quiet >/dev/null || { echo "simulate failed"; exit 1; }
f=$tmp/s/result.h5
# the reference, read with h5py: cells per frame; the times; the ids of the first and last frames
$py - "$f" "$tmp/ref" >"$tmp/counts" <<'PY' || { echo "FAILED: h5py reference counts"; exit 1; }
import sys, h5py
with h5py.File(sys.argv[1], "r") as h:
    ids = h["/particles/cells/id/value"][...]; time = h["/particles/cells/position/time"][...]
print(" ".join(str(int((row >= 0).sum())) for row in ids))
with open(sys.argv[2], "w") as o:
    print(" ".join("%.6g" % t for t in time), file=o)
    for row in (ids[0], ids[-1]): print(" ".join(map(str, sorted(int(i) for i in row if i >= 0))), file=o)
PY
read -r -a counts <"$tmp/counts"
T=${#counts[@]} first=${counts[0]} last=${counts[$((T - 1))]}
max=$(printf '%s\n' "${counts[@]}" | sort -n | tail -1)
check '[ "$T" -ge 4 ] && [ "$last" -gt 20 ] && [ "$first" -lt "$last" ]' "a small sphere run with several frames and a growing cell count (counts ${counts[*]})"

# nonblank PNG: the share of pixels that are not the corner's colour
nonblank() { $py - "$1" <<'PY'
import sys, matplotlib.image as mi
im = mi.imread(sys.argv[1])[..., :3]
bg = im[0, -1]
print("%.4f" % (abs(im - bg).sum(axis=2) > 0.05).mean())
PY
}
# the share of coloured pixels (not white or grey)
coloured() { $py - "$1" <<'PY'
import sys, matplotlib.image as mi
im = mi.imread(sys.argv[1])[..., :3]
print("%.4f" % ((im.max(axis=2) - im.min(axis=2)) > 0.15).mean())
PY
}
# pvbatch LOG WANT SCRIPT ARGS...: pvbatch may abort (SIGABRT, rc 134) on exit
# after its work, and now and then before it under load: judge what it wrote
# (the caller's checks), and try again (three tries in all) while it printed
# no "frames" line or the file WANT ("" for none) is missing
pvbatch_run() {
  local log=$1 want=$2 attempt; shift 2
  for attempt in 1 2 3; do
    (cd "$tmp" && timeout 300 xvfb-run -a pvbatch "$@" >"$log" 2>&1)
    pvrc=$?
    grep -q "^frames " "$log" && { [ -z "$want" ] || [ -f "$want" ]; } && break
    echo "pvbatch attempt $attempt: rc $pvrc: $(grep -v '^ ' "$log" | tail -3)" >&2
  done
}

# --- the default export (vtk) in ParaView: OpenDataFile, no reader named
"$colony" export "$f" >"$tmp/vout" 2>&1; rc=$?
nvtp=$(ls "$tmp/s/cells" 2>/dev/null | grep -c '^frame-[0-9]*\.vtp$')
check '[ $rc -eq 0 ] && grep -q "as vtk: .*cells.pvd$" "$tmp/vout" && [ -f "$tmp/s/cells.pvd" ] && [ "$nvtp" -eq "$T" ]' "export with no --format: cells.pvd and $T frame files in cells/ (rc $rc, $nvtp files): $(cat "$tmp/vout")"
check '[ "$(grep -c "<DataSet " "$tmp/s/cells.pvd")" -eq "$T" ] && ! ls "$tmp/s" "$tmp/s/cells" | grep -q "\.tmp\."' "one DataSet per frame, no temporary file left"
cat >"$tmp/pvd.py" <<'PY'
# what ParaView's default choice reads: the reader, the time steps, and per step the ids of its points
import sys
from paraview.simple import OpenDataFile
from paraview import servermanager
from vtkmodules.numpy_interface import dataset_adapter as dsa
reader = OpenDataFile(sys.argv[1])
print("reader", reader.GetXMLName())
times = list(reader.TimestepValues)
print("times", " ".join("%.6g" % t for t in times))
for t in (times[0], times[-1]):
    reader.UpdatePipeline(t)
    d = dsa.WrapDataObject(servermanager.Fetch(reader))
    n = reader.GetDataInformation().GetNumberOfPoints()
    names = sorted(d.PointData.keys()) if n else []
    ids = sorted(int(i) for i in d.PointData["id"]) if "id" in names else []
    tv = d.FieldData["TIME"][0] if n and "TIME" in d.FieldData.keys() else float("nan")
    print("step %.6g: %d points, %d vertices, TIME %.6g, arrays %s" % (t, n, d.GetNumberOfCells() if n else 0, tv, " ".join(names)))
    print("ids", " ".join(map(str, ids)))
print("frames %d" % len(times))  # last: the sign that it read everything
PY
pvbatch_run "$tmp/pvd.log" "" "$tmp/pvd.py" s/cells.pvd
sed -n 2p "$tmp/ref" >"$tmp/ref.first"; sed -n 3p "$tmp/ref" >"$tmp/ref.last"
grep '^ids ' "$tmp/pvd.log" | sed -n 1p | cut -c5- >"$tmp/pv.first"; grep '^ids ' "$tmp/pvd.log" | sed -n 2p | cut -c5- >"$tmp/pv.last"
check 'grep -q "^reader PVDReader$" "$tmp/pvd.log" && grep -q "^frames $T$" "$tmp/pvd.log" && [ "$(grep "^times " "$tmp/pvd.log" | cut -c7-)" = "$(sed -n 1p "$tmp/ref")" ]' "OpenDataFile picks the PVD reader and finds $T steps at the frames' times (rc $pvrc): $(grep -v '^ids' "$tmp/pvd.log" | tail -6)"
check 'cmp -s "$tmp/pv.first" "$tmp/ref.first" && cmp -s "$tmp/pv.last" "$tmp/ref.last" && grep -q "^step .*: $first points, $first vertices" "$tmp/pvd.log" && grep -q "^step .*: $last points, $last vertices" "$tmp/pvd.log"' "ParaView finds every cell (ids) of the first ($first) and last ($last) frames: $(grep '^step' "$tmp/pvd.log")"
check 'grep "^step" "$tmp/pvd.log" | grep -q "arrays axis birth_time diameter growth_rate id length parent velocity virial$"' "every per-cell field as point data: $(grep '^step' "$tmp/pvd.log" | tail -1)"
pvbatch_run "$tmp/pv.log" "$tmp/pv.png" "$root/tools/paraview/capsules.py" s/cells.pvd --out "$tmp/pv.png" --size 400
check 'grep -q "^frames $T, first $first points, last $last points$" "$tmp/pv.log"' "capsules.py reads the .pvd: $T steps, $first and $last points (rc $pvrc): $(grep -v '^ ' "$tmp/pv.log" | tail -3)"
check '[ -f "$tmp/pv.png" ] && [ "$(nonblank "$tmp/pv.png")" \> "0.0500" ]' "ParaView draws the capsules from the .pvd (non-blank: $(nonblank "$tmp/pv.png" 2>&1 | tail -2)); $(tail -3 "$tmp/pv.log")"

# --- XDMF, kept for VisIt and ParaView's XDMF Reader
"$colony" export "$f" --format xdmf >"$tmp/xout" || fail=1
check '[ -f "$tmp/s/cells.xmf" ] && grep -q HyperSlab "$tmp/s/cells.xmf" && [ $(stat -c %s "$tmp/s/cells.xmf") -lt 200000 ]' "XDMF sidecar of hyperslabs next to the result"
pvbatch_run "$tmp/xmf.log" "" "$root/tools/paraview/capsules.py" s/cells.xmf
check 'grep -q "^frames $T, first $first points, last $last points$" "$tmp/xmf.log"' "the XDMF Reader reads $T steps, $first and $last points (rc $pvrc): $(grep -v '^ ' "$tmp/xmf.log" | tail -3)"
# what docs/viewers.md says of ParaView's default choice for the .xmf: an Xdmf3 reader, no points
pvbatch_run "$tmp/xmf3.log" "" "$tmp/pvd.py" s/cells.xmf
check 'grep -q "^reader Xdmf3" "$tmp/xmf3.log" && [ "$(grep -c "^step .*: 0 points" "$tmp/xmf3.log")" -eq 2 ]' "OpenDataFile picks Xdmf3 for the .xmf and reads no point (if it reads them now, update docs/viewers.md): $(grep -v "^Skipping\|^ids" "$tmp/xmf3.log" | tail -4)"
# the XDMF from another folder names the result by its absolute path
mkdir -p "$tmp/elsewhere"
"$colony" export "$f" --format xdmf --frames -1 --out "$tmp/elsewhere/last.xmf" >/dev/null || fail=1
check 'grep -q "$tmp/s/result.h5:/particles" "$tmp/elsewhere/last.xmf" && [ $(grep -c "<Time " "$tmp/elsewhere/last.xmf") -eq 1 ]' "--frames -1 from another folder"

# --- a frame selected twice is written once: per-frame files, and one file (xyz, vtk, xdmf)
mkdir -p "$tmp/dup"
"$colony" export "$f" --format lammps --frames 0,0,first,1 --out "$tmp/dup/c-%d.lammpstrj" >/dev/null 2>"$tmp/err"; rc=$?
check '[ $rc -eq 0 ] && [ "$(ls "$tmp/dup" | tr "\n" " ")" = "c-0.lammpstrj c-1.lammpstrj " ]' "--frames 0,0,first,1 per frame: rc $rc, $(ls "$tmp/dup"), $(cat "$tmp/err")"
"$colony" export "$f" --format xyz --frames 0,0,first --out "$tmp/dup/one.xyz" >"$tmp/out" 2>"$tmp/err"; rc=$?
check '[ $rc -eq 0 ] && [ "$(grep -c Properties= "$tmp/dup/one.xyz")" -eq 1 ] && grep -q "exported 1 frame " "$tmp/out"' "--frames 0,0,first in one xyz file: one frame (rc $rc): $(cat "$tmp/out" "$tmp/err")"
"$colony" export "$f" --frames 0,-1,0,last --out "$tmp/dup/d.pvd" >"$tmp/out" 2>"$tmp/err"; rc=$?
check '[ $rc -eq 0 ] && [ "$(grep -c "<DataSet " "$tmp/dup/d.pvd")" -eq 2 ] && [ "$(ls "$tmp/dup/d" | wc -l)" -eq 2 ] && grep -q "exported 2 frames " "$tmp/out"' "--frames 0,-1,0,last in one .pvd: two frames (rc $rc): $(cat "$tmp/out" "$tmp/err")"
"$colony" export "$f" --format xdmf --frames 1,1 --out "$tmp/dup/d.xmf" >/dev/null || fail=1
check '[ "$(grep -c "<Time " "$tmp/dup/d.xmf")" -eq 1 ]' "--frames 1,1 in one .xmf: one grid"

# --- XYZ and LAMMPS dumps, the default: one file per frame when the cell count varies
"$colony" export "$f" --format xyz --out "$tmp/x/cells-%03d.xyz" 2>"$tmp/err" && fail=1
check 'grep -q "cells-000.xyz: cannot create" "$tmp/err"' "a missing folder is an error naming the file: $(cat "$tmp/err")"
mkdir -p "$tmp/x"
"$colony" export "$f" --format xyz >"$tmp/out" 2>&1 || fail=1
check 'grep -q "varies from $first to $max.*one file per frame, .*cells-%04d.xyz (--pad" "$tmp/out" && [ "$(ls "$tmp/s" | grep -c "^cells-[0-9]\{4\}\.xyz$")" -eq "$T" ] && [ ! -e "$tmp/s/cells.xyz" ]' "--format xyz with no --out: one file per frame, and it says so: $(cat "$tmp/out")"
"$colony" export "$f" --format lammps >"$tmp/out" 2>&1 || fail=1
check '[ "$(ls "$tmp/s" | grep -c "^cells-[0-9]\{4\}\.lammpstrj$")" -eq "$T" ] && [ ! -e "$tmp/s/cells.lammpstrj" ]' "--format lammps with no --out: one file per frame: $(cat "$tmp/out")"
"$colony" export "$f" --format lammps --out "$tmp/x/cells-%04d.lammpsdump" >/dev/null || fail=1
# MDAnalysis with its default guesses (mda.Universe(path)): the XYZ, and the dump named *.lammpsdump;
# a *.lammpstrj needs format="LAMMPSDUMP" (MDAnalysis knows that extension by no other name)
$py -W ignore - "$tmp/s" "$tmp/x" "$T" >"$tmp/mda" 2>&1 <<'PY'
import sys, MDAnalysis as mda
s, x, T = sys.argv[1], sys.argv[2], int(sys.argv[3])
def atoms(u):
    assert len(u.trajectory) == 1, len(u.trajectory)
    return u.atoms.n_atoms
print("xyz", *[atoms(mda.Universe("%s/cells-%04d.xyz" % (s, k))) for k in range(T)])
print("lammpsdump", *[atoms(mda.Universe("%s/cells-%04d.lammpsdump" % (x, k))) for k in range(T)])
print("lammpstrj", *[atoms(mda.Universe("%s/cells-%04d.lammpstrj" % (s, k), format="LAMMPSDUMP")) for k in range(T)])
PY
for kind in xyz lammpsdump lammpstrj; do
  check '[ "$(grep "^$kind " "$tmp/mda")" = "$kind ${counts[*]}" ]' "MDAnalysis reads the per-frame $kind files: atoms ${counts[*]}: $(grep -v Warn "$tmp/mda" | tail -3)"
done
# ASE (ase.io.read(path, index=":")): the per-frame XYZ; the dumps of two cells or more
# (its dump reader in Debian's ASE fails on a frame of one cell, as docs/viewers.md says)
$py -W ignore - "$tmp/s" "$T" "${counts[@]}" >"$tmp/ase" 2>&1 <<'PY'
import sys, ase.io
s, T, counts = sys.argv[1], int(sys.argv[2]), [int(c) for c in sys.argv[3:]]
def frames(path, k=None):
    a = ase.io.read(path, index=":")
    assert len(a) == 1, (path, len(a))
    assert k is None or (a[0].info["Frame"] == k and "axis" in a[0].arrays and "id" in a[0].arrays), (path, a[0].info)
    return len(a[0])
print("xyz", *[frames("%s/cells-%04d.xyz" % (s, k), k) for k in range(T)])
print("lammpstrj", *[frames("%s/cells-%04d.lammpstrj" % (s, k)) for k in range(T) if counts[k] > 1])
one = [k for k in range(T) if counts[k] == 1]
try:
    ase.io.read("%s/cells-%04d.lammpstrj" % (s, one[0]), index=":"); print("one-cell dump read")
except (IndexError, ValueError) as e:
    print("one-cell dump refused:", e)
PY
check '[ "$(grep "^xyz " "$tmp/ase")" = "xyz ${counts[*]}" ]' "ASE reads the per-frame XYZ files: atoms ${counts[*]}: $(tail -3 "$tmp/ase")"
big=$(for c in "${counts[@]}"; do [ "$c" -gt 1 ] && printf ' %s' "$c"; done)
check '[ "$(grep "^lammpstrj " "$tmp/ase")" = "lammpstrj$big" ]' "ASE reads the per-frame dumps of two cells or more:$big: $(tail -3 "$tmp/ase")"
check 'grep -q "^one-cell dump refused" "$tmp/ase"' "ASE's dump reader still fails on one cell (if it reads it now, update docs/viewers.md): $(tail -1 "$tmp/ase")"
# the per-frame XYZ files put together (what the export no longer writes as one file): ASE reads
# every frame's count; MDAnalysis, silently, the first frame's atom count and other frames
cat "$tmp"/s/cells-[0-9][0-9][0-9][0-9].xyz >"$tmp/x/joined.xyz"
$py -W ignore - "$tmp/x/joined.xyz" >"$tmp/joined" 2>&1 <<'PY'
import sys, ase.io, MDAnalysis as mda
print("ase", *[len(a) for a in ase.io.read(sys.argv[1], index=":")])
u = mda.Universe(sys.argv[1])
print("mda", u.atoms.n_atoms, len(u.trajectory))
PY
check '[ "$(grep "^ase " "$tmp/joined")" = "ase ${counts[*]}" ] && [ "$(grep "^mda " "$tmp/joined")" != "mda $first $T" ] && grep -q "^mda $first " "$tmp/joined"' "one XYZ of varying counts: ASE reads it, MDAnalysis gets $first atoms and not $T frames (as docs/viewers.md says): $(grep -v Warn "$tmp/joined" | tail -2)"

# --- one file of every frame: refused without --pad (naming --pad and %d); --pad fills up with dummies
"$colony" export "$f" --format xyz --out "$tmp/x/all.xyz" >/dev/null 2>"$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && grep -q "all.xyz: the selected frames hold $first to $max cells.*%d in --out.*--pad" "$tmp/err" && [ ! -e "$tmp/x/all.xyz" ]' "one named xyz file of varying counts is refused, nothing written: rc $rc, $(cat "$tmp/err")"
"$colony" export "$f" --format lammps --out "$tmp/x/all.lammpstrj" >/dev/null 2>"$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && grep -q "all.lammpstrj: .*--pad" "$tmp/err" && [ ! -e "$tmp/x/all.lammpstrj" ]' "the same for the dump: rc $rc, $(cat "$tmp/err")"
same=$(for k in "${!counts[@]}"; do [ "${counts[$k]}" -eq "$first" ] && printf '%s\n' "$k"; done | paste -sd,)
"$colony" export "$f" --format xyz --frames "$same" --out "$tmp/x/same.xyz" >"$tmp/out" 2>&1 || fail=1
check '[ "$(grep -c Properties= "$tmp/x/same.xyz")" -eq "$(echo "$same" | tr , "\n" | wc -l)" ]' "frames $same, all of $first cells, go to one file: $(cat "$tmp/out")"
"$colony" export "$f" --format xyz --pad >"$tmp/out" 2>&1 || fail=1
"$colony" export "$f" --format lammps --pad --out "$tmp/x/pad.lammpsdump" >>"$tmp/out" 2>&1 || fail=1
check '[ -f "$tmp/s/cells.xyz" ] && [ -f "$tmp/x/pad.lammpsdump" ]' "--pad: one file (default cells.xyz): $(cat "$tmp/out")"
$py -W ignore - "$tmp/s/cells.xyz" "$tmp/x/pad.lammpsdump" >"$tmp/mdapad" 2>&1 <<'PY'
import sys, MDAnalysis as mda
for path in sys.argv[1:]:
    u = mda.Universe(path)
    cells = u.select_atoms("prop z < 1e5", updating=True)
    print("mda", u.atoms.n_atoms, len(u.trajectory), *[len(cells) for ts in u.trajectory])
    named = u.select_atoms("not name X" if path.endswith(".xyz") else "not type 2")
    print("static", *sorted({len(named) for ts in u.trajectory}))
PY
check '[ "$(grep -c "^mda $max $T ${counts[*]}$" "$tmp/mdapad")" -eq 2 ]' "MDAnalysis reads the padded xyz and dump: $max atoms, $T frames, prop z < 1e5 keeps ${counts[*]}: $(grep -v Warn "$tmp/mdapad" | tail -3)"
check '[ "$(grep -c "^static $first$" "$tmp/mdapad")" -eq 2 ]' "MDAnalysis: not name X / not type 2 keep the first frame's $first cells in every frame (as docs/viewers.md says): $(grep static "$tmp/mdapad")"
$py -W ignore - "$tmp/s/cells.xyz" "$tmp/x/pad.lammpsdump" >"$tmp/asepad" 2>&1 <<'PY'
import sys, ase.io
xyz = ase.io.read(sys.argv[1], index=":")
dump = ase.io.read(sys.argv[2], index=":")
assert {len(a) for a in xyz} == {len(a) for a in dump} and len({len(a) for a in xyz}) == 1
print("xyz", len(xyz), *[int((a.numbers > 0).sum()) for a in xyz])
print("dump", len(dump), *[int((a.numbers == 1).sum()) for a in dump])
PY
check '[ "$(grep "^xyz " "$tmp/asepad")" = "xyz $T ${counts[*]}" ] && [ "$(grep "^dump " "$tmp/asepad")" = "dump $T ${counts[*]}" ]' "ASE reads the padded files: numbers > 0 (xyz), == 1 (dump) keep ${counts[*]}: $(tail -3 "$tmp/asepad")"
# the padded XYZ: T frames of $max rows, the first n_k the result's cells, the rest dummies
$py - "$tmp/s/cells.xyz" "$f" <<'PY' || { echo "FAILED: padded XYZ"; fail=1; }
import sys, h5py, numpy as np
lines = open(sys.argv[1]).read().splitlines()
with h5py.File(sys.argv[2], "r") as h:
    pos = h["/particles/cells/position/value"][...]; ids = h["/particles/cells/id/value"][...]
i, k, rows = 0, 0, None
while i < len(lines):
    n = int(lines[i]); assert "Properties=species:S:1:pos:R:3" in lines[i + 1]
    rows = rows or n; assert n == rows, (n, rows)
    real = int((ids[k] >= 0).sum())
    body = [l.split() for l in lines[i + 2:i + 2 + n]]
    got = np.array([[float(v) for v in b[1:4]] for b in body[:real]])
    assert all(b[0] == "C" for b in body[:real]) and all(b[0] == "X" and float(b[3]) == 1e6 for b in body[real:]), k
    assert np.allclose(got, pos[k, :real], atol=1e-8), k
    i += n + 2; k += 1
assert k == len(ids), (k, len(ids))
PY

# --- colony render: a picture of capsules, views and colours, a movie
"$colony" render "$f" --out "$tmp/r.png" --size 300 >"$tmp/rout" || fail=1
check '[ -f "$tmp/r.png" ] && [ "$(nonblank "$tmp/r.png")" \> "0.1000" ]' "colony render draws cells (non-blank: $(nonblank "$tmp/r.png" 2>/dev/null)): $(cat "$tmp/rout")"
"$colony" render "$f" --frame 0 --view top --color growth --out "$tmp/r0.png" --size 300 >/dev/null || fail=1
"$colony" render "$f" --frame -1 --view top --color growth --out "$tmp/r1.png" --size 300 >/dev/null || fail=1
"$colony" render "$f" --frame -1 --view top --color growth --diameter 0.5 --out "$tmp/r2.png" --size 300 >/dev/null || fail=1
"$colony" render "$f" --view -z --color pressure --out "$tmp/rp.png" --size 300 >/dev/null || fail=1
c0=$(coloured "$tmp/r0.png") c1=$(coloured "$tmp/r1.png") c2=$(coloured "$tmp/r2.png")
check '[ "$c0" \> "0.0005" ] && [ "$c0" \< "$c2" ] && [ "$c2" \< "$c1" ] && [ -f "$tmp/rp.png" ]' "one cell covers less than the last frame, thinner cells less than true ones ($c0 < $c2 < $c1)"
"$colony" render "$f" --movie "$tmp/movie" --size 200 >/dev/null || fail=1
check '[ $(ls "$tmp"/movie/frame-*.png | wc -l) -eq "$T" ]' "--movie: one PNG per frame"
if command -v ffmpeg >/dev/null; then check '[ -s "$tmp/movie/movie.mp4" ]' "--movie: movie.mp4 with ffmpeg"; fi
"$colony" simulate "$root/jobs/scenes/flat.yaml" --set stop.cells=30 --out "$tmp/flat" --quiet >/dev/null || fail=1
"$colony" render "$tmp/flat/result.h5" --view top --out "$tmp/flat.png" --size 300 >/dev/null || fail=1
check '[ "$(nonblank "$tmp/flat.png")" \> "0.0500" ]' "a flat colony from the top"

# --- bad input: a clear error and nothing written
ls -A "$tmp/s" >"$tmp/before"
echo "not hdf5" >"$tmp/s/text.h5"
"$colony" export "$tmp/s/text.h5" --format xdmf 2>"$tmp/err" && fail=1
check 'grep -q "text.h5: not an HDF5 file" "$tmp/err"' "not HDF5: $(cat "$tmp/err")"
# HDF5 in the checksummed format colony writes (libver latest), but not a result
$py -c 'import h5py, sys; h5py.File(sys.argv[1], "w", libver="latest").create_group("other")' "$tmp/s/other.h5"
"$colony" export "$tmp/s/other.h5" --format xyz 2>"$tmp/err" && fail=1
check 'grep -q "other.h5: not a colony result" "$tmp/err"' "HDF5 that is not a result: $(cat "$tmp/err")"
"$colony" render "$tmp/s/other.h5" 2>"$tmp/err" && fail=1
check 'grep -q "not a colony result" "$tmp/err"' "render refuses it too"
# the same in HDF5's older format (superblock version 0), whose metadata has no checksums
$py -c 'import h5py, sys; h5py.File(sys.argv[1], "w").create_group("other")' "$tmp/s/old.h5"
"$colony" export "$tmp/s/old.h5" --format xyz 2>"$tmp/err" && fail=1
check 'grep -q "old.h5: not a checksummed HDF5 file (superblock version 0; colony writes version 3" "$tmp/err"' "older HDF5 format: $(cat "$tmp/err")"
"$colony" export "$f" --format xyz --frames 0,$T 2>"$tmp/err" && fail=1
check 'grep -q "no frame $T .*it has $T frames" "$tmp/err"' "a frame that does not exist: $(cat "$tmp/err")"
"$colony" render "$f" --frame 99 2>"$tmp/err" && fail=1
check 'grep -q "no frame 99" "$tmp/err"' "render: a frame that does not exist"
"$colony" export "$f" --format lammps --frames 1:zz 2>"$tmp/err" && fail=1
check 'grep -q "cannot read frame selection" "$tmp/err"' "a bad selection"
"$colony" export "$f" --format vtu 2>"$tmp/err" && fail=1
check 'grep -q "unknown format .vtu. (expected vtk, xdmf, xyz or lammps)" "$tmp/err"' "an unknown format: $(cat "$tmp/err")"
"$colony" export "$f" --out "$tmp/nowhere/c.pvd" 2>"$tmp/err" && fail=1
check 'grep -q "nowhere/c: cannot create folder" "$tmp/err" && [ ! -e "$tmp/nowhere" ]' "vtk into a missing folder: $(cat "$tmp/err")"
"$colony" export "$f" --out "$tmp/s/c.vtp" 2>"$tmp/err" && fail=1
check 'grep -q "c.vtp: .*ends in .pvd" "$tmp/err"' "a vtk name that is not .pvd: $(cat "$tmp/err")"
"$colony" export "$f" --out "$tmp/s/c-%d.pvd" 2>"$tmp/err" && fail=1
check 'grep -q "vtk writes one file for all frames" "$tmp/err"' "vtk with a %d: $(cat "$tmp/err")"
"$colony" export "$f" --pad 2>"$tmp/err" && fail=1
check 'grep -q -- "--pad applies to xyz and lammps" "$tmp/err"' "--pad with vtk: $(cat "$tmp/err")"
"$colony" export "$f" --format xyz --pad --out "$tmp/s/c-%d.xyz" 2>"$tmp/err" && fail=1
check 'grep -q -- "--pad writes one file" "$tmp/err"' "--pad with a %d: $(cat "$tmp/err")"
"$colony" render "$tmp/flat/result.h5" --color pressure 2>"$tmp/err" && fail=1
check 'grep -q "no per-cell virial" "$tmp/err"' "pressure without the virial: $(cat "$tmp/err")"
# malformed results: a step index longer than the frames, a missing element,
# sizes whose product overflows, a negative cell diameter: an error naming the file, never a crash
$py - "$f" "$tmp/bad" <<'PY' || { echo "FAILED: making the malformed results"; fail=1; }
import os, sys, shutil, h5py, numpy as np
src, d = sys.argv[1], sys.argv[2]
os.makedirs(d)
shutil.copy(src, d + "/step.h5")
with h5py.File(d + "/step.h5", "a") as h:
    del h["/particles/cells/position/step"]; h["/particles/cells/position/step"] = np.arange(100000)
shutil.copy(src, d + "/axis.h5")
with h5py.File(d + "/axis.h5", "a") as h:
    del h["/particles/cells/axis"]
shutil.copy(src, d + "/scene.h5")
with h5py.File(d + "/scene.h5", "a") as h:
    g = h["/colony"]; js = g.attrs["scene"]; js = js.decode() if isinstance(js, bytes) else js
    js = js.replace('"diameter":"1', '"diameter":"-1', 1); del g.attrs["scene"]
    g.attrs.create("scene", js.encode(), dtype="S%d" % len(js))
with h5py.File(d + "/huge.h5", "w", libver="latest") as h:
    h.create_group("h5md"); g = h.create_group("particles/cells")
    T, N = 2**40, 2**40
    g.create_dataset("position/value", shape=(T, N, 3), dtype="f8", chunks=(1, 1, 3))
    g.create_dataset("axis/value", shape=(T, N, 3), dtype="f8", chunks=(1, 1, 3))
    g.create_dataset("position/time", shape=(T,), dtype="f8", chunks=(1,))
    g.create_dataset("position/step", shape=(T,), dtype="i8", chunks=(1,))
    for e in ("id", "length", "growth_rate", "birth_time", "parent"): g.create_dataset(e + "/value", shape=(T, N), dtype="i8", chunks=(1, 1))
PY
for b in step axis huge scene; do
  "$colony" export "$tmp/bad/$b.h5" --format xyz --out "$tmp/bad/$b.xyz" 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 1 ] && grep -q "$b.h5: .*\(not a colony result\|implausible\|scene stored\)" "$tmp/err" && [ ! -e "$tmp/bad/$b.xyz" ]' "malformed $b.h5: rc $rc, $(cat "$tmp/err")"
  "$colony" export "$tmp/bad/$b.h5" 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 1 ] && [ ! -e "$tmp/bad/cells.pvd" ] && [ ! -e "$tmp/bad/cells" ]' "vtk of malformed $b.h5: rc $rc, $(cat "$tmp/err")"
  "$colony" render "$tmp/bad/$b.h5" --out "$tmp/bad/$b.png" 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 1 ] && [ ! -e "$tmp/bad/$b.png" ]' "render of malformed $b.h5: rc $rc, $(cat "$tmp/err")"
done
# the last frame unreadable (a flipped byte under its Fletcher32 checksum): the frames before it were
# written under temporary names, and none of them, nor the frames' folder, is left
mkdir -p "$tmp/late"
$py - "$f" "$tmp/late/result.h5" <<'PY' || { echo "FAILED: making the late-failing result"; fail=1; }
import sys, shutil, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r") as h:
    d = h["/particles/cells/length/value"]
    at = d.id.get_chunk_info_by_coord((d.shape[0] - 1, 0)).byte_offset + 8
with open(sys.argv[2], "r+b") as o:
    o.seek(at); b = o.read(1); o.seek(at); o.write(bytes([b[0] ^ 0x5a]))
PY
"$colony" export "$tmp/late/result.h5" 2>"$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && [ "$(ls -A "$tmp/late")" = result.h5 ]' "vtk: a frame unreadable half-way writes nothing: rc $rc, $(ls -A "$tmp/late"), $(cat "$tmp/err")"
"$colony" export "$tmp/late/result.h5" --format xyz 2>"$tmp/err"; rc=$?
"$colony" export "$tmp/late/result.h5" --format lammps --pad 2>>"$tmp/err"; rc2=$?
check '[ $rc -eq 1 ] && [ $rc2 -eq 1 ] && [ "$(ls -A "$tmp/late")" = result.h5 ]' "xyz per frame and padded lammps: the same: rc $rc $rc2, $(ls -A "$tmp/late"), $(cat "$tmp/err")"
rm -f "$tmp/s/text.h5" "$tmp/s/other.h5" "$tmp/s/old.h5"
check '[ "$(ls -A "$tmp/s")" = "$(cat "$tmp/before")" ]' "nothing written by the failed commands: $(ls -A "$tmp/s")"
exit $fail
