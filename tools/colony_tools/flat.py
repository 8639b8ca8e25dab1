"""flat: the flat geometries of Fig. 1, which the paper does not simulate:
velocity against k r/2, k x, -k(R^2 - r^2)/2r, and the order profile, for the
unconfined, channel and inward sweeps."""
import numpy as np

from . import data
from .plot import panel, plt, save

# sweep, geometry, velocity observable, axis labels
GEOMETRIES = [("flat-unconfined", "unconfined", "v_r", "r (um)", "v_r (um/h)"), ("flat-channel", "channel", "v_x", "x (um)", "v_x (um/h)"),
              ("flat-inward", "inward", "v_r", "r (um)", "v_r (um/h)")]


def flat_frames(d, sweep, grp):
    """the comparison frames: the last frame (unconfined: every target), the
    steady-state frames (channel: t >= 8 h), coverage 1 (inward)."""
    ts = d.targets(sweep, grp)
    if not ts:
        return []
    if sweep == "flat-channel":
        return [t for t in ts if t >= 8.0] or ts[-1:]
    if sweep == "flat-inward":
        return [t for t in ts if abs(t - 0.6) < 1e-9 or abs(t - 1.0) < 1e-9] or ts[-1:]
    # unconfined: the last frame every trial reached
    n = len(d.results(sweep, grp))
    full = [t for t in ts if d.db.execute("SELECT max(seeds) FROM ensembles WHERE sweep = ? AND grp = ? AND abs(target - ?) < 1e-9",
                                          (d.sweep(sweep), grp, t)).fetchone()[0] >= n]
    return full[-1:] or ts[-1:]


def growth_and_radius(d, sweep, geom, grp):
    """The growth constant the theory takes, and the geometry's radius (the
    channel's outlet, the wall's radius; None unconfined)."""
    sc = data.scene(d.results(sweep, grp)[0])
    # the cells' growth constant: ln N(t) gives it where nothing leaves
    # or is held back; a channel loses cells through its outlets, so
    # there the Euler-Lotka rate of the cells' growth is used
    kg = d.summary(sweep, grp, "k_g_euler_lotka" if geom == "channel" else "k_g")[0]
    if geom == "channel":
        radius = float(sc["effects"]["channel"]["outlet"].split()[0])
    elif geom == "inward":
        radius = float(sc["effects"]["wall"]["radius"].split()[0])
    else:
        radius = None
    return kg, radius


def flat_group(axv, axs, d, sweep, geom, vel, grp):
    """One group's velocity and order profiles at its comparison frames, and
    the velocity the theory predicts; returns the points drawn."""
    frames = flat_frames(d, sweep, grp)
    kg, radius = growth_and_radius(d, sweep, geom, grp)
    n = 0
    for t in frames:
        pv = d.profile(sweep, grp, t, vel)
        ps = d.profile(sweep, grp, t, "S")
        m = pv["n"] > 0
        lab = ("t = %g h" % t) if geom != "inward" else "coverage %g" % t
        axv.errorbar(pv["x"][m], pv["mean"][m], yerr=pv["std"][m], fmt="o", ms=2.5, alpha=0.8, label=lab if len(frames) <= 5 else None)
        axs.errorbar(ps["x"][m], ps["mean"][m], yerr=ps["std"][m], fmt="o-", ms=2.5, alpha=0.8, label=lab if len(frames) <= 5 else None)
        n += m.sum()
    xmax = radius if radius else max([float(np.max(d.profile(sweep, grp, t, vel)["x"])) for t in frames] + [1.0])
    th = d.theory(geom, kg, 0.0, xmax, points=41)
    key = "x" if geom == "channel" else "r"
    xs = np.array([r[key] for r in th])
    vs = np.array([r[vel] for r in th])
    lo, hi = axv.get_ylim()
    keep = np.abs(vs) < 1e3
    axv.plot(xs[keep], vs[keep], "k-", lw=1, label="theory, k = %.3f /h (%s)" % (kg, "Euler-Lotka" if geom == "channel" else "k_g"))
    if geom == "inward":  # the prediction diverges at the centre
        axv.set_ylim(min(lo, -2.0 * abs(hi - lo)), hi + 0.1 * abs(hi - lo))
    return n


def fig_flat(d):
    fig, axs = plt.subplots(2, 3, figsize=(14, 7))
    for k, (sweep, geom, vel, xl, yl) in enumerate(GEOMETRIES):
        n = sum(flat_group(axs[0][k], axs[1][k], d, sweep, geom, vel, grp) for grp in d.groups(sweep))
        axs[0][k].set_title("%s: velocity" % geom, fontsize=9)
        axs[1][k].set_title("%s: order S (%s)" % (geom, "x-hat basis" if geom == "channel" else "radial basis"), fontsize=9)
        axs[0][k].set_xlabel(xl)
        axs[0][k].set_ylabel(yl)
        axs[1][k].set_xlabel(xl)
        axs[1][k].set_ylabel("S")
        axs[1][k].set_ylim(-1.05, 1.05)
        for a in (axs[0][k], axs[1][k]):
            a.legend(fontsize=6)
        panel("flat %s velocity" % geom, n)
        panel("flat %s order" % geom, n)
    save(fig, d, "flat-velocity-order.png", 130, "Flat geometries of Fig. 1: mean and standard deviation over trials")
