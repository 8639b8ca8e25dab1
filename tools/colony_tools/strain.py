"""strain: Fig. 4 per division length: (a, d) <eps> + D against E for each
estimate of rho_dot/rho, (b, e) G against A (per-cell and area-weighted),
(c, f) S_theta against each estimate's prediction (standard-error bars)."""
import numpy as np

from .plot import grid, label, panel, save
from .study import DEFS, column, group_theory, ld_label, sphere_groups

COMPONENTS = (("tt", "tab:blue"), ("pp", "tab:orange"))


def balance_panel(ax, pr, m, adj, rate, name, grp, letter):
    """<eps> + D, D = -rate/2, against E_tt and E_pp of the adjusted theory
    (dotted where E_pp < 0)."""
    th = pr["S"]["x"][m]
    D = -0.5 * rate
    lo, hi = 0.0, 0.0
    for comp, col in COMPONENTS:
        eps = pr["G_" + comp]["mean"][m] + pr["A_" + comp]["mean"][m]
        sem = np.hypot(pr["G_" + comp]["sem"][m], pr["A_" + comp]["sem"][m])
        ax.errorbar(th, eps + D, yerr=sem, fmt="o", ms=3, color=col, label="<eps_%s> + D" % comp)
        ax.plot(column(adj, "theta", True), column(adj, "E_" + comp, True), "-", color=col, label="E_%s (k_eff)" % comp)
        ax.plot(column(adj, "theta", False), column(adj, "E_" + comp, False), ":", color=col)
        if len(eps):
            lo, hi = min(lo, float(np.min(eps + D - sem))), max(hi, float(np.max(eps + D + sem)))
        panel("4%s %s %s eps_%s" % (letter, ld_label(grp), name, comp), len(eps))
    pad = 0.5 * (hi - lo) + 0.05
    ax.set_ylim(lo - pad, hi + pad)  # E diverges at the south pole
    label(ax, "%s, rho_dot/rho %s = %.3f /h" % (ld_label(grp), name, rate), ylabel="strain rate (1/h)")


def g_and_a_panel(ax, pr, m, grp, letter):
    th = pr["S"]["x"][m]
    for comp, col in COMPONENTS:
        ax.errorbar(th, pr["G_" + comp]["mean"][m], yerr=pr["G_" + comp]["sem"][m], fmt="o-", ms=3, color=col, label="G_%s" % comp)
        ax.errorbar(th, pr["A_" + comp]["mean"][m], yerr=pr["A_" + comp]["sem"][m], fmt="s--", ms=3, color=col, label="A_%s" % comp)
    ax.plot(th, pr["G_tt_aw"]["mean"][m], "+", ms=6, color="k", label="G_tt, area-weighted")
    ax.plot(th, pr["A_tt_aw"]["mean"][m], "x", ms=5, color="k", label="A_tt, area-weighted")
    panel("4%s %s G and A" % (letter, ld_label(grp)), m.sum())
    label(ax, "%s: G and A" % ld_label(grp), ylabel="1/h")


def order_panel(ax, pr, m, adj, grp, letter):
    """S_theta against 2(E_tt/k_g + gamma) - 1 of each estimate"""
    th = pr["S"]["x"][m]
    ax.errorbar(th, pr["S"]["mean"][m], yerr=pr["S"]["sem"][m], fmt="o", ms=3, color="k", label="simulation (mean, se)")
    for name, _, lab, col in DEFS:
        ax.plot(column(adj[name], "theta", True), column(adj[name], "S_pred", True), "-", color=col, label="2(E_tt/k_g + gamma) - 1, %s" % name)
        ax.plot(column(adj[name], "theta", False), column(adj[name], "S_pred", False), ":", color=col)
    ax.set_ylim(-1.1, 1.6)
    label(ax, "%s: S_theta (dotted: E_pp < 0)" % ld_label(grp), ylabel="S_theta")
    panel("4%s %s S" % (letter, ld_label(grp)), m.sum())


def fig_strain(d):
    gs = sphere_groups(d)
    fig, axs = grid(len(gs), len(DEFS) + 2, 4.2, 3.8)
    for k, grp in enumerate(gs):
        kg, rates, inc, adj = group_theory(d, grp)
        pr = {o: d.profile("sphere-paper", grp, 1.0, o) for o in ("G_tt", "G_pp", "A_tt", "A_pp", "S", "G_tt_aw", "A_tt_aw")}
        m = pr["S"]["n"] > 0
        for c, (name, _, _, _) in enumerate(DEFS):
            balance_panel(axs[k][c], pr, m, adj[name], rates[name][0], name, grp, "ad"[k] if k < 2 else "x")
        g_and_a_panel(axs[k][len(DEFS)], pr, m, grp, "be"[k] if k < 2 else "x")
        order_panel(axs[k][len(DEFS) + 1], pr, m, adj, grp, "cf"[k] if k < 2 else "x")
        for a in axs[k]:
            a.set_xlabel("theta (rad)")
    save(fig, d, "fig4-strain.png", 110, "Fig. 4: strain balance at coverage 1, for each estimate of rho_dot/rho")
