"""figures: the paper's figures, and the flat geometries', from a colony database.

  tools/figures FIGURE --db colony.db [--out docs/figures] [--colony build/colony]

FIGURE is one of
  sphere-pictures  Fig. 2(a, b): the colony on the sphere at coverage 0.2, 0.6
                   and 1 seen from +x, and the south pole from -z at coverage 1;
                   capsules at half their true diameter, coloured by S_theta,
                   drawn back to front
  sphere-profiles  Fig. 2(c-f): theta_dot, local packing fraction, pressure and
                   S_theta against theta at the five coverages, with
                   standard-deviation bands over the trials
  theta-dot        Fig. 3: theta_dot at coverage 1 (per-cell and area-weighted
                   slice means) against the incompressible prediction and the
                   density-adjusted one from each estimate of rho_dot/rho
                   (bulk, paper, flux: docs/model.md)
  strain           Fig. 4(a-f): <eps> + D against E for each estimate, G against
                   A (per-cell and area-weighted), and S_theta against each
                   estimate's prediction (standard-error bars), l_d = 6 and 3
  flat             velocity against k r/2, k x, -k(R^2 - r^2)/2r, and the order
                   profile, for the unconfined, channel and inward sweeps
  all              every figure above
  budget           the top half's rho_dot/rho between consecutive frames from
                   its packing fraction and from the velocities (area budget)
  zscores          the agreement of measurement and theory over the upper half
                   at coverage 1, per estimate of rho_dot/rho, in standard errors
  report           the reproduction document (--doc): measured k_g, rho_dot/rho
                   and gamma beside the paper's, docs/model.md's list of the paper's results
                   checked on the ensembles, the figures, wall time and machine,
                   and a link to the notes written by hand (--notes)

Reads the sweeps sphere-paper, flat-unconfined, flat-channel and flat-inward
(names can be changed with --prefix for a preset: --prefix small- reads
small-sphere-paper, ...); ensembles must have been aggregated (colony
aggregate). Theory comes from `colony theory`, so there is one implementation
of it. Prints "panel NAME: N points" for every panel, and exits 1 if a panel
has no data. Debian's python3-matplotlib, python3-numpy and python3-h5py only.
"""
import argparse
import os
import sys
import warnings

from . import TOOLS
from .budget import fig_budget
from .flat import fig_flat
from .plot import PANELS, panel
from .report import fig_report
from .sphere import fig_sphere_pictures, fig_sphere_profiles
from .strain import fig_strain
from .study import Data
from .theta_dot import fig_theta_dot
from .zscores import fig_zscores

FIGURES = {"sphere-pictures": fig_sphere_pictures, "sphere-profiles": fig_sphere_profiles, "theta-dot": fig_theta_dot, "strain": fig_strain,
           "zscores": fig_zscores, "budget": fig_budget, "flat": fig_flat}


def arguments():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("figure", choices=sorted(FIGURES) + ["all", "report"])
    ap.add_argument("--db", default="colony.db")
    ap.add_argument("--out", default=os.path.join(TOOLS, "..", "docs", "figures"))
    ap.add_argument("--colony", default=os.path.join(TOOLS, "..", "build", "colony"))
    ap.add_argument("--prefix", default="", help="sweep name prefix (a preset's sweeps)")
    ap.add_argument("--doc", default=os.path.join(TOOLS, "..", "docs", "reproduction.md"), help="report: the document to write")
    ap.add_argument("--command", default="tools/reproduce", help="report: the command that ran the study")
    ap.add_argument("--notes", default=None, help="report: a Markdown file the document links to (discussion written by hand)")
    ap.add_argument("--compare-prefix", default="", help="report: the sweeps of the recommended setting, shown side by side")
    ap.add_argument("--jobs", default="?", help="report: the number of workers the runs used")
    return ap.parse_args()


def main():
    a = arguments()
    if not os.path.exists(a.db):
        print("figures: no database %s" % a.db, file=sys.stderr)
        return 2
    warnings.filterwarnings("ignore", message="No artists with labels found")
    os.makedirs(a.out, exist_ok=True)
    d = Data(a)
    todo = sorted(FIGURES) if a.figure == "all" else [a.figure]
    for name in todo:
        fn = fig_report if name == "report" else FIGURES[name]
        before = len(PANELS)
        try:
            fn(d)
        except (IndexError, KeyError, ValueError, OSError) as e:
            print("figures: %s: no data (%s: %s)" % (name, type(e).__name__, e), file=sys.stderr)
            panel(name, 0)
        if len(PANELS) == before:  # nothing to draw at all
            panel(name, 0)
    empty = [p for p, n in PANELS.items() if n == 0]
    for p, n in PANELS.items():
        print("panel %s: %d points" % (p, n))
    if empty:
        print("figures: %d panel(s) without data: %s" % (len(empty), ", ".join(empty)), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
