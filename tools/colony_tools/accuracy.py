"""accuracy-report: the accuracy-cost study's tables and plots (docs/accuracy.md).

Reads a colony database holding the sweeps jobs/accuracy.yaml (paper sphere),
jobs/accuracy-flat.yaml (free flat colony) and jobs/accuracy-convergence.yaml
(deterministic), and the result files its jobs wrote; aggregates them (colony
aggregate); writes docs/accuracy.md's generated part (between its markers) and the plots.

  tools/accuracy-report --db study.db [--colony build/colony] [--out docs]

Ensemble comparison. For each setting and each profile (S, velocity, local
packing fraction, per slice at the comparison frame) and for rho_dot/rho:
  max |z|, z_k = (mean_k - ref_k) / sem_ref_k  (in units of the
           reference's standard error), the largest over the slices;
  T        the mean over slices of (mean_k - ref_k)^2 / (se_k^2 + se_ref_k^2);
  p        the permutation p-value of T: the fraction of 2,000 random
           exchanges of runs between the two ensembles that give a T at least
           as large (exact whatever the slices' correlation or distribution).
A setting "cannot be told apart" from the reference when every profile's p is
at least 0.05/3 (three profiles, Bonferroni) and |z(rho_dot/rho)| < 2 with the
combined standard error. The control (the reference scheme on other seeds)
shows what chance alone gives.
Uses only Debian's python3-matplotlib, python3-numpy, python3-h5py.
"""
import argparse
import json
import math
import os
import sqlite3
import sys

import h5py
import numpy as np

from . import TOOLS, data, ensemble_cost
from .plot import plt


def chi2_sf(x, k):
    """P(chi2_k > x), by the regularised upper incomplete gamma function."""
    if k <= 0:
        return float("nan")
    a, x = k / 2.0, x / 2.0
    if x <= 0:
        return 1.0
    if x < a + 1:  # series for the lower function
        term = total = 1.0 / a
        n = a
        while abs(term) > 1e-15 * abs(total):
            n += 1
            term *= x / n
            total += term
        return max(0.0, 1.0 - total * math.exp(-x + a * math.log(x) - math.lgamma(a)))
    # continued fraction for the upper function (Lentz)
    b, c, d = x + 1 - a, 1e300, 1.0 / (x + 1 - a)
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1.0 / d
        h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return h * math.exp(-x + a * math.log(x) - math.lgamma(a))


def seconds(q):
    """'2e-05 h' -> '0.072 s'"""
    v, unit = q.split()
    return "%.4g s" % (float(v) * {"h": 3600.0, "s": 1.0, "min": 60.0}[unit])


def label_of(grp):
    p = json.loads(grp)
    name = p.get("name")
    m = p.get("integrator.method", "euler")
    bits = [m]
    for k in ("integrator.dt", "integrator.tolerance", "integrator.safety"):
        if k in p and not (m in ("adaptive", "euler_stable") and k == "integrator.dt"):
            bits.append("%s %s" % (k.split(".")[1], seconds(p[k]) if k == "integrator.dt" else p[k]))
    if name in ("reference", "control"):
        return "%s (%s)" % (name, " ".join(bits))
    return " ".join(bits)


def groups(db, sweep):
    """grp -> dict of job statistics, in submission order."""
    out = {}
    for grp, status, steps, wall, rho, stab, ovl, dtlo, dthi, rej in db.execute(
            "SELECT j.grp, j.status, s.steps, s.wall_s, s.rho_rate, s.stability, s.max_overlap, s.dt_min, s.dt_max, s.rejected "
            "FROM jobs j LEFT JOIN summaries s ON s.job = j.id WHERE j.sweep = ? ORDER BY j.id", (sweep,)):
        g = out.setdefault(grp, {"label": label_of(grp), "done": 0, "failed": 0, "steps": [], "wall": [], "rho": [], "stab": [],
                                 "overlap": [], "dtlo": [], "dthi": [], "rejected": [], "errors": []})
        if status == "done":
            g["done"] += 1
            g["steps"].append(steps)
            g["wall"].append(wall)
            if rho is not None:
                g["rho"].append(rho)
            g["stab"].append(stab or 0.0)
            g["overlap"].append(ovl or 0.0)
            g["dtlo"].append(dtlo or 0.0)
            g["dthi"].append(dthi or 0.0)
            g["rejected"].append(rej or 0)
        elif status == "failed":
            g["failed"] += 1
    for grp, err in db.execute("SELECT grp, error FROM jobs WHERE sweep = ? AND status = 'failed'", (sweep,)):
        out[grp]["errors"].append(err)
    return out


def job_slices(db, sweep, grp, target, obs):
    """job -> {slice: value} at the comparison frame, from slice_stats."""
    out = {}
    for job, sl, v, n in db.execute("SELECT ss.job, ss.slice, ss.value, ss.n FROM slice_stats ss JOIN jobs j ON j.id = ss.job "
                                    "WHERE j.sweep = ? AND j.grp = ? AND j.status = 'done' AND ss.observable = ? AND abs(ss.target - ?) < 1e-9",
                                    (sweep, grp, obs, target)):
        if n > 0:
            out.setdefault(job, {})[sl] = v
    return out


def permutation_p(a, b, rounds=2000, seed=1):
    """p-value of T = sum over slices of (mean_a - mean_b)^2 / (se_a^2 + se_b^2)
    under exchanging the two groups' runs (exact in distribution whatever the
    slices' correlation or the values' law); slices every run populates."""
    if len(a) < 2 or len(b) < 2:
        return float("nan"), float("nan")
    slices = sorted(set.intersection(*[set(d) for d in list(a.values()) + list(b.values())]))
    if not slices:
        return float("nan"), float("nan")
    X = np.array([[d[k] for k in slices] for d in list(a.values()) + list(b.values())])
    na = len(a)

    def stat(idx):
        A, B = X[idx[:na]], X[idx[na:]]
        va = A.var(axis=0, ddof=1) / len(A) + B.var(axis=0, ddof=1) / len(B)
        va[va <= 0] = np.inf
        return float(np.sum((A.mean(axis=0) - B.mean(axis=0)) ** 2 / va))

    rng = np.random.default_rng(seed)
    idx = np.arange(len(X))
    t0 = stat(idx)
    hits = sum(stat(rng.permutation(idx)) >= t0 for _ in range(rounds))
    return t0 / len(slices), (hits + 1.0) / (rounds + 1.0)


def compare(p, ref):
    """max |z| (reference SE), chi2/dof (combined SE), p-value, over common slices with data."""
    common = sorted(set(p["slice"]) & set(ref["slice"]))
    zs, chi = [], 0.0
    for s in common:
        i, j = p["slice"].index(s), ref["slice"].index(s)
        if p["seeds"][i] < 2 or ref["seeds"][j] < 2 or not (ref["sem"][j] > 0):
            continue
        d = p["mean"][i] - ref["mean"][j]
        zs.append(d / ref["sem"][j])
        chi += d * d / (ref["sem"][j] ** 2 + p["sem"][i] ** 2)
    if not zs:
        return float("nan"), float("nan"), float("nan"), 0
    return max(abs(z) for z in zs), chi / len(zs), chi2_sf(chi, len(zs)), len(zs)


def mean_sem(v):
    v = np.array(v, dtype=float)
    if len(v) < 2:
        return (float(v[0]) if len(v) else float("nan")), float("nan")
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v)))


def setting_row(db, sweep, target, observables, gs, grp, ref_grp, ref):
    """One setting's row of the ensemble table: its runs, steps and wall time
    against the reference's, its profiles' and rho_dot/rho's comparison with
    the reference, and whether it cannot be told apart (same) and may be
    recommended (usable)."""
    g, rg = gs[grp], gs[ref_grp]
    row = {"label": g["label"], "done": g["done"], "failed": g["failed"], "errors": g["errors"]}
    if not g["done"]:
        return row
    rho_ref = mean_sem(rg["rho"])
    row["steps"] = np.mean(g["steps"])
    row["wall"] = np.mean(g["wall"])
    row["fewer"] = np.mean(rg["steps"]) / row["steps"]
    row["speedup"] = np.mean(rg["wall"]) / row["wall"]
    row["stab"] = max(g["stab"])
    row["overlap"] = max(g["overlap"])
    row["dt"] = (min(g["dtlo"]) * 3600, max(g["dthi"]) * 3600)
    pr = data.profiles(db, sweep, grp, target, observables)
    row["cmp"] = {}
    for o in observables:
        z, c2, _, n = compare(pr[o], ref[o])
        t, pp = permutation_p(job_slices(db, sweep, grp, target, o), job_slices(db, sweep, ref_grp, target, o))
        row["cmp"][o] = (z, t, pp, n)
    rm, rs = mean_sem(g["rho"])
    if g["rho"] and rho_ref[1] == rho_ref[1]:
        row["rho"] = (rm, rs, (rm - rho_ref[0]) / rho_ref[1], (rm - rho_ref[0]) / math.hypot(rho_ref[1], rs if rs == rs else 0))
    worst_p = min(c[2] for c in row["cmp"].values())
    rho_ok = "rho" not in row or abs(row["rho"][3]) < 2
    # three profiles: each must pass at 0.05 / 3 (Bonferroni)
    row["same"] = grp == ref_grp or (worst_p >= 0.05 / len(observables) and rho_ok)
    # a setting that lost runs to the guards is not one to recommend
    row["usable"] = row["same"] and g["failed"] == 0 and json.loads(grp).get("name") != "control"
    row["worst_z"] = max(c[0] for c in row["cmp"].values()) if grp != ref_grp else 0.0
    row["worst_t"] = max(c[1] for c in row["cmp"].values()) if grp != ref_grp else 0.0
    return row


def table_line(r, observables):
    """A setting's line of the ensemble table."""
    if not r["done"]:
        return "| %s | 0 done, %d failed | | | | | | | |%s | | no: %s |" % (r["label"], r["failed"], " |" * len(observables),
                                                                          (r["errors"][0] if r["errors"] else "")[:160].replace("|", "/"))
    line = "| %s | %d%s | %.0f | %.2f | %.2f | %.2f | %.3g..%.3g | %.2f | %.3f |" % (
        r["label"], r["done"], (" (+%d failed)" % r["failed"]) if r["failed"] else "", r["steps"], r["fewer"], r["wall"], r["speedup"],
        r["dt"][0], r["dt"][1], r["stab"], r["overlap"])
    for o in observables:
        z, c2, p, n = r["cmp"][o]
        line += " %.2f / %.2f / %.3f |" % (z, c2, p) if n else " - |"
    if "rho" in r:
        line += " %.3f ± %.3f (%.2f) |" % (r["rho"][0], r["rho"][1], r["rho"][2])
    else:
        line += " - |"
    line += " %s |" % ("yes" if r["same"] else "no") if not (r["same"] and r["failed"]) else " yes, but %d run(s) failed |" % r["failed"]
    return line


def pareto_plot(rows, title, figpath):
    """Each setting's worst profile T against its wall time per run,
    coloured by the verdict."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for r in rows:
        if not r["done"]:
            continue
        colour = "tab:orange" if r["same"] and r["failed"] else ("tab:green" if r["same"] else "tab:red")
        w, c2, lab = r["wall"], r["worst_t"], r["label"]
        ax.scatter([w], [max(c2, 1e-2)], color=colour, zorder=3)
        ax.annotate(lab, (w, max(c2, 1e-2)), fontsize=6.5, xytext=(3, 3), textcoords="offset points")
    ax.axhline(1.0, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("wall time per run (s, one core)")
    ax.set_ylabel("worst profile T (mean squared z) against the reference")
    ax.set_yscale("log")
    ax.set_title(title + "\ngreen: cannot be told apart; orange: nor, but runs failed; red: differs", fontsize=8)
    fig.tight_layout()
    fig.savefig(figpath, dpi=130)
    plt.close(fig)


def ensemble_section(db, sweep, target, observables, title, figpath, out):
    """The table and Pareto plot of one ensemble sweep, appended to out;
    returns the cheapest usable setting's row and every row (None without
    the sweep)."""
    gs = groups(db, sweep)
    if not gs:
        return None
    ref_grp = next(g for g in gs if json.loads(g).get("name") == "reference")
    ref = data.profiles(db, sweep, ref_grp, target, observables)
    rows = [setting_row(db, sweep, target, observables, gs, grp, ref_grp, ref) for grp in gs]
    out.append("### %s\n" % title)
    out.append("Comparison frame: %s. Reference: %s, %d runs, %.0f steps and %.2f s each on average.\n" %
               (("coverage %g" % target) if target <= 2 else ("t = %g h" % target), gs[ref_grp]["label"], gs[ref_grp]["done"],
                np.mean(gs[ref_grp]["steps"]), np.mean(gs[ref_grp]["wall"])))
    head = "| setting | runs | steps | fewer steps | wall s | speed-up | dt range s | stability | max overlap um |"
    for o in observables:
        head += " %s max\\|z\\| / T / p |" % o
    head += " rho_dot/rho (z) | same? |"
    out.append(head)
    out.append("|" + "---|" * (head.count("|") - 1))
    out.extend(table_line(r, observables) for r in rows)
    out.append("")
    fails = [r for r in rows if r["failed"]]
    for r in fails:
        out.append("- %s: %d run(s) stopped by the guards, e.g. `%s`" % (r["label"], r["failed"], (r["errors"][0] or "")[:300]))
    if fails:
        out.append("")
    pareto_plot(rows, title, figpath)
    out.append("![Pareto: %s](%s)\n" % (title, os.path.basename(figpath)))
    cheapest = min((r for r in rows if r.get("done") and r.get("usable")), key=lambda r: r["wall"])
    return cheapest, rows


def final_states(path):
    with h5py.File(path, "r") as f:
        p = f["particles/cells"]
        ids = p["id/value"][-1]
        x = p["position/value"][-1]
        u = p["axis/value"][-1]
        ln = p["length/value"][-1]
    order = np.argsort(ids)
    return ids[order], x[order], u[order], ln[order]


def convergence_section(db, out, figpath):
    jobs = db.execute("SELECT j.grp, j.result, s.steps, s.wall_s FROM jobs j JOIN summaries s ON s.job = j.id "
                      "WHERE j.sweep = 'accuracy-convergence' AND j.status = 'done'").fetchall()
    if not jobs:
        return None
    ref = next(j for j in jobs if json.loads(j[0]).get("name") == "reference")
    rid, rx, ru, rl = final_states(data.run_path(db, ref[1]))
    series = {}
    for grp, result, steps, wall in jobs:
        if grp == ref[0]:
            continue
        p = json.loads(grp)
        m = p["integrator.method"]
        ids, x, u, ln = final_states(data.run_path(db, result))
        if not np.array_equal(ids, rid):
            continue
        err = np.max(np.linalg.norm(x - rx, axis=1) + 0.5 * rl * np.linalg.norm(u - ru, axis=1))
        if m in ("euler", "heun", "implicit"):
            knob = float(seconds(p["integrator.dt"]).split()[0])
        elif m == "adaptive":
            knob = float(p["integrator.tolerance"].split()[0])
        else:
            knob = float(p["integrator.safety"])
        series.setdefault(m, []).append((knob, err, steps, wall))
    out.append("### 1. Deterministic convergence\n")
    out.append("Scene `jobs/scenes/convergence.yaml` (30 growing cells packed in a disc, no noise, no division), final state at "
               "t = 0.3 h against Heun at 0.0009 s. Error: the largest over cells of |x - x_ref| + (l/2)|u - u_ref|.\n")
    out.append("| method | setting | steps | wall s | error um |")
    out.append("|---|---|---|---|---|")
    orders = {}
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    for m in ("euler", "heun", "implicit", "euler_stable", "adaptive"):
        pts = sorted(series.get(m, []))
        unit = {"euler": "dt %g s", "heun": "dt %g s", "implicit": "dt %g s", "adaptive": "tolerance %g um", "euler_stable": "safety %g"}[m]
        for knob, err, steps, wall in pts:
            out.append("| %s | %s | %d | %.3f | %.3e |" % (m, unit % knob, steps, wall, err))
        good = [(k, e) for k, e, _, _ in pts if e > 0]
        if len(good) >= 2:
            lx, ly = np.log([k for k, _ in good]), np.log([e for _, e in good])
            orders[m] = float(np.polyfit(lx, ly, 1)[0])
        a = ax[0] if m in ("euler", "heun", "implicit") else ax[1]
        a.loglog([k for k, _, _, _ in pts], [max(e, 1e-16) for _, e, _, _ in pts], "o-", label=m)
    ax[0].set_xlabel("dt (s)")
    ax[1].set_xlabel("tolerance (um) / safety")
    for a in ax:
        a.set_ylabel("final-state error (um)")
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figpath, dpi=130)
    plt.close(fig)
    out.append("")
    out.append("Fitted orders (slope of log error against log dt, tolerance or safety): " +
               ", ".join("%s %.3f" % (m, o) for m, o in orders.items()) + ".\n")
    out.append("![convergence](%s)\n" % os.path.basename(figpath))
    return orders


# the ensemble studies: key, sweep, comparison frame, profiles compared, title, plot
ENSEMBLES = (("sphere", "accuracy", 1.0, ["S", "theta_dot", "rho_local"], "Paper sphere (R = 14 um, l_d = 6 um), coverage 1.0",
              "accuracy-sphere.png"),
             ("flat", "accuracy-flat", 11.0, ["S", "v_r", "rho_local"], "Free flat colony, t = 11 h", "accuracy-flat.png"))


def replace_between(path, begin, end, lines):
    """The text between the markers begin and end of the file at path replaced by lines; 1 when the markers are missing."""
    text = open(path).read()
    if begin not in text or end not in text:
        print("accuracy-report: %s lacks the markers %s ... %s" % (path, begin, end), file=sys.stderr)
        return 1
    head, rest = text.split(begin, 1)
    tail = rest.split(end, 1)[1]
    with open(path + ".tmp", "w") as f:
        f.write(head + begin + "\n" + "\n".join(lines) + "\n" + end + tail)
    os.replace(path + ".tmp", path)
    return 0


def write_ensemble_cost(a):
    """Section 4 of docs/accuracy.md, between its own markers."""
    sweeps = ["accuracy"] + [s for (s,) in sqlite3.connect("file:%s?mode=ro" % a.db, uri=True).execute(
        "SELECT DISTINCT sweep FROM precision_groups WHERE sweep LIKE 'sphere-precision-%'")]
    data.aggregate(a.colony, a.db, sweeps)
    db = data.connect(a.db)
    out = ["(Generated by `tools/accuracy-report --ensemble-cost --db %s`; do not edit this part by hand.)\n" %
           os.path.basename(a.db)]
    if not ensemble_cost.section(db, label_of, out):
        print("accuracy-report: %s holds no sweep accuracy or no sphere-precision-* sweep" % a.db, file=sys.stderr)
        return 1
    path = os.path.join(a.out, "accuracy.md")
    rc = replace_between(path, "<!-- begin generated by tools/accuracy-report --ensemble-cost -->",
                         "<!-- end generated: ensemble cost -->", out)
    if not rc:
        print("wrote section 4 of %s" % path)
    return rc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--db", required=True)
    ap.add_argument("--colony", default=os.path.join(TOOLS, "..", "build", "colony"))
    ap.add_argument("--out", default=os.path.join(TOOLS, "..", "docs"))
    ap.add_argument("--ensemble-cost", action="store_true",
                    help="write only section 4 (step bias and ensemble error side by side) from the sweeps accuracy "
                         "and sphere-precision-*")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.ensemble_cost:
        return write_ensemble_cost(a)
    data.aggregate(a.colony, a.db, ("accuracy", "accuracy-flat"))
    db = data.connect(a.db)
    out = ["(Generated by `tools/accuracy-report --db %s`; do not edit this part by hand.)\n" % os.path.basename(a.db)]
    convergence_section(db, out, os.path.join(a.out, "accuracy-convergence.png"))
    out.append("### 2. Ensembles\n")
    best = {}
    for key, sweep, target, observables, title, plot in ENSEMBLES:
        r = ensemble_section(db, sweep, target, observables, title, os.path.join(a.out, plot), out)
        if r:
            best[key] = r[0]
    out.append("### 3. Cheapest setting that cannot be told apart from the reference\n")
    out.append("Among the settings whose every run finished and whose profiles and rho_dot/rho pass the comparison, the one with the "
               "smallest mean wall time per run (wall times on this machine vary by 10-25% from run to run; steps do not):\n")
    for k, v in best.items():
        out.append("- %s: **%s**: %.2f s per run (%.2fx the reference's speed), %.2fx fewer steps than the reference." % (
            k, v["label"], v["wall"], v["speedup"], v["fewer"]))
    out.append("")
    # the generated part replaces what lies between the markers in
    # docs/accuracy.md; the hand-written rest is kept
    path = os.path.join(a.out, "accuracy.md")
    begin, end = "<!-- begin generated by tools/accuracy-report -->", "<!-- end generated -->"
    if not os.path.exists(path):
        with open(path, "w") as f:
            f.write("# Accuracy and cost of the integrators\n\n%s\n%s\n" % (begin, end))
    if replace_between(path, begin, end, out):
        return 1
    print("wrote %s and its plots" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
