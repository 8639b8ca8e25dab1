"""data: what the report tools (tools/figures, tools/accuracy-report) read
from a colony database and its result files, written once: the read-only
connection, done groups, ensemble profiles, summaries, a result's scene (with
its cell diameter d0), and `colony theory`.

Debian's python3-numpy and python3-h5py only.
"""
import json
import math
import os
import sqlite3
import subprocess

import h5py
import numpy as np

SAME_TARGET = "abs(target - ?) < 1e-9"  # a frame's target coverage or time, compared in SQL


def connect(path):
    """A read-only connection to the database at path."""
    return sqlite3.connect("file:%s?mode=ro" % path, uri=True)


def aggregate(colony, db_path, sweeps):
    """colony aggregate on each sweep (the ensembles table), quietly; a sweep
    the database lacks is left out."""
    for sweep in sweeps:
        subprocess.run([colony, "aggregate", sweep, "--db", db_path], check=False, stdout=subprocess.DEVNULL)


def run_path(db, stored):
    """A path the jobs table stores (runs/<key>/result.h5), relative to the
    database's folder, as a path to open."""
    main = next(r for r in db.execute("PRAGMA database_list") if r[1] == "main")[2]
    return os.path.join(os.path.dirname(main), stored)


def done_groups(db, sweep):
    """The parameter groups (JSON, seed left out) with a done job, sorted."""
    return [r[0] for r in db.execute("SELECT DISTINCT grp FROM jobs WHERE sweep = ? AND status = 'done' ORDER BY grp",
                                     (sweep,))]


def done_results(db, sweep, grp):
    """The result files of the group's done jobs, by seed."""
    return [run_path(db, r[0]) for r in db.execute("SELECT result FROM jobs WHERE sweep = ? AND grp = ? AND status = 'done' "
                                                   "ORDER BY seed", (sweep, grp))]


def ensemble_rows(db, sweep, grp, target, observable=None):
    """(observable, slice, coord, mean, std, sem, seeds) of the group's
    ensembles at one frame target, by observable and slice."""
    q = ("SELECT observable, slice, coord, mean, std, sem, seeds FROM ensembles WHERE sweep = ? AND grp = ? AND "
         + SAME_TARGET)
    args = [sweep, grp, target]
    if observable is not None:
        q += " AND observable = ?"
        args.append(observable)
    return db.execute(q + " ORDER BY observable, slice", args).fetchall()


def profile(db, sweep, grp, target, observable):
    """One observable's slice profile: arrays x (the slice coordinate), mean,
    std, sem and n (seeds)."""
    a = np.array([r[2:] for r in ensemble_rows(db, sweep, grp, target, observable)], dtype=float).reshape(-1, 5)
    return {"x": a[:, 0], "mean": a[:, 1], "std": a[:, 2], "sem": a[:, 3], "n": a[:, 4]}


def profiles(db, sweep, grp, target, observables):
    """observable -> {slice, coord, mean, sem, seeds} for each of observables."""
    rows = ensemble_rows(db, sweep, grp, target)
    out = {}
    for obs in observables:
        r = [x for x in rows if x[0] == obs]
        out[obs] = {"slice": [x[1] for x in r], "coord": np.array([x[2] for x in r]), "mean": np.array([x[3] for x in r]),
                    "sem": np.array([x[5] for x in r]), "seeds": np.array([x[6] for x in r])}
    return out


def targets(db, sweep, grp):
    """The frame targets the group's ensembles hold, ascending."""
    return [r[0] for r in db.execute("SELECT DISTINCT target FROM ensembles WHERE sweep = ? AND grp = ? ORDER BY target",
                                     (sweep, grp))]


def summary_mean(db, sweep, grp, col):
    """(mean, standard error, count) of a summaries column over the group's
    done jobs; NaNs where there is nothing to average."""
    v = [r[0] for r in db.execute("SELECT s.%s FROM summaries s JOIN jobs j ON j.id = s.job WHERE j.sweep = ? AND j.grp = ? "
                                  "AND j.status = 'done' AND s.%s IS NOT NULL" % (col, col), (sweep, grp))]
    v = np.array(v, dtype=float)
    if len(v) == 0:
        return float("nan"), float("nan"), 0
    return float(v.mean()), (float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")), len(v)


def scene(result):
    """The scene a result file was run from, decoded (its canonical JSON)."""
    with h5py.File(result, "r") as f:
        return json.loads(f["colony"].attrs["scene"])


def quantity(text):
    """The number of a quantity written in the scene's units ("14 um" -> 14.0)."""
    return float(str(text).split()[0])


def cell_diameter(sc):
    """The cells' diameter d0 in um, from a decoded scene."""
    return quantity(sc["cells"]["diameter"])


def theory(colony, geometry, k_g, rho_rate=0.0, radius=None, slices=None, points=None):
    """The rows of `colony theory` (the one implementation of the theory)."""
    cmd = [colony, "theory", geometry, "--k-g", repr(k_g), "--rho-rate", repr(rho_rate if rho_rate == rho_rate else 0.0),
           "--format", "json"]
    if radius is not None:
        cmd += ["--radius", "%r um" % radius]
    if slices:
        cmd += ["--slices", str(slices)]
    if points:
        cmd += ["--points", str(points)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["rows"]
