"""sphere: Fig. 2 (a, b), the colony on the sphere drawn as capsules, and
Fig. 2 (c-f), its profiles against theta at the five coverages."""
import math

import h5py
import numpy as np
from matplotlib.collections import PolyCollection

from . import data
from .plot import panel, plt, save
from .study import COVERAGES, ld_label, scene_radius, sphere_groups


def frame_at(result, coverage):
    """positions, axes and lengths of the particle frame at the first analysed
    frame at or past `coverage` (written with output.analysis_frames), and the
    cells' diameter d0 from the result's scene."""
    d0 = data.cell_diameter(data.scene(result))
    with h5py.File(result, "r") as f:
        step_target = None
        for k in sorted(f["analysis/frames"].keys()):
            g = f["analysis/frames"][k]["slices"]
            if abs(g.attrs.get("target_coverage", -1) - coverage) < 1e-9:
                step_target = int(g.attrs["step"])
                break
        p = f["particles/cells"]
        steps = p["position/step"][:]
        if step_target is None:
            return None
        idx = np.where(steps == step_target)[0]
        if len(idx) == 0:
            return None
        i = idx[0]
        x, u, ln = p["position/value"][i], p["axis/value"][i], p["length/value"][i]
        ids = p["id/value"][i]
        keep = ids > 0
        return x[keep], u[keep], ln[keep], d0


def s_theta(x, u):
    """S_theta = cos 2 alpha of each cell's axis against theta-hat"""
    r = np.linalg.norm(x, axis=1)
    th = np.arccos(np.clip(x[:, 2] / r, -1, 1))
    ph = np.arctan2(x[:, 1], x[:, 0])
    that = np.stack([np.cos(th) * np.cos(ph), np.cos(th) * np.sin(ph), -np.sin(th)], axis=1)
    c = np.sum(u * that, axis=1)
    return 2 * c * c - 1


def capsule_polygon(q0, q1, rad, ang):
    """The outline of a capsule from q0 to q1 (screen coordinates) of radius
    rad: a half circle of the angles ang around each end."""
    t = q1 - q0
    L = np.linalg.norm(t)
    t = t / L if L > 1e-12 else np.array([1.0, 0.0])
    nrm = np.array([-t[1], t[0]])
    cap1 = [q1 + rad * (math.cos(g) * t + math.sin(g) * nrm) for g in ang]
    cap0 = [q0 + rad * (-math.cos(g) * t - math.sin(g) * nrm) for g in ang]
    return np.array(cap1 + cap0)


def capsules(ax, x, u, ln, d0, view, R):
    """Draws the cells facing the viewer as capsules at half their diameter,
    back to front. view: 'x' (from +x: screen = (y, z), depth = x) or
    '-z' (from -z: screen = (x, y) mirrored, depth = -z)."""
    S = s_theta(x, u)
    if view == "x":
        depth, a, b = x[:, 0], (1, 2), 1.0
    else:
        depth, a, b = -x[:, 2], (0, 1), -1.0
    vis = depth > 0
    order = np.argsort(depth[vis])
    xs, us, ls, Ss = x[vis][order], u[vis][order], ln[vis][order], S[vis][order]
    polys = []
    rad = 0.25 * d0
    ang = np.linspace(-np.pi / 2, np.pi / 2, 7)
    for xc, uc, lc in zip(xs, us, ls):
        p0 = xc - 0.5 * lc * uc
        p1 = xc + 0.5 * lc * uc
        q0 = np.array([b * p0[a[0]], p0[a[1]]]) if view != "x" else np.array([p0[a[0]], p0[a[1]]])
        q1 = np.array([b * p1[a[0]], p1[a[1]]]) if view != "x" else np.array([p1[a[0]], p1[a[1]]])
        polys.append(capsule_polygon(q0, q1, rad, ang))
    pc = PolyCollection(polys, array=Ss, cmap="coolwarm", clim=(-1, 1), edgecolors="k", linewidths=0.15)
    ax.add_collection(pc)
    ax.add_patch(plt.Circle((0, 0), R, fill=False, lw=0.6, color="grey"))
    ax.set_xlim(-R * 1.05, R * 1.05)
    ax.set_ylim(-R * 1.05, R * 1.05)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    return pc, len(polys)


def fig_sphere_pictures(d):
    gs = sphere_groups(d)
    if not gs:
        panel("2a-b", 0)
        return
    res = d.results("sphere-paper", gs[0])
    if not res:
        panel("2a-b", 0)
        return
    R = scene_radius(d, res[0])
    fig, axs = plt.subplots(1, 4, figsize=(12, 3.4))
    pc = None
    for k, (cov, view) in enumerate([(0.2, "x"), (0.6, "x"), (1.0, "x"), (1.0, "-z")]):
        fr = frame_at(res[0], cov)
        n = 0
        if fr is not None:
            pc, n = capsules(axs[k], *fr, view, R)
        axs[k].set_title("coverage %g, seen from %s" % (cov, "+x" if view == "x" else "-z (south pole)"), fontsize=8)
        panel("2%s coverage %g from %s" % ("a" if view == "x" else "b", cov, view), n)
    if pc is not None:
        fig.colorbar(pc, ax=axs, shrink=0.8, label="S_theta")
    fig.suptitle("Fig. 2(a, b): %s, seed 1" % ld_label(gs[0]), fontsize=9)
    save(fig, d, "fig2ab-sphere-pictures.png", 150)


def fig_sphere_profiles(d):
    gs = sphere_groups(d)
    obs = [("theta_dot", "theta_dot (1/h)"), ("rho_local", "local packing fraction"), ("pressure", "pressure (Pa)"), ("S", "S_theta")]
    for grp in gs:
        fig, axs = plt.subplots(1, 4, figsize=(14, 3.4))
        for k, (o, lab) in enumerate(obs):
            for j, cov in enumerate(COVERAGES):
                p = d.profile("sphere-paper", grp, cov, o)
                m = p["n"] > 0
                col = plt.cm.viridis(j / 4)
                axs[k].plot(p["x"][m], p["mean"][m], color=col, label="coverage %g" % cov)
                axs[k].fill_between(p["x"][m], (p["mean"] - p["std"])[m], (p["mean"] + p["std"])[m], color=col, alpha=0.2, lw=0)
                panel("2%s %s %s coverage %g" % ("cdef"[k], ld_label(grp), o, cov), m.sum())
            axs[k].set_xlabel("theta (rad)")
            axs[k].set_ylabel(lab)
        axs[0].legend(fontsize=7)
        seeds = int(d.summary("sphere-paper", grp, "k_g")[2])
        name = "fig2cf-profiles-%s.png" % ld_label(grp).split("= ")[1].replace(" ", "")
        save(fig, d, name, 130, "Fig. 2(c-f): %s, mean and standard deviation over %d trials" % (ld_label(grp), seeds))
