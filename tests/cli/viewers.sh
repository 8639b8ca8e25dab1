#!/usr/bin/env bash
# The results in other tools' own readers: ParaView (pvbatch under xvfb-run)
# opens the XDMF export of a small sphere run with the right time steps and
# point counts and draws a non-blank picture; MDAnalysis reads the XYZ and
# LAMMPS exports with the right atom count per frame; colony render writes a
# picture that is not all background, and a movie; bad input writes nothing.
# usage: viewers.sh COLONY ROOT
set -u
colony=$1 root=$2
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3

"$colony" simulate "$root/jobs/scenes/demo.yaml" --set stop.coverage=0.5 --set output.frame_every=0.5h --set output.stress=true --out "$tmp/s" --quiet >/dev/null || { echo "simulate failed"; exit 1; }
f=$tmp/s/result.h5
# the reference: frame count and cells per frame, read with h5py
$py - "$f" >"$tmp/counts" <<'PY' || { echo "FAILED: h5py reference counts"; exit 1; }
import sys, h5py
with h5py.File(sys.argv[1], "r") as h:
    ids = h["/particles/cells/id/value"][...]
print(" ".join(str(int((row >= 0).sum())) for row in ids))
PY
read -r -a counts <"$tmp/counts"
T=${#counts[@]} first=${counts[0]} last=${counts[$((T - 1))]}
check '[ "$T" -ge 4 ] && [ "$last" -gt 20 ]' "a small sphere run with several frames (counts ${counts[*]})"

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

# --- XDMF in ParaView
"$colony" export "$f" --format xdmf >"$tmp/xout" || fail=1
check '[ -f "$tmp/s/cells.xmf" ] && grep -q HyperSlab "$tmp/s/cells.xmf" && [ $(stat -c %s "$tmp/s/cells.xmf") -lt 200000 ]' "XDMF sidecar of hyperslabs next to the result"
# pvbatch may abort (SIGABRT, rc 134) on exit after its work, and now and then
# before it under load: judge what it wrote, and give it a second try
for attempt in 1 2; do
  (cd "$tmp" && timeout 300 xvfb-run -a pvbatch "$root/tools/paraview/capsules.py" s/cells.xmf --out "$tmp/pv.png" --size 400 >"$tmp/pvlog" 2>&1)
  pvrc=$?
  [ -f "$tmp/pv.png" ] && break
  echo "pvbatch attempt $attempt: rc $pvrc, no picture: $(grep -v '^ ' "$tmp/pvlog" | tail -3)" >&2
done
check 'grep -q "^frames $T, first $first points, last $last points$" "$tmp/pvlog"' "ParaView reads $T steps, $first and $last points (rc $pvrc): $(grep -v '^ ' "$tmp/pvlog" | tail -3)"
check '[ -f "$tmp/pv.png" ] && [ "$(nonblank "$tmp/pv.png")" \> "0.0500" ]' "ParaView draws the capsules (non-blank: $(nonblank "$tmp/pv.png" 2>&1 | tail -2)); $(tail -3 "$tmp/pvlog")"
# the XDMF from another folder names the result by its absolute path
mkdir -p "$tmp/elsewhere"
"$colony" export "$f" --format xdmf --frames -1 --out "$tmp/elsewhere/last.xmf" >/dev/null || fail=1
check 'grep -q "$tmp/s/result.h5:/particles" "$tmp/elsewhere/last.xmf" && [ $(grep -c "<Time " "$tmp/elsewhere/last.xmf") -eq 1 ]' "--frames -1 from another folder"

# --- XYZ and LAMMPS dump in MDAnalysis: one file per frame (it reads a fixed atom count per file)
"$colony" export "$f" --format xyz --out "$tmp/x/cells-%03d.xyz" 2>"$tmp/err" && fail=1
check 'grep -q "cells-000.xyz: cannot create" "$tmp/err"' "a missing folder is an error naming the file: $(cat "$tmp/err")"
mkdir -p "$tmp/x"
"$colony" export "$f" --format xyz --out "$tmp/x/cells-%03d.xyz" >/dev/null || fail=1
"$colony" export "$f" --format lammps --out "$tmp/x/cells-%03d.lammpstrj" >/dev/null || fail=1
"$colony" export "$f" --format xyz >/dev/null || fail=1
# a frame selected twice is one file, written once (it was an fsync error with the file left behind)
mkdir -p "$tmp/dup"
"$colony" export "$f" --format lammps --frames 0,0,first,1 --out "$tmp/dup/c-%d.lammpstrj" >/dev/null 2>"$tmp/err"; rc=$?
check '[ $rc -eq 0 ] && [ "$(ls "$tmp/dup" | tr "\n" " ")" = "c-0.lammpstrj c-1.lammpstrj " ]' "--frames 0,0,first,1 per frame: rc $rc, $(ls "$tmp/dup"), $(cat "$tmp/err")"
$py -W ignore - "$tmp/x" "$T" >"$tmp/mda" 2>&1 <<'PY'
import sys, MDAnalysis as mda
d, T = sys.argv[1], int(sys.argv[2])
xyz = [mda.Universe("%s/cells-%03d.xyz" % (d, k)).atoms.n_atoms for k in range(T)]
dump = []
for k in range(T):
    u = mda.Universe("%s/cells-%03d.lammpstrj" % (d, k), format="LAMMPSDUMP")
    assert len(u.trajectory) == 1
    dump.append(u.atoms.n_atoms)
print(" ".join(map(str, xyz)))
print(" ".join(map(str, dump)))
PY
check '[ "$(tail -2 "$tmp/mda" | head -1)" = "${counts[*]}" ] && [ "$(tail -1 "$tmp/mda")" = "${counts[*]}" ]' "MDAnalysis: atoms per frame ${counts[*]}: $(tail -3 "$tmp/mda")"
# the multi-frame XYZ: T frames, each with its own count, positions equal to the result's
$py - "$tmp/s/cells.xyz" "$f" <<'PY' || { echo "FAILED: multi-frame XYZ"; fail=1; }
import sys, h5py, numpy as np
lines = open(sys.argv[1]).read().splitlines()
with h5py.File(sys.argv[2], "r") as h:
    pos = h["/particles/cells/position/value"][...]; ids = h["/particles/cells/id/value"][...]
i, k = 0, 0
while i < len(lines):
    n = int(lines[i]); assert "Properties=species:S:1:pos:R:3" in lines[i + 1]
    rows = np.array([[float(v) for v in l.split()[1:4]] for l in lines[i + 2:i + 2 + n]])
    assert n == (ids[k] >= 0).sum() and np.allclose(rows, pos[k, :n], atol=1e-8), k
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
"$colony" export "$f" --format vtk 2>"$tmp/err" && fail=1
check 'grep -q "unknown format .vtk." "$tmp/err"' "an unknown format"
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
  "$colony" render "$tmp/bad/$b.h5" --out "$tmp/bad/$b.png" 2>"$tmp/err"; rc=$?
  check '[ $rc -eq 1 ] && [ ! -e "$tmp/bad/$b.png" ]' "render of malformed $b.h5: rc $rc, $(cat "$tmp/err")"
done
rm -f "$tmp/s/text.h5" "$tmp/s/other.h5" "$tmp/s/old.h5"
check '[ "$(ls -A "$tmp/s")" = "$(cat "$tmp/before")" ]' "nothing written by the failed commands: $(ls -A "$tmp/s")"
exit $fail
