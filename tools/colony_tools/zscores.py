"""zscores: how well the density-adjusted theory matches the ensembles over
the upper half at coverage 1, per estimate of rho_dot/rho, in units of the
ensemble's standard error (z = (measured - predicted) / SE)."""
import numpy as np

from .plot import grid, label, panel, save
from .study import DEFS, column, group_theory, ld_label, sphere_groups, zscores

OBSERVABLES = [("theta_dot", "theta_dot (Fig. 3)"), ("S", "S_theta (Fig. 4c, f)"), ("eps_tt", "<eps_tt> + D - E_tt"),
               ("eps_pp", "<eps_pp> + D - E_pp")]


def agreement(d, grp):
    """{definition: {observable: (theta, z, rms z)}} over the upper half at
    coverage 1: theta_dot (Fig. 3), S_theta (Fig. 4c, f) and the strain
    balance <eps_tt> + D = E_tt, <eps_pp> + D = E_pp (Fig. 4a, d)"""
    kg, rates, inc, adj = group_theory(d, grp)
    T = d.profile("sphere-paper", grp, 1.0, "theta_dot")
    S = d.profile("sphere-paper", grp, 1.0, "S")
    out = {}
    for name, _, _, _ in DEFS:
        a = adj[name]
        out[name] = {"theta_dot": zscores(T, column(a, "theta_dot")), "S": zscores(S, column(a, "S_pred"))}
        for comp in ("tt", "pp"):
            G, A = d.profile("sphere-paper", grp, 1.0, "G_" + comp), d.profile("sphere-paper", grp, 1.0, "A_" + comp)
            eps = {"x": G["x"], "n": G["n"], "mean": G["mean"] + A["mean"] - 0.5 * rates[name][0], "sem": np.hypot(G["sem"], A["sem"])}
            out[name]["eps_" + comp] = zscores(eps, column(a, "E_" + comp))
    return out


def z_panel(ax, ag, grp, o, lab):
    """z against theta of one observable, for each estimate"""
    for name, _, _, col in DEFS:
        th, z, rms = ag[name][o]
        ax.plot(th, z, "o-", ms=3, color=col, label="%s: RMS z %.1f" % (name, rms))
        panel("z %s %s %s" % (ld_label(grp), o, name), len(z))
    ax.axhspan(-2, 2, color="grey", alpha=0.15, lw=0)
    ax.axhline(0, color="k", lw=0.5)
    label(ax, "%s: %s" % (ld_label(grp), lab), "theta (rad)", "z = (measured - predicted) / SE")


def rms_panel(ax, ag, grp):
    """the RMS z of every observable and estimate, as bars"""
    w = 0.8 / len(DEFS)
    for j, (name, _, _, col) in enumerate(DEFS):
        ax.bar(np.arange(len(OBSERVABLES)) + (j - 1) * w, [ag[name][o][2] for o, _ in OBSERVABLES], w, color=col, label=name)
    ax.set_yscale("log")
    ax.axhline(1, color="k", lw=0.5)
    ax.set_xticks(np.arange(len(OBSERVABLES)))
    ax.set_xticklabels([o for o, _ in OBSERVABLES], fontsize=7)
    label(ax, "%s: summary (1 = agreement within the SE)" % ld_label(grp), ylabel="RMS z over the upper half")


def fig_zscores(d):
    gs = sphere_groups(d)
    fig, axs = grid(len(gs), len(OBSERVABLES) + 1, 3.6, 3.4)
    for k, grp in enumerate(gs):
        ag = agreement(d, grp)
        for c, (o, lab) in enumerate(OBSERVABLES):
            z_panel(axs[k][c], ag, grp, o, lab)
        rms_panel(axs[k][len(OBSERVABLES)], ag, grp)
    save(fig, d, "fig-zscores.png", 110,
         "Agreement over the upper half at coverage 1, per estimate of rho_dot/rho (ensemble standard error of the measurement only)")
