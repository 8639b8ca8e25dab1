"""report: the reproduction document (--doc, docs/reproduction.md): measured
k_g, rho_dot/rho and gamma beside the paper's, the paper's results checked on
the ensembles, the wall time and machine, the figures, and a link to the
notes written by hand (--notes)."""
import json
import os
import subprocess

import numpy as np

from . import TOOLS
from .budget import budget_check
from .flat import flat_frames
from .plot import panel
from .study import DEFS, PAPER, SWEEPS, fit_k, ld_label, ld_of, mean_over, sphere_groups, upper_half
from .zscores import agreement

# the figures the document shows where they were drawn: file, caption
FIGURES = (("fig2ab-sphere-pictures.png", "Fig. 2(a, b)"), ("fig2cf-profiles-6um.png", "Fig. 2(c-f), l_d = 6 um"),
           ("fig2cf-profiles-3um.png", "Fig. 2(c-f), l_d = 3 um"), ("fig3-theta-dot.png", "Fig. 3"), ("fig4-strain.png", "Fig. 4"),
           ("fig-zscores.png", "Agreement over the upper half, per estimate of rho_dot/rho"),
           ("fig-rho-budget.png", "The top half's rho_dot/rho between frames, from density and from velocity"),
           ("flat-velocity-order.png", "Flat geometries"))


def machine():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores" % (model, os.cpu_count() or 0)


def code_version():
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True,
                              cwd=TOOLS).stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def done_groups_of(d, sweep):
    """The groups with a done job of a sweep named in full (no prefix)."""
    return [r[0] for r in d.db.execute("SELECT DISTINCT grp FROM jobs WHERE sweep = ? AND status = 'done'", (sweep,))]


def qualitative(d, grp):
    """(statement, measured, holds) for the paper's results (docs/model.md, last section), l_d = grp."""
    out = []
    S1 = d.profile("sphere-paper", grp, 1.0, "S")
    T1 = d.profile("sphere-paper", grp, 1.0, "theta_dot")
    K = len(S1["x"])
    half = K // 2
    s_pole, s_bulk = mean_over(S1, 0, 1), mean_over(S1, half - 4, half - 1)
    out.append(("S_theta ~ 0 at the north pole (coverage 1, first two slices)", "%.3f" % s_pole, abs(s_pole) < 0.25))
    out.append(("S_theta rises with theta (slices %d-%d vs the pole)" % (half - 4, half - 1), "%.3f -> %.3f" % (s_pole, s_bulk), s_bulk > s_pole + 0.1))
    S6 = d.profile("sphere-paper", grp, 0.6, "S")
    occ = np.where(S6["n"] >= 1)[0]
    if len(occ) >= 4:
        edge = occ[-1]
        inner = float(np.max(S6["mean"][occ[:-1]]))
        out.append(("a dip of S_theta at the leading edge (coverage 0.6: edge slice vs the largest inside)", "%.3f vs %.3f" % (S6["mean"][edge], inner),
                    S6["mean"][edge] < inner))
    s_south = mean_over(S1, K - 1, K - 1)
    out.append(("+1 aster at the south pole once covered (S_theta in the last slice, coverage 1)", "%.3f" % s_south, s_south > 0.3))
    occ1 = T1["n"] > 0
    out.append(("theta_dot > 0 in every populated slice (coverage 1)", "min %.3f /h" % float(np.min(T1["mean"][occ1])), bool(np.all(T1["mean"][occ1] > 0))))
    t_in, t_out = mean_over(T1, 1, 3), mean_over(T1, half - 3, half - 1)
    out.append(("theta_dot rises with theta", "%.3f -> %.3f /h" % (t_in, t_out), t_out > t_in))
    return out + qualitative_stress(d, grp, half)


def qualitative_stress(d, grp, half):
    """qualitative's packing fraction, pressure and strain-rate statements"""
    out = []
    R6, R1 = d.profile("sphere-paper", grp, 0.6, "rho_local"), d.profile("sphere-paper", grp, 1.0, "rho_local")
    r6, r1 = mean_over(R6, 1, half - 1), mean_over(R1, 1, half - 1)
    out.append(("packing fraction ~ 1 in the bulk, rising in time (upper half, coverage 0.6 -> 1)", "%.3f -> %.3f" % (r6, r1),
                0.85 < r1 < 1.2 and r1 >= r6))
    P2, P1 = d.profile("sphere-paper", grp, 0.2, "pressure"), d.profile("sphere-paper", grp, 1.0, "pressure")
    occp = np.where(P1["n"] > 0)[0]
    pmax = int(occp[np.argmax(P1["mean"][occp])]) if len(occp) else -1
    out.append(("pressure highest at the colony centre (slice of the maximum, coverage 1)", "slice %d" % pmax, 0 <= pmax <= 2))
    out.append(("pressure grows with colony size (centre, coverage 0.2 -> 1)", "%.0f -> %.0f Pa" % (mean_over(P2, 0, 1), mean_over(P1, 0, 1)),
                mean_over(P1, 0, 1) > mean_over(P2, 0, 1)))
    G = d.profile("sphere-paper", grp, 1.0, "G_tt")
    A = d.profile("sphere-paper", grp, 1.0, "A_tt")
    g_up = float(np.mean(np.abs(G["mean"][:half]))) if len(G["mean"]) else float("nan")
    a_up = float(np.mean(np.abs(A["mean"][:half]))) if len(A["mean"]) else float("nan")
    a_lo = float(np.mean(np.abs(A["mean"][-3:]))) if len(A["mean"]) else float("nan")
    g_lo = float(np.mean(np.abs(G["mean"][-3:]))) if len(G["mean"]) else float("nan")
    out.append(("G dominates A in the upper half (mean abs(G_tt) vs abs(A_tt))", "%.3f vs %.3f /h" % (g_up, a_up), g_up > 3 * a_up))
    out.append(("A comparable to G near the south pole (last three slices, abs(A_tt) vs abs(G_tt))", "%.3f vs %.3f /h" % (a_lo, g_lo), a_lo > 0.3 * g_lo))
    return out


def table_head(L, head):
    """Appends a Markdown table's header line and its separator."""
    L.append(head)
    L.append("|" + "---|" * (head.count("|") - 1))


def head_section(d, L):
    a = d.args
    L.append("<!-- generated by tools/figures report (run by %s); do not edit by hand -->" % a.command)
    L.append("# Reproduction of \"Strain rate controls alignment in growing bacterial monolayers\"\n")
    wall = sum(x for x in (d.span(d.sweep(n))[0] for n in SWEEPS) if x == x)
    L.append("Command: `%s`. Wall time of the runs: **%.0f s** (%.1f min) on %s; report written at code %s.\n" % (
        a.command, wall, wall / 60.0, machine(), code_version()))
    L.append("Every parameter is the paper's (docs/model.md; `jobs/scenes/sphere.yaml`), with its explicit Euler step dt = 0.072 s (0.036 s for "
             "l_d = 3 um, where the paper's step is unstable: see the notes below) and its per-step noise; the noise amplitude, which the paper "
             "does not give, is colony's default eta0 = 1000 pN. Nothing was tuned to match.\n")


def growth_section(d, gs, L):
    L.append("## Measured against the paper\n")
    table_head(L, "| l_d | trials | k_g measured (1/h) | k_g, paper's formula 2 ln2 g0/(l_d + d0) | k_g, Euler-Lotka with the spread of g | k_g, paper |")
    for grp in gs:
        ld = ld_of(grp)
        kg, kse, n = d.summary("sphere-paper", grp, "k_g")
        kp = d.summary("sphere-paper", grp, "k_g_paper")[0]
        kel = d.summary("sphere-paper", grp, "k_g_euler_lotka")[0]
        L.append("| %s | %d | %.3f ± %.3f | %.3f | %.3f | %s |" % (ld, n, kg, kse, kp, kel, PAPER.get(ld, {}).get("k_g", "-")))


def rate_section(d, gs, L):
    L.append("\nrho_dot/rho three ways (docs/model.md, \"rho_dot/rho\"), each with gamma = (rho_dot/2rho)/k_g, k_eff = k_g - rho_dot/rho, "
             "and how well the density-adjusted theory with it matches the ensemble at coverage 1 over the upper half (RMS over the slices of "
             "z = (measured - predicted)/SE, SE the ensemble's standard error; 1 is agreement within it, `tools/figures zscores`):\n")
    table_head(L, "| l_d | rho_dot/rho | measured (1/h) | paper (1/h) | gamma measured | gamma, paper | k_eff (1/h) | RMS z, theta_dot | "
               "RMS z, S_theta | RMS z, eps_tt + D = E_tt | RMS z, eps_pp + D = E_pp |")
    for grp in gs:
        ld = ld_of(grp)
        kg = d.summary("sphere-paper", grp, "k_g")[0]
        pp = PAPER.get(ld, {})
        gp = pp["rho_rate"] / (2 * pp["k_g"]) if pp else float("nan")
        ag = agreement(d, grp)
        for name, col, lab, _ in DEFS:
            rr, rse, _ = d.summary("sphere-paper", grp, col)
            ga, gse, _ = d.summary("sphere-paper", grp, "%s / (2 * k_g)" % col)
            L.append("| %s | %s: %s | %.3f ± %.3f | %s | %.3f ± %.3f | %.3f | %.3f | %.1f | %.1f | %.1f | %.1f |" % (
                ld, name, lab, rr, rse, pp.get("rho_rate", "-"), ga, gse, gp, kg - rr,
                ag[name]["theta_dot"][2], ag[name]["S"][2], ag[name]["eps_tt"][2], ag[name]["eps_pp"][2]))
    L.append("\n(± is the standard error over the trials. The paper's gamma is its rho_dot/rho over 2 k_g. The z-scores leave out the "
             "uncertainty of the rate itself.)\n")


def fit_section(d, gs, L):
    for grp in gs:
        T = d.profile("sphere-paper", grp, 1.0, "theta_dot")
        Ta = d.profile("sphere-paper", grp, 1.0, "theta_dot_aw")
        kg = d.summary("sphere-paper", grp, "k_g")[0]
        cap = d.profile("sphere-paper", grp, 1.0, "rho_rate_cap")
        half = len(cap["x"]) // 2
        top = (float(cap["mean"][half - 1]), float(cap["sem"][half - 1])) if half else (float("nan"), float("nan"))
        k_fit, k_aw = fit_k(T), fit_k(Ta)
        L.append("%s: the growth constant that fits theta_dot = k tan(theta/2) over the upper half at coverage 1 is k = %.3f /h "
                 "(area-weighted slice means: %.3f /h), so the colony compresses at k_g - k = %.3f /h; the top half's area budget "
                 "from the velocities at that frame gives rho_dot/rho = %.3f ± %.3f /h.\n" % (ld_label(grp), k_fit, k_aw, kg - k_fit, top[0], top[1]))
    L.append("### Density against velocity: the top half between the paper's frames\n")
    table_head(L, "| l_d | coverages | rho_dot/rho from ln rho_top (1/h) | from the area budget, mean of the two frames (1/h) |")
    for grp in gs:
        ld = ld_of(grp)
        for a0, a1, dm, dse, fm, fse, _ in budget_check(d, grp):
            L.append("| %s | %g -> %g | %.3f ± %.3f | %.3f ± %.3f |" % (ld, a0, a1, dm, dse, fm, fse))
    L.append("")


def weighting_section(d, gs, L):
    L.append("### Per-cell and area-weighted slice means (coverage 1)\n")
    L.append("The continuum theory is about area averages; the slice tables carry both the mean over a slice's cells and the mean with each "
             "cell weighted by its area (the `_aw` columns).\n")
    table_head(L, "| l_d | theta_dot fit k, per cell / area-weighted (1/h) | G_tt + G_pp, upper half, per cell / area-weighted (1/h) | "
               "S_theta, upper half, per cell / area-weighted | south pole (last 3 slices): abs(G_tt) vs abs(A_tt), per cell | same, area-weighted |")
    for grp in gs:
        ld = ld_of(grp)
        P = {o: d.profile("sphere-paper", grp, 1.0, o) for o in ("theta_dot", "theta_dot_aw", "G_tt", "G_pp", "G_tt_aw", "G_pp_aw",
                                                                  "A_tt", "A_tt_aw", "S", "S_aw")}
        up = upper_half(P["G_tt"])
        tr = float(np.mean((P["G_tt"]["mean"] + P["G_pp"]["mean"])[up]))
        tra = float(np.mean((P["G_tt_aw"]["mean"] + P["G_pp_aw"]["mean"])[up]))
        su, sua = float(np.mean(P["S"]["mean"][up])), float(np.mean(P["S_aw"]["mean"][up]))
        g3, a3 = float(np.mean(np.abs(P["G_tt"]["mean"][-3:]))), float(np.mean(np.abs(P["A_tt"]["mean"][-3:])))
        g3a, a3a = float(np.mean(np.abs(P["G_tt_aw"]["mean"][-3:]))), float(np.mean(np.abs(P["A_tt_aw"]["mean"][-3:])))
        L.append("| %s | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f vs %.3f | %.3f vs %.3f |" % (
            ld, fit_k(P["theta_dot"]), fit_k(P["theta_dot_aw"]), tr, tra, su, sua, g3, a3, g3a, a3a))
    L.append("")


def wall_section(d, L):
    a = d.args
    L.append("## Wall time\n")
    L.append("Per sweep, from its first job's start to its last job's end (the jobs table), on %s with %s workers:\n" % (machine(), a.jobs))
    table_head(L, "| sweep | jobs | at the paper's step (s) | with the recommended setting (s) | setting |")
    tot_p = tot_f = 0.0
    for name in SWEEPS:
        wp, nj = d.span(d.sweep(name))
        if not nj:
            continue
        wf, nf = d.span(a.compare_prefix + name) if a.compare_prefix else (float("nan"), 0)
        tot_p += wp if wp == wp else 0.0
        tot_f += wf if nf else (wp if wp == wp else 0.0)
        L.append("| %s | %d | %.0f | %s | %s |" % (name, nj, wp, ("%.0f" % wf) if nf else "(same run)",
                                                  d.setting(a.compare_prefix + name) if nf else "the paper's: euler, dt 0.072 s, per-step noise"))
    L.append("| **all** | | **%.0f** (%.1f min) | **%.0f** (%.1f min) | |\n" % (tot_p, tot_p / 60, tot_f, tot_f / 60))
    if a.compare_prefix:
        for name in ("flat-unconfined",):
            gp, gf = d.groups(name), done_groups_of(d, a.compare_prefix + name)
            if gp and gf:
                kp = d.summary(name, gp[0], "k_g")
                saved = d.prefix
                d.prefix = a.compare_prefix
                kf = d.summary(name, gf[0], "k_g")
                d.prefix = saved
                L.append("%s: k_g %.3f ± %.3f /h at the paper's step, %.3f ± %.3f /h with the recommended setting.\n" % (name, kp[0], kp[1], kf[0], kf[1]))


def claims_section(d, gs, L):
    L.append("## What the paper reports, checked on our ensembles (docs/model.md, last section)\n")
    for grp in gs:
        L.append("### %s\n" % ld_label(grp))
        table_head(L, "| statement | measured | holds |")
        for st, val, ok in qualitative(d, grp):
            L.append("| %s | %s | %s |" % (st, val, "yes" if ok else "**no**"))
        L.append("")
    if len(gs) == 2:
        s6 = d.profile("sphere-paper", gs[0], 1.0, "S")
        s3 = d.profile("sphere-paper", gs[1], 1.0, "S")
        n = min(len(s6["mean"]), len(s3["mean"])) // 2
        diff = float(np.max(np.abs(s6["mean"][:n] - s3["mean"][:n]))) if n else float("nan")
        L.append("l_d 6 -> 3: largest difference of the S_theta profiles over the upper half at coverage 1: %.3f.\n" % diff)


def sensitivity_section(d, L):
    sens = done_groups_of(d, d.sweep("sensitivity"))
    if not sens:
        return
    L.append("## The free parameters (`jobs/sensitivity.yaml`, l_d = 6 um, 6 seeds each)\n")
    table_head(L, "| setting | trials | k_g (1/h) | rho_dot/rho, bulk (1/h) | gamma, bulk | rho_dot/rho, paper (1/h) | rho_dot/rho, flux (1/h) | "
               "S_theta, upper half, coverage 1 | largest overlap (um) |")
    for grp in sens:
        p = json.loads(grp)
        name = ", ".join("%s %s" % (k.split(".")[-2] + "." + k.split(".")[-1], v) for k, v in p.items() if k.startswith("effects.")) or "-"
        kg, kse, n = d.summary("sensitivity", grp, "k_g")
        rr, rse, _ = d.summary("sensitivity", grp, "rho_rate_bulk")
        ga, gse, _ = d.summary("sensitivity", grp, "gamma")
        rp, rpse, _ = d.summary("sensitivity", grp, "rho_rate_paper")
        rf, rfse, _ = d.summary("sensitivity", grp, "rho_rate_flux")
        ov = d.db.execute("SELECT max(s.max_overlap) FROM summaries s JOIN jobs j ON j.id = s.job WHERE j.sweep = ? AND j.grp = ?",
                          (d.sweep("sensitivity"), grp)).fetchone()[0] or float("nan")
        S = d.profile("sensitivity", grp, 1.0, "S")
        L.append("| %s | %d | %.3f ± %.3f | %.3f ± %.3f | %.3f ± %.3f | %.3f ± %.3f | %.3f ± %.3f | %.3f | %.3f |" % (
            name, n, kg, kse, rr, rse, ga, gse, rp, rpse, rf, rfse, mean_over(S, 0, len(S["x"]) // 2 - 1), ov))
    L.append("")


def flat_section(d, L):
    L.append("## Flat geometries (Fig. 1), which the paper does not simulate\n")
    for sweep, geom in (("flat-unconfined", "unconfined"), ("flat-channel", "channel"), ("flat-inward", "inward")):
        for grp in d.groups(sweep):
            frames = flat_frames(d, sweep, grp)
            kg = d.summary(sweep, grp, "k_g")
            S = [d.profile(sweep, grp, t, "S") for t in frames]
            occ = [p["mean"][p["n"] > 0] for p in S]
            allS = np.concatenate(occ) if occ else np.array([])
            L.append("- %s (%d trials, frames %s): k_g %.3f /h; S over the bins: mean %.3f, range %.3f .. %.3f." % (
                geom, kg[2], ", ".join("%g" % t for t in frames), kg[0], float(np.mean(allS)) if len(allS) else float("nan"),
                float(np.min(allS)) if len(allS) else float("nan"), float(np.max(allS)) if len(allS) else float("nan")))
    L.append("")


def notes_title(path):
    """The first heading of the notes file, or "Notes" where it has none."""
    for line in open(path):
        if line.startswith("#"):
            return line.strip("#").strip()
    return "Notes"


KEPT_BEGIN, KEPT_END = "<!-- begin kept: ", "<!-- end kept: "


def kept_blocks(path):
    """The blocks of the document at path that other tools or people wrote
    (between "<!-- begin kept: NAME -->" and "<!-- end kept: NAME -->"), kept
    when the document is written anew."""
    if not os.path.exists(path):
        return []
    out, doc = [], open(path).read()
    while KEPT_BEGIN in doc:
        start = doc.index(KEPT_BEGIN)
        name = doc[start + len(KEPT_BEGIN):].split(" -->", 1)[0]
        end_marker = "%s%s -->" % (KEPT_END, name)
        if end_marker not in doc[start:]:
            break
        end = doc.index(end_marker, start) + len(end_marker)
        out.append(doc[start:end] + "\n")
        doc = doc[end:]
    return out


def closing_sections(d, L):
    """The figures that were drawn, the kept blocks, the commands, and the link to the notes."""
    a = d.args
    here = os.path.dirname(os.path.abspath(a.doc))
    rel = os.path.relpath(d.out, here)
    L.append("## Figures\n")
    for f, cap in FIGURES:
        if os.path.exists(os.path.join(d.out, f)):
            L.append("%s:\n\n![%s](%s/%s)\n" % (cap, cap, rel, f))
    L.extend(kept_blocks(a.doc))
    L.append("## Commands\n")
    L.append("```\n%s\n/usr/bin/python3 tools/figures all --db %s --out %s\n```\n" % (a.command, a.db, d.out))
    if a.notes:
        notes = os.path.relpath(os.path.abspath(a.notes), here)
        L.append("## %s\n" % notes_title(a.notes))
        L.append("Written by hand after the run: [%s](%s).\n" % (os.path.basename(a.notes), notes))


def fig_report(d):
    """Writes the reproduction document to d.args.doc (through a temporary
    file, so a failed report leaves the old one)."""
    gs = sphere_groups(d)
    L = []
    head_section(d, L)
    growth_section(d, gs, L)
    rate_section(d, gs, L)
    fit_section(d, gs, L)
    weighting_section(d, gs, L)
    wall_section(d, L)
    claims_section(d, gs, L)
    sensitivity_section(d, L)
    flat_section(d, L)
    closing_sections(d, L)
    tmp = d.args.doc + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(tmp, d.args.doc)
    panel("report", 1)
