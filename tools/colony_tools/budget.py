"""budget: the top half's rho_dot/rho between the paper's frames, from its
packing fraction and from the velocities (its area budget)."""
import math

import h5py
import numpy as np

from .plot import grid, label, panel, save
from .study import COVERAGES, DEFS, ld_label, sphere_groups


def frame_rates(d, grp):
    """per job, the frames at the paper's coverages: (time, rho_bulk, the top
    half's flux rate), from the result files"""
    out = []
    for res in d.results("sphere-paper", grp):
        rows = []
        with h5py.File(res, "r") as f:
            for k in sorted(f["analysis/frames"].keys()):
                a = f["analysis/frames"][k]["slices"].attrs
                tg = float(a.get("target_coverage", float("nan")))
                if any(abs(tg - c) < 1e-9 for c in COVERAGES):
                    rows.append((tg, float(a["time"]), float(a["rho_bulk"]), float(a.get("rho_rate_flux", float("nan")))))
        if len(rows) == len(COVERAGES):
            out.append(np.array(rows))
    return out


def standard_error(v):
    return float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")


def budget_check(d, grp):
    """between consecutive paper frames: the top half's rho_dot/rho from its
    packing fraction (ln rho_{k+1}/rho_k over the time between) and from the
    velocities (the mean of the two frames' area budgets); mean and SE over
    the jobs"""
    fr = frame_rates(d, grp)
    if not fr:
        return []
    out = []
    for k in range(len(COVERAGES) - 1):
        dens = np.array([math.log(r[k + 1, 2] / r[k, 2]) / (r[k + 1, 1] - r[k, 1]) for r in fr])
        flux = np.array([0.5 * (r[k, 3] + r[k + 1, 3]) for r in fr])
        out.append((COVERAGES[k], COVERAGES[k + 1], float(dens.mean()), standard_error(dens), float(flux.mean()), standard_error(flux), len(fr)))
    return out


def fig_budget(d):
    gs = sphere_groups(d)
    fig, axs = grid(1, len(gs), 5.5, 3.8)
    for k, grp in enumerate(gs):
        ax = axs[0][k]
        rows = budget_check(d, grp)
        mid = [0.5 * (a + b) for a, b, *_ in rows]
        ax.errorbar(mid, [r[2] for r in rows], yerr=[r[3] for r in rows], fmt="o-", ms=4, label="from the packing fraction, ln rho_top between frames")
        ax.errorbar(mid, [r[4] for r in rows], yerr=[r[5] for r in rows], fmt="s--", ms=4, label="from the velocities, the top half's area budget")
        for name, col, lab, c in DEFS:
            ax.axhline(d.summary("sphere-paper", grp, col)[0], color=c, lw=0.8, ls=":", label="%s (job value)" % name)
        ax.axhline(d.summary("sphere-paper", grp, "k_g")[0], color="grey", lw=0.8, label="k_g")
        label(ax, "%s, %d trials (mean, se)" % (ld_label(grp), rows[0][6] if rows else 0), "coverage (middle of the interval)",
              "rho_dot/rho of the top half (1/h)")
        panel("budget %s" % ld_label(grp), len(rows))
    save(fig, d, "fig-rho-budget.png", 120, "The top half's rho_dot/rho between the paper's frames: density against velocity")
