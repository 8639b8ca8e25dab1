"""ensemble_cost: the two halves of what accuracy costs, side by side, for the
paper's sphere (docs/accuracy.md, section 4): the standard error of S per
slice against seeds and CPU time (from the precision sweeps
jobs/sphere-precision-*.yaml), the step-size bias of each faster setting of
the accuracy study (sweep accuracy), and the cheapest (setting, seeds) that
meets a total error sqrt(bias^2 + SE^2) <= E.

Debian's python3-numpy only (through data.py).
"""
import json
import math

import numpy as np

from . import data

FRAME = 1.0  # coverage
OBS = "S"
TOTALS = (0.02, 0.03, 0.05)
SEEDS = (8, 16, 32, 48, 64, 128, 256)


def upper_half(db, sweep):
    """The upper half's slice indices of the sweep's scene (analysis.slices, θ < 90°)."""
    scene = json.loads(db.execute("SELECT j.scene FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep = ? LIMIT 1",
                                  (sweep,)).fetchone()[0])
    k = int(scene["analysis"]["slices"])
    return list(range(k // 2))


def ensemble(db, sweep, grp=None):
    """slice -> (mean, std, sem, seeds) of S at coverage 1 over the sweep's group."""
    q = ("SELECT slice, mean, std, sem, seeds FROM ensembles WHERE sweep = ? AND observable = ? AND " + data.SAME_TARGET +
         (" AND grp = ?" if grp else "") + " ORDER BY slice")
    args = (sweep, OBS, FRAME) + ((grp,) if grp else ())
    return {r[0]: r[1:] for r in db.execute(q, args)}


def cpu_per_run(db, sweep, grp=None):
    """Mean CPU seconds of the attempt that finished each done job (summaries.attempt_s)."""
    q = ("SELECT avg(s.attempt_s), count(*) FROM sweep_jobs m JOIN jobs j ON j.id = m.job JOIN summaries s ON s.job = j.id "
         "WHERE m.sweep = ? AND j.status = 'done'" + (" AND m.grp = ?" if grp else ""))
    return db.execute(q, (sweep,) + ((grp,) if grp else ())).fetchone()


def precision_choices(db):
    """(sweep, target e, seeds, reason) of each precision sweep of the paper's sphere."""
    out = []
    for sweep, target, seeds, reason in db.execute(
            "SELECT sweep, target, seeds, reason FROM precision_groups WHERE sweep LIKE 'sphere-precision-%' ORDER BY sweep"):
        out.append((sweep, json.loads(target)["standard_error"], seeds, reason))
    return out


def section(db, label_of, out):
    """Appends section 4 to out (a list of lines); False when the database lacks its sweeps."""
    choices = precision_choices(db)
    if not choices or not db.execute("SELECT 1 FROM ensembles WHERE sweep = 'accuracy' LIMIT 1").fetchone():
        return False
    big = max(choices, key=lambda c: c[2] or 0)[0]  # the sweep with the most seeds: the spread's best estimate
    half = upper_half(db, big)
    ens = ensemble(db, big)
    cpu, runs = cpu_per_run(db, big)
    out.append("### 4. Step bias and ensemble error, side by side (paper sphere, S at coverage 1, upper half)\n")
    out.append("Ensemble half: the spread of S between seeds (sample standard deviation s over the %d seeds of `%s`, "
               "the paper's scene) and the standard error s/sqrt(n) it gives at n seeds; one trial costs %.1f s of CPU on "
               "average here (%d trials), so n seeds cost n times that.\n" % (ens[half[0]][3], big, cpu, runs))
    head = "| slice | s |" + "".join(" SE at %d |" % n for n in SEEDS)
    out.append(head)
    out.append("|" + "---|" * (2 + len(SEEDS)))
    for k in half:
        m, s, sem, n = ens[k]
        out.append("| %d | %.3f |" % (k, s) + "".join(" %.3f |" % (s / math.sqrt(n_)) for n_ in SEEDS))
    out.append("| CPU | |" + "".join(" %.0f min |" % (n_ * cpu / 60) for n_ in SEEDS))
    out.append("")
    out.append("What a precision target chose (pilot of 8, the rule of docs/sweeps.md), against the paper's 48 seeds "
               "(%.0f CPU min):\n" % (48 * cpu / 60))
    for sweep, e, seeds, reason in choices:
        out.append("- `%s` (S ± %g in every upper slice): **%d seeds**, %.0f CPU min; %s." % (sweep, e, seeds, seeds * cpu / 60, reason))
    out.append("")
    # step-size bias: each accuracy setting's mean against the reference's, per upper slice
    groups = [g for (g,) in db.execute("SELECT DISTINCT grp FROM ensembles WHERE sweep = 'accuracy' ORDER BY grp")]
    ref = next((g for g in groups if json.loads(g).get("name") == "reference"), None)
    if ref is None:
        return True
    r = ensemble(db, "accuracy", ref)
    s_max = max(ens[k][1] for k in half)
    out.append("Step half: the bias of each faster setting of the accuracy study (12 seeds each, white noise) against its "
               "reference, at the worst upper slice: b = mean - mean_ref, with its standard error; the bias is bounded above by "
               "|b| + 1.96 SE(b). A setting meets a total error E with n seeds when bound² + s²/n <= E², s the largest spread "
               "above (%.3f): n = s²/(E² - bound²); where the bound reaches E, no number of seeds does.\n" % s_max)
    out.append("| setting | runs | CPU s per run | b at the worst slice | bound |" +
               "".join(" seeds, CPU for E = %g |" % e for e in TOTALS))
    out.append("|" + "---|" * (5 + len(TOTALS)))
    best = {e: None for e in TOTALS}
    for g in groups:
        ge = ensemble(db, "accuracy", g)
        c, nruns = cpu_per_run(db, "accuracy", g)
        if not nruns or c is None:
            continue
        worst, bound = (0.0, 0.0, 0), 0.0
        if g != ref:
            for k in half:
                if k not in ge or k not in r:
                    continue
                b = ge[k][0] - r[k][0]
                se = math.hypot(ge[k][2], r[k][2])
                if abs(b) + 1.96 * se > bound:
                    bound, worst = abs(b) + 1.96 * se, (b, se, k)
        cells = []
        for e in TOTALS:
            if bound >= e:
                cells.append(" — |")
                continue
            n = max(2, math.ceil(s_max ** 2 / (e ** 2 - bound ** 2)))
            cells.append(" %d, %.0f min |" % (n, n * c / 60))
            if best[e] is None or n * c < best[e][1]:
                best[e] = (label_of(g), n * c, n)
        bias = "0 (the reference)" if g == ref else "%+.3f ± %.3f (slice %d)" % worst
        out.append("| %s | %d | %.1f | %s | %.3f |" % (label_of(g), nruns, c, bias, bound) + "".join(cells))
    out.append("")
    for e in TOTALS:
        if best[e]:
            out.append("- total error ± %g: cheapest **%s** with %d seeds, %.0f CPU min." % (e, best[e][0], best[e][2], best[e][1] / 60))
    runs_per_setting = min(cpu_per_run(db, "accuracy", g)[1] or 0 for g in groups)
    resolve = 1.96 * math.sqrt(2) * s_max / math.sqrt(max(runs_per_setting, 2))
    if all(best[e] is None or best[e][0] == label_of(ref) for e in TOTALS):
        out.append("\nWith %d seeds per setting, a bias can be bounded only to about ±%.2f in S (1.96 standard errors of a "
                   "difference of two such ensembles), far above the totals asked for: no faster setting can be shown to "
                   "meet them, and the reference step with the seeds above is the one choice known to. Showing that a "
                   "faster step stays within ±E needs an accuracy study whose ensembles are themselves precise to well "
                   "below E.\n" % (runs_per_setting, resolve))
    return True
