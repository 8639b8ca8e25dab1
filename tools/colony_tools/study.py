"""study: the figures' view of the reproduction's sweeps (a sweep-name prefix
over the database), the paper's numbers, and the helpers of the sphere's
theory that every figure and the report share."""
import json
import math
from datetime import datetime

import numpy as np

from . import data

COVERAGES = [0.2, 0.4, 0.6, 0.8, 1.0]

# the paper's k_g and rho_dot/rho (1/h) per division length
PAPER = {"6 um": {"k_g": 0.59, "rho_rate": 0.34}, "3 um": {"k_g": 1.04, "rho_rate": 0.63}}

# The three estimates of rho_dot/rho (docs/model.md, "rho_dot/rho"): the
# summaries' column, a label, a colour
DEFS = [("bulk", "rho_rate_bulk", "bulk compression", "tab:green"),
        ("paper", "rho_rate_paper", "paper's method (top half, coverage 0.2-1)", "tab:red"),
        ("flux", "rho_rate_flux", "area budget from the velocities", "tab:purple")]

# the sweeps whose wall time the report counts, in its order
SWEEPS = ("sphere-paper", "flat-unconfined", "flat-channel", "flat-inward", "sensitivity")


class Data:
    """The database of a study (args.db), its sweeps named with args.prefix,
    the colony program for the theory, the figures' folder and the command
    line's other arguments (args)."""

    def __init__(self, args):
        self.db = data.connect(args.db)
        self.colony = args.colony
        self.prefix = args.prefix
        self.out = args.out
        self.args = args

    def sweep(self, name):
        return self.prefix + name

    def groups(self, sweep):
        return data.done_groups(self.db, self.sweep(sweep))

    def profile(self, sweep, grp, target, obs):
        return data.profile(self.db, self.sweep(sweep), grp, target, obs)

    def targets(self, sweep, grp):
        return data.targets(self.db, self.sweep(sweep), grp)

    def summary(self, sweep, grp, col):
        return data.summary_mean(self.db, self.sweep(sweep), grp, col)

    def results(self, sweep, grp):
        return data.done_results(self.db, self.sweep(sweep), grp)

    def span(self, sweep):
        """(wall seconds during which the sweep's done jobs ran, jobs): the
        union of their [started, finished] intervals, so time between
        invocations of colony run, or spent on other sweeps, is not counted"""
        f = "%Y-%m-%dT%H:%M:%SZ"
        iv = sorted((datetime.strptime(a, f).timestamp(), datetime.strptime(b, f).timestamp()) for a, b in self.db.execute(
            "SELECT started, finished FROM jobs WHERE sweep = ? AND status = 'done' AND started IS NOT NULL AND finished IS NOT NULL", (sweep,)))
        if not iv:
            return float("nan"), 0
        total, (lo, hi) = 0.0, iv[0]
        for a, b in iv[1:]:
            if a > hi:
                total += hi - lo
                lo, hi = a, b
            else:
                hi = max(hi, b)
        return total + hi - lo, len(iv)

    def setting(self, sweep):
        """The integrator and noise parameters of the sweep's first job, in words."""
        r = self.db.execute("SELECT params FROM jobs WHERE sweep = ? LIMIT 1", (sweep,)).fetchone()
        if not r:
            return "-"
        p = json.loads(r[0])

        def fmt(k, v):
            if k == "integrator.dt" and v.endswith(" h"):
                v = "%.4g s" % (float(v.split()[0]) * 3600.0)
            return "%s %s" % (k.split(".")[-1], v)
        return ", ".join(fmt(k, v) for k, v in sorted(p.items()) if k.startswith(("integrator.", "effects.noise")))

    def theory(self, geometry, k_g, rho_rate=0.0, radius=None, slices=None, points=None):
        return data.theory(self.colony, geometry, k_g, rho_rate, radius, slices, points)


def ld_of(grp):
    """The group's division length, as the scene writes it ("6 um")."""
    return json.loads(grp).get("effects.division.length", "6 um")


def ld_label(grp):
    return "l_d = %s" % ld_of(grp)


def sphere_groups(d):
    """The sphere's groups, the longest division length first."""
    gs = d.groups("sphere-paper")
    return sorted(gs, key=lambda g: -float(ld_of(g).split()[0]))


def scene_radius(d, result):
    return data.quantity(data.scene(result)["surface"].get("radius", "14 um"))


def n_slices(d, grp):
    return int(d.db.execute("SELECT count(DISTINCT slice) FROM ensembles WHERE sweep = ? AND grp = ?", (d.sweep("sphere-paper"), grp)).fetchone()[0]) or 20


def sphere_theory(d, grp, R):
    """k_g, {definition: (rho_dot/rho, its SE)}, the incompressible prediction
    and {definition: the density-adjusted prediction}, at the slice centres"""
    kg = d.summary("sphere-paper", grp, "k_g")[0]
    slices = n_slices(d, grp)
    rates = {name: d.summary("sphere-paper", grp, col)[:2] for name, col, _, _ in DEFS}
    inc = d.theory("sphere", kg, 0.0, R, slices=slices)
    adj = {name: d.theory("sphere", kg, rates[name][0], R, slices=slices) for name, _, _, _ in DEFS}
    return kg, rates, inc, adj


def group_theory(d, grp):
    """sphere_theory for the group, on the radius of its first result's scene"""
    return sphere_theory(d, grp, scene_radius(d, d.results("sphere-paper", grp)[0]))


def column(rows, key, valid=None):
    """One key of the theory's rows; only the valid (True) or invalid (False)
    rows where valid is given."""
    return [r[key] for r in rows if valid is None or r["valid"] == valid]


def upper_half(p, extra=None):
    """slices with cells above the equator (where the prediction holds)"""
    m = (p["n"] > 0) & (p["x"] < math.pi / 2)
    return m if extra is None else m & extra


def zscores(meas, pred):
    """per-slice z = (measured - predicted) / ensemble SE over the upper half,
    and their RMS"""
    m = upper_half(meas, meas["sem"] > 0)
    z = (meas["mean"][m] - np.asarray(pred)[m]) / meas["sem"][m]
    return meas["x"][m], z, (float(np.sqrt(np.mean(z * z))) if len(z) else float("nan"))


def fit_k(p):
    """the k of theta_dot = k tan(theta/2), least squares over the upper half"""
    m = upper_half(p)
    tq = np.tan(p["x"][m] / 2)
    return float(np.sum(p["mean"][m] * tq) / np.sum(tq * tq)) if m.sum() >= 3 else float("nan")


def mean_over(p, lo, hi):
    """the mean of a profile over its populated slices lo..hi"""
    m = (p["n"] > 0) & (np.arange(len(p["x"])) >= lo) & (np.arange(len(p["x"])) <= hi)
    return float(np.mean(p["mean"][m])) if m.any() else float("nan")
