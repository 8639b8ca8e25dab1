#!/usr/bin/python3
"""Well-formed files with objects of the wrong shape or type.

A checksummed HDF5 file resists byte-flipping fuzzers: almost every flipped
byte fails a checksum, so the readers behind the checks see few hostile
files. This test makes them directly. From a result and a checkpoint that
colony wrote, it makes one file per (object, change): every attribute
turned into an array, a long string, an empty (null) dataspace, a
variable-length string, or removed; every dataset given another rank, a
string type, no rows, more or fewer rows, a scalar, or integers. Each file
is read by the result harness (tables, frame count, slice rows, particle
frames, and a resume from it as a checkpoint), in batches; a crash or a
sanitizer report fails the test, naming the object and the change.

usage: shapes.py COLONY REPLAY_RESULT ROOT
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ATTR_CHANGES = ["array", "string", "null", "vlen", "removed"]
DATASET_CHANGES = ["rank", "string", "empty", "longer", "shorter", "scalar", "integers"]
BATCH = 64


def set_attr(obj, name, old, change):
    del obj.attrs[name]
    if change == "array":
        obj.attrs.create(name, np.zeros(7, dtype=np.asarray(old).dtype))
    elif change == "string":
        obj.attrs.create(name, np.bytes_(b"x" * 200))
    elif change == "null":
        obj.attrs.create(name, h5py.Empty("f8"))
    elif change == "vlen":
        obj.attrs.create(name, "v" * 300, dtype=h5py.string_dtype())


def set_dataset(f, path, change):
    old = f[path]
    shape, dtype, attrs = old.shape, old.dtype, dict(old.attrs)
    if dtype.kind in "OSU":
        dtype = np.dtype("f8")
    rows = shape[0] if shape else 1
    del f[path]
    if change == "rank":
        new = f.create_dataset(path, data=np.zeros(shape + (2,), dtype=dtype))
    elif change == "string":
        new = f.create_dataset(path, data=np.array([b"x" * 10] * max(1, rows)))
    elif change == "empty":
        new = f.create_dataset(path, shape=(0,) + shape[1:], dtype=dtype)
    elif change == "longer":
        new = f.create_dataset(path, data=np.zeros((4 * rows + 5,) + shape[1:], dtype=dtype))
    elif change == "shorter":
        new = f.create_dataset(path, data=np.zeros((max(0, rows - 1),) + shape[1:], dtype=dtype))
    elif change == "scalar":
        new = f.create_dataset(path, data=np.float64(3.0))
    else:
        new = f.create_dataset(path, data=np.full(shape, -7, dtype=np.int64))
    for k, v in attrs.items():
        new.attrs[k] = v


def edits(base, checkpoint):
    """Every (kind, object path, attribute name or None, change) for base. In
    a checkpoint, the objects besides /checkpoint are the result so far, which
    the result's own edits cover: there only what copying them meets (an
    attribute of variable length)."""
    objects = []
    with h5py.File(base, "r") as f:
        f.visititems(lambda name, o: objects.append((name, isinstance(o, h5py.Dataset))))
        for path in ["/"] + [p for p, _ in objects]:
            for a in f[path].attrs:
                for c in ATTR_CHANGES:
                    if not checkpoint or path.startswith("checkpoint") or c == "vlen":
                        yield ("attr", path, a, c)
    for path, is_dataset in objects:
        if is_dataset and (not checkpoint or path.startswith("checkpoint")):
            for c in DATASET_CHANGES:
                yield ("dataset", path, None, c)


def make(base, out, edit):
    kind, path, attr, change = edit
    shutil.copy(base, out)
    with h5py.File(out, "r+", libver="latest") as f:
        if kind == "attr":
            set_attr(f[path], attr, f[path].attrs[attr], change)
        else:
            set_dataset(f, path, change)


def replay(harness, batch_dir, names):
    """Reads the batch; when it fails, each file alone, to name the ones that
    fail (kept in $SHAPES_KEEP when set)."""
    if subprocess.run([harness, batch_dir], capture_output=True).returncode == 0:
        return True
    alone = 0
    for k, what in enumerate(names):
        path = f"{batch_dir}/{k:03d}.h5"
        p = subprocess.run([harness, path], capture_output=True, text=True)
        if p.returncode != 0:
            alone += 1
            report = [ln for ln in p.stderr.splitlines() if "ERROR" in ln or "runtime error" in ln]
            print(f"FAILED: {what}: exit {p.returncode} {report[:1]}")
            if os.environ.get("SHAPES_KEEP"):
                keep = os.environ["SHAPES_KEEP"]
                os.makedirs(keep, exist_ok=True)
                shutil.copy(path, os.path.join(keep, what.replace("/", "_").replace(" ", "-") + ".h5"))
    if not alone:
        print(f"FAILED: a batch failed where each of its files alone passed: {', '.join(names)}")
    return False


def run(*cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAILED: {' '.join(cmd)}: exit {p.returncode}: {p.stderr[-1000:]}")


def sources(colony, root, tmp):
    """A result with analysed frames, and the checkpoint of a job run to its end."""
    scene = os.path.join(os.path.abspath(root), "jobs/scenes/demo.yaml")
    sets = ["--set", "stop.coverage=0.1", "--set", "analysis.coverages=[0.05, 0.1]"]
    run(colony, "simulate", scene, *sets, "--out", f"{tmp}/r", "--quiet")
    with open(f"{tmp}/s.yaml", "w") as s:
        s.write(f"sweep: s\nscene: {scene}\n"
                "set: {stop.coverage: 0.1, analysis.coverages: [0.05, 0.1]}\n"
                "checkpoint: {every_steps: 256, every_seconds: 100000}\naxes: {seed: [1]}\n")
    db = f"{tmp}/s.db"
    run(colony, "submit", f"{tmp}/s.yaml", "--db", db)
    run(colony, "run", "--db", db, "--quiet")
    ckpt = [os.path.join(d, "checkpoint.h5") for d, _, fs in os.walk(f"{tmp}/runs")
            if "checkpoint.h5" in fs]
    return [f"{tmp}/r/result.h5"] + ckpt[:1]


def main():
    colony, harness, root = sys.argv[1:4]
    tmp = tempfile.mkdtemp(prefix="colony-shapes-")
    ok, made = True, 0
    try:
        bases = sources(colony, root, tmp)
        if len(bases) != 2:
            print("FAILED: no checkpoint to start from")
            return 1
        batch_dir = f"{tmp}/batch"
        for base in bases:
            pending = []
            for edit in list(edits(base, base is bases[1])):
                os.makedirs(batch_dir, exist_ok=True)
                name = f"{len(pending):03d}.h5"
                make(base, f"{batch_dir}/{name}", edit)
                pending.append(f"{os.path.basename(base)} {edit[1]} {edit[2] or ''} {edit[3]}")
                made += 1
                if len(pending) == BATCH:
                    ok &= replay(harness, batch_dir, pending)
                    shutil.rmtree(batch_dir)
                    pending = []
            if pending:
                ok &= replay(harness, batch_dir, pending)
                shutil.rmtree(batch_dir)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"shapes: {made} files with an object of the wrong shape or type, "
          f"{'every one read without a crash' if ok else 'FAILED'}")
    return 0 if ok and made > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
