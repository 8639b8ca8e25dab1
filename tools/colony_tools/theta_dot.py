"""theta_dot: Fig. 3, theta_dot at coverage 1 (per-cell and area-weighted
slice means) against the incompressible prediction and the density-adjusted
one from each estimate of rho_dot/rho."""
import numpy as np

from .plot import grid, label, panel, save
from .study import DEFS, PAPER, column, fit_k, group_theory, ld_label, ld_of, sphere_groups


def theta_dot_panel(ax, d, grp):
    """One division length's panel; returns its point count."""
    kg, rates, inc, adj = group_theory(d, grp)
    p = d.profile("sphere-paper", grp, 1.0, "theta_dot")
    pa = d.profile("sphere-paper", grp, 1.0, "theta_dot_aw")
    m = p["n"] > 0
    ax.errorbar(p["x"][m], p["mean"][m], yerr=p["std"][m], fmt="o", ms=3, color="k", label="simulation, per-cell mean (sd)")
    ax.plot(pa["x"][pa["n"] > 0], pa["mean"][pa["n"] > 0], "x", ms=4, color="tab:blue", label="simulation, area-weighted mean")
    ax.plot(column(inc, "theta"), column(inc, "theta_dot"), "--", color="grey", label="incompressible, k = k_g")
    for name, _, lab, col in DEFS:
        ax.plot(column(adj[name], "theta"), column(adj[name], "theta_dot"), "-", color=col,
                label="k_g - rho_dot/rho, %s (%.3f /h)" % (lab, rates[name][0]))
    pp = PAPER.get(ld_of(grp))
    if pp:
        th = np.array(column(inc, "theta"))
        ax.plot(th, (pp["k_g"] - pp["rho_rate"]) * np.tan(th / 2), ":", color="tab:red", label="the paper's numbers, k = %.2f - %.2f" % (pp["k_g"], pp["rho_rate"]))
    ax.set_ylim(0, max(1.5 * float(np.max(p["mean"][m])), 0.1))
    label(ax, "%s: k_g = %.3f /h; fit over the upper half k = %.3f /h" % (ld_label(grp), kg, fit_k(p)), "theta (rad)", "theta_dot (1/h)")
    return m.sum()


def fig_theta_dot(d):
    gs = sphere_groups(d)
    fig, axs = grid(1, len(gs), 6, 4.2)
    for k, grp in enumerate(gs):
        panel("3 %s" % ld_label(grp), theta_dot_panel(axs[0][k], d, grp))
    save(fig, d, "fig3-theta-dot.png", 130, "Fig. 3: theta_dot at coverage 1, with the density-adjusted prediction from each rho_dot/rho")
